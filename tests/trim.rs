//! The trimmed initial condition (`initial.mode = "trim"`, issue 12 item 1): the operating
//! point against the NREL 5 MW steady-state schedule (Jonkman et al. 2009, NREL/TP-500-38060),
//! and runs started from it, which must start in equilibrium.

use fowt::cpu::{self, RunOptions};
use fowt::model::controller::ControllerState;
use fowt::model::coupled::{ROTOR_SPEED, STATE_LEN, System};
use fowt::model::trim::{self, FORCE_TOLERANCE, MOMENT_TOLERANCE, OperatingPoint, Region};
use fowt::output::{Record, Status};
use fowt::scenario::schema::InitialMode;
use fowt::scenario::{self, Scenario};
use serde_json::Value;
use std::f64::consts::PI;
use std::path::Path;
use std::process::Command;

const RPM: f64 = 30.0 / PI;

fn default(sets: &[&str]) -> Scenario {
    // The unsteady airfoil (on by default) off: `trim::initial_conditions` starts its states
    // settled (`coupled::settle_aero`), which the identities below with the operating point's
    // state (zero aerodynamic states) and `System::initial_state` do not include; the settled
    // start is tests/unsteady_airfoil.rs's.
    let sets: Vec<String> = ["model.aero.unsteady_airfoil=false"]
        .iter()
        .chain(sets)
        .map(|s| s.to_string())
        .collect();
    scenario::load(Path::new("scenarios/oc3_hywind.toml"), &sets).unwrap()
}

fn trimmed(s: &Scenario) -> OperatingPoint {
    let p = trim::operating_point(s).expect("trims");
    let (f, m) = (&p.residual[..3], &p.residual[3..]);
    assert!(f.iter().all(|v| v.abs() <= FORCE_TOLERANCE), "force {f:?}");
    assert!(
        m.iter().all(|v| v.abs() <= MOMENT_TOLERANCE),
        "moment {m:?}"
    );
    p
}

/// The scenario started from `p` through the explicit `[initial]` values, which is exactly
/// the state and controller state of [`trim::initial_conditions`] in trim mode (checked).
fn started_at(s: &Scenario, p: &OperatingPoint) -> Scenario {
    let mut given = s.clone();
    given.initial.mode = InitialMode::Given;
    given.initial.platform = p.platform;
    given.initial.rotor_speed = p.rotor_speed;
    given.initial.pitch = p.pitch;
    assert_eq!(
        trim::initial_conditions(&given).unwrap(),
        (p.state, p.controller)
    );
    given
}

/// Largest |x − mean| over the first `seconds` of a channel, relative to |mean|.
fn start_deviation(r: &Record, name: &str, seconds: f64, mean: f64) -> f64 {
    let (t, x) = (r.column("Time").unwrap(), r.column(name).unwrap());
    t.iter()
        .zip(x)
        .filter(|(t, _)| **t <= seconds)
        .map(|(_, x)| ((x - mean) / mean).abs())
        .fold(0.0, f64::max)
}

/// The check at one steady wind in still water: over the first 60 s of a 600 s run
/// from the trim, surge, platform pitch and rotor speed stay within 2 % of their mean over the
/// last 200 s, and the trim is within 1 % of that settled mean. The three quantities are far
/// from zero at these winds (surge > 10 m, pitch > 2°, > 9 rpm: asserted), so relative
/// bounds are meaningful; a NaN fails every comparison. `extra` are further overrides.
fn check_trimmed_start(wind: f64, extra: &[&str]) {
    let wind_set = format!("wind.speed={wind}");
    let s = default(&[&[wind_set.as_str(), "simulation.duration=600"], extra].concat());
    let p = trimmed(&s);
    // With flexible DOFs the start settles the structure after the trim, so the operating
    // point's rest state is not the start and the scenario runs in its own trim mode.
    let start = match extra {
        [] => started_at(&s, &p),
        _ => s.clone(),
    };
    let out = cpu::run(&start, &RunOptions::default());
    assert_eq!(out.status, Status::Ok);
    let r = &out.record;
    let cases = [
        ("PtfmSurge", p.platform[0], 10.0),
        ("PtfmPitch", p.platform[4].to_degrees(), 2.0),
        ("RotSpeed", p.rotor_speed * RPM, 9.0),
    ];
    for (name, trim_value, floor) in cases {
        let mean = r.tail_mean(name, 200.0);
        assert!(mean > floor, "{wind} m/s: {name} mean {mean}");
        let start = start_deviation(r, name, 60.0, mean);
        let settled = (trim_value / mean - 1.0).abs();
        eprintln!(
            "{wind} m/s {name}: trim {trim_value:.4}, settled mean {mean:.4} ({:+.3} %), \
             first 60 s within {:.3} %",
            100.0 * (trim_value / mean - 1.0),
            100.0 * start
        );
        assert!(
            start <= 0.02,
            "{wind} m/s: {name} first 60 s off by {start}"
        );
        assert!(settled <= 0.01, "{wind} m/s: {name} trim off by {settled}");
    }
}

#[test]
fn trimmed_start_at_8_ms_is_steady() {
    check_trimmed_start(8.0, &[]);
}

#[test]
fn trimmed_start_at_rated_wind_is_steady() {
    check_trimmed_start(11.4, &[]);
}

#[test]
fn trimmed_start_at_18_ms_is_steady() {
    check_trimmed_start(18.0, &[]);
}

/// The same with the blades' flap 1, flap 2 and edge 1 (`[model.dofs]`): the trim balances the
/// torque of the blades deflected statically under its loads, ≈ 6 m at the tip, which take
/// ≈ 0.3 % of the power at rated; balanced on the undeflected rotor the run started 0.6° into
/// pitch control and the rotor fell to 11.3 rpm within 15 s (5 % off the settled speed).
#[test]
fn trimmed_start_with_the_blade_dofs_is_steady() {
    let blades = [
        "model.dofs.flap1=true",
        "model.dofs.flap2=true",
        "model.dofs.edge1=true",
    ];
    check_trimmed_start(11.4, &blades);
}

#[test]
fn region_2_rotor_speed_follows_the_optimal_tip_speed_ratio() {
    // TP-500-38060 §7.1: region 2 tracks the peak Cp at TSR 7.55 (fig. 9-1), so at 8 m/s
    // Ω = 7.55 · 8 / 63 rad/s = 9.155 rpm. 2 %: the BEM's own Cp peak is at TSR 7.65 (+1.3 %,
    // VERIFICATION.md) and the floating rotor's ≈ 7.6° tilt (shaft + mean platform pitch)
    // lowers the rotor-normal wind by 0.5 % against the fixed-bottom 5°.
    let p = trimmed(&default(&["wind.speed=8"]));
    let rpm = p.rotor_speed * RPM;
    let reference = 7.55 * 8.0 / 63.0 * RPM;
    eprintln!("8 m/s: {rpm:.3} rpm vs {reference:.3} rpm");
    assert_eq!(p.region, Region::TorqueLaw);
    assert!((rpm / reference - 1.0).abs() <= 0.02, "{rpm} rpm");
    assert!(p.pitch.abs() < 1e-12, "pitch {} rad", p.pitch);
}

#[test]
fn region_3_pitch_follows_the_schedule() {
    // TP-500-38060 table 7-1: pitch at rated speed (12.1 rpm) of the fixed-bottom rotor,
    // 6.60° at 13 m/s, 14.92° at 18 m/s, 23.47° at 25 m/s. 1°: the floating rotor's mean
    // pitch (2–3.6°) tilts it further out of the wind, lowering the pitch needed by
    // 0.1–0.2°, and the sheared wind and the BEM (VERIFICATION.md: 14.64° at 18 m/s in the
    // settled run) account for the rest; 1° is less than the change of 1 m/s of wind.
    for (wind, published) in [(13.0, 6.60), (18.0, 14.92), (25.0, 23.47)] {
        let s = default(&[&format!("wind.speed={wind}")]);
        let p = trimmed(&s);
        let pitch = p.pitch.to_degrees();
        eprintln!("{wind} m/s: pitch {pitch:.3}° vs {published}°");
        assert_eq!(p.region, Region::PitchControl);
        // Integral action: above rated the rotor turns at the reference speed exactly.
        let reference = s.controller.reference_speed / s.drivetrain.gearbox_ratio;
        assert!((p.rotor_speed / reference - 1.0).abs() < 1e-12);
        assert!((pitch - published).abs() <= 1.0, "{wind} m/s: {pitch}°");
        // The PI law outputs the trimmed pitch at zero speed error.
        let c = &p.controller;
        let gk = s.controller.gain_schedule(c.pitch);
        assert!((gk * s.controller.ki * c.speed_error_integral - p.pitch).abs() < 1e-12);
    }
}

#[test]
fn parked_rotor_trims_to_the_platform_alone() {
    // No wind: no aerodynamic load, the rotor at rest, the controller's steady state at zero
    // speed (minimum pitch, no torque). The platform's own equilibrium holds in a run from it:
    // over 200 s no DOF moves more than 1 mm or 10⁻⁵ rad (a 5 m surge decay moves metres).
    let s = default(&["wind.speed=0", "simulation.duration=200"]);
    let p = trimmed(&s);
    assert_eq!(p.region, Region::Parked);
    assert_eq!(
        (p.rotor_speed, p.thrust, p.generator_torque),
        (0.0, 0.0, 0.0)
    );
    let out = cpu::run(&started_at(&s, &p), &RunOptions::default());
    assert_eq!(out.status, Status::Ok);
    for (i, name) in fowt::channels::PLATFORM_DOFS.iter().enumerate() {
        let x = out.record.column(name).unwrap();
        let (scale, bound) = if i < 3 {
            (1.0, 1e-3)
        } else {
            (PI / 180.0, 1e-5)
        };
        let drift = x
            .iter()
            .map(|v| (v * scale - p.platform[i]).abs())
            .fold(0.0, f64::max);
        assert!(drift <= bound, "{name} moves {drift}");
    }
}

#[test]
fn given_mode_is_todays_start() {
    let s = default(&[
        "initial.mode=given",
        "initial.pitch=3",
        "initial.platform=[1,0,0,0,2,0]",
    ]);
    assert_eq!(s.initial.mode, InitialMode::Given);
    let (x, c) = trim::initial_conditions(&s).unwrap();
    assert_eq!(x, System::initial_state(&s));
    assert_eq!(x.len(), STATE_LEN);
    let n = s.drivetrain.gearbox_ratio;
    let expected = ControllerState::initial(&s.controller, n * x[ROTOR_SPEED], 3f64.to_radians());
    assert_eq!(c, expected);
    assert_eq!(default(&[]).initial.mode, InitialMode::Trim);
}

#[test]
fn unknown_mode_is_refused_with_the_field() {
    let e = scenario::load(
        Path::new("scenarios/oc3_hywind.toml"),
        &["initial.mode=settled".to_string()],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("initial.mode") && e.contains("trim"), "{e}");
}

#[test]
fn fowt_trim_prints_the_operating_point() {
    let out = Command::new(env!("CARGO_BIN_EXE_fowt"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "trim",
            "scenarios/oc3_hywind.toml",
            "--set",
            "wind.speed=18",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let p = trimmed(&default(&["wind.speed=18"]));
    let expected = [
        ("RotSpeed", p.rotor_speed * RPM),
        ("BldPitch1", p.pitch.to_degrees()),
        ("GenTq", p.generator_torque / 1e3),
        ("RotThrust", p.thrust / 1e3),
        ("PtfmSurge", p.platform[0]),
        ("PtfmSway", p.platform[1]),
        ("PtfmHeave", p.platform[2]),
        ("PtfmRoll", p.platform[3].to_degrees()),
        ("PtfmPitch", p.platform[4].to_degrees()),
        ("PtfmYaw", p.platform[5].to_degrees()),
    ];
    for (key, value) in expected {
        let printed = v[key].as_f64().unwrap_or(f64::NAN);
        assert!(
            (printed - value).abs() <= 1e-9 * value.abs().max(1.0),
            "{key}: {printed}"
        );
    }
    assert_eq!(v["region"], "pitch_control");
}

#[test]
fn trim_is_where_an_untrimmed_run_settles() {
    // The comparison with today's start (platform undisplaced, 12.1 rpm, pitch 0) at
    // rated wind: that run overshoots its mean surge by ≈ 25 % early on, so it fails the 2 %
    // start check, and its mean over the last 200 s of 1200 s (ζ ≈ 7 %, T ≈ 125 s for surge:
    // the start-up transient has decayed to < 10⁻³ of its size) is where the trim says it settles:
    // surge, platform pitch and rotor speed within 1 %.
    let s = default(&["initial.mode=given", "simulation.duration=1200"]);
    let p = trimmed(&s);
    let out = cpu::run(&s, &RunOptions::default());
    assert_eq!(out.status, Status::Ok);
    let r = &out.record;
    let surge = r.tail_mean("PtfmSurge", 200.0);
    let overshoot = r
        .column("PtfmSurge")
        .unwrap()
        .iter()
        .fold(0.0, |m: f64, x| m.max(*x))
        / surge
        - 1.0;
    eprintln!(
        "untrimmed start: surge overshoot {:.1} %",
        100.0 * overshoot
    );
    assert!(start_deviation(r, "PtfmSurge", 60.0, surge) > 0.02);
    for (name, trim_value) in [
        ("PtfmSurge", p.platform[0]),
        ("PtfmPitch", p.platform[4].to_degrees()),
        ("RotSpeed", p.rotor_speed * RPM),
    ] {
        let mean = r.tail_mean(name, 200.0);
        let error = trim_value / mean - 1.0;
        eprintln!(
            "untrimmed start {name}: settled {mean:.4}, trim {trim_value:.4} ({:+.3} %)",
            100.0 * error
        );
        assert!(
            error.abs() <= 0.01,
            "{name}: trim {trim_value} vs settled {mean}"
        );
    }
}
