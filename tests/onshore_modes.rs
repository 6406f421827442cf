//! The land-based NREL 5 MW in the coupled model (`scenarios/nrel5mw_onshore.toml`: platform
//! held, land-based tower, every tower, blade and drivetrain DOF on): the linearised modes of
//! `fowt modes` against Jonkman et al. 2009, NREL/TP-500-38060, Table 9-1, one of them
//! confirmed by a free decay of the coupled model.

mod common;

use common::check::{self, Worst};
use fowt::cpu::modes::{SystemMode, parked_inputs, system_modes};
use fowt::model::coupled::{self, STATE_LEN, System, Workspace};
use fowt::model::rk4;
use fowt::model::structure::system::{self, Family, Onshore};
use fowt::model::waves::Sea;
use fowt::model::wind::{Wind, WindSeries};
use fowt::scenario::{self, Scenario};
use std::path::{Path, PathBuf};
use std::process::Command;

fn scenario_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/nrel5mw_onshore.toml")
}

fn onshore() -> Scenario {
    scenario::load(&scenario_path(), &[]).expect("the onshore scenario loads")
}

/// Table 9-1 "Full-System Natural Frequencies in Hertz", FAST column, all thirteen modes,
/// as transcribed with their sources in /work/shared/data/nrel5mw/elastodyn_modes.toml
/// `[published_frequencies.onshore_tp38060_table_9_1]` (land-based turbine, stationary rotor,
/// generator locked, blades at 0° pitch, no aerodynamics), by [`SystemMode::name`]; the
/// second "drivetrain" mode of the model (≈ 3.6 Hz, the collective edge on the shaft) is not
/// in the table, so "drivetrain" is the lowest of that name.
const TABLE_9_1: [(&str, f64); 13] = [
    ("tower FA1", 0.3240),
    ("tower SS1", 0.3120),
    ("drivetrain", 0.6205),
    ("flap 1 asymmetric yaw", 0.6664),
    ("flap 1 asymmetric pitch", 0.6675),
    ("flap 1 collective", 0.6993),
    ("edge 1 asymmetric pitch", 1.0793),
    ("edge 1 asymmetric yaw", 1.0898),
    ("flap 2 asymmetric yaw", 1.9337),
    ("flap 2 asymmetric pitch", 1.9223),
    ("flap 2 collective", 2.0205),
    ("tower FA2", 2.9003),
    ("tower SS2", 2.9361),
];

/// Issue #13's tolerance for every mode: the coupled model has ElastoDyn's assumed-mode
/// shapes and node counts, Table 9-1's own FAST–ADAMS spread reaches 3.1 % (flap 2
/// collective) and more for the asymmetric flap 2 pair, so a larger error would be a coupling
/// the model lacks — as tower SS1 showed at +3.08 % before the rotor's spin saw the tower
/// top's turn about the shaft (src/model/coupled.rs `blade_accelerations`).
const TOLERANCE: f64 = 0.03;

/// The first mode called `name`.
fn named<'a>(modes: &'a [SystemMode], name: &str) -> &'a SystemMode {
    modes
        .iter()
        .find(|m| m.name == name)
        .unwrap_or_else(|| panic!("no `{name}` mode in {modes:?}"))
}

/// system.rs's (linear onshore model) frequency nearest `f` of the family `family` that is
/// collective or not as `name` says, for printing beside the coupled model's.
fn linear_model_beside(found: &[system::NaturalMode], name: &str, f: f64) -> f64 {
    let family = match name {
        "tower FA1" => Family::TowerFa(0),
        "tower FA2" => Family::TowerFa(1),
        "tower SS1" => Family::TowerSs(0),
        "tower SS2" => Family::TowerSs(1),
        "drivetrain" => Family::Drivetrain,
        n if n.starts_with("flap 1") => Family::Flap(0),
        n if n.starts_with("flap 2") => Family::Flap(1),
        _ => Family::Edge,
    };
    let collective = name.ends_with("collective");
    found
        .iter()
        .filter(|m| m.family == family)
        .filter(|m| m.collective.is_none_or(|c| (c > 0.5) == collective))
        .map(|m| m.frequency_hz)
        .min_by(|a, b| (a - f).abs().total_cmp(&(b - f).abs()))
        .unwrap_or(f64::NAN)
}

#[test]
fn onshore_modes_of_the_coupled_model_match_table_9_1() {
    let modes = system_modes(&onshore()).expect("linearised");
    // 4 tower + 9 blade + 1 drivetrain coordinates, the platform held.
    assert_eq!(modes.len(), 14, "{modes:?}");
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/data/nrel5mw");
    let linear = Onshore::read(&data, &data.join("turbine.toml")).expect("structure data");
    let linear = system::natural_modes(&system::linearise(&linear, 0.0, 9.80665))
        .expect("positive-definite mass matrix");
    let mut worst = Worst::new("coupled model's linearised modes vs Table 9-1");
    for (name, fast) in TABLE_9_1 {
        let f = check::finite(name, "frequency", named(&modes, name).frequency_hz);
        println!(
            "{name:24} coupled {f:.4} Hz  system.rs {:.4} Hz  FAST {fast:.4} Hz  error {:+.2} %",
            linear_model_beside(&linear, name, f),
            100.0 * (f - fast) / fast
        );
        worst.compare(f, fast, fast, name);
    }
    worst.assert_within(TOLERANCE);
}

#[test]
fn tower_fa1_free_decay_rings_at_the_linearised_frequency() {
    // The coupled model released from 0.1 m more than its static tower-top FA1 deflection
    // (everything else at rest in the static deflection under gravity), integrated by RK4 at the scenario's dt under Table 9-1's conditions
    // (generator locked, no wind, air density 0 so no aerodynamic damping): the tower-top
    // FA1 coordinate's decay frequency against the linearised FA1 within 0.5 % — the other
    // modes it excites (FA2, the asymmetric pitch flap) ring faster and at < 1 % of its
    // amplitude, and RK4's phase error at 250 steps a period is < 1e-6 — and so against
    // Table 9-1 within the 3 % of the linearisation.
    let mut s = onshore();
    s.environment.air_density = 0.0;
    let linearised = named(&system_modes(&s).expect("linearised"), "tower FA1").frequency_hz;
    let sys = System::new(&s);
    let mut ws = Workspace::new(&sys);
    let sea = Sea::still(s.environment.water_depth, s.environment.gravity);
    let wind = Wind::Hub(WindSeries::steady(0.0));
    let dt = s.simulation.dt;
    // From the static deflection under gravity, so that only the release rings.
    let rest = [0.0; STATE_LEN];
    let mut x = coupled::settle_structure(
        &sys,
        &parked_inputs(&sys, &sea, &wind, &rest),
        0.0,
        &rest,
        &mut coupled::Workspace::new(&sys),
    )
    .expect("settled");
    x[coupled::TOWER] += 0.1;
    let steps = (12.0 / linearised / dt).ceil() as usize;
    let (mut t, mut times, mut fa1) = (0.0, Vec::new(), Vec::new());
    for _ in 0..steps {
        times.push(t);
        fa1.push(x[coupled::TOWER]);
        x = rk4::step(&x, t, dt, |t, x| {
            coupled::derivative(&sys, &parked_inputs(&sys, &sea, &wind, x), t, x, &mut ws)
        })
        .expect("finite loads");
        t += dt;
    }
    assert!(x[..12].iter().all(|v| *v == 0.0), "the platform stays held");
    let decay = fowt::stats::decay::analyse(&times, &fa1, 0.01).expect("FA1 oscillates");
    println!(
        "FA1 free decay {:.5} Hz (ζ {:.4}, {} extremes), linearised {linearised:.5} Hz, \
         Table 9-1 0.3240 Hz",
        decay.frequency_hz, decay.damping_ratio, decay.extremes
    );
    assert!(decay.extremes >= 20, "{decay:?}");
    let mut worst = Worst::new("FA1 decay vs linearised");
    worst.compare(decay.frequency_hz, linearised, linearised, "FA1");
    worst.assert_within(0.005);
    let mut table = Worst::new("FA1 decay vs Table 9-1");
    table.compare(decay.frequency_hz, 0.3240, 0.3240, "FA1");
    table.assert_within(TOLERANCE);
}

#[test]
fn fowt_modes_prints_the_onshore_structural_modes() {
    let out = Command::new(env!("CARGO_BIN_EXE_fowt"))
        .args(["modes", scenario_path().to_str().expect("utf-8 path")])
        .args(["--format", "json"])
        .output()
        .expect("fowt runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    // The held platform has no rigid-body modes; every Table 9-1 mode is named.
    assert_eq!(v["modes"].as_array().map(Vec::len), Some(0), "{v}");
    let system = v["system_modes"].as_array().expect("system_modes");
    for (name, _) in TABLE_9_1 {
        let f = system
            .iter()
            .find(|m| m["name"] == name)
            .and_then(|m| m["frequency_hz"].as_f64())
            .unwrap_or_else(|| panic!("no {name} in {v}"));
        assert!(f > 0.2 && f < 4.0, "{name}: {f} Hz");
    }
}

#[test]
fn the_gpu_refuses_the_held_platform_and_a_bad_tower_is_named() {
    use fowt::backend::{self, Backend, Choice};
    let gpu = Choice {
        backend: Backend::Gpu,
        ..Choice::default()
    };
    // Without the blade DOFs, which the GPU refuses first.
    let rigid_blades: Vec<String> = ["flap1", "flap2", "edge1"]
        .iter()
        .map(|d| format!("model.dofs.{d}=false"))
        .collect();
    let s = scenario::load(&scenario_path(), &rigid_blades).expect("loads");
    let refused = backend::open(&gpu, &s).err().expect("gpu refuses");
    assert!(
        refused.to_string().contains("model.dofs.platform"),
        "{refused}"
    );
    let bad = scenario::load(&scenario_path(), &["model.tower=tower_x".to_string()])
        .expect_err("an unknown tower is refused")
        .to_string();
    assert!(
        bad.contains("model.tower") && bad.contains("tower_x"),
        "{bad}"
    );
}
