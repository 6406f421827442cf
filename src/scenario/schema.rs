//! The scenario file format, exactly as written in TOML (serde). Validation and the conversion
//! to model parameters (SI units, radians) live in [`super::build`]; scenarios/README.md
//! documents every field with its unit.

use serde::Deserialize;

/// A scenario file (`scenarios/*.toml`), after its data files were read into
/// `turbine`, `platform` and `mooring`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Root seed of every random stream.
    pub seed: u64,
    /// Time stepping.
    pub simulation: SimulationFile,
    /// Initial conditions.
    pub initial: InitialFile,
    /// Model switches.
    pub model: ModelFile,
    /// Gravity, densities, depth.
    pub environment: EnvironmentFile,
    /// Wind.
    pub wind: WindFile,
    /// Waves.
    pub waves: WavesFile,
    /// Current.
    pub current: CurrentFile,
    /// Turbine data file contents.
    pub turbine: TurbineFile,
    /// Platform data file contents.
    pub platform: PlatformFile,
    /// Mooring data file contents.
    pub mooring: MooringFile,
    /// Ensemble study (optional): Monte-Carlo inputs or a scatter diagram.
    #[serde(default)]
    pub ensemble: Option<EnsembleFile>,
}

/// `[ensemble]`: either Monte-Carlo (`realisations` and distributions of the inputs) or a
/// scatter diagram (`bins` with `seeds_per_bin`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnsembleFile {
    /// Monte-Carlo: number of realisations.
    pub realisations: Option<u64>,
    /// Mean hub-height wind speed, m/s.
    pub wind_speed: Option<DistributionFile>,
    /// Turbulence intensity.
    pub ti: Option<TurbulenceFile>,
    /// Significant wave height given the wind speed, m.
    pub hs: Option<ConditionalFile>,
    /// Peak period given Hs, s.
    pub tp: Option<ConditionalFile>,
    /// Wave direction, deg.
    pub wave_direction: Option<DistributionFile>,
    /// Current speed, m/s.
    pub current_speed: Option<DistributionFile>,
    /// Scatter diagram: seeds per bin.
    pub seeds_per_bin: Option<u64>,
    /// Scatter diagram: the bins.
    pub bins: Option<Vec<BinFile>>,
}

/// A distribution of one input.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(tag = "distribution", rename_all = "snake_case", deny_unknown_fields)]
pub enum DistributionFile {
    /// Always `value`.
    Fixed {
        /// The value.
        value: f64,
    },
    /// Uniform on [min, max).
    Uniform {
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
    },
    /// Weibull with scale and shape, truncated to [min, max] by redrawing.
    Weibull {
        /// Scale A.
        scale: f64,
        /// Shape k.
        shape: f64,
        /// Lower cut (e.g. cut-in).
        min: f64,
        /// Upper cut (e.g. cut-out).
        max: f64,
    },
    /// Lognormal with median and log-standard deviation σ.
    Lognormal {
        /// Median exp(μ).
        median: f64,
        /// σ of ln x.
        sigma: f64,
    },
}

/// Turbulence intensity: fixed, lognormal, or the IEC 61400-1 normal turbulence model.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "distribution", rename_all = "snake_case", deny_unknown_fields)]
pub enum TurbulenceFile {
    /// Always `value`.
    Fixed {
        /// TI.
        value: f64,
    },
    /// Lognormal TI.
    Lognormal {
        /// Median TI.
        median: f64,
        /// σ of ln TI.
        sigma: f64,
    },
    /// IEC 61400-1 NTM: σ₁ = I_ref (0.75 V + 5.6), TI = σ₁ / V.
    Iec {
        /// Turbulence class A, B or C.
        class: String,
    },
}

/// A lognormal input whose median depends on another input x: `polynomial` medians
/// c₀ + c₁x + c₂x² …, `power` medians c₀ x^c₁.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConditionalFile {
    /// `"polynomial"` or `"power"`.
    pub median: String,
    /// The median's coefficients.
    pub coefficients: Vec<f64>,
    /// σ of ln x.
    pub sigma: f64,
}

/// One scatter-diagram bin.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BinFile {
    /// Mean wind speed, m/s.
    pub wind_speed: f64,
    /// Significant wave height, m.
    pub hs: f64,
    /// Peak period, s.
    pub tp: f64,
    /// Probability of occurrence.
    pub probability: f64,
}

/// `[simulation]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationFile {
    /// s, analysis window
    pub duration: f64,
    /// s, simulated before the window and discarded from its statistics
    #[serde(default)]
    pub transient: Option<f64>,
    /// s
    pub dt: f64,
    /// s
    pub output_dt: f64,
}

/// `[initial]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialFile {
    /// Where a run starts: the trimmed operating point or the values below.
    #[serde(default)]
    pub mode: InitialMode,
    /// Rotor speed, rpm.
    pub rotor_speed: f64,
    /// Collective blade pitch, deg.
    pub pitch: f64,
    /// Platform surge, sway, heave (m), roll, pitch, yaw (deg).
    pub platform: [f64; 6],
}

/// `initial.mode`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InitialMode {
    /// The steady operating point at the mean wind ([`crate::model::trim`]); the explicit
    /// values are ignored.
    #[default]
    Trim,
    /// The explicit `rotor_speed`, `pitch` and `platform` (free decays).
    Given,
}

/// `[model]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// Include the rotor's gyroscopic moment.
    pub gyroscopic: bool,
    /// `[model.aero]`: BEM options; absent, the defaults below.
    #[serde(default)]
    pub aero: AeroFile,
    /// `[model.dofs]`: the flexible structure's DOFs; absent, all off (the rigid model).
    #[serde(default)]
    pub dofs: DofsFile,
    /// Which tower of the structure file stands on the platform, overriding the turbine
    /// file's `[structure] tower` (`"tower_onshore"` for the land-based turbine).
    #[serde(default)]
    pub tower: Option<String>,
}

/// `[model.dofs]`: which flexible-structure DOFs the coupled model carries (ElastoDyn's
/// TwFADOF1/2, TwSSDOF1/2, FlapDOF1/2, EdgeDOF, DrTrDOF). All off by default for now: the
/// verified numbers are the rigid model's (the tower and the drivetrain run on the CPU and the
/// GPU; the blades' flap 1, flap 2 and edge 1, each switch for all blades, on the CPU only:
/// `backend = "gpu"` refuses them and `auto` runs the CPU).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DofsFile {
    /// The platform's six DOFs (ElastoDyn's PtfmSgDOF … PtfmYDOF, switched together); off,
    /// the tower base is held at its undisplaced position, as a land-based turbine's.
    #[serde(default = "DofsFile::default_platform")]
    pub platform: bool,
    /// Tower fore-aft mode 1 (TwFADOF1).
    #[serde(default)]
    pub tower_fa1: bool,
    /// Tower fore-aft mode 2 (TwFADOF2).
    #[serde(default)]
    pub tower_fa2: bool,
    /// Tower side-to-side mode 1 (TwSSDOF1).
    #[serde(default)]
    pub tower_ss1: bool,
    /// Tower side-to-side mode 2 (TwSSDOF2).
    #[serde(default)]
    pub tower_ss2: bool,
    /// Blade flap mode 1 (FlapDOF1).
    #[serde(default)]
    pub flap1: bool,
    /// Blade flap mode 2 (FlapDOF2).
    #[serde(default)]
    pub flap2: bool,
    /// Blade edge mode 1 (EdgeDOF).
    #[serde(default)]
    pub edge1: bool,
    /// Drivetrain torsion (DrTrDOF).
    #[serde(default)]
    pub drivetrain: bool,
}

impl DofsFile {
    fn default_platform() -> bool {
        true
    }
}

impl Default for DofsFile {
    fn default() -> Self {
        Self {
            platform: Self::default_platform(),
            tower_fa1: false,
            tower_fa2: false,
            tower_ss1: false,
            tower_ss2: false,
            flap1: false,
            flap2: false,
            edge1: false,
            drivetrain: false,
        }
    }
}

/// `[model.aero]`: the BEM options of AeroDyn 15's "Blade-Element/Momentum Theory Options".
/// The defaults are AeroDyn 15's for OC3 (OpenFAST r-test
/// `5MW_OC3Spar_DLL_WTurb_WavesIrr/NRELOffshrBsline5MW_OC3Hywind_AeroDyn15.dat`:
/// `AIDrag = TIDrag = False`). Tip and hub loss and swirl are the turbine file's
/// `[rotor]` `tip_loss`, `hub_loss`, `tangential_induction`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroFile {
    /// Drag in the axial induction (AeroDyn 15 `AIDrag`).
    #[serde(default)]
    pub drag_in_axial_induction: bool,
    /// Drag in the tangential induction (AeroDyn 15 `TIDrag`).
    #[serde(default)]
    pub drag_in_tangential_induction: bool,
    /// Pitt–Peters skewed-wake correction of the axial induction (AeroDyn 15 `SkewMod = 2`,
    /// the OC3 deck's choice, so on by default).
    #[serde(default = "AeroFile::on")]
    pub skewed_wake: bool,
    /// Øye's dynamic inflow: the induced velocities of each blade element lag the
    /// quasi-steady BEM's through Øye's two filters, with τ₁ from the disc-averaged induction
    /// and normal speed (AeroDyn 15 `WakeMod = 2` with `DBEMT_Mod = 2`;
    /// [`crate::model::dynamic_inflow`]). The OC3 deck runs the quasi-steady BEM (OpenFAST
    /// r-test @ 779b704303e1c840a4e441bf83cd0758675148a2,
    /// `glue-codes/openfast/5MW_OC3Spar_DLL_WTurb_WavesIrr/NRELOffshrBsline5MW_OC3Hywind_AeroDyn15.dat`:
    /// "1 WakeMod ... {0=none, 1=BEMT, 2=DBEMT, 3=OLAF}", its unused `DBEMT_Mod = 2`), so
    /// off by default, which also keeps the verified numbers.
    #[serde(default)]
    pub dynamic_inflow: bool,
    /// The HGM dynamic-stall model on each blade element (AeroDyn 15 `AFAeroMod = 2` with
    /// `UAMod = 4`; [`crate::model::unsteady_airfoil`] says why this variant), its unsteady
    /// coefficients read from `airfoils_unsteady.toml` beside the turbine file, one table
    /// per polar (a polar without one keeps its static coefficients). The OC3 deck has
    /// `AFAeroMod = 2` with `UAMod = 3` (Minnema/Pierce, discrete-time; same r-test file:
    /// "2 AFAeroMod", "3 UAMod"); on by default as the deck has it (its states' exponential
    /// step, [`crate::model::rk4::step_from_exponential`], runs at the default dt).
    #[serde(default = "AeroFile::on")]
    pub unsteady_airfoil: bool,
    /// Potential flow around the tower in the blade elements' inflow (AeroDyn 15
    /// `TwrPotent = 1`; [`crate::model::tower_influence`]). The OC3 deck has `TwrPotent = 1`
    /// (OpenFAST r-test @ 779b704303e1c840a4e441bf83cd0758675148a2,
    /// `glue-codes/openfast/5MW_OC3Spar_DLL_WTurb_WavesIrr/NRELOffshrBsline5MW_OC3Hywind_AeroDyn15.dat`:
    /// "1 TwrPotent ... {0=none, 1=baseline potential flow, 2=potential flow with Bak
    /// correction}"), so on by default.
    #[serde(default = "AeroFile::on")]
    pub tower_potential: bool,
    /// Powles' downwind tower shadow in the blade elements' inflow (AeroDyn 15
    /// `TwrShadow = 1`). The same OC3 deck has `TwrShadow = 0` ("0 TwrShadow ... {0=none,
    /// 1=Powles model, 2=Eames model}"); for its upwind rotor the shadow changes nothing.
    #[serde(default)]
    pub tower_shadow: bool,
    /// The tower's drag coefficient in the Powles shadow, at every station (AeroDyn 15's
    /// `TwrCd` per tower node: 1.0 at all eleven in the same OC3 deck).
    #[serde(default = "AeroFile::default_tower_drag_coefficient")]
    pub tower_drag_coefficient: f64,
}

impl AeroFile {
    /// An option the OC3 deck switches on.
    fn on() -> bool {
        true
    }

    /// AeroDyn 15's OC3 `TwrCd`.
    fn default_tower_drag_coefficient() -> f64 {
        1.0
    }
}

impl Default for AeroFile {
    fn default() -> Self {
        Self {
            drag_in_axial_induction: false,
            drag_in_tangential_induction: false,
            skewed_wake: Self::on(),
            dynamic_inflow: false,
            unsteady_airfoil: Self::on(),
            tower_potential: Self::on(),
            tower_shadow: false,
            tower_drag_coefficient: Self::default_tower_drag_coefficient(),
        }
    }
}

/// `[environment]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentFile {
    /// m/s²
    pub gravity: f64,
    /// kg/m³
    pub water_density: f64,
    /// kg/m³
    pub air_density: f64,
    /// m
    pub water_depth: f64,
}

/// Turbulence spectrum names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpectrumName {
    /// IEC 61400-1 Kaimal.
    Kaimal,
    /// von Kármán.
    VonKarman,
}

/// `[wind]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindFile {
    /// Hub-height mean speed, m/s.
    pub speed: f64,
    /// Turbulence intensity (0 = steady).
    pub ti: f64,
    /// Turbulence spectrum.
    pub spectrum: SpectrumName,
    /// Power-law shear exponent.
    pub shear_exponent: f64,
    /// What the rotor samples (absent: the hub-point series).
    #[serde(default)]
    pub kind: WindKind,
    /// The TurbSim .bts file of `kind = "turbsim"`, relative to the scenario file.
    #[serde(default)]
    pub file: Option<String>,
    /// `[wind.grid]`: the generated field's grid (`kind = "field"`); absent, the NREL 5 MW
    /// grid ([`crate::model::wind_field::FieldGrid::nrel5mw`]).
    #[serde(default)]
    pub grid: Option<WindGridFile>,
}

/// What the rotor samples (`wind.kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WindKind {
    /// The hub-height series over the rotor with the shear profile.
    #[default]
    Hub,
    /// A three-component field generated per realisation.
    Field,
    /// The field of a TurbSim .bts file (`wind.file`).
    Turbsim,
}

/// `[wind.grid]`: each key absent keeps the NREL 5 MW default.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindGridFile {
    /// Points across and up.
    pub points: Option<usize>,
    /// Width and height, m.
    pub extent: Option<f64>,
    /// Time step, s.
    pub dt: Option<f64>,
}

/// Sea-state kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WaveKind {
    /// No waves.
    Still,
    /// One Airy wave.
    Regular,
    /// JONSWAP spectrum.
    Jonswap,
    /// Pierson–Moskowitz spectrum.
    PiersonMoskowitz,
}

/// `[waves]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WavesFile {
    /// Sea-state kind.
    pub kind: WaveKind,
    /// Regular wave height, m.
    pub height: f64,
    /// Regular wave period, s.
    pub period: f64,
    /// Significant wave height, m.
    pub hs: f64,
    /// Peak period, s.
    pub tp: f64,
    /// JONSWAP peak enhancement γ; absent = IEC 61400-3 formula from Tp/√Hs.
    pub gamma: Option<f64>,
    /// Direction of travel, deg.
    pub direction: f64,
    /// Number of irregular components.
    pub components: usize,
}

/// Current profile names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProfileName {
    /// Same speed at every depth.
    Uniform,
    /// Power law over depth.
    PowerLaw,
}

/// `[current]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurrentFile {
    /// Speed at SWL, m/s.
    pub speed: f64,
    /// Direction it flows toward, deg.
    pub direction: f64,
    /// Profile over depth.
    pub profile: ProfileName,
    /// Power-law exponent.
    pub exponent: f64,
}

/// The turbine data file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbineFile {
    /// `[rotor]`.
    pub rotor: RotorFile,
    /// `[controller]`.
    pub controller: ControllerFile,
    /// `[masses]`.
    pub masses: TurbineMassesFile,
    /// `[drivetrain]`.
    pub drivetrain: DrivetrainFile,
    /// `[structure]`: the flexible structure's data, needed by `[model.dofs]`.
    #[serde(default)]
    pub structure: Option<TurbineStructureFile>,
}

/// `[structure]` of the turbine data file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbineStructureFile {
    /// The assumed-mode data file (`structure.toml`), relative to the turbine file.
    pub file: String,
    /// Which of its towers stands on this platform: `"tower_oc3"` or `"tower_onshore"`.
    pub tower: String,
}

/// `[masses]` of the turbine data file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbineMassesFile {
    /// kg, each blade
    pub blade_mass_kg: f64,
    /// kg·m, about the blade root
    pub blade_first_mass_moment_kgm: f64,
    /// kg·m², about the blade root
    pub blade_second_mass_moment_kgm2: f64,
    /// kg
    pub hub_mass_kg: f64,
    /// kg·m², about the shaft
    pub hub_inertia_kgm2: f64,
    /// kg
    pub nacelle_mass_kg: f64,
    /// m
    pub nacelle_cm_downwind_m: f64,
    /// m
    pub nacelle_cm_above_yaw_bearing_m: f64,
    /// kg·m², about the yaw axis
    pub nacelle_yaw_inertia_kgm2: f64,
    /// CSV with `elevation_m, mass_kgpm, diameter_m`, relative to the turbine file.
    pub tower_table: String,
}

/// `[drivetrain]` of the turbine data file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrivetrainFile {
    /// Gearbox ratio (generator speed / rotor speed).
    pub gearbox_ratio: f64,
    /// kg·m², about the high-speed shaft
    pub generator_inertia_kgm2: f64,
    /// %
    pub generator_efficiency_pct: f64,
}

/// Region-3 torque law names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Region3Name {
    /// Rated power.
    ConstantPower,
    /// Rated torque.
    ConstantTorque,
}

/// `[controller]` of the turbine data file (generator side).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct ControllerFile {
    /// rad/s
    pub corner_frequency_radps: f64,
    /// rad/s
    pub cut_in_speed_radps: f64,
    /// rad/s
    pub region2_speed_radps: f64,
    /// rad/s
    pub rated_speed_radps: f64,
    /// N·m/(rad/s)²
    pub region2_gain_Nms2prad2: f64,
    /// %
    pub slip_pct: f64,
    /// W
    pub rated_power_W: f64,
    /// N·m
    pub max_torque_Nm: f64,
    /// N·m/s
    pub max_torque_rate_Nmps: f64,
    /// rad
    pub region3_min_pitch_rad: f64,
    /// Region-3 law.
    pub region3: Region3Name,
    /// rad/s
    pub reference_speed_radps: f64,
    /// s
    pub kp_s: f64,
    /// –
    pub ki: f64,
    /// rad
    pub kk_rad: f64,
    /// rad
    pub min_pitch_rad: f64,
    /// rad
    pub max_pitch_rad: f64,
    /// rad/s
    pub max_pitch_rate_radps: f64,
}

/// `[rotor]` of the turbine data file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorFile {
    /// Number of blades.
    pub num_blades: usize,
    /// m
    pub hub_radius_m: f64,
    /// m
    pub tip_radius_m: f64,
    /// deg
    pub precone_deg: f64,
    /// deg
    pub shaft_tilt_deg: f64,
    /// m
    pub overhang_m: f64,
    /// m
    pub twr2shft_m: f64,
    /// m
    pub tower_top_height_m: f64,
    /// CSV file, relative to the turbine data file.
    pub blade_table: String,
    /// Folder of polar CSV files, relative to the turbine data file.
    pub airfoil_dir: String,
    /// Prandtl tip loss.
    pub tip_loss: bool,
    /// Prandtl hub loss.
    pub hub_loss: bool,
    /// Swirl.
    pub tangential_induction: bool,
}

/// The platform data file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformFile {
    /// `[mass]`.
    pub mass: PlatformMassFile,
    /// `[geometry]`.
    pub geometry: GeometryFile,
    /// `[hydrodynamics]`.
    pub hydrodynamics: HydrodynamicsFile,
    /// `[additional_loads]`.
    pub additional_loads: AdditionalLoadsFile,
}

/// `[mass]` of the platform.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformMassFile {
    /// kg
    pub mass_kg: f64,
    /// m, on the centreline
    pub cm_z_m: f64,
    /// kg·m²
    pub roll_inertia_about_cm_kgm2: f64,
    /// kg·m²
    pub pitch_inertia_about_cm_kgm2: f64,
    /// kg·m²
    pub yaw_inertia_about_centreline_kgm2: f64,
}

/// `[geometry]` of the platform.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryFile {
    /// Station heights, m.
    pub profile_z_m: Vec<f64>,
    /// Station diameters, m.
    pub profile_diameter_m: Vec<f64>,
}

/// `[hydrodynamics]` of the platform.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydrodynamicsFile {
    /// Cd
    pub transverse_drag_coefficient: f64,
    /// Ca
    pub transverse_added_mass_coefficient: f64,
    /// Fraction of the half sphere below the keel.
    pub keel_added_mass_coefficient: f64,
    /// Keel axial Cd.
    pub keel_drag_coefficient: f64,
    /// Strip count.
    pub strips: usize,
}

/// `[additional_loads]` of the platform.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdditionalLoadsFile {
    /// Diagonal damping.
    pub linear_damping: [f64; 6],
    /// Diagonal stiffness.
    pub linear_stiffness: [f64; 6],
}

/// The mooring data file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MooringFile {
    /// `[line_type]`: shared by every line.
    pub line_type: LineTypeFile,
    /// `[[lines]]`.
    pub lines: Vec<LineFile>,
}

/// `[line_type]` of the mooring file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct LineTypeFile {
    /// m
    pub unstretched_length_m: f64,
    /// N/m
    pub weight_in_water_Npm: f64,
    /// N
    pub extensional_stiffness_N: f64,
    /// CB
    pub seabed_friction_coefficient: f64,
}

/// One `[[lines]]` entry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineFile {
    /// Anchor, inertial frame, m.
    pub anchor_m: [f64; 3],
    /// Fairlead, body frame, m.
    pub fairlead_m: [f64; 3],
}
