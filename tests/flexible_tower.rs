//! The flexible tower in the coupled model of the OC3-Hywind system
//! (src/model/structure/tower.rs): its linearised frequencies against BModes', the mean
//! tower-top deflection against a static beam, the platform's free decays against the rigid
//! model's, and the `[model.dofs]` input checks.

mod common;

use common::check::{self, Worst};
use fowt::cpu::decay::free_decay;
use fowt::cpu::modes::system_modes;
use fowt::cpu::{RunOptions, run};
use fowt::scenario::{self, Scenario};
use std::path::Path;

const ALL_TOWER: [&str; 4] = [
    "model.dofs.tower_fa1=true",
    "model.dofs.tower_fa2=true",
    "model.dofs.tower_ss1=true",
    "model.dofs.tower_ss2=true",
];

fn load(sets: &[&str]) -> Result<Scenario, scenario::error::ScenarioError> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/oc3_hywind.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    scenario::load(&path, &sets)
}

/// The mean of channel `name` over the second half of a run (after its start-up).
fn second_half_mean(out: &fowt::cpu::RunOutput, name: &str) -> f64 {
    let c = out.record.column(name).expect(name);
    let tail = &c[c.len() / 2..];
    check::all_finite(name, "tail", tail);
    tail.iter().sum::<f64>() / tail.len() as f64
}

fn flexible(extra: &[&str]) -> Scenario {
    let sets: Vec<&str> = ALL_TOWER.iter().chain(extra).copied().collect();
    load(&sets).expect("the flexible scenario loads")
}

/// BModes' first tower bending pair of the OC3-Hywind system (fore-aft, side-to-side; the
/// tower on the floating platform with the RNA as its tip body), Hz: quoted in
/// /work/shared/data/nrel5mw/elastodyn_modes.toml [published_frequencies.oc3_hywind] from
/// SMI-Lab-Inha/pybmodes ("BModes' 0.4816 / 0.4908 Hz", the BModes reference run of
/// OC3Hywind.bmi); Jonkman 2010, NREL/TP-500-47535 quotes 0.482 Hz for the fore-aft one.
const BMODES_OC3_TOWER_HZ: [f64; 2] = [0.4816, 0.4908];

#[test]
fn first_tower_modes_on_the_floating_platform_match_bmodes() {
    let modes = system_modes(&flexible(&[])).expect("linearised");
    let frequency = |name: &str| {
        let of: Vec<f64> = modes
            .iter()
            .filter(|m| m.coordinate == name)
            .map(|m| m.frequency_hz)
            .collect();
        assert_eq!(of.len(), 1, "one mode of {name} in {modes:?}");
        check::finite("frequency", name, of[0])
    };
    let tower = [frequency("TFA1"), frequency("TSS1")];
    let mut worst = Worst::new("first tower mode vs BModes");
    for (got, want) in check::zip("modes", &tower, &BMODES_OC3_TOWER_HZ) {
        worst.add((got / want - 1.0).abs(), *want);
    }
    // 3 %, the tolerance for published frequencies: fowt keeps two assumed modes
    // (ElastoDyn's) where BModes solves the beam by finite elements, and the rotor's
    // rotary inertia and the platform's added mass enter each differently. Measured: −0.54 %
    // fore-aft (0.4790 Hz), −0.12 % side-to-side (0.4902 Hz).
    assert!(worst.error() < 0.03, "{worst}");
}

/// Static loads on the tower in its own (body) frame: a tip force `force` (along x) and
/// moment `moment` (about y) at the top, the weight of the mass on top `top_weight` and of
/// the tower's own mass along the tower, and a transverse specific load `lateral` (m/s², on
/// the tower's mass per length).
struct TowerLoads {
    force: f64,
    moment: f64,
    top_weight: f64,
    axial: f64,
    lateral: f64,
}

/// The tower-top deflection of the Euler–Bernoulli cantilever of the OC3 tower's table
/// (EI_FA, mass per length), clamped at the tower base, under `loads`, with the second-order
/// moment of the axial loads on the deflected shape (P-δ): curvature `w'' = M(z)/EI(z)`,
/// `M(z) = F (L − z) + M_top + ∫_z^L (q (ζ − z) + a m(ζ) (w(ζ) − w(z))) dζ + W_top (w(L) − w(z))`
/// (Timoshenko & Gere, "Theory of Elastic Stability", §2.1), integrated twice by trapezoids on
/// 800 intervals and iterated on w to a fixed point.
fn beam_tip_deflection(s: &Scenario, loads: &TowerLoads) -> f64 {
    let tower = s.tower.as_ref().expect("flexible");
    let length = tower.top.z - s.topside.tower_base_z;
    let table = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/data/nrel5mw/tower_oc3.csv");
    let beam = fowt::model::structure::beam::read_tower(&table, length).expect("tower table");
    let n = 800;
    let h = length / n as f64;
    let z: Vec<f64> = (0..=n).map(|k| k as f64 * h).collect();
    let mass: Vec<f64> = z.iter().map(|z| beam.section(z / length).mass).collect();
    let ei: Vec<f64> = z
        .iter()
        .map(|z| beam.section(z / length).stiffness[0])
        .collect();
    let integrate = |f: &[f64]| -> Vec<f64> {
        let mut acc = vec![0.0; f.len()];
        for k in 1..f.len() {
            acc[k] = acc[k - 1] + 0.5 * h * (f[k - 1] + f[k]);
        }
        acc
    };
    let mut w = vec![0.0; n + 1];
    for _ in 0..20 {
        let moment: Vec<f64> = (0..=n)
            .map(|k| {
                let above = (k..=n).map(|j| {
                    let weight = if j == k || j == n { 0.5 } else { 1.0 };
                    let dm = weight * h * mass[j];
                    dm * (loads.lateral * (z[j] - z[k]) + loads.axial * (w[j] - w[k]))
                });
                loads.force * (length - z[k])
                    + loads.moment
                    + loads.top_weight * (w[n] - w[k])
                    + above.sum::<f64>()
            })
            .collect();
        let curvature: Vec<f64> = moment.iter().zip(&ei).map(|(m, ei)| m / ei).collect();
        w = integrate(&integrate(&curvature));
    }
    w[n]
}

#[test]
fn mean_tower_top_deflection_matches_a_static_beam() {
    // Steady rated wind: thrust, the pitched platform's weight components and the rotor's
    // overhang bend the tower; compare the mean over the second half of a 60 s run (the
    // tower starts settled, fowt's settle_tower) with the static beam under the same loads.
    let s = flexible(&["simulation.duration=60"]);
    let out = run(&s, &RunOptions::default());
    let mean = |name: &str| second_half_mean(&out, name);
    let (thrust, pitch) = (mean("RtAeroFxh") * 1e3, mean("PtfmPitch").to_radians());
    let g = s.environment.gravity;
    let tower = s.tower.as_ref().expect("flexible");
    let top = tower.top;
    // Tip loads in the tower's (body) frame: the thrust along the tilted shaft at the apex,
    // the nacelle's and the rotor's weight, g (sin θ, 0, −cos θ) in body axes, at their
    // centres; the moment about y of each force F at d from the top is d_z F_x − d_x F_z.
    let shaft = s.rotor.shaft_axis();
    let m = &s.document["turbine"]["masses"];
    let nacelle_mass = m["nacelle_mass_kg"].as_float().expect("nacelle");
    let nacelle = top
        + fowt::model::frame::Vec3::new(
            m["nacelle_cm_downwind_m"].as_float().expect("x"),
            0.0,
            m["nacelle_cm_above_yaw_bearing_m"].as_float().expect("z"),
        );
    let gravity = fowt::model::frame::Vec3::new(g * pitch.sin(), 0.0, -g * pitch.cos());
    let loads = [
        (shaft * thrust, s.rotor.apex),
        (gravity * nacelle_mass, nacelle),
        (gravity * s.drivetrain.rotor_mass, s.rotor.apex),
    ];
    let force: f64 = loads.iter().map(|(f, _)| f.x).sum();
    let moment: f64 = loads
        .iter()
        .map(|(f, p)| {
            let d = p - top;
            d.z * f.x - d.x * f.z
        })
        .sum();
    let top_mass = nacelle_mass + s.drivetrain.rotor_mass;
    let first_order = TowerLoads {
        force,
        moment,
        top_weight: 0.0,
        axial: 0.0,
        lateral: g * pitch.sin(),
    };
    let second_order = TowerLoads {
        top_weight: top_mass * g * pitch.cos(),
        axial: g * pitch.cos(),
        ..first_order
    };
    let linear = beam_tip_deflection(&s, &first_order);
    let beam = beam_tip_deflection(&s, &second_order);
    let got = mean("TTDspFA");
    // The axial load's P-δ moment adds 2.8 % here (0.4568 → 0.4697 m), so the beam keeps it.
    assert!(beam > linear && beam < 1.1 * linear, "{linear} {beam}");
    // 6 %: the beam has neither the rotor's aerodynamic moment about the hub (wind shear
    // and tilt, ≈ 1 MN·m, ≈ 1.5 % of the deflection) nor the top's rotation of the thrust,
    // and the assumed modes approximate the beam's static shape by two fixed shapes.
    // Measured: 0.4851 m vs 0.4697 m (+3.3 %).
    let error = check::finite("TTDspFA", "mean", got) / beam - 1.0;
    assert!(error.abs() < 0.06, "TTDspFA {got} m, beam {beam} m");
}

#[test]
fn platform_decay_periods_barely_move_with_the_flexible_tower() {
    let rigid = load(&[]).expect("rigid");
    let flex = flexible(&[]);
    for (dof, amplitude, duration) in [(0, 10.0, 600.0), (2, 2.0, 200.0), (4, 0.05, 200.0)] {
        let period = |s: &Scenario| {
            free_decay(s, dof, amplitude, duration)
                .decay
                .expect("it oscillates")
                .period_s
        };
        let change = period(&flex) / period(&rigid) - 1.0;
        check::finite("period change", dof, change);
        if dof == 4 {
            // A softer system has a longer pitch period: the tower's bending adds to the
            // platform's rotation under the same restoring moment. Measured +0.80 %
            // (29.95 → 30.19 s).
            assert!(
                change > 0.0 && change < 0.03,
                "pitch period change {change}"
            );
        } else {
            // The bound: surge and heave hardly involve the tower's bending.
            // Measured +0.018 % surge, −0.0003 % heave.
            assert!(change.abs() < 0.02, "DOF {dof} period change {change}");
        }
    }
}

#[test]
fn dofs_the_coupled_model_lacks_are_refused_by_name() {
    let err = load(&["model.dofs.tower_fa3=true"])
        .expect_err("an unknown DOF is refused")
        .to_string();
    assert!(err.contains("tower_fa3"), "{err}");
}

#[test]
fn the_default_step_integrates_the_tower_modes() {
    // The design case (turbulent rated wind, JONSWAP Hs 6 m) at the default dt = 0.05 s and
    // at half of it: RK4's error on a mode of frequency f grows as (2π f dt)⁴, so the first
    // tower modes (0.48 Hz, 2π f dt = 0.15) are integrated to a fraction of a per cent and
    // the second ones (2.7 and 4.0 Hz, 0.84 and 1.26, inside RK4's stability limit 2.8) are
    // damped a little by the scheme.
    use common::design::{run_at, std_after_transient as std};
    let (default, half) = (run_at(&ALL_TOWER, "0.05"), run_at(&ALL_TOWER, "0.025"));
    for (channel, bound) in [
        // The loads a design is sized by, and the first modes: within 0.5 % (measured here:
        // TwrBsMyt −0.05 %, TwrBsMxt −0.29 %, TTDspFA −0.05 %, TTDspSS −0.01 %; over 600 s
        // at dt 0.05 vs 0.0125: TTDspFA −0.04 %, TwrBsMyt −0.04 %, TwrBsMxt +0.3 %).
        ("TwrBsMyt", 0.005),
        ("TwrBsMxt", 0.005),
        ("TTDspFA", 0.005),
        ("TTDspSS", 0.005),
        // The second side-to-side mode (4.0 Hz) loses a little of its small response to the
        // scheme's damping (measured −2.2 % here, −1.8 % over 600 s): within 5 %.
        ("Q_TSS2", 0.05),
    ] {
        let (a, b) = (std(&default, channel), std(&half, channel));
        let change = check::finite(channel, "std change", a / b - 1.0);
        assert!(
            change.abs() < bound,
            "{channel}: std {a} at dt 0.05, {b} at 0.025"
        );
    }
}

#[test]
fn tower_top_and_base_shear_differ_by_the_tower_weight() {
    // Newton for the tower alone, rigid, in steady rated wind after the start-up: the mean
    // fore-aft shear at its base less that at its top (YawBrFxp, the RNA's load on it) is the
    // tower's weight component along the pitched platform's x axis, m_tower g sin θ (no aero
    // load on the tower, and the accelerations average out over the steady oscillation).
    let s = load(&["simulation.duration=120"]).expect("rigid");
    let out = run(&s, &RunOptions::default());
    let mean = |name: &str| second_half_mean(&out, name);
    let tower_mass = s.topside.mass.mass - s.topside.rna.mass;
    let pitch = mean("PtfmPitch").to_radians();
    let expected = tower_mass * s.environment.gravity * pitch.sin() / 1e3;
    let difference = mean("TwrBsFxt") - mean("YawBrFxp");
    // 1e-4: in steady wind the platform has settled, its accelerations are noise-level
    // (measured: 4.8e-8); a sign or frame error in either channel is of order one.
    let error = check::finite("shear difference", "mean", difference) / expected - 1.0;
    assert!(
        error.abs() < 1e-4,
        "{difference} kN vs m g sin θ = {expected} kN"
    );
}
