//! Step 4 for the flexible structure: the `[model.dofs]` switches and the turbine's
//! `[structure]` data built into the coupled model's flexible tower.

use super::checks::Checker;
use super::error::ScenarioError;
use super::schema::{DofsFile, ScenarioFile};
use crate::model::bem::Rotor;
use crate::model::frame::Vec3;
use crate::model::rigid_body::Drivetrain;
use crate::model::structure::beam::{self, StructureFile};
use crate::model::structure::tower::{FlexibleTower, TopMasses, TowerDofs};
use std::path::Path;

/// The tower DOFs of `[model.dofs]`; the DOFs the coupled model does not have yet refused.
fn tower_dofs(c: &Checker, d: &DofsFile) -> Result<TowerDofs, ScenarioError> {
    for (on, name) in [
        (d.flap1, "flap1"),
        (d.flap2, "flap2"),
        (d.edge1, "edge1"),
        (d.drivetrain, "drivetrain"),
    ] {
        if on {
            return c.fail(
                &format!("model.dofs.{name}"),
                "the coupled model has no blade or drivetrain DOFs yet (only the linearised \
                 structural model of `fowt modes` has them): set it false",
            );
        }
    }
    Ok(TowerDofs {
        fore_aft: [d.tower_fa1, d.tower_fa2],
        side_to_side: [d.tower_ss1, d.tower_ss2],
    })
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
    let dofs = tower_dofs(c, &f.model.dofs)?;
    if !dofs.any() {
        return Ok(None);
    }
    let Some(named) = &f.turbine.structure else {
        return c.fail(
            "turbine.structure",
            "[model.dofs] switches tower DOFs on: the turbine file needs a [structure] table \
             naming the structure file and its tower",
        );
    };
    let dir = turbine_file.parent().unwrap_or(Path::new("."));
    let path = dir.join(&named.file);
    let file: StructureFile = beam::read_toml(&path)?;
    let tower = match named.tower.as_str() {
        "tower_oc3" => file.tower_oc3,
        "tower_onshore" => file.tower_onshore,
        other => {
            return c.fail(
                "turbine.structure.tower",
                format!("`{other}`: must be \"tower_oc3\" or \"tower_onshore\""),
            );
        }
    };
    let m = &f.turbine.masses;
    let top_z = f.turbine.rotor.tower_top_height_m;
    if (tower.top_m - top_z).abs() > 1e-3 {
        return Err(ScenarioError::field(
            &path,
            format!("{}.top_m", named.tower),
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
