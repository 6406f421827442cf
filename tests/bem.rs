//! Verification of the BEM rotor model against published NREL 5 MW numbers and analytic
//! identities. Run with `--nocapture` to see the key numbers.

mod common;

use common::check::{Worst, zip};
use std::f64::consts::PI;
use std::fs;

use fowt::model::bem::{self, ElementSolution, Rotor, RotorLoads, RotorState, rotor_loads, steady};
use fowt::model::frame::{Motion, Pose, Vec3};
use fowt::model::wind::Inflow;

const RHO: f64 = 1.225; // [TP38060], r-test AirDens
const DATA: &str = "scenarios/data/nrel5mw";

/// The NREL 5 MW rotor on the OC3 tower, as the default scenario defines it (hub radius
/// 1.5 m, tip 63 m, precone 2.5°, tilt 5°, apex ≈ (−5.000, 0, 90.000)).
/// The OC3 scenario's rotor, isolated: the tower's potential flow (on by default, the OC3
/// deck's `TwrPotent = 1`) is tests/tower_influence.rs's; the references here (CCBlade, WT_Perf,
/// ROSCO's tables) are of the rotor alone.
fn nrel5mw() -> Rotor {
    fowt::scenario::load(
        std::path::Path::new("scenarios/oc3_hywind.toml"),
        &["model.aero.tower_potential=false".to_string()],
    )
    .unwrap()
    .rotor
}

fn rpm_for_tsr(rotor: &Rotor, tsr: f64, wind: f64) -> f64 {
    tsr * wind / rotor.tip_radius * 30.0 / PI
}

/// The ROSCO CCBlade performance table: (pitch_deg, tsr, cp, ct).
struct RoscoTable {
    pitch: Vec<f64>,
    tsr: Vec<f64>,
    cp: Vec<Vec<f64>>,
    ct: Vec<Vec<f64>>,
}

fn rosco_table() -> RoscoTable {
    let text = fs::read_to_string(format!("{DATA}/Cp_Ct_Cq.txt")).expect("Cp_Ct_Cq.txt");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    let (pitch, tsr) = (rows[0].clone(), rows[1].clone());
    let n = tsr.len();
    // rows[2] is the wind speed; then Cp, Ct, Cq matrices of n rows each.
    RoscoTable {
        cp: rows[3..3 + n].to_vec(),
        ct: rows[3 + n..3 + 2 * n].to_vec(),
        pitch,
        tsr,
    }
}

#[test]
fn maximum_power_coefficient_matches_jonkman_2009() {
    // Jonkman et al. 2009, NREL/TP-500-38060 §7.1: Cp,max = 0.482 at TSR 7.55, pitch 0
    // (WT_Perf/AeroDyn on the same blade and polars). Cp does not depend on wind speed here
    // (single-Reynolds polars), so one wind speed serves the whole scan. 3 % covers the BEM
    // variant differences (drag kept out of the induction as AeroDyn 15 does, Buhl instead of
    // AeroDyn 14's Glauert correction, node summation); the Cp(TSR) curve is flat near its peak
    // (±1 % over ±0.6 in TSR), so the peak location is only held to ±0.6.
    let rotor = nrel5mw();
    let wind = 8.0;
    let (mut best_cp, mut best_tsr) = (0.0, 0.0);
    for i in 0..=120 {
        let tsr = 5.0 + 0.05 * i as f64;
        let loads = steady(&rotor, RHO, wind, rpm_for_tsr(&rotor, tsr, wind), 0.0);
        if loads.cp > best_cp {
            (best_cp, best_tsr) = (loads.cp, tsr);
        }
    }
    eprintln!("Cp max = {best_cp:.4} at TSR {best_tsr:.2} (Jonkman 2009: 0.482 at 7.55)");
    assert!((best_cp - 0.482).abs() / 0.482 < 0.03, "Cp max {best_cp}");
    assert!((best_tsr - 7.55).abs() <= 0.6, "TSR at Cp max {best_tsr}");
}

#[test]
fn power_at_rated_matches_jonkman_2009() {
    // Jonkman et al. 2009 Table 1-1 / §7: rated 11.4 m/s at 12.1 rpm, mechanical power
    // 5.297 MW (5 MW / 94.4 % generator efficiency); the rated point sits at pitch 0 on the
    // edge of region 3. The published value is FAST/AeroDyn's; the BEM choices move ours
    // (measured here, printed below): tip loss −6.4 % (without it 5.79 MW, outside the window),
    // tilt and precone −1.4 %, swirl −0.8 %, drag in the induction would give −0.1 %, hub loss
    // ≈ 0. Window 5.2–5.6 MW: ±4 % around the published value, the size of those choices.
    let rotor = nrel5mw();
    let loads = steady(&rotor, RHO, 11.4, 12.1, 0.0);
    eprintln!(
        "rated 11.4 m/s, 12.1 rpm, pitch 0: P = {:.3} MW, T = {:.1} kN, Cp = {:.4}, Ct = {:.4}",
        loads.power / 1e6,
        loads.thrust / 1e3,
        loads.cp,
        loads.ct
    );
    assert!(
        loads.power > 5.2e6 && loads.power < 5.6e6,
        "P = {}",
        loads.power
    );
    // Each BEM choice against its analytic size (power without it / with it, minus 1).
    let (b, r) = (rotor.num_blades as f64, rotor.tip_radius);
    let tsr = 12.1 * PI / 30.0 * r / 11.4;
    // Tip loss, Prandtl's F = (2/π) acos(exp(−B(R − r)/(2r sin φ))): as Glauert showed, it
    // takes an outer annulus of width ΔR = ∫(1 − F) dr = 2 ln 2 · R sin φ_t / B out of the disc
    // (∫₀^∞ (2/π) asin(e^{−x}) dx = ln 2), φ_t the tip's inflow angle, tan φ_t = (1 − a)/λ with
    // the Betz a = 1/3. With the ideal, uniform power density over the disc the loss is
    // 1 − (1 − ΔR/R)² (8.6 % here: λ = 7.0, ΔR = 2.8 m). The NREL 5 MW blade's tapered tip
    // carries less than the ideal loading, so the loss is at most that (+10 % for the a = 1/3
    // in φ_t); and at λ = 7.0, within 8 % of its design λ = 7.55, its outboard loading is near
    // the ideal one, so the loss is at least half of it.
    let x = 2.0 * 2f64.ln() * (2.0 / 3.0 / tsr).atan().sin() / b;
    let prandtl = 1.0 - (1.0 - x).powi(2);
    // Hub loss, F_hub = (2/π) acos(exp(−B(r − r_h)/(2 r_h sin φ))): at the first lifting
    // section (DU40, r = 11.75 m, φ ≈ 0.5 rad) 1 − F_hub ≈ 3e-10; inboard of it the sections
    // are cylinders with c_l = 0, whose induction is zero with or without F (drag is left out
    // of the induction, as in AeroDyn 15). So the power does not change beyond the solver's
    // φ tolerance (1e-10 rad, ~1e-9 of the loads): 1e-8.
    // Swirl: for the ideal rotor, wake rotation costs the difference between Betz's 16/27 and
    // Glauert's optimum with wake rotation at the same λ (`glauert_cp`: 0.5795 at λ = 7.0);
    // without it the model gains power, by at most that much.
    let swirl = 16.0 / 27.0 / glauert_cp(tsr) - 1.0;
    // Tilt τ = 5° and precone β = 2.5°: the velocity normal to a coned blade in a tilted rotor
    // is V cos τ cos β, its in-plane speed Ω r cos β; precone scales the whole triangle (φ kept,
    // loads ∝ cos²β, torque arm ∝ cos β), tilt the axial side only, moving λ by 0.4 % on the flat
    // top of Cp(λ) (< 0.05 % in Cp), so P ∝ cos³τ cos³β (+1.44 %); the azimuthal in-plane
    // component V sin τ adds only second order, (V sin τ/Ωr)² ≲ 3e-4: within 0.3 %.
    let cone = 1.0 / (rotor.shaft_tilt.cos() * rotor.precone.cos()).powi(3) - 1.0;
    type Variant = (&'static str, fn(&mut Rotor), f64, f64);
    let variants: [Variant; 4] = [
        (
            "no tip loss",
            |r| r.tip_loss = false,
            1.0 / (1.0 - 0.5 * prandtl) - 1.0,
            1.0 / (1.0 - 1.1 * prandtl) - 1.0,
        ),
        ("no hub loss", |r| r.hub_loss = false, -1e-8, 1e-8),
        ("no swirl", |r| r.tangential_induction = false, 0.0, swirl),
        (
            "no tilt, no precone",
            |r| (r.shaft_tilt, r.precone) = (0.0, 0.0),
            cone - 3e-3,
            cone + 3e-3,
        ),
    ];
    for (name, change, lo, hi) in variants {
        let mut variant = rotor.clone();
        change(&mut variant);
        let p = steady(&variant, RHO, 11.4, 12.1, 0.0).power;
        let gain = p / loads.power - 1.0;
        eprintln!(
            "  {name}: P = {:.3} MW ({:+.2e}; analytic bounds {:+.2e} … {:+.2e})",
            p / 1e6,
            gain,
            lo,
            hi
        );
        assert!(
            (lo..=hi).contains(&gain),
            "{name}: {gain:e} outside {lo:e} … {hi:e}"
        );
    }
}

/// Glauert's maximum power coefficient with wake rotation at tip-speed ratio λ (e.g. Manwell,
/// McGowan & Rogers, Wind Energy Explained, §3.7, eq. 3.86):
/// C_p = 24/λ² ∫_{1/4}^{a₂} [(1 − a)(1 − 2a)(1 − 4a)/(1 − 3a)]² da, with a₂ the tip's
/// induction, λ² = (1 − a₂)(4a₂ − 1)²/(1 − 3a₂). 0.5795 at λ = 7 (their table: 0.570 at 5,
/// 0.582 at 7.5); → 16/27 as λ → ∞.
fn glauert_cp(tsr: f64) -> f64 {
    let lambda2 = |a: f64| (1.0 - a) * (4.0 * a - 1.0).powi(2) / (1.0 - 3.0 * a);
    let (mut lo, mut hi) = (0.25, 1.0 / 3.0 - 1e-15);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if lambda2(mid) < tsr * tsr {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let f = |a: f64| ((1.0 - a) * (1.0 - 2.0 * a) * (1.0 - 4.0 * a) / (1.0 - 3.0 * a)).powi(2);
    let n = 2000;
    let h = (lo - 0.25) / n as f64;
    let simpson: f64 = (0..=n)
        .map(|k| {
            let w = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w * f(0.25 + k as f64 * h)
        })
        .sum();
    24.0 / (tsr * tsr) * simpson * h / 3.0
}

#[test]
fn glauert_cp_matches_the_published_table() {
    // Wind Energy Explained, Table 3.2 (3 decimals).
    for (tsr, cp) in [
        (0.5, 0.289),
        (1.0, 0.416),
        (2.0, 0.512),
        (5.0, 0.570),
        (7.5, 0.582),
        (10.0, 0.585),
    ] {
        assert!(
            (glauert_cp(tsr) - cp).abs() < 1.5e-3,
            "λ = {tsr}: {}",
            glauert_cp(tsr)
        );
    }
}

#[test]
fn agrees_with_rosco_ccblade_table() {
    // NREL/ROSCO Cp_Ct_Cq.NREL5MW.txt: CCBlade (Ning 2014, the same solver family) on the
    // OpenFAST NREL 5 MW AeroDyn 15 model at 11.4 m/s. Known differences: CCBlade integrates the
    // 19-node AeroDyn 15 blade with the trapezoidal rule and zero load at hub and tip (on our 17
    // nodes that alone lowers the torque by 1.4 %, measured), averages 8 azimuth sectors in
    // shear, and includes drag in the induction (usecd = True; only ≈ 0.1 % in Cp here,
    // measured). Torque weights the outboard, tip-loss-dominated span more than thrust does, so
    // the integration shows in Cp (ours 1.5–4.5 % higher) more than in Ct (within 2 %).
    // Tolerances: 5 % relative in Cp, 2.5 % in Ct, over the attached-flow part of the map.
    let rotor = nrel5mw();
    let table = rosco_table();
    let wind = 11.4;
    let points = [
        (6.0, 0.0),
        (7.5, 0.0),
        (9.0, 0.0),
        (8.0, 2.0),
        (7.0, 4.0),
        (10.0, 1.0),
        (5.0, 6.0),
    ];
    for (tsr, pitch) in points {
        let i = table
            .tsr
            .iter()
            .position(|&t| (t - tsr).abs() < 1e-9)
            .unwrap();
        let j = table
            .pitch
            .iter()
            .position(|&p| (p - pitch).abs() < 1e-9)
            .unwrap();
        let loads = steady(&rotor, RHO, wind, rpm_for_tsr(&rotor, tsr, wind), pitch);
        let (cp_ref, ct_ref) = (table.cp[i][j], table.ct[i][j]);
        eprintln!(
            "TSR {tsr:4.1} pitch {pitch:3.0}: Cp {:.4} (ROSCO {cp_ref:.4}), Ct {:.4} (ROSCO {ct_ref:.4})",
            loads.cp, loads.ct
        );
        assert!(
            (loads.cp - cp_ref).abs() < 0.05 * cp_ref,
            "Cp at TSR {tsr} pitch {pitch}"
        );
        assert!(
            (loads.ct - ct_ref).abs() < 0.025 * ct_ref,
            "Ct at TSR {tsr} pitch {pitch}"
        );
    }
}

/// CCBlade (WISDEM 4.2.9) on the same blade, polars and loss models: (TSR, pitch °, Cp and Ct
/// without drag in the induction, Cp and Ct with it), at 11.4 m/s, no tilt, no shear.
/// Produced by tests/data/ccblade_drag_in_induction.py (its docstring has the set-up).
const CCBLADE: [(f64, f64, [f64; 4]); 5] = [
    (
        6.0,
        0.0,
        [0.449767659, 0.663550644, 0.448865148, 0.661231670],
    ),
    (
        7.0,
        0.0,
        [0.486269923, 0.754765741, 0.485793365, 0.753207971],
    ),
    (
        7.55,
        0.0,
        [0.491567433, 0.792891197, 0.491268064, 0.791535794],
    ),
    (
        9.0,
        0.0,
        [0.476054590, 0.871426373, 0.476089118, 0.870231830],
    ),
    (
        8.0,
        4.0,
        [0.411098589, 0.561284416, 0.411018173, 0.560434021],
    ),
];

#[test]
fn drag_in_the_induction_matches_ccblade() {
    // Both codes solve Ning's residual with the same cₙ, cₜ, Prandtl factors and Buhl
    // correction (CCBlade's `usecd` sets both of fowt's drag switches), on the same tables
    // and element sums (the script sums CCBlade's element loads as fowt does); tilt is set to
    // 0 so that one azimuth is exact. What is left is the root tolerance (fowt 1e-10 rad,
    // brentq 2e-12) and the nine printed digits: 1e-7 relative holds both with margin, while
    // the drag terms move Cp by 1e-4..2e-3 and Ct by 1e-3..4e-3 (relative), so the bound
    // resolves each option's effect: the effect itself is held to 1e-4 of its own size
    // (again the nine digits: 1e-9 / ≥ 1e-5 absolute).
    let mut rotor = nrel5mw();
    rotor.shaft_tilt = 0.0;
    let wind = 11.4;
    let mut level = Worst::new("Cp, Ct vs CCBlade, relative (TSR, drag)");
    let mut effect = Worst::new("drag's change of Cp, Ct vs CCBlade's, of its size (TSR)");
    for (tsr, pitch, reference) in CCBLADE {
        let mut ours = [0.0; 4];
        for (drag, pair) in [false, true].into_iter().zip(ours.chunks_mut(2)) {
            rotor.drag_in_axial_induction = drag;
            rotor.drag_in_tangential_induction = drag;
            let loads = steady(&rotor, RHO, wind, rpm_for_tsr(&rotor, tsr, wind), pitch);
            pair.copy_from_slice(&[loads.cp, loads.ct]);
        }
        eprintln!(
            "TSR {tsr:4.2} pitch {pitch}: Cp {:.9} / {:.9} with drag (CCBlade {:.9} / {:.9}), \
             Ct {:.9} / {:.9} (CCBlade {:.9} / {:.9})",
            ours[0],
            ours[2],
            reference[0],
            reference[2],
            ours[1],
            ours[3],
            reference[1],
            reference[3]
        );
        for (q, (got, want)) in zip("Cp, Ct", &ours, &reference).enumerate() {
            level.compare(*got, *want, want.abs(), (tsr, q));
        }
        for q in 0..2 {
            let want = reference[q + 2] - reference[q];
            effect.compare(ours[q + 2] - ours[q], want, want.abs(), tsr);
        }
    }
    eprintln!("{level}; {effect}");
    level.assert_within(1e-7);
    effect.assert_within(1e-4);
}

#[test]
fn residuals_converge_over_a_wide_sweep() {
    // Ning 2014 §3 guarantees a bracketed root for every V_x, V_y > 0 (and, reflected, every
    // sign); the fixed Brent budget must then reach it: |R| < 1e-6 on the O(1) residual, or,
    // where R is steep (φ → 0 with a → 1: blades at 1 rpm in reversed tangential flow,
    // |dR/dφ| ~ 1/φ² up to 1e10), φ pinned to the 1e-10 rad bracket. Steep-case elements carry
    // almost no load (W ≲ 1 m/s), which is also checked.
    let rotor = nrel5mw();
    let mut out = RotorLoads::new(&rotor);
    let motion = Motion::at_rest(Pose::identity());
    let mut worst = Worst::new("converged |R| (wind, pitch, rpm, azimuth, element)");
    let (mut steep, mut brake, mut reversed, mut evaluated) = (0, 0, 0, 0);
    for wind in [3.0, 5.0, 8.0, 11.4, 15.0, 20.0, 25.0] {
        for pitch_deg in [0.0f64, 5.0, 10.0, 15.0, 20.0, 25.0] {
            for rpm in [0.0, 1.0, 3.0, 6.9, 9.0, 12.1, 13.0] {
                for azimuth in [0.0, 0.3, 1.0] {
                    let state = RotorState {
                        azimuth,
                        speed: rpm * PI / 30.0,
                        pitch: pitch_deg.to_radians(),
                    };
                    let inflow = Inflow {
                        hub_speed: wind,
                        shear_exponent: 0.14,
                        hub_height: 90.0,
                    };
                    rotor_loads(&rotor, RHO, &inflow, &motion, &state, &mut out);
                    assert!(out.thrust.is_finite() && out.torque.is_finite() && out.cp.is_finite());
                    for (k, e) in out.elements.iter().enumerate() {
                        let fields = [
                            e.phi,
                            e.alpha,
                            e.a,
                            e.a_prime,
                            e.normal_force,
                            e.tangential_force,
                            e.relative_speed,
                            e.residual,
                        ];
                        assert!(
                            fields.iter().all(|v| v.is_finite()),
                            "{wind} {pitch_deg} {rpm}: {e:?}"
                        );
                        assert!(
                            e.phi_bracket <= bem::PHI_TOLERANCE,
                            "{wind} {pitch_deg} {rpm}: {e:?}"
                        );
                        if e.residual.abs() < 1e-6 {
                            let at = (wind, pitch_deg, rpm, azimuth, k);
                            worst.add(e.residual.abs(), at);
                        } else {
                            assert!(e.relative_speed < 1.0, "{wind} {pitch_deg} {rpm}: {e:?}");
                            steep += 1;
                        }
                        brake += usize::from(e.phi < 0.0);
                        reversed += usize::from(e.phi > PI / 2.0);
                        evaluated += 1;
                    }
                }
            }
        }
    }
    eprintln!(
        "sweep: {evaluated} elements, {worst} (+{steep} steep, bracket-converged), \
         propeller-brake {brake}, φ > 90° {reversed}"
    );
    worst.assert_within(1e-6);
    assert!(steep < evaluated / 100);
    // The sweep must reach the propeller-brake region (3 m/s at 13 rpm: TSR 29) and the
    // reversed-tangential-flow region (parked rotor, tilt gives V_y < 0 on one side).
    assert!(brake > 0 && reversed > 0);
}

#[test]
fn surge_velocity_acts_as_a_wind_reduction() {
    // Galilean invariance of the relative velocity (model paper eq. 6–7): a platform moving
    // downwind at v in wind V loads the rotor exactly as wind V − v on a platform at rest.
    let rotor = nrel5mw();
    let state = RotorState {
        azimuth: 0.4,
        speed: 12.1 * PI / 30.0,
        pitch: 0.0,
    };
    let (wind, v) = (11.4, 1.5);
    let moving = Motion {
        velocity: Vec3::new(v, 0.0, 0.0),
        ..Motion::at_rest(Pose::identity())
    };
    let mut a = RotorLoads::new(&rotor);
    let mut b = RotorLoads::new(&rotor);
    rotor_loads(
        &rotor,
        RHO,
        &Inflow::uniform(wind, 90.0),
        &moving,
        &state,
        &mut a,
    );
    rotor_loads(
        &rotor,
        RHO,
        &Inflow::uniform(wind - v, 90.0),
        &Motion::at_rest(Pose::identity()),
        &state,
        &mut b,
    );
    let still = steady(&rotor, RHO, wind, 12.1, 0.0);
    eprintln!(
        "surge {v} m/s: T = {:.1} kN vs {:.1} kN at rest",
        a.thrust / 1e3,
        still.thrust / 1e3
    );
    assert!(a.thrust < 0.95 * still.thrust);
    // Round-off only: 1e-10 relative.
    assert!((a.thrust - b.thrust).abs() < 1e-10 * b.thrust);
    assert!((a.torque - b.torque).abs() < 1e-10 * b.torque.abs());
}

#[test]
fn pitch_rate_acts_as_a_wind_reduction_at_the_hub() {
    // A pitch rate ω_y moves the apex downwind at ω_y z_apex (rigid-body kinematics, model
    // paper eq. 6–7); the velocity varies linearly over the disc (±ω_y R), which averages out
    // to first order, leaving a second-order change ⟨(ω_y r cos ψ)²⟩/V² ≈ 0.3 % for
    // ω_y = 0.02 rad/s. Tolerance 1 %.
    let rotor = nrel5mw();
    let omega = 0.02;
    let state = RotorState {
        azimuth: 0.0,
        speed: 12.1 * PI / 30.0,
        pitch: 0.0,
    };
    let pitching = Motion {
        angular_velocity: Vec3::new(0.0, omega, 0.0),
        ..Motion::at_rest(Pose::identity())
    };
    let mut a = RotorLoads::new(&rotor);
    rotor_loads(
        &rotor,
        RHO,
        &Inflow::uniform(11.4, 90.0),
        &pitching,
        &state,
        &mut a,
    );
    let b = steady(&rotor, RHO, 11.4 - omega * rotor.apex.z, 12.1, 0.0);
    eprintln!(
        "pitch rate {omega} rad/s: T = {:.1} kN vs {:.1} kN",
        a.thrust / 1e3,
        b.thrust / 1e3
    );
    assert!((a.thrust - b.thrust).abs() < 0.01 * b.thrust);
}

#[test]
fn wrench_force_is_thrust_along_the_tilted_shaft() {
    // Uniform inflow, undisplaced platform: the net force is the thrust along x_s plus the
    // small in-plane H-force from the 5° skew of the inflow relative to the shaft; its share of
    // the x-force is ≈ H sin τ, below 0.5 % of T. The moment about x_s is the rotor torque (the
    // thrust line passes through the apex) plus the lever of the in-plane force. The
    // pitch moment is the thrust at apex height, sign: nose-down positive about +y.
    let rotor = nrel5mw();
    let tilt = rotor.shaft_tilt;
    let loads = steady(&rotor, RHO, 11.4, 12.1, 0.0);
    let w = loads.wrench;
    let xs = rotor.shaft_axis();
    eprintln!(
        "wrench F = {:.1?} kN, M = {:.1?} kN·m; T cos τ = {:.1} kN, Q = {:.1} kN·m",
        (w.force / 1e3).as_slice(),
        (w.moment / 1e3).as_slice(),
        loads.thrust * tilt.cos() / 1e3,
        loads.torque / 1e3
    );
    assert!((w.force.x - loads.thrust * tilt.cos()).abs() < 0.005 * loads.thrust);
    let in_plane = w.force - xs * w.force.dot(&xs);
    assert!(
        in_plane.norm() < 0.01 * loads.thrust,
        "in-plane force {in_plane:?}"
    );
    // Moment about the PRP = moment about the apex + apex × F; its x_s part about the apex is
    // the rotor torque. Exact up to round-off.
    let about_axis = loads.torque + rotor.apex.cross(&w.force).dot(&xs);
    assert!((w.moment.dot(&xs) - about_axis).abs() < 1e-9 * loads.torque);
    let thrust_moment = rotor.apex.cross(&(xs * loads.thrust)).y;
    assert!(thrust_moment > 0.0 && (w.moment.y - thrust_moment).abs() < 0.02 * thrust_moment);
}

#[test]
fn shear_loads_the_upper_half_more() {
    // Power-law shear U(z) = U_hub (z/z_hub)^α with α = 0.14 (IEC 61400-3) is monotonic in z,
    // so against uniform wind at the same hub speed every element above the hub sees more
    // wind, hence a larger normal force and relative speed, and every element below less.
    let rotor = nrel5mw();
    let motion = Motion::at_rest(Pose::identity());
    let state = RotorState {
        azimuth: 0.0,
        speed: 12.1 * PI / 30.0,
        pitch: 0.0,
    };
    let sheared = Inflow {
        hub_speed: 11.4,
        shear_exponent: 0.14,
        hub_height: rotor.apex.z,
    };
    let mut s = RotorLoads::new(&rotor);
    let mut u = RotorLoads::new(&rotor);
    rotor_loads(&rotor, RHO, &sheared, &motion, &state, &mut s);
    rotor_loads(
        &rotor,
        RHO,
        &Inflow::uniform(11.4, rotor.apex.z),
        &motion,
        &state,
        &mut u,
    );
    let n = rotor.elements.len();
    for (k, (es, eu)) in zip("sheared vs uniform elements", &s.elements, &u.elements).enumerate() {
        // Blade 1 points up at azimuth 0; blades 2 and 3 (120°, 240°) lie in the lower half.
        let upper = k < n;
        let more = |a: f64, b: f64| if upper { a > b } else { a < b };
        assert!(
            more(es.normal_force, eu.normal_force),
            "element {k}: {es:?} vs {eu:?}"
        );
        assert!(more(es.relative_speed, eu.relative_speed), "element {k}");
    }
    let tip = n - 1;
    eprintln!(
        "shear 0.14: tip normal force up {:.0} N/m (uniform {:.0}), down-left {:.0} N/m (uniform {:.0})",
        s.elements[tip].normal_force,
        u.elements[tip].normal_force,
        s.elements[n + tip].normal_force,
        u.elements[n + tip].normal_force
    );
}

#[test]
fn converged_element_satisfies_the_velocity_triangle() {
    // At the root of Ning's residual the inflow angle is the angle of the induced velocity
    // triangle, tan φ = V_x (1 − a) / (V_y (1 + a′)) (Ning 2014 §2), and the momentum and
    // blade-element thrusts agree, a/(1 − a) = k for a ≤ 0.4. Checked to 1e-8 (round-off of the
    // 1e-10 rad bracket).
    let rotor = nrel5mw();
    for (i, element) in rotor.elements.iter().enumerate().skip(4) {
        let (vx, vy) = (10.0, 1.2 * element.r);
        let e: ElementSolution = bem::solve_element(&rotor, element, 0.0, vx, vy, RHO);
        let phi = (vx * (1.0 - e.a)).atan2(vy * (1.0 + e.a_prime));
        assert!(
            (phi - e.phi).abs() < 1e-8,
            "element {i}: {} vs {}",
            phi,
            e.phi
        );
        assert!(e.a > 0.0 && e.a < 0.6, "element {i}: a = {}", e.a);
    }
}

#[test]
fn steady_loads_barely_depend_on_azimuth() {
    // With three blades the once-per-revolution tilt terms cancel in the totals (module docs of
    // bem); the 3P ripple is second order in the 5° tilt and 2.5° precone, ≲ 0.3 %, which
    // justifies `steady` evaluating azimuth 0 only.
    let rotor = nrel5mw();
    let reference = steady(&rotor, RHO, 11.4, 12.1, 0.0);
    let mut out = RotorLoads::new(&rotor);
    let motion = Motion::at_rest(Pose::identity());
    for i in 1..8 {
        let state = RotorState {
            azimuth: i as f64 * PI / 12.0,
            speed: 12.1 * PI / 30.0,
            pitch: 0.0,
        };
        rotor_loads(
            &rotor,
            RHO,
            &Inflow::uniform(11.4, 90.0),
            &motion,
            &state,
            &mut out,
        );
        assert!((out.power - reference.power).abs() < 0.003 * reference.power);
        assert!((out.thrust - reference.thrust).abs() < 0.003 * reference.thrust);
    }
}

#[test]
fn platform_pose_maps_the_rotor_into_the_wind() {
    // Exact identities of the body → inertial mapping (frame.rs, R = Rz Ry Rx): a platform
    // pitched by −τ levels the 5°-tilted shaft, so in uniform wind the rotor loads equal those
    // of an untilted rotor on an upright platform, and the inertial force too; a pure surge
    // offset changes nothing about the displaced PRP. Round-off only: 1e-9 relative.
    let rotor = nrel5mw();
    let level = Rotor {
        shaft_tilt: 0.0,
        ..rotor.clone()
    };
    let state = RotorState {
        azimuth: 0.2,
        speed: 11.0 * PI / 30.0,
        pitch: 0.02,
    };
    let inflow = Inflow::uniform(10.0, 90.0);
    let pitched = Motion::at_rest(Pose::from_dofs(&[
        0.0,
        0.0,
        0.0,
        0.0,
        -rotor.shaft_tilt,
        0.0,
    ]));
    let surged = Motion::at_rest(Pose::from_dofs(&[12.0, 0.0, 0.0, 0.0, 0.0, 0.0]));
    let upright = Motion::at_rest(Pose::identity());
    let run = |r: &Rotor, m: &Motion| {
        let mut out = RotorLoads::new(r);
        rotor_loads(r, RHO, &inflow, m, &state, &mut out);
        out
    };
    let (a, b) = (run(&rotor, &pitched), run(&level, &upright));
    let tol = 1e-9 * b.thrust;
    assert!((a.thrust - b.thrust).abs() < tol && (a.torque - b.torque).abs() < 1e-9 * b.torque);
    assert!((a.wrench.force - b.wrench.force).norm() < tol);
    let (c, d) = (run(&rotor, &surged), run(&rotor, &upright));
    assert!((c.wrench.force - d.wrench.force).norm() < tol);
    assert!((c.wrench.moment - d.wrench.moment).norm() < 1e-9 * d.wrench.moment.norm());
}

/// A rotor state, platform motion and inflow: everything `rotor_loads` reads.
#[derive(Clone, Copy)]
struct Case {
    wind: f64,
    state: RotorState,
    motion: Motion,
}

fn evaluate(rotor: &Rotor, case: &Case, out: &mut RotorLoads) {
    let inflow = Inflow {
        hub_speed: case.wind,
        shear_exponent: 0.14,
        hub_height: 90.0,
    };
    rotor_loads(rotor, RHO, &inflow, &case.motion, &case.state, out);
}

/// Asserts that the warm-started `warm` equals the cold start for `case`; returns how many
/// elements moved by more than the widest warm bracket, so had to fall back to Ning's
/// bracketing. Both solutions pin φ to a [`bem::PHI_TOLERANCE`] bracket around the same
/// root, so φ agrees to twice that; a φ error δ changes an element's loads by ~δ·|∂F/∂φ| ~
/// 1e-10 of their size, so thrust and torque agree to 1e-9 of the summed element magnitudes
/// (the totals themselves can cancel to near zero, e.g. a parked rotor's torque).
fn assert_warm_equals_cold(rotor: &Rotor, case: &Case, warm: &mut RotorLoads) -> usize {
    let before: Vec<f64> = warm.elements.iter().map(|e| e.phi).collect();
    evaluate(rotor, case, warm);
    let mut cold = RotorLoads::new(rotor);
    evaluate(rotor, case, &mut cold);
    let n = rotor.elements.len();
    let (mut thrust_scale, mut torque_scale) = (0.0, 0.0);
    for (k, (w, c)) in zip("warm vs cold elements", &warm.elements, &cold.elements).enumerate() {
        let el = &rotor.elements[k % n];
        thrust_scale += c.normal_force.abs() * el.dr;
        torque_scale += c.tangential_force.abs() * el.r * el.dr;
        assert!(
            (w.phi - c.phi).abs() <= 2.0 * bem::PHI_TOLERANCE,
            "element {k}: warm {w:?} cold {c:?}"
        );
    }
    assert!((warm.thrust - cold.thrust).abs() <= 1e-9 * thrust_scale);
    assert!((warm.torque - cold.torque).abs() <= 1e-9 * torque_scale);
    let jumped = |(w, p): (&bem::ElementSolution, &f64)| (w.phi - p).abs() > 0.26;
    zip("elements vs their previous φ", &warm.elements, &before)
        .filter(|&x| jumped(x))
        .count()
}

#[test]
fn warm_start_equals_cold_start_after_small_steps() {
    // The warm start changes the bracket, not the root: after perturbations of one time step
    // or more (wind ±0.1 m/s, pitch ±0.1°, platform velocity, azimuth) it must reproduce the
    // cold start, the reference answer of the tests above.
    let rotor = nrel5mw();
    let base = Case {
        wind: 11.4,
        state: RotorState {
            azimuth: 0.3,
            speed: 12.1 * PI / 30.0,
            pitch: 0.0,
        },
        motion: Motion {
            pose: Pose::from_dofs(&[12.0, 0.5, -0.3, 0.01, 0.07, 0.02]),
            velocity: Vec3::new(0.8, 0.05, 0.1),
            angular_velocity: Vec3::new(0.002, 0.02, 0.001),
        },
    };
    let steps: [fn(&mut Case); 7] = [
        |c| c.wind += 0.1,
        |c| c.wind -= 0.1,
        |c| c.state.pitch += 0.1_f64.to_radians(),
        |c| c.state.pitch -= 0.1_f64.to_radians(),
        |c| c.motion.velocity.x -= 0.5,
        |c| c.motion.angular_velocity.y += 0.03,
        |c| c.state.azimuth += c.state.speed * 0.05,
    ];
    // Rated, and 23.4 m/s at 12° pitch (region 3).
    for pitch_deg in [0.0, 12.0] {
        let start = Case {
            wind: base.wind + pitch_deg,
            state: RotorState {
                pitch: f64::to_radians(pitch_deg),
                ..base.state
            },
            ..base
        };
        for step in steps {
            let mut warm = RotorLoads::new(&rotor);
            evaluate(&rotor, &start, &mut warm);
            let mut case = start;
            step(&mut case);
            assert_eq!(assert_warm_equals_cold(&rotor, &case, &mut warm), 0);
        }
    }
}

#[test]
fn warm_start_equals_cold_start_along_a_random_walk() {
    // One `RotorLoads` carried along a random walk through the operating envelope (3–25 m/s,
    // 0–25° pitch, 0–13 rpm, platform velocities of a storm sea), with a jump to an
    // unrelated state every fifth step so that the fallback to Ning's bracketing is exercised
    // (counted: elements whose φ moved further than the widest warm bracket).
    let rotor = nrel5mw();
    let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
    let mut uniform = |lo: f64, hi: f64| {
        // xorshift64* (Marsaglia 2003; Vigna 2016)
        seed ^= seed >> 12;
        seed ^= seed << 25;
        seed ^= seed >> 27;
        let u = (seed.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    };
    let random_case = |u: &mut dyn FnMut(f64, f64) -> f64| Case {
        wind: u(3.0, 25.0),
        state: RotorState {
            azimuth: u(0.0, 2.0 * PI),
            speed: u(0.0, 13.0) * PI / 30.0,
            pitch: u(0.0, 25.0).to_radians(),
        },
        motion: Motion {
            pose: Pose::from_dofs(&[
                u(-20.0, 20.0),
                u(-5.0, 5.0),
                u(-1.0, 1.0),
                0.0,
                u(-0.15, 0.15),
                0.0,
            ]),
            velocity: Vec3::new(u(-2.0, 2.0), u(-0.5, 0.5), u(-0.5, 0.5)),
            angular_velocity: Vec3::new(u(-0.02, 0.02), u(-0.08, 0.08), u(-0.02, 0.02)),
        },
    };
    let mut case = random_case(&mut uniform);
    let mut warm = RotorLoads::new(&rotor);
    evaluate(&rotor, &case, &mut warm);
    let mut fallbacks = 0;
    for step in 1..200 {
        if step % 5 == 0 {
            case = random_case(&mut uniform);
        } else {
            case.wind = (case.wind + uniform(-0.5, 0.5)).clamp(3.0, 25.0);
            case.state.pitch = (case.state.pitch + uniform(-0.01, 0.01)).max(0.0);
            case.state.azimuth += case.state.speed * 0.05;
            case.motion.velocity.x += uniform(-0.3, 0.3);
            case.motion.angular_velocity.y += uniform(-0.01, 0.01);
        }
        fallbacks += assert_warm_equals_cold(&rotor, &case, &mut warm);
    }
    eprintln!("random walk: {fallbacks} element solves fell back to Ning's bracketing");
    assert!(fallbacks > 0);
}
