//! How the simulation kernel maps realisations onto the device (DESIGN.md §2): a thread or a
//! workgroup per realisation; both entry points run the same stage machine and models
//! (`shaders/kernels/simulate.wgsl`, `shaders/coupled.wgsl`).

use crate::gpu::context::GpuContext;

/// Workgroup memory of the workgroup kernel (`shaders/kernels/simulate_workgroup.wgsl`):
/// a `Loads` share per lane and the broadcast `Request`, bytes (checked against naga's
/// layout by tests/gpu_layout.rs).
pub const LOADS_BYTES: u32 = 224;
/// The `Request` of [`LOADS_BYTES`]' note, bytes.
pub const REQUEST_BYTES: u32 = 240;

/// How the simulation kernel maps realisations onto the device (the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Decomposition {
    /// One invocation per realisation, `workgroup_size` realisations per workgroup.
    Thread {
        /// Invocations (realisations) per workgroup.
        workgroup_size: u32,
    },
    /// One workgroup of `lanes` invocations per realisation; `lanes` is a power of two.
    Workgroup {
        /// Invocations per realisation.
        lanes: u32,
    },
}

impl Decomposition {
    /// The default for `ctx`'s adapter: [`Decomposition::thread`] on a software adapter,
    /// [`Decomposition::workgroup`] on a hardware GPU (the module docs say why).
    pub fn for_adapter(ctx: &GpuContext) -> Self {
        if ctx.adapter.is_software() {
            Self::thread(ctx)
        } else {
            Self::workgroup()
        }
    }

    /// One invocation per realisation, 8 a workgroup on a software adapter (whose threads
    /// each take whole workgroups: a batch of 64 keeps 8 threads busy, not one), 64 (two
    /// warps) on a hardware GPU.
    pub fn thread(ctx: &GpuContext) -> Self {
        let workgroup_size = if ctx.adapter.is_software() { 8 } else { 64 };
        Self::Thread { workgroup_size }
    }

    /// A workgroup of 64 lanes (two warps) per realisation: each of the NREL 5 MW rotor's 51
    /// blade elements and the OC3 spar's strips has a lane of its own.
    pub fn workgroup() -> Self {
        Self::Workgroup { lanes: 64 }
    }

    /// Realisations one workgroup runs.
    pub(super) fn realisations_per_workgroup(self) -> u32 {
        match self {
            Self::Thread { workgroup_size } => workgroup_size,
            Self::Workgroup { .. } => 1,
        }
    }
}

impl std::fmt::Display for Decomposition {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Thread { workgroup_size } => {
                write!(f, "thread per realisation, {workgroup_size} per workgroup")
            }
            Self::Workgroup { lanes } => write!(f, "workgroup of {lanes} lanes per realisation"),
        }
    }
}
