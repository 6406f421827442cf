//! The six rigid-body modes of the floating system: damped periods and damping from free
//! decays (the model paper's table 2), beside the undamped frequencies of the linearised
//! system.
//!
//! Linearisation about the undisplaced position: mass `M` = rigid-body mass matrix about the
//! PRP plus the Morison and keel added mass at rest; stiffness `K = −∂F/∂q` of the static
//! restoring load (buoyancy, weight, mooring, additional stiffness) by central differences
//! (steps 0.01 m and 1e-4 rad), symmetrised. The generalised eigenproblem `K v = ω² M v` is
//! solved as the symmetric `L⁻¹ K L⁻ᵀ` with `M = L Lᵀ` (Cholesky). Each mode is named after
//! the DOF that holds most of its kinetic energy `vᵢ (M v)ᵢ`.
//!
//! With a flexible tower, blades or drivetrain, [`system_modes`] linearises the whole
//! coupled model instead: the Jacobian of the accelerations of [`coupled::derivative`] with
//! respect to the platform's (unless held), the tower's, the blades' and the drivetrain's
//! coordinates (blade 1 up, azimuth 0), by central differences about rest (rotor parked or,
//! with the torsion DOF, generator locked; no wind, still water), gives `A = −M⁻¹K`; the
//! undamped frequencies are `√λ/2π` of the eigenvalues λ of −A, each mode (by inverse
//! iteration) named after the coordinate with the largest `vᵢ (M v)ᵢ`, and the blade modes
//! as collective or asymmetric ([`mode_name`]). On the land-based turbine (platform held,
//! `[model] tower = "tower_onshore"`, `scenarios/nrel5mw_onshore.toml`) these are
//! TP-500-38060 Table 9-1's full-system modes (tests/onshore_modes.rs).

use super::decay::{DOFS, free_decay};
use crate::model::coupled::{self, Inputs, STATE_LEN, System, Workspace};
use crate::model::frame::{Motion, Pose, Wrench};
use crate::model::structure::blade::BLADE_MODES;
use crate::model::structure::tower::TOWER_MODES;
use crate::model::waves::Sea;
use crate::model::wind::{Wind, WindSeries};
use crate::model::{catenary, hydrostatics, morison};
use crate::scenario::Scenario;
use crate::stats::decay::Decay;
use nalgebra::{DMatrix, DVector, Matrix6, SymmetricEigen};

/// One mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// The DOF it is named after.
    pub dof: &'static str,
    /// Undamped natural frequency of the linearised system, Hz.
    pub linear_frequency_hz: f64,
    /// From the free decay of that DOF, when it oscillated.
    pub decay: Option<Decay>,
}

/// Decays last this many linearised periods (enough extremes for the log decrement).
const DECAY_PERIODS: f64 = 5.0;

/// Linearised mass and stiffness matrices about the undisplaced position (module docs).
pub fn linearised(s: &Scenario) -> Result<(Matrix6<f64>, Matrix6<f64>), catenary::CatenaryError> {
    let sys = System::new(s);
    let mut ws = Workspace::new(&sys);
    let still = Sea::still(s.environment.water_depth, s.environment.gravity);
    let rest = Motion::at_rest(Pose::identity());
    let added =
        morison::morison_loads(&sys.morison, &sys.environment, &still, &rest, 0.0).added_mass;
    let mass = sys.structure.mass_matrix(&Pose::identity().rotation) + added;
    let mut load = |q: &[f64; 6]| -> Result<Wrench, catenary::CatenaryError> {
        let pose = Pose::from_dofs(q);
        catenary::mooring_loads(&sys.mooring, &pose, &mut ws.warm, &mut ws.mooring)?;
        Ok(ws.mooring.wrench
            + hydrostatics::buoyancy(&sys.spar, &sys.environment, &pose, 0.0).wrench
            + sys
                .structure
                .weight(&pose.rotation, sys.environment.gravity)
            + morison::additional_loads(&sys.additional_loads, q, &[0.0; 6]))
    };
    let mut k = Matrix6::zeros();
    for j in 0..6 {
        let h = if j < 3 { 0.01 } else { 1e-4 };
        let mut plus = [0.0; 6];
        plus[j] = h;
        let mut minus = [0.0; 6];
        minus[j] = -h;
        let (fp, fm) = (load(&plus)?.to_array(), load(&minus)?.to_array());
        for i in 0..6 {
            k[(i, j)] = -(fp[i] - fm[i]) / (2.0 * h);
        }
    }
    Ok((mass, 0.5 * (k + k.transpose())))
}

/// Undamped natural frequencies (Hz) with the DOF each mode is named after, lowest first.
pub fn linear_modes(mass: &Matrix6<f64>, stiffness: &Matrix6<f64>) -> Option<Vec<(usize, f64)>> {
    let l = mass.cholesky()?.l();
    let l_inv = l.try_inverse()?;
    let a = l_inv * stiffness * l_inv.transpose();
    let eig = SymmetricEigen::new(0.5 * (a + a.transpose()));
    let mut modes: Vec<(usize, f64)> = (0..6)
        .map(|i| {
            let v = l_inv.transpose() * eig.eigenvectors.column(i);
            let mv = mass * v;
            let dof = (0..6).max_by(|&a, &b| (v[a] * mv[a]).abs().total_cmp(&(v[b] * mv[b]).abs()));
            (
                dof.unwrap_or(0),
                eig.eigenvalues[i].max(0.0).sqrt() / std::f64::consts::TAU,
            )
        })
        .collect();
    modes.sort_by(|a, b| a.1.total_cmp(&b.1));
    Some(modes)
}

/// All six modes: linearised frequencies and free decays released from `amplitudes`
/// (m, m, m, rad, rad, rad), each decay lasting [`DECAY_PERIODS`] linearised periods.
pub fn modes(s: &Scenario, amplitudes: &[f64; 6]) -> Result<Vec<Mode>, String> {
    let (m, k) = linearised(s).map_err(|e| format!("linearising the mooring: {e}"))?;
    let linear = linear_modes(&m, &k).ok_or("the linearised mass matrix is singular")?;
    Ok((0..6)
        .map(|dof| {
            let f = linear
                .iter()
                .find(|(d, _)| *d == dof)
                .map_or(f64::NAN, |m| m.1);
            let duration = if f > 0.0 {
                (DECAY_PERIODS / f).max(60.0)
            } else {
                600.0
            };
            Mode {
                dof: DOFS[dof].0,
                linear_frequency_hz: f,
                decay: free_decay(s, dof, amplitudes[dof], duration).decay,
            }
        })
        .collect())
}

/// The coordinates of the coupled model's linearisation, as [`system_modes`] names them:
/// the blades' as ElastoDyn's BF1, BF2, BE1 with the blade's number, the drivetrain's twist
/// as DrTr.
pub const SYSTEM_COORDINATES: [&str; SYSTEM_LEN] = [
    "surge", "sway", "heave", "roll", "pitch", "yaw", "TFA1", "TFA2", "TSS1", "TSS2", "BF1_1",
    "BF2_1", "BE1_1", "BF1_2", "BF2_2", "BE1_2", "BF1_3", "BF2_3", "BE1_3", "DrTr",
];

/// The linearisation's coordinates: the coupled solve's and the drivetrain's twist.
const SYSTEM_LEN: usize = coupled::FLEXIBLE_DOFS + 1;

/// The drivetrain's twist among [`SYSTEM_COORDINATES`].
const DRIVETRAIN: usize = coupled::FLEXIBLE_DOFS;

/// One undamped mode of the linearised coupled model.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemMode {
    /// The coordinate holding most of its kinetic energy ([`SYSTEM_COORDINATES`]).
    pub coordinate: &'static str,
    /// What it is ([`mode_name`]): "tower FA1", "flap 1 collective", "edge 1 asymmetric
    /// pitch", "drivetrain", or the platform DOF.
    pub name: String,
    /// Hz.
    pub frequency_hz: f64,
}

/// Central-difference step of the linearisation, in m and rad: the loads are smooth there and
/// the truncation error (h²) is far below any frequency's digits that matter.
const SYSTEM_STEP: f64 = 1e-5;

/// The undamped modes of the coupled model with its flexible DOFs (module docs), ascending;
/// the coordinates switched off are left out, the platform's too when it is held
/// (`[model.dofs] platform = false`). With the drivetrain's torsion the generator is locked
/// (TP-500-38060 Table 9-1's high-speed-shaft brake, [`parked_inputs`]) in every perturbed
/// state, so the rotor twists the shaft on the generator at rest; with a rigid shaft the
/// rotor is parked.
pub fn system_modes(s: &Scenario) -> Result<Vec<SystemMode>, String> {
    let sys = System::new(s);
    let mut ws = Workspace::new(&sys);
    let sea = Sea::still(s.environment.water_depth, s.environment.gravity);
    let wind = Wind::Hub(WindSeries::steady(0.0));
    let enabled = sys
        .tower
        .as_ref()
        .map_or([false; TOWER_MODES], |t| t.enabled);
    let blade_on = |c: usize| {
        let b = c - coupled::SYSTEM_DOFS;
        sys.blades
            .as_ref()
            .is_some_and(|bl| b / BLADE_MODES < bl.num_blades && bl.enabled[b % BLADE_MODES])
    };
    let kept: Vec<usize> = (0..SYSTEM_LEN)
        .filter(|&c| match c {
            0..6 => !sys.platform_held,
            6..coupled::SYSTEM_DOFS => enabled[c - 6],
            DRIVETRAIN => sys.torsion.is_some(),
            _ => blade_on(c),
        })
        .collect();
    // The rotor turns with the twist: azimuth and twist move together, the generator held.
    let positions = |c: usize| match c {
        0..6 => vec![c],
        6..coupled::SYSTEM_DOFS => vec![coupled::TOWER + c - 6],
        DRIVETRAIN => vec![coupled::AZIMUTH, coupled::TWIST],
        _ => vec![coupled::BLADE + c - coupled::SYSTEM_DOFS],
    };
    let acceleration = |c: usize| match c {
        0..6 => coupled::VELOCITY + c,
        6..coupled::SYSTEM_DOFS => coupled::TOWER_RATE + c - 6,
        DRIVETRAIN => coupled::TWIST_RATE,
        _ => coupled::BLADE_RATE + c - coupled::SYSTEM_DOFS,
    };
    let mut evaluate = |x: &coupled::State| {
        let inputs = parked_inputs(&sys, &sea, &wind, x);
        coupled::derivative(&sys, &inputs, 0.0, x, &mut ws).map_err(|e| e.to_string())
    };
    let n = kept.len();
    let mut a = DMatrix::zeros(n, n);
    for (j, &cj) in kept.iter().enumerate() {
        let mut plus = [0.0; STATE_LEN];
        let mut minus = [0.0; STATE_LEN];
        for p in positions(cj) {
            plus[p] = SYSTEM_STEP;
            minus[p] = -SYSTEM_STEP;
        }
        let (fp, fm) = (evaluate(&plus)?, evaluate(&minus)?);
        for (i, &ci) in kept.iter().enumerate() {
            a[(i, j)] = -(fp[acceleration(ci)] - fm[acceleration(ci)]) / (2.0 * SYSTEM_STEP);
        }
    }
    let mass = system_mass(s, &sys, &kept)?;
    let mut modes: Vec<SystemMode> = a
        .complex_eigenvalues()
        .iter()
        .map(|lambda| {
            let v = inverse_iteration(&a, lambda.re);
            let mv = &mass * &v;
            let largest = (0..n).max_by(|&i, &j| (v[i] * mv[i]).total_cmp(&(v[j] * mv[j])));
            let mut full = [0.0; SYSTEM_LEN];
            for (i, &c) in kept.iter().enumerate() {
                full[c] = v[i];
            }
            // An eigenvalue of the n × n matrix exists only for n ≥ 1.
            let coordinate = kept[largest.unwrap_or(0)];
            SystemMode {
                coordinate: SYSTEM_COORDINATES[coordinate],
                name: mode_name(coordinate, &full),
                frequency_hz: lambda.re.max(0.0).sqrt() / std::f64::consts::TAU,
            }
        })
        .collect();
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    Ok(modes)
}

/// The inputs of TP-500-38060 Table 9-1's conditions at state `x`: blades at 0° pitch and,
/// with the drivetrain's torsion, the generator locked by the high-speed-shaft brake, whose
/// torque `(K δ + C δ̇) / N` is the shaft's, so the generator stays at rest while the rotor
/// twists the shaft; with a rigid shaft the rotor is parked.
pub fn parked_inputs<'a>(
    sys: &System,
    sea: &'a Sea,
    wind: &'a Wind,
    x: &coupled::State,
) -> Inputs<'a> {
    let brake = sys.torsion.map_or(0.0, |k| {
        k.shaft_torque(x[coupled::TWIST], x[coupled::TWIST_RATE]) / sys.drivetrain.gearbox_ratio
    });
    Inputs {
        sea,
        wind,
        generator_torque: brake,
        pitch: 0.0,
        rotor_locked: sys.torsion.is_none(),
    }
}

/// The name of a mode whose largest coordinate is `coordinate`, `v` its shape over all
/// [`SYSTEM_COORDINATES`] (zero where not kept). A blade mode of three blades is collective
/// when `(Σ_k v_k)² / (3 Σ_k v_k²) > ½` over its coordinate's kind (flap 1, flap 2, edge 1),
/// else asymmetric, and then named as TP-500-38060 Table 9-1 by the rotor load its pattern
/// makes with blade 1 up (azimuth 0, blades at 0°, 120°, 240°): the flaps' `(2, −1, −1)`
/// tilts the rotor (pitch) and `(0, 1, −1)` yaws it; the edges' `(0, 1, −1)` gives a vertical
/// hub force, which pitches the nacelle over the overhang, and `(2, −1, −1)` a lateral one
/// (yaw).
fn mode_name(coordinate: usize, v: &[f64; SYSTEM_LEN]) -> String {
    const KINDS: [&str; BLADE_MODES] = ["flap 1", "flap 2", "edge 1"];
    match coordinate {
        0..6 => SYSTEM_COORDINATES[coordinate].into(),
        6..coupled::SYSTEM_DOFS => format!("tower {}", &SYSTEM_COORDINATES[coordinate][1..]),
        DRIVETRAIN => "drivetrain".into(),
        _ => {
            let kind = (coordinate - coupled::SYSTEM_DOFS) % BLADE_MODES;
            let b: [f64; 3] =
                std::array::from_fn(|k| v[coupled::SYSTEM_DOFS + BLADE_MODES * k + kind]);
            let sum_sq: f64 = b.iter().map(|x| x * x).sum();
            let collective = (b[0] + b[1] + b[2]).powi(2) / (3.0 * sum_sq);
            if collective > 0.5 {
                return format!("{} collective", KINDS[kind]);
            }
            let tilt_pattern = (2.0 * b[0] - b[1] - b[2]).abs() / 6f64.sqrt();
            let side_pattern = (b[1] - b[2]).abs() / 2f64.sqrt();
            let pitch = (tilt_pattern > side_pattern) == (kind < 2);
            let load = if pitch { "pitch" } else { "yaw" };
            format!("{} asymmetric {load}", KINDS[kind])
        }
    }
}

/// The mass matrix at rest over the coordinates `kept` (platform 0..6 with the added mass,
/// tower modes 6..10, blade modes 10..19, the drivetrain's twist with the rotor's inertia
/// about the shaft): the kinetic energy's weights of [`system_modes`].
fn system_mass(s: &Scenario, sys: &System, kept: &[usize]) -> Result<DMatrix<f64>, String> {
    let (platform, _) = linearised(s).map_err(|e| format!("linearising the mooring: {e}"))?;
    let rest = Pose::identity().rotation;
    let mut full = DMatrix::<f64>::identity(SYSTEM_LEN, SYSTEM_LEN);
    full[(DRIVETRAIN, DRIVETRAIN)] = sys.drivetrain.rotor_inertia;
    let flexible = coupled::FLEXIBLE_DOFS;
    if let Some(m) = coupled::flexible_mass_matrix(sys, &platform, &rest, (0.0, 0.0)) {
        full.view_mut((0, 0), (flexible, flexible)).copy_from(&m);
        return Ok(full.select_rows(kept).select_columns(kept));
    }
    full.view_mut((0, 0), (6, 6)).copy_from(&platform);
    if let Some(tower) = &sys.tower {
        let c = tower.coupling(&Pose::identity().rotation);
        full.view_mut((0, 6), (6, TOWER_MODES)).copy_from(&c);
        full.view_mut((6, 0), (TOWER_MODES, 6))
            .copy_from(&c.transpose());
        full.view_mut((6, 6), (TOWER_MODES, TOWER_MODES))
            .copy_from(&tower.mass);
    }
    Ok(full.select_rows(kept).select_columns(kept))
}

/// The eigenvector of `a` nearest the eigenvalue `lambda`: three steps of inverse iteration
/// from a uniform start, shifted by 1e-9 of |λ| so that the matrix stays invertible.
fn inverse_iteration(a: &DMatrix<f64>, lambda: f64) -> DVector<f64> {
    let n = a.nrows();
    let shift = lambda + 1e-9 * lambda.abs().max(1e-12);
    let lu = (a - DMatrix::identity(n, n) * shift).lu();
    let mut v = DVector::from_element(n, 1.0);
    for _ in 0..3 {
        if let Some(next) = lu.solve(&v) {
            let norm = next.norm();
            if norm > 0.0 && norm.is_finite() {
                v = next / norm;
            }
        }
    }
    v
}
