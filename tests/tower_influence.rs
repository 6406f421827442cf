//! Verification of the tower's influence on the blade elements' inflow in the BEM
//! (`[model.aero] tower_potential`, `tower_shadow`; src/model/bem.rs "Tower influence",
//! src/model/tower_influence.rs) on the NREL 5 MW rotor and OC3 tower of
//! scenarios/oc3_hywind.toml, through `rotor_loads`: the element's axial velocity deficit as
//! a blade passes the tower against the potential-flow and Powles formulas, bit-identity away
//! from the tower and for the shadow of an upwind rotor, and the rotor's 3P dip. Run with
//! `--nocapture` to see the measured numbers.
//!
//! References. Potential flow: the complex potential of uniform flow W past a cylinder of
//! radius R_t, F(ζ) = W (ζ + R_t²/ζ) (Batchelor 1967, "An Introduction to Fluid Dynamics",
//! §6.4), gives on the line through the tower axis along the wind (ȳ = 0, x̄ = x/R_t) the axial
//! velocity u = W (1 − 1/x̄²); it is AeroDyn 15's baseline tower potential flow (`TwrPotent = 1`:
//! OpenFAST docs, AeroDyn user's guide and theory manual, `docs/source/user/aerodyn/
//! introduction.rst`, "the analytical potential-flow solution for flow around a cylinder";
//! `u_TwrPotent = (−x̄² + ȳ²)/(x̄² + ȳ²)²` in `CalculateTowerInfluence`,
//! modules/aerodyn/src/AeroDyn.f90, OpenFAST/openfast @ 2895884d2be01862173c88d70f86b358d2f1a50a).
//! Powles shadow: the AeroDyn theory manual (`docs/source/user/aerodyn/theory.rst`, "Tower
//! shadow models", TwrShadow = 1), u_shadow/W = −C_d/√r̄ · cos²(π ȳ/(2√r̄)), r̄ = √(x̄² + ȳ²),
//! downwind of the tower only, limited to ≥ −0.5 in the same routine.

mod common;

use common::check::{Worst, largest, smallest, zip};
use std::f64::consts::PI;
use std::path::Path;

use fowt::model::bem::{Rotor, RotorLoads, RotorState, rotor_loads, solve_element};
use fowt::model::frame::{Motion, Pose, Vec3};
use fowt::model::tower_influence::TowerInfluenceModels;
use fowt::model::wind::Inflow;

const RHO: f64 = 1.225; // NREL/TP-500-38060, r-test AirDens
/// Rated wind and rotor speed (NREL/TP-500-38060 Table 1-1), fine pitch: the model paper's
/// forced case, where the discrepancy is.
const WIND: f64 = 11.4;
const RPM: f64 = 12.1;

const POTENTIAL: TowerInfluenceModels = TowerInfluenceModels {
    potential: true,
    shadow: false,
};
const SHADOW: TowerInfluenceModels = TowerInfluenceModels {
    potential: false,
    shadow: true,
};

fn scenario(overrides: &[&str]) -> fowt::scenario::Scenario {
    let overrides: Vec<String> = overrides.iter().map(|o| o.to_string()).collect();
    fowt::scenario::load(Path::new("scenarios/oc3_hywind.toml"), &overrides)
        .expect("OC3 scenario loads")
}

/// The OC3 rotor with the tower models `models` and no skewed-wake correction (on by
/// default), so that an element's solve depends on its own inflow only and can be compared
/// with the element solved alone.
fn rotor(models: TowerInfluenceModels) -> Rotor {
    let mut rotor = scenario(&[]).rotor;
    rotor.tower.models = models;
    rotor.skewed_wake = false;
    rotor
}

/// The OC3 rotor mirrored downwind of the tower (apex x → −x, precone and shaft tilt
/// reversed, so the blades cone and tilt away from the tower): the configuration in which
/// the Powles shadow acts.
fn downwind_rotor(models: TowerInfluenceModels) -> Rotor {
    let mut rotor = rotor(models);
    rotor.apex.x = -rotor.apex.x;
    rotor.precone = -rotor.precone;
    rotor.shaft_tilt = -rotor.shaft_tilt;
    rotor
}

/// The rotor's loads at rest in uniform wind [`WIND`] at [`RPM`], fine pitch, blade 1 at
/// `azimuth` (rad), a cold start.
fn loads(rotor: &Rotor, azimuth: f64, motion: &Motion) -> RotorLoads {
    let mut out = RotorLoads::new(rotor);
    let state = RotorState {
        azimuth,
        speed: RPM * PI / 30.0,
        pitch: 0.0,
    };
    rotor_loads(
        rotor,
        RHO,
        &Inflow::uniform(WIND, rotor.apex.z),
        motion,
        &state,
        &mut out,
    );
    out
}

fn at_rest() -> Motion {
    moving(0.0, 0.0)
}

/// The platform in its undisplaced pose moving downwind at `surge_velocity` (m/s) and
/// turning at `yaw_rate` (rad/s).
fn moving(surge_velocity: f64, yaw_rate: f64) -> Motion {
    Motion {
        pose: Pose::identity(),
        velocity: Vec3::new(surge_velocity, 0.0, 0.0),
        angular_velocity: Vec3::new(0.0, 0.0, yaw_rate),
    }
}

/// Blade 1 at azimuth 180°, the platform [`moving`], against the expected disturbance
/// `fraction(x̄)` = u/W − 1 of the wind W relative to the tower, with x̄ the element's
/// distance from the tower axis along the wind over the tower radius there (the radius from
/// the scenario's tower stations, `the_scenario_holds_the_oc3_tower`): the element's
/// position, normal and tangential inflow written out from the geometry.
///
/// At ψ = 180° blade 1 points down the rotor plane tilted by τ and coned by β: the element at
/// r lies at x_p = x_apex − r sin(τ + β), z = z_apex − r cos(τ + β), in the tower's plane
/// y = 0, its coned-plane normal has x component cos(τ + β) and its direction of rotation is
/// +y. The tower point at the element's height, (0, 0, z), moves at the surge velocity v
/// alone (the yaw rate turns it about itself), so the relative wind there is W = U − v along
/// x (ȳ = 0: the potential flow has no cross-stream part) and the disturbed wind U + W (u/W − 1);
/// the element moves at (v, ω_z x_p, 0) besides its rotation, so V_x = W (1 + fraction)
/// cos(τ + β) and V_y = Ω r cos β + ω_z x_p. Taking the element's own velocity for the
/// tower's would turn x̂ by ω_z x_p / W and add a cross-stream part. Each element of
/// `rotor_loads` must then be the element solved on its own ([`solve_element`]) at that
/// inflow: φ within [`PHI_AGREEMENT`], the loads within [`LOAD_AGREEMENT`] relative; and its
/// axial velocity recovered from the solution, V_x = W sin φ / (1 − a), must show the expected
/// deficit relative to the undisturbed V_x within [`DEFICIT_AGREEMENT`] of the deficit.
/// Returns the (r, z, x̄, u/W − 1) rows.
fn assert_deficits_at_the_tower(
    rotor: &Rotor,
    (surge_velocity, yaw_rate): (f64, f64),
    fraction: impl Fn(f64) -> f64,
    label: &str,
) -> Vec<[f64; 4]> {
    let motion = moving(surge_velocity, yaw_rate);
    let on = loads(rotor, PI, &motion);
    let off = loads(
        &Rotor {
            tower: Default::default(),
            ..rotor.clone()
        },
        PI,
        &motion,
    );
    let relative_wind = WIND - surge_velocity;
    let angle = rotor.shaft_tilt + rotor.precone;
    let omega = RPM * PI / 30.0;
    let n = rotor.elements.len();
    let mut phi = Worst::new(format!("{label}: φ vs the element solved alone, rad"));
    let mut load = Worst::new(format!(
        "{label}: N′, T′ vs the element solved alone, relative"
    ));
    let mut deficit = Worst::new(format!("{label}: recovered V_x deficit, of the formula's"));
    let mut rows = Vec::new();
    let pairs = zip("blade 1 elements", &on.elements[..n], &off.elements[..n]);
    for (i, (element, (sol, undisturbed))) in rotor.elements.iter().zip(pairs).enumerate() {
        let x = rotor.apex.x - element.r * angle.sin();
        let z = rotor.apex.z - element.r * angle.cos();
        let (diameter, _) = rotor.tower.section(z).expect("beside the tower");
        let xbar = x / (0.5 * diameter);
        let (vx, vy) = (
            relative_wind * (1.0 + fraction(xbar)) * angle.cos(),
            omega * element.r * rotor.precone.cos() + yaw_rate * x,
        );
        let alone = solve_element(rotor, element, 0.0, vx, vy, RHO);
        phi.compare(sol.phi, alone.phi, 1.0, i);
        let scale = alone.normal_force.abs() + alone.tangential_force.abs();
        load.compare(sol.normal_force, alone.normal_force, scale, i);
        load.compare(sol.tangential_force, alone.tangential_force, scale, i);
        let recovered =
            |s: &fowt::model::bem::ElementSolution| s.relative_speed * s.phi.sin() / (1.0 - s.a);
        let want = fraction(xbar);
        let got = recovered(sol) / recovered(undisturbed) - 1.0;
        deficit.compare(got, want, want.abs(), i);
        rows.push([element.r, z, xbar, want]);
    }
    println!("{phi}\n{load}\n{deficit}");
    println!("    r (m)   z (m)    x̄     u/W − 1");
    for [r, z, xbar, d] in &rows {
        println!("  {r:7.3} {z:7.2} {xbar:7.3} {:8.4} %", 100.0 * d);
    }
    phi.assert_within(PHI_AGREEMENT);
    load.assert_within(LOAD_AGREEMENT);
    deficit.assert_within(DEFICIT_AGREEMENT);
    rows
}

/// Both solves are Brent's on the same residual with the same polar look-up; they differ by
/// the rounding of V_x (a few ulp: the model rotates and adds vectors, the test multiplies a
/// cosine) and may end at different points of the final 1e-10 rad bracket (`PHI_TOLERANCE`),
/// so φ agrees to that bracket. A wrong disturbance moves φ by ≈ dφ/dV_x · ΔV_x: at a 5 %
/// deficit ≈ 0.02–0.1 rad, 10⁸ times this bound.
const PHI_AGREEMENT: f64 = 1e-9;
/// The loads follow φ through the polar (|dc/dα| ≤ 2π per rad over an attached section,
/// ~10 in stall) and W²: 1e-9 rad × 10 ≈ 1e-8, with margin.
const LOAD_AGREEMENT: f64 = 1e-7;
/// V_x = W sin φ / (1 − a) holds exactly at the root; at the converged φ (within 1e-10 rad of
/// it) the recovered value is off by ≈ cot φ · 1e-10 ≲ 1e-8 (φ ≥ 0.05 rad outboard) and the
/// deficit (≥ 4 %) relative to itself by ≲ 1e-6. A deficit from another formula (the
/// 1/x̄ of a line source, the cylinder's diameter for its radius) misses by tens of per cent.
const DEFICIT_AGREEMENT: f64 = 1e-6;

#[test]
fn potential_flow_deficit_as_a_blade_passes_the_tower() {
    let potential = |xbar: f64| -1.0 / (xbar * xbar);
    let rows =
        assert_deficits_at_the_tower(&rotor(POTENTIAL), (0.0, 0.0), potential, "potential flow");
    // Every element of the blade pointing down lies beside the tower (z from 87.2 m down to
    // 27.5 m, within the tower's 10–87.6 m) and upwind of it (x̄ < 0).
    assert_eq!(rows.len(), 17);
    assert!(largest("x̄", rows.iter().map(|r| r[2])) < -1.0);
    let deficits = || rows.iter().map(|r| r[3]);
    // A sanity range for the OC3 geometry: at the root x̄ ≈ −2.8 (13 %), at the tip ≈ −4.6 (5 %).
    assert!(smallest("deficit", deficits()) < -0.1 && largest("deficit", deficits()) > -0.06);
    // The platform surging downwind at 1.5 m/s and yawing at 0.03 rad/s (the order of the
    // OC3 spar's motions in the model paper's cases): the deficit is a fraction of the wind
    // relative to the tower, 9.9 m/s, not of the 11.4 m/s free stream, and the tower's
    // velocity, not the element's, sets its direction (taking the element's puts φ 2e-3 rad
    // off, tried).
    let moving = assert_deficits_at_the_tower(
        &rotor(POTENTIAL),
        (1.5, 0.03),
        potential,
        "potential flow, moving platform",
    );
    assert_eq!(moving.len(), 17);
}

#[test]
fn powles_shadow_deficit_behind_the_tower_of_a_downwind_rotor() {
    // The theory manual's formula on the centreline (ȳ = 0, r̄ = x̄): u/W = 1 − C_d/√x̄, the
    // deficit limited to 0.5; C_d = 1 (r-test TwrCd, the scenario's tower_drag_coefficient).
    let drag = scenario(&[]).rotor.tower.drag[0];
    assert_eq!(drag, 1.0);
    let rows = assert_deficits_at_the_tower(
        &downwind_rotor(SHADOW),
        (0.0, 0.0),
        |xbar| (-drag / xbar.sqrt()).max(-0.5),
        "Powles shadow (downwind rotor)",
    );
    assert!(smallest("x̄", rows.iter().map(|r| r[2])) > 1.0);
    // Near the root the limit holds (x̄ < 4), at the tip it does not: both branches checked.
    assert!(rows.iter().any(|r| r[3] == -0.5) && rows.iter().any(|r| r[3] > -0.5));
}

#[test]
fn far_from_the_tower_nothing_changes() {
    // Blade 1 up (azimuth 0°): every element above the tower's top, so bit-identical with
    // the models on; blades 2 and 3 (120°, 240°) reach down beside the tower and change.
    let both = TowerInfluenceModels {
        potential: true,
        shadow: true,
    };
    let n = rotor(both).elements.len();
    let on = loads(&rotor(both), 0.0, &at_rest());
    let off = loads(&rotor(Default::default()), 0.0, &at_rest());
    assert_eq!(on.elements[..n], off.elements[..n]);
    assert_ne!(on.elements[n..], off.elements[n..]);
    // With the models off the tower is not looked at: bit-identical at any azimuth.
    let geometry_only = rotor(Default::default());
    assert!(!geometry_only.tower.elevation.is_empty());
    let mut without_tower = geometry_only.clone();
    without_tower.tower = Default::default();
    for k in 0..12 {
        let psi = 2.0 * PI * k as f64 / 12.0;
        assert_eq!(
            loads(&geometry_only, psi, &at_rest()),
            loads(&without_tower, psi, &at_rest())
        );
    }
}

#[test]
fn powles_shadow_has_no_effect_on_the_upwind_rotor() {
    // The OC3 rotor is upwind: every element lies upwind of the tower (x̄ < 0), where the
    // Powles model has no deficit, at every azimuth and with the platform displaced and moving.
    let shadow = rotor(SHADOW);
    let none = rotor(Default::default());
    let deg = PI / 180.0;
    let motions = [
        at_rest(),
        Motion {
            pose: Pose::from_dofs(&[10.0, -3.0, 1.0, 3.0 * deg, 5.0 * deg, -4.0 * deg]),
            velocity: Vec3::new(1.5, -0.5, 0.3),
            angular_velocity: Vec3::new(0.02, -0.04, 0.01),
        },
    ];
    let mut compared = 0;
    for motion in &motions {
        for k in 0..36 {
            let psi = 2.0 * PI * k as f64 / 36.0;
            assert_eq!(
                loads(&shadow, psi, motion),
                loads(&none, psi, motion),
                "azimuth {k}0°"
            );
            compared += 1;
        }
    }
    assert_eq!(compared, 72);
    // The same shadow on the downwind rotor does change the loads (the comparison can fail).
    let downwind = |models| loads(&downwind_rotor(models), PI, &at_rest()).thrust;
    assert!(downwind(SHADOW) < downwind(Default::default()));
}

#[test]
fn rotor_thrust_and_torque_dip_three_times_a_revolution() {
    // Over one revolution in 1° steps, the change of thrust and torque by the potential flow.
    let (on, off) = (rotor(POTENTIAL), rotor(Default::default()));
    let steps = 360;
    let mut rows = Vec::with_capacity(steps);
    for k in 0..steps {
        let psi = 2.0 * PI * k as f64 / steps as f64;
        let (a, b) = (loads(&on, psi, &at_rest()), loads(&off, psi, &at_rest()));
        rows.push([a.thrust - b.thrust, a.torque - b.torque, b.thrust, b.torque]);
    }
    let mean = |q: usize| rows.iter().map(|r| r[q]).sum::<f64>() / steps as f64;
    let (thrust, torque) = (mean(2), mean(3));
    for (q, name, total) in [(0, "thrust", thrust), (1, "torque", torque)] {
        let change = |k: usize| rows[k % steps][q];
        let deepest = smallest(name, (0..steps).map(change));
        let at = (0..steps).find(|&k| change(k) == deepest).unwrap_or(steps);
        println!(
            "{name}: dip {:.3} % of the mean {:.4e} at azimuth {at}°, change at 0° {:.4} %, \
             mean change {:.4} %",
            100.0 * deepest / total,
            total,
            100.0 * change(0) / total,
            100.0 * mean(q) / total
        );
        // The dip is deepest with a blade pointing down past the tower: blade 1 at 180°,
        // blade 2 at ψ = 60°, blade 3 at 300°, and repeats every 120° (3P) to rounding.
        assert!([60, 180, 300].contains(&at), "{name} dip at {at}°");
        assert!(deepest < 0.0);
        let period = largest(
            "3P repeat",
            (0..steps).map(|k| (change(k) - change(k + 120)).abs()),
        );
        assert!(
            period <= 1e-9 * total.abs(),
            "{name}: 3P repeat off by {period}"
        );
        // Between passes the change is smaller than the dip by far: with a blade up the other
        // two lie ±60° off the tower's plane and see the (R_t/r)² decay of the potential
        // flow only.
        assert!(change(0).abs() < 0.2 * deepest.abs());
        // Bounds on the depth from the deficits of `potential_flow_deficit_...`: one blade of
        // three with its V_x lowered by 5–13 % loses less than 2 × 13 % of its third of the
        // thrust (loads ∝ V_x² at most, less with induction), and loses something.
        assert!(deepest.abs() < 2.0 * 0.13 * total.abs() / 3.0);
    }
}

#[test]
fn the_scenario_holds_the_oc3_tower() {
    // The r-test AeroDyn tower (TwrElev, TwrDiam; scenarios/data/nrel5mw/tower_oc3.csv):
    // 6.5 m at 10 m (the platform top), 3.87 m at 87.6 m (the yaw bearing), C_d = 1; the
    // deck's TwrPotent = 1, TwrShadow = 0 by default.
    let tower = scenario(&[]).rotor.tower;
    assert_eq!(tower.models, POTENTIAL);
    assert_eq!(tower.section(10.0), Some((6.5, 1.0)));
    assert_eq!(tower.section(87.6), Some((3.87, 1.0)));
    let (d, _) = tower.section(48.8).expect("mid-tower station");
    assert!((d - 5.18).abs() < 1e-12);
    // Linear between stations: halfway from 10 m (6.5 m) to 17.76 m (6.24 m).
    let (d, _) = tower.section(13.88).expect("first segment");
    assert!((d - 6.37).abs() < 1e-12);
    assert_eq!(tower.section(9.9), None);
    assert_eq!(tower.section(87.7), None);
    let on = scenario(&[
        "model.aero.tower_potential=true",
        "model.aero.tower_shadow=true",
        "model.aero.tower_drag_coefficient=0.6",
    ])
    .rotor
    .tower;
    assert!(on.models.potential && on.models.shadow);
    assert!(on.drag.iter().all(|&c| c == 0.6));
    let bad = fowt::scenario::load(
        Path::new("scenarios/oc3_hywind.toml"),
        &["model.aero.tower_drag_coefficient=-1".to_string()],
    )
    .expect_err("a negative drag coefficient is refused");
    assert!(
        bad.to_string()
            .contains("model.aero.tower_drag_coefficient"),
        "{bad}"
    );
}

#[test]
fn the_trim_averages_the_tower_dip_over_the_passage() {
    // The trimmed operating point with the tower's potential flow on (steady 11.4 m/s, shear
    // 0.14): its aerodynamic thrust and torque, means over `trim::TOWER_AZIMUTHS` azimuths of
    // a blade passage, against the mean over 120 azimuths (1° steps) of the same rotor at the
    // same pose, speed and pitch, which resolves the tower dip (≈ 20° wide at the tip).
    let s = scenario(&["model.aero.tower_potential=true"]);
    let op = fowt::model::trim::operating_point(&s).expect("trims");
    let motion = Motion::at_rest(Pose::from_dofs(&op.platform));
    let inflow = Inflow {
        hub_speed: s.wind.speed,
        shear_exponent: s.wind.shear_exponent,
        hub_height: s.rotor.apex.z,
    };
    let n = 120;
    let (mut thrust, mut torque) = (0.0, 0.0);
    for k in 0..n {
        let mut out = RotorLoads::new(&s.rotor);
        let state = RotorState {
            azimuth: 2.0 * PI / 3.0 * k as f64 / n as f64,
            speed: op.rotor_speed,
            pitch: op.pitch,
        };
        rotor_loads(
            &s.rotor,
            s.environment.air_density,
            &inflow,
            &motion,
            &state,
            &mut out,
        );
        thrust += out.thrust / n as f64;
        torque += out.torque / n as f64;
    }
    let mut worst = Worst::new("trim vs 1° azimuth mean, relative");
    worst.compare(op.thrust, thrust, thrust.abs(), "thrust");
    worst.compare(op.aero_torque, torque, torque.abs(), "torque");
    println!("{worst}");
    // 1e-3: four azimuths a passage (the trim's before) miss the dip's mean by 5.6e-3 in
    // torque; 24 leave 1.1e-5 against 120 (measured).
    worst.assert_within(1e-3);
}
