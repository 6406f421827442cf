//! Step 4 for the masses: the whole system's mass properties, the topside and the drivetrain
//! from the turbine and platform data files and the tower table.

use super::checks::Checker;
use super::error::ScenarioError;
use super::schema::*;
use super::tables;
use crate::model::bem::Rotor;
use crate::model::frame::Vec3;
use crate::model::rigid_body::{BladeMass, Drivetrain, MassProperties, Topside};
use nalgebra::Matrix3;
use std::path::Path;

/// Mass properties of the whole system from its parts (TP-500-38060 §2, table 5-1;
/// TP-500-47535 table 3-1): the platform, the tower integrated from its table, the nacelle,
/// the hub at the apex and the blades as thin rods along their coned axes. The rotor is
/// included as a non-spinning body; its spin is the rotor-speed DOF.
pub(super) fn structure(
    c: &Checker,
    t: &TurbineFile,
    p: &PlatformMassFile,
    rotor: &Rotor,
    turbine_file: &Path,
) -> Result<(MassProperties, Topside, Drivetrain), ScenarioError> {
    let m = &t.masses;
    let f = |name: &str| format!("turbine.masses.{name}");
    let blade_mass = c.positive(&f("blade_mass_kg"), m.blade_mass_kg)?;
    let s1 = c.positive(
        &f("blade_first_mass_moment_kgm"),
        m.blade_first_mass_moment_kgm,
    )?;
    let s2 = c.positive(
        &f("blade_second_mass_moment_kgm2"),
        m.blade_second_mass_moment_kgm2,
    )?;
    if s1 * s1 > s2 * blade_mass {
        return c.fail(
            &f("blade_second_mass_moment_kgm2"),
            "inconsistent with the first moment (S1² ≤ m·S2)",
        );
    }
    let hub_mass = c.non_negative(&f("hub_mass_kg"), m.hub_mass_kg)?;
    let hub_inertia = c.non_negative(&f("hub_inertia_kgm2"), m.hub_inertia_kgm2)?;
    let nacelle_mass = c.non_negative(&f("nacelle_mass_kg"), m.nacelle_mass_kg)?;
    // NacYIner is about the yaw axis; the nacelle's own inertia is what the offset leaves.
    let nacelle_yaw = m.nacelle_yaw_inertia_kgm2 - nacelle_mass * m.nacelle_cm_downwind_m.powi(2);
    if nacelle_yaw < 0.0 {
        return c.fail(
            &f("nacelle_yaw_inertia_kgm2"),
            "smaller than the nacelle mass times its offset from the yaw axis squared",
        );
    }

    let shaft = rotor.shaft_axis();
    let cg_from_root = s1 / blade_mass;
    let mut parts = Vec::new();
    for k in 0..rotor.num_blades {
        let azimuth = 2.0 * std::f64::consts::PI * k as f64 / rotor.num_blades as f64;
        let axis = rotor.blade_axes(azimuth).span;
        let transverse = s2 - blade_mass * cg_from_root * cg_from_root;
        parts.push(MassProperties {
            mass: blade_mass,
            cg: rotor.apex + axis * (rotor.hub_radius + cg_from_root),
            inertia: transverse * (Matrix3::identity() - axis * axis.transpose()),
        });
    }
    // About the shaft a blade point at s from the apex lies s·cos(precone) off the axis.
    let blade_about_shaft =
        (s2 + 2.0 * rotor.hub_radius * s1 + rotor.hub_radius.powi(2) * blade_mass)
            * rotor.precone.cos().powi(2);
    let rotor_inertia = hub_inertia + rotor.num_blades as f64 * blade_about_shaft;
    parts.push(MassProperties {
        mass: hub_mass,
        cg: rotor.apex,
        inertia: hub_inertia * shaft * shaft.transpose(),
    });
    parts.push(MassProperties {
        mass: nacelle_mass,
        cg: Vec3::new(
            m.nacelle_cm_downwind_m,
            0.0,
            t.rotor.tower_top_height_m + m.nacelle_cm_above_yaw_bearing_m,
        ),
        inertia: Matrix3::from_diagonal(&Vec3::new(0.0, 0.0, nacelle_yaw)),
    });
    let rna = MassProperties::combine(&parts);
    let dir = turbine_file.parent().unwrap_or(Path::new("."));
    let tower = tables::read_tower_table(&dir.join(&m.tower_table))?;
    parts.push(tower_mass(&tower));
    let topside = Topside {
        mass: MassProperties::combine(&parts),
        tower_base_z: tower.elevation[0],
        rna,
        tower_top_z: t.rotor.tower_top_height_m,
        blade: BladeMass {
            mass: blade_mass,
            first_moment: s1,
            second_moment: s2,
        },
    };
    let pf = |name: &str| format!("platform.mass.{name}");
    parts.push(MassProperties {
        mass: c.positive(&pf("mass_kg"), p.mass_kg)?,
        cg: Vec3::new(0.0, 0.0, p.cm_z_m),
        inertia: Matrix3::from_diagonal(&Vec3::new(
            c.non_negative(
                &pf("roll_inertia_about_cm_kgm2"),
                p.roll_inertia_about_cm_kgm2,
            )?,
            c.non_negative(
                &pf("pitch_inertia_about_cm_kgm2"),
                p.pitch_inertia_about_cm_kgm2,
            )?,
            c.non_negative(
                &pf("yaw_inertia_about_centreline_kgm2"),
                p.yaw_inertia_about_centreline_kgm2,
            )?,
        )),
    });
    let d = &t.drivetrain;
    let g = |name: &str| format!("turbine.drivetrain.{name}");
    let drivetrain = Drivetrain {
        gearbox_ratio: c.positive(&g("gearbox_ratio"), d.gearbox_ratio)?,
        rotor_inertia,
        generator_inertia: c
            .non_negative(&g("generator_inertia_kgm2"), d.generator_inertia_kgm2)?,
        generator_efficiency: c.within(
            &g("generator_efficiency_pct"),
            d.generator_efficiency_pct,
            1.0,
            100.0,
            "%",
        )? / 100.0,
        rotor_mass: hub_mass + rotor.num_blades as f64 * blade_mass,
    };
    Ok((MassProperties::combine(&parts), topside, drivetrain))
}

/// The tower as a thin-walled tube on the centreline: trapezoidal integration of its mass
/// per length for mass, centre and inertia (bending axes ∫m(z)(z−z_c)²dz, torsion ∫m r²dz
/// with r = D/2).
fn tower_mass(t: &tables::TowerTable) -> MassProperties {
    let segments = || {
        t.elevation.windows(2).enumerate().map(|(i, w)| {
            let (m0, m1) = (t.mass_per_length[i], t.mass_per_length[i + 1]);
            let dz = w[1] - w[0];
            let mass = 0.5 * (m0 + m1) * dz;
            let zc = if mass > 0.0 {
                w[0] + dz * (m0 + 2.0 * m1) / (3.0 * (m0 + m1))
            } else {
                w[0]
            };
            let r = 0.25 * (t.diameter[i] + t.diameter[i + 1]);
            (mass, zc, dz, r)
        })
    };
    let mass: f64 = segments().map(|s| s.0).sum();
    let z_cg = segments().map(|s| s.0 * s.1).sum::<f64>() / mass;
    // Each segment as a point at its centre plus its own rod inertia m·dz²/12.
    let bending: f64 = segments()
        .map(|(m, zc, dz, _)| m * ((zc - z_cg).powi(2) + dz * dz / 12.0))
        .sum();
    let torsion: f64 = segments().map(|(m, _, _, r)| m * r * r).sum();
    MassProperties {
        mass,
        cg: Vec3::new(0.0, 0.0, z_cg),
        inertia: Matrix3::from_diagonal(&Vec3::new(bending, bending, torsion)),
    }
}
