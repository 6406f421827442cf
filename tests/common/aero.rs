//! The trimmed OC3 rotor for the aerodynamic-state tests (tests/dynamic_inflow.rs,
//! tests/unsteady_airfoil.rs): the scenario, its trimmed start and the inputs of that start
//! in still water and steady wind, and the derivative with the mechanics held.

use std::path::Path;

use fowt::model::controller::ControllerState;
use fowt::model::coupled::{INFLOW, Inputs, State, System};
use fowt::model::trim;
use fowt::model::waves::Sea;
use fowt::model::wind::{Wind, WindSeries};
use fowt::scenario::Scenario;

use super::check::largest;

/// scenarios/oc3_hywind.toml with `overrides`.
pub fn scenario(overrides: &[&str]) -> Scenario {
    let overrides: Vec<String> = overrides.iter().map(|o| o.to_string()).collect();
    fowt::scenario::load(Path::new("scenarios/oc3_hywind.toml"), &overrides)
        .expect("OC3 scenario loads")
}

/// A scenario's coupled model at its trimmed start.
pub struct Trimmed {
    pub scenario: Scenario,
    pub system: System,
    /// The state a run starts from (aerodynamic states settled).
    pub start: State,
    pub controller: ControllerState,
    sea: Sea,
    wind: Wind,
}

impl Trimmed {
    /// The OC3 scenario with `overrides`, trimmed.
    pub fn new(overrides: &[&str]) -> Self {
        let s = scenario(overrides);
        let (start, controller) = trim::initial_conditions(&s).expect("trims");
        let env = s.environment;
        Self {
            system: System::new(&s),
            start,
            controller,
            sea: Sea::still(env.water_depth, env.gravity),
            wind: Wind::Hub(WindSeries::steady(s.wind.speed)),
            scenario: s,
        }
    }

    /// The trim's steady wind, still water and generator torque, at blade pitch `pitch`.
    pub fn inputs(&self, pitch: f64) -> Inputs<'_> {
        Inputs {
            sea: &self.sea,
            wind: &self.wind,
            generator_torque: self.controller.torque,
            pitch,
            rotor_locked: false,
        }
    }
}

/// The mechanical states held: the derivative with only the aerodynamic states left.
pub fn aero_only(mut dx: State) -> State {
    dx[..INFLOW].fill(0.0);
    dx
}

/// Checks a dynamic-stall loop, the (α, C_l) points of one pitching cycle through stall, and
/// returns its largest C_l: the separation point lags behind α, so the lift overshoots the
/// static maximum on the upstroke (by more than ×1.1) and stays below it on the downstroke
/// (at α = 16°, the rising branch's C_l above the falling one's by more than 0.1), the
/// clockwise loop of Beddoes–Leishman models. `static_cl` is the static polar's C_l(α).
pub fn assert_dynamic_stall_loop(cycle: &[(f64, f64)], static_cl: impl Fn(f64) -> f64) -> f64 {
    let static_max = largest(
        "static C_l over the cycle",
        cycle.iter().map(|&(a, _)| static_cl(a)),
    );
    let dynamic_max = largest("dynamic C_l", cycle.iter().map(|&(_, cl)| cl));
    let branch = |rising: bool| {
        let target = 16f64.to_radians();
        cycle
            .windows(2)
            .filter(|w| (w[1].0 > w[0].0) == rising)
            .map(|w| w[0])
            .min_by(|a, b| (a.0 - target).abs().total_cmp(&(b.0 - target).abs()))
            .expect("branch")
            .1
    };
    let (up, down) = (branch(true), branch(false));
    println!(
        "static C_l max {static_max:.3}, dynamic {dynamic_max:.3} (×{:.3}); C_l at 16°: up {up:.3}, down {down:.3}",
        dynamic_max / static_max
    );
    assert!(up > down + 0.1, "up {up}, down {down}");
    assert!(
        dynamic_max > 1.1 * static_max,
        "overshoot {dynamic_max} vs {static_max}"
    );
    dynamic_max
}
