//! Verification of the unsteady and skewed-inflow aerodynamic submodels (issue #16 items 1–4)
//! as standalone models: tower influence against the potential flow past a cylinder, the
//! skewed-wake correction's azimuthal sign, Øye's dynamic inflow against its closed-form step
//! response, and the HGM dynamic-stall model on the NREL 5 MW airfoils. Run with
//! `--nocapture` to see the measured numbers.

mod common;

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::Path;

use common::aero::assert_dynamic_stall_loop;
use common::check::{Worst, largest, smallest};
use fowt::model::airfoil::Polar;
use fowt::model::dynamic_inflow::{InflowState, OYE_COUPLING, TimeConstants, tau1};
use fowt::model::frame::Vec3;
use fowt::model::rk4;
use fowt::model::skew::{self, PITT_PETERS};
use fowt::model::tower_influence::{TowerInfluenceModels, added_velocity};
use fowt::model::unsteady_airfoil::{HgmAirfoil, HgmState, SectionInputs, UnsteadyCoefficients};
use fowt::scenario::tables::{read_polar, read_tower_table};

const DATA: &str = "scenarios/data/nrel5mw";

fn data(file: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(DATA).join(file)
}

// ---------------------------------------------------------------------------------------
// Tower influence

/// The OC3 tower's diameter at `elevation` (m above SWL), linear in the r-test AeroDyn table.
fn tower_diameter(elevation: f64) -> f64 {
    let t = read_tower_table(&data("tower_oc3.csv")).expect("tower table");
    let i = t
        .elevation
        .partition_point(|&z| z <= elevation)
        .clamp(1, t.elevation.len() - 1);
    let w = (elevation - t.elevation[i - 1]) / (t.elevation[i] - t.elevation[i - 1]);
    t.diameter[i - 1] + w * (t.diameter[i] - t.diameter[i - 1])
}

/// The potential flow past a cylinder of radius `rt` in the wind `w` along x̂, at polar
/// coordinates (r, θ) about its axis: u = W (1 − (R/r)² cos 2θ), v = −W (R/r)² sin 2θ,
/// from F(ζ) = W (ζ + R²/ζ) (Batchelor 1967 §6.4), written out here independently of the
/// model's Cartesian form.
fn cylinder_flow(w: f64, rt: f64, r: f64, theta: f64) -> [f64; 2] {
    let q = (rt / r).powi(2);
    [
        w * (1.0 - q * (2.0 * theta).cos()),
        -w * q * (2.0 * theta).sin(),
    ]
}

#[test]
fn tower_potential_flow_matches_the_cylinder_formula() {
    let potential = TowerInfluenceModels {
        potential: true,
        shadow: false,
    };
    // An element 60 m above SWL: at r = 30 m from the hub (90 m) it passes the tower there.
    let diameter = tower_diameter(60.0);
    let rt = diameter / 2.0;
    // A tower tilted 5° (platform pitch) with a wind 30° off x and a component along the
    // tower axis, minus a tower velocity: the model must use the relative wind normal to the
    // axis. x̂, ŷ, W built here from the geometry.
    let tilt = 5f64.to_radians();
    let axis = Vec3::new(tilt.sin(), 0.0, tilt.cos());
    let wind = Vec3::new(
        11.4 * 30f64.to_radians().cos(),
        11.4 * 30f64.to_radians().sin(),
        0.4,
    );
    let tower_velocity = Vec3::new(0.7, -0.2, 0.1);
    let rel = wind - tower_velocity;
    let normal = rel - rel.dot(&axis) * axis;
    let w = normal.norm();
    let x_hat = normal / w;
    let y_hat = axis.cross(&x_hat);
    let mut worst = Worst::new("tower potential flow (|Δv| / W)");
    for &r_over in &[1.2, 1.5, 2.0, 3.0, 5.0, 10.0, 20.0] {
        for k in 0..24 {
            let theta = f64::from(k) * PI / 12.0 + 0.01;
            let r = r_over * rt;
            let offset = r * (theta.cos() * x_hat + theta.sin() * y_hat);
            let got = rel + added_velocity(potential, offset, axis, diameter, 1.0, rel);
            let [u, v] = cylinder_flow(w, rt, r, theta);
            let want = u * x_hat + v * y_hat + rel.dot(&axis) * axis;
            worst.compare_norm(got.as_slice(), want.as_slice(), w, (r_over, k));
        }
    }
    println!("{worst}  (tower diameter at 60 m: {diameter:.3} m)");
    // Same formula in two coordinate systems: round-off only (|v| ≤ 2W, ~1e-16 each).
    worst.assert_within(1e-12);

    // Signs: upstream on the axis of the wind the flow slows (stagnation at the surface:
    // u = W (1 − (R/r)²)); abeam it speeds up to W (1 + (R/r)²); the deficit is symmetric
    // in ±y and the cross flow antisymmetric.
    let at = |r_over: f64, theta: f64| {
        let offset = r_over * rt * (theta.cos() * x_hat + theta.sin() * y_hat);
        let d = added_velocity(potential, offset, axis, diameter, 1.0, rel);
        [d.dot(&x_hat), d.dot(&y_hat)]
    };
    let upstream = at(2.0, PI);
    assert!((upstream[0] + w / 4.0).abs() < 1e-12 * w, "{upstream:?}");
    let abeam = at(2.0, PI / 2.0);
    assert!((abeam[0] - w / 4.0).abs() < 1e-12 * w, "{abeam:?}");
    for theta in [0.3, 1.1, 2.0, 2.9] {
        let (p, m) = (at(1.7, theta), at(1.7, -theta));
        assert!((p[0] - m[0]).abs() < 1e-12 * w && (p[1] + m[1]).abs() < 1e-12 * w);
        assert!(p[1] != 0.0);
    }
}

#[test]
fn tower_shadow_adds_a_downwind_deficit_only() {
    let both = TowerInfluenceModels {
        potential: true,
        shadow: true,
    };
    let potential = TowerInfluenceModels {
        potential: true,
        shadow: false,
    };
    let (axis, wind, diameter, cd) = (Vec3::z(), Vec3::new(10.0, 0.0, 0.0), 6.0, 1.0);
    let shadow_of = |offset: Vec3| {
        (added_velocity(both, offset, axis, diameter, cd, wind)
            - added_velocity(potential, offset, axis, diameter, cd, wind))
        .x
    };
    // Powles on the centreline 4 radii downwind: −C_d/√4 · W = −5 m/s; upwind none.
    assert!((shadow_of(Vec3::new(12.0, 0.0, 0.0)) + 5.0).abs() < 1e-12);
    assert_eq!(shadow_of(Vec3::new(-12.0, 0.0, 0.0)), 0.0);
    // Half-width √r̄ = 2 radii: at ȳ = 1 the deficit is cos²(π/4) = ½ of the centreline's.
    let half = shadow_of(Vec3::new(3.0 * (16.0f64 - 1.0).sqrt(), 3.0, 0.0));
    assert!((half + 2.5).abs() < 1e-12, "{half}");
}

// ---------------------------------------------------------------------------------------
// Skewed inflow

#[test]
fn skew_angle_includes_the_platform_motion() {
    // Shaft tilt τ = 5° (axis (cos τ, 0, −sin τ)), wind U along x, hub moving up at w:
    // the relative wind (U, 0, −w) points atan(w/U) below x, so χ₀ = |τ − atan(w/U)|.
    let tau = 5f64.to_radians();
    let axis = Vec3::new(tau.cos(), 0.0, -tau.sin());
    let wind = Vec3::new(11.4, 0.0, 0.0);
    let mut worst = Worst::new("skew angle (rad)");
    for w in [-2.0, -0.5, 0.0, 0.5, 1.0, 3.0] {
        let chi = skew::skew_angle(axis, skew::relative_wind(wind, Vec3::new(0.0, 0.0, w)));
        let want = (tau - (w / 11.4f64).atan()).abs();
        worst.compare(chi, want, 1.0, w);
    }
    println!("{worst}");
    // acos near 1 loses half the digits: 1e-8 rad.
    worst.assert_within(1e-8);
    // Aligned: exactly 0, and the correction then returns the axisymmetric value exactly.
    let chi0 = skew::skew_angle(Vec3::x(), Vec3::new(11.4, 0.0, 0.0));
    assert_eq!(chi0, 0.0);
    for psi in [0.0, 1.0, 2.5, 4.0] {
        assert_eq!(
            skew::skewed_induction(0.31, chi0, 0.8, 0.97, f64::cos(psi)),
            0.31
        );
    }
}

#[test]
fn skewed_wake_raises_the_induction_on_the_downwind_side() {
    // Rotor axis x̂, up ẑ (no tilt), wind yawed 20° toward +y: the in-plane wind d̂ = +ŷ,
    // so the downwind side of the disc is +y. The blade direction of bem.rs,
    // e_r(ψ) = cos ψ ẑ + sin ψ (x̂ × ẑ), is built here, and cos(ψ − ψ_dw) must be e_r · d̂.
    let (axis, up) = (Vec3::x(), Vec3::z());
    let yaw = 20f64.to_radians();
    let wind = 11.4 * Vec3::new(yaw.cos(), yaw.sin(), 0.0);
    let chi0 = skew::skew_angle(axis, wind);
    assert!((chi0 - yaw).abs() < 1e-12);
    let psi_dw = skew::downwind_azimuth(axis, up, wind);
    let (a, span, loss) = (0.3, 0.75, 0.98);
    let amplitude = PITT_PETERS * loss * (0.5 * (1.0 + 0.6 * a) * yaw).tan() * span;
    let mut worst = Worst::new("skewed induction vs a (1 + K F tan(χ/2) r/R e_r·d̂)");
    let mut by_side = Vec::new();
    for k in 0..36 {
        let psi = f64::from(k) * 10f64.to_radians();
        let e_r = psi.cos() * up + psi.sin() * axis.cross(&up);
        let got = skew::skewed_induction(a, chi0, span, loss, (psi - psi_dw).cos());
        worst.compare(got, a * (1.0 + amplitude * e_r.y), a, k);
        by_side.push((e_r.y, got));
    }
    println!("{worst}; 1P amplitude {amplitude:.4} of a");
    worst.assert_within(1e-12);
    // Downwind (+y) higher than a, upwind lower, by the same amount: the 1P sign.
    let downwind = largest(
        "a on the downwind half",
        by_side.iter().filter(|s| s.0 > 0.5).map(|s| s.1),
    );
    let upwind = smallest(
        "a on the upwind half",
        by_side.iter().filter(|s| s.0 < -0.5).map(|s| s.1),
    );
    assert!(
        downwind > a && upwind < a,
        "downwind {downwind}, upwind {upwind}"
    );
    // At 20° with a = 0.3: χ = 1.18 · 20° = 23.6°, and the 1P amplitude is
    // 15π/32 · 0.98 · tan(11.8°) · 0.75 = 0.22612 of a (by hand; 4 digits).
    assert!((amplitude - 0.22612).abs() < 1e-5, "{amplitude}");
}

// ---------------------------------------------------------------------------------------
// Dynamic inflow

#[test]
fn dynamic_inflow_follows_the_closed_form_step_response() {
    // NREL 5 MW near rated: R 63 m, ā 0.3, Ū 11.4 m/s. The quasi-steady induced velocity steps
    // from w0 to w1 at t = 0 (a pitch step); from the equilibrium at w0 the filters give
    //   W_red = (1 − k) (w1 − Δ e^{−t/τ₁}),
    //   W = w1 − Δ [c e^{−t/τ₁} + (1 − c) e^{−t/τ₂}],   c = (1 − k) τ₁ / (τ₁ − τ₂),  Δ = w1 − w0
    // (two first-order filters in series, solved by hand).
    let t1 = tau1(63.0, 0.3, 11.4);
    let (w0, w1) = ([-3.4, 0.21], [-2.1, 0.26]);
    let k = OYE_COUPLING;
    let mut worst = Worst::new("dynamic induced velocity vs closed form (/|Δ|)");
    let mut settled = Worst::new("settled induced velocity vs quasi-steady (/|Δ|)");
    for span in [0.2, 0.6, 0.95] {
        let tau = TimeConstants::new(t1, span);
        let c = (1.0 - k) * t1 / (t1 - tau.tau2);
        let dt = 0.02;
        let mut x = InflowState::steady(w0).to_array();
        for n in 1..=(12.0 * t1 / dt) as usize {
            x = rk4::step(&x, 0.0, dt, |_, x| {
                Ok::<_, ()>(InflowState::from_array(x).derivative(w1, tau).to_array())
            })
            .unwrap();
            let t = n as f64 * dt;
            let s = InflowState::from_array(&x);
            for i in 0..2 {
                let d = w1[i] - w0[i];
                let e1 = (-t / t1).exp();
                let want = w1[i] - d * (c * e1 + (1.0 - c) * (-t / tau.tau2).exp());
                worst.compare(s.induced[i], want, d.abs(), (span, n, i));
                worst.compare(
                    s.reduced[i],
                    (1.0 - k) * (w1[i] - d * e1),
                    d.abs(),
                    (span, n, i),
                );
            }
        }
        let s = InflowState::from_array(&x);
        for i in 0..2 {
            settled.compare(s.induced[i], w1[i], (w1[i] - w0[i]).abs(), (span, 0, i));
        }
    }
    println!("τ₁ = {t1:.4} s; {worst}; {settled}");
    // RK4 at dt/τ₂ ≤ 0.02/1.3: local error ~ (dt/τ)⁵/120 ≈ 1e-11 per step; 1e-8 leaves room.
    worst.assert_within(1e-8);
    // After 12 τ₁ the slow mode has decayed to c e^{−12} ≈ 4e-6 of Δ.
    settled.assert_within(1e-5);
}

// ---------------------------------------------------------------------------------------
// Unsteady airfoil aerodynamics (HGM)

fn unsteady_table() -> BTreeMap<String, UnsteadyCoefficients> {
    let path = data("airfoils_unsteady.toml");
    let text = std::fs::read_to_string(&path).expect("airfoils_unsteady.toml");
    toml::from_str(&text).expect("airfoils_unsteady.toml parses")
}

fn hgm(name: &str) -> HgmAirfoil {
    let polar: Polar = read_polar(&data(&format!("airfoils/{name}.csv"))).expect("polar");
    HgmAirfoil::new(&polar, unsteady_table()[name]).expect("HGM data")
}

fn inputs(alpha: f64, alpha_rate: f64, speed: f64, chord: f64) -> SectionInputs {
    SectionInputs {
        alpha_34: alpha,
        alpha_ac: alpha,
        speed,
        pitch_rate: alpha_rate,
        chord,
    }
}

#[test]
fn every_nrel5mw_airfoil_has_unsteady_data() {
    let table = unsteady_table();
    let names: Vec<&String> = table.keys().collect();
    assert_eq!(
        names,
        [
            "DU21_A17",
            "DU25_A17",
            "DU30_A17",
            "DU35_A17",
            "DU40_A17",
            "NACA64_A17"
        ]
    );
    for (name, c) in &table {
        let foil = hgm(name);
        let shift = (foil.alpha0.to_degrees() - c.alpha0_deg).abs();
        println!(
            "{name}: alpha0 {:.3}° (file {:.3}°), C_lα {:.3}/rad",
            foil.alpha0.to_degrees(),
            c.alpha0_deg,
            foil.lift_slope
        );
        // α₀ is the table's zero crossing (C_l interpolated there is 0 to round-off); the
        // files' α₀ are near it, except NACA64_A17's (−4.432°, where its table gives −0.075).
        assert!(
            foil.polar().coefficients(foil.alpha0).cl.abs() < 1e-12,
            "{name}"
        );
        assert!(
            shift < 0.2 || name == "NACA64_A17",
            "{name}: alpha0 off by {shift}°"
        );
        assert!(shift < 0.6, "{name}: alpha0 off by {shift}°");
    }
}

#[test]
fn steady_flow_returns_the_static_polar() {
    let mut cl = Worst::new("steady HGM C_l vs static polar");
    let mut cd = Worst::new("steady HGM C_d vs static polar");
    let mut rate = Worst::new("steady HGM state derivative (1/s)");
    for name in [
        "DU21_A17",
        "DU25_A17",
        "DU30_A17",
        "DU35_A17",
        "DU40_A17",
        "NACA64_A17",
    ] {
        let foil = hgm(name);
        for k in -300..=450 {
            let alpha = f64::from(k) * 0.1f64.to_radians();
            let u = inputs(alpha, 0.0, 40.0, 3.0);
            let s = foil.steady_state(&u);
            let got = foil.coefficients(&s, &u);
            let want = foil.polar().coefficients(alpha);
            cl.compare(got.cl, want.cl, 1.0, (name, k));
            cd.compare(got.cd, want.cd, 1.0, (name, k));
            let d = foil.derivative(&s, &u).to_array();
            rate.add(largest("derivative", d.iter().map(|v| v.abs())), (name, k));
        }
    }
    println!("{cl}\n{cd}\n{rate}");
    // −30°..45° on all six airfoils: the equilibrium is exact up to round-off.
    cl.assert_within(1e-12);
    cd.assert_within(1e-12);
    rate.assert_within(1e-9);
}

/// Integrates the HGM states over `cycles` periods of α(t) = mean + amp sin(ω t) at reduced
/// frequency k = ω c / (2U), from the steady state at α(0); returns (α, C_l) of the last cycle.
fn pitching(foil: &HgmAirfoil, mean: f64, amp: f64, k: f64, cycles: usize) -> Vec<(f64, f64)> {
    let (speed, chord) = (40.0, 3.0);
    let omega = 2.0 * speed * k / chord;
    // At least 2000 steps a cycle and dt ≤ T_u/4 (T_u = c/(2U), the fastest time scale).
    let period = 2.0 * PI / omega;
    let steps = 2000.max((period / (chord / (2.0 * speed) / 4.0)).ceil() as usize);
    let dt = period / steps as f64;
    let at = |t: f64| {
        let (s, c) = (omega * t).sin_cos();
        inputs(mean + amp * s, amp * omega * c, speed, chord)
    };
    let mut x = foil.steady_state(&at(0.0)).to_array();
    let mut out = Vec::new();
    for n in 0..cycles * steps {
        let t = n as f64 * dt;
        x = rk4::step(&x, t, dt, |t, x| {
            Ok::<_, ()>(foil.derivative(&HgmState::from_array(x), &at(t)).to_array())
        })
        .unwrap();
        if n >= (cycles - 1) * steps {
            let u = at(t + dt);
            out.push((
                u.alpha_34,
                foil.coefficients(&HgmState::from_array(&x), &u).cl,
            ));
        }
    }
    out
}

#[test]
fn slow_pitching_follows_the_static_polar() {
    // k = 0.001: the slowest lag, Wagner's T_u/b₁ = 7.1 T_u, delays α by ω · 7.1 T_u = 7.1 k =
    // 0.007 rad of phase; times C_lα Δα ≈ 7 · 0.07 that is ≈ 0.004 in C_l, bounded by 0.01.
    let foil = hgm("DU25_A17");
    let mut worst = Worst::new("slow pitching C_l vs static");
    for (i, (alpha, cl)) in pitching(&foil, 4f64.to_radians(), 4f64.to_radians(), 0.001, 2)
        .into_iter()
        .enumerate()
    {
        worst.compare(cl, foil.polar().coefficients(alpha).cl, 1.0, i);
    }
    println!("{worst}");
    worst.assert_within(0.01);
}

#[test]
fn pitching_through_stall_gives_the_dynamic_stall_loop() {
    // NACA64_A17 (the outboard sections) pitching 12° ± 8° through its stall (static C_l max
    // 1.453 at 13.5°) at reduced frequency k = 0.1. No published HGM loop for this airfoil was
    // read numerically: the bounds below check the loop's direction and that an overshoot
    // exists, and cap it by the attached-flow lift; they are not a published magnitude.
    let foil = hgm("NACA64_A17");
    let loop_ = pitching(&foil, 12f64.to_radians(), 8f64.to_radians(), 0.1, 4);
    // Measured: 1.692 up, 1.358 down at 16°, overshoot ×1.17; the margins 0.1 and ×1.1 of
    // the check are far outside round-off and integration error (dt ≤ T_u/4).
    let dynamic_max = assert_dynamic_stall_loop(&loop_, |a| foil.polar().coefficients(a).cl);
    // Bounded by the attached (inviscid) lift at the top of the cycle plus the added-mass
    // term π T_u ω: the overshoot cannot exceed what fully attached flow would give.
    let ceiling =
        foil.lift_slope * (20f64.to_radians() - foil.alpha0) + PI * 0.1 * 8f64.to_radians();
    assert!(
        dynamic_max < ceiling,
        "{dynamic_max} above the attached-flow ceiling {ceiling}"
    );
}
