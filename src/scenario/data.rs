//! Step 4 for the data files: the turbine's rotor and controller, the platform's geometry,
//! hydrodynamic coefficients and additional loads, and the mooring, range-checked and
//! converted to model parameters (SI units, radians).

use super::checks::Checker;
use super::error::ScenarioError;
use super::schema::*;
use super::tables;
use crate::model::Environment;
use crate::model::airfoil::Polar;
use crate::model::bem::{BladeElement, Rotor};
use crate::model::catenary::{LineProperties, Mooring, MooringLine};
use crate::model::controller::{ControllerParams, Region3};
use crate::model::frame::Vec3;
use crate::model::morison::{AdditionalLoads, MorisonCoefficients};
use crate::model::spar::Spar;
use crate::model::tower_influence::{Tower, TowerInfluenceModels};
use std::path::Path;

/// The largest strain the loader accepts for a mooring line that must stretch to reach its
/// fairlead: no mooring material (steel wire, chain, polyester) stays elastic beyond ~10 %.
pub const MAX_LINE_STRAIN: f64 = 0.10;

/// Fewest Morison strips over the wetted length (resolution of the taper and the moments).
pub const MIN_STRIPS: usize = 40;

pub(super) fn rotor(
    c: &Checker,
    r: &RotorFile,
    turbine_file: &Path,
) -> Result<Rotor, ScenarioError> {
    if r.num_blades == 0 {
        return c.fail("turbine.rotor.num_blades", "must be >= 1");
    }
    let hub_radius = c.non_negative("turbine.rotor.hub_radius_m", r.hub_radius_m)?;
    let tip_radius = c.positive("turbine.rotor.tip_radius_m", r.tip_radius_m)?;
    if tip_radius <= hub_radius {
        return c.fail(
            "turbine.rotor.tip_radius_m",
            format!("must exceed hub_radius_m = {hub_radius}"),
        );
    }
    let precone = c
        .within(
            "turbine.rotor.precone_deg",
            r.precone_deg,
            -45.0,
            45.0,
            "deg",
        )?
        .to_radians();
    let tilt = c
        .within(
            "turbine.rotor.shaft_tilt_deg",
            r.shaft_tilt_deg,
            -45.0,
            45.0,
            "deg",
        )?
        .to_radians();
    let tower_top = c.positive("turbine.rotor.tower_top_height_m", r.tower_top_height_m)?;
    let dir = turbine_file.parent().unwrap_or(Path::new("."));
    let table = tables::read_blade_table(&dir.join(&r.blade_table))?;
    let mut polars: Vec<Polar> = Vec::new();
    let mut elements = Vec::with_capacity(table.len());
    let mut previous_r = hub_radius;
    for row in &table {
        let field = |col: &str| format!("turbine.rotor.blade_table (line {}) {col}", row.line);
        let blade_file = dir.join(&r.blade_table);
        let fail =
            |col: &str, reason: String| Err(ScenarioError::field(&blade_file, field(col), reason));
        if row.chord <= 0.0 {
            return fail("chord_m", format!("chord must be > 0 m, got {}", row.chord));
        }
        if row.dr <= 0.0 {
            return fail(
                "dr_m",
                format!("element length must be > 0 m, got {}", row.dr),
            );
        }
        if row.r <= previous_r || row.r >= tip_radius {
            return fail(
                "r_m",
                format!(
                    "must increase from hub_radius_m {hub_radius} to below tip_radius_m {tip_radius}, got {}",
                    row.r
                ),
            );
        }
        previous_r = row.r;
        let polar = match polars.iter().position(|p| p.name == row.airfoil) {
            Some(i) => i,
            None => {
                let path = dir
                    .join(&r.airfoil_dir)
                    .join(format!("{}.csv", row.airfoil));
                polars.push(tables::read_polar(&path)?);
                polars.len() - 1
            }
        };
        elements.push(BladeElement {
            r: row.r,
            dr: row.dr,
            chord: row.chord,
            twist: row.twist_deg.to_radians(),
            polar,
        });
    }
    // Rotor apex: up the tower, up to the shaft, then upwind along the tilted shaft (ElastoDyn).
    let apex = Vec3::new(
        -r.overhang_m * tilt.cos(),
        0.0,
        tower_top + r.twr2shft_m + r.overhang_m * tilt.sin(),
    );
    Ok(Rotor {
        num_blades: r.num_blades,
        hub_radius,
        tip_radius,
        precone,
        shaft_tilt: tilt,
        apex,
        elements,
        polars,
        tip_loss: r.tip_loss,
        hub_loss: r.hub_loss,
        tangential_induction: r.tangential_induction,
        // Scenario options (`[model.aero]`), set by the caller.
        drag_in_axial_induction: false,
        drag_in_tangential_induction: false,
        skewed_wake: false,
        dynamic_inflow: false,
        unsteady_airfoils: Vec::new(),
        tower: Tower::default(),
    })
}

/// The tower the blade elements pass (`Rotor::tower`): the stations and diameters of the
/// turbine file's tower table, `[model.aero]`'s tower models and drag coefficient.
pub(super) fn tower(
    c: &Checker,
    masses: &TurbineMassesFile,
    aero: &AeroFile,
    turbine_file: &Path,
) -> Result<Tower, ScenarioError> {
    let path = turbine_file
        .parent()
        .unwrap_or(Path::new("."))
        .join(&masses.tower_table);
    let table = tables::read_tower_table(&path)?;
    let drag = c.non_negative(
        "model.aero.tower_drag_coefficient",
        aero.tower_drag_coefficient,
    )?;
    let models = TowerInfluenceModels {
        potential: aero.tower_potential,
        shadow: aero.tower_shadow,
    };
    if models.any()
        && let Some(i) = table.diameter.iter().position(|&d| d.is_nan() || d <= 0.0)
    {
        return Err(ScenarioError::field(
            &path,
            "column diameter_m",
            format!("row {}: must be > 0 for the tower influence", i + 1),
        ));
    }
    Ok(Tower {
        models,
        drag: vec![drag; table.elevation.len()],
        elevation: table.elevation,
        diameter: table.diameter,
    })
}

pub(super) fn spar(
    c: &Checker,
    g: &GeometryFile,
    env: &Environment,
) -> Result<Spar, ScenarioError> {
    let (z, d) = (&g.profile_z_m, &g.profile_diameter_m);
    if z.len() < 2 {
        return c.fail(
            "platform.geometry.profile_z_m",
            "needs at least two stations",
        );
    }
    if d.len() != z.len() {
        return c.fail(
            "platform.geometry.profile_diameter_m",
            format!("has {} values, profile_z_m has {}", d.len(), z.len()),
        );
    }
    if let Some(i) = z.windows(2).position(|w| w[1] <= w[0]) {
        return c.fail(
            &format!("platform.geometry.profile_z_m[{}]", i + 1),
            format!(
                "stations must rise strictly from the keel: {} then {}",
                z[i],
                z[i + 1]
            ),
        );
    }
    if let Some(i) = d.iter().position(|&x| x <= 0.0) {
        return c.fail(
            &format!("platform.geometry.profile_diameter_m[{i}]"),
            format!("must be > 0 m, got {}", d[i]),
        );
    }
    let (keel, top) = (z[0], z[z.len() - 1]);
    if keel >= 0.0 || top <= 0.0 {
        return c.fail(
            "platform.geometry.profile_z_m",
            format!("the spar must pierce the still-water level (keel {keel} m < 0 < top {top} m)"),
        );
    }
    if keel <= -env.water_depth {
        return c.fail(
            "platform.geometry.profile_z_m[0]",
            format!(
                "the keel at {keel} m is below the seabed (water depth {} m)",
                env.water_depth
            ),
        );
    }
    Ok(Spar {
        z: z.clone(),
        diameter: d.clone(),
    })
}

pub(super) fn morison(
    c: &Checker,
    h: &HydrodynamicsFile,
) -> Result<MorisonCoefficients, ScenarioError> {
    let p = "platform.hydrodynamics";
    if h.strips < MIN_STRIPS {
        return c.fail(
            &format!("{p}.strips"),
            format!("must be >= {MIN_STRIPS}, got {}", h.strips),
        );
    }
    Ok(MorisonCoefficients {
        drag: c.non_negative(
            &format!("{p}.transverse_drag_coefficient"),
            h.transverse_drag_coefficient,
        )?,
        added_mass: c.non_negative(
            &format!("{p}.transverse_added_mass_coefficient"),
            h.transverse_added_mass_coefficient,
        )?,
        keel_added_mass: c.non_negative(
            &format!("{p}.keel_added_mass_coefficient"),
            h.keel_added_mass_coefficient,
        )?,
        keel_drag: c.non_negative(
            &format!("{p}.keel_drag_coefficient"),
            h.keel_drag_coefficient,
        )?,
        strips: h.strips,
    })
}

pub(super) fn additional_loads(
    c: &Checker,
    a: &AdditionalLoadsFile,
) -> Result<AdditionalLoads, ScenarioError> {
    for (name, values) in [
        ("linear_damping", &a.linear_damping),
        ("linear_stiffness", &a.linear_stiffness),
    ] {
        for (i, &v) in values.iter().enumerate() {
            c.non_negative(&format!("platform.additional_loads.{name}[{i}]"), v)?;
        }
    }
    Ok(AdditionalLoads {
        damping: a.linear_damping,
        stiffness: a.linear_stiffness,
    })
}

pub(super) fn mooring(
    c: &Checker,
    m: &MooringFile,
    env: &Environment,
) -> Result<Mooring, ScenarioError> {
    let t = &m.line_type;
    let properties = LineProperties {
        length: c.positive(
            "mooring.line_type.unstretched_length_m",
            t.unstretched_length_m,
        )?,
        weight: c.positive(
            "mooring.line_type.weight_in_water_Npm",
            t.weight_in_water_Npm,
        )?,
        ea: c.positive(
            "mooring.line_type.extensional_stiffness_N",
            t.extensional_stiffness_N,
        )?,
        seabed_friction: c.non_negative(
            "mooring.line_type.seabed_friction_coefficient",
            t.seabed_friction_coefficient,
        )?,
    };
    if m.lines.is_empty() {
        return c.fail("mooring.lines", "at least one line is needed");
    }
    let mut lines = Vec::with_capacity(m.lines.len());
    for (i, l) in m.lines.iter().enumerate() {
        let anchor = Vec3::from(l.anchor_m);
        let fairlead = Vec3::from(l.fairlead_m);
        let field = |k: &str| format!("mooring.lines[{i}].{k}");
        // The catenary's seabed contact assumes the anchor on a flat seabed at z = -depth.
        if (anchor.z + env.water_depth).abs() > 1e-3 * env.water_depth {
            return c.fail(
                &field("anchor_m"),
                format!(
                    "the anchor must lie on the seabed (z = {} m), got z = {} m",
                    -env.water_depth, anchor.z
                ),
            );
        }
        if fairlead.z <= anchor.z {
            return c.fail(
                &field("fairlead_m"),
                "the fairlead must be above the anchor",
            );
        }
        let reach = (fairlead - anchor).norm();
        if properties.length * (1.0 + MAX_LINE_STRAIN) < reach {
            return c.fail(
                "mooring.line_type.unstretched_length_m",
                format!(
                    "line {} cannot reach its fairlead: {} m unstretched, {reach:.2} m straight from anchor to fairlead, \
                     more than the {:.0} % strain elasticity allows",
                    i + 1,
                    properties.length,
                    MAX_LINE_STRAIN * 100.0
                ),
            );
        }
        lines.push(MooringLine {
            properties,
            anchor,
            fairlead,
        });
    }
    Ok(Mooring { lines })
}

pub(super) fn controller(
    c: &Checker,
    k: &ControllerFile,
) -> Result<ControllerParams, ScenarioError> {
    let f = |name: &str| format!("turbine.controller.{name}");
    let p = ControllerParams {
        corner_frequency: c.positive(&f("corner_frequency_radps"), k.corner_frequency_radps)?,
        cut_in_speed: c.non_negative(&f("cut_in_speed_radps"), k.cut_in_speed_radps)?,
        region2_speed: c.positive(&f("region2_speed_radps"), k.region2_speed_radps)?,
        rated_speed: c.positive(&f("rated_speed_radps"), k.rated_speed_radps)?,
        region2_gain: c.non_negative(&f("region2_gain_Nms2prad2"), k.region2_gain_Nms2prad2)?,
        slip_percent: c.positive(&f("slip_pct"), k.slip_pct)?,
        rated_power: c.positive(&f("rated_power_W"), k.rated_power_W)?,
        max_torque: c.positive(&f("max_torque_Nm"), k.max_torque_Nm)?,
        max_torque_rate: c.positive(&f("max_torque_rate_Nmps"), k.max_torque_rate_Nmps)?,
        region3_min_pitch: k.region3_min_pitch_rad,
        region3: match k.region3 {
            Region3Name::ConstantPower => Region3::ConstantPower,
            Region3Name::ConstantTorque => Region3::ConstantTorque,
        },
        reference_speed: c.positive(&f("reference_speed_radps"), k.reference_speed_radps)?,
        kp: c.non_negative(&f("kp_s"), k.kp_s)?,
        ki: c.positive(&f("ki"), k.ki)?,
        kk: c.positive(&f("kk_rad"), k.kk_rad)?,
        min_pitch: k.min_pitch_rad,
        max_pitch: k.max_pitch_rad,
        max_pitch_rate: c.positive(&f("max_pitch_rate_radps"), k.max_pitch_rate_radps)?,
    };
    if !(p.cut_in_speed < p.region2_speed && p.region2_speed < p.rated_speed) {
        return c.fail(
            &f("region2_speed_radps"),
            "speeds must rise: cut_in_speed_radps < region2_speed_radps < rated_speed_radps",
        );
    }
    if p.max_pitch <= p.min_pitch {
        return c.fail(&f("max_pitch_rad"), "must exceed min_pitch_rad");
    }
    Ok(p)
}
