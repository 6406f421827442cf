//! Morison strips, keel heave term and additional loads on the OC3-Hywind spar, against
//! closed-form integrals of linear Airy kinematics and Jonkman 2010 (NREL/TP-500-47535 §4).

mod common;

use common::check::zip;
use fowt::model::Environment;
use fowt::model::frame::{Motion, Pose, Vec3};
use fowt::model::morison::{
    AdditionalLoads, Morison, MorisonCoefficients, additional_loads, morison_loads,
};
use fowt::model::spar::{Spar, Strip};
use fowt::model::waves::{Current, CurrentProfile, Sea, WaveComponent, wave_number};
use std::f64::consts::PI;

const RHO: f64 = 1025.0;
/// TP-500-47535 §4 strip-theory coefficient (shared/data platform.toml).
const CA: f64 = 0.969954;
const DEPTH: f64 = 320.0;
const G: f64 = 9.80665;

/// OC3-Hywind profile, TP-500-47535 Table 3-1 / HydroDyn joints.
fn oc3() -> Spar {
    Spar::new(vec![-120.0, -12.0, -4.0, 10.0], vec![9.4, 9.4, 6.5, 6.5]).unwrap()
}

fn coefficients(drag: f64, keel_drag: f64) -> MorisonCoefficients {
    MorisonCoefficients {
        drag,
        added_mass: CA,
        keel_added_mass: 1.0,
        keel_drag,
        strips: 40,
    }
}

fn model(drag: f64, keel_drag: f64) -> Morison {
    Morison::new(&oc3(), coefficients(drag, keel_drag))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The wetted pieces of OC3 as (z0, z1, D0, D1).
const PIECES: [(f64, f64, f64, f64); 3] = [
    (-120.0, -12.0, 9.4, 9.4),
    (-12.0, -4.0, 9.4, 6.5),
    (-4.0, 0.0, 6.5, 6.5),
];

/// Coefficients (ascending powers of z) of `zᵏ A(z)` on a piece, `A = π/4 (α + β z)²`.
fn area_poly(piece: (f64, f64, f64, f64), k: usize) -> Vec<f64> {
    let (z0, z1, d0, d1) = piece;
    let beta = (d1 - d0) / (z1 - z0);
    let alpha = d0 - beta * z0;
    let mut p = vec![0.0; k + 3];
    p[k] = PI / 4.0 * alpha * alpha;
    p[k + 1] = PI / 4.0 * 2.0 * alpha * beta;
    p[k + 2] = PI / 4.0 * beta * beta;
    p
}

fn eval(p: &[f64], z: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, c| acc * z + c)
}

fn derivative(p: &[f64]) -> Vec<f64> {
    p.iter()
        .enumerate()
        .skip(1)
        .map(|(i, c)| i as f64 * c)
        .collect()
}

/// `∫ P(z) dz` from z0 to z1, exactly.
fn integral(p: &[f64], z0: f64, z1: f64) -> f64 {
    p.iter()
        .enumerate()
        .map(|(i, c)| c * (z1.powi(i as i32 + 1) - z0.powi(i as i32 + 1)) / (i as f64 + 1.0))
        .sum()
}

/// `∫ P(z) cosh(k(z+h)) dz` exactly, by repeated integration by parts:
/// `Σ_j (−1)ʲ P⁽ʲ⁾(z) F_{j+1}(z)/k^{j+1}`, F alternating sinh, cosh.
fn integral_cosh(p: &[f64], k: f64, z0: f64, z1: f64) -> f64 {
    let anti = |z: f64| {
        let (s, c) = ((k * (z + DEPTH)).sinh(), (k * (z + DEPTH)).cosh());
        let mut d = p.to_vec();
        let mut sum = 0.0;
        for j in 0..p.len() {
            let f = if j % 2 == 0 { s } else { c };
            let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
            sum += sign * eval(&d, z) * f / k.powi(j as i32 + 1);
            d = derivative(&d);
        }
        sum
    };
    anti(z1) - anti(z0)
}

#[test]
fn added_mass_of_the_undisplaced_spar_matches_closed_form_integrals() {
    let m = model(0.6, 0.0);
    let loads = morison_loads(
        &m,
        &Environment::default(),
        &Sea::still(DEPTH, G),
        &Motion::at_rest(Pose::identity()),
        0.0,
    );
    let a = loads.added_mass;
    let moment = |k| {
        PIECES
            .iter()
            .map(|&pc| integral(&area_poly(pc, k), pc.0, pc.1))
            .sum::<f64>()
    };
    let (v, s1, s2) = (moment(0), moment(1), moment(2));
    // A11 = ρ Ca V: strips carry their mean area, so Σ A l is the exact volume (rounding);
    // against the published V = 8029.21 m³ (printed to 0.01 m³): ≈ 7.98e6 kg.
    assert!(rel(a[(0, 0)], RHO * CA * v) < 1e-12);
    assert!(rel(a[(1, 1)], RHO * CA * v) < 1e-12);
    assert!((a[(0, 0)] - RHO * CA * 8029.21).abs() < RHO * CA * 0.01);
    // Midpoint strips: on a strip of length L about z_c, ∫A(z−z_c)dz ≤ max|A'| L³/12 and
    // ∫A(z² − z_c²)dz ≤ (A_max + 2|z_c| max|A'|) L³/12 (only the taper has A' ≠ 0).
    let da_max = PI / 2.0 * 9.4 * 2.9 / 8.0;
    let a_max = PI / 4.0 * 9.4 * 9.4;
    let wet = m.strips.iter().filter(|s| s.z < 0.0);
    let slope = |s: &Strip| if s.area_change != 0.0 { da_max } else { 0.0 };
    let bound1: f64 = wet
        .clone()
        .map(|s| slope(s) * s.length.powi(3) / 12.0)
        .sum();
    let bound2: f64 = wet
        .map(|s| (a_max + 2.0 * s.z.abs() * slope(s)) * s.length.powi(3) / 12.0)
        .sum();
    assert!(
        bound1 < 1e-4 * s1.abs() && bound2 < 1e-3 * s2,
        "bounds {bound1} {bound2}"
    );
    // Sign: a surge acceleration of a body below the PRP (z < 0) loads pitch with
    // M_y = z F_x, F_x = −m a_x, so A15 = ρ Ca ∫A z dz < 0, A24 = −A15.
    assert!(
        (a[(0, 4)] - RHO * CA * s1).abs() <= RHO * CA * bound1,
        "{}",
        a[(0, 4)]
    );
    assert!((a[(1, 3)] + RHO * CA * s1).abs() <= RHO * CA * bound1);
    assert!(
        (a[(3, 3)] - RHO * CA * s2).abs() <= RHO * CA * bound2,
        "{}",
        a[(3, 3)]
    );
    assert!((a[(4, 4)] - RHO * CA * s2).abs() <= RHO * CA * bound2);
    // Keel: half a sphere of water, ρ ⅔ π R³ with R = 4.7 m (model paper eq. 11).
    assert!(rel(a[(2, 2)], RHO * 2.0 / 3.0 * PI * 4.7f64.powi(3)) < 1e-12);
    // Symmetric, with no yaw or heave coupling for an axisymmetric body on its axis.
    assert!((a - a.transpose()).norm() < 1e-9 * a.norm());
    for (i, j) in [(0, 2), (2, 4), (2, 3), (5, 5), (0, 5), (0, 1), (3, 4)] {
        assert!(
            a[(i, j)].abs() < 1e-9 * a.norm(),
            "A[{i}][{j}] = {}",
            a[(i, j)]
        );
    }
}

/// The regular wave H = 6 m, T = 10 s in 320 m of water (OC3 Phase IV regular-wave case,
/// also the model paper's §4 comparison), travelling along +x.
fn regular_wave() -> (Sea, f64, f64, f64) {
    let omega = 2.0 * PI / 10.0;
    let k = wave_number(omega, DEPTH, G);
    let a = 3.0;
    let component = WaveComponent {
        amplitude: a,
        omega,
        k,
        phase: 0.0,
        direction: 0.0,
    };
    let sea = Sea::new(DEPTH, G, vec![component], Current::none());
    (sea, omega, k, a)
}

/// Error bound of the strips' midpoint sums of `∫P(z) cosh(k(z+h)) dz` (P given per piece
/// of [`PIECES`]): `Σ L³/24 · max|f''|` over the wetted strips, with
/// `f'' = (P'' + k²P) cosh + 2kP' sinh` taken at the strip's ends (|f''| is monotone over a
/// strip: the exponential dominates and P is a low-order polynomial without roots there).
/// For `P = zⁿ A` (`area_power = Some(n)`) the strips carry their mean area
/// `A(z_c) + A'' L²/24`, which adds `L³/24 |A''| |z_c|ⁿ cosh(k(z_c+h))`.
fn midpoint_bound(
    m: &Morison,
    k: f64,
    area_power: Option<i32>,
    poly: impl Fn(usize) -> Vec<f64>,
) -> f64 {
    let f2 = |p: &[f64], z: f64| {
        let (d1, d2) = (derivative(p), derivative(&derivative(p)));
        let (s, c) = ((k * (z + DEPTH)).sinh(), (k * (z + DEPTH)).cosh());
        ((eval(&d2, z) + k * k * eval(p, z)) * c + 2.0 * k * eval(&d1, z) * s).abs()
    };
    m.strips
        .iter()
        .filter(|s| s.z < 0.0)
        .map(|s| {
            let piece = PIECES
                .iter()
                .position(|pc| s.z > pc.0 && s.z < pc.1)
                .unwrap();
            let p = poly(piece);
            let (a, b) = (s.z - 0.5 * s.length, s.z + 0.5 * s.length);
            let mean_area = area_power.map_or(0.0, |n| {
                let a2 = 2.0 * area_poly(PIECES[piece], 0)[2];
                a2 * s.z.abs().powi(n) * (k * (s.z + DEPTH)).cosh()
            });
            s.length.powi(3) / 24.0 * (f2(&p, a).max(f2(&p, b)) + mean_area)
        })
        .sum()
}

#[test]
fn surge_wave_excitation_matches_the_closed_form_integral() {
    // Fixed body, Cd = 0: at x = 0 the phase is θ = −ωt; at t = 7.5 s, sin θ = 1 and the
    // horizontal acceleration peaks: F_x = ρ(1+Ca) ω² a/sinh(kh) ∫A cosh(k(z+h)) dz,
    // M_y = ρ(1+Ca) ω² a/sinh(kh) ∫A z cosh(k(z+h)) dz (r × F with r = z ẑ).
    let (sea, omega, k, a) = regular_wave();
    let m = model(0.0, 0.0);
    let env = Environment::default();
    let loads = morison_loads(&m, &env, &sea, &Motion::at_rest(Pose::identity()), 7.5);
    let scale = RHO * (1.0 + CA) * omega * omega * a / (k * DEPTH).sinh();
    let f = |kz| {
        scale
            * PIECES
                .iter()
                .map(|&pc| integral_cosh(&area_poly(pc, kz), k, pc.0, pc.1))
                .sum::<f64>()
    };
    let (fx, my) = (f(0), f(1));
    let bound = |kz| scale * midpoint_bound(&m, k, Some(kz as i32), |i| area_poly(PIECES[i], kz));
    let (tol_fx, tol_my) = (bound(0), bound(1));
    assert!(
        tol_fx < 1e-3 * fx.abs() && tol_my < 1e-3 * my.abs(),
        "{tol_fx} {tol_my}"
    );
    let w = loads.wrench;
    assert!((w.force.x - fx).abs() < tol_fx, "Fx {} vs {fx}", w.force.x);
    assert!(
        (w.moment.y - my).abs() < tol_my,
        "My {} vs {my}",
        w.moment.y
    );
    // At this phase the dynamic pressure (∝ cos θ) vanishes, so no heave or sway load.
    assert!(w.force.z.abs() < 1e-9 * fx.abs() && w.force.y.abs() < 1e-9 * fx.abs());
    // Order of magnitude of the OC3 surge excitation in this sea: ~3.6 MN.
    assert!(fx > 3.0e6 && fx < 4.5e6, "{fx}");
}

#[test]
fn heave_excitation_is_the_froude_krylov_pressure_on_keel_and_taper() {
    // At t = 0 (cos θ = 1) p/ρ = g a cosh(k(z+h))/cosh(kh) and the horizontal acceleration
    // is zero. F_z = ρ g a/cosh(kh) [A_keel cosh(k(h−120)) + ∫_taper A'(z) cosh(k(z+h)) dz]
    // (A' < 0: the taper's face looks up). The keel term is exact; the taper strips are
    // midpoint sums, within their error bound.
    let (sea, _, k, a) = regular_wave();
    let m = model(0.0, 0.0);
    let loads = morison_loads(
        &m,
        &Environment::default(),
        &sea,
        &Motion::at_rest(Pose::identity()),
        0.0,
    );
    let scale = RHO * G * a / (k * DEPTH).cosh();
    let keel = scale * PI / 4.0 * 9.4 * 9.4 * (k * (DEPTH - 120.0)).cosh();
    let taper = scale * integral_cosh(&derivative(&area_poly(PIECES[1], 0)), k, -12.0, -4.0);
    let fz = keel + taper;
    assert!(taper < 0.0 && keel > 0.0 && fz < 0.0);
    let taper_poly = |i: usize| match i {
        1 => derivative(&area_poly(PIECES[1], 0)),
        _ => vec![0.0],
    };
    let tol = scale * midpoint_bound(&m, k, None, taper_poly);
    assert!(tol < 2e-3 * fz.abs(), "{tol}");
    let w = loads.wrench;
    assert!((w.force.z - fz).abs() < tol, "{} vs {fz}", w.force.z);
    assert!(w.force.x.abs() < 1e-9 * fz.abs());
    // The crest over the taper pushes the spar down by ~0.77 MN, where the model paper's
    // eq. 8 term ρ g A_wp η would push it up by 1.0 MN: why that term overestimates heave.
    assert!(fz > -0.8e6 && fz < -0.4e6, "{fz}");
}

fn current(speed: f64, direction: f64) -> Sea {
    let current = Current {
        speed,
        direction,
        profile: CurrentProfile::Uniform,
    };
    Sea::new(DEPTH, G, Vec::new(), current)
}

/// `∫D dz` over body heights [keel, top] of OC3's wetted part (D linear: exact).
fn diameter_integral(top: f64) -> f64 {
    let cyl = 9.4 * 108.0 + (9.4 + 6.5) / 2.0 * 8.0;
    cyl + 6.5 * (top + 4.0)
}

#[test]
fn drag_in_uniform_current_is_the_integral_of_the_diameter() {
    // ½ ρ Cd U² ∫D dz, with ∫D dz = 1104.8 m² up to the SWL; D is linear on each strip, so
    // the midpoint sum is exact (rounding). Heave moves the waterline along the body:
    // 2 m up wets body z ≤ −2 m, 3 m down wets z ≤ 3 m (the partial strip counts exactly).
    let (u, cd) = (1.2, 0.6);
    let sea = current(u, 0.0);
    let m = model(cd, 1.0);
    for (heave, top) in [(0.0, 0.0), (2.0, -2.0), (-3.0, 3.0)] {
        let pose = Pose::from_dofs(&[0.0, 0.0, heave, 0.0, 0.0, 0.0]);
        let w = morison_loads(
            &m,
            &Environment::default(),
            &sea,
            &Motion::at_rest(pose),
            0.0,
        )
        .wrench;
        let exact = 0.5 * RHO * cd * u * u * diameter_integral(top);
        assert!(
            rel(w.force.x, exact) < 1e-12,
            "heave {heave}: {} vs {exact}",
            w.force.x
        );
        // No vertical or lateral drag: the keel sees no axial flow.
        assert!(w.force.y.abs() < 1e-12 * exact && w.force.z.abs() < 1e-12 * exact);
    }
    assert!(rel(diameter_integral(0.0), 1104.8) < 1e-12);
}

#[test]
fn body_velocity_in_still_water_equals_the_opposite_current() {
    // Morison drag depends on u_fluid − v_body only (model paper eq. 10).
    let v = Vec3::new(0.7, -0.4, 0.0);
    let m = model(0.6, 0.0);
    let env = Environment::default();
    let moving = Motion {
        velocity: v,
        ..Motion::at_rest(Pose::identity())
    };
    let w_moving = morison_loads(&m, &env, &Sea::still(DEPTH, G), &moving, 0.0).wrench;
    let sea = current(v.norm(), (-v.y).atan2(-v.x));
    let w_current = morison_loads(&m, &env, &sea, &Motion::at_rest(Pose::identity()), 0.0).wrench;
    let scale = w_current.force.norm();
    assert!((w_moving.force - w_current.force).norm() < 1e-12 * scale);
    assert!((w_moving.moment - w_current.moment).norm() < 1e-12 * scale * 120.0);
    // And it opposes the motion.
    assert!(w_moving.force.dot(&v) < 0.0);
}

#[test]
fn keel_damping_opposes_heave_velocity_quadratically() {
    // Model paper eq. 11: F_z = −C_vd |ż| ż with C_vd = ½ ρ Cd A_keel, A_keel = π 4.7².
    let cd = 4.8;
    let m = model(0.6, cd);
    let env = Environment::default();
    for w in [0.5, -0.3] {
        let motion = Motion {
            velocity: Vec3::new(0.0, 0.0, w),
            ..Motion::at_rest(Pose::identity())
        };
        let f = morison_loads(&m, &env, &Sea::still(DEPTH, G), &motion, 0.0)
            .wrench
            .force;
        let exact = -0.5 * RHO * cd * PI * 4.7 * 4.7 * w.abs() * w;
        assert!(rel(f.z, exact) < 1e-12, "{} vs {exact}", f.z);
    }
}

#[test]
fn added_mass_of_a_tilted_spar_is_symmetric_and_follows_the_axis() {
    // Pitched by θ, the strips' transverse projector becomes I − e eᵀ: the heave added mass
    // gains ρ Ca Σ A l sin²θ from the strips and the keel's share becomes cos²θ, while the
    // matrix stays symmetric positive semi-definite (it is a sum of m·JᵀQJ terms).
    let theta: f64 = 0.2;
    let m = model(0.6, 0.0);
    let pose = Pose::from_dofs(&[0.0, 0.0, 0.0, 0.0, theta, 0.0]);
    let a = morison_loads(
        &m,
        &Environment::default(),
        &Sea::still(DEPTH, G),
        &Motion::at_rest(pose),
        0.0,
    )
    .added_mass;
    assert!((a - a.transpose()).norm() < 1e-9 * a.norm());
    let eig = a.symmetric_eigen().eigenvalues;
    assert!(eig.min() > -1e-9 * a.norm(), "{eig}");
    // Wetted axial length is the body below s = 0 (the PRP stays at the SWL): still V.
    let strips = RHO * CA * 8029.2092;
    let keel = RHO * 2.0 / 3.0 * PI * 4.7f64.powi(3);
    let (s2, c2) = (theta.sin().powi(2), theta.cos().powi(2));
    assert!(
        rel(a[(2, 2)], strips * s2 + keel * c2) < 1e-6,
        "{}",
        a[(2, 2)]
    );
    assert!(
        rel(a[(0, 0)], strips * c2 + keel * s2) < 1e-6,
        "{}",
        a[(0, 0)]
    );
}

#[test]
fn additional_loads_oppose_motion_with_the_oc3_values() {
    // TP-500-47535 §4 / Table 5-1 (HydroDyn AddBLin, AddCLin): B11 = B22 = 1e5 N·s/m,
    // B33 = 1.3e5 N·s/m, B66 = 1.3e7 N·m·s/rad, C66 = 9.834e7 N·m/rad.
    let add = AdditionalLoads {
        damping: [1e5, 1e5, 1.3e5, 0.0, 0.0, 1.3e7],
        stiffness: [0.0, 0.0, 0.0, 0.0, 0.0, 9.834e7],
    };
    let q = [1.0, -2.0, 0.5, 0.01, 0.02, 0.05];
    let qdot = [0.3, 0.1, -0.2, 0.01, -0.02, 0.004];
    let w = additional_loads(&add, &q, &qdot).to_array();
    let expected = [-3e4, -1e4, 2.6e4, 0.0, 0.0, -1.3e7 * 0.004 - 9.834e7 * 0.05];
    for (got, want) in zip("wrench components", &w, &expected) {
        assert!(
            (got - want).abs() < 1e-9 * want.abs().max(1.0),
            "{w:?} vs {expected:?}"
        );
    }
}

#[test]
fn a_pitching_spar_keeps_only_the_keels_centripetal_reaction() {
    // Pitch rate Ω in still water, Cd = 0: every strip point accelerates by −Ω² r, along the
    // axis, which the transverse projector removes; the keel's added mass
    // B_m = ρ ⅔ π R³ (eq. 11) resists its acceleration Ω²·120 m toward the PRP with
    // F_z = −B_m Ω² 120 m, acting on the axis (no moment).
    let omega = 0.05;
    let m = model(0.0, 4.8);
    let motion = Motion {
        angular_velocity: Vec3::new(0.0, omega, 0.0),
        ..Motion::at_rest(Pose::identity())
    };
    let w = morison_loads(
        &m,
        &Environment::default(),
        &Sea::still(DEPTH, G),
        &motion,
        0.0,
    )
    .wrench;
    let exact = -RHO * 2.0 / 3.0 * PI * 4.7f64.powi(3) * omega * omega * 120.0;
    assert!(rel(w.force.z, exact) < 1e-12, "{} vs {exact}", w.force.z);
    assert!(w.force.x.abs() < 1e-9 * exact.abs() && w.moment.norm() < 1e-9 * exact.abs());
}
