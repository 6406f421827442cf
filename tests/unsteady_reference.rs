//! The HGM dynamic-stall model (src/model/unsteady_airfoil.rs) against a published reference
//! loop: OpenFAST's UnsteadyAero driver regression cases `ua_redfreq/UA2` and `UA3`
//! (github.com/OpenFAST/r-test), the NREL 5 MW DU21_A17 pitching 7.5° ± 2° at 1 Hz in 40 m/s
//! (chord 3.5 m: reduced frequency k = ω c / (2U) = 0.275), through the polar's lift maximum
//! (static C_l 1.403 at 9°), computed by AeroDyn's Beddoes–Leishman variants UAMod 2
//! (Gonzalez) and UAMod 3 (Minnema/Pierce). Source, settings and decoding are in the header
//! of tests/data/ua_redfreq_du21.csv. Run with `--nocapture` to see the measured numbers.
//!
//! Why these cases and not HGM's own: r-test's one HGM (UAMod 4) case, `ua_elast/UA4`, is an
//! elastic section whose only output is the binary `ua4.outb`, which no stored copy of r-test
//! here could give (the text index holds no binary; the whole repository, 1.4 GB, is too large
//! to bring); UA2/UA3 print text `.out`. The issue asks for "a published Beddoes–Leishman
//! result", which these are; HGM is a member of that family (Hansen, Gaunaa & Madsen 2004,
//! Risø-R-1354, "a Beddoes–Leishman type dynamic stall model"), not the same model, so the
//! bounds below come from how far the two published variants lie from each other and from
//! what is known to differ (AeroDyn's input filter, the start). The case sits at stall onset:
//! the checks tell Wagner constants b₁, b₂ halved or doubled apart (each fails one of them),
//! not T_f or T_p halved or doubled (all pass): the loop here is mostly attached-flow lag.

mod common;

use std::f64::consts::PI;
use std::path::Path;

use common::check::{Worst, largest, smallest, zip};
use fowt::model::airfoil::{Coefficients, Polar};
use fowt::model::rk4;
use fowt::model::unsteady_airfoil::{HgmAirfoil, HgmState, SectionInputs, UnsteadyCoefficients};
use fowt::scenario::tables::read_polar;

fn path(rel: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The driver's case (tests/data/ua_redfreq_du21.csv header).
const SPEED: f64 = 40.0;
const CHORD: f64 = 3.5;
const FREQUENCY: f64 = 1.0;
const MEAN_DEG: f64 = 7.5;
const AMPLITUDE_DEG: f64 = 2.0;

/// One row of the reference: the driver's inputs and each variant's coefficients.
struct Row {
    time: f64,
    alpha_ac_deg: f64,
    speed: f64,
    ua2: Coefficients,
    ua3: Coefficients,
}

fn reference() -> Vec<Row> {
    let file = path("tests/data/ua_redfreq_du21.csv");
    let text = std::fs::read_to_string(&file).expect("tests/data/ua_redfreq_du21.csv");
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(
        lines.next(),
        Some("time_s,alpha_deg,vrel_mps,cl_ua2,cd_ua2,cm_ua2,cl_ua3,cd_ua3,cm_ua3")
    );
    let rows: Vec<Row> = lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().expect(l)).collect();
            assert_eq!(v.len(), 9, "{l}");
            let c = |i: usize| Coefficients {
                cl: v[i],
                cd: v[i + 1],
                cm: v[i + 2],
            };
            Row {
                time: v[0],
                alpha_ac_deg: v[1],
                speed: v[2],
                ua2: c(3),
                ua3: c(6),
            }
        })
        .collect();
    // StepsPerCycle 60, NCycles 1: t = 0 .. 59/60 s.
    assert_eq!(rows.len(), 60);
    rows
}

/// The driver's section inputs at time `t` (tests/data/ua_redfreq_du21.csv header, from
/// OpenFAST `setUAinputsAlphaSim`): the airfoil pitches about mid-chord, α = 7.5° + 2° sin 2πft
/// there; the pitch rate ω moves the aerodynamic centre (¼ chord, c/4 ahead of the pivot) and
/// the ¾-chord point (c/2 behind the centre) normal to the chord; T_u uses the ¾-chord speed
/// as AeroDyn's `u%U`.
fn driver_inputs(t: f64) -> SectionInputs {
    let phase = 2.0 * PI * FREQUENCY * t;
    let alpha_ref = (MEAN_DEG + AMPLITUDE_DEG * phase.sin()).to_radians();
    let omega = AMPLITUDE_DEG.to_radians() * 2.0 * PI * FREQUENCY * phase.cos();
    let v_ac = [
        SPEED * alpha_ref.sin() - omega * CHORD / 4.0,
        SPEED * alpha_ref.cos(),
    ];
    let v_34 = [v_ac[0] + omega * CHORD / 2.0, v_ac[1]];
    SectionInputs {
        alpha_34: v_34[0].atan2(v_34[1]),
        alpha_ac: v_ac[0].atan2(v_ac[1]),
        speed: v_34[0].hypot(v_34[1]),
        pitch_rate: omega,
        chord: CHORD,
    }
}

fn du21() -> HgmAirfoil {
    let polar: Polar =
        read_polar(&path("scenarios/data/nrel5mw/airfoils/DU21_A17.csv")).expect("polar");
    let text = std::fs::read_to_string(path("scenarios/data/nrel5mw/airfoils_unsteady.toml"))
        .expect("airfoils_unsteady.toml");
    let table: std::collections::BTreeMap<String, UnsteadyCoefficients> =
        toml::from_str(&text).expect("airfoils_unsteady.toml parses");
    HgmAirfoil::new(&polar, table["DU21_A17"]).expect("HGM data")
}

/// HGM under `inputs(t)` from its steady state at t = 0 (as UnsteadyAero initialises its
/// states from the first inputs), RK4 with `substeps` steps per driver step of 1/60 s; the
/// coefficients at the `samples` driver instants n/60 s.
fn hgm_run(
    foil: &HgmAirfoil,
    inputs: impl Fn(f64) -> SectionInputs,
    samples: usize,
    substeps: usize,
) -> Vec<Coefficients> {
    let dt = 1.0 / (60.0 * FREQUENCY) / substeps as f64;
    let mut x = foil.steady_state(&inputs(0.0)).to_array();
    let mut t = 0.0;
    (0..samples)
        .map(|n| {
            if n > 0 {
                for _ in 0..substeps {
                    x = rk4::step(&x, t, dt, |t, x| {
                        Ok::<_, ()>(
                            foil.derivative(&HgmState::from_array(x), &inputs(t))
                                .to_array(),
                        )
                    })
                    .unwrap();
                    t += dt;
                }
            }
            foil.coefficients(&HgmState::from_array(&x), &inputs(t))
        })
        .collect()
}

/// HGM under the driver's inputs at the reference's instants.
fn hgm_series(foil: &HgmAirfoil, rows: &[Row], substeps: usize) -> Vec<Coefficients> {
    for (n, row) in rows.iter().enumerate() {
        assert!((row.time - n as f64 / 60.0).abs() < 1e-6, "row {n}");
    }
    hgm_run(foil, driver_inputs, rows.len(), substeps)
}

/// AeroDyn's first-order low-pass of the UA input angle (UnsteadyAero `LowPassFilter`, cut-off
/// `filtCutOff` = 0.5 reduced frequency, the DU21_A17 file's "DEFAULT"), with the step's
/// speed U[n] (the Vrel column): f_c = k_c U / (π c), a = e^{−2π f_c Δt},
/// α_f[n] = (1 − a) α[n] + a α_f[n−1], α_f[0] = α[0].
fn aerodyn_filter(alpha: &[f64], speed: &[f64]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::with_capacity(alpha.len());
    for (&a, &u) in zip("samples", alpha, speed) {
        let cutoff = 0.5 * u / (PI * CHORD);
        let c = (-2.0 * PI * cutoff / 60.0).exp();
        let prev = out.last().copied().unwrap_or(a);
        out.push((1.0 - c) * a + c * prev);
    }
    out
}

/// HGM driven, for the diagnosis, by AeroDyn's filtered α at the aerodynamic centre: linear
/// between the 1/60 s samples, ω its slope there, α₃₄ = α_f + ω (c/2)/U.
fn hgm_filtered(foil: &HgmAirfoil, alpha_f: &[f64], substeps: usize) -> Vec<Coefficients> {
    let step = 1.0 / (60.0 * FREQUENCY);
    let at = |t: f64| {
        let n = ((t / step).floor() as usize).min(alpha_f.len() - 2);
        let w = t / step - n as f64;
        let rate = (alpha_f[n + 1] - alpha_f[n]) / step;
        let a = alpha_f[n] + w * (alpha_f[n + 1] - alpha_f[n]);
        SectionInputs {
            alpha_34: a + rate * CHORD / 2.0 / SPEED,
            alpha_ac: a,
            speed: SPEED,
            pitch_rate: rate,
            chord: CHORD,
        }
    };
    hgm_run(foil, at, alpha_f.len(), substeps)
}

/// ∮ C_l dα over the samples, closed from the last back to the first (trapezoids, rad): the
/// signed hysteresis area; negative where the lift is lower on the upstroke than on the
/// downstroke (the attached-flow lag of the circulation).
fn loop_area(alpha: &[f64], cl: &[f64]) -> f64 {
    assert_eq!(alpha.len(), cl.len());
    let n = alpha.len();
    (0..n)
        .map(|i| {
            let j = (i + 1) % n;
            0.5 * (cl[i] + cl[j]) * (alpha[j] - alpha[i])
        })
        .sum()
}

#[test]
fn driver_inputs_reproduce_the_reference_columns() {
    // The reference prints Alpha (α at the aerodynamic centre, deg) and Vrel to 6 significant
    // digits: 5e-6 deg and 5e-5 m/s of rounding; bounds 2e-5 deg and 1e-4 m/s.
    let mut alpha = Worst::new("driver α_ac vs Alpha column (deg)");
    let mut speed = Worst::new("driver U vs Vrel column (m/s)");
    for (n, row) in reference().iter().enumerate() {
        let u = driver_inputs(row.time);
        alpha.compare(u.alpha_ac.to_degrees(), row.alpha_ac_deg, 1.0, n);
        speed.compare(u.speed, row.speed, 1.0, n);
    }
    println!("{alpha}\n{speed}");
    alpha.assert_within(2e-5);
    speed.assert_within(1e-4);
}

#[test]
fn reference_starts_on_fowts_du21_polar() {
    // Both variants print, at t = 0, the static coefficients at the first Alpha (their
    // states start from the inputs): AeroDyn's airfoil table is then fowt's DU21_A17 there.
    // Both interpolate linearly (the file's InterpOrd "DEFAULT" = 1); the printed 6 digits
    // leave 5e-6, and the 5e-6° of Alpha times a slope of 5/rad adds 4e-7: bound 1e-5.
    let rows = reference();
    let polar = du21().polar().clone();
    let static_ = polar.coefficients(rows[0].alpha_ac_deg.to_radians());
    let mut worst = Worst::new("t = 0 coefficients vs fowt's static polar");
    for (which, c) in [("UA2", rows[0].ua2), ("UA3", rows[0].ua3)] {
        worst.compare(c.cl, static_.cl, 1.0, (which, "C_l"));
        worst.compare(c.cd, static_.cd, 1.0, (which, "C_d"));
        worst.compare(c.cm, static_.cm, 1.0, (which, "C_m"));
    }
    println!("{worst}");
    worst.assert_within(1e-5);
}

/// ALPHA_filt (deg), UnsteadyAero's filtered input angle, at six instants of both UA2.out and
/// UA3.out (column 44, not in the CSV): (row, value).
const ALPHA_FILT_DEG: [(usize, f64); 6] = [
    (1, 7.26385),
    (2, 7.33075),
    (15, 9.01410),
    (30, 8.48291),
    (45, 6.02754),
    (59, 6.37049),
];

#[test]
fn aerodyn_filters_the_beddoes_leishman_input_angle() {
    // Evidence for the bound budget below: UnsteadyAero's UAMod 2/3 feed their Wagner chain a
    // low-passed α (the printed alpha_e = ALPHA_filt − α₀ − X1 − X2, e.g. t = 0.25 s in
    // UA3.out: 0.23063 − 0.00664 − 0.00725 = 0.21674 rad, printed 0.216735), and the filter
    // here reproduces ALPHA_filt to its 6 printed digits (bound 2e-5 deg).
    let rows = reference();
    let alpha: Vec<f64> = rows.iter().map(|r| r.alpha_ac_deg.to_radians()).collect();
    let speed: Vec<f64> = rows.iter().map(|r| r.speed).collect();
    let filtered = aerodyn_filter(&alpha, &speed);
    let mut worst = Worst::new("filtered α vs ALPHA_filt (deg)");
    for (n, want) in ALPHA_FILT_DEG {
        worst.compare(filtered[n].to_degrees(), want, 1.0, n);
    }
    println!("{worst}");
    worst.assert_within(2e-5);
}

/// The largest |dC/dα| of the static polar between the table rows that bracket the cycle's
/// α_ac range (5.48°..9.52°), 1/rad.
fn polar_slope(polar: &Polar, get: fn(&Coefficients) -> f64) -> f64 {
    let (lo, hi) = (5f64.to_radians(), 10f64.to_radians());
    let at = |i: usize| {
        get(&Coefficients {
            cl: polar.cl[i],
            cd: polar.cd[i],
            cm: polar.cm[i],
        })
    };
    largest(
        "polar slope",
        (1..polar.alpha.len())
            .filter(|&i| polar.alpha[i - 1] >= lo && polar.alpha[i] <= hi)
            .map(|i| ((at(i) - at(i - 1)) / (polar.alpha[i] - polar.alpha[i - 1])).abs()),
    )
}

#[test]
fn pitching_du21_loop_matches_the_published_beddoes_leishman_loops() {
    let foil = du21();
    let rows = reference();
    // The reference's step, 1/60 s, as the brief's "same time step"; 16 substeps show what
    // RK4 adds (measured 2.4e-6 in C_l, nothing beside the bounds below).
    let hgm = hgm_series(&foil, &rows, 1);
    let mut integration = Worst::new("HGM C_l, 1/60 s vs 1/960 s steps");
    for (n, (a, b)) in zip("HGM series", &hgm, &hgm_series(&foil, &rows, 16)).enumerate() {
        integration.compare(a.cl, b.cl, 1.0, n);
    }
    println!("{integration}");
    integration.assert_within(1e-4);

    let alpha: Vec<f64> = rows.iter().map(|r| r.alpha_ac_deg.to_radians()).collect();
    let speed: Vec<f64> = rows.iter().map(|r| r.speed).collect();
    let alpha_f = aerodyn_filter(&alpha, &speed);
    let filtered = hgm_filtered(&foil, &alpha_f, 16);
    let cl = |s: &[Coefficients]| s.iter().map(|c| c.cl).collect::<Vec<f64>>();
    let ua2: Vec<Coefficients> = rows.iter().map(|r| r.ua2).collect();
    let ua3: Vec<Coefficients> = rows.iter().map(|r| r.ua3).collect();
    let max = |s: &[Coefficients]| largest("C_l", s.iter().map(|c| c.cl));
    let min = |s: &[Coefficients]| smallest("C_l", s.iter().map(|c| c.cl));
    let area = |s: &[Coefficients]| loop_area(&alpha, &cl(s));
    for (name, s) in [
        ("UA2", &ua2),
        ("UA3", &ua3),
        ("HGM", &hgm),
        ("HGM, AeroDyn-filtered α", &filtered),
    ] {
        println!(
            "{name}: C_l max {:.4}, min {:.4}, ∮ C_l dα {:+.5}",
            max(s),
            min(s),
            area(s)
        );
    }

    // 1. The loop's peak. The dynamic maximum comes from the lag of the separation point
    // (T_f) that all three models share: HGM's must lie within the two published maxima
    // widened on each side by their own difference (UA2 1.4670, UA3 1.4469; measured HGM
    // 1.4466), and above the static maximum over the cycle's angles (1.403 at 9°).
    let (p2, p3, ph) = (max(&ua2), max(&ua3), max(&hgm));
    let spread = (p2 - p3).abs();
    assert!(
        ph >= p2.min(p3) - spread && ph <= p2.max(p3) + spread,
        "HGM C_l max {ph} outside [{}, {}]",
        p2.min(p3) - spread,
        p2.max(p3) + spread
    );
    let static_max = largest(
        "static C_l",
        alpha.iter().map(|&a| foil.polar().coefficients(a).cl),
    );
    assert!(ph > static_max, "no overshoot: {ph} ≤ static {static_max}");

    // 2. The loop's sense. Both published loops run with the lift lower on the upstroke
    // (∮ C_l dα < 0: −0.0074, −0.0090 rad), as their circulation lags the filtered α. HGM
    // on the true α (measured +0.0025) has the separation lag outweigh its Wagner lag; on
    // AeroDyn's filtered α it must have the published sense (measured −0.0036).
    assert!(area(&ua2) < 0.0 && area(&ua3) < 0.0);
    let filtered_area = area(&filtered);
    assert!(
        filtered_area < 0.0,
        "HGM on the filtered α: ∮ C_l dα = {filtered_area} has not the published sense"
    );

    // 3. Pointwise, C_l, C_d, C_m over the cycle, HGM on the true α against each published
    // loop. The bound is the budget of what is known to differ, each term from the data:
    //  - the published variants' own largest difference at any instant;
    //  - AeroDyn's filter: the largest |α − α_f| over the cycle (0.88°) times the polar's
    //    largest slope over the cycle's angles (and, for C_d, plus the largest C_l, as the
    //    induced drag (α − α_E) C_l moves with the lag);
    //  - for C_l, the published variants' impulsive start (their first step, −0.046 while α
    //    rises 0.21°; HGM starts from its steady state);
    //  - for C_m, HGM's pitch-rate term π/2 T_u ω in full (0.015), which BL writes with its
    //    own non-circulatory moments.
    let lag = largest(
        "|α − α_f|",
        zip("angles", &alpha, &alpha_f).map(|(a, f)| (a - f).abs()),
    );
    let start = largest(
        "first step",
        [&ua2, &ua3].iter().map(|s| (s[1].cl - s[0].cl).abs()),
    );
    println!(
        "largest |α − α_f| {:.3}°, BL first step {start:.4}",
        lag.to_degrees()
    );
    let pitch_term = 0.5 * PI * CHORD / (2.0 * SPEED) * AMPLITUDE_DEG.to_radians() * 2.0 * PI;
    let polar = foil.polar();
    type Get = fn(&Coefficients) -> f64;
    let channels: [(&str, Get, f64); 3] = [
        ("C_l", |c| c.cl, polar_slope(polar, |c| c.cl) * lag + start),
        (
            "C_d",
            |c| c.cd,
            (polar_slope(polar, |c| c.cd) + max(&ua2).max(max(&ua3))) * lag,
        ),
        (
            "C_m",
            |c| c.cm,
            polar_slope(polar, |c| c.cm) * lag + pitch_term,
        ),
    ];
    for (name, get, known) in channels {
        let mut published = Worst::new(format!("{name} UA2 vs UA3"));
        for (n, (a, b)) in zip("rows", &ua2, &ua3).enumerate() {
            published.compare(get(a), get(b), 1.0, n);
        }
        let bound = published.error() + known;
        for reference in [&ua2, &ua3] {
            let which = if std::ptr::eq(reference, &ua2) {
                "UA2"
            } else {
                "UA3"
            };
            let mut worst = Worst::new(format!("{name} HGM vs {which} (row)"));
            for (n, (h, r)) in zip("rows", &hgm, reference).enumerate() {
                worst.compare(get(h), get(r), 1.0, n);
            }
            println!("{worst}; bound {bound:.4} = {published} + {known:.4}");
            worst.assert_within(bound);
        }
    }
}
