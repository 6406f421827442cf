//! The GPU path (wgpu, WGSL, f32): one WGSL file per model in `shaders/` mirroring
//! `crate::model` function by function, joined into the ensemble simulation kernel and into a
//! standalone kernel per model (`shaders/kernels/`), all checked against the f64 CPU reference
//! by the parity tests (tests/gpu_parity_*.rs) on the software adapter in CI.
//!
//! - [`context`]: adapter choice and device.
//! - [`layout`]: every CPU↔GPU struct, proven equal to `shaders/common.wgsl` by
//!   tests/gpu_layout.rs.
//! - [`constants`]: every constant and binding the host and the kernels share, defined once
//!   and declared to the kernels by a generated WGSL block.
//! - [`simulation`]: the ensemble runner — every realisation's coupled RK4 simulation with its
//!   outputs reduced on the device.
//! - The load models' data and standalone kernels: [`bem`] (rotor), [`morison`] (strips and
//!   waves), [`catenary`] (mooring), [`hydrostatics`] (buoyancy), [`controller`] (the baseline
//!   controller's step), [`wind`] (the hub-height wind record).

pub mod bem;
pub mod buffers;
pub mod catenary;
pub mod constants;
pub mod context;
pub mod controller;
pub mod hydrostatics;
pub mod layout;
pub mod morison;
pub mod simulation;
mod standalone;
pub mod wind;

pub use context::{AdapterChoice, AdapterDescription, GpuContext, GpuError};

/// `shaders/common.wgsl`: the shared structs and helpers.
pub const COMMON_WGSL: &str = include_str!("../../shaders/common.wgsl");
/// `shaders/catenary.wgsl`: the catenary model functions.
pub const CATENARY_WGSL: &str = include_str!("../../shaders/catenary.wgsl");
/// `shaders/waves.wgsl`: wave kinematics.
pub const WAVES_WGSL: &str = include_str!("../../shaders/waves.wgsl");
/// `shaders/morison.wgsl`: the Morison model functions (needs [`WAVES_WGSL`]).
pub const MORISON_WGSL: &str = include_str!("../../shaders/morison.wgsl");
/// `shaders/airfoil.wgsl`: polar interpolation.
pub const AIRFOIL_WGSL: &str = include_str!("../../shaders/airfoil.wgsl");
/// `shaders/unsteady_airfoil.wgsl`: the HGM unsteady airfoil (needs [`AIRFOIL_WGSL`]).
pub const UNSTEADY_AIRFOIL_WGSL: &str = include_str!("../../shaders/unsteady_airfoil.wgsl");
/// `shaders/dynamic_inflow.wgsl`: Øye's dynamic-inflow filter and its states on the device.
pub const DYNAMIC_INFLOW_WGSL: &str = include_str!("../../shaders/dynamic_inflow.wgsl");
/// `shaders/bem.wgsl`: the BEM model functions (needs [`AIRFOIL_WGSL`],
/// [`DYNAMIC_INFLOW_WGSL`]).
pub const BEM_WGSL: &str = include_str!("../../shaders/bem.wgsl");
/// `shaders/blade.wgsl`: the flexible blades' terms (needs [`BEM_WGSL`]'s blade axes; reads
/// no `sim`, so the standalone BEM kernel takes it too).
pub const BLADE_WGSL: &str = include_str!("../../shaders/blade.wgsl");
/// `shaders/hydrostatics.wgsl`: `buoyancy` and its data (model group).
pub const HYDROSTATICS_WGSL: &str = include_str!("../../shaders/hydrostatics.wgsl");
/// `shaders/controller.wgsl`: `controller_step` and its parameters (model group).
pub const CONTROLLER_WGSL: &str = include_str!("../../shaders/controller.wgsl");
/// `shaders/wind.wgsl`: `hub_speed` and its per-realisation records (environment group).
pub const WIND_WGSL: &str = include_str!("../../shaders/wind.wgsl");
/// `shaders/rigid_body.wgsl`: mass matrix, weight, inertial terms, Euler rates.
pub const RIGID_BODY_WGSL: &str = include_str!("../../shaders/rigid_body.wgsl");
/// `shaders/structural.wgsl`: blade-root and tower-base loads.
pub const STRUCTURAL_WGSL: &str = include_str!("../../shaders/structural.wgsl");
/// `shaders/drivetrain.wgsl`: the rotor and generator on their shaft.
pub const DRIVETRAIN_WGSL: &str = include_str!("../../shaders/drivetrain.wgsl");
/// `shaders/tower.wgsl`: the flexible tower's terms.
pub const TOWER_WGSL: &str = include_str!("../../shaders/tower.wgsl");
/// `shaders/coupled.wgsl`: the coupled state derivative.
pub const COUPLED_WGSL: &str = include_str!("../../shaders/coupled.wgsl");
/// `shaders/rk4.wgsl`: the RK4 stages.
pub const RK4_WGSL: &str = include_str!("../../shaders/rk4.wgsl");

/// The entry points, `shaders/kernels/*.wgsl`: each declares its I/O (group 1) and `main`.
pub mod kernels {
    /// The standalone catenary kernel.
    pub const CATENARY: &str = include_str!("../../shaders/kernels/catenary.wgsl");
    /// The standalone Morison kernel.
    pub const MORISON: &str = include_str!("../../shaders/kernels/morison.wgsl");
    /// The standalone BEM kernel.
    pub const BEM: &str = include_str!("../../shaders/kernels/bem.wgsl");
    /// The standalone buoyancy kernel.
    pub const HYDROSTATICS: &str = include_str!("../../shaders/kernels/hydrostatics.wgsl");
    /// The standalone controller kernel.
    pub const CONTROLLER: &str = include_str!("../../shaders/kernels/controller.wgsl");
    /// The standalone wind kernel.
    pub const WIND: &str = include_str!("../../shaders/kernels/wind.wgsl");
    /// The ensemble simulation's I/O and stage machine, shared by its two entry points.
    pub const SIMULATE: &str = include_str!("../../shaders/kernels/simulate.wgsl");
    /// The ensemble simulation, one invocation per realisation.
    pub const SIMULATE_THREAD: &str = include_str!("../../shaders/kernels/simulate_thread.wgsl");
    /// The ensemble simulation, one workgroup per realisation.
    pub const SIMULATE_WORKGROUP: &str =
        include_str!("../../shaders/kernels/simulate_workgroup.wgsl");
}

/// The complete source of a kernel: WGSL has no `#include`, so the shared constants
/// ([`constants::wgsl`], generated from Rust), [`COMMON_WGSL`] and the model files `parts`
/// (in dependency order, the entry point last) are joined here, the one place where shader
/// sources are assembled. Bindings follow the one table of [`constants`]: group 0 the model
/// (read-only, shared by all realisations), group 1 the kernel's I/O, group 2 the
/// realisations' environment (seas, wind).
pub fn shader_source(parts: &[&str]) -> String {
    let constants = constants::wgsl();
    std::iter::once(constants.as_str())
        .chain(std::iter::once(COMMON_WGSL))
        .chain(parts.iter().copied())
        .collect::<Vec<_>>()
        .join("\n")
}

/// The standalone catenary kernel.
pub fn catenary_source() -> String {
    shader_source(&[CATENARY_WGSL, kernels::CATENARY])
}

/// The standalone Morison kernel.
pub fn morison_source() -> String {
    shader_source(&[WAVES_WGSL, MORISON_WGSL, kernels::MORISON])
}

/// The standalone BEM kernel.
pub fn bem_source() -> String {
    shader_source(&[
        AIRFOIL_WGSL,
        UNSTEADY_AIRFOIL_WGSL,
        DYNAMIC_INFLOW_WGSL,
        BEM_WGSL,
        BLADE_WGSL,
        kernels::BEM,
    ])
}

/// The standalone buoyancy kernel.
pub fn hydrostatics_kernel_source() -> String {
    shader_source(&[HYDROSTATICS_WGSL, kernels::HYDROSTATICS])
}

/// The standalone controller kernel.
pub fn controller_kernel_source() -> String {
    shader_source(&[CONTROLLER_WGSL, kernels::CONTROLLER])
}

/// The standalone wind kernel.
pub fn wind_kernel_source() -> String {
    shader_source(&[WIND_WGSL, kernels::WIND])
}

/// The ensemble simulation kernel: every model file, `kernels/simulate.wgsl` and the entry
/// point `entry` ([`kernels::SIMULATE_THREAD`] or [`kernels::SIMULATE_WORKGROUP`]).
pub fn simulation_source(entry: &str) -> String {
    shader_source(&[
        AIRFOIL_WGSL,
        UNSTEADY_AIRFOIL_WGSL,
        DYNAMIC_INFLOW_WGSL,
        BEM_WGSL,
        BLADE_WGSL,
        CATENARY_WGSL,
        WAVES_WGSL,
        MORISON_WGSL,
        HYDROSTATICS_WGSL,
        WIND_WGSL,
        CONTROLLER_WGSL,
        RIGID_BODY_WGSL,
        STRUCTURAL_WGSL,
        DRIVETRAIN_WGSL,
        TOWER_WGSL,
        COUPLED_WGSL,
        RK4_WGSL,
        kernels::SIMULATE,
        entry,
    ])
}
