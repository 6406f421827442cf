//! The CPU reference runner: one realisation in f64, stepped with fixed-step RK4, the
//! controller called once per step, outputs sampled every `simulation.output_dt`.
//!
//! Each step at t starts with the controller's call (from the state at t), then evaluates
//! the right-hand side once at (t, x) under that new command: the evaluation is RK4's first
//! stage and, when a sample is due, the output sample's loads. So the outputs at t see the
//! torque and pitch commanded at t, as in OpenFAST, whose glue code calls ServoDyn's
//! CalcOutput at t from ElastoDyn's outputs at t and hands the command to ElastoDyn's outputs
//! at t. The last sample (t = duration) is an evaluation of its own.
//!
//! A realisation whose state leaves physics ([`crate::model::divergence`]) or whose loads
//! cannot be evaluated stops with a [`Status::Diverged`] naming the time and the cause;
//! everything recorded up to then is kept. [`CpuRunner`] runs an ensemble's prepared
//! realisations in parallel (rayon) behind [`crate::ensemble::Runner`].

pub mod decay;
pub mod modes;
mod runner;

pub use runner::CpuRunner;

use crate::channels::{FIXED_CHANNELS, Fixed as F, TOWER_CHANNELS};
use crate::ensemble::Prepared;
use crate::model::bem::RotorState;
use crate::model::controller;
use crate::model::coupled::{self, Inputs, State, System, Workspace};
use crate::model::divergence;
use crate::model::frame::{Pose, Vec3};
use crate::model::structural::{self, Spin};
use crate::model::structure::blade::{BLADE_MODES, BladeFrame, FlexibleBlades};
use crate::model::wind::{FreeStream, Wind};
use crate::output::{Record, Status};
use crate::scenario::Scenario;
use crate::scenario::study;
use std::f64::consts::PI;

/// How to run a realisation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunOptions {
    /// Realisation index (selects its random streams).
    pub index: u64,
    /// Rotor parked with the brake on (free decay): speed frozen, no controller.
    pub rotor_locked: bool,
}

/// A finished realisation.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    /// Time series.
    pub record: Record,
    /// How it ended.
    pub status: Status,
}

/// Runs one realisation of a scenario as written (its study, if any, not sampled). One that
/// has no start (no trimmed operating point) ends at once, diverged at t = 0 with the reason.
pub fn run(s: &Scenario, options: &RunOptions) -> RunOutput {
    let inputs = study::as_written(s, options.index);
    match Prepared::new(options.index, inputs, s.clone()) {
        Ok(p) => simulate(&p, options.rotor_locked),
        Err(u) => {
            let channels = s.channels();
            RunOutput {
                record: Record {
                    columns: vec![Vec::new(); channels.len()],
                    channels,
                },
                status: Status::Diverged {
                    time: 0.0,
                    cause: u.cause,
                },
            }
        }
    }
}

/// Simulates a prepared realisation; `rotor_locked` parks the rotor with the brake on (free
/// decay): speed frozen, no controller, no generator torque.
pub fn simulate(p: &Prepared, rotor_locked: bool) -> RunOutput {
    let s = &p.scenario;
    let sys = System::new(s);
    let (sea, wind) = (&p.sea, &p.wind);
    let mut ws = Workspace::new(&sys);
    let law = s.controller.torque_law();
    let n = sys.drivetrain.gearbox_ratio;
    let mut x = p.state;
    let mut ctrl = p.controller;
    if rotor_locked {
        ctrl.torque = 0.0;
    }
    let dt = s.simulation.dt;
    let steps = s.simulation.steps();
    let every = s.simulation.output_every();
    let mut record = Record {
        channels: s.channels(),
        columns: vec![Vec::with_capacity(steps / every + 1); s.channels().len()],
    };
    let mut status = Status::Ok;
    for i in 0..=steps {
        let t = i as f64 * dt;
        if i == steps && i % every != 0 {
            break;
        }
        if !rotor_locked && i > 0 {
            controller::step(
                &s.controller,
                &law,
                &mut ctrl,
                n * coupled::generator_speed(&x),
                dt,
            );
        }
        let inputs = Inputs {
            sea,
            wind,
            generator_torque: ctrl.torque,
            pitch: ctrl.pitch,
            rotor_locked,
        };
        // One evaluation at (t, x) under the command at t: the output sample's loads and
        // RK4's first stage.
        let k1 = match coupled::derivative(&sys, &inputs, t, &x, &mut ws) {
            Ok(k1) => k1,
            Err(e) => {
                status = Status::Diverged {
                    time: t,
                    cause: e.to_string(),
                };
                break;
            }
        };
        if i % every == 0 {
            push_outputs(&mut record, &sys, &inputs, t, &x, &ws);
        }
        if i == steps {
            break;
        }
        match coupled::step_from(&sys, &inputs, t, dt, &x, &k1, &mut ws) {
            Ok(next) => x = next,
            Err(e) => {
                status = Status::Diverged {
                    time: t,
                    cause: e.to_string(),
                };
                break;
            }
        }
        if let Some(cause) = divergence::absurd(&sys, &x) {
            status = Status::Diverged {
                time: t + dt,
                cause: cause.to_string(),
            };
            break;
        }
    }
    RunOutput { record, status }
}

/// Appends one output sample; `ws` holds the loads evaluated at (t, x).
fn push_outputs(
    record: &mut Record,
    sys: &System,
    inputs: &Inputs,
    t: f64,
    x: &State,
    ws: &Workspace,
) {
    let d = &sys.drivetrain;
    let m = coupled::motion(x);
    let nacelle = coupled::nacelle_motion(sys, &m, x);
    let r = &m.pose.rotation;
    let shaft = nacelle.pose.rotation * sys.rotor.shaft_axis();
    let apex = r * sys.rotor.apex;
    let omega = m.angular_velocity;
    let last = &ws.last;
    let mut apex_acceleration = last.acceleration
        + last.angular_acceleration.cross(&apex)
        + omega.cross(&omega.cross(&apex));
    if let Some(tower) = &sys.tower {
        apex_acceleration += r * tower.apex_shape(&last.tower_acceleration);
    }
    let gravity = Vec3::new(0.0, 0.0, -sys.environment.gravity);
    // ElastoDyn's LSShftFxa: what the rotor passes to the shaft, aerodynamic force plus the
    // rotor's weight minus its inertial force, along the shaft.
    let shaft_thrust =
        shaft.dot(&(ws.rotor.wrench.force + d.rotor_mass * (gravity - apex_acceleration)));
    let apex_velocity = nacelle.point_velocity(&sys.rotor.apex);
    let relative_wind = match inputs.wind {
        Wind::Hub(_) => Vec3::new(last.inflow_speed, 0.0, 0.0),
        Wind::Field(_) => disc_average_wind(sys, inputs, t, x, &nacelle.pose),
    } - apex_velocity;
    let speed = x[coupled::ROTOR_SPEED];
    let generator_speed = d.gearbox_ratio * coupled::generator_speed(x);
    let rpm = 30.0 / PI;
    // ElastoDyn's RotTorq = LSShftTq: the aerodynamic torque less what spins the rotor up (the
    // spring and damper's torque with the drivetrain's torsion DOF, the same by the rotor's
    // equation).
    let lss_torque = match &sys.torsion {
        None => ws.rotor.torque - d.rotor_inertia * last.rotor_acceleration,
        Some(k) => k.shaft_torque(x[coupled::TWIST], x[coupled::TWIST_RATE]),
    };
    // Each value goes to its channel's column by name (`channels::Fixed`, the list the GPU's
    // `CH_*` slots come from too), so the order of the list is defined in one place.
    let mut v = vec![0.0; record.columns.len()];
    v[F::Time.index()] = t;
    v[F::Wave1Elev.index()] = inputs.sea.elevation(0.0, 0.0, t);
    for (i, dof) in [F::PtfmSurge, F::PtfmSway, F::PtfmHeave]
        .into_iter()
        .enumerate()
    {
        v[dof.index()] = x[i];
    }
    for (i, dof) in [F::PtfmRoll, F::PtfmPitch, F::PtfmYaw]
        .into_iter()
        .enumerate()
    {
        v[dof.index()] = x[3 + i].to_degrees();
    }
    v[F::RotSpeed.index()] = speed * rpm;
    v[F::GenSpeed.index()] = generator_speed * rpm;
    v[F::BldPitch1.index()] = inputs.pitch.to_degrees();
    v[F::GenTq.index()] = inputs.generator_torque / 1e3;
    v[F::GenPwr.index()] = d.generator_efficiency * inputs.generator_torque * generator_speed / 1e3;
    v[F::RotThrust.index()] = shaft_thrust / 1e3;
    v[F::RtAeroFxh.index()] = ws.rotor.thrust / 1e3;
    v[F::RotTorq.index()] = lss_torque / 1e3;
    v[F::RtVAvgxh.index()] = relative_wind.dot(&shaft);
    let state = RotorState {
        azimuth: x[coupled::AZIMUTH],
        speed,
        pitch: inputs.pitch,
    };
    let specific = nacelle.pose.rotation.transpose() * (gravity - apex_acceleration);
    let mut root = structural::blade_root_moments(
        &sys.rotor,
        &sys.topside.blade,
        &ws.rotor,
        &state,
        0,
        &specific,
    );
    if let Some(blades) = &sys.blades {
        flexible_root_moments(sys, blades, ws, x, &state, &specific, &mut root);
    }
    let (momentum, spin_up) =
        coupled::spin(sys, x, last.rotor_acceleration, last.generator_acceleration);
    let spin = Spin {
        momentum: if sys.gyroscopic {
            shaft * momentum
        } else {
            Vec3::zeros()
        },
        spin_up: shaft * spin_up,
    };
    let structural::TowerLoads {
        mut base,
        mut yaw_bearing,
    } = structural::tower_loads(
        &sys.topside,
        &ws.rotor.wrench,
        &m,
        (&last.acceleration, &last.angular_acceleration),
        sys.environment.gravity,
        &spin,
    );
    let (q, _) = coupled::tower_states(x);
    if let Some(tower) = &sys.tower {
        base += tower.base_load_correction(
            r,
            sys.environment.gravity,
            sys.topside.tower_base_z,
            &q,
            &last.tower_acceleration,
        );
        yaw_bearing = tower.yaw_bearing_load(
            &yaw_bearing,
            r,
            sys.environment.gravity,
            &q,
            &last.tower_acceleration,
        );
    }
    let body_velocity = r.transpose() * m.velocity;
    let body_acceleration = r.transpose() * last.acceleration;
    v[F::LSShftTq.index()] = lss_torque / 1e3;
    v[F::RootMxb1.index()] = root.edgewise / 1e3;
    v[F::RootMyb1.index()] = root.flapwise / 1e3;
    v[F::TwrBsFxt.index()] = base.force.x / 1e3;
    v[F::TwrBsFyt.index()] = base.force.y / 1e3;
    v[F::TwrBsMxt.index()] = base.moment.x / 1e3;
    v[F::TwrBsMyt.index()] = base.moment.y / 1e3;
    let forces = [F::YawBrFxp, F::YawBrFyp, F::YawBrFzp];
    let moments = [F::YawBrMxp, F::YawBrMyp, F::YawBrMzp];
    for i in 0..3 {
        v[forces[i].index()] = yaw_bearing.force[i] / 1e3;
        v[moments[i].index()] = yaw_bearing.moment[i] / 1e3;
    }
    let velocity = [F::PtfmTVxt, F::PtfmTVyt, F::PtfmTVzt];
    let acceleration = [F::PtfmTAxt, F::PtfmTAyt, F::PtfmTAzt];
    for i in 0..3 {
        v[velocity[i].index()] = body_velocity[i];
        v[acceleration[i].index()] = body_acceleration[i];
    }
    let hub_wind = inputs.wind.hub_velocity(t);
    for (i, c) in [F::Wind1VelX, F::Wind1VelY, F::Wind1VelZ]
        .into_iter()
        .enumerate()
    {
        v[c.index()] = hub_wind[i];
    }
    let lines = ws.mooring.lines.len();
    for (i, l) in ws.mooring.lines.iter().enumerate() {
        v[FIXED_CHANNELS + i] = l.fairlead_tension() / 1e3;
        v[FIXED_CHANNELS + lines + i] = l.anchor_tension() / 1e3;
    }
    if let Some(tower) = &sys.tower {
        let (top, _) = tower.top_deflection(&q);
        let at = FIXED_CHANNELS + 2 * lines;
        v[at] = top.x;
        v[at + 1] = top.y;
        v[at + 2..at + 6].copy_from_slice(&q);
    }
    if let Some(blades) = &sys.blades {
        let (qb, _) = coupled::blade_states(x);
        let q1 = &qb[..BLADE_MODES];
        let [out_of_plane, in_plane] = blades.tip_deflection(q1, inputs.pitch);
        let tower = if sys.tower.is_some() {
            TOWER_CHANNELS.len()
        } else {
            0
        };
        let at = FIXED_CHANNELS + 2 * lines + tower;
        v[at..at + 4].copy_from_slice(&[out_of_plane, in_plane, out_of_plane, in_plane]);
        v[at + 4..at + 7].copy_from_slice(q1);
    }
    for (column, value) in record.columns.iter_mut().zip(v) {
        column.push(value);
    }
}

/// Adds to blade 1's rigid root moments `root` the flexible blade's terms (ElastoDyn's
/// RootMxb1/RootMyb1 sum the aerodynamic, gravity and inertial loads of the deflected blade
/// at the root): the aerodynamic forces at the deflected elements (`Σ u_e × f_e dr`) and the
/// modal inertia, the deflected masses' weight and inertial load and their centrifugal load
/// ([`FlexibleBlades::root_moment`]), turned into the pitched blade frame.
fn flexible_root_moments(
    sys: &System,
    blades: &FlexibleBlades,
    ws: &Workspace,
    x: &State,
    state: &RotorState,
    specific: &Vec3,
    root: &mut structural::RootMoments,
) {
    let (qb, _) = coupled::blade_states(x);
    let frame = BladeFrame::new(&sys.rotor, 0, state.azimuth, state.pitch);
    let axes = sys.rotor.blade_axes(state.azimuth);
    let n = sys.rotor.elements.len();
    let aero: Vec3 = ws.rotor.elements[..n]
        .iter()
        .zip(&sys.rotor.elements)
        .zip(&ws.deflection[..n])
        .map(|((sol, e), d)| {
            let f = axes.normal * sol.normal_force + axes.tangential * sol.tangential_force;
            d.offset.cross(&f) * e.dr
        })
        .sum();
    let modal = blades.root_moment(
        &frame,
        &sys.rotor.shaft_axis(),
        state.speed,
        specific,
        &qb[..BLADE_MODES],
        &ws.last.blade_acceleration[..BLADE_MODES],
    );
    let moment = aero + modal;
    root.edgewise += moment.dot(&frame.x);
    root.flapwise += moment.dot(&frame.y);
}

/// The free stream averaged over every blade element's inertial position at (t, x), the
/// nacelle frame at `pose` ([`coupled::nacelle_motion`]), m/s: the inflow part of AeroDyn's disc
/// average behind `RtVAvgxh` (`DiskAvgValues`: the nodes' mean inflow less their mean motion,
/// here the apex's velocity as for the hub series).
fn disc_average_wind(sys: &System, inputs: &Inputs, t: f64, x: &State, pose: &Pose) -> Vec3 {
    let rotor = &sys.rotor;
    let inflow = inputs.wind.inflow_at(t, sys.shear_exponent, rotor.apex.z);
    let mut sum = Vec3::zeros();
    for blade in 0..rotor.num_blades {
        let psi = x[coupled::AZIMUTH] + 2.0 * PI * blade as f64 / rotor.num_blades as f64;
        let span = rotor.blade_axes(psi).span;
        for element in &rotor.elements {
            sum += inflow.velocity_at(&pose.point(&(rotor.apex + span * element.r)));
        }
    }
    sum / (rotor.num_blades * rotor.elements.len()) as f64
}
