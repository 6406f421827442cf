//! Issue #13's energy check of the flexible structure (src/model/energy.rs): the land-based
//! NREL 5 MW (`scenarios/nrel5mw_onshore.toml`: platform held, every tower and blade DOF
//! on) with its structural damping zeroed, no aerodynamics (air density 0, no wind, the BEM
//! elements removed), the rotor locked at rest (no generator torque), released from the
//! static deflection under a tower-top force and a uniform flapwise load on each blade.
//!
//! The rotor is locked rather than free: with it free the edges turn it and the model's
//! equations leave out the spin's Coriolis terms (src/model/structure/blade.rs), so they
//! conserve no energy there (`energy::mechanical` refuses such a state).
//!
//! The model's equations conserve that energy exactly: what a run loses is RK4's
//! dissipation, `|R(iωh)|² = 1 − (ωh)⁶/72 + (ωh)⁸/576` a step in each natural mode of
//! `M z̈ + K z = f` (R the scheme's amplification, `1 + z + z²/2 + z³/6 + z⁴/24`; Hairer,
//! Nørsett & Wanner, "Solving Ordinary Differential Equations I", §IV.2), which the test
//! predicts mode by mode and finds in the run to rounding.

mod common;

use common::check::{self, Worst};
use fowt::model::coupled::{self, Inputs, STATE_LEN, State, System, Workspace};
use fowt::model::energy::{self, NotConserved, Structure, StructureVector};
use fowt::model::rk4;
use fowt::model::structure::blade::BLADE_MODES;
use fowt::model::structure::modes::generalised_eigen;
use fowt::model::structure::tower::TOWER_MODES;
use fowt::model::waves::Sea;
use fowt::model::wind::{Wind, WindSeries};
use fowt::scenario::{self, Scenario};
use nalgebra::DMatrix;
use std::path::Path;

fn load(file: &str, sets: &[&str]) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(file);
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    scenario::load(&path, &sets).expect("the scenario loads")
}

/// The onshore turbine's coupled model with every damping zeroed and no air, and the
/// generalised forces of its release load ([`release_load`]). Its BEM elements and its
/// hydrodynamic and mooring models are cleared: with no air and the platform held they load
/// nothing, and the BEM took 70 % of the run's time.
fn undamped(sets: &[&str]) -> (System, StructureVector) {
    let mut sys = System::new(&load("nrel5mw_onshore.toml", sets));
    sys.environment.air_density = 0.0;
    if let Some(tower) = sys.tower.as_mut() {
        tower.damping.fill(0.0);
    }
    if let Some(blades) = sys.blades.as_mut() {
        blades.damping.fill(0.0);
    }
    sys.torsion.as_mut().expect("drivetrain DOF on").damping = 0.0;
    let release = release_load(&sys);
    sys.rotor.elements.clear();
    sys.mooring.lines.clear();
    sys.morison.strips.clear();
    (sys, release)
}

/// The tower-top load (N, body axes: fore-aft and side-to-side, about the rated rotor's
/// thrust) and the uniform load on each blade out of its chord plane (N/m: a flapwise
/// root moment of ½ w L² ≈ 9.5 MN·m, the rated one's order) the structure starts deflected by.
const TOP_FORCE: [f64; 2] = [5e5, 2e5];
const BLADE_LOAD: f64 = 5e3;

/// The generalised forces of [`TOP_FORCE`] and [`BLADE_LOAD`] (the load times each mode's
/// displacement at its point, summed over the BEM elements' lengths for the blades).
fn release_load(sys: &System) -> StructureVector {
    let top = nalgebra::Vector3::new(TOP_FORCE[0], TOP_FORCE[1], 0.0);
    let mut f = StructureVector::zeros();
    if let Some(tower) = &sys.tower {
        for a in 0..TOWER_MODES {
            f[a] = top.dot(&tower.top_translation[a]);
        }
    }
    let Some(blades) = &sys.blades else {
        return f;
    };
    for k in 0..blades.num_blades {
        for (shapes, element) in blades.elements.iter().zip(&sys.rotor.elements) {
            for (m, [phi, _]) in shapes.iter().enumerate() {
                f[TOWER_MODES + BLADE_MODES * k + m] += BLADE_LOAD * phi * element.dr;
            }
        }
    }
    f
}

/// The state released at rest from the static deflection under its weight and the release
/// load `release`, with the structure `form` of the rotor locked at azimuth 0.
fn released(sys: &System, release: &StructureVector) -> (State, Structure) {
    let mut x = [0.0; STATE_LEN];
    let form = Structure::new(sys, &x, 0.0);
    let mut loaded = form.clone();
    loaded.load += release;
    let z = loaded.equilibrium().expect("K is regular");
    x[coupled::TOWER..coupled::TOWER + TOWER_MODES].copy_from_slice(&z.as_slice()[..TOWER_MODES]);
    x[coupled::BLADE..coupled::BLADE + energy::STRUCTURE_DOFS - TOWER_MODES]
        .copy_from_slice(&z.as_slice()[TOWER_MODES..]);
    (x, form)
}

/// Each natural mode of `form` released at rest from `z`: its squared circular frequency λ
/// (rad²/s²) and its vibration energy `½ λ η²` (J, above the static equilibrium), η the
/// M-orthonormal modal coordinate.
fn modal_energies(form: &Structure, z: &StructureVector) -> Vec<(f64, f64)> {
    let d = |m: &energy::StructureMatrix| DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)]);
    let (values, vectors) =
        generalised_eigen(&d(&form.stiffness), &d(&form.mass)).expect("M positive definite");
    let offset = z - form.equilibrium().expect("K is regular");
    let offset = DMatrix::from_column_slice(offset.len(), 1, offset.as_slice());
    let eta = vectors.transpose() * d(&form.mass) * offset;
    values
        .iter()
        .zip(eta.iter())
        .map(|(&lambda, eta)| (lambda, 0.5 * lambda * eta * eta))
        .collect()
}

/// The vibration energy (J) `modes` ([`modal_energies`]) keep after `steps` RK4 steps of
/// `h`: `Σ ½ λ η² |R(i√λ h)|^{2 steps}`.
fn predicted_vibration(modes: &[(f64, f64)], h: f64, steps: usize) -> f64 {
    modes
        .iter()
        .map(|&(lambda, energy)| {
            let w = lambda.sqrt() * h;
            let factor = 1.0 - w.powi(6) / 72.0 + w.powi(8) / 576.0;
            energy * factor.powi(steps as i32)
        })
        .sum()
}

/// Still water, no wind, no generator torque, zero pitch, the rotor locked.
fn parked<'a>(sea: &'a Sea, wind: &'a Wind) -> Inputs<'a> {
    Inputs {
        sea,
        wind,
        generator_torque: 0.0,
        pitch: 0.0,
        rotor_locked: true,
    }
}

/// The energy after every step of a run of `duration` s at step `h` from `x`.
fn energies(sys: &System, x: &State, h: f64, duration: f64) -> Vec<f64> {
    let sea = Sea::still(sys.environment.water_depth, sys.environment.gravity);
    let wind = Wind::Hub(WindSeries::steady(0.0));
    let inputs = parked(&sea, &wind);
    let mut ws = Workspace::new(sys);
    let mut x = *x;
    let steps = (duration / h).round() as usize;
    let energy = |x: &State| energy::mechanical(sys, x, 0.0).expect("conserved").total();
    let mut out = vec![energy(&x)];
    for i in 0..steps {
        x = rk4::step(&x, i as f64 * h, h, |t, x| {
            coupled::derivative(sys, &inputs, t, x, &mut ws)
        })
        .expect("evaluates");
        out.push(energy(&x));
    }
    check::all_finite("energy", h, &out);
    out
}

/// A run's energy against the prediction: the largest `|E(t) − E(0)| / E(0)` and the
/// largest `|E(t) − E_RK4(t)|` over the vibration energy (E_RK4 the static equilibrium's
/// energy plus [`predicted_vibration`]), after every step of `duration` s at step `h` from
/// the release of [`released`].
struct Balance {
    drift: f64,
    residual: Worst,
    /// The vibration energy at the release over E(0).
    vibration: f64,
}

fn balance((sys, release): (&System, &StructureVector), h: f64, duration: f64) -> Balance {
    let (x, form) = released(sys, release);
    let (z, _) = energy::coordinates(&x);
    let resting = form
        .energy(
            &form.equilibrium().expect("K is regular"),
            &StructureVector::zeros(),
        )
        .total();
    let modes = modal_energies(&form, &z);
    let e = energies(sys, &x, h, duration);
    let vibration = e[0] - resting;
    let mut residual = Worst::new(format!("energy against RK4's dissipation, dt {h} s"));
    let mut drift = Worst::new(format!("|E − E(0)| / E(0), dt {h} s"));
    for (n, got) in e.iter().enumerate() {
        let want = resting + predicted_vibration(&modes, h, n);
        residual.compare(*got, want, vibration, n);
        drift.compare(*got, e[0], e[0].abs(), n);
    }
    Balance {
        drift: drift.error(),
        residual,
        vibration: vibration / e[0],
    }
}

/// Rounding over 48 000 steps of the 13 structural coordinates: measured 2.2e-13 (dt
/// 0.05 s) and 3.0e-12 (0.0125 s) of the vibration energy; a term the energy leaves out that
/// changed it by the 1e-4 would stand five orders above the bound, and the flipped
/// coupling of [`a_non_conservative_coupling_breaks_the_balance`] stands at 6e-3.
const RESIDUAL: f64 = 1e-9;

#[test]
fn the_energy_drifts_by_rk4s_dissipation_alone() {
    let (sys, release) = undamped(&[]);
    let (x, _) = released(&sys, &release);
    let e0 = energy::mechanical(&sys, &x, 0.0).expect("conserved");
    println!(
        "E(0) = {:.6e} J: strain {:.6e}, weight {:.6e}, kinetic {:.1e}",
        e0.total(),
        e0.strain,
        e0.weight,
        e0.kinetic
    );
    // The default dt (0.05 s) halved twice, to the onshore scenario's (0.0125 s, the OC3
    // deck's DT); one thread each.
    let steps = [0.05, 0.025, 0.0125];
    let system = (&sys, &release);
    let runs: Vec<Balance> = std::thread::scope(|scope| {
        let handles: Vec<_> = steps
            .iter()
            .map(|&h| scope.spawn(move || balance(system, h, 600.0)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("the run completes"))
            .collect()
    });
    for (h, b) in check::zip("runs", &steps, &runs) {
        println!(
            "dt {h} s: drift {:.3e} of E(0) (vibration energy {:.4} E(0)); {}",
            b.drift, b.vibration, b.residual
        );
        b.residual.assert_within(RESIDUAL);
    }
    // Each run's drift is RK4's, mode by mode, to rounding (above). The drifts: 1.69e-2 at
    // the default 0.05 s, 1.12e-3 at 0.025 s, 4.61e-5 at 0.0125 s. Halving dt divides them
    // by 15 and 24, short of the 2⁵ = 32 of RK4's N (ωh)⁶ ∝ h⁵ because at 0.05 s the second
    // flap and tower modes (ωh 0.63, 0.92) lose all their energy, not a fraction; the
    // prediction's next halving, to 0.00625 s, divides by 31. At 0.05 s flap 1 collective
    // (77 % of the energy, 0.688 Hz, ωh = 0.216) alone loses (ωh)⁶/72 = 1.4e-6 a step, 1.7 %
    // in 12 000 steps: the 1e-4 is met at 0.0125 s, not at the default dt, and
    // issue #13's item stays open for it. How fine a dt meets it depends on the release's
    // share in the 2–3 Hz modes: released instead under 25 m/s² on the blades' mass (more
    // flap 2) the drift at 0.0125 s was 6.6e-4 (a trial, not run here).
    let drifts: Vec<f64> = runs.iter().map(|b| b.drift).collect();
    assert!(drifts[2] < 1e-4, "drift {} at dt 0.0125 s", drifts[2]);
    for pair in drifts.windows(2) {
        // More than 10 (15 and 24 measured, short of 2⁵ at the coarse steps, above): a
        // modelling error's drift would not shrink with dt.
        assert!(pair[0] > 10.0 * pair[1], "halving dt: {drifts:?}");
    }
}

#[test]
fn a_non_conservative_coupling_breaks_the_balance() {
    // The tower's FA2 row with its FA1 coupling's sign flipped (K₂₁ = −K₁₂): a circulatory
    // force, which no potential has: the balance that holds to 1e-12 otherwise fails by
    // 6.2e-3 of the vibration energy within 60 s (bound: three orders above RESIDUAL).
    let (mut sys, release) = undamped(&[]);
    let tower = sys.tower.as_mut().expect("tower");
    tower.stiffness[(1, 0)] = -tower.stiffness[(0, 1)];
    let b = balance((&sys, &release), 0.05, 60.0);
    println!("flipped coupling: {}", b.residual);
    assert!(b.residual.error() > 1e3 * RESIDUAL, "{}", b.residual);
}

#[test]
fn the_balance_holds_with_the_tower_or_the_blades_alone() {
    // The energy's other two assemblies: the tower's mass matrix alone (blade DOFs off) and
    // the blades' on a rigid tower; 60 s at the default dt. Measured residuals 3.5e-14 and
    // 5.0e-14.
    let blades_off = [
        "model.dofs.flap1=false",
        "model.dofs.flap2=false",
        "model.dofs.edge1=false",
    ];
    let tower_off = [
        "model.dofs.tower_fa1=false",
        "model.dofs.tower_fa2=false",
        "model.dofs.tower_ss1=false",
        "model.dofs.tower_ss2=false",
    ];
    for (sets, tower, blades) in [
        (&blades_off[..], true, false),
        (&tower_off[..], false, true),
    ] {
        let (sys, release) = undamped(sets);
        assert_eq!(sys.tower.is_some(), tower, "{sets:?}");
        assert_eq!(sys.blades.is_some(), blades, "{sets:?}");
        let b = balance((&sys, &release), 0.05, 60.0);
        println!("{sets:?}: {}, drift {:.3e}", b.residual, b.drift);
        // The energy is the release's, not a zero that balances trivially.
        assert!(
            b.vibration > 0.5,
            "{sets:?}: vibration {} E(0)",
            b.vibration
        );
        b.residual.assert_within(RESIDUAL);
    }
}

#[test]
fn the_energy_is_refused_where_the_model_conserves_none() {
    let floating = System::new(&load("oc3_hywind.toml", &[]));
    let x = [0.0; STATE_LEN];
    assert_eq!(
        energy::mechanical(&floating, &x, 0.0),
        Err(NotConserved::PlatformFree)
    );
    let (sys, _) = undamped(&[]);
    let mut x = [0.0; STATE_LEN];
    x[coupled::ROTOR_SPEED] = 0.5;
    let err = energy::mechanical(&sys, &x, 0.0).expect_err("a turning rotor");
    assert!(err.to_string().contains("Coriolis"), "{err}");
}
