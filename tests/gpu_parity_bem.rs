//! Parity of the GPU BEM kernel (shaders/bem.wgsl + shaders/airfoil.wgsl, f32) with the CPU
//! reference `fowt::model::bem::rotor_loads` (f64, cold start) on the NREL 5 MW rotor of
//! scenarios/oc3_hywind.toml, at random operating states drawn afresh each run.
//!
//! Without an adapter the test fails when `CI=true` (parity must be proven in CI, where
//! .ci/run installs lavapipe) and otherwise prints why and returns. `FOWT_ADAPTER` picks the
//! adapter; `FOWT_PARITY_SEED` repeats a run.

mod common;

use common::check::{Worst, finite, largest, zip};
use common::{RuntimeDir, context, seed};
use fowt::gpu::bem::{BemKernel, GpuPolarIndex, f32_phi_tolerance};
use fowt::gpu::layout::BemInput;
use fowt::model::airfoil::Polar;
use fowt::model::bem::{BRENT_ITERATIONS, Rotor, RotorLoads, RotorState, rotor_loads};
use fowt::model::frame::{Motion, Pose, Vec3};
use fowt::model::wind::Inflow;
use rand::Rng;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use std::f64::consts::PI;
use std::path::Path;

/// Realisations per run of the default options.
const REALISATIONS: usize = 1024;
/// Realisations per run of each other option set: a quarter, since the default run's bounds
/// are carried over, not re-derived (lavapipe time).
const OPTION_REALISATIONS: usize = 256;

/// Uniform on [lo, hi), rounded to f32 (what the device receives; the reference gets the
/// same values, so input rounding is not counted as kernel error).
fn uniform(rng: &mut Xoshiro256PlusPlus, lo: f64, hi: f64) -> f64 {
    let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    (lo + (hi - lo) * u) as f32 as f64
}

/// One operating state: the brief's ranges (wind 4–25 m/s, shear 0–0.2, 5–13 rpm, pitch
/// 0–25°, any azimuth, platform velocities ±2 m/s and ±0.05 rad/s per component) with an
/// OC3-like displaced pose (surge ±20 m, sway ±5 m, heave ±2 m, tilts ±5°).
struct State {
    dofs: [f64; 6],
    velocity: Vec3,
    angular_velocity: Vec3,
    rotor: RotorState,
    inflow: Inflow,
}

impl State {
    /// The platform's motion of this state.
    fn motion(&self) -> Motion {
        Motion {
            pose: Pose::from_dofs(&self.dofs),
            velocity: self.velocity,
            angular_velocity: self.angular_velocity,
        }
    }
}

fn random_state(rng: &mut Xoshiro256PlusPlus, hub_height: f64) -> State {
    let deg = PI / 180.0;
    let mut u = |lo: f64, hi: f64| uniform(rng, lo, hi);
    let dofs = [
        u(-20.0, 20.0),
        u(-5.0, 5.0),
        u(-2.0, 2.0),
        u(-5.0 * deg, 5.0 * deg),
        u(-5.0 * deg, 5.0 * deg),
        u(-5.0 * deg, 5.0 * deg),
    ];
    let velocity = Vec3::new(u(-2.0, 2.0), u(-2.0, 2.0), u(-2.0, 2.0));
    let angular_velocity = Vec3::new(u(-0.05, 0.05), u(-0.05, 0.05), u(-0.05, 0.05));
    let rotor = RotorState {
        azimuth: u(0.0, 2.0 * PI),
        speed: u(5.0, 13.0) * PI / 30.0,
        pitch: u(0.0, 25.0 * deg),
    };
    let inflow = Inflow {
        hub_speed: u(4.0, 25.0),
        shear_exponent: u(0.0, 0.2),
        hub_height,
    };
    State {
        dofs,
        velocity,
        angular_velocity,
        rotor,
        inflow,
    }
}

/// `realisations` random states (`random_state`) from a fresh seed, printed.
fn random_states(realisations: usize) -> impl FnOnce(&Rotor) -> Vec<State> {
    move |rotor| {
        let seed = seed();
        println!("seed: {seed} (FOWT_PARITY_SEED={seed} repeats this run)");
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        (0..realisations)
            .map(|_| random_state(&mut rng, rotor.apex.z))
            .collect()
    }
}

/// Sizes of the sums behind each total: Σ|element contribution| of thrust, torque, force and
/// moment. The f32 rounding of each element's load is relative to that element's size, so the
/// error of a total is bounded relative to the sum of the sizes it adds up, not to the total
/// where contributions cancel (torque at high pitch and low wind, where inboard elements drive
/// and outboard ones brake; lateral forces and moments of three blades 120° apart).
fn scales(rotor: &Rotor, state: &RotorState, out: &RotorLoads) -> [f64; 4] {
    let xs = rotor.shaft_axis();
    let n = rotor.elements.len();
    let mut s = [0.0; 4];
    for blade in 0..rotor.num_blades {
        let psi = state.azimuth + 2.0 * PI * blade as f64 / rotor.num_blades as f64;
        let axes = rotor.blade_axes(psi);
        for (i, element) in rotor.elements.iter().enumerate() {
            let sol = &out.elements[blade * n + i];
            let f = (axes.normal * sol.normal_force + axes.tangential * sol.tangential_force)
                * element.dr;
            let p = rotor.apex + axes.span * element.r;
            s[0] += f.dot(&xs).abs();
            s[1] += (axes.span * element.r).cross(&f).dot(&xs).abs();
            s[2] += f.norm();
            s[3] += p.cross(&f).norm();
        }
    }
    s
}

fn vec3(v: &[f32; 4]) -> Vec3 {
    Vec3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]))
}

/// Unit roundoff of f32, 2⁻²⁴.
const U: f64 = f32::EPSILON as f64 / 2.0;

/// Of one polar: (S, C), S = the steepest |dc_l/dα| plus the steepest |dc_d/dα| over its
/// segments (the Lipschitz constants of the piecewise-linear tables), C = max |c_l| + max |c_d|.
fn polar_bounds(p: &Polar) -> (f64, f64) {
    let what = format!("polar {}", p.name);
    let slope = |c: &[f64]| {
        let slopes =
            (1..p.alpha.len()).map(|k| (c[k] - c[k - 1]).abs() / (p.alpha[k] - p.alpha[k - 1]));
        largest(&what, slopes)
    };
    let size = |c: &[f64]| largest(&what, c.iter().map(|x| x.abs()));
    (slope(&p.cl) + slope(&p.cd), size(&p.cl) + size(&p.cd))
}

/// An element's load coefficients c_n = N′/(½ρW²c), c_t = T′/(½ρW²c), each side with its own
/// relative speed W: c_n = c_l cos φ + c_d sin φ, c_t = c_l sin φ − c_d cos φ depend on φ alone
/// (through α = φ − θ and the polar), not on the inductions.
fn coefficients(normal: f64, tangential: f64, w: f64, chord: f64, air_density: f64) -> [f64; 2] {
    let q = 0.5 * air_density * w * w * chord;
    [normal / q, tangential / q]
}

/// GPU f32 vs CPU f64 (cold start) at REALISATIONS random states.
///
/// Bound: 1e-4 relative (issue 4's criterion) on thrust, torque, force and moment, each
/// relative to the sum of the sizes of its element contributions (`scales`; = |total| for the
/// thrust of an operating rotor, larger where contributions cancel). The f32 floor under it:
/// inputs arrive exactly; the kinematics (rotation, ≈ 80 m/s blade speed against ≤ 25 m/s
/// wind) give V_x, V_y with a relative error of a few ulp, ε ≈ 4·2⁻²⁴ ≈ 2.4e-7; the f32
/// residual places φ only to δφ ≈ 1e-7..1e-5 rad (≈ ulp(R)/|dR/dφ|: `F32_PHI_TOLERANCE`'s
/// derivation; measured up to 1.0e-5 rad, on the outer elements where the tip loss makes R
/// flat); an element load ½ρW²c (c_l cos φ + c_d sin φ) then moves by
/// 2ε + |dc_l/dα| δφ / |c_l| ≈ 5e-7 + 2π·1e-5 ≈ 6e-5 relative at worst on a lightly loaded
/// element (c_l ≈ 1), far less on the loaded ones, and the rounding of 51 summed terms adds
/// ≤ 51 ε/2 ≈ 6e-6 (worst case; ~√51 ε typical). Measured on lavapipe over 7 runs:
/// thrust 5.6–7.5e-6, torque 1.3–1.7e-5, force ≤ 7.4e-6, moment ≤ 7.1e-6 (plain relative
/// errors ≤ 1.0e-5, 2.3e-5, 9.9e-6, 1.1e-5): a factor ≥ 6 below the bound.
///
/// Elements: every element's φ is compared; one whose φ differs by more than 1e-4 rad (10 ×
/// the measured f32 spread) has found another root of R (BEM's equations have several where
/// a ≈ 1 or in reversed flow) and is counted and printed, and the test fails on one, since the
/// totals follow it. Before `buhl_one_minus_a` (shaders/bem.wgsl) this caught an element in
/// reversed axial flow (V_x ≈ −2.6 m/s: platform moving downwind faster than a 4.2 m/s wind)
/// whose f32 residual at the bracket end φ = 1e-6 had a random sign (a = 1 − O(φ²) rounded to
/// 1 ± ulp), so that Ning's bracketing chose the propeller-brake region where the CPU chose
/// the windmill one: φ 0.060 vs −0.001 rad, thrust off by 2.8e-4, torque by 2.4e-3. Each
/// element's load coefficients N′/(½ρW²c), T′/(½ρW²c) are held to what its φ difference and
/// the f32 rounding allow (the bound is at the end of the test); the plain relative errors of
/// the totals, where they do not cancel, to twice the scaled bound.
#[test]
fn bem_gpu_matches_cpu() {
    assert_parity("bem", &[], REALISATIONS, BOUND);
}

/// [`bem_gpu_matches_cpu`] with the drag terms in both inductions (`[model.aero]`, AeroDyn 15
/// `AIDrag = TIDrag = True`), on the same bounds: the drag terms add one product and one
/// quotient by sin φ to k and k′, rounding of the size already allowed for, and give the
/// cylinder sections (c_l = 0) an induction, so the root bookkeeping is exercised there too.
/// With the tangential drag the kernel stops Brent at a finer φ (`F32_PHI_TOLERANCE_
/// TANGENTIAL_DRAG`, src/gpu/bem.rs says why); measured over 4 seeds before that change:
/// thrust up to 1.2e-4 (over the bound); after it, over 5 seeds: ≤ 5.8e-6 thrust, ≤ 1.3e-5 torque.
#[test]
fn bem_gpu_matches_cpu_with_drag_in_the_induction() {
    let options = [
        "model.aero.drag_in_axial_induction=true",
        "model.aero.drag_in_tangential_induction=true",
    ];
    assert_parity("bem_drag", &options, OPTION_REALISATIONS, BOUND);
}

/// [`bem_gpu_matches_cpu`] with the Pitt–Peters skewed-wake correction (`[model.aero]
/// skewed_wake`, AeroDyn 15 `SkewMod = 2`), on the same bounds: the correction adds the skew
/// angle and downwind azimuth per rotor (acos, atan2 of f32 vectors) and per element one
/// product and a fresh φ = atan2 and polar look-up, rounding of the size already allowed for;
/// the random poses and platform velocities give skew angles of ≈ 0–25° (more at 4 m/s).
/// The corrected φ is the solved root shifted by the triangle's change (src/model/bem.rs):
/// recomputing it as atan2(V_x (1 − a), V_y (1 + a′)) alone put the totals up to 1.1e-4 of
/// Σ|contributions| off (3 seeds, over the bound). Measured over 8 seeds since: thrust
/// ≤ 4.5e-5, torque ≤ 9.6e-5 (seed 5: 4.3 m/s at 12.2 rpm, tip-speed ratio ≈ 19), typically
/// 2e-5–3e-5, against ≈ 1.3e-5 without the correction. So this case's bound is twice the
/// criterion's, [`SKEWED_WAKE_BOUND`]: the corrected φ carries the root's f32 error through
/// the correction's derivative, largest near the tip at the random states' extreme tip-speed
/// ratios (≈ 19), and at 9.6e-5 a fresh seed could cross 1e-4 without anything being wrong;
/// a wrong correction (a sign of its cos(ψ − ψ_dw), its factor) moves the totals by ≈ 1e-2
/// (tests/skew.rs: up to 1.5 % at 30° yaw), fifty times this bound.
#[test]
fn bem_gpu_matches_cpu_with_skewed_wake() {
    assert_parity(
        "bem_skew",
        &["model.aero.skewed_wake=true"],
        OPTION_REALISATIONS,
        SKEWED_WAKE_BOUND,
    );
}

/// The scaled bound of [`bem_gpu_matches_cpu_with_skewed_wake`] (its doc says why).
const SKEWED_WAKE_BOUND: f64 = 2e-4;

/// [`bem_gpu_matches_cpu`] with the tower's potential flow and Powles shadow (`[model.aero]
/// tower_potential`, `tower_shadow`, AeroDyn 15 `TwrPotent = TwrShadow = 1`) on the OC3
/// rotor, on the same bounds: the disturbance adds per element a look-up of the tower's
/// section, one normalisation and a few products of f32 quantities of order 1 (x̄, ȳ ≈ 2–40,
/// u/W − 1 ≈ (R_t/r)² ≤ 0.13), which move V_x by a few ulp, rounding of the size already
/// allowed for. The random states put the blades at any azimuth, so the elements below the
/// tower's top pass beside it and the potential flow moves them (counted); the upwind rotor
/// sees no shadow. Measured on lavapipe over 3 seeds: thrust ≤ 6.0e-6, torque ≤ 1.6e-5 of
/// Σ|contributions| (as without the option), ≈ 5 700 elements of 13 056 moved.
#[test]
fn bem_gpu_matches_cpu_with_tower_influence() {
    let options = [
        "model.aero.tower_potential=true",
        "model.aero.tower_shadow=true",
    ];
    assert_parity("bem_tower", &options, OPTION_REALISATIONS, BOUND);
}

/// [`bem_gpu_matches_cpu_with_tower_influence`] for the Powles shadow alone on the OC3 rotor
/// mirrored downwind of the tower (apex x, precone and shaft tilt reversed, as
/// tests/tower_influence.rs), where the shadow acts: deficits of 47–50 % of V_x behind the
/// tower, its width |ȳ| < √r̄ and the −0.5 limit exercised (the elements it moves are
/// counted). The deficit's largest slope across the wake, ≈ π C_d / r̄ ≈ 0.7 per unit of ȳ,
/// turns an f32 position error of ~1e-6 in ȳ into ~1e-6 of V_x: the same bounds. Measured on
/// lavapipe over 3 seeds: thrust ≤ 5.8e-6, torque ≤ 1.4e-5, ≈ 900–1 100 elements moved.
#[test]
fn bem_gpu_matches_cpu_with_tower_shadow_downwind() {
    let scenario = load(&["model.aero.tower_shadow=true".to_string()]);
    let downwind = |mut rotor: Rotor| {
        rotor.apex.x = -rotor.apex.x;
        rotor.precone = -rotor.precone;
        rotor.shaft_tilt = -rotor.shaft_tilt;
        rotor
    };
    let rotor = downwind(scenario.rotor.clone());
    let baseline = downwind(load(&[]).rotor);
    assert_parity_on(
        "bem_tower_downwind",
        &rotor,
        scenario.environment.air_density,
        Some(&baseline),
        random_states(OPTION_REALISATIONS),
        BOUND,
    );
}

/// [`bem_gpu_matches_cpu`] at the states where Buhl's high-induction relation degenerates:
/// Ning's (2014) a = (g₁ − √g₂)/g₃ is the root of g₃a² − 2g₁a + C = 0 (C = 2Fk − 4/9), and
/// where g₃ = 2Fk − 25/9 + 2F vanishes (F < 5/6, k = 25/(18F) − 1 > 2/3) numerator and
/// denominator vanish together. Written so, the f32 residual was noise in a narrow band of φ
/// around that curve, and Brent could close on a false sign change there: in gpu_parity_step
/// (seed 1797896357410655893, realisation 16, its third RK4 stage) blade 3's element 16 took
/// φ = 0.08502 rad with residual 4.7e-5 where the CPU's root is 0.08356, its normal force 1 %
/// high, the rotor's yaw moment off by 10 kN·m and the step's yaw 3 % off. The kernel now takes
/// the root as C/(g₁ + √g₂) where g₁ ≥ 0 (`buhl_one_minus_a`), which has no such cancellation.
///
/// States: uniform wind (no shear, pose at rest, pitch 0) at three rotor speeds; for each
/// element in the high-induction region of blade 1 (azimuth 0), the wind speed at which its
/// CPU root lies on g₃ = 0 — where the relation's root is the linear one, a = C/(2g₁) =
/// (21 − 18F)/(30 − 18F) — found by bisection, and 16 states a few f32 ulp apart around it
/// (`degenerate_buhl_states`). Bound on φ: 2e-5 rad, twice the f32 spread measured on the
/// random states (≤ 1.0e-5 rad, on the outer elements; `bem_gpu_matches_cpu`). Measured on
/// lavapipe (6 crossings, at elements 16 and 17 of blade 1; 96 states): with Ning's form φ
/// up to 3.1e-5 rad (element 16), thrust 1.0e-5 and torque 2.6e-5 of Σ|contributions|; with
/// the rationalised one φ ≤ 7.5e-6 rad, thrust 6.0e-6, torque 1.5e-5. The totals keep the
/// criterion's bound.
#[test]
fn bem_gpu_matches_cpu_where_buhls_relation_degenerates() {
    let scenario = load(&[]);
    let phi = assert_parity_on(
        "bem_buhl",
        &scenario.rotor,
        scenario.environment.air_density,
        None,
        |rotor| degenerate_buhl_states(rotor, scenario.environment.air_density),
        BOUND,
    );
    if let Some(phi) = phi {
        phi.assert_within(DEGENERATE_PHI_BOUND);
    }
}

/// φ bound of [`bem_gpu_matches_cpu_where_buhls_relation_degenerates`], rad (its doc says why).
const DEGENERATE_PHI_BOUND: f64 = 2e-5;

/// Prandtl's tip × hub loss factor F of an element at span `r` and inflow angle `phi`
/// (AeroDyn 15's form, as src/model/bem.rs).
fn loss_factor(rotor: &Rotor, r: f64, phi: f64) -> f64 {
    let b = rotor.num_blades as f64;
    let prandtl = |f: f64| 2.0 / PI * (-f / phi.sin().abs()).exp().acos();
    let tip = match rotor.tip_loss {
        true => prandtl(b * (rotor.tip_radius - r) / (2.0 * r)),
        false => 1.0,
    };
    let hub = match rotor.hub_loss {
        true => prandtl(b * (r - rotor.hub_radius) / (2.0 * rotor.hub_radius)),
        false => 1.0,
    };
    tip * hub
}

/// The states of [`bem_gpu_matches_cpu_where_buhls_relation_degenerates`] (its doc).
fn degenerate_buhl_states(rotor: &Rotor, air_density: f64) -> Vec<State> {
    let state = |speed: f64, rpm: f64| State {
        dofs: [0.0; 6],
        velocity: Vec3::zeros(),
        angular_velocity: Vec3::zeros(),
        rotor: RotorState {
            azimuth: 0.0,
            speed: rpm * PI / 30.0,
            pitch: 0.0,
        },
        inflow: Inflow {
            hub_speed: speed as f32 as f64,
            shear_exponent: 0.0,
            hub_height: rotor.apex.z,
        },
    };
    let mut out = RotorLoads::new(rotor);
    // a − (21 − 18F)/(30 − 18F) of element i at its CPU root, where it is in Buhl's region.
    let mut gap = |speed: f64, rpm: f64, i: usize| {
        let s = state(speed, rpm);
        out.forget_warm_start();
        rotor_loads(
            rotor,
            air_density,
            &s.inflow,
            &s.motion(),
            &s.rotor,
            &mut out,
        );
        let e = &out.elements[i];
        let f = loss_factor(rotor, rotor.elements[i].r, e.phi);
        (e.a > 0.4 && f < 5.0 / 6.0).then(|| e.a - (21.0 - 18.0 * f) / (30.0 - 18.0 * f))
    };
    let mut states = Vec::new();
    for rpm in [9.0, 10.5, 12.1] {
        for i in 0..rotor.elements.len() {
            let speeds: Vec<f64> = (0..=110).map(|k| 3.0 + 0.2 * k as f64).collect();
            for pair in speeds.windows(2) {
                let (mut lo, mut hi) = (pair[0], pair[1]);
                let (Some(g_lo), Some(g_hi)) = (gap(lo, rpm, i), gap(hi, rpm, i)) else {
                    continue;
                };
                if g_lo * g_hi > 0.0 {
                    continue;
                }
                for _ in 0..50 {
                    let mid = 0.5 * (lo + hi);
                    match gap(mid, rpm, i) {
                        Some(g) if g * g_lo > 0.0 => lo = mid,
                        Some(_) => hi = mid,
                        None => break,
                    }
                }
                println!(
                    "element {} at {rpm} rpm: root on g₃ = 0 at {lo:.9} m/s",
                    i + 1
                );
                let ulp = f64::from(f32::EPSILON) * lo;
                states.extend((-8..8).map(|j| state(lo + f64::from(j) * ulp, rpm)));
            }
        }
    }
    assert!(!states.is_empty(), "no element's root crosses g₃ = 0");
    states
}

/// The OC3 scenario with `overrides` on the axisymmetric quasi-steady BEM: the skewed wake,
/// the tower's potential flow and the unsteady airfoil (on by default, the OC3 deck's) off unless `overrides` switch
/// them on, so that each test exercises its option alone on its own bound.
fn load(overrides: &[String]) -> fowt::scenario::Scenario {
    let plain = [
        "model.aero.skewed_wake=false",
        "model.aero.tower_potential=false",
        "model.aero.unsteady_airfoil=false",
    ];
    let all: Vec<String> = plain
        .iter()
        .map(|o| o.to_string())
        .chain(overrides.iter().cloned())
        .collect();
    fowt::scenario::load(Path::new("scenarios/oc3_hywind.toml"), &all).expect("OC3 scenario loads")
}

/// Issue 4's criterion: 1e-4 of Σ|contributions| on the totals.
const BOUND: f64 = 1e-4;

/// GPU vs CPU at `realisations` random states of the OC3 scenario with `overrides`, the totals
/// within `bound` of Σ|contributions|; every realisation's elements are compared too. With
/// overrides, the OC3 rotor without them is the baseline of [`assert_parity_on`].
fn assert_parity(name: &str, overrides: &[&str], realisations: usize, bound: f64) {
    let overrides: Vec<String> = overrides.iter().map(|o| o.to_string()).collect();
    let scenario = load(&overrides);
    let baseline = (!overrides.is_empty()).then(|| load(&[]).rotor);
    assert_parity_on(
        name,
        &scenario.rotor,
        scenario.environment.air_density,
        baseline.as_ref(),
        random_states(realisations),
        bound,
    );
}

/// [`assert_parity`] for `rotor`. With a `baseline` (the rotor without the option under test)
/// the elements whose CPU inflow angle the option moves by more than 1e-6 rad are counted,
/// and there must be some: the random states exercise the option.
fn assert_parity_on(
    name: &str,
    rotor: &Rotor,
    air_density: f64,
    baseline: Option<&Rotor>,
    states: impl FnOnce(&Rotor) -> Vec<State>,
    bound: f64,
) -> Option<Worst<(usize, usize)>> {
    let _runtime_dir = RuntimeDir::set(name);
    let ctx = context()?;
    let per_rotor = rotor.num_blades * rotor.elements.len();
    let states = states(rotor);
    let realisations = states.len();
    let inputs: Vec<BemInput> = states
        .iter()
        .map(|s| {
            BemInput::new(
                &s.dofs,
                &s.velocity,
                &s.angular_velocity,
                &s.rotor,
                &s.inflow,
            )
        })
        .collect();

    // lavapipe stops shader loops silently after 65 535 iterations: one invocation runs
    // B × n × (Brent's budget + its ≤ 46 polar look-ups × the index's forward steps).
    let steps = rotor
        .polars
        .iter()
        .map(|p| GpuPolarIndex::new(&p.alpha.iter().map(|&a| a as f32).collect::<Vec<_>>()).steps)
        .max()
        .unwrap_or(0) as usize;
    let trips = per_rotor * (BRENT_ITERATIONS + (BRENT_ITERATIONS + 6) * steps);
    println!("loop trips per invocation ≤ {trips} (polar index steps ≤ {steps})");
    assert!(trips < 65_535);
    let kernel = BemKernel::new(&ctx, rotor, air_density).expect("kernel");
    let gpu = kernel.run(&ctx, &inputs, realisations).expect("GPU run");
    assert_eq!(gpu.rotors.len(), realisations);
    assert_eq!(gpu.elements.len(), realisations * per_rotor);

    let names = ["thrust", "torque", "force", "moment"];
    let mut cpu = RotorLoads::new(rotor);
    let mut without = baseline.map(RotorLoads::new);
    let mut moved = 0usize;
    let mut scaled = names.map(|q| Worst::new(format!("{q}, of Σ|contributions| (realisation)")));
    let mut plain = names.map(|q| Worst::new(format!("{q}, relative (realisation)")));
    let mut phi_err = Worst::new("φ, rad (realisation, element)");
    let mut other_roots = 0usize;
    let mut coefficient_err =
        Worst::new("element |Δc_n| + |Δc_t| of its bound (realisation, element)");
    let polar_bounds: Vec<(f64, f64)> = rotor.polars.iter().map(polar_bounds).collect();
    for (i, s) in states.iter().enumerate() {
        let motion = s.motion();
        cpu.forget_warm_start();
        rotor_loads(rotor, air_density, &s.inflow, &motion, &s.rotor, &mut cpu);
        if let (Some(base), Some(out)) = (baseline, without.as_mut()) {
            rotor_loads(base, air_density, &s.inflow, &motion, &s.rotor, out);
            let pairs = zip("option vs baseline elements", &cpu.elements, &out.elements);
            moved += pairs.filter(|(a, b)| (a.phi - b.phi).abs() > 1e-6).count();
        }
        let g = &gpu.rotors[i];
        assert_eq!(g.not_converged, 0, "realisation {i}: {g:?}");
        assert!(
            g.iterations as usize <= g.solved as usize * BRENT_ITERATIONS,
            "realisation {i}: device loop count within the Brent budget of the solved elements"
        );
        assert!(g.solved as usize <= per_rotor);
        let scale = scales(rotor, &s.rotor, &cpu);
        let pairs = [
            ([f64::from(g.thrust)], [cpu.thrust]),
            ([f64::from(g.torque)], [cpu.torque]),
        ];
        let vectors = [
            (vec3(&g.force), cpu.wrench.force),
            (vec3(&g.moment), cpu.wrench.moment),
        ];
        let totals = [
            cpu.thrust.abs(),
            cpu.torque.abs(),
            cpu.wrench.force.norm(),
            cpu.wrench.moment.norm(),
        ];
        for q in 0..4 {
            let (got, want): (&[f64], &[f64]) = match q {
                0 | 1 => (&pairs[q].0, &pairs[q].1),
                _ => (vectors[q - 2].0.as_slice(), vectors[q - 2].1.as_slice()),
            };
            scaled[q].compare_norm(got, want, finite("Σ|contributions|", i, scale[q]), i);
            if totals[q] >= 0.5 * scale[q] {
                plain[q].compare_norm(got, want, totals[q], i);
            }
        }
        let pairs = zip("GPU vs CPU elements", gpu.elements_of(i), &cpu.elements);
        for (j, (ge, ce)) in pairs.enumerate() {
            let d = phi_err.compare(f64::from(ge.phi), ce.phi, 1.0, (i, j));
            if d > 1e-4 {
                other_roots += 1;
                println!(
                    "realisation {i} element {j}: φ GPU {} CPU {}",
                    ge.phi, ce.phi
                );
            }
            let element = &rotor.elements[j % rotor.elements.len()];
            let gc = coefficients(
                f64::from(ge.normal_force),
                f64::from(ge.tangential_force),
                f64::from(ge.relative_speed),
                element.chord,
                air_density,
            );
            let cc = coefficients(
                ce.normal_force,
                ce.tangential_force,
                ce.relative_speed,
                element.chord,
                air_density,
            );
            let (slope, size) = polar_bounds[element.polar];
            let theta = element.twist + s.rotor.pitch;
            let bound =
                2.0 * (slope + size) * d + 16.0 * U * (size + slope * (ce.phi.abs() + theta.abs()));
            let e = (gc[0] - cc[0]).abs() + (gc[1] - cc[1]).abs();
            coefficient_err.add(
                finite("element coefficient error", (i, j), e) / bound,
                (i, j),
            );
        }
    }
    for q in 0..4 {
        let st = &states[scaled[q].at()];
        println!(
            "{} ({:.1} m/s, {:.1} rpm, pitch {:.1}°); {}",
            scaled[q],
            st.inflow.hub_speed,
            st.rotor.speed * 30.0 / PI,
            st.rotor.pitch.to_degrees(),
            plain[q]
        );
    }
    println!(
        "{name}: elements of {realisations} realisations: {phi_err}, {other_roots} elements with \
         |Δφ| > 1e-4 rad (f32 φ tolerance {:e} rad); {coefficient_err}",
        f32_phi_tolerance(rotor)
    );
    if baseline.is_some() {
        println!("{name}: the option moves φ of {moved} elements by > 1e-6 rad");
        assert!(moved > 0, "the random states do not exercise the option");
    }
    assert_eq!(other_roots, 0, "elements on another root of R(φ)");
    for q in 0..4 {
        scaled[q].assert_within(bound);
        // The plain relative error is taken only where the total is at least half the sum of
        // the sizes it adds up (little cancellation), so it is at most twice the scaled error:
        // twice the scaled bound carried over, and a NaN total fails here too.
        plain[q].assert_within(2.0 * bound);
    }
    // An element's coefficients follow its φ: with S the steepest slope of its polar
    // (|dc_l/dα| + |dc_d/dα|) and C = max|c_l| + max|c_d|, the tables are piecewise linear and
    // sin, cos 1-Lipschitz, so a φ that differs by Δφ moves c_n and c_t together by at most
    // 2(S + C)|Δφ| (exactly, not only to first order); the f32 rounding adds ≤ 16 u (C +
    // S(|φ| + |θ|)): α = φ − θ rounded (≤ 2 u (|φ| + |θ|), times S), the interpolation,
    // sin/cos, the products and the quotient by q on both sides (≤ 16 u C together). A
    // coefficient error above this bound is a load formula that differs from the CPU's, not
    // rounding.
    coefficient_err.assert_within(1.0);
    Some(phi_err)
}
