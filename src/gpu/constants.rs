//! Every number the host and the kernels share, defined once in Rust: [`table`] lists them
//! and [`wgsl`] declares them as a block of WGSL `const`s which
//! [`shader_source`](crate::gpu::shader_source) puts at the head of every kernel, so no
//! shader declares one by hand (tests/gpu_layout.rs proves that, the block's values and every
//! global's binding).
//!
//! The table holds the status, flag and cause codes of src/gpu/layout.rs, the bind groups and
//! bindings below, the kernel's channel capacity and the column of every fixed channel
//! (`CH_<name>`, from [`Fixed`]), the number of the coupled model's mechanical states, the BEM
//! constants of src/model/bem.rs, and the π multiples and unit conversions the kernels use,
//! in f32.
//!
//! Bindings follow one scheme: group [`MODEL_GROUP`] the model (read-only, shared by all
//! realisations), [`IO_GROUP`] the kernel's I/O and scratch, [`ENVIRONMENT_GROUP`] the
//! realisations' environment (seas, wind). The WGSL global `name` sits at
//! `@binding(NAME_BINDING)`, except the input and output arrays of the standalone kernels,
//! at [`INPUT_BINDING`] and [`OUTPUT_BINDING`].

use crate::channels::{BLADE_CHANNELS, FIXED_CHANNELS, Fixed, TOWER_CHANNELS};
use crate::gpu::layout::{
    BEM_AXIAL_DRAG, BEM_DYNAMIC_INFLOW, BEM_HUB_LOSS, BEM_SKEWED_WAKE, BEM_SWIRL,
    BEM_TANGENTIAL_DRAG, BEM_TIP_LOSS, BEM_TOWER_POTENTIAL, BEM_TOWER_SHADOW, BEM_UNSTEADY_AIRFOIL,
    CONTROLLER_CONSTANT_POWER, CONTROLLER_CONSTANT_TORQUE, LINE_INVALID_GEOMETRY,
    LINE_NOT_CONVERGED, LINE_OK, NO_FIELD, NO_POLAR, SIM_CAUSE_FIELD_WINDOW, SIM_CAUSE_HEAVE,
    SIM_CAUSE_MOORING, SIM_CAUSE_NONE, SIM_CAUSE_NOT_FINITE, SIM_CAUSE_PITCH, SIM_CAUSE_ROLL,
    SIM_CAUSE_ROTOR_SPEED, SIM_CAUSE_SINGULAR, SIM_DIVERGED, SIM_DONE, SIM_NOT_KEPT, SIM_PHASE_K1,
    SIM_PHASE_SAMPLE, SIM_RUNNING,
};
use crate::model::bem::{
    AXIAL_INDUCTION_RANGE, PHI_EPSILON, TANGENTIAL_INDUCTION_RANGE, WARM_HALF_WIDTHS,
};
use crate::model::coupled::{
    AIRFOIL, BLADE, BLADE_RATE, ELEMENT_STATES, MECHANICAL_LEN, SYSTEM_DOFS,
};
use crate::model::dynamic_inflow::{MAX_DISC_INDUCTION, MAX_TAU1, MIN_DISC_SPEED, OYE_COUPLING};
use crate::model::rk4::{PHI_SERIES, PHI_TERMS};
use crate::model::skew::PITT_PETERS;
use crate::model::structure::blade::{BLADE_COORDINATES, BLADE_MODES, MAX_BLADES};
use crate::model::tower_influence::{FAR_CLEARANCE, MAX_SHADOW_DEFICIT, NEAR_CLEARANCE};
use crate::model::unsteady_airfoil::{MAX_TU_OMEGA, MIN_SPEED, TU_RANGE};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};

/// The bind group of the model: read-only, shared by all realisations.
pub const MODEL_GROUP: u32 = 0;
/// The bind group of a kernel's inputs, outputs and scratch.
pub const IO_GROUP: u32 = 1;
/// The bind group of the realisations' environment: seas and wind records.
pub const ENVIRONMENT_GROUP: u32 = 2;

/// [`MODEL_GROUP`]: `bem`, the rotor's `BemParams`.
pub const BEM_BINDING: u32 = 0;
/// [`MODEL_GROUP`]: `elements`, the blade elements.
pub const ELEMENTS_BINDING: u32 = 1;
/// [`MODEL_GROUP`]: `polars`, the polar heads.
pub const POLARS_BINDING: u32 = 2;
/// [`MODEL_GROUP`]: `polar_rows`, the polars' rows.
pub const POLAR_ROWS_BINDING: u32 = 3;
/// [`MODEL_GROUP`]: `polar_bins`, the polars' segment indices.
pub const POLAR_BINS_BINDING: u32 = 4;
/// [`MODEL_GROUP`]: `morison`, the `MorisonParams`.
pub const MORISON_BINDING: u32 = 5;
/// [`MODEL_GROUP`]: `strips`, the Morison strips.
pub const STRIPS_BINDING: u32 = 6;
/// [`MODEL_GROUP`]: `mooring`, the mooring's `Params`.
pub const MOORING_BINDING: u32 = 7;
/// [`MODEL_GROUP`]: `lines`, the mooring lines.
pub const LINES_BINDING: u32 = 8;
/// [`MODEL_GROUP`]: `hydrostatics`, the `HydrostaticsParams`.
pub const HYDROSTATICS_BINDING: u32 = 9;
/// [`MODEL_GROUP`]: `spar_sections`, the spar's sections.
pub const SPAR_SECTIONS_BINDING: u32 = 10;
/// [`MODEL_GROUP`]: `controller`, the `ControllerGpu`.
pub const CONTROLLER_BINDING: u32 = 11;
/// [`MODEL_GROUP`]: `sim`, the ensemble kernel's `SimParams`.
pub const SIM_BINDING: u32 = 12;
/// [`MODEL_GROUP`]: `fatigue_channels`, the columns of the fatigue channels.
pub const FATIGUE_CHANNELS_BINDING: u32 = 13;
/// [`MODEL_GROUP`]: `tower_stations`, the tower the blades pass (`src/gpu/bem.rs`
/// `tower_stations`).
pub const TOWER_STATIONS_BINDING: u32 = 14;

/// [`IO_GROUP`]: a standalone kernel's inputs, one per invocation.
pub const INPUT_BINDING: u32 = 0;
/// [`IO_GROUP`]: a standalone kernel's outputs, one per input.
pub const OUTPUT_BINDING: u32 = 1;
/// [`IO_GROUP`]: `element_out`, the standalone BEM kernel's element solutions.
pub const ELEMENT_OUT_BINDING: u32 = 2;
/// [`IO_GROUP`]: `states`, the ensemble's `SimState`s.
pub const STATES_BINDING: u32 = 0;
/// [`IO_GROUP`]: `stats`, the ensemble's running statistics.
pub const STATS_BINDING: u32 = 1;
/// [`IO_GROUP`]: `turning`, the ensemble's turning points.
pub const TURNING_BINDING: u32 = 2;
/// [`IO_GROUP`]: `turning_meta`, the turning-point buffers' counts and flags.
pub const TURNING_META_BINDING: u32 = 3;
/// [`IO_GROUP`]: `series`, the kept realisations' samples.
pub const SERIES_BINDING: u32 = 4;
/// [`IO_GROUP`]: `line_out`, the mooring solutions (scratch and warm start).
pub const LINE_OUT_BINDING: u32 = 8;
/// [`IO_GROUP`]: `bem_phi`, every element's inflow angle (the BEM's warm start).
pub const BEM_PHI_BINDING: u32 = 9;
/// [`IO_GROUP`]: `aero`, the aerodynamic states (the dynamic-inflow filter's, the HGM unsteady
/// airfoil's) and their RK4 sums per element (`shaders/bem.wgsl`; one unused value with both
/// options off).
pub const AERO_BINDING: u32 = 10;

/// The blocks per element in `aero` of each aerodynamic option on: the state (the filter's
/// W_red, W; the airfoil's x₁..x₄), the RK4 stages' weighted sum and the last stage's
/// derivative of it, the evaluation's input to the derivative (W_qs; α and W).
pub const AERO_BLOCKS: usize = 4;

/// [`ENVIRONMENT_GROUP`]: `seas`, one `SeaGpu` per realisation.
pub const SEAS_BINDING: u32 = 0;
/// [`ENVIRONMENT_GROUP`]: `wave_components`, the seas' components.
pub const WAVE_COMPONENTS_BINDING: u32 = 1;
/// [`ENVIRONMENT_GROUP`]: `winds`, one `WindGpu` per realisation.
pub const WINDS_BINDING: u32 = 2;
/// [`ENVIRONMENT_GROUP`]: `wind_samples`, the wind records' samples.
pub const WIND_SAMPLES_BINDING: u32 = 3;
/// [`ENVIRONMENT_GROUP`]: `fields`, one `FieldGpu` per realisation.
pub const FIELDS_BINDING: u32 = 4;
/// [`ENVIRONMENT_GROUP`]: `field_samples`, the fields' loaded chunks.
pub const FIELD_SAMPLES_BINDING: u32 = 5;

/// Invocations per workgroup of every standalone kernel (`@workgroup_size` of
/// `shaders/kernels/*.wgsl` but the ensemble's).
pub const KERNEL_WORKGROUP_SIZE: u32 = 64;

/// Mooring lines the ensemble kernel can hold.
pub const MAX_LINES: usize = 9;
/// Channels the ensemble kernel can hold: the fixed ones, a fairlead and an anchor tension
/// per line, the flexible tower's and the flexible blades'.
pub const MAX_CHANNELS: usize =
    FIXED_CHANNELS + 2 * MAX_LINES + TOWER_CHANNELS.len() + BLADE_CHANNELS.len();

/// The flexible tower's channels ([`TOWER_CHANNELS`]), before the blades' in a kernel's row.
pub const TOWER_CHANNEL_COUNT: usize = TOWER_CHANNELS.len();

/// rad → deg, as `f64::to_degrees`.
const RAD_TO_DEG: f64 = 180.0 / PI;
/// rad/s → rpm.
const RAD_S_TO_RPM: f64 = 30.0 / PI;
/// 2π.
const TWO_PI: f64 = TAU;
/// The f32 machine epsilon (the kernels' precision).
const F32_EPSILON: f32 = f32::EPSILON;

/// A shared constant's WGSL value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// `u32`.
    U32(u32),
    /// `f32` (from the CPU's f64, the nearest f32).
    F32(f32),
    /// `array<f32, N>`.
    F32Array(Vec<f32>),
}

impl From<u32> for Value {
    fn from(v: u32) -> Self {
        Self::U32(v)
    }
}

impl From<usize> for Value {
    fn from(v: usize) -> Self {
        Self::U32(u32::try_from(v).expect("a shared count or index fits a u32"))
    }
}

impl From<f32> for Value {
    fn from(v: f32) -> Self {
        Self::F32(v)
    }
}

impl From<f64> for Value {
    fn from(v: f64) -> Self {
        Self::F32(v as f32)
    }
}

impl<const N: usize> From<[f64; N]> for Value {
    fn from(v: [f64; N]) -> Self {
        Self::F32Array(v.iter().map(|&x| x as f32).collect())
    }
}

impl From<(f64, f64)> for Value {
    fn from((lo, hi): (f64, f64)) -> Self {
        Self::from([lo, hi])
    }
}

/// An f32 as a WGSL literal: Rust's shortest representation that reads back as the same
/// f32, with WGSL's `f` suffix, so naga parses exactly this value.
fn f32_literal(v: f32) -> String {
    format!("{v:?}f")
}

/// One entry of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Constant {
    /// The name, the same in Rust and WGSL (`CH_<name>` for a channel's column).
    pub name: String,
    /// The value.
    pub value: Value,
}

impl Constant {
    fn new(name: impl Into<String>, value: impl Into<Value>) -> Self {
        Self {
            name: name.into(),
            value: value.into(),
        }
    }

    /// The WGSL declaration `const NAME: T = value;`.
    pub fn wgsl(&self) -> String {
        let name = &self.name;
        match &self.value {
            Value::U32(v) => format!("const {name}: u32 = {v}u;"),
            Value::F32(v) => format!("const {name}: f32 = {};", f32_literal(*v)),
            Value::F32Array(v) => {
                let items: Vec<String> = v.iter().map(|&x| f32_literal(x)).collect();
                format!(
                    "const {name} = array<f32, {}>({});",
                    v.len(),
                    items.join(", ")
                )
            }
        }
    }
}

/// Entries named after the Rust constants that hold them.
macro_rules! entries {
    ($($name:ident),* $(,)?) => {
        vec![$(Constant::new(stringify!($name), $name)),*]
    };
}

/// Every constant the host and the kernels share, the kernels' [`wgsl`] block made from it.
pub fn table() -> Vec<Constant> {
    let mut table = entries![
        // Status, flag and cause codes (src/gpu/layout.rs).
        LINE_OK,
        LINE_NOT_CONVERGED,
        LINE_INVALID_GEOMETRY,
        BEM_TIP_LOSS,
        BEM_HUB_LOSS,
        BEM_SWIRL,
        BEM_AXIAL_DRAG,
        BEM_TANGENTIAL_DRAG,
        BEM_SKEWED_WAKE,
        BEM_TOWER_POTENTIAL,
        BEM_TOWER_SHADOW,
        BEM_DYNAMIC_INFLOW,
        BEM_UNSTEADY_AIRFOIL,
        SIM_RUNNING,
        SIM_DONE,
        SIM_DIVERGED,
        SIM_NOT_KEPT,
        SIM_PHASE_SAMPLE,
        SIM_PHASE_K1,
        SIM_CAUSE_NONE,
        SIM_CAUSE_NOT_FINITE,
        SIM_CAUSE_ROLL,
        SIM_CAUSE_PITCH,
        SIM_CAUSE_HEAVE,
        SIM_CAUSE_ROTOR_SPEED,
        SIM_CAUSE_MOORING,
        SIM_CAUSE_SINGULAR,
        SIM_CAUSE_FIELD_WINDOW,
        NO_FIELD,
        NO_POLAR,
        CONTROLLER_CONSTANT_POWER,
        CONTROLLER_CONSTANT_TORQUE,
        // Bind groups and bindings.
        MODEL_GROUP,
        IO_GROUP,
        ENVIRONMENT_GROUP,
        BEM_BINDING,
        ELEMENTS_BINDING,
        POLARS_BINDING,
        POLAR_ROWS_BINDING,
        POLAR_BINS_BINDING,
        MORISON_BINDING,
        STRIPS_BINDING,
        MOORING_BINDING,
        LINES_BINDING,
        HYDROSTATICS_BINDING,
        SPAR_SECTIONS_BINDING,
        CONTROLLER_BINDING,
        SIM_BINDING,
        FATIGUE_CHANNELS_BINDING,
        TOWER_STATIONS_BINDING,
        INPUT_BINDING,
        OUTPUT_BINDING,
        ELEMENT_OUT_BINDING,
        STATES_BINDING,
        STATS_BINDING,
        TURNING_BINDING,
        TURNING_META_BINDING,
        SERIES_BINDING,
        LINE_OUT_BINDING,
        BEM_PHI_BINDING,
        AERO_BINDING,
        SEAS_BINDING,
        WAVE_COMPONENTS_BINDING,
        WINDS_BINDING,
        WIND_SAMPLES_BINDING,
        FIELDS_BINDING,
        FIELD_SAMPLES_BINDING,
        KERNEL_WORKGROUP_SIZE,
        // Output channels (src/channels.rs).
        FIXED_CHANNELS,
        MAX_CHANNELS,
        TOWER_CHANNEL_COUNT,
        // The coupled model's mechanical states (the GPU's state) and its solved DOFs
        // (src/model/coupled.rs).
        MECHANICAL_LEN,
        SYSTEM_DOFS,
        BLADE,
        BLADE_RATE,
        BLADE_MODES,
        MAX_BLADES,
        BLADE_COORDINATES,
        ELEMENT_STATES,
        AIRFOIL,
        AERO_BLOCKS,
        // BEM (src/model/bem.rs).
        PHI_EPSILON,
        WARM_HALF_WIDTHS,
        AXIAL_INDUCTION_RANGE,
        TANGENTIAL_INDUCTION_RANGE,
        // Dynamic inflow (src/model/dynamic_inflow.rs).
        OYE_COUPLING,
        MAX_DISC_INDUCTION,
        MIN_DISC_SPEED,
        MAX_TAU1,
        // Unsteady airfoil (src/model/unsteady_airfoil.rs).
        TU_RANGE,
        MIN_SPEED,
        MAX_TU_OMEGA,
        // Exponential step of the HGM states (src/model/rk4.rs).
        PHI_SERIES,
        PHI_TERMS,
        // Skewed wake (src/model/skew.rs).
        PITT_PETERS,
        // Tower influence (src/model/tower_influence.rs).
        FAR_CLEARANCE,
        NEAR_CLEARANCE,
        MAX_SHADOW_DEFICIT,
        // π, precision and units, f32.
        PI,
        TWO_PI,
        FRAC_PI_2,
        FRAC_PI_4,
        F32_EPSILON,
        RAD_TO_DEG,
        RAD_S_TO_RPM,
    ];
    table.extend(
        Fixed::ALL
            .iter()
            .map(|c| Constant::new(format!("CH_{}", c.name()), c.index())),
    );
    table
}

/// The WGSL declarations of [`table`], one a line.
pub fn wgsl() -> String {
    let mut block = String::from(
        "// Generated from src/gpu/constants.rs `table` (shared with the host): not declared \
         by hand.\n",
    );
    for c in table() {
        block.push_str(&c.wgsl());
        block.push('\n');
    }
    block
}
