//! Morison strip theory along the spar, the keel heave term and OC3's additional loads.
//!
//! Per strip of wetted length dl at its instantaneous position, with axis `e = R ẑ` and the
//! transverse projector `P = I − e eᵀ` (model paper, Barooni, Ale Ali, Ashuri, §2.3 eq. 10;
//! Jonkman 2010, NREL/TP-500-47535 §4):
//! - drag `½ ρ C_d D |P u_rel| P u_rel dl`, on `u_rel` = fluid velocity (waves + current)
//!   − body velocity at the strip;
//! - inertia `ρ (1 + C_a) A P a_fluid dl` (Froude–Krylov with C_p = 1 plus diffraction);
//! - added mass `−ρ C_a A P a_body dl`, returned as a 6×6 mass matrix about the PRP so the
//!   equations of motion stay explicit; only the centripetal part of `a_body` (which
//!   depends on velocities only) goes into the wrench.
//!
//! Only the wetted part counts: the part of each strip whose centreline lies at z ≤ 0 in
//! its displaced position (no wave stretching, as HydroDyn with WaveStMod = 0).
//!
//! Axially, the transverse Morison terms give nothing; the keel heave term of the model
//! paper's eq. 11 takes their place: the keel's vertical added mass `B_m = c ρ ⅔ π R³`
//! (c = `keel_added_mass`, 1 for half a sphere of water) as a mass-matrix entry, the fluid
//! damping `½ ρ C_d,keel A_keel |w_rel| w_rel` on the relative axial velocity (this is
//! eq. 11's `−C_vd |ż| ż` for a body moving in still water), and the linear Froude–Krylov
//! axial force of the wave's dynamic pressure p on the body's horizontal faces: the keel and
//! the taper's horizontal projection, `F = p(z_keel) A_keel + Σ p(strip) ΔA_strip` (ΔA the
//! strip's area change, bottom to top, i.e. `∫ p dA` along the axis), which for OC3 is
//! `p(−120) A_keel − p̄(taper) (A_keel − A_top)`.
//!
//! That pressure term *is* the wave's heave excitation of a deep spar. The coupled model
//! must therefore call [`crate::model::hydrostatics::buoyancy`] with η = 0, or the wave's
//! vertical pressure is counted twice. The model paper's eq. 8 instead adds `ρ g A η`,
//! the undecayed surface pressure on the waterplane, which overestimates the heave response
//! — as its own §4 results (Fig. 21b) admit.

use crate::model::Environment;
use crate::model::frame::{Mat3, Motion, Vec3, Wrench};
use crate::model::spar::{Spar, Strip, disc_area};
use crate::model::waves::{Kinematics, Sea};
use nalgebra::Matrix6;
use std::f64::consts::PI;

/// Hydrodynamic coefficients of the spar's Morison strips and keel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MorisonCoefficients {
    /// Transverse drag coefficient Cd.
    pub drag: f64,
    /// Transverse added-mass coefficient Ca (inertia coefficient Cm = 1 + Ca).
    pub added_mass: f64,
    /// Keel vertical added mass as a fraction of the half sphere of water below the keel
    /// (model paper eq. 11: Bm = ρ·(2/3)π R³ at 1.0).
    pub keel_added_mass: f64,
    /// Keel axial drag coefficient: F = ½ ρ Cd A_keel |w| w on the relative vertical velocity
    /// (model paper eq. 11 Cvd = ½ ρ Cd A).
    pub keel_drag: f64,
    /// Number of strips the wetted length is divided into (≥ 40).
    pub strips: usize,
}

/// Additional linear loads at the PRP (OC3: Jonkman 2010 §4, HydroDyn AddBLin/AddCLin):
/// `F = −B·q̇ − C·q`, diagonal, in DOF order surge..yaw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdditionalLoads {
    /// Linear damping, N/(m/s) and N·m/(rad/s).
    pub damping: [f64; 6],
    /// Linear stiffness, N/m and N·m/rad.
    pub stiffness: [f64; 6],
}

/// The Morison model of one spar, built once.
#[derive(Debug, Clone, PartialEq)]
pub struct Morison {
    /// Strips from the keel to the top, body frame: `coefficients.strips` (at least) over the
    /// undisplaced wetted length, the part above the SWL in proportion, since it is wetted
    /// when the spar heaves down or tilts.
    pub strips: Vec<Strip>,
    /// The coefficients.
    pub coefficients: MorisonCoefficients,
    /// Keel height, body frame, m.
    pub keel_z: f64,
    /// Keel area `π R²`, m².
    pub keel_area: f64,
    /// Keel added-mass volume `c ⅔ π R³` (ρ times it is eq. 11's `B_m`), m³.
    pub keel_added_volume: f64,
}

/// Morison loads at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MorisonLoads {
    /// Drag, fluid inertia, keel damping and pressure, and the added-mass reaction to the
    /// centripetal acceleration; excludes the added-mass reaction to the body's acceleration.
    pub wrench: Wrench,
    /// Added mass about the displaced PRP, inertial axes, acting on
    /// `[PRP acceleration; angular acceleration]`: the hydrodynamic load it stands for is
    /// `−added_mass · [a; α]`.
    pub added_mass: Matrix6<f64>,
}

impl Morison {
    /// Strips and keel of `spar` with `coefficients`.
    pub fn new(spar: &Spar, coefficients: MorisonCoefficients) -> Self {
        let n = coefficients.strips;
        let (keel, top) = (spar.keel_z(), spar.top_z());
        let mut strips = spar.strips(keel, 0.0, n);
        if top > 0.0 {
            let n_dry = (n as f64 * top / -keel).ceil() as usize;
            strips.extend(spar.strips(0.0, top, n_dry.max(1)));
        }
        let keel_radius = 0.5 * spar.keel_diameter();
        let half_sphere = 2.0 / 3.0 * PI * keel_radius.powi(3);
        Self {
            strips,
            coefficients,
            keel_z: keel,
            keel_area: disc_area(spar.keel_diameter()),
            keel_added_volume: coefficients.keel_added_mass * half_sphere,
        }
    }
}

/// Most points (keel and wetted strips) whose wave kinematics are evaluated in one
/// [`Sea::kinematics_along`] call; a longer spar is taken in consecutive batches, on the stack.
const BATCH: usize = 128;

/// What a batched point stands for.
#[derive(Debug, Clone, Copy)]
enum Target {
    Keel,
    /// Strip index and wetted length.
    Strip(usize, f64),
}

/// Points along the spar axis (body heights) waiting for their kinematics.
struct Batch {
    s: [f64; BATCH],
    targets: [Target; BATCH],
    kinematics: [Kinematics; BATCH],
    len: usize,
}

/// Morison strip loads plus the keel heave term on the spar in `motion`, time t.
///
/// The wave kinematics of all wetted strips and the keel come from one
/// [`Sea::kinematics_along`] call per 128 points on the spar axis (`BATCH`, on the stack).
pub fn morison_loads(
    m: &Morison,
    env: &Environment,
    sea: &Sea,
    motion: &Motion,
    t: f64,
) -> MorisonLoads {
    let pose = &motion.pose;
    let e: Vec3 = pose.rotation.column(2).into();
    let transverse = Mat3::identity() - e * e.transpose();
    let spin = motion.angular_velocity.cross(&e);
    let mut sum = Sum {
        m,
        rho: env.water_density,
        sea,
        motion,
        e,
        transverse,
        spin,
        transverse_centripetal: transverse * motion.angular_velocity.cross(&spin),
        t,
        strips: AxisSums::default(),
        loads: MorisonLoads {
            wrench: Wrench::zero(),
            added_mass: Matrix6::zeros(),
        },
    };
    let mut batch = Batch {
        s: [0.0; BATCH],
        targets: [Target::Keel; BATCH],
        kinematics: [Kinematics::default(); BATCH],
        len: 0,
    };
    let keel_r = pose.rotation * Vec3::new(0.0, 0.0, m.keel_z);
    if keel_r.z + pose.position.z <= 0.0 {
        sum.push(&mut batch, m.keel_z, Target::Keel);
    }
    for (i, strip) in m.strips.iter().enumerate() {
        if let Some((z, dl)) = wetted(strip, pose.position.z, e.z) {
            sum.push(&mut batch, z, Target::Strip(i, dl));
        }
    }
    sum.flush(&mut batch);
    let strips = &sum.strips;
    sum.loads.wrench += Wrench {
        force: strips.force,
        moment: e.cross(&strips.z_force),
    };
    add_axis_mass(
        &mut sum.loads.added_mass,
        &transverse,
        &e,
        strips.mass_moments,
    );
    sum.loads
}

/// The strips' loads summed along the body axis: a strip at body height z sits at `r = z e`
/// from the PRP, so its moment `r × f = e × (z f)` and its added-mass block (`add_axis_mass`)
/// need only these sums.
#[derive(Default)]
struct AxisSums {
    /// `Σ f`.
    force: Vec3,
    /// `Σ z f`.
    z_force: Vec3,
    /// `Σ m`, `Σ m z`, `Σ m z²` of the added masses.
    mass_moments: [f64; 3],
}

impl AxisSums {
    fn add(&mut self, z: f64, force: Vec3, mass: f64) {
        self.force += force;
        self.z_force += z * force;
        let [m0, m1, m2] = &mut self.mass_moments;
        *m0 += mass;
        *m1 += mass * z;
        *m2 += mass * z * z;
    }
}

/// The running sum of [`morison_loads`] and what its terms need.
struct Sum<'a> {
    m: &'a Morison,
    rho: f64,
    sea: &'a Sea,
    motion: &'a Motion,
    /// Body axis `R ẑ`.
    e: Vec3,
    /// `I − e eᵀ`.
    transverse: Mat3,
    /// `ω × e`: a body-axis point at height z moves at `v + z ω × e`.
    spin: Vec3,
    /// `(I − e eᵀ) ω × (ω × e)`: the transverse centripetal acceleration per unit height.
    transverse_centripetal: Vec3,
    t: f64,
    strips: AxisSums,
    loads: MorisonLoads,
}

impl Sum<'_> {
    fn push(&mut self, batch: &mut Batch, s: f64, target: Target) {
        if batch.len == BATCH {
            self.flush(batch);
        }
        batch.s[batch.len] = s;
        batch.targets[batch.len] = target;
        batch.len += 1;
    }

    /// Evaluates the batch's kinematics and adds its points' loads.
    fn flush(&mut self, batch: &mut Batch) {
        let n = batch.len;
        let pose = &self.motion.pose;
        let (s, kinematics) = (&batch.s[..n], &mut batch.kinematics[..n]);
        self.sea
            .kinematics_along(&pose.position, &self.e, s, self.t, kinematics);
        for j in 0..n {
            let kin = &batch.kinematics[j];
            match batch.targets[j] {
                Target::Keel => self.add_keel(kin),
                Target::Strip(i, dl) => self.add_strip(&self.m.strips[i], batch.s[j], dl, kin),
            }
        }
        batch.len = 0;
    }

    /// Drag, inertia, pressure on the area change and added mass of the wetted part (body
    /// height z, length dl) of a strip, into the axis sums.
    fn add_strip(&mut self, strip: &Strip, z: f64, dl: f64, kin: &Kinematics) {
        let (rho, c, motion) = (self.rho, &self.m.coefficients, self.motion);
        let transverse = &self.transverse;
        let u_rel = transverse * (kin.velocity - (motion.velocity + z * self.spin));
        let mass = rho * c.added_mass * strip.area * dl;
        // ΔA < 0 on a taper narrowing upward: its face looks up and is pushed down.
        let pressure = rho * kin.pressure * strip.area_change * (dl / strip.length);
        let force = 0.5 * rho * c.drag * strip.diameter * dl * u_rel.norm() * u_rel
            + rho * (1.0 + c.added_mass) * strip.area * dl * (transverse * kin.acceleration)
            - (mass * z) * self.transverse_centripetal
            + pressure * self.e;
        self.strips.add(z, force, mass);
    }

    /// Keel pressure (Froude–Krylov), axial drag and the added mass's reaction to the
    /// centripetal acceleration, along the body axis, applied at the keel; and the keel's
    /// axial added mass.
    fn add_keel(&mut self, kin: &Kinematics) {
        let (m, rho, motion, e) = (self.m, self.rho, self.motion, &self.e);
        let pose = &motion.pose;
        let body = Vec3::new(0.0, 0.0, m.keel_z);
        let x = pose.point(&body);
        let r = x - pose.position;
        let w_rel = e.dot(&(kin.velocity - motion.point_velocity(&body)));
        let drag = 0.5 * rho * m.coefficients.keel_drag * m.keel_area * w_rel.abs() * w_rel;
        let pressure = rho * kin.pressure * m.keel_area;
        let keel_mass = rho * m.keel_added_volume;
        let inertia = -keel_mass * e.dot(&centripetal(motion, &r));
        let force = (drag + pressure + inertia) * e;
        self.loads.wrench += Wrench::force_at(force, &x, &pose.position);
        let z = m.keel_z;
        add_axis_mass(
            &mut self.loads.added_mass,
            &(e * e.transpose()),
            e,
            [keel_mass, keel_mass * z, keel_mass * z * z],
        );
    }
}

/// `ω × (ω × r)`: the velocity-dependent part of a body point's acceleration.
fn centripetal(motion: &Motion, r: &Vec3) -> Vec3 {
    let w = &motion.angular_velocity;
    w.cross(&w.cross(r))
}

/// Body height and length of the wetted part of a strip whose centreline heights are
/// `z_prp + s cos α`: the part at or below the SWL, `None` if dry.
fn wetted(strip: &Strip, z_prp: f64, cos_tilt: f64) -> Option<(f64, f64)> {
    let lo = strip.z - 0.5 * strip.length;
    let hi = strip.z + 0.5 * strip.length;
    let top = if cos_tilt > 0.0 {
        hi.min(-z_prp / cos_tilt)
    } else {
        hi
    };
    (top > lo).then_some((0.5 * (lo + top), top - lo))
}

/// Adds masses on the body axis, accelerated only along the projector Q, to the 6×6 matrix
/// acting on `[a; α]`. A mass m at `r = z e` from the PRP accelerates as
/// `a + α × r = a − [r]× α`, its load is `−m Q (a − [r]× α)` and the moment `r × ·`, so its
/// block is `m [Q, −Q[r]×; [r]×Q, −[r]×Q[r]×]` (symmetric, since Q is); with `[r]× = z [e]×`
/// the masses' blocks sum to `[M₀ Q, −M₁ Q[e]×; M₁ [e]×Q, −M₂ [e]×Q[e]×]`, from their
/// `moments` `[M₀, M₁, M₂] = [Σ m, Σ m z, Σ m z²]`.
fn add_axis_mass(matrix: &mut Matrix6<f64>, q: &Mat3, e: &Vec3, moments: [f64; 3]) {
    let [m0, m1, m2] = moments;
    let ex = e.cross_matrix();
    let q_ex = q * ex;
    let mut block = |row: usize, col: usize, b: Mat3| {
        let mut view = matrix.fixed_view_mut::<3, 3>(row, col);
        view += b;
    };
    block(0, 0, m0 * q);
    block(0, 3, -m1 * q_ex);
    block(3, 0, m1 * ex * q);
    block(3, 3, -m2 * ex * q_ex);
}

/// OC3's additional linear loads `F_i = −B_i q̇_i − C_i q_i` at the PRP (Jonkman 2010 §4,
/// Table 5-1; HydroDyn AddBLin/AddCLin), q the six platform DOFs and q̇ their rates.
pub fn additional_loads(a: &AdditionalLoads, q: &[f64; 6], qdot: &[f64; 6]) -> Wrench {
    let f = |i: usize| -a.damping[i] * qdot[i] - a.stiffness[i] * q[i];
    Wrench {
        force: Vec3::new(f(0), f(1), f(2)),
        moment: Vec3::new(f(3), f(4), f(5)),
    }
}
