//! The design case's runs at a given step, for the tests that show the default `simulation.dt`
//! integrates a flexible structure's modes (tests/flexible_tower.rs, tests/flexible_blade.rs).

use super::check;
use fowt::cpu::{RunOptions, RunOutput, run};
use std::path::Path;

/// The design case (turbulent rated wind TI 0.14, JONSWAP Hs 6 m Tp 10 s; 150 s with a 30 s
/// transient) of the OC3-Hywind scenario with the overrides `sets`, at the step `dt` (s).
pub fn run_at(sets: &[&str], dt: &str) -> RunOutput {
    let step = format!("simulation.dt={dt}");
    let design = [
        "simulation.duration=150",
        "simulation.transient=30",
        "wind.ti=0.14",
        "waves.kind=jonswap",
        "waves.hs=6",
        "waves.tp=10",
        step.as_str(),
    ];
    let overrides: Vec<String> = sets.iter().chain(&design).map(|s| s.to_string()).collect();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/oc3_hywind.toml");
    let s = fowt::scenario::load(&path, &overrides).expect("the design case loads");
    run(&s, &RunOptions::default())
}

/// The standard deviation of channel `name` over the samples after the transient (0.1 s
/// apart from 30 s on), as the statistics take them.
pub fn std_after_transient(out: &RunOutput, name: &str) -> f64 {
    let c = out.record.column(name).expect(name);
    let tail = &c[300..];
    check::all_finite(name, "tail", tail);
    let mean = tail.iter().sum::<f64>() / tail.len() as f64;
    (tail.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / tail.len() as f64).sqrt()
}
