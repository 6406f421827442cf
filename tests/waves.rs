//! Airy waves and current: dispersion against its limits and Fenton & McKee (1990),
//! JONSWAP / Pierson–Moskowitz sea states against DNV-RP-C205, linear kinematics against
//! the boundary conditions of Airy theory, current profiles, seeding.

mod common;

use common::check::{Worst, zip};
use fowt::model::frame::Vec3;
use fowt::model::waves::{
    Current, CurrentProfile, FrequencyGrid, SKIP_TOLERANCE, Sea, WaveComponent, WaveSpectrum,
    default_gamma, wave_number,
};
use std::f64::consts::{PI, TAU};

const G: f64 = 9.80665;
const DEPTH: f64 = 320.0; // OC3-Hywind site (Jonkman 2010, NREL/TP-500-47535)

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn dispersion_solves_the_relation_to_machine_precision() {
    // ω² = g k tanh(kh) is the definition; a residual of a few ulps is all Newton leaves.
    for &h in &[1.0, 10.0, 50.0, 320.0, 5000.0] {
        for i in 1..=100 {
            let w = 0.05 * i as f64;
            let k = wave_number(w, h, G);
            let r = G * k * (k * h).tanh() / (w * w) - 1.0;
            assert!(r.abs() < 1e-13, "h {h} ω {w}: residual {r}");
        }
    }
}

#[test]
fn dispersion_deep_and_shallow_limits() {
    // Deep water (kh ≈ 130): k = ω²/g; tanh(kh) differs from 1 by 2e^{−2kh} ≈ 1e-113.
    let w = 2.0;
    assert!(rel(wave_number(w, DEPTH, G), w * w / G) < 1e-14);
    // Shallow water: ω² = ghk²(1 − (kh)²/3 + O((kh)⁴)) gives k = ω/√(gh)·(1 + (kh)²/6),
    // the next term O((kh)⁴) ≈ 1e-10 at kh ≈ 3e-3, hence 1e-9.
    let (w, h) = (0.003, 10.0);
    let k0 = w / (G * h).sqrt();
    let kh = k0 * h;
    assert!(rel(wave_number(w, h, G), k0 * (1.0 + kh * kh / 6.0)) < 1e-9);
}

#[test]
fn dispersion_within_fenton_mckee_bound() {
    // Fenton & McKee (1990), Coastal Eng. 14:499–513: L ≈ (gT²/2π) tanh^{2/3}((ω√(h/g))^{3/2}),
    // i.e. k ≈ (ω²/g) / tanh^{2/3}((ω√(h/g))^{3/2}), "exact in the limits of short and long
    // waves, and in the intermediate range has an accuracy always better than 1.7 %".
    let mut worst = Worst::new("relative error against Fenton & McKee (sample)");
    for i in 0..=400 {
        let y = 10f64.powf(-3.0 + 6.0 * i as f64 / 400.0); // ω²h/g from 1e-3 to 1e3
        let h = 50.0;
        let w = (y * G / h).sqrt();
        let k_fm = w * w / G / (w * (h / G).sqrt()).powf(1.5).tanh().powf(2.0 / 3.0);
        let e = rel(wave_number(w, h, G), k_fm);
        assert!(e < 0.017, "ω²h/g = {y}: {e}");
        worst.add(e, i);
    }
    // The bound is nearly attained somewhere in the intermediate range, so the comparison
    // is not vacuous: a wrong dispersion solver would not hug it from below.
    assert!(worst.error() > 0.01, "{worst}");
}

fn sea(spectrum: WaveSpectrum, seed: u64) -> Sea {
    let grid = FrequencyGrid::around_peak(spectrum.peak_omega(), 200);
    Sea::irregular(&spectrum, &grid, 0.0, DEPTH, G, Current::none(), seed)
}

const PM: WaveSpectrum = WaveSpectrum::PiersonMoskowitz { hs: 6.0, tp: 10.0 };
const JS: WaveSpectrum = WaveSpectrum::Jonswap {
    hs: 6.0,
    tp: 10.0,
    gamma: Some(3.3),
};
const JS_DEFAULT: WaveSpectrum = WaveSpectrum::Jonswap {
    hs: 6.0,
    tp: 10.0,
    gamma: None,
};

#[test]
fn spectrum_point_values_from_dnv_formulae() {
    // Hs 6 m, Tp 10 s, at the peak ωp = 0.62832 rad/s, by hand:
    // S_PM(ωp) = (5/16) Hs² / ωp · e^{−5/4} = 17.905 · 0.28650 = 5.1298 m²s;
    // JONSWAP adds (1 − 0.287 ln γ) γ = 0.65735 · 3.3 = 2.1692 at the peak.
    let wp = PM.peak_omega();
    assert!(rel(wp, 0.62832) < 1e-5);
    assert!(rel(PM.density(wp), 5.1298) < 1e-4);
    assert!(rel(JS.density(wp) / PM.density(wp), 2.1692) < 1e-4);
    // γ = 1 is Pierson–Moskowitz exactly (ln 1 = 0, 1^r = 1).
    let js1 = WaveSpectrum::Jonswap {
        hs: 6.0,
        tp: 10.0,
        gamma: Some(1.0),
    };
    for w in [0.4, 0.7, 1.3] {
        assert_eq!(js1.density(w), PM.density(w));
    }
}

#[test]
fn default_gamma_follows_iec_61400_3() {
    // IEC 61400-3 Annex B / DNV-RP-C205 §3.5.5.5 with Tp/√Hs = 3.5, 4.5 and 6:
    // 5, exp(5.75 − 1.15·4.5) = 1.7771 (hand value), 1.
    assert_eq!(default_gamma(4.0, 7.0), 5.0);
    assert!(rel(default_gamma(4.0, 9.0), 1.7771) < 1e-4);
    assert_eq!(default_gamma(1.0, 6.0), 1.0);
    // The spectrum uses it when γ is not given (Tp/√Hs = 4.08 here).
    let g = default_gamma(6.0, 10.0);
    let explicit = WaveSpectrum::Jonswap {
        hs: 6.0,
        tp: 10.0,
        gamma: Some(g),
    };
    assert_eq!(JS_DEFAULT.density(0.7), explicit.density(0.7));
}

#[test]
fn spectrum_m0_is_hs_squared_over_16() {
    // Hs = 4√m0 by definition of the spectra (DNV-RP-C205 §3.5.5). PM integrates to Hs²/16
    // exactly; JONSWAP does up to DNV's approximate normaliser 1 − 0.287 ln γ (≤ 0.35 % off
    // for γ ≤ 5, computed by quadrature). The 200-component grid on [ωp/2, 5ωp] loses 0.2 %
    // in the PM tail; the midpoint rule adds < 0.1 %. Hence 1 %.
    let target = 36.0 / 16.0;
    for s in [PM, JS, JS_DEFAULT] {
        // Fine quadrature of the continuous spectrum over (0, 40ωp]: the PM tail beyond is
        // 1 − e^{−1.25/40⁴} ≈ 5e-7 of m0.
        let (n, top) = (200_000, 40.0 * s.peak_omega());
        let h = top / n as f64;
        let m0: f64 = (0..n).map(|i| s.density((i as f64 + 0.5) * h) * h).sum();
        assert!(rel(m0, target) < 0.01, "{s:?}: continuous m0 {m0}");
        let discrete = sea(s, 1).m0();
        assert!(
            rel(discrete, target) < 0.01,
            "{s:?}: discrete m0 {discrete}"
        );
    }
}

#[test]
fn long_record_gives_hs_within_3_percent() {
    // A 3-hour record at 0.5 s (21 600 samples) of the elevation at the origin: 4·std
    // should be the Hs asked for. With deterministic amplitudes the record's variance is
    // m0 plus cross terms that average out as 1/(T Δω) ≈ 1e-3; m0 itself is within 1 % of
    // Hs²/16 (test above), so Hs within 3 % is the brief's requirement with margin.
    for (s, seed) in [(PM, 5), (JS, 6), (JS_DEFAULT, 7)] {
        let sea = sea(s, seed);
        let n = 21_600;
        let eta: Vec<f64> = (0..n)
            .map(|i| sea.elevation(0.0, 0.0, 0.5 * i as f64))
            .collect();
        let mean = eta.iter().sum::<f64>() / n as f64;
        let var = eta.iter().map(|e| (e - mean) * (e - mean)).sum::<f64>() / n as f64;
        let hs = 4.0 * var.sqrt();
        assert!(rel(hs, 6.0) < 0.03, "{s:?}: Hs {hs}");
    }
}

#[test]
fn same_seed_same_sea_other_seed_other_phases() {
    assert_eq!(sea(JS, 9), sea(JS, 9));
    let (a, b) = (sea(JS, 9), sea(JS, 10));
    let differ =
        zip("components", &a.components, &b.components).filter(|(x, y)| x.phase != y.phase);
    assert_eq!(differ.count(), 200);
    // Amplitudes are deterministic: only the phases depend on the seed.
    assert!(
        zip("components", &a.components, &b.components).all(|(x, y)| x.amplitude == y.amplitude)
    );
}

#[test]
fn phases_follow_the_documented_generator() {
    // The first three phases for seed 42, from an independent implementation of SplitMix64
    // seeding and xoshiro256++ (Blackman & Vigna, xoshiro256plusplus.c / splitmix64.c) with
    // φ = 2π (u >> 11) 2⁻⁵³: the seeding contract a GPU port or a later `rand` must keep.
    let s = sea(JS, 42);
    let phases: Vec<f64> = s.components[..3].iter().map(|c| c.phase).collect();
    assert_eq!(
        phases,
        [5.1164301233970075, 2.0032116745351436, 6.181989381312478]
    );
}

#[test]
fn regular_wave_has_the_given_height_and_period() {
    let s = Sea::regular(1.4, 10.0, 0.0, DEPTH, G, Current::none());
    let c = s.components[0];
    assert_eq!((c.amplitude, c.omega), (0.7, TAU / 10.0));
    assert!(rel(s.elevation(0.0, 0.0, 0.0), 0.7) < 1e-15);
    assert!(rel(s.elevation(0.0, 0.0, 5.0), -0.7) < 1e-14);
    // One wavelength downstream is the same phase.
    let l = TAU / c.k;
    assert!((s.elevation(l, 0.0, 1.3) - s.elevation(0.0, 0.0, 1.3)).abs() < 1e-12);
}

#[test]
fn deep_water_velocity_decays_as_e_to_the_kz() {
    // Deep water (kh = 20): u = ω a e^{kz} cos θ, w = ω a e^{kz} sin θ (Faltinsen 1990,
    // table 2.1, h → ∞); finite-depth corrections are O(e^{−2kh}) ≈ 4e-18.
    let (h, t) = (2.0, 8.0);
    let s = Sea::regular(h, t, 0.0, DEPTH, G, Current::none());
    let (w, k, a) = (TAU / t, s.components[0].k, 1.0);
    for z in [0.0, -5.0, -20.0, -60.0] {
        let crest = s.kinematics(&Vec3::new(0.0, 0.0, z), 0.0);
        let expected = w * a * (k * z).exp();
        assert!(rel(crest.velocity.x, expected) < 1e-12, "u at z {z}");
        assert!(crest.velocity.z.abs() < 1e-12 * expected);
        // A quarter period later θ = −π/2: all vertical, downward.
        let q = s.kinematics(&Vec3::new(0.0, 0.0, z), t / 4.0);
        assert!(rel(-q.velocity.z, expected) < 1e-12, "w at z {z}");
    }
}

/// An irregular sea in intermediate depth (30 m), heading 30°, to exercise every term.
fn finite_depth_sea() -> Sea {
    let grid = FrequencyGrid::around_peak(JS.peak_omega(), 200);
    Sea::irregular(&JS, &grid, PI / 6.0, 30.0, G, Current::none(), 77)
}

#[test]
fn free_surface_kinematic_condition() {
    // Linearised kinematic free-surface condition w(z = 0) = ∂η/∂t (Faltinsen 1990 eq. 2.9).
    // Central difference with δ = 1e-4 s: truncation ω³aδ²/6 ≈ 1e-8 m/s at most.
    let s = finite_depth_sea();
    let d = 1e-4;
    for (x, y, t) in [(0.0, 0.0, 0.0), (13.0, -4.0, 37.5), (-50.0, 20.0, 611.0)] {
        let w = s.kinematics(&Vec3::new(x, y, 0.0), t).velocity.z;
        let deta = (s.elevation(x, y, t + d) - s.elevation(x, y, t - d)) / (2.0 * d);
        assert!((w - deta).abs() < 1e-6, "at ({x}, {y}, {t}): {w} vs {deta}");
    }
}

#[test]
fn dynamic_pressure_is_hydrostatic_at_the_surface_and_in_long_waves() {
    // Linearised Bernoulli at z = 0: p_d = ρ g η (Faltinsen 1990 eq. 2.12 with the dynamic
    // free-surface condition), exact in linear theory at any depth h.
    let s = finite_depth_sea();
    for t in [0.0, 12.3, 456.7] {
        let p = s.kinematics(&Vec3::new(3.0, 1.0, 0.0), t).pressure;
        let eta = s.elevation(3.0, 1.0, t);
        assert!((p - G * eta).abs() < 1e-10 * G, "t {t}: {p} vs {}", G * eta);
    }
    // Long waves are hydrostatic through the depth: at the seabed p/ρ = gη/cosh(kh); with
    // T = 200 s in 20 m (kh = 0.044) cosh(kh) = 1 + 1e-3, so gη within 0.2 %.
    let long = Sea::regular(1.0, 200.0, 0.0, 20.0, G, Current::none());
    let p = long.kinematics(&Vec3::new(0.0, 0.0, -20.0), 0.0).pressure;
    assert!(rel(p, G * 0.5) < 2e-3);
}

#[test]
fn acceleration_is_the_time_derivative_of_velocity() {
    // Central difference, δ = 1e-4 s: truncation ω³ u δ²/6 ≈ 1e-9 m/s².
    let s = finite_depth_sea();
    let d = 1e-4;
    for (p, t) in [
        (Vec3::new(0.0, 0.0, -2.0), 10.0),
        (Vec3::new(5.0, -3.0, -25.0), 321.0),
    ] {
        let a = s.kinematics(&p, t).acceleration;
        let dv = (s.kinematics(&p, t + d).velocity - s.kinematics(&p, t - d).velocity) / (2.0 * d);
        assert!((a - dv).norm() < 1e-6, "at {p:?}: {a:?} vs {dv:?}");
    }
}

#[test]
fn velocity_field_is_divergence_free_and_has_no_flow_through_the_seabed() {
    // Airy flow is a potential flow: ∇·u = 0, and w = 0 at z = −h (Faltinsen 1990 §2.2).
    let s = finite_depth_sea();
    let d = 1e-3;
    let (p, t) = (Vec3::new(2.0, 7.0, -8.0), 55.0);
    let v = |dp: Vec3| s.kinematics(&(p + dp), t).velocity;
    let div = (v(Vec3::new(d, 0.0, 0.0)).x - v(Vec3::new(-d, 0.0, 0.0)).x
        + v(Vec3::new(0.0, d, 0.0)).y
        - v(Vec3::new(0.0, -d, 0.0)).y
        + v(Vec3::new(0.0, 0.0, d)).z
        - v(Vec3::new(0.0, 0.0, -d)).z)
        / (2.0 * d);
    // Scale: |∂u/∂x| ~ k u ~ 0.1 s⁻¹; central differences leave ~k³ u d² ≈ 1e-9.
    assert!(div.abs() < 1e-7, "divergence {div}");
    let bottom = s.kinematics(&Vec3::new(2.0, 7.0, -30.0), t).velocity.z;
    assert!(bottom.abs() < 1e-12, "w at seabed {bottom}");
    // Heading 30°: the horizontal velocity of a single component lies along it.
    let one = Sea::regular(2.0, 9.0, PI / 6.0, 30.0, G, Current::none());
    let u = one.kinematics(&Vec3::new(0.0, 0.0, -3.0), 0.0).velocity;
    assert!((u.y / u.x - (PI / 6.0).tan()).abs() < 1e-12);
}

#[test]
fn nothing_above_the_still_water_level() {
    let s = finite_depth_sea();
    let k = s.kinematics(&Vec3::new(0.0, 0.0, 0.5), 3.0);
    assert_eq!(
        (k.velocity, k.acceleration, k.pressure),
        (Vec3::zeros(), Vec3::zeros(), 0.0)
    );
}

#[test]
fn current_profiles() {
    let h = 200.0;
    let mut s = Sea::still(h, G);
    s.current = Current {
        speed: 0.5,
        direction: 0.0,
        profile: CurrentProfile::Uniform,
    };
    assert_eq!(s.current_velocity(-150.0), Vec3::new(0.5, 0.0, 0.0));
    assert_eq!(s.current_velocity(1.0), Vec3::zeros());
    assert_eq!(s.current_velocity(-201.0), Vec3::zeros());
    // IEC 61400-3 sub-surface current U(z) = U₀((z+h)/h)^{1/7}: at mid-depth
    // 0.5 · 0.5^{1/7} = 0.45286 m/s (hand value); U₀ at the surface, 0 at the seabed.
    s.current = Current {
        speed: 0.5,
        direction: PI / 2.0,
        profile: CurrentProfile::PowerLaw {
            exponent: 1.0 / 7.0,
        },
    };
    let mid = s.current_velocity(-100.0);
    assert!(rel(mid.y, 0.45286) < 1e-4 && mid.x.abs() < 1e-16);
    assert!(rel(s.current_velocity(0.0).y, 0.5) < 1e-15);
    assert_eq!(s.current_velocity(-h).norm(), 0.0);
    // The kinematics carry the current on top of the (absent) waves.
    assert_eq!(
        s.kinematics(&Vec3::new(0.0, 0.0, -100.0), 0.0).velocity,
        mid
    );
}

/// Uniform on [lo, hi) from one xoshiro256++ draw.
fn uniform(rng: &mut rand::rngs::Xoshiro256PlusPlus, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * fowt::model::waves::uniform_phase(rng) / TAU
}

/// A random sea: one or two long-crested JONSWAP seas (two headings test the per-component
/// direction), random depth (shallow enough, sometimes, for spar points below the seabed)
/// and one of the current profiles.
fn random_sea(rng: &mut rand::rngs::Xoshiro256PlusPlus, seed: u64) -> Sea {
    let depth = uniform(rng, 60.0, 400.0);
    let current = match seed % 3 {
        0 => Current::none(),
        1 => Current {
            speed: uniform(rng, 0.1, 1.5),
            direction: uniform(rng, -PI, PI),
            profile: CurrentProfile::Uniform,
        },
        _ => Current {
            speed: uniform(rng, 0.1, 1.5),
            direction: uniform(rng, -PI, PI),
            profile: CurrentProfile::PowerLaw {
                exponent: 1.0 / 7.0,
            },
        },
    };
    let mut components = Vec::new();
    for heading in 0..1 + seed as usize % 2 {
        let spectrum = WaveSpectrum::Jonswap {
            hs: uniform(rng, 1.0, 12.0),
            tp: uniform(rng, 4.0, 16.0),
            gamma: None,
        };
        let n = 5 + (seed as usize * 7 + heading * 3) % 40;
        let grid = FrequencyGrid::around_peak(spectrum.peak_omega(), n);
        let dir = uniform(rng, -PI, PI);
        let part = Sea::irregular(
            &spectrum,
            &grid,
            dir,
            depth,
            G,
            current,
            seed + 99 * heading as u64,
        );
        components.extend(part.components);
    }
    Sea::new(depth, G, components, current)
}

/// Points along a spar axis as `Morison` lays them: the keel, strips built as `a + j L`
/// over three pieces of unequal length, a cut waterline strip, dry strips, then a few
/// random points (which break the runs), in increasing, decreasing or random order.
fn spar_points(rng: &mut rand::rngs::Xoshiro256PlusPlus, seed: u64) -> Vec<f64> {
    let mut s = vec![-120.0];
    for (a, b, count) in [(-120.0, -12.0, 54), (-12.0, -4.0, 3), (-4.0, 0.0, 2)] {
        let length = (b - a) / count as f64;
        s.extend((0..count).map(|j| {
            let z0 = a + j as f64 * length;
            0.5 * (z0 + if j + 1 == count { b } else { z0 + length })
        }));
    }
    s.push(uniform(rng, 0.0, 1.0));
    s.extend([1.0, 3.0, 5.0, 7.0, 9.0]);
    s.extend((0..4).map(|_| uniform(rng, -130.0, 10.0)));
    match seed % 4 {
        0 => s.reverse(),
        1 => {
            for i in (1..s.len()).rev() {
                let j = (uniform(rng, 0.0, 1.0) * (i + 1) as f64) as usize;
                s.swap(i, j.min(i));
            }
        }
        _ => {}
    }
    s
}

#[test]
fn kinematics_along_a_tilted_axis_equal_the_pointwise_kinematics() {
    use fowt::model::frame::Pose;
    use fowt::model::waves::Kinematics;
    use rand::SeedableRng;
    // `kinematics_along` reorganises the sum of `kinematics` (per-run anchors, angle addition
    // and geometric depth factors), so it must agree to rounding. Each term's phase
    // θ = k x − ω t + φ reaches ~5·10³ rad here (ω ≤ 8 rad/s, t ≤ 600 s), which
    // `kinematics` itself rounds to ~ε|θ| ≈ 1e-12 rad, on the shortest, smallest components;
    // the recurrence adds ~60 steps of ε. The tolerance is 1e-12 of the sum of the terms'
    // magnitudes (relative to the result itself would fail where the terms cancel); the worst
    // seen is 1e-13. On top of it come the terms `kinematics_along` skips where they are
    // negligible, documented to be at most SKIP_TOLERANCE times the surface scales Σ ωa,
    // Σ ω²a and Σ g a (`skipped_terms_stay_within_their_bound` shows that they are skipped).
    let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(7);
    let (mut dry, mut buried, mut wet) = (0, 0, 0);
    for seed in 0..40 {
        let sea = random_sea(&mut rng, seed);
        let tilt = 15f64.to_radians() / 2f64.sqrt();
        let pose = Pose::from_dofs(&[
            uniform(&mut rng, -30.0, 30.0),
            uniform(&mut rng, -30.0, 30.0),
            uniform(&mut rng, -6.0, 6.0),
            uniform(&mut rng, -tilt, tilt),
            uniform(&mut rng, -tilt, tilt),
            uniform(&mut rng, -PI, PI),
        ]);
        let axis: Vec3 = pose.rotation.column(2).into();
        assert!(axis.z >= 15f64.to_radians().cos() - 1e-15);
        let [skip_v, skip_a, skip_p] = skip_bounds(&sea);
        let s = spar_points(&mut rng, seed);
        let t = uniform(&mut rng, 0.0, 600.0);
        let mut out = vec![Kinematics::default(); s.len()];
        sea.kinematics_along(&pose.position, &axis, &s, t, &mut out);
        for (sj, got) in zip("points vs kinematics", &s, &out) {
            let p = pose.position + *sj * axis;
            let want = sea.kinematics(&p, t);
            let current = sea.current_velocity(p.z).norm();
            let (mut sv, mut sa, mut sp) = (current, 0.0, 0.0);
            for c in &sea.components {
                let one = Sea::new(sea.depth, G, vec![*c], Current::none());
                let k = one.kinematics(&p, t);
                (sv, sa, sp) = (
                    sv + k.velocity.norm(),
                    sa + k.acceleration.norm(),
                    sp + k.pressure.abs(),
                );
            }
            if p.z > 0.0 {
                // Above the SWL: no waves, and no current (it stops at the SWL too).
                assert_eq!(*got, Kinematics::default(), "seed {seed} s {sj}");
                dry += 1;
                continue;
            }
            if p.z < -sea.depth {
                buried += 1;
            } else if sv > current {
                wet += 1;
            }
            let ctx = format!("seed {seed} s {sj} z {}: {got:?} vs {want:?}", p.z);
            assert!(
                (got.velocity - want.velocity).norm() <= 1e-12 * sv + skip_v,
                "{ctx}"
            );
            assert!(
                (got.acceleration - want.acceleration).norm() <= 1e-12 * sa + skip_a,
                "{ctx}"
            );
            assert!(
                (got.pressure - want.pressure).abs() <= 1e-12 * sp + skip_p,
                "{ctx}"
            );
        }
    }
    // Every kind of point was exercised.
    assert!(
        dry > 100 && buried > 5 && wet > 1000,
        "{dry} {buried} {wet}"
    );
}

/// The documented bounds on what `kinematics_along` skips at a point: SKIP_TOLERANCE times
/// Σ ωa (velocity), Σ ω²a (acceleration) and Σ g a (pressure), over all components.
fn skip_bounds(sea: &Sea) -> [f64; 3] {
    let sum = |f: &dyn Fn(&WaveComponent) -> f64| -> f64 { sea.components.iter().map(f).sum() };
    [
        SKIP_TOLERANCE * sum(&|c| c.omega * c.amplitude.abs()),
        SKIP_TOLERANCE * sum(&|c| c.omega * c.omega * c.amplitude.abs()),
        SKIP_TOLERANCE * sum(&|c| G * c.amplitude.abs()),
    ]
}

#[test]
fn skipped_terms_stay_within_their_bound() {
    use fowt::model::waves::Kinematics;
    // A long swell (T = 20 s, k ≈ 0.010/m) and a short sea (T = 3 s, k ≈ 0.447/m) in deep
    // water, on a vertical line of strip centres down to −119 m. The short component's terms
    // fall as e^{kz}: ≈ 2e-11 of its surface value at −55 m, below the depth (−54.3 m)
    // where the skip criterion drops it (weight r ≈ 1.8 times e^{kz} below ε/G = 5e-11,
    // G = 2 groups); the swell's never are. So near the surface `kinematics_along` must
    // agree with the full sum to rounding, from −55 m to −65 m with the swell alone (the
    // short sea skipped, although its term is still 70 to 6000 times the rounding there),
    // and everywhere within the documented bound. "Rounding" is 1e-14 of the terms'
    // magnitudes here: ~60 recurrence steps of ε ≈ 1e-16 (the worst seen is 1e-15).
    let swell = WaveComponent {
        amplitude: 2.0,
        omega: TAU / 20.0,
        k: wave_number(TAU / 20.0, DEPTH, G),
        phase: 0.3,
        direction: 0.0,
    };
    let short = WaveComponent {
        amplitude: 0.5,
        omega: TAU / 3.0,
        k: wave_number(TAU / 3.0, DEPTH, G),
        phase: 1.9,
        direction: 0.0,
    };
    let only = |c: WaveComponent| Sea::new(DEPTH, G, vec![c], Current::none());
    let sea = Sea::new(DEPTH, G, vec![swell, short], Current::none());
    let [skip_v, skip_a, skip_p] = skip_bounds(&sea);
    let s: Vec<f64> = (0..60).map(|j| -1.0 - 2.0 * j as f64).collect();
    let (origin, axis, t) = (Vec3::new(3.0, -2.0, 0.0), Vec3::z(), 37.0);
    let mut out = vec![Kinematics::default(); s.len()];
    sea.kinematics_along(&origin, &axis, &s, t, &mut out);
    let mut bound = Worst::new("error / (rounding + documented skip bound)");
    let mut top = Worst::new("error near the surface / rounding");
    let mut deep = Worst::new("−55 to −65 m: error vs swell alone / rounding");
    let mut short_there = f64::INFINITY;
    for (sj, got) in zip("points", &s, &out) {
        let p = origin + *sj * axis;
        let (full, long) = (sea.kinematics(&p, t), only(swell).kinematics(&p, t));
        let sv = long.velocity.norm() + only(short).kinematics(&p, t).velocity.norm();
        let err = (got.velocity - full.velocity).norm();
        bound.add(err / (1e-12 * sv + skip_v), *sj);
        bound.add(
            (got.acceleration - full.acceleration).norm() / (1e-12 * sv + skip_a),
            *sj,
        );
        bound.add(
            (got.pressure - full.pressure).abs() / (1e-12 * sv + skip_p),
            *sj,
        );
        if p.z > -20.0 {
            top.add(err / (1e-14 * sv), *sj);
        }
        if (-66.0..-54.0).contains(&p.z) {
            deep.add((got.velocity - long.velocity).norm() / (1e-14 * sv), *sj);
            short_there = short_there.min((full.velocity - long.velocity).norm() / (1e-14 * sv));
        }
    }
    println!("{bound}\n{top}\n{deep}\nshort sea's term there ≥ {short_there:.3e} × rounding");
    assert_eq!(
        top.count() + deep.count(),
        10 + 6,
        "points near the surface and deep"
    );
    bound.assert_within(1.0);
    top.assert_within(1.0);
    deep.assert_within(1.0);
    // The skipped term is resolvable: a kinematics_along that kept it would fail `deep`.
    assert!(short_there > 10.0, "{short_there}");
}
