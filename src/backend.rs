//! Which runner simulates an ensemble: the backend choice (`auto`, `cpu`, `gpu`), the GPU
//! adapter and the kernel decomposition, resolved into one [`Runner`] beside the two runners
//! ([`crate::cpu::CpuRunner`], [`crate::gpu::simulation::Simulator`]), so the CLI, the benches
//! and the tests choose the same way. `auto` takes a hardware GPU when one opens, else the CPU,
//! and says why.

use crate::cpu::CpuRunner;
use crate::ensemble::Runner;
use crate::gpu::context::{AdapterChoice, GpuContext, GpuError};
use crate::gpu::simulation::{Decomposition, Simulator};
use crate::scenario::Scenario;
use clap::ValueEnum;

/// Which runner simulates the ensemble.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum Backend {
    /// The GPU when a hardware adapter is found, else the multi-threaded CPU.
    #[default]
    Auto,
    /// The GPU runner.
    Gpu,
    /// The multi-threaded f64 CPU reference.
    Cpu,
}

/// How the GPU kernel maps realisations onto the device ([`Decomposition`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum GpuKernel {
    /// The adapter's default: a workgroup per realisation on a hardware GPU, a thread on the
    /// software adapter.
    #[default]
    Auto,
    /// One invocation per realisation.
    Thread,
    /// One workgroup per realisation, its lanes sharing blade elements, strips and lines.
    Workgroup,
}

/// A backend choice in full.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Choice {
    /// The runner.
    pub backend: Backend,
    /// The adapter of [`Backend::Gpu`] (`auto` ignores it: it asks for hardware).
    pub adapter: AdapterChoice,
    /// The kernel of either GPU backend.
    pub kernel: GpuKernel,
}

/// The runner a [`Choice`] resolved to, and what to tell the user about it.
pub struct Opened {
    /// The runner.
    pub runner: Box<dyn Runner>,
    /// Which runner, on which adapter and kernel, and why (for `auto`).
    pub description: String,
}

/// Opens the runner of `choice` for `scenario`: `gpu` fails with the adapter's error or the
/// scenario's reason the GPU cannot run it (the held platform; every aerodynamic option, the
/// flexible tower, blades and drivetrain and full wind fields run on both), `auto` falls back
/// to the CPU and names the reason.
pub fn open(choice: &Choice, scenario: &Scenario) -> Result<Opened, GpuError> {
    let threads = rayon::current_num_threads();
    let cpu = |why: String| Opened {
        runner: Box::new(CpuRunner),
        description: format!("{why}running on the CPU with {threads} threads"),
    };
    let refusal = scenario
        .platform_held
        .then_some("model.dofs.platform = false (the held platform) runs on the CPU only")
        .map(String::from);
    match (choice.backend, refusal) {
        (Backend::Cpu, _) => Ok(cpu("backend cpu: ".into())),
        (Backend::Gpu, Some(why)) => Err(GpuError::Model(why)),
        (Backend::Auto, Some(why)) => Ok(cpu(format!("backend auto: {why}; "))),
        (Backend::Gpu, None) => {
            let ctx = GpuContext::new(choice.adapter)?;
            Ok(gpu(
                &ctx,
                choice.kernel,
                format!("backend gpu: {}", ctx.adapter),
            ))
        }
        (Backend::Auto, None) => match GpuContext::new(AdapterChoice::Hardware) {
            Ok(ctx) => {
                let why = format!(
                    "backend auto: hardware adapter {}; running on the GPU",
                    ctx.adapter
                );
                Ok(gpu(&ctx, choice.kernel, why))
            }
            Err(e) => Ok(cpu(format!("backend auto: no hardware GPU ({e}); "))),
        },
    }
}

/// The simulation kernel on `ctx` with `kernel`'s decomposition, compiled.
fn gpu(ctx: &GpuContext, kernel: GpuKernel, why: String) -> Opened {
    let decomposition = match kernel {
        GpuKernel::Auto => Decomposition::for_adapter(ctx),
        GpuKernel::Thread => Decomposition::thread(ctx),
        GpuKernel::Workgroup => Decomposition::workgroup(),
    };
    Opened {
        runner: Box::new(Simulator::with_decomposition(ctx, decomposition)),
        description: format!("{why}\nGPU kernel: {decomposition}"),
    }
}
