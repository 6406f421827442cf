//! Structural load channels of the rigid structure: blade-root moments and tower-base loads.
//!
//! Blade root (ElastoDyn's blade frame b: z_b along the pitch axis toward the tip, x_b out of
//! the chord plane toward the nominally downwind side, y_b toward the trailing edge; the
//! frame turns with the pitch θ, not with the twist). With the BEM element forces F_n (along
//! the coned-plane normal n) and F_t (direction of rotation t) per length, the aerodynamic
//! moment about the root at hub radius h is `Σ (r − h) dr (F_t n − F_n t)`, so
//! - edgewise `M_xb = Σ (r − h) dr (F_t cos θ − F_n sin θ)`,
//! - flapwise `M_yb = Σ (r − h) dr (F_n cos θ + F_t sin θ)`.
//!
//! The blade is rigid, with mass m and first and second moments S₁, S₂ about its root: its
//! weight minus the acceleration of the rotor apex acts on S₁ (`S₁ e_b × f₀`), and the
//! centrifugal load of the rotor speed Ω gives `−Ω² cos β sin β (h S₁ + S₂) t` (precone β).
//! The platform's angular accelerations and Ω̇ act on the blade too but are left out: at the
//! OC3 platform's rates they are three orders of magnitude below these terms.
//!
//! Tower base: tower, nacelle and rotor above it form one rigid body (the rotor as a non-
//! spinning body plus its spin's angular momentum). Newton–Euler for it gives the load it puts
//! on the base: `F = F_aero + m (g − a_cg)` and, about the base point b,
//! `M = M_aero,b + (r_cg − r_b) × m (g − a_cg) − I α − ω × I ω − ω × h − J Ω̇ x_s`.
//! The yaw bearing: the same for the nacelle and rotor on the tower top. With the flexible
//! tower both gain the modal terms of [`crate::model::structure::tower`].

use crate::model::bem::{Rotor, RotorLoads, RotorState};
use crate::model::frame::{Mat3, Motion, Vec3, Wrench};
use crate::model::rigid_body::{BladeMass, MassProperties, Topside};

/// Edgewise and flapwise root moments of one blade, N·m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootMoments {
    /// About x_b (RootMxb).
    pub edgewise: f64,
    /// About y_b (RootMyb).
    pub flapwise: f64,
}

/// Root moments of `blade` (0 = blade 1) in rotor state `state`; `specific_force` is gravity
/// minus the apex acceleration in body axes, m/s².
pub fn blade_root_moments(
    rotor: &Rotor,
    mass: &BladeMass,
    loads: &RotorLoads,
    state: &RotorState,
    blade: usize,
    specific_force: &Vec3,
) -> RootMoments {
    let azimuth = state.azimuth + std::f64::consts::TAU * blade as f64 / rotor.num_blades as f64;
    let (pitch, speed) = (state.pitch, state.speed);
    let n = rotor.elements.len();
    let h = rotor.hub_radius;
    let (mut flap_n, mut edge_t) = (0.0, 0.0);
    for (e, sol) in rotor
        .elements
        .iter()
        .zip(&loads.elements[blade * n..(blade + 1) * n])
    {
        let arm = (e.r - h) * e.dr;
        flap_n += arm * sol.normal_force;
        edge_t += arm * sol.tangential_force;
    }
    let axes = rotor.blade_axes(azimuth);
    let (sb, cb) = rotor.precone.sin_cos();
    let inertial = mass.first_moment * axes.span.cross(specific_force)
        - speed * speed * cb * sb * (h * mass.first_moment + mass.second_moment) * axes.tangential;
    let (st, ct) = pitch.sin_cos();
    let x_b = axes.normal * ct + axes.tangential * st;
    let y_b = axes.normal * st - axes.tangential * ct;
    RootMoments {
        edgewise: edge_t * ct - flap_n * st + inertial.dot(&x_b),
        flapwise: flap_n * ct + edge_t * st + inertial.dot(&y_b),
    }
}

/// The spinning parts' angular momentum `h` and its spin-up `J Ω̇ x_s`, inertial axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spin {
    /// Angular momentum of the spinning parts (zero when the gyroscopic moment is off).
    pub momentum: Vec3,
    /// Rate of change of the spin angular momentum relative to the body.
    pub spin_up: Vec3,
}

/// The loads of the rigid structure on the tower: the topside's on the tower base and the
/// nacelle and rotor's on the yaw bearing (ElastoDyn's TwrBs*t and YawBr*p), in the platform's
/// body axes, forces N and moments N·m about those points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TowerLoads {
    /// On the tower base.
    pub base: Wrench,
    /// On the yaw bearing (tower top).
    pub yaw_bearing: Wrench,
}

/// [`TowerLoads`] under the rotor's wrench `aero` (about the PRP) at the platform's `motion`;
/// `accelerations` are the PRP's linear and angular accelerations (inertial).
pub fn tower_loads(
    topside: &Topside,
    aero: &Wrench,
    motion: &Motion,
    accelerations: (&Vec3, &Vec3),
    gravity: f64,
    spin: &Spin,
) -> TowerLoads {
    let on = |part: &MassProperties, z: f64| {
        let point = Vec3::new(0.0, 0.0, z);
        load_below(part, &point, aero, motion, accelerations, gravity, spin)
    };
    TowerLoads {
        base: on(&topside.mass, topside.tower_base_z),
        yaw_bearing: on(&topside.rna, topside.tower_top_z),
    }
}

/// Newton–Euler for the rigid `part` (which carries the rotor, its aerodynamic wrench `aero`
/// about the PRP and its spin): the load it puts on the body point `point` below it, body
/// axes (module docs, "Tower base").
fn load_below(
    part: &MassProperties,
    point: &Vec3,
    aero: &Wrench,
    motion: &Motion,
    accelerations: (&Vec3, &Vec3),
    gravity: f64,
    spin: &Spin,
) -> Wrench {
    let (acceleration, angular_acceleration) = accelerations;
    let r: &Mat3 = &motion.pose.rotation;
    let omega = &motion.angular_velocity;
    let rc = r * part.cg;
    let rb = r * point;
    let a_cg = acceleration + angular_acceleration.cross(&rc) + omega.cross(&omega.cross(&rc));
    let specific = part.mass * (Vec3::new(0.0, 0.0, -gravity) - a_cg);
    let inertia = r * part.inertia * r.transpose();
    let force = aero.force + specific;
    let moment = aero.moment - rb.cross(&aero.force) + (rc - rb).cross(&specific)
        - inertia * angular_acceleration
        - omega.cross(&(inertia * omega))
        - omega.cross(&spin.momentum)
        - spin.spin_up;
    Wrench {
        force: r.transpose() * force,
        moment: r.transpose() * moment,
    }
}
