#![allow(dead_code)] // Each test binary uses a part of what is here.
//! What the tests share: the comparisons that fail on a non-finite value or a length mismatch
//! (`check`, for every test that keeps a worst error), and for the GPU parity tests a private
//! runtime directory for Mesa, the adapter (or a clear failure under CI) and the run's random
//! seed. Cargo builds each file directly in tests/ as a test crate and this folder's mod.rs
//! only where a test names it with `mod common;`, so it is no test target of its own.

pub mod aero;
pub mod check;
pub mod design;

use fowt::gpu::{AdapterChoice, GpuContext};

/// A private (0700) XDG_RUNTIME_DIR for a test binary, removed when dropped: Mesa's Vulkan
/// drivers warn when the variable is unset.
pub struct RuntimeDir(std::path::PathBuf);

impl RuntimeDir {
    /// Creates and sets it; call first in the test, before wgpu starts a thread.
    pub fn set(name: &str) -> Self {
        use std::os::unix::fs::DirBuilderExt;
        let dir = std::env::temp_dir().join(format!("fowt-xdg-{name}-{}", std::process::id()));
        std::fs::DirBuilder::new()
            .recursive(true)
            .mode(0o700)
            .create(&dir)
            .expect("runtime dir");
        // SAFETY: each parity binary has one test, which calls this before any other thread
        // (wgpu's included) exists.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
        Self(dir)
    }
}

impl Drop for RuntimeDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The device (`FOWT_ADAPTER` picks it), or `None` after saying why when there is none and
/// `CI` is not `true`; under `CI=true` a missing adapter fails the test.
pub fn context() -> Option<GpuContext> {
    let choice = AdapterChoice::from_env().expect("FOWT_ADAPTER");
    match GpuContext::new(choice) {
        Ok(ctx) => {
            println!("adapter: {}", ctx.adapter);
            Some(ctx)
        }
        Err(e) if std::env::var("CI").as_deref() == Ok("true") => {
            panic!("CI=true and no GPU adapter: {e}")
        }
        Err(e) => {
            eprintln!("SKIPPED (no adapter, CI not set): {e}");
            None
        }
    }
}

/// `FOWT_PARITY_SEED`, or a fresh seed from the clock (printed by the caller).
pub fn seed() -> u64 {
    std::env::var("FOWT_PARITY_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .unwrap()
                .as_nanos() as u64
        })
}

/// Both decompositions of the simulation kernel (src/gpu/simulation), as the parity tests
/// run them whatever the adapter's default: a thread per realisation (8 a workgroup) and a
/// workgroup of 64 lanes per realisation.
pub const DECOMPOSITIONS: [fowt::gpu::simulation::Decomposition; 2] = [
    fowt::gpu::simulation::Decomposition::Thread { workgroup_size: 8 },
    fowt::gpu::simulation::Decomposition::Workgroup { lanes: 64 },
];

/// The GPU's damage-equivalent loads (from its turning points) against the CPU's (rainflow
/// of its f64 series), relative, over every realisation, fatigue channel and Wöhler exponent.
pub fn del_parity(
    what: &str,
    gpu: &[fowt::ensemble::Realisation],
    cpu: &[fowt::ensemble::Realisation],
) -> check::Worst<(u64, usize, usize)> {
    let mut worst = check::Worst::new(format!(
        "{what} DELs, relative (realisation, channel, exponent)"
    ));
    for (g, c) in check::zip("realisations", gpu, cpu) {
        for (k, (dg, dc)) in check::zip("fatigue channels", &g.dels, &c.dels).enumerate() {
            for (m, (a, b)) in check::zip("Wöhler exponents", dg, dc).enumerate() {
                worst.compare(*a, *b, b.abs(), (g.index, k, m));
            }
        }
    }
    worst
}

/// A kept realisation's series of `channel`.
pub fn kept_series<'a>(r: &'a fowt::ensemble::Realisation, channel: &str) -> &'a [f64] {
    let record = r.series.as_ref().expect("kept");
    record.column(channel).expect("channel")
}

/// Per realisation, the first kept sample at which the two runners' generator torques differ
/// by more than half the torque's rate-limited change over one step (`scenario`'s controller
/// and dt), or `None`: a controller event taken a step apart.
///
/// At rated wind the torque law switches at the 1° pitch of region 3 (and is rate-limited
/// toward its new value), a discontinuity in the state: a realisation whose pitch reaches it
/// within rounding switches on one side a step earlier, and from then on the two runners
/// integrate different inputs — no longer a parity question. Outside such an event the
/// torques agree to the generator speed's f32 error times the 2½ law's slope (≈ 1e-3 kN·m),
/// far below half a step (0.375 kN·m at 15 kN·m/s and 0.05 s).
pub fn controller_events(
    scenario: &fowt::scenario::Scenario,
    gpu: &[fowt::ensemble::Realisation],
    cpu: &[fowt::ensemble::Realisation],
) -> Vec<Option<usize>> {
    let threshold = 0.5 * scenario.controller.max_torque_rate * scenario.simulation.dt / 1e3;
    check::zip("realisations", gpu, cpu)
        .map(|(g, c)| {
            let mut torques = check::zip("GenTq", kept_series(g, "GenTq"), kept_series(c, "GenTq"));
            // A NaN torque counts as an event (its realisation fails the status checks anyway).
            torques.position(|(a, b)| {
                let d = (a - b).abs();
                d.is_nan() || d > threshold
            })
        })
        .collect()
}

/// Each platform DOF's largest error, GPU against CPU over the kept samples before each
/// realisation's `ends` (every sample where `None`), relative to the largest range of the
/// DOFs of its kind (translations: surge, sway, heave; rotations: roll, pitch, yaw) on the
/// CPU over the realisation (tests/gpu_parity_step.rs `trajectories` has why the kind's
/// range).
pub fn dof_trajectory_errors(
    gpu: &[fowt::ensemble::Realisation],
    cpu: &[fowt::ensemble::Realisation],
    ends: &[Option<usize>],
) -> Vec<check::Worst<(u64, usize)>> {
    assert_eq!(ends.len(), cpu.len(), "an end per realisation");
    use fowt::channels::PLATFORM_DOFS;
    let range = |r: &fowt::ensemble::Realisation, channel: &str| {
        let what = format!("{channel} CPU samples of realisation {}", r.index);
        let x = kept_series(r, channel);
        check::largest(&what, x.iter().copied()) - check::smallest(&what, x.iter().copied())
    };
    PLATFORM_DOFS
        .iter()
        .enumerate()
        .map(|(d, channel)| {
            let kind = if d < 3 {
                &PLATFORM_DOFS[..3]
            } else {
                &PLATFORM_DOFS[3..]
            };
            let mut worst = check::Worst::new(format!(
                "{channel}, of its kind's largest range (realisation, sample)"
            ));
            for ((g, c), end) in check::zip("realisations", gpu, cpu).zip(ends) {
                let scale = check::largest("ranges", kind.iter().map(|k| range(c, k)))
                    .max(f64::MIN_POSITIVE);
                let samples = check::zip(channel, kept_series(g, channel), kept_series(c, channel));
                for (k, (a, b)) in samples.take(end.unwrap_or(usize::MAX)).enumerate() {
                    worst.compare(*a, *b, scale, (g.index, k));
                }
            }
            worst
        })
        .collect()
}

/// Realisations 0..`count` of `s` run by `runner`, every one kept and run to its end.
pub fn run_kept(
    runner: &impl fowt::ensemble::Runner,
    s: &fowt::scenario::Scenario,
    count: u64,
) -> Vec<fowt::ensemble::Realisation> {
    let indices: Vec<u64> = (0..count).collect();
    let out = fowt::ensemble::run(runner, s, &indices, &indices).expect("run");
    assert_eq!(out.len(), indices.len(), "realisations");
    for r in &out {
        assert_eq!(
            r.status,
            fowt::output::Status::Ok,
            "realisation {}",
            r.index
        );
    }
    out
}

/// The largest difference of `channel` between the runs `a` and `b`, sample by sample, of
/// the channel's range in `b` over each realisation.
pub fn range_difference(
    what: &str,
    channel: &str,
    a: &[fowt::ensemble::Realisation],
    b: &[fowt::ensemble::Realisation],
) -> RangeDifference {
    let mut worst = check::Worst::new(format!(
        "{what} {channel}, of its range (realisation, sample)"
    ));
    for (x, y) in check::zip("realisations", a, b) {
        assert_eq!(x.index, y.index, "realisation order");
        let (sx, sy) = (kept_series(x, channel), kept_series(y, channel));
        let samples = format!("{channel} samples of realisation {}", y.index);
        let range = check::largest(&samples, sy.iter().copied())
            - check::smallest(&samples, sy.iter().copied());
        for (k, (u, v)) in check::zip(&samples, sx, sy).enumerate() {
            worst.compare(*u, *v, range.max(f64::MIN_POSITIVE), (y.index, k));
        }
    }
    worst
}

/// Prepared realisation `p`'s state after one step on the CPU (`coupled::step`, the runner's) under the prepared
/// controller's commands (the controller first acts at the second step, as in
/// src/cpu/mod.rs `simulate`), and the rotor's loads at the step's start.
pub fn cpu_first_step(
    p: &fowt::ensemble::Prepared,
) -> (fowt::model::coupled::State, fowt::model::bem::RotorLoads) {
    use fowt::model::coupled::{self, Inputs, System, Workspace};
    let sys = System::new(&p.scenario);
    let mut ws = Workspace::new(&sys);
    let inputs = Inputs {
        sea: &p.sea,
        wind: &p.wind,
        generator_torque: p.controller.torque,
        pitch: p.controller.pitch,
        rotor_locked: false,
    };
    let dt = p.scenario.simulation.dt;
    coupled::derivative(&sys, &inputs, 0.0, &p.state, &mut ws).expect("CPU derivative");
    let loads = ws.rotor.clone();
    let x1 = coupled::step(&sys, &inputs, 0.0, dt, &p.state, &mut ws).expect("CPU step");
    (x1, loads)
}

/// The flexible structure's parity case (tests/gpu_parity_structure.rs, gpu_parity_blade.rs):
/// the OC3 turbine trimmed at 8 m/s (below rated: no controller switch to take a step apart)
/// in turbulence (TI 0.14) and a JONSWAP sea (Hs 4 m, Tp 10 s, 50 components), every tower
/// mode on, lasting `duration`, with the scenario seed `seed` and the overrides `extra` after.
pub fn flexible_case(seed: u64, duration: f64, extra: &[String]) -> fowt::scenario::Scenario {
    let mut sets = vec![
        "initial.mode=trim".to_string(),
        format!("simulation.duration={duration}"),
        format!("seed={seed}"),
        "wind.speed=8".into(),
        "wind.ti=0.14".into(),
        "waves.hs=4".into(),
        "waves.tp=10".into(),
        "waves.components=50".into(),
    ];
    sets.extend(
        ["tower_fa1", "tower_fa2", "tower_ss1", "tower_ss2"]
            .map(|d| format!("model.dofs.{d}=true")),
    );
    sets.extend(extra.iter().cloned());
    fowt::scenario::load(std::path::Path::new("scenarios/oc3_hywind.toml"), &sets)
        .expect("flexible case")
}

/// Channels the aerodynamic states' parity tests compare (tests/gpu_parity_inflow.rs,
/// tests/gpu_parity_airfoil.rs): the rotor's loads the states change, the blade pitch they
/// drive, the platform's response.
pub const AERO_CHANNELS: [&str; 6] = [
    "RtAeroFxh",
    "RotTorq",
    "RootMyb1",
    "BldPitch1",
    "RotSpeed",
    "PtfmPitch",
];

/// The OC3 turbine trimmed at 16 m/s in turbulence (TI 0.14), still water, sampled every
/// 0.1 s, with the scenario seed `seed` and the overrides `sets` (later ones win). Inside
/// region 3 for the parity of the aerodynamic options: at rated wind (where the OC3 defaults
/// put the trim on the edge of the 2½ line) the pitch crosses the controller's 1° switch to
/// constant torque, a discontinuity the two runners can take a step apart — seed
/// 1797891933904608158 put the GPU's torque ramp one 0.375 kN·m rate-limit step ahead at
/// 16.5 s, RotTorq 2.9e-2 of its range off — which tests the controller, not the option.
pub fn region_3_turbulence(seed: u64, sets: &[&str]) -> fowt::scenario::Scenario {
    let mut all = vec![
        "simulation.output_dt=0.1".to_string(),
        format!("seed={seed}"),
        "wind.speed=16".into(),
        "wind.ti=0.14".into(),
        "waves.kind=still".into(),
    ];
    all.extend(sets.iter().map(|s| s.to_string()));
    fowt::scenario::load(std::path::Path::new("scenarios/oc3_hywind.toml"), &all)
        .expect("load case")
}

/// One decomposition's comparison of an aerodynamic option's trajectories: per channel of
/// [`AERO_CHANNELS`] the GPU's difference from the CPU with the option on and the option's
/// own effect on the CPU (on vs off), each of the channel's range.
pub struct OptionTrajectories {
    pub decomposition: fowt::gpu::simulation::Decomposition,
    pub channels: Vec<(RangeDifference, RangeDifference)>,
}

/// A channel's largest difference of its range, at (realisation, sample).
pub type RangeDifference = check::Worst<(u64, usize)>;

/// The trajectories of `realisations` realisations of `on` (the option on) on the CPU and in
/// both decompositions on `ctx`, against the CPU's `off` (the case without it); the backend
/// must open the GPU for `on`. `one_step` runs first on each decomposition's simulator (the
/// option's one-step state check).
pub fn option_trajectories(
    ctx: &GpuContext,
    on: &fowt::scenario::Scenario,
    off: &fowt::scenario::Scenario,
    realisations: u64,
    one_step: impl Fn(&fowt::gpu::simulation::Simulator),
) -> Vec<OptionTrajectories> {
    use fowt::backend::{self, Backend, Choice};
    let choice = Choice {
        backend: Backend::Gpu,
        ..Choice::default()
    };
    backend::open(&choice, on).expect("the GPU runs the option");
    let started = std::time::Instant::now();
    let cpu = run_kept(&fowt::cpu::CpuRunner, on, realisations);
    let without = run_kept(&fowt::cpu::CpuRunner, off, realisations);
    println!("CPU {:.1} s wall", started.elapsed().as_secs_f64());
    DECOMPOSITIONS
        .iter()
        .map(|&d| {
            println!("{d}");
            let sim = fowt::gpu::simulation::Simulator::with_decomposition(ctx, d);
            one_step(&sim);
            let started = std::time::Instant::now();
            let gpu = run_kept(&sim, on, realisations);
            println!("GPU {:.1} s wall", started.elapsed().as_secs_f64());
            let channels = AERO_CHANNELS
                .iter()
                .map(|channel| {
                    let parity = range_difference("GPU vs CPU", channel, &gpu, &cpu);
                    let effect = range_difference("CPU on vs off", channel, &cpu, &without);
                    println!("{parity}\n{effect}");
                    (parity, effect)
                })
                .collect();
            OptionTrajectories {
                decomposition: d,
                channels,
            }
        })
        .collect()
}

/// Each channel of `group` of the kept runs `gpu` and `cpu` within `bound` of the largest
/// range of the group's channels over the realisation on the CPU (the scale of
/// tests/gpu_parity_step.rs `trajectories`: a weakly excited channel carries the error of its
/// group's large ones).
pub fn compare_group(
    gpu: &[fowt::ensemble::Realisation],
    cpu: &[fowt::ensemble::Realisation],
    group: &[&str],
    bound: f64,
) {
    let range = |r: &fowt::ensemble::Realisation, channel: &str| {
        let what = format!("{channel} CPU samples of realisation {}", r.index);
        let x = kept_series(r, channel);
        check::largest(&what, x.iter().copied()) - check::smallest(&what, x.iter().copied())
    };
    for channel in group {
        let mut worst = check::Worst::new(format!(
            "{channel}, of its group's largest range (realisation, sample)"
        ));
        for (g, c) in check::zip("realisations", gpu, cpu) {
            assert_eq!(g.index, c.index, "realisation order");
            let scale = check::largest("ranges", group.iter().map(|k| range(c, k)));
            let samples = check::zip(channel, kept_series(g, channel), kept_series(c, channel));
            for (k, (a, b)) in samples.enumerate() {
                worst.compare(*a, *b, scale.max(f64::MIN_POSITIVE), (g.index, k));
            }
        }
        println!("{worst}");
        worst.assert_within(bound);
    }
}
