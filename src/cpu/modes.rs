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
//! With a flexible tower or flexible blades, [`system_modes`] linearises the whole coupled
//! model instead: the Jacobian of the accelerations of [`coupled::derivative`] with respect
//! to the platform's, the tower's and the blades' coordinates (blade 1 up, azimuth 0), by central differences about rest (rotor parked, no wind,
//! still water), gives `A = −M⁻¹K`; the undamped frequencies are `√λ/2π` of the eigenvalues λ
//! of −A, each mode (by inverse iteration) named after the coordinate with the largest
//! `M_ii vᵢ²`.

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
/// the blades' as ElastoDyn's BF1, BF2, BE1 with the blade's number.
pub const SYSTEM_COORDINATES: [&str; coupled::FLEXIBLE_DOFS] = [
    "surge", "sway", "heave", "roll", "pitch", "yaw", "TFA1", "TFA2", "TSS1", "TSS2", "BF1_1",
    "BF2_1", "BE1_1", "BF1_2", "BF2_2", "BE1_2", "BF1_3", "BF2_3", "BE1_3",
];

/// One undamped mode of the linearised coupled model.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemMode {
    /// The coordinate holding most of its kinetic energy ([`SYSTEM_COORDINATES`]).
    pub coordinate: &'static str,
    /// Hz.
    pub frequency_hz: f64,
}

/// Central-difference step of the linearisation, in m and rad: the loads are smooth there and
/// the truncation error (h²) is far below any frequency's digits that matter.
const SYSTEM_STEP: f64 = 1e-5;

/// The undamped modes of the coupled model with its flexible DOFs (module docs), ascending;
/// the tower's and the blades' coordinates that are switched off are left out.
pub fn system_modes(s: &Scenario) -> Result<Vec<SystemMode>, String> {
    let sys = System::new(s);
    let mut ws = Workspace::new(&sys);
    let sea = Sea::still(s.environment.water_depth, s.environment.gravity);
    let wind = Wind::Hub(WindSeries::steady(0.0));
    let inputs = Inputs {
        sea: &sea,
        wind: &wind,
        generator_torque: 0.0,
        pitch: 0.0,
        rotor_locked: true,
    };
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
    let kept: Vec<usize> = (0..coupled::FLEXIBLE_DOFS)
        .filter(|&c| match c {
            0..6 => true,
            6..coupled::SYSTEM_DOFS => enabled[c - 6],
            _ => blade_on(c),
        })
        .collect();
    let position = |c: usize| match c {
        0..6 => c,
        6..coupled::SYSTEM_DOFS => coupled::TOWER + c - 6,
        _ => coupled::BLADE + c - coupled::SYSTEM_DOFS,
    };
    let acceleration = |c: usize| match c {
        0..6 => coupled::VELOCITY + c,
        6..coupled::SYSTEM_DOFS => coupled::TOWER_RATE + c - 6,
        _ => coupled::BLADE_RATE + c - coupled::SYSTEM_DOFS,
    };
    let n = kept.len();
    let mut a = DMatrix::zeros(n, n);
    for (j, &cj) in kept.iter().enumerate() {
        let mut plus = [0.0; STATE_LEN];
        let mut minus = [0.0; STATE_LEN];
        plus[position(cj)] = SYSTEM_STEP;
        minus[position(cj)] = -SYSTEM_STEP;
        let fp =
            coupled::derivative(&sys, &inputs, 0.0, &plus, &mut ws).map_err(|e| e.to_string())?;
        let fm =
            coupled::derivative(&sys, &inputs, 0.0, &minus, &mut ws).map_err(|e| e.to_string())?;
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
            let coordinate = (0..n)
                .max_by(|&i, &j| (v[i] * mv[i]).total_cmp(&(v[j] * mv[j])))
                .map_or("?", |i| SYSTEM_COORDINATES[kept[i]]);
            SystemMode {
                coordinate,
                frequency_hz: lambda.re.max(0.0).sqrt() / std::f64::consts::TAU,
            }
        })
        .collect();
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    Ok(modes)
}

/// The mass matrix at rest over the coordinates `kept` (platform 0..6 with the added mass,
/// tower modes 6..10, blade modes 10..): the kinetic energy's weights of [`system_modes`].
fn system_mass(s: &Scenario, sys: &System, kept: &[usize]) -> Result<DMatrix<f64>, String> {
    let (platform, _) = linearised(s).map_err(|e| format!("linearising the mooring: {e}"))?;
    let rest = Pose::identity().rotation;
    if let Some(m) = coupled::flexible_mass_matrix(sys, &platform, &rest, (0.0, 0.0)) {
        let full = DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)]);
        return Ok(full.select_rows(kept).select_columns(kept));
    }
    let mut full = DMatrix::<f64>::zeros(6 + TOWER_MODES, 6 + TOWER_MODES);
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
