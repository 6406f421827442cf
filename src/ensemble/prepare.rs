//! The first stage of the realisation pipeline: everything a runner needs to simulate
//! realisation `index` of a scenario, built once on the host for either runner — its sampled
//! inputs ([`crate::scenario::study::sample`]), the scenario with those inputs in place, its
//! sea and wind (random streams from (seed, stream key) alone, [`crate::seeds`]; the key is
//! the index, or (bin, seed) in a scatter diagram) and its initial state, the trimmed
//! operating point by default (`initial.mode`, [`crate::model::trim`]). The CPU runner integrates these in f64, the GPU runner uploads them in f32; neither
//! builds a realisation's inputs itself, so both simulate the same realisation.

use crate::model::controller::ControllerState;
use crate::model::coupled::State;
use crate::model::trim;
use crate::model::waves::Sea;
use crate::model::wind::Wind;
use crate::model::wind_field::FieldPlan;
use crate::scenario::Scenario;
use crate::scenario::study::{self, Sampled};
use crate::scenario::wind::FieldPlans;
use rayon::prelude::*;
use std::collections::BTreeMap;

/// One realisation, ready to simulate.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// Realisation index (selects its random streams).
    pub index: u64,
    /// The inputs it runs with.
    pub inputs: Sampled,
    /// The scenario with those inputs in place.
    pub scenario: Scenario,
    /// Its waves and current.
    pub sea: Sea,
    /// Its wind: a hub-height record or a full field.
    pub wind: Wind,
    /// The state at t = 0.
    pub state: State,
    /// The controller's states at t = 0.
    pub controller: ControllerState,
}

/// A realisation that could not be prepared: its start (the trimmed operating point) does not
/// exist. It is reported as diverged at t = 0 with this cause; the others run.
#[derive(Debug, Clone, PartialEq)]
pub struct Unprepared {
    /// Realisation index.
    pub index: u64,
    /// The inputs it would have run with.
    pub inputs: Sampled,
    /// Why it has no start.
    pub cause: String,
}

/// Where a realisation starts, or why it cannot.
type Start = Result<(State, ControllerState), String>;

/// Realisation `index` of `base`: its study's inputs (or the base load case), sea, wind and
/// initial state.
pub fn prepare(base: &Scenario, index: u64) -> Result<Prepared, Box<Unprepared>> {
    let inputs = study::sample(base, index);
    Prepared::new(index, inputs, study::realisation_scenario(base, &inputs))
}

/// Realisations `indices` of `base`, prepared in parallel, in the order of `indices`. The
/// trimmed start depends on the mean wind and the current alone (`crate::model::trim`: still
/// water, steady wind, a seed-independent operating point), so each distinct pair is trimmed
/// once for the whole batch: every seed of a bin shares its bin's trim, and its generated
/// field's plan ([`FieldPlans`]).
pub fn prepare_batch(base: &Scenario, indices: &[u64]) -> Vec<Result<Prepared, Box<Unprepared>>> {
    let cases: Vec<(u64, Sampled, Scenario)> = indices
        .par_iter()
        .map(|&i| {
            let inputs = study::sample(base, i);
            (i, inputs, study::realisation_scenario(base, &inputs))
        })
        .collect();
    let mut distinct: BTreeMap<(u64, u64), &Scenario> = BTreeMap::new();
    for (_, _, s) in &cases {
        distinct.entry(trim_key(s)).or_insert(s);
    }
    let starts: BTreeMap<(u64, u64), Start> = distinct
        .into_par_iter()
        .map(|(key, s)| (key, start(s)))
        .collect();
    let plans = FieldPlans::new(cases.iter().map(|(_, _, s)| s));
    cases
        .into_par_iter()
        .map(|(index, inputs, scenario)| {
            let start = starts[&trim_key(&scenario)].clone();
            let plan = plans.get(&scenario);
            assemble(index, inputs, scenario, start, plan)
        })
        .collect()
}

/// What a realisation's start depends on besides the base scenario: its mean wind speed and
/// current speed (the inputs a study varies that the trim reads), as bits.
fn trim_key(s: &Scenario) -> (u64, u64) {
    (s.wind.speed.to_bits(), s.current.speed.to_bits())
}

/// The start `initial.mode` asks for ([`trim::initial_conditions`]), its failure worded.
fn start(s: &Scenario) -> Start {
    trim::initial_conditions(s)
        .map_err(|e| format!("no trimmed start (initial.mode = \"trim\"): {e}"))
}

/// The realisation from its inputs, scenario and start: its sea and wind from its stream key.
fn assemble(
    index: u64,
    inputs: Sampled,
    scenario: Scenario,
    start: Start,
    plan: Option<&FieldPlan>,
) -> Result<Prepared, Box<Unprepared>> {
    let (state, controller) = start.map_err(|cause| {
        Box::new(Unprepared {
            index,
            inputs,
            cause,
        })
    })?;
    Ok(Prepared {
        index,
        inputs,
        sea: scenario.sea(inputs.stream),
        wind: scenario.wind(inputs.stream, plan),
        scenario,
        state,
        controller,
    })
}

impl Prepared {
    /// Realisation `index` of a scenario whose inputs are already in place (`fowt run` runs
    /// the scenario as written, without sampling its study); its random streams are those of
    /// `inputs.stream`.
    pub fn new(index: u64, inputs: Sampled, scenario: Scenario) -> Result<Self, Box<Unprepared>> {
        let start = start(&scenario);
        assemble(index, inputs, scenario, start, None)
    }
}
