//! The CPU reference runner: one realisation in f64, stepped with fixed-step RK4, the
//! controller called once per step, outputs sampled every `simulation.output_dt`.
//!
//! A realisation whose state becomes non-finite or absurd (|roll| or |pitch| beyond
//! [`MAX_TILT_DEG`], heave beyond the draft, rotor speed beyond [`MAX_ROTOR_RPM`]) or whose
//! loads cannot be evaluated stops with a [`Status::Diverged`] naming the time and the
//! cause; everything recorded up to then is kept.

pub mod decay;
pub mod modes;

use crate::channels::{Channel, channels};
use crate::model::bem::RotorState;
use crate::model::controller::{self, ControllerState};
use crate::model::coupled::{self, Inputs, State, System, Workspace};
use crate::model::frame::Vec3;
use crate::model::rk4;
use crate::model::structural::{self, Spin};
use crate::scenario::Scenario;
use std::f64::consts::PI;

/// Platform roll or pitch beyond which a realisation is declared diverged, deg.
pub const MAX_TILT_DEG: f64 = 60.0;
/// Rotor speed beyond which a realisation is declared diverged, rpm (2.5× rated for the
/// NREL 5 MW: no controller lets it get there).
pub const MAX_ROTOR_RPM: f64 = 30.0;

/// How to run a realisation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunOptions {
    /// Realisation index (selects its random streams).
    pub index: u64,
    /// Rotor parked with the brake on (free decay): speed frozen, no controller.
    pub rotor_locked: bool,
}

/// How a realisation ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// Ran to the end.
    Ok,
    /// Stopped early.
    Diverged {
        /// Simulated time of the failure, s.
        time: f64,
        /// What went wrong.
        cause: String,
    },
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Status::Ok => write!(f, "ok"),
            Status::Diverged { time, cause } => {
                write!(f, "diverged at t = {time} s because {cause}")
            }
        }
    }
}

/// The recorded time series: one column per channel.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Channel names and units.
    pub channels: Vec<Channel>,
    /// `columns[c][k]`: channel c at output sample k.
    pub columns: Vec<Vec<f64>>,
}

impl Record {
    /// The column of a channel by name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.channels
            .iter()
            .position(|c| c.name == name)
            .map(|i| self.columns[i].as_slice())
    }

    /// Mean of a channel over the last `seconds` of the record (NaN when absent or empty):
    /// the steady-state value once start-up transients have died out.
    pub fn tail_mean(&self, name: &str, seconds: f64) -> f64 {
        let (Some(t), Some(x)) = (self.column("Time"), self.column(name)) else {
            return f64::NAN;
        };
        let Some(&end) = t.last() else {
            return f64::NAN;
        };
        let (sum, n) = t
            .iter()
            .zip(x)
            .filter(|(t, _)| **t > end - seconds)
            .fold((0.0, 0usize), |(s, n), (_, v)| (s + v, n + 1));
        sum / n as f64
    }
}

/// A finished realisation.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    /// Time series.
    pub record: Record,
    /// How it ended.
    pub status: Status,
}

/// Runs one realisation of a scenario.
pub fn run(s: &Scenario, options: &RunOptions) -> RunOutput {
    let sys = System::new(s);
    let sea = s.sea(options.index);
    let wind = s.wind_series(options.index);
    let mut ws = Workspace::new(&sys);
    let law = s.controller.torque_law();
    let n = sys.drivetrain.gearbox_ratio;
    let mut x = System::initial_state(s);
    let mut ctrl =
        ControllerState::initial(&s.controller, n * x[coupled::ROTOR_SPEED], s.initial.pitch);
    if options.rotor_locked {
        ctrl.torque = 0.0;
    }
    let dt = s.simulation.dt;
    let steps = (s.simulation.duration / dt).round() as usize;
    let every = (s.simulation.output_dt / dt).round() as usize;
    let mut record = Record {
        channels: channels(sys.mooring.lines.len()),
        columns: vec![
            Vec::with_capacity(steps / every + 1);
            channels(sys.mooring.lines.len()).len()
        ],
    };
    let mut status = Status::Ok;
    for i in 0..=steps {
        let t = i as f64 * dt;
        let inputs = Inputs {
            sea: &sea,
            wind: &wind,
            generator_torque: ctrl.torque,
            pitch: ctrl.pitch,
            rotor_locked: options.rotor_locked,
        };
        if i % every == 0 {
            if let Err(e) = coupled::derivative(&sys, &inputs, t, &x, &mut ws) {
                status = Status::Diverged {
                    time: t,
                    cause: e.to_string(),
                };
                break;
            }
            push_outputs(&mut record, &sys, &inputs, t, &x, &ws);
        }
        if i == steps {
            break;
        }
        if !options.rotor_locked && i > 0 {
            controller::step(
                &s.controller,
                &law,
                &mut ctrl,
                n * x[coupled::ROTOR_SPEED],
                dt,
            );
        }
        let inputs = Inputs {
            generator_torque: ctrl.torque,
            pitch: ctrl.pitch,
            ..inputs
        };
        match rk4::step(&x, t, dt, |t, x| {
            coupled::derivative(&sys, &inputs, t, x, &mut ws)
        }) {
            Ok(next) => x = next,
            Err(e) => {
                status = Status::Diverged {
                    time: t,
                    cause: e.to_string(),
                };
                break;
            }
        }
        if let Some(cause) = absurd(&sys, &x) {
            status = Status::Diverged {
                time: t + dt,
                cause: cause.to_string(),
            };
            break;
        }
    }
    RunOutput { record, status }
}

/// Why a state is not physical any more: the causes both runners report, worded once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Absurd {
    /// A state component (index into [`coupled::State`]) is NaN or infinite.
    NotFinite(usize),
    /// |roll| or |pitch| beyond [`MAX_TILT_DEG`].
    Tilt {
        /// "roll" or "pitch".
        dof: &'static str,
        /// The angle, deg.
        degrees: f64,
    },
    /// |heave| beyond the draft.
    Heave {
        /// Heave, m.
        metres: f64,
        /// Draft, m.
        draft: f64,
    },
    /// |rotor speed| beyond [`MAX_ROTOR_RPM`].
    RotorSpeed {
        /// Rotor speed, rpm.
        rpm: f64,
    },
}

impl std::fmt::Display for Absurd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Absurd::NotFinite(i) => write!(f, "state component {i} is not finite"),
            Absurd::Tilt { dof, degrees } => write!(
                f,
                "platform {dof} {degrees:.1} deg exceeds {MAX_TILT_DEG} deg"
            ),
            Absurd::Heave { metres, draft } => {
                write!(f, "heave {metres:.1} m exceeds the draft {draft} m")
            }
            Absurd::RotorSpeed { rpm } => {
                write!(f, "rotor speed {rpm:.1} rpm exceeds {MAX_ROTOR_RPM} rpm")
            }
        }
    }
}

/// Why a state is not physical any more, if it is not.
fn absurd(sys: &System, x: &State) -> Option<Absurd> {
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Some(Absurd::NotFinite(i));
    }
    for (i, dof) in [(3, "roll"), (4, "pitch")] {
        let degrees = x[i].to_degrees();
        if degrees.abs() > MAX_TILT_DEG {
            return Some(Absurd::Tilt { dof, degrees });
        }
    }
    let draft = -sys.spar.z[0];
    if x[2].abs() > draft {
        return Some(Absurd::Heave {
            metres: x[2],
            draft,
        });
    }
    let rpm = x[coupled::ROTOR_SPEED] * 30.0 / PI;
    if rpm.abs() > MAX_ROTOR_RPM {
        return Some(Absurd::RotorSpeed { rpm });
    }
    None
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
    let r = &m.pose.rotation;
    let shaft = r * sys.rotor.shaft_axis();
    let apex = r * sys.rotor.apex;
    let omega = m.angular_velocity;
    let last = &ws.last;
    let apex_acceleration = last.acceleration
        + last.angular_acceleration.cross(&apex)
        + omega.cross(&omega.cross(&apex));
    let gravity = Vec3::new(0.0, 0.0, -sys.environment.gravity);
    // ElastoDyn's LSShftFxa: what the rotor passes to the shaft, aerodynamic force plus the
    // rotor's weight minus its inertial force, along the shaft.
    let shaft_thrust =
        shaft.dot(&(ws.rotor.wrench.force + d.rotor_mass * (gravity - apex_acceleration)));
    let apex_velocity = m.point_velocity(&sys.rotor.apex);
    let relative_wind = Vec3::new(last.inflow_speed, 0.0, 0.0) - apex_velocity;
    let speed = x[coupled::ROTOR_SPEED];
    let generator_speed = d.gearbox_ratio * speed;
    let rpm = 30.0 / PI;
    // ElastoDyn's RotTorq = LSShftTq: the aerodynamic torque less what spins the rotor up.
    let lss_torque = ws.rotor.torque - d.rotor_inertia * last.rotor_acceleration;
    let mut values = vec![
        t,
        inputs.sea.elevation(0.0, 0.0, t),
        x[0],
        x[1],
        x[2],
        x[3].to_degrees(),
        x[4].to_degrees(),
        x[5].to_degrees(),
        speed * rpm,
        generator_speed * rpm,
        inputs.pitch.to_degrees(),
        inputs.generator_torque / 1e3,
        d.generator_efficiency * inputs.generator_torque * generator_speed / 1e3,
        shaft_thrust / 1e3,
        ws.rotor.thrust / 1e3,
        lss_torque / 1e3,
        relative_wind.dot(&shaft),
    ];
    let state = RotorState {
        azimuth: x[coupled::AZIMUTH],
        speed,
        pitch: inputs.pitch,
    };
    let root = structural::blade_root_moments(
        &sys.rotor,
        &sys.topside.blade,
        &ws.rotor,
        &state,
        0,
        &(r.transpose() * (gravity - apex_acceleration)),
    );
    let spin_inertia = d.spin_inertia() * shaft;
    let spin = Spin {
        momentum: if sys.gyroscopic {
            spin_inertia * speed
        } else {
            Vec3::zeros()
        },
        spin_up: spin_inertia * last.rotor_acceleration,
    };
    let base = structural::tower_base_loads(
        &sys.topside,
        &ws.rotor.wrench,
        &m,
        (&last.acceleration, &last.angular_acceleration),
        sys.environment.gravity,
        &spin,
    );
    let body_velocity = r.transpose() * m.velocity;
    let body_acceleration = r.transpose() * last.acceleration;
    values.extend([
        lss_torque / 1e3,
        root.edgewise / 1e3,
        root.flapwise / 1e3,
        base.force.x / 1e3,
        base.force.y / 1e3,
        base.moment.x / 1e3,
        base.moment.y / 1e3,
    ]);
    values.extend(body_velocity.iter().chain(body_acceleration.iter()));
    values.extend(ws.mooring.lines.iter().map(|l| l.fairlead_tension() / 1e3));
    values.extend(ws.mooring.lines.iter().map(|l| l.anchor_tension() / 1e3));
    for (column, v) in record.columns.iter_mut().zip(values) {
        column.push(v);
    }
}
