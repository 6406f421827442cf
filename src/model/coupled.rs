//! The coupled floating wind turbine: the state vector and its time derivative, assembling
//! every load model at the instantaneous position (model paper §2.7, eq. 29–37).
//!
//! State: PRP position (surge, sway, heave), Euler angles (roll, pitch, yaw),
//! PRP velocity and angular velocity (inertial axes), rotor azimuth and rotor speed, then the
//! tower's and the drivetrain's states (below), the dynamic-inflow filter's and the unsteady
//! airfoil's. The
//! controller's states (filtered generator speed, pitch integrator, pitch and torque
//! commands) are discrete: the controller runs once per step and its commands are held over
//! the RK4 stages, as OpenFAST calls its controller once per step.
//!
//! Loads at each evaluation: rotor aerodynamics (BEM with the platform's motion in the
//! relative velocity), hydrostatics of the displaced body in still water (the wave's
//! pressure enters through the Morison keel and taper term, see [`crate::model::morison`]),
//! Morison strips with their added mass on the left-hand side, the catenary mooring at the
//! displaced fairleads, OC3's additional linear damping and yaw spring, and gravity. The
//! rigid-body equations about the PRP are in [`crate::model::rigid_body`]; the rotor-speed
//! DOF is `J_shaft Ω̇ = Q_aero − N T_gen` with `J_shaft = J_rotor + N² J_gen`. The part of the
//! aerodynamic torque that spins the rotor up is taken out of the platform's moment as
//! `J_spin Ω̇ x_s`, and the spinning parts add the gyroscopic moment `−ω × J_spin Ω x_s`
//! (switched by `model.gyroscopic`).
//!
//! With the flexible tower ([`crate::model::structure::tower`]) the state carries its four
//! modal coordinates and their rates (zero for the modes switched off); the rotor and nacelle
//! move with the deflected tower top, and the platform's six equations and the tower's four
//! are solved together, one 10 × 10 mass matrix per evaluation.
//!
//! With the flexible blades ([`crate::model::structure::blade`]) the state carries each
//! blade's flap 1, flap 2 and edge 1 coordinates and rates from [`BLADE`] on, after the
//! aerodynamic blocks (so the GPU's mechanical state is unchanged; 18 numbers more for every
//! run, zero and constant with the blade DOFs off): each BEM element sits at its deflected
//! position with its deflection velocity in the relative wind, and the platform's six
//! equations, the tower's four, the blades' nine and the rotor's spin are solved together,
//! one 20 × 20 mass matrix per evaluation (the spin's row carries the edge modes' inertia on
//! the shaft; the platform keeps the spin-up moment of the shaft's own equation, as the
//! rigid model does; with the tower flexible too the spin and the edges act on the spin
//! relative to the nacelle plus the tower top's turn about the shaft, see
//! [`blade_accelerations`]). With the blade DOFs off the evaluation is today's, bit for bit.
//!
//! With `[model.dofs] platform = false` the platform is held at rest (a land-based turbine's
//! clamped tower base): its six rows of the solve are the identity's with zero loads
//! ([`hold_platform`]), so its state stays at rest; its hydrodynamic and mooring loads are
//! still evaluated but act on nothing.
//!
//! With dynamic inflow ([`crate::model::dynamic_inflow`], `model.aero.dynamic_inflow`) the
//! state carries each blade element's four filter states from [`INFLOW`] on: the BEM's loads
//! use them ([`bem::rotor_loads_with_states`]) and their derivative is Øye's filter of the
//! evaluation's quasi-steady induced velocities, with τ₁ of the evaluation's disc averages.
//! With the unsteady airfoil ([`crate::model::unsteady_airfoil`],
//! `model.aero.unsteady_airfoil`) each element's four HGM states follow from [`AIRFOIL`] on,
//! the same way: the loads use them and their derivative is HGM's at the element's α and W.
//! Both sit in the one fixed-size state so that the one RK4 ([`crate::model::rk4::step`],
//! generic over the array) advances them in the same stages as the mechanics they are
//! coupled to, and every caller keeps passing one `State` (the HGM states' stages
//! exponential, [`step_from`], so that the tip's fast states set no limit on dt); with the
//! options off they stay
//! zero and their derivative zero, so the rigid default's only cost is the RK4's
//! arithmetic on the zero slots (408 of 432 numbers; measured ≈ 2 % more CPU time on the
//! 600 s design case, 2.01 s against 1.97 s, outputs bit-identical; the blades' 18 states
//! appended since make it 426 of 450).

use crate::model::Environment;
use crate::model::bem::{self, ElementDeflection, Rotor, RotorLoads, RotorState};
use crate::model::catenary::{self, CatenaryError, Mooring, MooringLoads};
use crate::model::dynamic_inflow::{self, InflowState, TimeConstants};
use crate::model::frame::{Motion, Pose, Vec3, Wrench};
use crate::model::hydrostatics;
use crate::model::morison::{self, AdditionalLoads, Morison};
use crate::model::rigid_body::{self, Drivetrain, MassProperties, Topside};
use crate::model::rk4;
use crate::model::spar::Spar;
use crate::model::structure::blade::{
    BLADE_COORDINATES, BLADE_MODES, BladeFrame, FlexibleBlades, MAX_BLADES,
};
use crate::model::structure::drivetrain::{self, Torsion};
use crate::model::structure::tower::{FlexibleTower, TOWER_MODES};
use crate::model::unsteady_airfoil::{HgmState, SectionInputs};
use crate::model::waves::Sea;
use crate::model::wind::{FreeStream, Wind};
use crate::scenario::Scenario;

/// Index of the tower's modal coordinates (FA1, FA2, SS1, SS2, m).
pub const TOWER: usize = 14;
/// Index of the tower's modal rates.
pub const TOWER_RATE: usize = TOWER + TOWER_MODES;
/// Index of the drivetrain's twist δ (rotor azimuth less the generator's, rad).
pub const TWIST: usize = TOWER_RATE + TOWER_MODES;
/// Index of the twist rate δ̇.
pub const TWIST_RATE: usize = TWIST + 1;
/// Number of mechanical states (those above); the GPU's state holds these.
pub const MECHANICAL_LEN: usize = TWIST_RATE + 1;
/// Index of the dynamic-inflow filter states ([`InflowState::to_array`], four per blade
/// element, blade-major as [`RotorLoads::elements`]); zero and constant with
/// `model.aero.dynamic_inflow` off.
pub const INFLOW: usize = MECHANICAL_LEN;
/// States per blade element in each aerodynamic block: [`InflowState::to_array`]'s and
/// [`HgmState::to_array`]'s four.
pub const ELEMENT_STATES: usize = 4;
/// Blade elements the state has aerodynamic states for: the NREL 5 MW's 3 × 17 (AeroDyn v14
/// nodes); a scenario with more and dynamic inflow or the unsteady airfoil on is refused when
/// it is built.
pub const AERO_ELEMENTS: usize = 3 * 17;
/// Index of the unsteady airfoil's states ([`HgmState::to_array`], four per blade element,
/// blade-major); zero and constant with `model.aero.unsteady_airfoil` off and for elements
/// whose polar has no unsteady data.
pub const AIRFOIL: usize = INFLOW + ELEMENT_STATES * AERO_ELEMENTS;
/// Index of the blades' modal coordinates (blade-major: flap 1, flap 2, edge 1 of blade 1,
/// then blade 2 …, m); zero and constant with the blade DOFs off.
pub const BLADE: usize = AIRFOIL + ELEMENT_STATES * AERO_ELEMENTS;
/// Index of the blades' modal rates.
pub const BLADE_RATE: usize = BLADE + BLADE_COORDINATES;
/// Number of continuous states.
pub const STATE_LEN: usize = BLADE_RATE + BLADE_COORDINATES;
/// DOFs solved together each evaluation: the platform's six and the tower's modes.
pub const SYSTEM_DOFS: usize = 6 + TOWER_MODES;
/// DOFs solved together with the blade DOFs on: [`SYSTEM_DOFS`] and the blades' modes.
pub const FLEXIBLE_DOFS: usize = SYSTEM_DOFS + BLADE_COORDINATES;
/// Index of the first Euler angle.
pub const ANGLES: usize = 3;
/// Index of the PRP velocity.
pub const VELOCITY: usize = 6;
/// Index of the angular velocity.
pub const OMEGA: usize = 9;
/// Index of the rotor azimuth.
pub const AZIMUTH: usize = 12;
/// Index of the rotor speed.
pub const ROTOR_SPEED: usize = 13;

/// The continuous state.
pub type State = [f64; STATE_LEN];

/// The six platform DOFs of a state.
pub fn dofs(x: &State) -> [f64; 6] {
    std::array::from_fn(|i| x[i])
}

/// The tower's modal coordinates and rates of a state.
pub fn tower_states(x: &State) -> ([f64; TOWER_MODES], [f64; TOWER_MODES]) {
    (
        std::array::from_fn(|a| x[TOWER + a]),
        std::array::from_fn(|a| x[TOWER_RATE + a]),
    )
}

/// The blades' modal coordinates and rates of a state (blade-major).
pub fn blade_states(x: &State) -> ([f64; BLADE_COORDINATES], [f64; BLADE_COORDINATES]) {
    (
        std::array::from_fn(|a| x[BLADE + a]),
        std::array::from_fn(|a| x[BLADE_RATE + a]),
    )
}

/// The aerodynamic states of blade element `k` (blade-major) in the block of `x` from
/// `block` ([`INFLOW`] or [`AIRFOIL`]).
fn element_states(x: &State, block: usize, k: usize) -> [f64; ELEMENT_STATES] {
    std::array::from_fn(|j| x[block + ELEMENT_STATES * k + j])
}

/// Sets the aerodynamic states of blade element `k` in the block of `x` from `block`.
fn set_element_states(x: &mut State, block: usize, k: usize, states: [f64; ELEMENT_STATES]) {
    let i = block + ELEMENT_STATES * k;
    x[i..i + ELEMENT_STATES].copy_from_slice(&states);
}

/// The dynamic-inflow filter states of blade element `k` (blade-major) in state `x`.
pub fn inflow_state(x: &State, k: usize) -> InflowState {
    InflowState::from_array(&element_states(x, INFLOW, k))
}

/// The unsteady airfoil states of blade element `k` (blade-major) in state `x`.
pub fn airfoil_state(x: &State, k: usize) -> HgmState {
    HgmState::from_array(&element_states(x, AIRFOIL, k))
}

/// Pose and velocities of a state.
pub fn motion(x: &State) -> Motion {
    Motion {
        pose: Pose::from_dofs(&dofs(x)),
        velocity: Vec3::new(x[VELOCITY], x[VELOCITY + 1], x[VELOCITY + 2]),
        angular_velocity: Vec3::new(x[OMEGA], x[OMEGA + 1], x[OMEGA + 2]),
    }
}

/// The motion of the nacelle frame in state `x`, the platform's being `platform` (the rotor
/// and nacelle move with the deflected tower top, [`FlexibleTower::nacelle_motion`]); the
/// platform's for a rigid tower.
pub fn nacelle_motion(sys: &System, platform: &Motion, x: &State) -> Motion {
    match &sys.tower {
        Some(tower) => {
            let (q, rate) = tower_states(x);
            tower.nacelle_motion(platform, &q, &rate)
        }
        None => *platform,
    }
}

/// The model parameters of one realisation, built once from a scenario.
#[derive(Debug, Clone)]
pub struct System {
    /// Rotor aerodynamics.
    pub rotor: Rotor,
    /// Gravity, densities, depth.
    pub environment: Environment,
    /// Spar geometry (hydrostatics).
    pub spar: Spar,
    /// Morison strips.
    pub morison: Morison,
    /// Mooring lines.
    pub mooring: Mooring,
    /// OC3 additional loads.
    pub additional_loads: AdditionalLoads,
    /// Whole-system mass properties.
    pub structure: MassProperties,
    /// Tower, nacelle and rotor above the tower base.
    pub topside: Topside,
    /// Rotor and generator.
    pub drivetrain: Drivetrain,
    /// Include the gyroscopic moment.
    pub gyroscopic: bool,
    /// Wind shear exponent.
    pub shear_exponent: f64,
    /// The flexible tower, `None` for the rigid one.
    pub tower: Option<FlexibleTower>,
    /// The drivetrain's torsion spring and damper, `None` for the rigid shaft.
    pub torsion: Option<Torsion>,
    /// The flexible blades, `None` for rigid ones.
    pub blades: Option<FlexibleBlades>,
    /// The platform's six DOFs held at rest ([`hold_platform`]).
    pub platform_held: bool,
}

impl System {
    /// The coupled model of a scenario.
    pub fn new(s: &Scenario) -> Self {
        Self {
            rotor: s.rotor.clone(),
            environment: s.environment,
            spar: s.spar.clone(),
            morison: Morison::new(&s.spar, s.morison),
            mooring: s.mooring.clone(),
            additional_loads: s.additional_loads,
            structure: s.structure,
            topside: s.topside,
            drivetrain: s.drivetrain,
            gyroscopic: s.gyroscopic,
            shear_exponent: s.wind.shear_exponent,
            tower: s.tower.clone(),
            torsion: s.torsion,
            blades: s.blades.clone(),
            platform_held: s.platform_held,
        }
    }

    /// The state a run starts from: the scenario's initial platform offset (none when the
    /// platform is held) at rest, rotor at its initial speed and azimuth 0.
    pub fn initial_state(s: &Scenario) -> State {
        let mut x = [0.0; STATE_LEN];
        if !s.platform_held {
            x[..6].copy_from_slice(&s.initial.platform);
        }
        x[ROTOR_SPEED] = s.initial.rotor_speed;
        x
    }
}

/// What is held over a step: the environment and the controller's commands.
#[derive(Debug, Clone, Copy)]
pub struct Inputs<'a> {
    /// Waves and current.
    pub sea: &'a Sea,
    /// The wind: a hub-height record or a full field.
    pub wind: &'a Wind,
    /// Generator torque (high-speed shaft), N·m.
    pub generator_torque: f64,
    /// Collective blade pitch, rad.
    pub pitch: f64,
    /// Rotor held still (parked with the brake on): the rotor-speed DOF is frozen.
    pub rotor_locked: bool,
}

/// Loads and accelerations of the latest evaluation, kept for the output channels.
#[derive(Debug, Clone, Copy, Default)]
pub struct Evaluation {
    /// Free-stream inflow at the evaluation time.
    pub inflow_speed: f64,
    /// PRP acceleration, inertial, m/s².
    pub acceleration: Vec3,
    /// Angular acceleration, inertial, rad/s².
    pub angular_acceleration: Vec3,
    /// Rotor acceleration, rad/s².
    pub rotor_acceleration: f64,
    /// Generator acceleration (low-speed side), rad/s²: the rotor's with a rigid shaft.
    pub generator_acceleration: f64,
    /// Tower modal accelerations, m/s² (zero for the rigid tower).
    pub tower_acceleration: [f64; TOWER_MODES],
    /// Blade modal accelerations, m/s² (zero for rigid blades).
    pub blade_acceleration: [f64; BLADE_COORDINATES],
    /// Blade modal forces `Q − C q̇ − K* q` (N; zero for rigid blades): zero at the blades'
    /// static equilibrium under the evaluation's loads.
    pub blade_forces: [f64; BLADE_COORDINATES],
}

/// Scratch space of the derivative: the load models' buffers, the mooring warm start and
/// the latest evaluation.
#[derive(Debug, Clone)]
pub struct Workspace {
    /// Rotor loads of the latest evaluation.
    pub rotor: RotorLoads,
    /// Mooring loads of the latest evaluation.
    pub mooring: MooringLoads,
    /// Warm start of each line's (H_F, V_F).
    pub warm: Vec<(f64, f64)>,
    /// Accelerations of the latest evaluation.
    pub last: Evaluation,
    /// The dynamic-inflow filter states of the evaluation (empty with the option off).
    pub inflow: Vec<InflowState>,
    /// The unsteady airfoil states of the evaluation (empty with the option off).
    pub airfoil: Vec<HgmState>,
    /// The blade elements' deflections of the evaluation (empty for rigid blades).
    pub deflection: Vec<ElementDeflection>,
}

/// The rotor's blade elements where `on`, else 0: the length of a workspace's aerodynamic
/// states.
fn aero_elements(sys: &System, on: bool) -> usize {
    if on {
        sys.rotor.num_blades * sys.rotor.elements.len()
    } else {
        0
    }
}

/// Whether the unsteady airfoil is on.
fn unsteady_airfoil(sys: &System) -> bool {
    !sys.rotor.unsteady_airfoils.is_empty()
}

impl Workspace {
    /// Buffers sized for a system.
    pub fn new(sys: &System) -> Self {
        Self {
            rotor: RotorLoads::new(&sys.rotor),
            mooring: MooringLoads::new(&sys.mooring),
            warm: vec![(0.0, 0.0); sys.mooring.lines.len()],
            last: Evaluation::default(),
            inflow: vec![InflowState::default(); aero_elements(sys, sys.rotor.dynamic_inflow)],
            airfoil: vec![HgmState::default(); aero_elements(sys, unsteady_airfoil(sys))],
            deflection: vec![
                ElementDeflection::default();
                aero_elements(sys, sys.blades.is_some())
            ],
        }
    }
}

/// Why an evaluation failed.
#[derive(Debug, thiserror::Error)]
pub enum Failure {
    /// A mooring line could not be solved at this position.
    #[error("mooring: {0}")]
    Mooring(#[from] CatenaryError),
    /// The mass matrix is not positive definite, or the orientation is singular.
    #[error("singular mass matrix or orientation")]
    Singular,
    /// A load model returned a NaN or an infinity (named, so the cause of a divergence is the
    /// model that produced it, not the next one to read the poisoned state).
    #[error("{0}: load is not finite (NaN or infinite)")]
    NotFinite(&'static str),
}

/// The load models as [`Failure::NotFinite`] names them.
pub mod load {
    /// Rotor aerodynamics (BEM): the wrench and the shaft torque.
    pub const AERODYNAMIC: &str = "aerodynamic";
    /// Catenary mooring.
    pub const MOORING: &str = "mooring";
    /// Morison strips: the wrench and the added mass.
    pub const MORISON: &str = "Morison";
    /// Hydrostatics of the displaced body.
    pub const HYDROSTATIC: &str = "hydrostatic";
    /// OC3's additional linear damping and stiffness.
    pub const ADDITIONAL: &str = "additional linear";
}

/// `Ok` when every component of `w` is finite, else the named load's failure.
fn finite(load: &'static str, w: &Wrench) -> Result<(), Failure> {
    if w.force.iter().chain(w.moment.iter()).all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Failure::NotFinite(load))
    }
}

/// The time derivative of the state at time t.
pub fn derivative(
    sys: &System,
    inputs: &Inputs,
    t: f64,
    x: &State,
    ws: &mut Workspace,
) -> Result<State, Failure> {
    let m = motion(x);
    let pose = &m.pose;
    let r = &pose.rotation;
    let omega = m.angular_velocity;
    let (q, rate) = tower_states(x);
    let nacelle = nacelle_motion(sys, &m, x);
    let inflow = inputs
        .wind
        .inflow_at(t, sys.shear_exponent, sys.rotor.apex.z);
    let rotor_state = RotorState {
        azimuth: x[AZIMUTH],
        speed: x[ROTOR_SPEED],
        pitch: inputs.pitch,
    };
    let (dynamic_inflow, airfoil) = (sys.rotor.dynamic_inflow, unsteady_airfoil(sys));
    for (k, s) in ws.inflow.iter_mut().enumerate() {
        *s = inflow_state(x, k);
    }
    for (k, s) in ws.airfoil.iter_mut().enumerate() {
        *s = airfoil_state(x, k);
    }
    let (qb, rate_b) = blade_states(x);
    if let Some(blades) = &sys.blades {
        element_deflections(sys, blades, x, inputs.pitch, &mut ws.deflection);
    }
    let states = bem::AeroStates {
        inflow: dynamic_inflow.then_some(ws.inflow.as_slice()),
        airfoil: airfoil.then_some(ws.airfoil.as_slice()),
        deflection: sys.blades.is_some().then_some(ws.deflection.as_slice()),
    };
    bem::rotor_loads_with_states(
        &sys.rotor,
        sys.environment.air_density,
        &inflow,
        &nacelle,
        &rotor_state,
        &states,
        &mut ws.rotor,
    );
    if sys.tower.is_some() {
        // rotor_loads gives the moment about the nacelle frame's origin: move it to the PRP.
        let arm = nacelle.pose.position - pose.position;
        ws.rotor.wrench.moment += arm.cross(&ws.rotor.wrench.force);
    }
    finite(load::AERODYNAMIC, &ws.rotor.wrench)?;
    if !ws.rotor.torque.is_finite() {
        return Err(Failure::NotFinite(load::AERODYNAMIC));
    }
    catenary::mooring_loads(&sys.mooring, pose, &mut ws.warm, &mut ws.mooring)?;
    finite(load::MOORING, &ws.mooring.wrench)?;
    let hydro = morison::morison_loads(&sys.morison, &sys.environment, inputs.sea, &m, t);
    finite(load::MORISON, &hydro.wrench)?;
    if !hydro.added_mass.iter().all(|v| v.is_finite()) {
        return Err(Failure::NotFinite(load::MORISON));
    }
    let buoyancy = hydrostatics::buoyancy(&sys.spar, &sys.environment, pose, 0.0).wrench;
    finite(load::HYDROSTATIC, &buoyancy)?;
    let angles = [x[ANGLES], x[ANGLES + 1], x[ANGLES + 2]];
    let euler_rates = rigid_body::euler_rates(&angles, &omega).ok_or(Failure::Singular)?;
    let platform_dofs = dofs(x);
    let qdot = [
        m.velocity.x,
        m.velocity.y,
        m.velocity.z,
        euler_rates.x,
        euler_rates.y,
        euler_rates.z,
    ];

    let d = &sys.drivetrain;
    let (mut rotor_acceleration, generator_acceleration) = match (inputs.rotor_locked, &sys.torsion)
    {
        (true, _) => (0.0, 0.0),
        (false, None) => {
            let a =
                (ws.rotor.torque - d.gearbox_ratio * inputs.generator_torque) / d.shaft_inertia();
            (a, a)
        }
        (false, Some(k)) => k.accelerations(
            d,
            ws.rotor.torque,
            inputs.generator_torque,
            x[TWIST],
            x[TWIST_RATE],
        ),
    };
    let shaft = nacelle.pose.rotation * sys.rotor.shaft_axis();
    let (momentum, spin_up) = spin(sys, x, rotor_acceleration, generator_acceleration);
    let gyroscopic = if sys.gyroscopic {
        nacelle.angular_velocity.cross(&(shaft * momentum))
    } else {
        Vec3::zeros()
    };
    let shaft_moment = gyroscopic + shaft * spin_up;

    let additional = morison::additional_loads(&sys.additional_loads, &platform_dofs, &qdot);
    finite(load::ADDITIONAL, &additional)?;
    let g = sys.environment.gravity;
    let mut loads = ws.rotor.wrench
        + ws.mooring.wrench
        + hydro.wrench
        + buoyancy
        + additional
        + sys.structure.weight(r, g);
    let inertial = sys.structure.velocity_terms(r, &omega);
    loads.force -= inertial.force;
    loads.moment -= inertial.moment + gyroscopic + shaft * spin_up;
    let mass = sys.structure.mass_matrix(r) + hydro.added_mass;
    let held = sys.platform_held;
    let mut blade_acceleration = [0.0; BLADE_COORDINATES];
    let mut blade_forces = [0.0; BLADE_COORDINATES];
    let (acceleration, angular_acceleration, tower_acceleration) = match (&sys.tower, &sys.blades) {
        (tower, Some(blades)) => {
            let angles = (x[AZIMUTH], inputs.pitch);
            let terms = BladeTerms::new(sys, blades, ws, r, x[ROTOR_SPEED], angles, &qb, &rate_b);
            loads.moment += (r * terms.shift).cross(&Vec3::new(0.0, 0.0, -g));
            let tower_forces = match tower {
                Some(tower) => {
                    let (shift, _) = tower.moments_of(&q);
                    loads.moment += (r * shift).cross(&Vec3::new(0.0, 0.0, -g));
                    let modal = tower.generalised_forces(
                        &ws.rotor.wrench,
                        &shaft_moment,
                        pose,
                        &omega,
                        g,
                        &q,
                    );
                    let restoring = tower.restoring(&q, &rate);
                    std::array::from_fn(|a| modal[a] + restoring[a])
                }
                None => [0.0; TOWER_MODES],
            };
            // The spin equation `J Ω̇ = torque` the shaft's model solved above, now with the
            // edges' inertia on it; the platform keeps that solve's spin-up moment.
            let inertia = match sys.torsion {
                None => d.shaft_inertia(),
                Some(_) => d.rotor_inertia,
            };
            let spin = (!inputs.rotor_locked).then_some((inertia, inertia * rotor_acceleration));
            let system = (tower.as_ref(), blades, &terms);
            let (a, alpha, tower_acceleration, blades_acceleration, spin_up) =
                blade_accelerations(system, &mass, r, &loads, &tower_forces, spin, held)
                    .ok_or(Failure::Singular)?;
            blade_acceleration = blades_acceleration;
            if let Some(spin_up) = spin_up {
                rotor_acceleration = spin_up;
            }
            blade_forces = terms.forces;
            (a, alpha, tower_acceleration)
        }
        (None, None) if held => (Vec3::zeros(), Vec3::zeros(), [0.0; TOWER_MODES]),
        (None, None) => {
            let (a, alpha) = rigid_body::accelerations(&mass, &loads).ok_or(Failure::Singular)?;
            (a, alpha, [0.0; TOWER_MODES])
        }
        (Some(tower), None) => {
            let (shift, _) = tower.moments_of(&q);
            loads.moment += (r * shift).cross(&Vec3::new(0.0, 0.0, -g));
            let modal =
                tower.generalised_forces(&ws.rotor.wrench, &shaft_moment, pose, &omega, g, &q);
            let restoring = tower.restoring(&q, &rate);
            let forces: [f64; TOWER_MODES] = std::array::from_fn(|a| modal[a] + restoring[a]);
            flexible_accelerations(tower, &mass, r, &loads, &forces, held)
                .ok_or(Failure::Singular)?
        }
    };
    ws.last = Evaluation {
        inflow_speed: inflow.hub_speed(),
        acceleration,
        angular_acceleration,
        rotor_acceleration,
        generator_acceleration,
        tower_acceleration,
        blade_acceleration,
        blade_forces,
    };

    let mut dx = [0.0; STATE_LEN];
    dx[..3].copy_from_slice(m.velocity.as_slice());
    dx[ANGLES..ANGLES + 3].copy_from_slice(euler_rates.as_slice());
    dx[VELOCITY..VELOCITY + 3].copy_from_slice(acceleration.as_slice());
    dx[OMEGA..OMEGA + 3].copy_from_slice(angular_acceleration.as_slice());
    dx[AZIMUTH] = if inputs.rotor_locked {
        0.0
    } else {
        x[ROTOR_SPEED]
    };
    dx[ROTOR_SPEED] = rotor_acceleration;
    dx[TWIST] = x[TWIST_RATE];
    dx[TWIST_RATE] = rotor_acceleration - generator_acceleration;
    dx[TOWER..TOWER + TOWER_MODES].copy_from_slice(&rate);
    dx[TOWER_RATE..TOWER_RATE + TOWER_MODES].copy_from_slice(&tower_acceleration);
    dx[BLADE..BLADE + BLADE_COORDINATES].copy_from_slice(&rate_b);
    dx[BLADE_RATE..BLADE_RATE + BLADE_COORDINATES].copy_from_slice(&blade_acceleration);
    if dynamic_inflow {
        inflow_derivative(&sys.rotor, &ws.rotor, &ws.inflow, &mut dx);
    }
    if airfoil {
        airfoil_derivative(&sys.rotor, &ws.rotor, &ws.airfoil, &mut dx);
    }
    Ok(dx)
}

/// One step of the coupled model from (t, x) over dt, `k1` the derivative at (t, x) whose
/// evaluation `ws` holds: classic RK4 ([`rk4::step_from`]) on every state but the unsteady
/// airfoil's, which take the integrating factor of their decay rates at (t, x)
/// ([`rk4::step_from_exponential`], [`airfoil_rates`]), so that the tip's fast HGM states
/// (1/(T_p T_u) ≈ 67 1/s on the NREL 5 MW) set no limit on dt. With the option off, the
/// classic step to the bit.
pub fn step_from(
    sys: &System,
    inputs: &Inputs,
    t: f64,
    dt: f64,
    x: &State,
    k1: &State,
    ws: &mut Workspace,
) -> Result<State, Failure> {
    let rates = airfoil_rates(sys, ws);
    rk4::step_from_exponential(x, k1, t, dt, &rates, |t, x| {
        derivative(sys, inputs, t, x, ws)
    })
}

/// [`step_from`] with its first stage evaluated here.
pub fn step(
    sys: &System,
    inputs: &Inputs,
    t: f64,
    dt: f64,
    x: &State,
    ws: &mut Workspace,
) -> Result<State, Failure> {
    let k1 = derivative(sys, inputs, t, x, ws)?;
    step_from(sys, inputs, t, dt, x, &k1, ws)
}

/// The HGM states' decay rates ([`crate::model::unsteady_airfoil::HgmAirfoil::rates`]) at
/// the elements' α and W of the evaluation `ws` holds, in the [`AIRFOIL`] block of a state
/// that is zero elsewhere (and everywhere with the option off or without unsteady data).
pub fn airfoil_rates(sys: &System, ws: &Workspace) -> State {
    let mut rates = [0.0; STATE_LEN];
    let n = sys.rotor.elements.len();
    for k in 0..ws.airfoil.len() {
        if let Some(foil) = &sys.rotor.unsteady_airfoils[sys.rotor.elements[k % n].polar] {
            let inputs = section_inputs(&sys.rotor, &ws.rotor, k);
            set_element_states(&mut rates, AIRFOIL, k, foil.rates(&inputs));
        }
    }
    rates
}

/// The HGM section inputs of element `k` (blade-major) of `rotor` in `loads`.
fn section_inputs(rotor: &Rotor, loads: &RotorLoads, k: usize) -> SectionInputs {
    let (element, sol) = (
        &rotor.elements[k % rotor.elements.len()],
        &loads.elements[k],
    );
    SectionInputs::rigid(sol.alpha, sol.relative_speed, element.chord)
}

/// Writes into `dx` the derivative of the unsteady airfoil states `states` at the elements'
/// α and W in `loads` ([`crate::model::unsteady_airfoil::HgmAirfoil::derivative`]); zero for
/// the elements whose polar has no unsteady data.
fn airfoil_derivative(rotor: &Rotor, loads: &RotorLoads, states: &[HgmState], dx: &mut State) {
    let n = rotor.elements.len();
    for (k, state) in states.iter().enumerate() {
        if let Some(foil) = &rotor.unsteady_airfoils[rotor.elements[k % n].polar] {
            let inputs = section_inputs(rotor, loads, k);
            set_element_states(dx, AIRFOIL, k, foil.derivative(state, &inputs).to_array());
        }
    }
}

/// Writes into `dx` the derivative of the dynamic-inflow filter states `states` under the
/// quasi-steady induced velocities of `loads` ([`InflowState::derivative`]), with τ₁ of the
/// disc-averaged induction and normal speed and τ₂ at each element's r / R (AeroDyn 15
/// `DBEMT_Mod = 2`; its `spanRatio` is the local radius over the largest, the same ratio for
/// a straight coned blade).
fn inflow_derivative(rotor: &Rotor, loads: &RotorLoads, states: &[InflowState], dx: &mut State) {
    let tau1 = dynamic_inflow::tau1(
        rotor.tip_radius,
        loads.disc_axial_induction,
        loads.disc_normal_speed,
    );
    let n = rotor.elements.len();
    for (k, (state, element)) in states.iter().zip(&loads.elements).enumerate() {
        let tau = TimeConstants::new(tau1, rotor.elements[k % n].r / rotor.tip_radius);
        set_element_states(
            dx,
            INFLOW,
            k,
            state
                .derivative(element.quasi_steady_induced, tau)
                .to_array(),
        );
    }
}

/// State `x` with the aerodynamic states at their equilibrium at (t, x), so that a run in
/// steady conditions starts settled: the dynamic-inflow filter at the quasi-steady BEM's
/// W = W_qs, W_red = (1 − k) W_qs ([`InflowState::steady`], AeroDyn 15 `DBEMT_InitStates`;
/// the quasi-steady solve does not depend on the filter's states, so one evaluation gives
/// it), then the unsteady airfoil at its steady state for each element's α and W with that
/// inflow (`HgmAirfoil::steady_state`, AeroDyn `HGM_Steady`). `x` unchanged with both off.
pub fn settle_aero(sys: &System, inputs: &Inputs, t: f64, x: &State) -> Result<State, Failure> {
    let mut x = *x;
    let mut ws = Workspace::new(sys);
    if sys.rotor.dynamic_inflow {
        derivative(sys, inputs, t, &x, &mut ws)?;
        for (k, element) in ws.rotor.elements.iter().enumerate() {
            set_element_states(
                &mut x,
                INFLOW,
                k,
                InflowState::steady(element.quasi_steady_induced).to_array(),
            );
        }
    }
    if unsteady_airfoil(sys) {
        derivative(sys, inputs, t, &x, &mut ws)?;
        let n = sys.rotor.elements.len();
        for k in 0..ws.rotor.elements.len() {
            if let Some(foil) = &sys.rotor.unsteady_airfoils[sys.rotor.elements[k % n].polar] {
                let steady = foil.steady_state(&section_inputs(&sys.rotor, &ws.rotor, k));
                set_element_states(&mut x, AIRFOIL, k, steady.to_array());
            }
        }
    }
    Ok(x)
}

/// The generator's speed (low-speed side) in state `x`, rad/s: the rotor's less the
/// drivetrain's twist rate (zero for a rigid shaft).
pub fn generator_speed(x: &State) -> f64 {
    x[ROTOR_SPEED] - x[TWIST_RATE]
}

/// The spinning parts' angular momentum about the shaft (N·m·s) in state `x` and its rate
/// (N·m) at the rotor and generator accelerations `rotor`, `generator`: `J_s Ω` and `J_s Ω̇`
/// with `J_s = J_r + N J_g` for a rigid shaft, [`drivetrain::angular_momentum`] of the two
/// speeds with the torsion DOF.
pub fn spin(sys: &System, x: &State, rotor: f64, generator: f64) -> (f64, f64) {
    let d = &sys.drivetrain;
    match sys.torsion {
        None => (d.spin_inertia() * x[ROTOR_SPEED], d.spin_inertia() * rotor),
        Some(_) => (
            drivetrain::angular_momentum(d, x[ROTOR_SPEED], generator_speed(x)),
            drivetrain::angular_momentum(d, rotor, generator),
        ),
    }
}

/// Fixed-point iterations of [`settle_structure`]: the modal loads depend on the deflection only
/// through the rotor's displacement, so each iteration gains about the ratio of the rotor's
/// aerodynamic stiffness to the tower's (< 1e-2); three leave < 1e-6 of the deflection.
const SETTLE_ITERATIONS: usize = 3;

/// State `x` with the tower and the blades deflected statically under the loads of (t, x)
/// at rest (modal rates zero): the tower's `q ← q + K⁻¹ r`, r the modal equations' residual
/// with the evaluation's accelerations ([`FlexibleTower::static_step`]), each blade's
/// `q ← q + K*⁻¹ Q*`, Q* its modal forces net of the elastic ones
/// ([`Evaluation::blade_forces`], K* with the centrifugal and gravity terms). The start of a
/// run, so that the structure does not ring from a release undeflected under the rotor's
/// thrust, its weight and the spin.
pub fn settle_structure(
    sys: &System,
    inputs: &Inputs,
    t: f64,
    x: &State,
    ws: &mut Workspace,
) -> Result<State, Failure> {
    let mut x = *x;
    if sys.tower.is_none() && sys.blades.is_none() {
        return Ok(x);
    }
    x[TOWER_RATE..TOWER_RATE + TOWER_MODES].fill(0.0);
    x[BLADE_RATE..BLADE_RATE + BLADE_COORDINATES].fill(0.0);
    for _ in 0..SETTLE_ITERATIONS {
        derivative(sys, inputs, t, &x, ws)?;
        let to_body = motion(&x).pose.rotation.transpose();
        let last = ws.last;
        if let Some(tower) = &sys.tower {
            let step = tower.static_step(
                &(to_body * last.acceleration),
                &(to_body * last.angular_acceleration),
                &last.tower_acceleration,
            );
            for (a, dq) in step.iter().enumerate() {
                x[TOWER + a] += dq;
            }
        }
        if let Some(blades) = &sys.blades {
            let gravity = to_body * Vec3::new(0.0, 0.0, -sys.environment.gravity);
            let shaft = sys.rotor.shaft_axis();
            for k in 0..blades.num_blades {
                let frame = BladeFrame::new(&sys.rotor, k, x[AZIMUTH], inputs.pitch);
                let mut stiffness =
                    blades.effective_stiffness(&frame, &shaft, x[ROTOR_SPEED], &gravity);
                for (m, on) in blades.enabled.iter().enumerate() {
                    if !on {
                        stiffness[(m, m)] = 1.0;
                    }
                }
                let at = BLADE_MODES * k;
                let residual =
                    nalgebra::Vector3::from_column_slice(&last.blade_forces[at..at + BLADE_MODES]);
                let step = stiffness.lu().solve(&residual).unwrap_or_default();
                for m in 0..BLADE_MODES {
                    x[BLADE + at + m] += step[m];
                }
            }
        }
    }
    Ok(x)
}

/// Solves the platform's six equations and the tower's four together,
/// `[M₆ C; Cᵀ M_q] [a; α; q̈] = [F; M; Q]` with C the coupling of
/// [`FlexibleTower::coupling`] (module docs of [`crate::model::structure::tower`]); with
/// `held` the platform's rows are [`hold_platform`]'s.
fn flexible_accelerations(
    tower: &FlexibleTower,
    platform_mass: &nalgebra::Matrix6<f64>,
    rotation: &crate::model::frame::Mat3,
    loads: &crate::model::frame::Wrench,
    modal: &[f64; TOWER_MODES],
    held: bool,
) -> Option<(Vec3, Vec3, [f64; TOWER_MODES])> {
    let mut mass = nalgebra::SMatrix::<f64, SYSTEM_DOFS, SYSTEM_DOFS>::zeros();
    mass.fixed_view_mut::<6, 6>(0, 0).copy_from(platform_mass);
    put_tower_block(&mut mass, tower, rotation);
    let f = loads.to_array();
    let mut rhs =
        nalgebra::SVector::<f64, SYSTEM_DOFS>::from_fn(
            |i, _| if i < 6 { f[i] } else { modal[i - 6] },
        );
    if held {
        hold_platform(&mut mass, &mut rhs);
    }
    let x = mass.cholesky()?.solve(&rhs);
    Some((
        Vec3::new(x[0], x[1], x[2]),
        Vec3::new(x[3], x[4], x[5]),
        std::array::from_fn(|a| x[6 + a]),
    ))
}

/// Holds the platform (`[model.dofs] platform = false`, ElastoDyn's PtfmSgDOF … PtfmYDOF
/// off): its six rows and columns of `mass` become the identity's and its loads zero, so the
/// solve gives `a = α = 0` and the other DOFs move on a clamped base (the columns multiply
/// the zero accelerations, so clearing them only keeps the matrix symmetric for Cholesky).
fn hold_platform<const N: usize>(
    mass: &mut nalgebra::SMatrix<f64, N, N>,
    rhs: &mut nalgebra::SVector<f64, N>,
) {
    for i in 0..6 {
        mass.row_mut(i).fill(0.0);
        mass.column_mut(i).fill(0.0);
        mass[(i, i)] = 1.0;
        rhs[i] = 0.0;
    }
}

/// Writes the tower's rows and columns (6..10: its coupling with the platform and its
/// generalised mass) into the system mass matrix `mass`.
fn put_tower_block<const N: usize>(
    mass: &mut nalgebra::SMatrix<f64, N, N>,
    tower: &FlexibleTower,
    rotation: &crate::model::frame::Mat3,
) {
    let coupling = tower.coupling(rotation);
    mass.fixed_view_mut::<6, TOWER_MODES>(0, 6)
        .copy_from(&coupling);
    mass.fixed_view_mut::<TOWER_MODES, 6>(6, 0)
        .copy_from(&coupling.transpose());
    mass.fixed_view_mut::<TOWER_MODES, TOWER_MODES>(6, 6)
        .copy_from(&tower.mass);
}

/// Writes each blade element's deflection and its rate (body axes of the rotor's frame) in
/// state `x` into `out` (blade-major, as [`RotorLoads::elements`]).
fn element_deflections(
    sys: &System,
    blades: &FlexibleBlades,
    x: &State,
    pitch: f64,
    out: &mut [ElementDeflection],
) {
    let (q, rate) = blade_states(x);
    let n = sys.rotor.elements.len();
    for k in 0..blades.num_blades {
        let frame = BladeFrame::new(&sys.rotor, k, x[AZIMUTH], pitch);
        let at = BLADE_MODES * k;
        let modes = at..at + BLADE_MODES;
        let offsets = blades.element_deflections(&frame, &q[modes.clone()]);
        let velocities = blades.element_deflections(&frame, &rate[modes]);
        for (d, (offset, velocity)) in out[k * n..(k + 1) * n]
            .iter_mut()
            .zip(offsets.zip(velocities))
        {
            *d = ElementDeflection { offset, velocity };
        }
    }
}

/// The blades' terms of one evaluation (module docs of
/// [`crate::model::structure::blade`]), body axes.
struct BladeTerms {
    /// `S_m` of each blade's modes.
    first: [[Vec3; BLADE_MODES]; MAX_BLADES],
    /// `H_m` about the PRP.
    angular: [[Vec3; BLADE_MODES]; MAX_BLADES],
    /// `G_m`, the coupling to the rotor's spin.
    spin: [[f64; BLADE_MODES]; MAX_BLADES],
    /// `Q_m − C q̇ − K* q`.
    forces: [f64; BLADE_COORDINATES],
    /// `Σ S_m q_m`, the deflected masses' first moment.
    shift: Vec3,
}

impl BladeTerms {
    #[allow(clippy::too_many_arguments)]
    fn new(
        sys: &System,
        blades: &FlexibleBlades,
        ws: &Workspace,
        rotation: &crate::model::frame::Mat3,
        speed: f64,
        (azimuth, pitch): (f64, f64),
        q: &[f64; BLADE_COORDINATES],
        rate: &[f64; BLADE_COORDINATES],
    ) -> Self {
        let gravity = rotation.transpose() * Vec3::new(0.0, 0.0, -sys.environment.gravity);
        let shaft = sys.rotor.shaft_axis();
        let n = sys.rotor.elements.len();
        let (first, angular) = blade_moments(sys, blades, azimuth, pitch);
        let mut out = Self {
            first,
            angular,
            spin: [[0.0; BLADE_MODES]; MAX_BLADES],
            forces: [0.0; BLADE_COORDINATES],
            shift: Vec3::zeros(),
        };
        for k in 0..blades.num_blades {
            let frame = BladeFrame::new(&sys.rotor, k, azimuth, pitch);
            let at = BLADE_MODES * k;
            let modes = at..at + BLADE_MODES;
            let elements = ws.rotor.elements[k * n..(k + 1) * n]
                .iter()
                .zip(&sys.rotor.elements)
                .map(|(sol, e)| ([sol.normal_force, sol.tangential_force], e.dr));
            out.spin[k] = blades.spin_coupling(&frame, &shaft);
            let forces = blades.generalised_forces(
                &frame,
                &shaft,
                &gravity,
                speed,
                elements,
                pitch,
                &q[modes.clone()],
                &rate[modes],
            );
            out.forces[at..at + BLADE_MODES].copy_from_slice(&forces);
            for m in 0..BLADE_MODES {
                out.shift += out.first[k][m] * q[at + m];
            }
        }
        out
    }
}

/// `S_m` and `H_m` of every blade slot's modes.
type BladeMoments = (
    [[Vec3; BLADE_MODES]; MAX_BLADES],
    [[Vec3; BLADE_MODES]; MAX_BLADES],
);

/// `S_m` and `H_m` (body axes, about the PRP) of every blade's modes at rotor azimuth
/// `azimuth` and pitch `pitch`; zero for the slots beyond the rotor's blades.
fn blade_moments(sys: &System, blades: &FlexibleBlades, azimuth: f64, pitch: f64) -> BladeMoments {
    let zero = [Vec3::zeros(); BLADE_MODES];
    let (mut first, mut angular) = ([zero; MAX_BLADES], [zero; MAX_BLADES]);
    for k in 0..blades.num_blades {
        let frame = BladeFrame::new(&sys.rotor, k, azimuth, pitch);
        first[k] = blades.first_moments(&frame);
        angular[k] = blades.angular_moments(&frame, &sys.rotor.apex);
    }
    (first, angular)
}

/// The mass matrix over the platform's six DOFs, the tower's four and the blades' nine:
/// [`flexible_accelerations`]'s matrix with the blades' block `M`, their coupling
/// `[R S; R H]` to the platform and `t_a·S + ω_a·(H − top × S)` to the tower (module docs
/// of [`crate::model::structure::blade`]); a rigid tower's rows and those of the blade slots
/// beyond the rotor's blades are the identity.
fn flexible_mass(
    (tower, blades, (first, angular)): (Option<&FlexibleTower>, &FlexibleBlades, &BladeMoments),
    platform_mass: &nalgebra::Matrix6<f64>,
    rotation: &crate::model::frame::Mat3,
) -> nalgebra::SMatrix<f64, FLEXIBLE_DOFS, FLEXIBLE_DOFS> {
    let mut mass = nalgebra::SMatrix::<f64, FLEXIBLE_DOFS, FLEXIBLE_DOFS>::identity();
    mass.fixed_view_mut::<6, 6>(0, 0).copy_from(platform_mass);
    if let Some(tower) = tower {
        put_tower_block(&mut mass, tower, rotation);
    }
    for k in 0..blades.num_blades {
        let at = SYSTEM_DOFS + BLADE_MODES * k;
        mass.fixed_view_mut::<BLADE_MODES, BLADE_MODES>(at, at)
            .copy_from(&blades.mass);
        for m in 0..BLADE_MODES {
            let (s, h) = (first[k][m], angular[k][m]);
            let (rs, rh) = (rotation * s, rotation * h);
            let c = at + m;
            for i in 0..3 {
                mass[(i, c)] = rs[i];
                mass[(c, i)] = rs[i];
                mass[(3 + i, c)] = rh[i];
                mass[(c, 3 + i)] = rh[i];
            }
            if let Some(tower) = tower {
                for a in 0..TOWER_MODES {
                    let w = tower.top_rotation[a];
                    let w = w - blades.shaft * blades.shaft.dot(&w);
                    let v = tower.top_translation[a].dot(&s) + w.dot(&(h - tower.top.cross(&s)));
                    mass[(6 + a, c)] = v;
                    mass[(c, 6 + a)] = v;
                }
            }
        }
    }
    mass
}

/// The mass matrix of the coupled model with its blade DOFs at rotor azimuth `azimuth` and
/// pitch `pitch`, the platform's (added mass included) `platform_mass` at `rotation`:
/// [`FLEXIBLE_DOFS`] rows, platform, tower, blades (blade-major); `None` without blade DOFs.
pub fn flexible_mass_matrix(
    sys: &System,
    platform_mass: &nalgebra::Matrix6<f64>,
    rotation: &crate::model::frame::Mat3,
    (azimuth, pitch): (f64, f64),
) -> Option<nalgebra::SMatrix<f64, FLEXIBLE_DOFS, FLEXIBLE_DOFS>> {
    let blades = sys.blades.as_ref()?;
    let moments = blade_moments(sys, blades, azimuth, pitch);
    let parts = (sys.tower.as_ref(), blades, &moments);
    Some(flexible_mass(parts, platform_mass, rotation))
}

/// DOFs of [`blade_accelerations`]' solve: [`FLEXIBLE_DOFS`] and the rotor's spin.
const SPIN_DOFS: usize = FLEXIBLE_DOFS + 1;

/// The accelerations of [`blade_accelerations`]: the PRP's, its angular one, the tower's and
/// the blades' modal ones and the rotor's (`None` when it is locked).
type Accelerations = (
    Vec3,
    Vec3,
    [f64; TOWER_MODES],
    [f64; BLADE_COORDINATES],
    Option<f64>,
);

/// Solves the platform's six equations, the tower's four, the blades' nine and, with `spin`
/// (`(J, J Ω̇)` of the shaft's equation without the blades, `None` with the rotor locked),
/// the rotor's spin together: [`flexible_mass`] bordered by the row `[0 … G … J]`, with the
/// tower top's turn about the shaft in the spin's and the blades' rows when both the tower
/// and the spin are there; with `held` the platform's rows are [`hold_platform`]'s.
fn blade_accelerations(
    (tower, blades, terms): (Option<&FlexibleTower>, &FlexibleBlades, &BladeTerms),
    platform_mass: &nalgebra::Matrix6<f64>,
    rotation: &crate::model::frame::Mat3,
    loads: &crate::model::frame::Wrench,
    tower_forces: &[f64; TOWER_MODES],
    spin: Option<(f64, f64)>,
    held: bool,
) -> Option<Accelerations> {
    let moments = (terms.first, terms.angular);
    let inner = flexible_mass((tower, blades, &moments), platform_mass, rotation);
    let mut mass = nalgebra::SMatrix::<f64, SPIN_DOFS, SPIN_DOFS>::identity();
    mass.fixed_view_mut::<FLEXIBLE_DOFS, FLEXIBLE_DOFS>(0, 0)
        .copy_from(&inner);
    let (inertia, torque) = spin.unwrap_or((1.0, 0.0));
    mass[(FLEXIBLE_DOFS, FLEXIBLE_DOFS)] = inertia;
    if spin.is_some() {
        for k in 0..blades.num_blades {
            for m in 0..BLADE_MODES {
                let c = SYSTEM_DOFS + BLADE_MODES * k + m;
                mass[(c, FLEXIBLE_DOFS)] = terms.spin[k][m];
                mass[(FLEXIBLE_DOFS, c)] = terms.spin[k][m];
            }
        }
    }
    // The rotor's spin Ω is relative to the nacelle, which the tower top turns about the
    // shaft d at `w_a q̇_a` (`w_a = d·ω_a`): the spin's and the edges' inertia act on the
    // absolute `Ω̇ + w_a q̈_a`, in the spin row `J (Ω̇ + w q̈) + G q̈_b` and in each blade row
    // `G_m (Ω̇ + w q̈)`. The Lagrangian's tower rows would gain the symmetric
    // `w_a (J (Ω̇ + w q̈) + G q̈_b)`, which the spin row equates to the shaft's torque: the
    // tower keeps that torque's reaction as a load instead (`m_shaft` of tower.rs), so these
    // rows alone carry the coupling and the matrix, no longer symmetric, is solved by LU.
    // Without it the rotor's polar inertia (3.9e7 kg·m² on the NREL 5 MW) never follows the
    // tower top's roll, and the onshore tower SS1 is 3.1 % above TP-500-38060 Table 9-1
    // (tests/onshore_modes.rs). Still left out: with the rotor locked (no spin row) the
    // parked rotor's polar inertia about the shaft does not follow the tower top, nor does
    // the spin see it in the tower-only solve ([`flexible_accelerations`], the GPU's too).
    let tower_spin = match (spin, tower) {
        (Some(_), Some(tower)) => Some(tower),
        _ => None,
    };
    if let Some(tower) = tower_spin {
        for a in 0..TOWER_MODES {
            let w = blades.shaft.dot(&tower.top_rotation[a]);
            mass[(FLEXIBLE_DOFS, 6 + a)] = inertia * w;
            for k in 0..blades.num_blades {
                for m in 0..BLADE_MODES {
                    let c = SYSTEM_DOFS + BLADE_MODES * k + m;
                    mass[(c, 6 + a)] += terms.spin[k][m] * w;
                }
            }
        }
    }
    let f = loads.to_array();
    let mut rhs = nalgebra::SVector::<f64, SPIN_DOFS>::from_fn(|i, _| match i {
        0..6 => f[i],
        6..SYSTEM_DOFS => tower_forces[i - 6],
        FLEXIBLE_DOFS => torque,
        _ => terms.forces[i - SYSTEM_DOFS],
    });
    if held {
        hold_platform(&mut mass, &mut rhs);
    }
    let x = match tower_spin {
        Some(_) => mass.lu().solve(&rhs)?,
        None => mass.cholesky()?.solve(&rhs),
    };
    Some((
        Vec3::new(x[0], x[1], x[2]),
        Vec3::new(x[3], x[4], x[5]),
        std::array::from_fn(|a| x[6 + a]),
        std::array::from_fn(|a| x[SYSTEM_DOFS + a]),
        spin.map(|_| x[FLEXIBLE_DOFS]),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::wind::WindSeries;
    use std::path::Path;

    fn oc3() -> Scenario {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/oc3_hywind.toml");
        crate::scenario::load(&path, &[]).expect("the default scenario loads")
    }

    /// The failure of one evaluation at rest with the given sea and wind.
    fn failure(s: &Scenario, sea: &Sea, wind: &Wind) -> Option<String> {
        let sys = System::new(s);
        let mut ws = Workspace::new(&sys);
        let inputs = Inputs {
            sea,
            wind,
            generator_torque: 0.0,
            pitch: 0.0,
            rotor_locked: false,
        };
        let x = System::initial_state(s);
        derivative(&sys, &inputs, 0.0, &x, &mut ws)
            .err()
            .map(|e| e.to_string())
    }

    #[test]
    fn a_nan_load_is_named_by_its_model() {
        let s = oc3();
        let (env, current) = (s.environment, s.current);
        let wind = Wind::Hub(WindSeries::steady(8.0));
        let sea = Sea::regular(6.0, 10.0, 0.0, env.water_depth, env.gravity, current);
        // The same evaluation with finite inputs succeeds, so the failures below are the NaNs'.
        assert_eq!(failure(&s, &sea, &wind), None);
        // Rebuilt through `Sea::new`, which derives the per-sea constants from the components.
        let mut components = sea.components.clone();
        components[0].amplitude = f64::NAN;
        let sea = Sea::new(env.water_depth, env.gravity, components, current);
        let cause = failure(&s, &sea, &wind).expect("a NaN wave fails");
        assert!(cause.starts_with("Morison: load is not finite"), "{cause}");
        let still = Sea::still(env.water_depth, env.gravity);
        let cause =
            failure(&s, &still, &Wind::Hub(WindSeries::steady(f64::NAN))).expect("NaN wind fails");
        assert!(
            cause.starts_with("aerodynamic: load is not finite"),
            "{cause}"
        );
    }
}
