//! The GPU path (wgpu, WGSL, f32): load kernels that mirror `crate::model` function by
//! function, checked against the f64 CPU reference by the parity tests
//! (tests/gpu_parity_*.rs) on the software adapter in CI.
//!
//! - [`context`]: adapter choice and device.
//! - [`layout`]: every CPU↔GPU struct, proven equal to `shaders/common.wgsl` by
//!   tests/gpu_layout.rs.
//! - [`catenary`]: the mooring loads of a batch of poses.
//! - [`morison`]: the Morison strip loads and wave kinematics of a batch of realisations.
//! - [`bem`]: the BEM rotor loads of a batch of realisations.

pub mod bem;
pub mod buffers;
pub mod catenary;
pub mod context;
pub mod layout;
pub mod morison;

pub use context::{AdapterChoice, AdapterDescription, GpuContext, GpuError};

/// `shaders/common.wgsl`: the shared structs and helpers.
pub const COMMON_WGSL: &str = include_str!("../../shaders/common.wgsl");
/// `shaders/catenary.wgsl`: the catenary kernel, without [`COMMON_WGSL`].
pub const CATENARY_WGSL: &str = include_str!("../../shaders/catenary.wgsl");
/// `shaders/waves.wgsl`: wave kinematics, included by load kernels, without [`COMMON_WGSL`].
pub const WAVES_WGSL: &str = include_str!("../../shaders/waves.wgsl");
/// `shaders/morison.wgsl`: the Morison kernel, without [`COMMON_WGSL`] and [`WAVES_WGSL`].
pub const MORISON_WGSL: &str = include_str!("../../shaders/morison.wgsl");

/// `shaders/airfoil.wgsl`: polar interpolation, shared by the kernels that need polars.
pub const AIRFOIL_WGSL: &str = include_str!("../../shaders/airfoil.wgsl");
/// `shaders/bem.wgsl`: the BEM rotor kernel, without [`COMMON_WGSL`] and [`AIRFOIL_WGSL`].
pub const BEM_WGSL: &str = include_str!("../../shaders/bem.wgsl");

/// The complete source of a kernel: WGSL has no `#include`, so [`COMMON_WGSL`] is prepended
/// here, the one place where shader sources are assembled.
pub fn shader_source(kernel: &str) -> String {
    format!("{COMMON_WGSL}\n{kernel}")
}

/// The complete source of the BEM kernel: [`COMMON_WGSL`], [`AIRFOIL_WGSL`], [`BEM_WGSL`].
pub fn bem_source() -> String {
    shader_source(&format!("{AIRFOIL_WGSL}\n{BEM_WGSL}"))
}

// ---- Hydrostatics, controller and wind: pure WGSL functions for the fused kernel, each with
// a standalone parity kernel under shaders/kernels/ ----

pub mod hydrostatics;
mod standalone;

/// `shaders/hydrostatics.wgsl`: `buoyancy` and its data bindings (group 0, bindings 9–10),
/// without [`COMMON_WGSL`].
pub const HYDROSTATICS_WGSL: &str = include_str!("../../shaders/hydrostatics.wgsl");
/// `shaders/kernels/hydrostatics.wgsl`: the standalone `buoyancy` kernel (I/O in group 1).
pub const HYDROSTATICS_KERNEL_WGSL: &str = include_str!("../../shaders/kernels/hydrostatics.wgsl");

/// The complete source of the standalone buoyancy kernel: [`COMMON_WGSL`],
/// [`HYDROSTATICS_WGSL`], [`HYDROSTATICS_KERNEL_WGSL`].
pub fn hydrostatics_kernel_source() -> String {
    shader_source(&format!("{HYDROSTATICS_WGSL}\n{HYDROSTATICS_KERNEL_WGSL}"))
}

pub mod controller;

/// `shaders/controller.wgsl`: `controller_step` and its parameters (group 0, binding 11),
/// without [`COMMON_WGSL`].
pub const CONTROLLER_WGSL: &str = include_str!("../../shaders/controller.wgsl");
/// `shaders/kernels/controller.wgsl`: the standalone `controller_step` kernel (I/O in
/// group 1).
pub const CONTROLLER_KERNEL_WGSL: &str = include_str!("../../shaders/kernels/controller.wgsl");

/// The complete source of the standalone controller kernel: [`COMMON_WGSL`],
/// [`CONTROLLER_WGSL`], [`CONTROLLER_KERNEL_WGSL`].
pub fn controller_kernel_source() -> String {
    shader_source(&format!("{CONTROLLER_WGSL}\n{CONTROLLER_KERNEL_WGSL}"))
}

pub mod wind;

/// `shaders/wind.wgsl`: `hub_speed` and its per-realisation records (group 2, bindings 2–3),
/// without [`COMMON_WGSL`].
pub const WIND_WGSL: &str = include_str!("../../shaders/wind.wgsl");
/// `shaders/kernels/wind.wgsl`: the standalone `hub_speed` kernel (I/O in group 1).
pub const WIND_KERNEL_WGSL: &str = include_str!("../../shaders/kernels/wind.wgsl");

/// The complete source of the standalone wind kernel: [`COMMON_WGSL`], [`WIND_WGSL`],
/// [`WIND_KERNEL_WGSL`].
pub fn wind_kernel_source() -> String {
    shader_source(&format!("{WIND_WGSL}\n{WIND_KERNEL_WGSL}"))
}
