//! `wind.kind`: what the rotor samples, checked against the rotor and the run, and each
//! realisation's [`Wind`] built from it.
//!
//! - `"hub"` (default): the hub-height series of [`Scenario::wind_series`] over the rotor with
//!   the shear profile, today's model, so every verified number stays.
//! - `"field"`: a three-component field per realisation ([`FieldPlan::realisation`], seeded from
//!   (seed, stream) as the series is) on the `[wind.grid]` grid around the hub. The Veers
//!   plan depends on the bin's mean speed and TI only, so [`FieldPlans`] builds it once per
//!   distinct (speed, TI) of a batch and every seed reuses it.
//! - `"turbsim"`: the field of a TurbSim .bts file (`wind.file`), the same for every
//!   realisation.
//!
//! A generated field is stored as TurbSim stores it ([`Bts::from_field`], 16-bit samples,
//! within `(max − min)/131070` ≈ 2e−4 m/s of the generated value, and f32 geometry), so the
//! wind a run samples is the wind `fowt wind` writes for OpenFAST: a `"field"` run and a
//! `"turbsim"` run on its file are the same run.

use super::build::Scenario;
use super::checks::Checker;
use super::error::ScenarioError;
use super::schema::{WindFile, WindGridFile, WindKind};
use crate::model::bem::Rotor;
use crate::model::wind::Wind;
use crate::model::wind_field::bts::Bts;
use crate::model::wind_field::{FieldGrid, FieldPlan, FieldTurbulence, WindField};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::sync::Arc;

/// Most grid points across (and up) of `[wind.grid]`: the plan's Cholesky factors grow as
/// the points squared squared (≈ 1.2 GB at 21 × 21 for a 660 s record at 11.4 m/s).
pub const MAX_GRID_POINTS: usize = 21;

/// Largest relative difference between `wind.speed` and a TurbSim file's hub mean speed: the
/// trimmed start and the controller's operating point come from `wind.speed`, and the file
/// stores its speed in f32.
pub const MEAN_SPEED_TOLERANCE: f64 = 0.01;

/// What the rotor samples (`wind.kind`), checked.
#[derive(Debug, Clone, PartialEq)]
pub enum WindSource {
    /// The hub-point series.
    Hub,
    /// A field generated per realisation on this grid (hub height at the rotor apex).
    Field(FieldGrid),
    /// The field of a TurbSim file.
    Turbsim(Arc<WindField>),
}

/// `wind.kind` with its `wind.file` and `[wind.grid]`, checked against the undisplaced rotor
/// (apex height, tip radius) and the run's `duration`.
pub(super) fn source(
    c: &Checker,
    w: &WindFile,
    rotor: &Rotor,
    duration: f64,
) -> Result<WindSource, ScenarioError> {
    if w.kind != WindKind::Turbsim && w.file.is_some() {
        return c.fail("wind.file", "only read with wind.kind = \"turbsim\"");
    }
    if w.kind != WindKind::Field && w.grid.is_some() {
        return c.fail("wind.grid", "only used with wind.kind = \"field\"");
    }
    match w.kind {
        WindKind::Hub => Ok(WindSource::Hub),
        WindKind::Field => {
            if w.speed <= 0.0 {
                return c.fail("wind.speed", "a field (wind.kind = \"field\") needs > 0");
            }
            let g = grid(c, &w.grid.unwrap_or_default(), rotor.apex.z, duration)?;
            covers(c, "wind.grid", &g, rotor)?;
            Ok(WindSource::Field(g))
        }
        WindKind::Turbsim => {
            let Some(name) = &w.file else {
                return c.fail("wind.file", "missing: wind.kind = \"turbsim\" reads a .bts");
            };
            let dir = c
                .sources
                .scenario
                .parent()
                .unwrap_or(std::path::Path::new("."));
            let field = Bts::read(&dir.join(name))
                .map_err(|e| {
                    ScenarioError::field(c.sources.file_of("wind.file"), "wind.file", e.to_string())
                })?
                .to_field();
            check_file(c, &field, w.speed, rotor, duration)?;
            Ok(WindSource::Turbsim(Arc::new(field)))
        }
    }
}

/// The NREL 5 MW grid around a hub at `hub_height` over `duration`, with `[wind.grid]`'s
/// changes.
fn grid(
    c: &Checker,
    g: &WindGridFile,
    hub_height: f64,
    duration: f64,
) -> Result<FieldGrid, ScenarioError> {
    let mut grid = FieldGrid::nrel5mw(duration);
    grid.hub_height = hub_height;
    if let Some(n) = g.points {
        if !(2..=MAX_GRID_POINTS).contains(&n) {
            return c.fail(
                "wind.grid.points",
                format!("must lie in 2..={MAX_GRID_POINTS} (the plan grows as points⁴), got {n}"),
            );
        }
        (grid.ny, grid.nz) = (n, n);
    }
    if let Some(e) = g.extent {
        if !(e > 0.0 && e < 2.0 * hub_height) {
            return c.fail(
                "wind.grid.extent",
                format!(
                    "must be > 0 and keep the grid above the sea (< {}), got {e}",
                    2.0 * hub_height
                ),
            );
        }
        (grid.width, grid.height) = (e, e);
    }
    if let Some(dt) = g.dt {
        grid.dt = c.positive("wind.grid.dt", dt)?;
        grid.nt = ((duration / dt).ceil() as usize).max(3);
    }
    Ok(grid)
}

/// `Err` naming `field` when the grid does not hold the undisplaced rotor disc (the apex ±
/// the tip radius across and up): beyond its edges the field holds its edge values.
fn covers(c: &Checker, field: &str, g: &FieldGrid, rotor: &Rotor) -> Result<(), ScenarioError> {
    let (r, hub) = (rotor.tip_radius, rotor.apex.z);
    let (bottom, top) = (g.z_bottom(), g.z_bottom() + g.height);
    if 0.5 * g.width < r || bottom > hub - r || top < hub + r {
        return c.fail(
            field,
            format!(
                "the grid ({} m wide, z {bottom:.1}..{top:.1} m) does not cover the rotor disc \
                 (radius {r:.1} m around the hub at z = {hub:.1} m)",
                g.width
            ),
        );
    }
    Ok(())
}

/// A TurbSim field checked for the run: its grid covers the rotor, it lasts the run and its
/// mean speed is `wind.speed`'s.
fn check_file(
    c: &Checker,
    f: &WindField,
    speed: f64,
    rotor: &Rotor,
    duration: f64,
) -> Result<(), ScenarioError> {
    let grid = FieldGrid {
        ny: f.ny,
        nz: f.nz,
        width: f.dy * (f.ny - 1) as f64,
        height: f.dz * (f.nz - 1) as f64,
        hub_height: f.z_bottom + 0.5 * f.dz * (f.nz - 1) as f64,
        dt: f.dt,
        nt: f.nt,
    };
    covers(c, "wind.file", &grid, rotor)?;
    // A periodic field repeats after nt·dt (InflowWind wraps it); an aperiodic one starts
    // at the grid's upwind half-width, so TurbSim generates the analysis time plus
    // GridWidth / URef (TurbSim user guide, UsableTime), and the run needs as much.
    let (lasts, needs) = if f.periodic {
        (f.nt as f64 * f.dt, duration)
    } else {
        (
            (f.nt - 1) as f64 * f.dt,
            duration + grid.width / f.mean_speed,
        )
    };
    if lasts < needs {
        return c.fail(
            "wind.file",
            format!("the field lasts {lasts:.2} s, the run needs {needs:.2} s"),
        );
    }
    if (f.mean_speed - speed).abs() > MEAN_SPEED_TOLERANCE * speed {
        return c.fail(
            "wind.speed",
            format!(
                "{speed} m/s, but the file wind.file holds a field of mean speed {} m/s",
                f.mean_speed
            ),
        );
    }
    Ok(())
}

impl Scenario {
    /// The turbulence of a generated field: the hub series' spectrum, σ = TI·U (scaled to σ
    /// as ScaleIEC does) and the shear profile.
    pub fn field_turbulence(&self) -> FieldTurbulence {
        let w = &self.wind;
        FieldTurbulence {
            spectrum: self.turbulence_spectrum(),
            mean_speed: w.speed,
            sigma: w.ti * w.speed,
            shear_exponent: w.shear_exponent,
            scale_to_sigma: true,
        }
    }

    /// The plan of this scenario's generated field (`wind.kind = "field"`), else `None`.
    pub fn field_plan(&self) -> Option<FieldPlan> {
        match &self.wind.source {
            WindSource::Field(grid) => Some(FieldPlan::new(*grid, self.field_turbulence())),
            _ => None,
        }
    }

    /// The wind of realisation stream `stream`: its hub series, its generated field (from
    /// `plan`, this scenario's [`Scenario::field_plan`], built here when `None`) or the file's
    /// field.
    pub fn wind(&self, stream: u64, plan: Option<&FieldPlan>) -> Wind {
        match &self.wind.source {
            WindSource::Hub => Wind::Hub(self.wind_series(stream)),
            WindSource::Turbsim(field) => Wind::Field(field.clone()),
            WindSource::Field(_) => {
                let own;
                let plan = match plan {
                    Some(p) => p,
                    None => {
                        own = self.field_plan();
                        own.as_ref().expect("a field source has a plan")
                    }
                };
                let generated = plan.realisation(self.seed, stream);
                Wind::Field(Arc::new(Bts::from_field(&generated, "").to_field()))
            }
        }
    }
}

/// The field plans of a batch, one per distinct (mean speed, TI) of its generated-field
/// scenarios, built in parallel.
pub struct FieldPlans(BTreeMap<(u64, u64), FieldPlan>);

impl FieldPlans {
    /// The plans `scenarios` need (none for hub or TurbSim winds).
    pub fn new<'a>(scenarios: impl IntoIterator<Item = &'a Scenario>) -> Self {
        let mut distinct: BTreeMap<(u64, u64), &Scenario> = BTreeMap::new();
        for s in scenarios {
            if matches!(s.wind.source, WindSource::Field(_)) {
                distinct.entry(plan_key(s)).or_insert(s);
            }
        }
        Self(
            distinct
                .into_par_iter()
                .filter_map(|(key, s)| s.field_plan().map(|p| (key, p)))
                .collect(),
        )
    }

    /// The plan of scenario `s`, if it needs one.
    pub fn get(&self, s: &Scenario) -> Option<&FieldPlan> {
        self.0.get(&plan_key(s))
    }
}

/// What a realisation's plan depends on besides the base scenario: the mean speed and TI a
/// study varies, as bits.
fn plan_key(s: &Scenario) -> (u64, u64) {
    (s.wind.speed.to_bits(), s.wind.ti.to_bits())
}
