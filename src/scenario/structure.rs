//! Step 4 for the flexible structure: the `[model.dofs]` switches and the turbine's
//! `[structure]` data built into the coupled model's flexible tower, flexible blades and
//! drivetrain torsion.

use super::checks::Checker;
use super::error::ScenarioError;
use super::schema::{DofsFile, ScenarioFile};
use crate::model::bem::Rotor;
use crate::model::frame::Vec3;
use crate::model::rigid_body::Drivetrain;
use crate::model::structure::beam::{self, StructureFile};
use crate::model::structure::blade::{BladeDofs, FlexibleBlades, MAX_BLADES};
use crate::model::structure::drivetrain::Torsion;
use crate::model::structure::tower::{FlexibleTower, TopMasses, TowerDofs};
use std::path::{Path, PathBuf};

/// The tower DOFs of `[model.dofs]`.
fn tower_dofs(d: &DofsFile) -> TowerDofs {
    TowerDofs {
        fore_aft: [d.tower_fa1, d.tower_fa2],
        side_to_side: [d.tower_ss1, d.tower_ss2],
    }
}

/// The structure file named by the turbine's `[structure]`, its path and the tower named
/// there; `what` names the DOFs that need it, for the error.
fn structure_file(
    c: &Checker,
    f: &ScenarioFile,
    turbine_file: &Path,
    what: &str,
) -> Result<(StructureFile, PathBuf), ScenarioError> {
    let Some(named) = &f.turbine.structure else {
        return c.fail(
            "turbine.structure",
            format!(
                "[model.dofs] switches {what} on: the turbine file needs a [structure] table \
                 naming the structure file and its tower"
            ),
        );
    };
    let dir = turbine_file.parent().unwrap_or(Path::new("."));
    let path = dir.join(&named.file);
    Ok((beam::read_toml(&path)?, path))
}

/// The drivetrain's torsion of `[model.dofs] drivetrain`, `None` when it is off.
pub(super) fn torsion(
    c: &Checker,
    f: &ScenarioFile,
    turbine_file: &Path,
) -> Result<Option<Torsion>, ScenarioError> {
    if !f.model.dofs.drivetrain {
        return Ok(None);
    }
    let (file, path) = structure_file(c, f, turbine_file, "the drivetrain DOF")?;
    let d = file.drivetrain;
    for (name, v) in [("spring_Nmprad", d.spring), ("damping_Nmsprad", d.damping)] {
        if !(v.is_finite() && v >= 0.0) || (name == "spring_Nmprad" && v == 0.0) {
            return Err(ScenarioError::field(
                &path,
                format!("drivetrain.{name}"),
                format!("must be a finite number > 0 (≥ 0 for the damping), got {v}"),
            ));
        }
    }
    Ok(Some(Torsion {
        spring: d.spring,
        damping: d.damping,
    }))
}

/// The flexible tower of the scenario, `None` when every tower DOF is off.
pub(super) fn flexible_tower(
    c: &Checker,
    f: &ScenarioFile,
    turbine_file: &Path,
    rotor: &Rotor,
    drivetrain: &Drivetrain,
    gravity: f64,
) -> Result<Option<FlexibleTower>, ScenarioError> {
    let dofs = tower_dofs(&f.model.dofs);
    if !dofs.any() {
        return Ok(None);
    }
    let (file, path) = structure_file(c, f, turbine_file, "tower DOFs")?;
    let named = f
        .turbine
        .structure
        .as_ref()
        .expect("structure_file checked it");
    let name = f.model.tower.as_ref().unwrap_or(&named.tower);
    let tower = match name.as_str() {
        "tower_oc3" => file.tower_oc3,
        "tower_onshore" => file.tower_onshore,
        other => {
            let field = match f.model.tower {
                Some(_) => "model.tower",
                None => "turbine.structure.tower",
            };
            return c.fail(
                field,
                format!("`{other}`: must be \"tower_oc3\" or \"tower_onshore\""),
            );
        }
    };
    let m = &f.turbine.masses;
    let top_z = f.turbine.rotor.tower_top_height_m;
    if (tower.top_m - top_z).abs() > 1e-3 {
        return Err(ScenarioError::field(
            &path,
            format!("{name}.top_m"),
            format!(
                "{} m differs from the turbine's rotor.tower_top_height_m = {top_z} m",
                tower.top_m
            ),
        ));
    }
    let top = Vec3::new(0.0, 0.0, top_z);
    let masses = TopMasses {
        top,
        nacelle: (
            m.nacelle_mass_kg,
            top + Vec3::new(
                m.nacelle_cm_downwind_m,
                0.0,
                m.nacelle_cm_above_yaw_bearing_m,
            ),
        ),
        rotor: (drivetrain.rotor_mass, rotor.apex),
        // Three or more equally spaced blades: the blades' inertia about a diameter is half
        // their polar inertia about the shaft.
        rotor_transverse_inertia: 0.5 * (drivetrain.rotor_inertia - m.hub_inertia_kgm2),
        shaft: rotor.shaft_axis(),
    };
    let dir = path.parent().unwrap_or(Path::new("."));
    FlexibleTower::new(&tower, dir, &masses, dofs, gravity).map(Some)
}

/// The flexible blades of the scenario, `None` when every blade DOF is off.
pub(super) fn flexible_blades(
    c: &Checker,
    f: &ScenarioFile,
    turbine_file: &Path,
    rotor: &Rotor,
) -> Result<Option<FlexibleBlades>, ScenarioError> {
    let d = &f.model.dofs;
    let dofs = BladeDofs {
        flap: [d.flap1, d.flap2],
        edge: d.edge1,
    };
    if !dofs.any() {
        return Ok(None);
    }
    if rotor.num_blades > MAX_BLADES {
        return c.fail(
            "model.dofs",
            format!(
                "the blade DOFs are for at most {MAX_BLADES} blades, the rotor has {}",
                rotor.num_blades
            ),
        );
    }
    let (file, path) = structure_file(c, f, turbine_file, "blade DOFs")?;
    let dir = path.parent().unwrap_or(Path::new("."));
    FlexibleBlades::new(&file.blade, dir, rotor, dofs).map(Some)
}
