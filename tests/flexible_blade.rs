//! The flexible blades in the coupled model of the OC3-Hywind system
//! (src/model/structure/blade.rs): blade free decays against the isolated clamped blade and
//! Jonkman et al. 2009 (NREL/TP-500-38060) Table 9-1, the centrifugal stiffening against
//! the Southwell form, the mean tip deflection at rated wind against a static estimate, and
//! the cost of the blade DOFs.

mod common;

use common::check::{self, Worst};
use fowt::cpu::{RunOptions, run};
use fowt::model::bem;
use fowt::model::coupled::{self, BLADE, Inputs, ROTOR_SPEED, System, Workspace};
use fowt::model::rk4;
use fowt::model::structure::blade::{BladeFrame, FlexibleBlades};
use fowt::model::waves::Sea;
use fowt::model::wind::{Wind, WindSeries};
use fowt::scenario::{self, Scenario};
use fowt::stats::decay;
use nalgebra::{DMatrix, Matrix3};
use std::path::Path;

const BLADE_DOFS: [&str; 3] = [
    "model.dofs.flap1=true",
    "model.dofs.flap2=true",
    "model.dofs.edge1=true",
];

fn load(sets: &[&str]) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/oc3_hywind.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    scenario::load(&path, &sets).expect("scenario loads")
}

fn with_blades(extra: &[&str]) -> Scenario {
    let sets: Vec<&str> = BLADE_DOFS.iter().chain(extra).copied().collect();
    load(&sets)
}

fn blades(sys: &System) -> &FlexibleBlades {
    sys.blades.as_ref().expect("blade DOFs on")
}

/// The lowest undamped frequency (Hz) of `k` against `m` for the modes where `keep`.
fn lowest_hz(k: &Matrix3<f64>, m: &Matrix3<f64>, keep: [bool; 3]) -> f64 {
    let idx: Vec<usize> = (0..3).filter(|&i| keep[i]).collect();
    let d = |a: &Matrix3<f64>| DMatrix::from_fn(idx.len(), idx.len(), |i, j| a[(idx[i], idx[j])]);
    let (values, _) =
        fowt::model::structure::modes::generalised_eigen(&d(k), &d(m)).expect("mass positive");
    values[0].max(0.0).sqrt() / std::f64::consts::TAU
}

/// A free decay of blade 1's mode `mode` (0 flap 1, 2 edge 1) released from `amplitude` (m)
/// off its static deflection: rotor at `rpm`, no wind, still water, the rotor locked when
/// `rpm` is 0 (else spinning freely in still air of density `air_density`), tower rigid.
/// Returns the decay of blade 1's coordinate and the system.
fn blade_decay(mode: usize, amplitude: f64, rpm: f64, air_density: f64) -> (decay::Decay, System) {
    let mut s = with_blades(&["initial.mode=given", "initial.pitch=0"]);
    s.environment.air_density = air_density;
    let sys = System::new(&s);
    let sea = Sea::still(s.environment.water_depth, s.environment.gravity);
    let wind = Wind::Hub(WindSeries::steady(0.0));
    let inputs = Inputs {
        sea: &sea,
        wind: &wind,
        generator_torque: 0.0,
        pitch: 0.0,
        rotor_locked: rpm == 0.0,
    };
    let mut x = [0.0; coupled::STATE_LEN];
    x[ROTOR_SPEED] = rpm * std::f64::consts::PI / 30.0;
    let mut x = coupled::settle_structure(&sys, &inputs, 0.0, &x).expect("settles");
    x[BLADE + mode] += amplitude;
    let mut ws = Workspace::new(&sys);
    // dt = 5 ms: ≥ 180 steps a period of every blade mode (≤ 2 Hz), RK4's error ∝ (ω dt)⁴
    // far below the bounds; 24 s hold 16 flap and 26 edge periods.
    let dt = 5e-3;
    let (mut t, mut q) = (Vec::new(), Vec::new());
    for i in 0..4800 {
        t.push(i as f64 * dt);
        q.push(x[BLADE + mode]);
        x = rk4::step(&x, i as f64 * dt, dt, |t, x| {
            coupled::derivative(&sys, &inputs, t, x, &mut ws)
        })
        .expect("evaluates");
    }
    check::all_finite("blade coordinate", mode, &q);
    let got = decay::analyse(&t, &q, 0.02).expect("it oscillates");
    (got, sys)
}

/// The squared frequency ratio of a blade mode carried by the free floating body, from the
/// static condensation of the platform's six rigid-body DOFs (mooring and hydrostatics are
/// two orders softer than the blade at its frequency, so the platform acts as its mass
/// matrix M_p; the structure's alone here, without the added mass, which makes the base
/// heavier still: an upper bound of the shift): `f² / f₀² = 1 / (1 − cᵀ M_p⁻¹ c / M_b)`, c the blade
/// mode's coupling column `[S; H]`.
fn base_mass_ratio(sys: &System, mode: usize) -> f64 {
    let b = blades(sys);
    let frame = BladeFrame::new(&sys.rotor, 0, 0.0, 0.0);
    let s = b.first_moments(&frame)[mode];
    let h = b.angular_moments(&frame, &sys.rotor.apex)[mode];
    let c = nalgebra::Vector6::new(s.x, s.y, s.z, h.x, h.y, h.z);
    let m = sys.structure.mass_matrix(&nalgebra::Matrix3::identity());
    let solved = m.cholesky().expect("mass positive").solve(&c);
    c.dot(&solved) / b.mass[(mode, mode)]
}

/// Blade 1 at azimuth 0 (up), still: its clamped frequency of mode `mode` (0 flap 1, 2 edge
/// 1) with the weight's axial compression, the model's own K* at Ω = 0, Hz.
fn clamped_hz(sys: &System, mode: usize) -> f64 {
    let b = blades(sys);
    let frame = BladeFrame::new(&sys.rotor, 0, 0.0, 0.0);
    let g = nalgebra::Vector3::new(0.0, 0.0, -sys.environment.gravity);
    let k = b.effective_stiffness(&frame, &sys.rotor.shaft_axis(), 0.0, &g);
    // The flap pair for flap 1, the edge mode alone (the stiffness has no flap–edge terms).
    let keep = if mode == 2 {
        [false, false, true]
    } else {
        [true, true, false]
    };
    lowest_hz(&k, &b.mass, keep)
}

/// Table 9-1 of Jonkman et al. 2009, NREL/TP-500-38060 (FAST column), Hz: the onshore
/// turbine's blade 1st asymmetric flapwise (yaw, pitch) and 1st asymmetric edgewise (yaw)
/// modes.
const TABLE_9_1_FLAP: [f64; 2] = [0.6664, 0.6675];
const TABLE_9_1_EDGE: f64 = 1.0793;

#[test]
fn a_parked_blade_rings_at_its_clamped_frequency() {
    let mut worst = Worst::new("parked blade decay vs Table 9-1");
    for (mode, name) in [(0, "flap 1"), (2, "edge 1")] {
        let (got, sys) = blade_decay(mode, 0.3, 0.0, 1.225);
        let f0 = clamped_hz(&sys, mode);
        let ratio = base_mass_ratio(&sys, mode);
        let carried = f0 / (1.0 - ratio).sqrt();
        println!(
            "{name}: decay {:.4} Hz (ζ {:.4}, {} extremes), clamped {f0:.4} Hz, base mass \
             ratio {ratio:.2e} → {carried:.4} Hz",
            got.frequency_hz, got.damping_ratio, got.extremes
        );
        assert!(ratio < 0.05, "{name}: the base is much heavier than the blade: {ratio}");
        // Between the clamped blade and the blade on the free base (the platform's
        // structural mass only, the largest shift), with 2e-3 for the decay's extremes
        // interpolated between 5 ms samples and the other blades' and modes' weak coupling
        // through the base. Measured: flap 1 0.6672 Hz in [0.6652, 0.6694], edge 1 1.0808 Hz
        // in [1.0801, 1.0891].
        let (low, high) = (f0 * (1.0 - 2e-3), carried * (1.0 + 2e-3));
        let f = check::finite("decay frequency", name, got.frequency_hz);
        assert!(
            (low..=high).contains(&f),
            "{name}: {f} Hz outside [{low}, {high}]"
        );
        // Table 9-1 (onshore, rotor parked): one blade's mode against the asymmetric ones,
        // 3 % (the tolerance; there the onshore tower and the drivetrain move them
        // by < 1 % from the isolated blade). The collective flap, 0.6993 Hz, is raised by the
        // onshore tower's fore-aft coupling that a rigid tower on the floating base lacks, so
        // it is not comparable. Measured: +0.12 % / −0.04 % flap, +0.14 % edge.
        let published: &[f64] = if mode == 0 {
            &TABLE_9_1_FLAP[..2]
        } else {
            std::slice::from_ref(&TABLE_9_1_EDGE)
        };
        for want in published {
            worst.compare(f, *want, *want, name);
        }
    }
    assert_eq!(worst.count(), 3);
    worst.assert_within(0.03);
}
