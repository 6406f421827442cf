//! The drivetrain's torsion DOF (ElastoDyn's DrTrDOF; Jonkman 2007, NREL/TP-500-41958, ch. 2,
//! the drivetrain as a torsion spring DTTorSpr and damper DTTorDmp on the low-speed shaft).
//!
//! The rotor (inertia J_r about the shaft) and the generator (J_g on the high-speed shaft,
//! N² J_g referred to the low-speed shaft through the gearbox ratio N) are two inertias joined
//! by the shaft's spring K and damper C. With δ the twist (rotor azimuth less the generator's,
//! low-speed side) and Ω_r the rotor speed, the generator turns at Ω_g = Ω_r − δ̇ and
//!
//! ```text
//! J_r Ω̇_r = Q_aero − (K δ + C δ̇),     N² J_g Ω̇_g = (K δ + C δ̇) − N T_gen,     δ̈ = Ω̇_r − Ω̇_g
//! ```
//!
//! The shaft torque LSShftTq is `K δ + C δ̇`; the spinning parts' angular momentum about the
//! shaft is `J_r Ω_r + N J_g Ω_g`. Without the DOF the shaft is rigid (δ ≡ 0) and
//! `(J_r + N² J_g) Ω̇ = Q_aero − N T_gen` ([`crate::model::coupled`]). The torsional mode of
//! the free drivetrain has `ω² = K (1/J_r + 1/(N² J_g))`.

use crate::model::rigid_body::Drivetrain;

/// The shaft's torsion spring and damper (low-speed shaft).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Torsion {
    /// K, N·m/rad (DTTorSpr).
    pub spring: f64,
    /// C, N·m·s/rad (DTTorDmp).
    pub damping: f64,
}

impl Torsion {
    /// `K δ + C δ̇`, N·m.
    pub fn shaft_torque(&self, twist: f64, rate: f64) -> f64 {
        self.spring * twist + self.damping * rate
    }

    /// The rotor's and the generator's (low-speed side) accelerations, rad/s², under the
    /// aerodynamic torque and the generator torque (high-speed shaft), N·m.
    pub fn accelerations(
        &self,
        d: &Drivetrain,
        aero_torque: f64,
        generator_torque: f64,
        twist: f64,
        rate: f64,
    ) -> (f64, f64) {
        let shaft = self.shaft_torque(twist, rate);
        let n = d.gearbox_ratio;
        (
            (aero_torque - shaft) / d.rotor_inertia,
            (shaft - n * generator_torque) / (n * n * d.generator_inertia),
        )
    }
}

/// `J_r Ω_r + N J_g Ω_g`: the spinning parts' angular momentum about the shaft (or, of the
/// accelerations, its rate), N·m·s.
pub fn angular_momentum(d: &Drivetrain, rotor: f64, generator: f64) -> f64 {
    d.rotor_inertia * rotor + d.gearbox_ratio * d.generator_inertia * generator
}
