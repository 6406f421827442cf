//! Step 4 of reading a scenario: range and consistency checks, and the conversion of the file
//! format ([`super::schema`]) into model parameters in SI units and radians.

use std::collections::BTreeMap;
use std::path::Path;

use super::checks::Checker;
use super::error::ScenarioError;
use super::schema::*;
use super::wind::{self, WindSource};
use super::{Sources, data, mass, steepness, structure, study_build};
use crate::model::Environment;
use crate::model::bem::Rotor;
use crate::model::catenary::Mooring;
use crate::model::controller::ControllerParams;
use crate::model::coupled;
use crate::model::morison::{AdditionalLoads, MorisonCoefficients};
use crate::model::rigid_body::{Drivetrain, MassProperties, Topside};
use crate::model::spar::Spar;
use crate::model::structure::blade::FlexibleBlades;
use crate::model::structure::drivetrain::Torsion;
use crate::model::structure::tower::FlexibleTower;
use crate::model::unsteady_airfoil::{HgmAirfoil, UnsteadyCoefficients};
use crate::model::waves::{Current, CurrentProfile};
use crate::scenario::study::Study;

/// Default `simulation.transient`, s: the start-up time discarded before the analysis window.
pub const DEFAULT_TRANSIENT_S: f64 = 0.0;

/// Time stepping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationSpec {
    /// Length of the analysis window, s: statistics, extremes and DELs are taken over it.
    pub duration: f64,
    /// Time simulated before the window, s (a whole number of output intervals): the start-up
    /// transient, recorded in kept series but in no statistic (OpenFAST users' post-processing
    /// start time, WEIS's transient time).
    pub transient: f64,
    /// RK4 step, s.
    pub dt: f64,
    /// Output interval, s (a whole multiple of dt).
    pub output_dt: f64,
}

impl SimulationSpec {
    /// Simulated time: the transient, then the analysis window, s.
    pub fn total_duration(&self) -> f64 {
        self.transient + self.duration
    }

    /// RK4 steps of the whole run.
    pub fn steps(&self) -> usize {
        (self.total_duration() / self.dt).round() as usize
    }

    /// Steps between output samples.
    pub fn output_every(&self) -> usize {
        ((self.output_dt / self.dt).round() as usize).max(1)
    }

    /// Index of the first output sample of the analysis window.
    pub fn window_start(&self) -> usize {
        (self.transient / self.output_dt).round() as usize
    }
}

/// Initial conditions of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialSpec {
    /// Trimmed start or the explicit values below.
    pub mode: InitialMode,
    /// Rotor speed, rad/s.
    pub rotor_speed: f64,
    /// Collective blade pitch, rad.
    pub pitch: f64,
    /// Platform DOFs, m and rad.
    pub platform: [f64; 6],
}

/// The wind of the load case.
#[derive(Debug, Clone, PartialEq)]
pub struct WindSpec {
    /// Hub-height mean speed, m/s.
    pub speed: f64,
    /// Turbulence intensity (0 = steady).
    pub ti: f64,
    /// Turbulence spectrum.
    pub spectrum: SpectrumName,
    /// Power-law shear exponent.
    pub shear_exponent: f64,
    /// What the rotor samples (`wind.kind`).
    pub source: WindSource,
}

/// The sea state of the load case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveSpec {
    /// Kind of sea.
    pub kind: WaveKind,
    /// Regular height, m.
    pub height: f64,
    /// Regular period, s.
    pub period: f64,
    /// Significant height, m.
    pub hs: f64,
    /// Peak period, s.
    pub tp: f64,
    /// JONSWAP γ (None = IEC 61400-3 default).
    pub gamma: Option<f64>,
    /// Direction of travel, rad.
    pub direction: f64,
    /// Irregular component count.
    pub components: usize,
}

/// A checked scenario: the load case and the model parameters.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Root seed.
    pub seed: u64,
    /// Time stepping.
    pub simulation: SimulationSpec,
    /// Initial conditions.
    pub initial: InitialSpec,
    /// Include the rotor's gyroscopic moment in the equations of motion.
    pub gyroscopic: bool,
    /// Gravity, densities, depth.
    pub environment: Environment,
    /// Wind.
    pub wind: WindSpec,
    /// Waves.
    pub waves: WaveSpec,
    /// Current.
    pub current: Current,
    /// Rotor aerodynamics.
    pub rotor: Rotor,
    /// Spar geometry.
    pub spar: Spar,
    /// Morison coefficients.
    pub morison: MorisonCoefficients,
    /// OC3 additional linear loads.
    pub additional_loads: AdditionalLoads,
    /// Mooring lines.
    pub mooring: Mooring,
    /// Baseline controller.
    pub controller: ControllerParams,
    /// Mass properties of the whole system (platform, tower, nacelle, rotor).
    pub structure: MassProperties,
    /// Tower, nacelle and rotor above the tower base.
    pub topside: Topside,
    /// Rotor and generator inertias and gearbox.
    pub drivetrain: Drivetrain,
    /// The flexible tower's modes of `[model.dofs]`; `None` for the rigid tower.
    pub tower: Option<FlexibleTower>,
    /// The flexible blades' modes of `[model.dofs]`; `None` for rigid blades.
    pub blades: Option<FlexibleBlades>,
    /// The drivetrain's torsion of `[model.dofs] drivetrain`; `None` for a rigid shaft.
    pub torsion: Option<Torsion>,
    /// `[model.dofs] platform = false`: the platform's six DOFs held at rest (a land-based
    /// turbine's clamped tower base).
    pub platform_held: bool,
    /// The ensemble study of the `[ensemble]` section, if any.
    pub study: Option<Study>,
    /// The merged, overridden TOML tree (stored with outputs so a run can be repeated).
    pub document: toml::Table,
    /// Which file each section came from.
    pub sources: Sources,
    /// Warnings of the checks that did not refuse the scenario (e.g. a sea past the design
    /// steepness), for the command line to print once.
    pub warnings: Vec<String>,
}

impl Scenario {
    /// The output channels of this scenario's runs: the fixed ones, the line tensions and,
    /// with a flexible tower or flexible blades, their channels.
    pub fn channels(&self) -> Vec<crate::channels::Channel> {
        crate::channels::with_flexible(
            self.mooring.lines.len(),
            self.tower.is_some(),
            self.blades.is_some(),
        )
    }
}

/// Checks the file contents and builds the model parameters.
pub fn build(
    f: ScenarioFile,
    document: toml::Table,
    sources: Sources,
) -> Result<Scenario, ScenarioError> {
    let c = Checker { sources: &sources };
    let mut warnings = Vec::new();
    let environment = environment(&c, &f.environment)?;
    let turbine_file = sources.data_file("turbine");
    let mut rotor = data::rotor(&c, &f.turbine.rotor, &turbine_file)?;
    rotor.drag_in_axial_induction = f.model.aero.drag_in_axial_induction;
    rotor.drag_in_tangential_induction = f.model.aero.drag_in_tangential_induction;
    rotor.skewed_wake = f.model.aero.skewed_wake;
    rotor.dynamic_inflow = f.model.aero.dynamic_inflow;
    if f.model.aero.unsteady_airfoil {
        rotor.unsteady_airfoils = unsteady_airfoils(&c, &rotor, &turbine_file)?;
    }
    aero_states_fit(&c, &f.model.aero, &rotor)?;
    rotor.tower = data::tower(&c, &f.turbine.masses, &f.model.aero, &turbine_file)?;
    let (structure, topside, drivetrain) =
        mass::structure(&c, &f.turbine, &f.platform.mass, &rotor, &turbine_file)?;
    let tower = structure::flexible_tower(
        &c,
        &f,
        &turbine_file,
        &rotor,
        &drivetrain,
        environment.gravity,
    )?;
    let torsion = structure::torsion(&c, &f, &turbine_file)?;
    let blades = structure::flexible_blades(&c, &f, &turbine_file, &rotor)?;
    let controller = data::controller(&c, &f.turbine.controller)?;
    let simulation_spec = simulation(&c, &f.simulation)?;
    let scenario = Scenario {
        seed: f.seed,
        simulation: simulation_spec,
        initial: initial(&c, &f.initial)?,
        gyroscopic: f.model.gyroscopic,
        wind: wind(&c, &f.wind, &rotor, &simulation_spec)?,
        waves: waves(&c, &f.waves, &environment, &mut warnings)?,
        current: current(&c, &f.current)?,
        rotor,
        structure,
        topside,
        drivetrain,
        tower,
        blades,
        torsion,
        platform_held: !f.model.dofs.platform,
        spar: data::spar(&c, &f.platform.geometry, &environment)?,
        morison: data::morison(&c, &f.platform.hydrodynamics)?,
        additional_loads: data::additional_loads(&c, &f.platform.additional_loads)?,
        mooring: data::mooring(&c, &f.mooring, &environment)?,
        controller,
        study: f
            .ensemble
            .as_ref()
            .map(|e| study_build::study(&c, e, &environment, &mut warnings))
            .transpose()?,
        environment,
        document,
        sources,
        warnings,
    };
    Ok(scenario)
}

pub(super) fn simulation(c: &Checker, s: &SimulationFile) -> Result<SimulationSpec, ScenarioError> {
    let duration = c.positive("simulation.duration", s.duration)?;
    let dt = c.positive("simulation.dt", s.dt)?;
    if dt > duration {
        return c.fail(
            "simulation.dt",
            format!("{dt} s is longer than the duration {duration} s"),
        );
    }
    let output_dt = c.positive("simulation.output_dt", s.output_dt)?;
    let ratio = output_dt / dt;
    if ratio < 1.0 - 1e-9 || (ratio - ratio.round()).abs() > 1e-6 {
        return c.fail(
            "simulation.output_dt",
            format!("must be a whole multiple of simulation.dt = {dt} s, got {output_dt} s"),
        );
    }
    let transient = c.non_negative(
        "simulation.transient",
        s.transient.unwrap_or(DEFAULT_TRANSIENT_S),
    )?;
    let intervals = transient / output_dt;
    if (intervals - intervals.round()).abs() > 1e-6 {
        return c.fail(
            "simulation.transient",
            format!(
                "must be a whole multiple of simulation.output_dt = {output_dt} s, got {transient} s"
            ),
        );
    }
    Ok(SimulationSpec {
        duration,
        transient,
        dt,
        output_dt,
    })
}

/// The state vector's room for the aerodynamic states ([`coupled::AERO_ELEMENTS`] blade
/// elements) against the rotor's elements, for each of `model.aero`'s options that has them.
fn aero_states_fit(c: &Checker, aero: &AeroFile, rotor: &Rotor) -> Result<(), ScenarioError> {
    let elements = rotor.num_blades * rotor.elements.len();
    let options = [
        ("model.aero.dynamic_inflow", aero.dynamic_inflow),
        ("model.aero.unsteady_airfoil", aero.unsteady_airfoil),
    ];
    match options.iter().find(|(_, on)| *on) {
        Some((field, _)) if elements > coupled::AERO_ELEMENTS => c.fail(
            field,
            format!(
                "the rotor has {elements} blade elements ({} blades × {}); the state has \
                 room for the aerodynamic states of {}",
                rotor.num_blades,
                rotor.elements.len(),
                coupled::AERO_ELEMENTS
            ),
        ),
        _ => Ok(()),
    }
}

/// The unsteady coefficients file beside the turbine file (`model.aero.unsteady_airfoil`).
const UNSTEADY_AIRFOIL_FILE: &str = "airfoils_unsteady.toml";

/// The HGM airfoil of each of the rotor's polars from [`UNSTEADY_AIRFOIL_FILE`] (a table per
/// polar name; `None` for a polar the file has no table for).
fn unsteady_airfoils(
    c: &Checker,
    rotor: &Rotor,
    turbine_file: &Path,
) -> Result<Vec<Option<HgmAirfoil>>, ScenarioError> {
    let path = turbine_file
        .parent()
        .unwrap_or(Path::new("."))
        .join(UNSTEADY_AIRFOIL_FILE);
    let field = "model.aero.unsteady_airfoil";
    let text = std::fs::read_to_string(&path).or_else(|e| {
        c.fail(
            field,
            format!("needs the unsteady coefficients {}: {e}", path.display()),
        )
    })?;
    let table: BTreeMap<String, UnsteadyCoefficients> = toml::from_str(&text)
        .map_err(|e| ScenarioError::field(&path, field, format!("syntax error: {e}")))?;
    rotor
        .polars
        .iter()
        .map(|polar| {
            table
                .get(&polar.name)
                .map(|coefficients| {
                    HgmAirfoil::new(polar, *coefficients)
                        .map_err(|e| ScenarioError::field(&path, &polar.name, e))
                })
                .transpose()
        })
        .collect()
}

fn initial(c: &Checker, i: &InitialFile) -> Result<InitialSpec, ScenarioError> {
    let mut platform = i.platform;
    for (k, q) in platform.iter_mut().enumerate().skip(3) {
        *q = c
            .within(&format!("initial.platform[{k}]"), *q, -60.0, 60.0, "deg")?
            .to_radians();
    }
    Ok(InitialSpec {
        mode: i.mode,
        rotor_speed: c.within("initial.rotor_speed", i.rotor_speed, 0.0, 100.0, "rpm")?
            * std::f64::consts::PI
            / 30.0,
        pitch: c
            .within("initial.pitch", i.pitch, -10.0, 90.0, "deg")?
            .to_radians(),
        platform,
    })
}

pub(super) fn environment(c: &Checker, e: &EnvironmentFile) -> Result<Environment, ScenarioError> {
    Ok(Environment {
        gravity: c.positive("environment.gravity", e.gravity)?,
        water_density: c.positive("environment.water_density", e.water_density)?,
        air_density: c.positive("environment.air_density", e.air_density)?,
        water_depth: c.positive("environment.water_depth", e.water_depth)?,
    })
}

fn wind(
    c: &Checker,
    w: &WindFile,
    rotor: &Rotor,
    simulation: &SimulationSpec,
) -> Result<WindSpec, ScenarioError> {
    Ok(WindSpec {
        speed: c.within("wind.speed", w.speed, 0.0, 100.0, "m/s")?,
        ti: c.within("wind.ti", w.ti, 0.0, 1.0, "(fraction, not per cent)")?,
        spectrum: w.spectrum,
        shear_exponent: c.within("wind.shear_exponent", w.shear_exponent, 0.0, 1.0, "")?,
        source: wind::source(c, w, rotor, simulation.total_duration())?,
    })
}

/// The sea state, refused when it cannot exist and with a warning when it is steeper than
/// the design limit ([`steepness`]).
pub(super) fn waves(
    c: &Checker,
    w: &WavesFile,
    env: &Environment,
    warnings: &mut Vec<String>,
) -> Result<WaveSpec, ScenarioError> {
    match w.kind {
        WaveKind::Still => {}
        WaveKind::Regular => {
            c.positive("waves.height", w.height)?;
            c.positive("waves.period", w.period)?;
            regular_steepness(c, w, env)?;
        }
        WaveKind::Jonswap | WaveKind::PiersonMoskowitz => {
            c.positive("waves.hs", w.hs)?;
            c.positive("waves.tp", w.tp)?;
            if w.components == 0 {
                return c.fail(
                    "waves.components",
                    "an irregular sea needs at least one component",
                );
            }
            warnings.extend(significant_steepness(
                c,
                ("waves.hs", "waves.tp"),
                (w.hs, w.tp),
                env,
            )?);
        }
    }
    if let Some(g) = w.gamma {
        // DNV-RP-C205 §3.5.5: γ between 1 (Pierson–Moskowitz) and about 7.
        c.within("waves.gamma", g, 1.0, 7.0, "")?;
    }
    Ok(WaveSpec {
        kind: w.kind,
        height: w.height,
        period: w.period,
        hs: w.hs,
        tp: w.tp,
        gamma: w.gamma,
        direction: w.direction.to_radians(),
        components: w.components,
    })
}

/// Refuses a regular wave past Miche's breaking limit.
fn regular_steepness(c: &Checker, w: &WavesFile, env: &Environment) -> Result<(), ScenarioError> {
    let (s, limit) = steepness::regular_steepness(w.height, w.period, env.water_depth, env.gravity);
    if s > limit {
        return c.fail(
            "waves.height",
            format!(
                "with waves.period = {} s the wave's steepness H/L = {s:.4} is past the breaking \
                 limit {limit:.4} (Miche: (1/7) tanh(kd) at depth {} m): no such wave exists",
                w.period, env.water_depth
            ),
        );
    }
    Ok(())
}

/// Refuses an irregular sea whose significant steepness is past breaking; the warning when it
/// is past the DNV-RP-C205 design steepness. `fields` name the sea's Hs and Tp in the file
/// (`waves.hs`, `waves.tp`, or a scatter bin's).
pub(super) fn significant_steepness(
    c: &Checker,
    (hs_field, tp_field): (&str, &str),
    (hs, tp): (f64, f64),
    env: &Environment,
) -> Result<Option<String>, ScenarioError> {
    let s = steepness::significant_steepness(hs, tp, env.gravity);
    let sea = format!("{hs_field} = {hs} m with {tp_field} = {tp} s");
    if s > steepness::BREAKING_STEEPNESS {
        return c.fail(
            hs_field,
            format!(
                "{sea}: the significant steepness 2π Hs/(g Tp²) = {s:.3} is past the breaking \
                 limit 1/7 = {:.3}: no such sea exists",
                steepness::BREAKING_STEEPNESS
            ),
        );
    }
    let design = steepness::design_steepness(tp);
    Ok((s > design).then(|| {
        format!(
            "{}: field `{hs_field}`, `{tp_field}`: {sea}: the significant steepness 1/{:.1} is \
             past the DNV-RP-C205 §3.5.5.4 design limit 1/{:.1} at this Tp; the sea is kept",
            c.sources.file_of(hs_field).display(),
            1.0 / s,
            1.0 / design
        )
    }))
}

fn current(c: &Checker, w: &CurrentFile) -> Result<Current, ScenarioError> {
    let speed = c.non_negative("current.speed", w.speed)?;
    let profile = match w.profile {
        ProfileName::Uniform => CurrentProfile::Uniform,
        ProfileName::PowerLaw => CurrentProfile::PowerLaw {
            exponent: c.positive("current.exponent", w.exponent)?,
        },
    };
    Ok(Current {
        speed,
        direction: w.direction.to_radians(),
        profile,
    })
}
