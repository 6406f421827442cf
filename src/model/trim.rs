//! The trimmed initial condition: the steady operating point at the realisation's mean hub
//! wind, so that a run starts in equilibrium instead of decaying toward it (DESIGN.md
//! decision 8).
//!
//! The operating point is the state in which every derivative of the coupled model
//! ([`coupled::derivative`]) vanishes with the platform at rest and the controller at its own
//! steady state, in steady wind (the scenario's mean speed and shear) and still water with the
//! scenario's current:
//! - **rotor** (at a given platform pose): the controller's steady state has zero speed error
//!   or a saturated pitch integrator. Below rated the pitch sits at its minimum (the integrator
//!   is clamped there by the negative speed error) and the rotor speed solves
//!   `Q_aero(Ω, θ_min) = N T_law(NΩ)`, the torque law of regions 1–2½ (TP-500-38060 §7.1);
//!   above rated the PI loop holds the reference speed (`NΩ = ω_ref`, integral action) and the
//!   pitch solves `Q_aero(Ω_ref, θ) = N T_law(ω_ref)` (region 3, §7.2). `Q_aero` is the BEM
//!   torque of the tilted rotor at the platform's pose, with the displaced blades in the
//!   sheared wind. Shear and tilt leave a B-per-revolution ripple in the rotor totals (the
//!   once-per-revolution terms cancel, see [`crate::model::bem::steady`]); every load is
//!   therefore the mean over [`AZIMUTHS`] azimuths spread evenly over one blade passage
//!   (2π/B), which cancels the ripple's first three harmonics ([`TOWER_AZIMUTHS`] with the
//!   tower's influence on, whose dip at the tower passage is narrow). At azimuth 0 alone the thrust
//!   sits at the top of the ripple, 0.1–0.3 % above a run's mean. Each root is
//!   bracketed by scanning from the reference speed downward (or from the minimum pitch
//!   upward), which picks the stable root next to the controller's operating range, and
//!   refined by the Illinois method to [`SPEED_TOLERANCE`] / [`PITCH_TOLERANCE`]. Each
//!   evaluation of the platform residual below re-trims the rotor from the previous root
//!   (a narrow bracket around it, [`WARM_WIDTHS`]); the reported point is solved cold at the
//!   final pose and must meet the platform tolerances too;
//! - **platform**: the six static equations `F(q) = 0`, the net force and moment about the
//!   PRP of the rotor (trimmed at q), mooring, buoyancy, Morison current drag, OC3's yaw
//!   spring and gravity, recovered from the model's own accelerations at rest as
//!   `F = (M + A) [a; α]`, so no load is assembled twice. Newton's method with a
//!   forward-difference Jacobian of that exact residual (steps
//!   [`TRANSLATION_STEP`], [`ROTATION_STEP`], as the mooring stiffness of
//!   `fowt mooring --stiffness`) taken with the rotor's speed and pitch held: the Jacobian is
//!   the static stiffness (mooring, hydrostatic and gravity restoring, yaw spring, and the
//!   change of the rotor's loads with the pose), less the change the rotor's re-trim adds:
//!   that costs iterations (2–7 for the OC3 trims from 0 to 30 m/s instead of 2–4) but no
//!   re-trims in the differences, half the time overall; with a backtracking line search. The residual re-trims the rotor at every
//!   evaluation, so the converged point is the rotor ↔ platform fixed point by construction.
//!   Newton stops when every force is below [`FORCE_TOLERANCE`] and every moment below
//!   [`MOMENT_TOLERANCE`];
//! - **controller**: [`ControllerState::initial`] at the trimmed generator speed and pitch:
//!   the filter holds the speed, the integrator the value for which the PI law outputs the
//!   trimmed pitch at zero speed error (below rated: the lower clamp), the torque command the
//!   law's demand.
//!
//! No wind (a parked rotor, as in free decay): the rotor stands still at the minimum pitch
//! with zero generator torque (the controller's steady state at zero speed) and the platform
//! is in equilibrium on its own. Waves are left out: their mean load (drift) is not part of
//! the model, so the trim of a realisation in waves is its still-water trim.

use crate::model::catenary::{ROTATION_STEP, TRANSLATION_STEP};
use crate::model::controller::{ControllerState, TorqueLaw};
use crate::model::coupled::{
    self, AZIMUTH, Failure, Inputs, ROTOR_SPEED, STATE_LEN, State, System,
};
use crate::model::morison;
use crate::model::waves::Sea;
use crate::model::wind::{Wind, WindSeries};
use crate::scenario::Scenario;
use crate::scenario::schema::InitialMode;
use nalgebra::{Matrix6, Vector6};
use std::f64::consts::PI;

/// Largest residual force of the platform's static equilibrium, N: 1 N is 2.5 µm of surge
/// against the OC3 mooring's 41 kN/m and 10⁻⁶ of the rated thrust.
pub const FORCE_TOLERANCE: f64 = 1.0;
/// Largest residual moment about the PRP, N·m: 10 N·m is 10⁻⁸ rad of pitch against the
/// ≈ 10⁹ N·m/rad restoring, 10⁻⁷ rad of yaw against the 9.8·10⁷ N·m/rad yaw spring.
pub const MOMENT_TOLERANCE: f64 = 10.0;
/// Bracket width at which the rotor speed is accepted, rad/s (10⁻¹⁰ of rated).
pub const SPEED_TOLERANCE: f64 = 1e-10;
/// Bracket width at which the blade pitch is accepted, rad.
pub const PITCH_TOLERANCE: f64 = 1e-10;
/// Newton iterations allowed; from the undisplaced platform the OC3 trims need 2–7.
const MAX_NEWTON: usize = 30;
/// Step halvings of the line search before a Newton iteration gives up.
const MAX_HALVINGS: usize = 12;
/// Rotor speeds tried below the reference speed to bracket the region 2 root: steps of
/// 2.5 % of it down to standstill.
const SPEED_SCAN: usize = 40;
/// Azimuths per blade passage over which the loads are averaged (module docs).
pub const AZIMUTHS: usize = 4;
/// The same with the tower's influence on the blades (`model.aero.tower_potential`,
/// `tower_shadow`): the deficit at the tower passage spans ≈ 20° of azimuth at the tip and
/// ≈ 60° at the root (a few tower radii to either side at the rotor's distance upwind), a
/// dip four points per 120° miss or over-weight (5.6e-3 of the torque at rated); 5° steps
/// resolve it to 1.1e-5 (tests/tower_influence.rs).
pub const TOWER_AZIMUTHS: usize = 24;

/// Azimuths per blade passage for `rotor`: [`TOWER_AZIMUTHS`] with the tower's influence on,
/// else [`AZIMUTHS`].
pub fn azimuths(rotor: &crate::model::bem::Rotor) -> usize {
    let models = rotor.tower.models;
    if models.potential || models.shadow {
        TOWER_AZIMUTHS
    } else {
        AZIMUTHS
    }
}
/// Half-widths of the warm-start brackets around the previous rotor root, in scan steps: a
/// Newton or difference step moves the root by ≲ 10⁻³ of a step.
const WARM_WIDTHS: [f64; 3] = [1e-3, 1e-2, 1e-1];
/// Evaluations the Illinois root finder may take; from a scan bracket it needs ≈ 8.
const MAX_ROOT_ITERATIONS: usize = 100;
/// Pitch step of the scan that brackets the region 3 root, rad (1°).
const PITCH_SCAN_STEP: f64 = PI / 180.0;

/// Which steady state the controller is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Region {
    /// No wind: the rotor stands still.
    Parked,
    /// Below rated: minimum pitch, the torque law sets the speed (regions 1–2½; below
    /// cut-in the generator gives no torque and the rotor idles where the aerodynamic torque
    /// vanishes).
    TorqueLaw,
    /// Above rated: the pitch holds the reference speed (region 3).
    PitchControl,
}

impl Region {
    /// The name `fowt trim` prints.
    pub fn name(self) -> &'static str {
        match self {
            Region::Parked => "parked",
            Region::TorqueLaw => "torque_law",
            Region::PitchControl => "pitch_control",
        }
    }
}

/// The steady operating point of a scenario (SI units, radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// Mean hub-height wind speed, m/s.
    pub wind_speed: f64,
    /// The controller's region.
    pub region: Region,
    /// Rotor speed, rad/s.
    pub rotor_speed: f64,
    /// Collective blade pitch, rad.
    pub pitch: f64,
    /// Generator torque (high-speed shaft), N·m.
    pub generator_torque: f64,
    /// Aerodynamic thrust along the shaft, N.
    pub thrust: f64,
    /// Aerodynamic torque about the shaft, N·m.
    pub aero_torque: f64,
    /// Platform surge, sway, heave (m), roll, pitch, yaw (rad).
    pub platform: [f64; 6],
    /// The state a run starts from: the platform at rest in `platform`, azimuth 0, the rotor
    /// at `rotor_speed`.
    pub state: State,
    /// The controller's internal states at the operating point.
    pub controller: ControllerState,
    /// Net static force (N) and moment (N·m) left on the platform, inertial axes.
    pub residual: [f64; 6],
    /// Newton iterations taken.
    pub iterations: usize,
}

/// Why no operating point was found.
#[derive(Debug, thiserror::Error)]
pub enum TrimError {
    /// A load model failed at a platform pose.
    #[error("the loads cannot be evaluated at platform offset {dofs:?} (m, rad): {source}")]
    Loads {
        /// The pose tried.
        dofs: [f64; 6],
        /// The failure.
        source: Failure,
    },
    /// Below rated, no rotor speed balances the torque law.
    #[error(
        "wind.speed = {wind} m/s: no rotor speed below the reference speed balances the \
         aerodynamic torque against the torque law (the rotor does not start)"
    )]
    NoRotorSpeed {
        /// Mean hub wind, m/s.
        wind: f64,
    },
    /// Above rated, even the maximum pitch leaves too much aerodynamic torque.
    #[error(
        "wind.speed = {wind} m/s: even at the maximum pitch the aerodynamic torque exceeds \
         the rated torque, so no pitch holds the reference speed"
    )]
    PitchLimit {
        /// Mean hub wind, m/s.
        wind: f64,
    },
    /// Newton did not reach the tolerances.
    #[error(
        "platform equilibrium not found in {iterations} Newton iterations: residual \
         {residual:?} (N, N·m) at offset {dofs:?} (m, rad)"
    )]
    NotConverged {
        /// Iterations taken.
        iterations: usize,
        /// The last residual.
        residual: [f64; 6],
        /// The last pose.
        dofs: [f64; 6],
    },
}

/// The trimmed operating point of a scenario at its mean wind speed (module docs).
pub fn operating_point(s: &Scenario) -> Result<OperatingPoint, TrimError> {
    let mut trim = Trim::new(s);
    let (platform, iterations) = trim.equilibrium()?;
    trim.last = None;
    let (residual, rotor) = trim.residual(&platform)?;
    if !converged(&residual) {
        return Err(TrimError::NotConverged {
            iterations,
            residual,
            dofs: platform,
        });
    }
    let state = rest_state(&platform, rotor.speed);
    let n = s.drivetrain.gearbox_ratio;
    Ok(OperatingPoint {
        wind_speed: s.wind.speed,
        region: rotor.region,
        rotor_speed: rotor.speed,
        pitch: rotor.pitch,
        generator_torque: rotor.torque,
        thrust: rotor.thrust,
        aero_torque: rotor.aero_torque,
        platform,
        state,
        controller: ControllerState::initial(&s.controller, n * rotor.speed, rotor.pitch),
        residual,
        iterations,
    })
}

/// The state and controller state a run of `s` starts from, as `initial.mode` says: `given`
/// is the scenario's explicit `[initial]` values (the platform at rest at `initial.platform`,
/// the rotor at `initial.rotor_speed`, the controller initialised at that speed and
/// `initial.pitch`); `trim` is [`operating_point`].
///
/// A flexible tower and flexible blades start deflected statically under the loads of that state in the mean
/// wind and still water ([`coupled::settle_structure`]); the aerodynamic states (dynamic inflow,
/// unsteady airfoil) start at their equilibrium there ([`coupled::settle_aero`], before and
/// after the tower's deflection, which moves the elements).
pub fn initial_conditions(s: &Scenario) -> Result<(State, ControllerState), TrimError> {
    let (x, c) = match s.initial.mode {
        InitialMode::Given => {
            let x = System::initial_state(s);
            let generator_speed = s.drivetrain.gearbox_ratio * x[ROTOR_SPEED];
            let c = ControllerState::initial(&s.controller, generator_speed, s.initial.pitch);
            (x, c)
        }
        InitialMode::Trim => operating_point(s).map(|p| (p.state, p.controller))?,
    };
    let mut x = x;
    if let Some(k) = &s.torsion {
        // At rest in the drivetrain the shaft carries the generator's torque: K δ = N T_gen.
        x[coupled::TWIST] = s.drivetrain.gearbox_ratio * c.torque / k.spring;
    }
    let aero = s.rotor.dynamic_inflow || !s.rotor.unsteady_airfoils.is_empty();
    if s.tower.is_none() && s.blades.is_none() && !aero {
        return Ok((x, c));
    }
    let sys = System::new(s);
    let env = &s.environment;
    let sea = Sea::new(env.water_depth, env.gravity, Vec::new(), s.current);
    let wind = Wind::Hub(WindSeries::steady(s.wind.speed));
    let inputs = Inputs {
        sea: &sea,
        wind: &wind,
        generator_torque: c.torque,
        pitch: c.pitch,
        rotor_locked: false,
    };
    let loads = |source| TrimError::Loads {
        dofs: coupled::dofs(&x),
        source,
    };
    let settled = coupled::settle_aero(&sys, &inputs, 0.0, &x).map_err(loads)?;
    let mut ws = coupled::Workspace::new(&sys);
    let settled =
        coupled::settle_structure(&sys, &inputs, 0.0, &settled, &mut ws).map_err(loads)?;
    let settled = coupled::settle_aero(&sys, &inputs, 0.0, &settled).map_err(loads)?;
    Ok((settled, c))
}

/// The platform at rest at `q`, azimuth 0, rotor at `speed`.
fn rest_state(q: &[f64; 6], speed: f64) -> State {
    let mut x = [0.0; STATE_LEN];
    x[..6].copy_from_slice(q);
    x[ROTOR_SPEED] = speed;
    x
}

/// A rotor operating point: speed (rad/s), pitch (rad), generator torque (N·m).
#[derive(Debug, Clone, Copy)]
struct RotorPoint {
    region: Region,
    speed: f64,
    pitch: f64,
    torque: f64,
    /// Aerodynamic thrust and torque there (once evaluated), N and N·m.
    thrust: f64,
    aero_torque: f64,
}

/// The model in steady wind and still water, with the buffers its evaluations reuse.
struct Trim<'a> {
    s: &'a Scenario,
    sys: System,
    sea: Sea,
    wind: Wind,
    law: TorqueLaw,
    ws: coupled::Workspace,
    /// The rotor point of the latest evaluation (warm start).
    last: Option<RotorPoint>,
}

impl<'a> Trim<'a> {
    fn new(s: &'a Scenario) -> Self {
        // The platform's equilibrium is the rigid model's: the tower's deflection moves the
        // centre of mass by centimetres, and the tower is settled after
        // ([`initial_conditions`]); the drivetrain's steady twist does not change the rotor's
        // balance of torques. The operating point is the quasi-steady BEM's with the static
        // polars: dynamic inflow filters the induction towards it, the unsteady airfoil's
        // steady state is the static polar, and their states start settled there
        // ([`initial_conditions`]).
        let mut sys = System {
            tower: None,
            torsion: None,
            ..System::new(s)
        };
        sys.rotor.dynamic_inflow = false;
        sys.rotor.unsteady_airfoils.clear();
        let env = &s.environment;
        Self {
            s,
            sea: Sea::new(env.water_depth, env.gravity, Vec::new(), s.current),
            wind: Wind::Hub(WindSeries::steady(s.wind.speed)),
            law: s.controller.torque_law(),
            ws: coupled::Workspace::new(&sys),
            last: None,
            sys,
        }
    }

    /// The derivative at rest at `q` with the rotor at `speed` and `pitch`, the generator at
    /// the torque its law demands there, and the rotor's thrust and torque, each the mean over
    /// [`azimuths`] azimuths of one blade passage.
    fn derivative(
        &mut self,
        q: &[f64; 6],
        speed: f64,
        pitch: f64,
    ) -> Result<(State, f64, f64), TrimError> {
        let generator_speed = self.sys.drivetrain.gearbox_ratio * speed;
        let inputs = Inputs {
            sea: &self.sea,
            wind: &self.wind,
            generator_torque: self
                .s
                .controller
                .torque_demand(&self.law, generator_speed, pitch),
            pitch,
            rotor_locked: false,
        };
        let mut x = rest_state(q, speed);
        let passage = 2.0 * PI / self.sys.rotor.num_blades as f64;
        let (mut mean, mut thrust, mut torque) = ([0.0; STATE_LEN], 0.0, 0.0);
        let azimuths = azimuths(&self.sys.rotor);
        let share = 1.0 / azimuths as f64;
        let loads = |source| TrimError::Loads { dofs: *q, source };
        for k in 0..azimuths {
            x[AZIMUTH] = passage * k as f64 * share;
            // Flexible blades bend ≈ 5 m at rated, which takes ≈ 3 % of the torque: the
            // balance is the deflected rotor's, as the run starts from it.
            let at = match self.sys.blades {
                Some(_) => coupled::settle_structure(&self.sys, &inputs, 0.0, &x, &mut self.ws)
                    .map_err(loads)?,
                None => x,
            };
            let dx =
                coupled::derivative(&self.sys, &inputs, 0.0, &at, &mut self.ws).map_err(loads)?;
            for (m, d) in mean.iter_mut().zip(dx) {
                *m += share * d;
            }
            thrust += share * self.ws.rotor.thrust;
            torque += share * self.ws.rotor.torque;
        }
        Ok((mean, thrust, torque))
    }

    /// Rotor acceleration at rest at `q` (the sign of the torque balance), rad/s²: the steady
    /// shaft's `(Q_aero − N T_gen) / J_shaft` with the passage-mean aerodynamic torque. Not the
    /// evaluation's Ω̇: with the flexible blades the spin is solved with the blades' modes, and
    /// blades at rest undeflected accelerate, whose reaction on the shaft has no place in a
    /// steady state (it put the trimmed rotor at 7.1 rpm at 11.4 m/s).
    fn spin_up(&mut self, q: &[f64; 6], speed: f64, pitch: f64) -> Result<f64, TrimError> {
        let (_, _, torque) = self.derivative(q, speed, pitch)?;
        let d = &self.sys.drivetrain;
        let generator = self
            .s
            .controller
            .torque_demand(&self.law, d.gearbox_ratio * speed, pitch);
        Ok((torque - d.gearbox_ratio * generator) / d.spin_inertia())
    }

    /// The controller's steady state with the platform at `q` (module docs), warm-started
    /// from the previous evaluation's.
    fn rotor(&mut self, q: &[f64; 6]) -> Result<RotorPoint, TrimError> {
        let point = if self.s.wind.speed == 0.0 {
            self.point(Region::Parked, 0.0)
        } else {
            match self.last {
                Some(last) => match self.rotor_near(q, &last)? {
                    Some(point) => point,
                    None => self.rotor_cold(q)?,
                },
                None => self.rotor_cold(q)?,
            }
        };
        self.last = Some(point);
        Ok(point)
    }

    /// The operating point of a region where its unknown (module docs) is `x`.
    fn point(&self, region: Region, x: f64) -> RotorPoint {
        let p = &self.s.controller;
        let n = self.sys.drivetrain.gearbox_ratio;
        let (speed, pitch) = match region {
            Region::Parked => (0.0, p.min_pitch),
            Region::TorqueLaw => (x, p.min_pitch),
            Region::PitchControl => (p.reference_speed / n, x),
        };
        RotorPoint {
            region,
            speed,
            pitch,
            torque: p.torque_demand(&self.law, n * speed, pitch),
            thrust: 0.0,
            aero_torque: 0.0,
        }
    }

    /// The rotor acceleration at `q` in `region` with its unknown at `x`: positive below the
    /// root, negative above it.
    fn balance(&mut self, q: &[f64; 6], region: Region, x: f64) -> Result<f64, TrimError> {
        let point = self.point(region, x);
        self.spin_up(q, point.speed, point.pitch)
    }

    /// The root of [`Trim::balance`] on the bracket `(x, balance)` pair `low`, `high`.
    fn refine(
        &mut self,
        q: &[f64; 6],
        region: Region,
        low: (f64, f64),
        high: (f64, f64),
    ) -> Result<RotorPoint, TrimError> {
        let tolerance = match region {
            Region::PitchControl => PITCH_TOLERANCE,
            _ => SPEED_TOLERANCE,
        };
        let f = |t: &mut Self, x| t.balance(q, region, x);
        let x = illinois(self, f, low, high, tolerance)?;
        Ok(self.point(region, x))
    }

    /// The root next to `last` in its region: the first bracket `last ± w` of
    /// [`WARM_WIDTHS`] (times the region's scan step) inside the region's range that shows
    /// the root's sign change; `None` when none does (then the cold solve decides).
    fn rotor_near(
        &mut self,
        q: &[f64; 6],
        last: &RotorPoint,
    ) -> Result<Option<RotorPoint>, TrimError> {
        let p = self.s.controller;
        let reference = p.reference_speed / self.sys.drivetrain.gearbox_ratio;
        let (x, step, range) = match last.region {
            Region::Parked => return Ok(None),
            Region::TorqueLaw => (last.speed, reference / SPEED_SCAN as f64, (0.0, reference)),
            Region::PitchControl => (last.pitch, PITCH_SCAN_STEP, (p.min_pitch, p.max_pitch)),
        };
        for w in WARM_WIDTHS {
            let (lo, hi) = ((x - w * step).max(range.0), (x + w * step).min(range.1));
            let low = (lo, self.balance(q, last.region, lo)?);
            let high = (hi, self.balance(q, last.region, hi)?);
            if low.1 > 0.0 && high.1 <= 0.0 && !(last.region == Region::TorqueLaw && hi == range.1)
            {
                return self.refine(q, last.region, low, high).map(Some);
            }
        }
        Ok(None)
    }

    /// The controller's steady state at `q` from scratch: the region from the torque balance
    /// at the reference speed and minimum pitch, then the scan that brackets the stable root.
    fn rotor_cold(&mut self, q: &[f64; 6]) -> Result<RotorPoint, TrimError> {
        let p = self.s.controller;
        let wind = self.s.wind.speed;
        let reference = p.reference_speed / self.sys.drivetrain.gearbox_ratio;
        let region = Region::TorqueLaw;
        let at_reference = (reference, self.balance(q, region, reference)?);
        if at_reference.1 < 0.0 {
            let mut high = at_reference;
            for k in 1..=SPEED_SCAN {
                let speed = reference * (1.0 - k as f64 / SPEED_SCAN as f64);
                let low = (speed, self.balance(q, region, speed)?);
                if low.1 > 0.0 {
                    return self.refine(q, region, low, high);
                }
                high = low;
            }
            return Err(TrimError::NoRotorSpeed { wind });
        }
        let region = Region::PitchControl;
        let mut low = (p.min_pitch, at_reference.1);
        while low.0 < p.max_pitch {
            let pitch = (low.0 + PITCH_SCAN_STEP).min(p.max_pitch);
            let high = (pitch, self.balance(q, region, pitch)?);
            if high.1 <= 0.0 {
                return self.refine(q, region, low, high);
            }
            low = high;
        }
        Err(TrimError::PitchLimit { wind })
    }

    /// The net static wrench on the platform at rest at `q` with the rotor trimmed there.
    fn residual(&mut self, q: &[f64; 6]) -> Result<([f64; 6], RotorPoint), TrimError> {
        let rotor = self.rotor(q)?;
        self.wrench(q, &rotor)
    }

    /// The net static wrench on the platform at rest at `q` with the rotor at `rotor`:
    /// `(M + A) [a; α]` from the model's accelerations, N and N·m; and `rotor` with its
    /// thrust and torque there.
    fn wrench(
        &mut self,
        q: &[f64; 6],
        rotor: &RotorPoint,
    ) -> Result<([f64; 6], RotorPoint), TrimError> {
        let (dx, thrust, aero_torque) = self.derivative(q, rotor.speed, rotor.pitch)?;
        let rotor = RotorPoint {
            thrust,
            aero_torque,
            ..*rotor
        };
        let m = coupled::motion(&rest_state(q, rotor.speed));
        let added =
            morison::morison_loads(&self.sys.morison, &self.s.environment, &self.sea, &m, 0.0)
                .added_mass;
        let mass = self.sys.structure.mass_matrix(&m.pose.rotation) + added;
        let a = Vector6::from_column_slice(&dx[coupled::VELOCITY..coupled::VELOCITY + 6]);
        let f = mass * a;
        Ok((std::array::from_fn(|i| f[i]), rotor))
    }

    /// Newton on the static equations from the undisplaced platform (module docs): the
    /// equilibrium offsets and the iterations taken.
    fn equilibrium(&mut self) -> Result<([f64; 6], usize), TrimError> {
        let mut q = [0.0; 6];
        let (mut r, mut rotor) = self.residual(&q)?;
        for iteration in 0..MAX_NEWTON {
            if converged(&r) {
                return Ok((q, iteration));
            }
            let step = self.newton_step(&q, &r, &rotor)?;
            (q, r, rotor) = self
                .line_search(&q, &r, &step)
                .ok_or(TrimError::NotConverged {
                    iterations: iteration + 1,
                    residual: r,
                    dofs: q,
                })?;
        }
        if converged(&r) {
            return Ok((q, MAX_NEWTON));
        }
        Err(TrimError::NotConverged {
            iterations: MAX_NEWTON,
            residual: r,
            dofs: q,
        })
    }

    /// `−J⁻¹ r` with J the forward-difference Jacobian at `q` of [`Trim::wrench`] with the
    /// rotor held at `rotor` (module docs).
    fn newton_step(
        &mut self,
        q: &[f64; 6],
        r: &[f64; 6],
        rotor: &RotorPoint,
    ) -> Result<[f64; 6], TrimError> {
        let mut jacobian = Matrix6::zeros();
        for j in 0..6 {
            let h = if j < 3 {
                TRANSLATION_STEP
            } else {
                ROTATION_STEP
            };
            let mut qj = *q;
            qj[j] += h;
            let rj = self.wrench(&qj, rotor)?.0;
            for i in 0..6 {
                jacobian[(i, j)] = (rj[i] - r[i]) / h;
            }
        }
        let step = jacobian.lu().solve(&-Vector6::from_column_slice(r)).ok_or(
            TrimError::NotConverged {
                iterations: 0,
                residual: *r,
                dofs: *q,
            },
        )?;
        Ok(std::array::from_fn(|i| step[i]))
    }

    /// The first of `q + step`, `q + step/2`, … whose residual is smaller than `r`'s (scaled
    /// by the tolerances); `None` when none is.
    fn line_search(
        &mut self,
        q: &[f64; 6],
        r: &[f64; 6],
        step: &[f64; 6],
    ) -> Option<([f64; 6], [f64; 6], RotorPoint)> {
        let mut fraction = 1.0;
        for _ in 0..=MAX_HALVINGS {
            let trial: [f64; 6] = std::array::from_fn(|i| q[i] + fraction * step[i]);
            if let Ok((rt, rotor)) = self.residual(&trial) {
                if scaled_norm(&rt) < scaled_norm(r) {
                    return Some((trial, rt, rotor));
                }
            }
            fraction *= 0.5;
        }
        None
    }
}

/// Whether every force and moment of a residual is within its tolerance.
fn converged(r: &[f64; 6]) -> bool {
    r[..3].iter().all(|f| f.abs() <= FORCE_TOLERANCE)
        && r[3..].iter().all(|m| m.abs() <= MOMENT_TOLERANCE)
}

/// The residual in units of its tolerances, Euclidean norm.
fn scaled_norm(r: &[f64; 6]) -> f64 {
    r.iter()
        .enumerate()
        .map(|(i, v)| {
            let tol = if i < 3 {
                FORCE_TOLERANCE
            } else {
                MOMENT_TOLERANCE
            };
            (v / tol).powi(2)
        })
        .sum::<f64>()
        .sqrt()
}

/// The root of `f` between `a` and `b` (each `(x, f(x))`, of opposite signs) by the Illinois
/// variant of regula falsi (Dowell & Jarratt 1971, BIT 11): superlinear (order 1.44) and
/// bracketing. Stops when the bracket is narrower than `tolerance` or the estimate moves by
/// less than a tenth of it; at most [`MAX_ROOT_ITERATIONS`] evaluations.
fn illinois<T>(
    t: &mut T,
    mut f: impl FnMut(&mut T, f64) -> Result<f64, TrimError>,
    mut a: (f64, f64),
    mut b: (f64, f64),
    tolerance: f64,
) -> Result<f64, TrimError> {
    let mut x = a.0;
    let mut kept = 0;
    for _ in 0..MAX_ROOT_ITERATIONS {
        let next = (a.0 * b.1 - b.0 * a.1) / (b.1 - a.1);
        if (b.0 - a.0).abs() <= tolerance || (next - x).abs() <= 0.1 * tolerance {
            return Ok(next);
        }
        x = next;
        let fx = f(t, x)?;
        if fx == 0.0 {
            return Ok(x);
        }
        // The end kept twice in a row has its value halved (the Illinois step), so that
        // end moves too.
        if (fx > 0.0) == (a.1 > 0.0) {
            a = (x, fx);
            if kept == 1 {
                b.1 *= 0.5;
            }
            kept = 1;
        } else {
            b = (x, fx);
            if kept == -1 {
                a.1 *= 0.5;
            }
            kept = -1;
        }
    }
    Ok(x)
}
