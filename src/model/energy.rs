//! The total mechanical energy of a state of the coupled model ([`crate::model::coupled`])
//! whose equations conserve one: the flexible structure on a held platform
//! (`[model.dofs] platform = false`, the land-based turbine's clamped tower base) with the
//! rotor at rest (locked: [`crate::model::coupled::Inputs::rotor_locked`]).
//!
//! # The equations it is the energy of
//! With the platform held (rotation R and every platform rate fixed), the rotor at rest
//! (Ω = 0, generator at rest) and no aerodynamic load, the tower's modal equations
//! ([`crate::model::structure::tower`]) and the blades' ([`crate::model::structure::blade`])
//! reduce to one linear system over the structural coordinates z = (tower FA1, FA2, SS1,
//! SS2; blade 1 flap 1, flap 2, edge 1; blade 2 …):
//!
//! ```text
//! M z̈ + C ż + K z = f
//! M = [M_t  C_tb; C_tbᵀ  diag(M_b)]        (the coupled solve's own mass matrix, rows 6..)
//! K = diag(K_t, K*_1, K*_2, K*_3),         K*_k = K_b + (g_b·z_b,k) K_g   (Ω = 0)
//! f = (S_a·g_b; S_km·g_b)                  g_b = Rᵀ (0, 0, −g)
//! ```
//!
//! M is constant (the rotor's azimuth and pitch and R are), symmetric and positive definite;
//! K is symmetric. So with the damping C zero, `d/dt (½ żᵀ M ż + ½ zᵀ K z − fᵀ z) = żᵀ (M z̈ +
//! K z − f) = 0`, and that sum is the energy [`mechanical`] returns:
//! - **kinetic** `½ żᵀ M ż`: every point's `½ m |u̇|²` with u linear in z: each tower node,
//!   the nacelle and the rotor (hub and blades lumped at the apex, with its inertia transverse
//!   to the shaft, tower.rs's `J`) carried by the tower top, and each blade's modes relative
//!   to it with their coupling to the tower top's motion (blade.rs's `C_am`);
//! - **weight** `−fᵀ z = −g_b·(Σ_a S_a z_a + Σ_km S_km z_km)`: the work of gravity on the
//!   first moment of the displaced masses, the first-order `Σ m g Δh` of every mass (datum: the
//!   undeflected structure);
//! - **strain** `½ zᵀ K z`: the tower's and blades' bending strain energy (ElastoDyn's KTFA,
//!   KTSS, KBF, KBE) and the second-order part of the weight's potential, which the model
//!   keeps in its linearised form as a geometric stiffness (the tower's KTFAGrav softening and
//!   the RNA's centre of mass dropping as the top turns, tower.rs; each blade's `(g_b·z_b)
//!   K_g`, blade.rs): the potential of the model's own equations, not the exact `m g h` of a
//!   deflected beam (that differs at third order in the deflection); plus the drivetrain
//!   spring's `½ K_δ δ²` (held with the rotor locked).
//!
//! Not covered (refused by [`mechanical`] with the reason): the free platform, whose
//! hydrostatic and mooring potentials this energy does not hold (nor has the Morison drag
//! one), whose Coriolis terms with the tower are left out (tower.rs) and whose orientation
//! turns the blades' gravity stiffness `(g_b·z_b) K_g` without a reaction on it; a turning
//! rotor, whose Coriolis terms with the blades are left out (blade.rs) and whose coupling to
//! the tower top's roll is not symmetric (coupled.rs `blade_accelerations`).

use crate::model::coupled::{self, AZIMUTH, ROTOR_SPEED, State, System, TWIST, TWIST_RATE};
use crate::model::frame::Vec3;
use crate::model::structure::blade::{BLADE_COORDINATES, BLADE_MODES, BladeFrame};
use crate::model::structure::tower::TOWER_MODES;
use nalgebra::{SMatrix, SVector};

/// Structural coordinates z: the tower's modes, then the blades' (blade-major), as the state.
pub const STRUCTURE_DOFS: usize = TOWER_MODES + BLADE_COORDINATES;

/// A matrix over the structural coordinates.
pub type StructureMatrix = SMatrix<f64, STRUCTURE_DOFS, STRUCTURE_DOFS>;
/// A vector over the structural coordinates.
pub type StructureVector = SVector<f64, STRUCTURE_DOFS>;

/// Why a state has no conserved energy in the model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NotConserved {
    /// The platform is free (module docs).
    #[error(
        "the platform is free: the energy holds no hydrostatic or mooring potential and the \
         model leaves out the tower's Coriolis terms with the platform; hold it \
         (`[model.dofs] platform = false`)"
    )]
    PlatformFree,
    /// The rotor or the generator turns (module docs).
    #[error(
        "the rotor turns (rotor speed {rotor} rad/s, twist rate {twist} rad/s): the blades' \
         Coriolis terms of the spin are left out; lock it at rest"
    )]
    RotorTurning {
        /// Rotor speed of the state, rad/s.
        rotor: f64,
        /// Drivetrain twist rate of the state, rad/s.
        twist: f64,
    },
}

/// The linear structure `M z̈ + K z = f` of the module docs at one rotor azimuth and pitch.
#[derive(Debug, Clone, PartialEq)]
pub struct Structure {
    /// M (the identity's rows for the slots switched off), kg.
    pub mass: StructureMatrix,
    /// K (zero rows for the slots switched off), N/m.
    pub stiffness: StructureMatrix,
    /// f, the weight's generalised force, N.
    pub load: StructureVector,
}

/// The parts of the energy (module docs), J.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Energy {
    /// `½ żᵀ M ż`.
    pub kinetic: f64,
    /// `½ zᵀ K z + ½ K_δ δ²`.
    pub strain: f64,
    /// `−fᵀ z`.
    pub weight: f64,
}

impl Energy {
    /// The total mechanical energy, J.
    pub fn total(&self) -> f64 {
        self.kinetic + self.strain + self.weight
    }
}

/// The structural coordinates and their rates in state `x`.
pub fn coordinates(x: &State) -> (StructureVector, StructureVector) {
    let (q, rate) = coupled::tower_states(x);
    let (qb, rate_b) = coupled::blade_states(x);
    let join = |t: [f64; TOWER_MODES], b: [f64; BLADE_COORDINATES]| {
        StructureVector::from_iterator(t.into_iter().chain(b))
    };
    (join(q, qb), join(rate, rate_b))
}

impl Structure {
    /// The structure of `sys` in state `x` (its platform pose and rotor azimuth) at collective
    /// pitch `pitch` (rad), the rotor at rest.
    pub fn new(sys: &System, x: &State, pitch: f64) -> Self {
        let rotation = coupled::motion(x).pose.rotation;
        let gravity = rotation.transpose() * Vec3::new(0.0, 0.0, -sys.environment.gravity);
        let mut mass = StructureMatrix::identity();
        let mut stiffness = StructureMatrix::zeros();
        let mut load = StructureVector::zeros();
        if let Some(tower) = &sys.tower {
            mass.fixed_view_mut::<TOWER_MODES, TOWER_MODES>(0, 0)
                .copy_from(&tower.mass);
            stiffness
                .fixed_view_mut::<TOWER_MODES, TOWER_MODES>(0, 0)
                .copy_from(&tower.stiffness);
            for a in 0..TOWER_MODES {
                load[a] = tower.first_moment[a].dot(&gravity);
            }
        }
        let platform = sys.structure.mass_matrix(&rotation);
        let angles = (x[AZIMUTH], pitch);
        if let (Some(blades), Some(full)) = (
            &sys.blades,
            coupled::flexible_mass_matrix(sys, &platform, &rotation, angles),
        ) {
            // Below the platform's six rows, the tower's and the blades' as in the state.
            mass.copy_from(&full.fixed_view::<STRUCTURE_DOFS, STRUCTURE_DOFS>(6, 6));
            let shaft = sys.rotor.shaft_axis();
            for k in 0..blades.num_blades {
                let frame = BladeFrame::new(&sys.rotor, k, x[AZIMUTH], pitch);
                let at = TOWER_MODES + BLADE_MODES * k;
                stiffness
                    .fixed_view_mut::<BLADE_MODES, BLADE_MODES>(at, at)
                    .copy_from(&blades.effective_stiffness(&frame, &shaft, 0.0, &gravity));
                for (m, s) in blades.first_moments(&frame).iter().enumerate() {
                    load[at + m] = s.dot(&gravity);
                }
            }
        }
        Self {
            mass,
            stiffness,
            load,
        }
    }

    /// The static equilibrium `K z = f` over the slots that are DOFs (zero for the others);
    /// `None` if K is singular there.
    pub fn equilibrium(&self) -> Option<StructureVector> {
        let mut k = self.stiffness;
        for a in 0..STRUCTURE_DOFS {
            if k.row(a).iter().all(|v| *v == 0.0) {
                k[(a, a)] = 1.0;
            }
        }
        k.lu().solve(&self.load)
    }

    /// The energy of coordinates `z` with rates `rate` (module docs), the drivetrain spring's
    /// aside.
    pub fn energy(&self, z: &StructureVector, rate: &StructureVector) -> Energy {
        Energy {
            kinetic: 0.5 * rate.dot(&(self.mass * rate)),
            strain: 0.5 * z.dot(&(self.stiffness * z)),
            weight: -self.load.dot(z),
        }
    }
}

/// The total mechanical energy of state `x` of `sys` at collective pitch `pitch` (rad),
/// module docs; the reason when the model's equations conserve none there.
pub fn mechanical(sys: &System, x: &State, pitch: f64) -> Result<Energy, NotConserved> {
    if !sys.platform_held {
        return Err(NotConserved::PlatformFree);
    }
    let (rotor, twist) = (x[ROTOR_SPEED], x[TWIST_RATE]);
    if rotor != 0.0 || twist != 0.0 {
        return Err(NotConserved::RotorTurning { rotor, twist });
    }
    let (z, rate) = coordinates(x);
    let mut energy = Structure::new(sys, x, pitch).energy(&z, &rate);
    if let Some(torsion) = &sys.torsion {
        energy.strain += 0.5 * torsion.spring * x[TWIST] * x[TWIST];
    }
    Ok(energy)
}
