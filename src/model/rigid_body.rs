//! Rigid-body dynamics of the whole floating system (platform, tower, nacelle, rotor) about
//! the platform reference point, with the spinning rotor's angular momentum.
//!
//! Kinematics: the orientation is carried as the z-y-x Euler angles (roll φ, pitch θ, yaw ψ,
//! `R = Rz(ψ)Ry(θ)Rx(φ)`, model paper eq. 17–28) and the angular velocity ω in inertial axes.
//! Euler angles because they are the output channels (PtfmRoll, PtfmPitch, PtfmYaw) and their
//! only singularity, |θ| = 90°, lies far beyond the 60° at which a realisation is declared
//! diverged; a quaternion would add a normalisation and a conversion at every output.
//!
//! Equations of motion about the PRP P, a body point with the CG at `r_c = R c` from it
//! (Newton for the translation, Euler about P; model paper eq. 34–37 written about P):
//! ```text
//! [ m I      −m [r_c]× ] [a_P]   [ F − m ω×(ω×r_c)              ]
//! [ m [r_c]×   I_P     ] [ α ] = [ M_P − ω×(I_P ω) − ω×h − ḣ_rel ]
//! ```
//! plus the hydrodynamic added mass on the left. `h = J_s Ω x_s` is the angular momentum of
//! the parts spinning about the shaft (rotor and, geared, the generator), whose derivative in
//! the rotating body gives the gyroscopic moment `ω × h`, and `ḣ_rel = J_s Ω̇ x_s` the spin-up.

use crate::model::frame::{Mat3, Vec3, Wrench};
use nalgebra::{Matrix3, Matrix6, Vector6};

/// Mass, centre of mass and inertia of a rigid body in the platform body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass relative to the PRP, body frame, m.
    pub cg: Vec3,
    /// Inertia tensor about the centre of mass, body axes, kg·m².
    pub inertia: Mat3,
}

/// The skew matrix `[r]×` with `[r]× v = r × v`.
pub fn skew(r: &Vec3) -> Mat3 {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

impl MassProperties {
    /// A point mass.
    pub fn point(mass: f64, at: Vec3) -> Self {
        Self {
            mass,
            cg: at,
            inertia: Mat3::zeros(),
        }
    }

    /// Sums bodies: total mass, mass-weighted CG, inertias moved to the common CG by the
    /// parallel-axis theorem `I_O = I_G + m (|d|² 1 − d dᵀ)`.
    pub fn combine(parts: &[MassProperties]) -> Self {
        let mass: f64 = parts.iter().map(|p| p.mass).sum();
        let cg = parts.iter().map(|p| p.cg * p.mass).sum::<Vec3>() / mass;
        let inertia = parts.iter().map(|p| p.inertia_about(&cg)).sum();
        Self { mass, cg, inertia }
    }

    /// Inertia tensor about a body-frame point, body axes.
    pub fn inertia_about(&self, point: &Vec3) -> Mat3 {
        let d = self.cg - point;
        self.inertia + self.mass * (Mat3::identity() * d.norm_squared() - d * d.transpose())
    }

    /// The 6×6 rigid-body mass matrix about the PRP in inertial axes, for orientation `R`.
    pub fn mass_matrix(&self, rotation: &Mat3) -> Matrix6<f64> {
        let rc = rotation * self.cg;
        let ip = rotation * self.inertia_about(&Vec3::zeros()) * rotation.transpose();
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Mat3::identity() * self.mass));
        m.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-self.mass * skew(&rc)));
        m.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(self.mass * skew(&rc)));
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&ip);
        m
    }

    /// Weight `−m g ẑ` applied at the displaced CG, as a wrench about the PRP.
    pub fn weight(&self, rotation: &Mat3, gravity: f64) -> Wrench {
        let rc = rotation * self.cg;
        let force = Vec3::new(0.0, 0.0, -self.mass * gravity);
        Wrench {
            force,
            moment: rc.cross(&force),
        }
    }

    /// The velocity-dependent inertial terms moved to the right-hand side:
    /// `[m ω×(ω×r_c); ω×(I_P ω)]`.
    pub fn velocity_terms(&self, rotation: &Mat3, omega: &Vec3) -> Wrench {
        let rc = rotation * self.cg;
        let ip = rotation * self.inertia_about(&Vec3::zeros()) * rotation.transpose();
        Wrench {
            force: self.mass * omega.cross(&omega.cross(&rc)),
            moment: omega.cross(&(ip * omega)),
        }
    }
}

/// A rigid blade's mass distribution as moments about its root along the blade axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BladeMass {
    /// Mass m, kg.
    pub mass: f64,
    /// First moment ∫ s dm about the root, kg·m.
    pub first_moment: f64,
    /// Second moment ∫ s² dm about the root, kg·m².
    pub second_moment: f64,
}

/// What stands on the tower base: tower, nacelle and rotor, for the tower-base loads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Topside {
    /// Mass properties of tower + nacelle + rotor (non-spinning), body frame.
    pub mass: MassProperties,
    /// Height of the tower base above the PRP, body frame, m.
    pub tower_base_z: f64,
    /// Nacelle and rotor (non-spinning), body frame: what stands on the yaw bearing.
    pub rna: MassProperties,
    /// Height of the tower top (yaw bearing) above the PRP, body frame, m.
    pub tower_top_z: f64,
    /// One blade's mass distribution.
    pub blade: BladeMass,
}

/// The drivetrain: rotor and generator on a rigid shaft through the gearbox.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drivetrain {
    /// Generator speed / rotor speed.
    pub gearbox_ratio: f64,
    /// Rotor (blades + hub) inertia about the shaft, kg·m².
    pub rotor_inertia: f64,
    /// Generator inertia about the high-speed shaft, kg·m².
    pub generator_inertia: f64,
    /// Generator efficiency (electrical / mechanical power).
    pub generator_efficiency: f64,
    /// Mass of the rotating rotor (blades and hub), kg: its weight and inertia load the shaft.
    pub rotor_mass: f64,
}

impl Drivetrain {
    /// Inertia felt by the rotor-speed DOF, `J_r + N² J_g` (low-speed shaft).
    pub fn shaft_inertia(&self) -> f64 {
        self.rotor_inertia + self.gearbox_ratio.powi(2) * self.generator_inertia
    }

    /// Angular momentum per unit rotor speed of the spinning parts, `J_r + N J_g` (the
    /// generator turns N times faster about the same axis).
    pub fn spin_inertia(&self) -> f64 {
        self.rotor_inertia + self.gearbox_ratio * self.generator_inertia
    }
}

/// Solves `(M + A) [a_P; α] = F` for the PRP acceleration and the angular acceleration.
/// Returns `None` when the matrix is singular (a diverged or ill-posed state).
pub fn accelerations(mass_matrix: &Matrix6<f64>, loads: &Wrench) -> Option<(Vec3, Vec3)> {
    let f = Vector6::from_row_slice(&loads.to_array());
    let x = mass_matrix.cholesky()?.solve(&f);
    Some((Vec3::new(x[0], x[1], x[2]), Vec3::new(x[3], x[4], x[5])))
}

/// Matrix E of `ω = E(φ, θ, ψ) [φ̇, θ̇, ψ̇]ᵀ` for `R = Rz(ψ)Ry(θ)Rx(φ)`: its columns are the
/// axes the three rates turn about, `Rz Ry x̂`, `Rz ŷ`, `ẑ`.
pub fn euler_rate_matrix(roll_pitch_yaw: &[f64; 3]) -> Mat3 {
    let (_, pitch, yaw) = (roll_pitch_yaw[0], roll_pitch_yaw[1], roll_pitch_yaw[2]);
    let (st, ct) = pitch.sin_cos();
    let (sp, cp) = yaw.sin_cos();
    Matrix3::new(cp * ct, -sp, 0.0, sp * ct, cp, 0.0, -st, 0.0, 1.0)
}

/// Euler-angle rates from the inertial angular velocity (singular only at |pitch| = 90°).
pub fn euler_rates(roll_pitch_yaw: &[f64; 3], omega: &Vec3) -> Option<Vec3> {
    euler_rate_matrix(roll_pitch_yaw)
        .try_inverse()
        .map(|inv| inv * omega)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::frame::Pose;

    #[test]
    fn euler_rates_reproduce_the_rotation_derivative() {
        // dR/dt = [ω]× R: check with a finite difference of R along the Euler rates.
        let q = [0.1, -0.2, 0.3];
        let rates = Vec3::new(0.01, 0.02, -0.03);
        let omega = euler_rate_matrix(&q) * rates;
        let h = 1e-6;
        let at = |s: f64| {
            Pose::from_dofs(&[
                0.0,
                0.0,
                0.0,
                q[0] + s * rates.x,
                q[1] + s * rates.y,
                q[2] + s * rates.z,
            ])
            .rotation
        };
        let dr = (at(h) - at(-h)) / (2.0 * h);
        let r = at(0.0);
        assert!((dr - skew(&omega) * r).norm() < 1e-8);
        assert!((euler_rates(&q, &omega).unwrap() - rates).norm() < 1e-12);
    }

    #[test]
    fn mass_matrix_of_an_offset_point_mass() {
        // A point mass m at height h: pitching about the PRP needs m h² and couples to surge
        // with −m h (surge force from pitch acceleration: a = α × r → α h along x).
        let m = MassProperties::point(2.0, Vec3::new(0.0, 0.0, 3.0));
        let mm = m.mass_matrix(&Mat3::identity());
        assert!((mm[(4, 4)] - 18.0).abs() < 1e-12);
        assert!((mm[(0, 4)] - 6.0).abs() < 1e-12);
        assert!((mm[(4, 0)] - 6.0).abs() < 1e-12);
        assert_eq!(mm, mm.transpose());
    }

    #[test]
    fn combine_uses_the_parallel_axis_theorem() {
        let a = MassProperties::point(1.0, Vec3::new(0.0, 0.0, 1.0));
        let b = MassProperties::point(1.0, Vec3::new(0.0, 0.0, -1.0));
        let c = MassProperties::combine(&[a, b]);
        assert_eq!(c.cg, Vec3::zeros());
        assert!((c.inertia[(0, 0)] - 2.0).abs() < 1e-12);
        assert!(c.inertia[(2, 2)].abs() < 1e-12);
    }
}
