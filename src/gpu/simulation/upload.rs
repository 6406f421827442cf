//! What a batch uploads: the model group (every load model's data, shared by the batch's
//! realisations, which differ only in their environment), the environment group (each
//! realisation's sea, wind record and full-field chunks) and the per-realisation states with the output and
//! scratch buffers the kernel fills.

use super::Simulator;
use crate::ensemble::Prepared;
use crate::gpu::bem::RotorData;
use crate::gpu::buffers::{
    check_binding_size, entry, output_buffer, readable_storage, storage, streamed_storage, uniform,
};
use crate::gpu::catenary::gpu_lines;
use crate::gpu::constants::{
    AERO_BLOCKS, CONTROLLER_BINDING, ENVIRONMENT_GROUP, FATIGUE_CHANNELS_BINDING,
    FIELD_SAMPLES_BINDING, FIELDS_BINDING, HYDROSTATICS_BINDING, LINES_BINDING, MODEL_GROUP,
    MOORING_BINDING, MORISON_BINDING, SIM_BINDING, SPAR_SECTIONS_BINDING, STRIPS_BINDING,
    WIND_SAMPLES_BINDING, WINDS_BINDING,
};
use crate::gpu::context::{GpuContext, GpuError};
use crate::gpu::hydrostatics::spar_sections;
use crate::gpu::layout::{
    BladesGpu, ChannelStats, ControllerGpu, FieldGpu, HydrostaticsParams, LineOutput, MassGpu,
    MorisonParams, Params, SIM_NOT_KEPT, SimParams, SimState, StateGpu, TowerGpu, TurningMeta,
};
use crate::gpu::morison::{SeaData, strips};
use crate::gpu::wind::{FieldStream, WindTables};
use crate::model::bem::Rotor;
use crate::model::coupled::{self, System};
use crate::model::divergence::{MAX_ROTOR_RPM, MAX_TILT_DEG};
use crate::model::frame::{Mat3, Vec3};
use crate::model::rigid_body::MassProperties;
use crate::model::structure::blade::{BLADE_MODES, FlexibleBlades, MAX_BLADES, Pair};
use crate::model::structure::tower::{FlexibleTower, TOWER_MODES};
use crate::model::wind::WindSeries;
use crate::scenario::Scenario;
use nalgebra::{Matrix3, Matrix4};

/// What one batch uploads.
pub(super) struct Batch<'b> {
    pub scenario: &'b Scenario,
    pub sys: &'b System,
    pub params: &'b SimParams,
    pub states: &'b [SimState],
    pub seas: &'b SeaData,
    pub winds: &'b [WindSeries],
    pub kept: usize,
    /// [`aero_start`].
    pub aero: &'b [[f32; 4]],
}

/// The environment group and the field buffers the host rewrites as the run goes on.
pub(super) struct Environment {
    pub group: wgpu::BindGroup,
    table: wgpu::Buffer,
    chunks: wgpu::Buffer,
}

impl Environment {
    /// Writes chunk `c` of `fields` into its slots and the table that says so (before the
    /// next submission; after those submitted so far).
    pub fn load(&self, ctx: &GpuContext, fields: &mut FieldStream, c: u64) {
        if fields.is_empty() {
            return;
        }
        let (first, samples) = fields.load(c);
        let offset = (first * size_of::<f32>()) as u64;
        ctx.queue
            .write_buffer(&self.chunks, offset, bytemuck::cast_slice(&samples));
        ctx.queue
            .write_buffer(&self.table, 0, bytemuck::cast_slice(fields.table()));
    }
}

/// The buffers a batch writes and reads back.
pub(super) struct Outputs {
    pub states: wgpu::Buffer,
    pub stats: wgpu::Buffer,
    pub turning: wgpu::Buffer,
    pub meta: wgpu::Buffer,
    pub series: wgpu::Buffer,
    pub line_out: wgpu::Buffer,
    pub bem_phi: wgpu::Buffer,
    pub aero: wgpu::Buffer,
}

impl MassGpu {
    /// `m`, f32.
    pub fn new(m: &MassProperties) -> Self {
        let column = |j: usize| {
            [
                m.inertia[(0, j)] as f32,
                m.inertia[(1, j)] as f32,
                m.inertia[(2, j)] as f32,
                0.0,
            ]
        };
        Self {
            mass: m.mass as f32,
            cg: [m.cg.x as f32, m.cg.y as f32, m.cg.z as f32, 0.0],
            inertia: [column(0), column(1), column(2)],
            ..Default::default()
        }
    }
}

impl StateGpu {
    /// `x`, f32.
    pub fn new(x: &coupled::State) -> Self {
        let v = |i: usize| [x[i] as f32, x[i + 1] as f32, x[i + 2] as f32, 0.0];
        Self {
            position: v(0),
            angles: v(coupled::ANGLES),
            velocity: v(coupled::VELOCITY),
            omega: v(coupled::OMEGA),
            azimuth: x[coupled::AZIMUTH] as f32,
            speed: x[coupled::ROTOR_SPEED] as f32,
            twist: x[coupled::TWIST] as f32,
            twist_rate: x[coupled::TWIST_RATE] as f32,
            tower: std::array::from_fn(|a| x[coupled::TOWER + a] as f32),
            tower_rate: std::array::from_fn(|a| x[coupled::TOWER_RATE + a] as f32),
            blade: blade_vectors(x, coupled::BLADE),
            blade_rate: blade_vectors(x, coupled::BLADE_RATE),
        }
    }

    /// The states, f64.
    pub fn state(&self) -> coupled::State {
        let mut x = [0.0; coupled::STATE_LEN];
        for i in 0..3 {
            x[i] = self.position[i] as f64;
            x[coupled::ANGLES + i] = self.angles[i] as f64;
            x[coupled::VELOCITY + i] = self.velocity[i] as f64;
            x[coupled::OMEGA + i] = self.omega[i] as f64;
        }
        x[coupled::AZIMUTH] = self.azimuth as f64;
        x[coupled::ROTOR_SPEED] = self.speed as f64;
        x[coupled::TWIST] = self.twist as f64;
        x[coupled::TWIST_RATE] = self.twist_rate as f64;
        for a in 0..TOWER_MODES {
            x[coupled::TOWER + a] = self.tower[a] as f64;
            x[coupled::TOWER_RATE + a] = self.tower_rate[a] as f64;
        }
        for k in 0..MAX_BLADES {
            for m in 0..BLADE_MODES {
                x[coupled::BLADE + BLADE_MODES * k + m] = self.blade[k][m] as f64;
                x[coupled::BLADE_RATE + BLADE_MODES * k + m] = self.blade_rate[k][m] as f64;
            }
        }
        x
    }
}

/// The blades' modal values of `x` from `first` ([`coupled::BLADE`] or
/// [`coupled::BLADE_RATE`]), one vec4 per blade.
fn blade_vectors(x: &coupled::State, first: usize) -> [[f32; 4]; MAX_BLADES] {
    std::array::from_fn(|k| {
        let at = first + BLADE_MODES * k;
        [x[at] as f32, x[at + 1] as f32, x[at + 2] as f32, 0.0]
    })
}

impl BladesGpu {
    /// `blades`, f32; all zero for rigid blades.
    pub fn new(blades: Option<&FlexibleBlades>) -> Self {
        let Some(b) = blades else {
            return Self::default();
        };
        let columns = |m: &Matrix3<f64>| -> [[f32; 4]; 3] {
            std::array::from_fn(|j| [m[(0, j)] as f32, m[(1, j)] as f32, m[(2, j)] as f32, 0.0])
        };
        let pairs = |p: &[Pair; BLADE_MODES]| -> [[f32; 4]; 3] {
            std::array::from_fn(|m| [p[m][0] as f32, p[m][1] as f32, 0.0, 0.0])
        };
        let products = b.products.map(|m| columns(&m));
        Self {
            num_blades: b.num_blades as u32,
            shaft: [b.shaft.x as f32, b.shaft.y as f32, b.shaft.z as f32, 0.0],
            mass: columns(&b.mass),
            stiffness: columns(&b.stiffness),
            damping: columns(&b.damping),
            centrifugal: columns(&b.centrifugal),
            gravity_axial: columns(&b.gravity_axial),
            products: std::array::from_fn(|k| products[k / 3][k % 3]),
            first: pairs(&b.first),
            moment: pairs(&b.moment),
            tip: pairs(&b.tip),
            ..Default::default()
        }
    }
}

impl TowerGpu {
    /// `tower`, f32; all zero (disabled) for the rigid tower.
    pub fn new(tower: Option<&FlexibleTower>) -> Self {
        let Some(t) = tower else {
            return Self::default();
        };
        let v = |v: &Vec3| [v.x as f32, v.y as f32, v.z as f32, 0.0];
        let columns = |m: &Matrix4<f64>| -> [[f32; 4]; 4] {
            std::array::from_fn(|b| std::array::from_fn(|a| m[(a, b)] as f32))
        };
        let mat3 = |m: &Mat3| -> [[f32; 4]; 3] {
            std::array::from_fn(|j| [m[(0, j)] as f32, m[(1, j)] as f32, m[(2, j)] as f32, 0.0])
        };
        let modes =
            |f: &[Vec3; TOWER_MODES]| -> [[f32; 4]; 4] { std::array::from_fn(|a| v(&f[a])) };
        Self {
            enabled: 1,
            top: v(&t.top),
            top_translation: modes(&t.top_translation),
            top_rotation: modes(&t.top_rotation),
            first_moment: modes(&t.first_moment),
            angular_moment: modes(&t.angular_moment),
            rna_first_moment: modes(&t.rna_first_moment),
            rna_angular_moment: modes(&t.rna_angular_moment),
            centripetal: std::array::from_fn(|k| mat3(&t.centripetal[k / 3])[k % 3]),
            rotor_inertia: mat3(&t.rotor_inertia),
            mass: columns(&t.mass),
            stiffness: columns(&t.stiffness),
            damping: columns(&t.damping),
            ..Default::default()
        }
    }
}

/// The simulation parameters of `s` for a batch of `realisations`.
pub(super) fn sim_params(s: &Scenario, sys: &System, realisations: usize) -> SimParams {
    let dt = s.simulation.dt;
    let total_steps = s.simulation.steps() as u32;
    let output_every = s.simulation.output_every() as u32;
    let d = &sys.drivetrain;
    let diagonal = |v: &[f64; 6]| {
        [
            [v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32],
            [v[4] as f32, v[5] as f32, 0.0, 0.0],
        ]
    };
    let chans = s.channels();
    SimParams {
        realisations: realisations as u32,
        total_steps,
        output_every,
        channels: chans.len() as u32,
        fatigue: chans.iter().filter(|c| c.fatigue).count() as u32,
        samples: total_steps / output_every + 1,
        window_start: s.simulation.window_start() as u32,
        dt: dt as f32,
        gravity: sys.environment.gravity as f32,
        gyroscopic: sys.gyroscopic as u32,
        lines: sys.mooring.lines.len() as u32,
        max_tilt: MAX_TILT_DEG.to_radians() as f32,
        max_heave: (-sys.spar.z[0]) as f32,
        max_rotor_speed: (MAX_ROTOR_RPM * std::f64::consts::PI / 30.0) as f32,
        shear_exponent: sys.shear_exponent as f32,
        gearbox_ratio: d.gearbox_ratio as f32,
        shaft_inertia: d.shaft_inertia() as f32,
        spin_inertia: d.spin_inertia() as f32,
        rotor_inertia: d.rotor_inertia as f32,
        generator_efficiency: d.generator_efficiency as f32,
        rotor_mass: d.rotor_mass as f32,
        tower_base_z: sys.topside.tower_base_z as f32,
        blade_first_moment: sys.topside.blade.first_moment as f32,
        blade_second_moment: sys.topside.blade.second_moment as f32,
        structure: MassGpu::new(&sys.structure),
        topside: MassGpu::new(&sys.topside.mass),
        rna: MassGpu::new(&sys.topside.rna),
        tower_top_z: sys.topside.tower_top_z as f32,
        damping: diagonal(&sys.additional_loads.damping),
        stiffness: diagonal(&sys.additional_loads.stiffness),
        tower: TowerGpu::new(sys.tower.as_ref()),
        blades: BladesGpu::new(sys.blades.as_ref()),
        torsion: sys.torsion.is_some() as u32,
        torsion_spring: sys.torsion.map_or(0.0, |k| k.spring as f32),
        torsion_damping: sys.torsion.map_or(0.0, |k| k.damping as f32),
        generator_inertia: d.generator_inertia as f32,
        ..Default::default()
    }
}

/// The device state of prepared realisation `p` at t = 0; `keep_slot` is its place among the
/// batch's kept series.
pub(super) fn initial_state(p: &Prepared, keep_slot: Option<usize>) -> SimState {
    let c = &p.controller;
    SimState {
        x: StateGpu::new(&p.state),
        controller: [
            c.filtered_speed as f32,
            c.speed_error_integral as f32,
            c.pitch as f32,
            c.torque as f32,
        ],
        keep_slot: keep_slot.map_or(SIM_NOT_KEPT, |k| k as u32),
        ..Default::default()
    }
}

/// The states of element k in a coupled state, as one of `shaders/bem.wgsl`'s `aero` blocks.
type ElementStates = fn(&coupled::State, usize) -> [f64; 4];

/// The per-element states of `rotor`'s aerodynamic options on, in the order of their blocks in
/// `aero`: the dynamic-inflow filter's, then the HGM unsteady airfoil's.
pub(super) fn aero_options(rotor: &Rotor) -> Vec<ElementStates> {
    let mut options: Vec<ElementStates> = Vec::new();
    if rotor.dynamic_inflow {
        options.push(|x, k| coupled::inflow_state(x, k).to_array());
    }
    if !rotor.unsteady_airfoils.is_empty() {
        options.push(|x, k| coupled::airfoil_state(x, k).to_array());
    }
    options
}

/// The aerodynamic states' start on the device (`shaders/bem.wgsl`'s `aero`, `aero_slot`'s
/// layout: realisation-major, [`AERO_BLOCKS`] blocks per element of each option on): each
/// option's states of each realisation from its prepared state (the trim's settled ones,
/// [`coupled::settle_aero`]; zero for the elements without unsteady data), zero RK4 sums
/// and inputs; one unused value with both options off.
pub(super) fn aero_start(batch: &[Prepared], sys: &System) -> Vec<[f32; 4]> {
    let options = aero_options(&sys.rotor);
    if options.is_empty() {
        return vec![[0.0; 4]];
    }
    let elements = sys.rotor.num_blades * sys.rotor.elements.len();
    let blocks = AERO_BLOCKS * options.len();
    let mut out = vec![[0.0; 4]; batch.len() * blocks * elements];
    for (r, p) in batch.iter().enumerate() {
        for (o, states) in options.iter().enumerate() {
            let first = (r * blocks + o * AERO_BLOCKS) * elements;
            for k in 0..elements {
                out[first + k] = states(&p.state, k).map(|v| v as f32);
            }
        }
    }
    out
}

impl Simulator {
    /// The model group: every load model's data, the simulation parameters and the list of
    /// fatigue channels.
    pub(super) fn model_group(&self, b: &Batch) -> Result<wgpu::BindGroup, GpuError> {
        let (ctx, sys, n) = (&&self.ctx, b.sys, b.states.len());
        let device = &ctx.device;
        let air = sys.environment.air_density;
        let rotor = RotorData::with_blades(ctx, &sys.rotor, air, sys.blades.as_ref())
            .map_err(|e| GpuError::Model(e.to_string()))?;
        let bem_params = uniform(device, "bem params", &rotor.params);
        let morison = MorisonParams::new(&sys.morison, &sys.environment, n);
        let morison_params = uniform(device, "morison params", &morison);
        let strips = strips(ctx, &sys.morison);
        let mooring = Params::new(sys.mooring.lines.len(), n);
        let mooring_params = uniform(device, "mooring params", &mooring);
        let lines = storage(device, "mooring lines", &gpu_lines(&sys.mooring)?);
        let hydrostatics = HydrostaticsParams::new(&sys.spar, &sys.environment);
        let hydrostatics = uniform(device, "hydrostatics", &hydrostatics);
        let sections = storage(device, "spar sections", &spar_sections(&sys.spar));
        let controller = ControllerGpu::new(&b.scenario.controller);
        let controller = uniform(device, "controller", &controller);
        let sim = uniform(device, "sim params", b.params);
        let fatigue: Vec<u32> = b
            .scenario
            .channels()
            .iter()
            .enumerate()
            .filter(|(_, c)| c.fatigue)
            .map(|(i, _)| i as u32)
            .collect();
        let fatigue = storage(device, "fatigue channels", &fatigue);
        let mut entries = rotor.entries(&bem_params).to_vec();
        entries.extend([
            entry(MORISON_BINDING, &morison_params),
            entry(STRIPS_BINDING, &strips),
            entry(MOORING_BINDING, &mooring_params),
            entry(LINES_BINDING, &lines),
            entry(HYDROSTATICS_BINDING, &hydrostatics),
            entry(SPAR_SECTIONS_BINDING, &sections),
            entry(CONTROLLER_BINDING, &controller),
            entry(SIM_BINDING, &sim),
            entry(FATIGUE_CHANNELS_BINDING, &fatigue),
        ]);
        Ok(self.bind_group(b, MODEL_GROUP, "simulate model", &entries))
    }

    /// The environment group: the realisations' seas, wind records and full fields (their
    /// table and chunk slots, filled by [`Environment::load`]).
    pub(super) fn environment_group(
        &self,
        b: &Batch,
        fields: &FieldStream,
    ) -> Result<Environment, GpuError> {
        let device = &self.ctx.device;
        let wind = WindTables::new(b.winds);
        check_binding_size(
            &self.ctx,
            "wind sample bytes",
            size_of_val(wind.samples.as_slice()),
        )?;
        check_binding_size(
            &self.ctx,
            "field chunk bytes",
            fields.samples() * size_of::<f32>(),
        )?;
        let records = storage(device, "winds", &wind.winds);
        let samples = storage(device, "wind samples", &wind.samples);
        let table = streamed_storage::<FieldGpu>(device, "fields", fields.table().len());
        let chunks = streamed_storage::<f32>(device, "field samples", fields.samples());
        let mut entries = b.seas.entries().to_vec();
        entries.extend([
            entry(WINDS_BINDING, &records),
            entry(WIND_SAMPLES_BINDING, &samples),
            entry(FIELDS_BINDING, &table),
            entry(FIELD_SAMPLES_BINDING, &chunks),
        ]);
        let group = self.bind_group(b, ENVIRONMENT_GROUP, "simulate environment", &entries);
        Ok(Environment {
            group,
            table,
            chunks,
        })
    }

    /// The realisations' states (uploaded) and the outputs and scratch the kernel fills.
    pub(super) fn outputs(&self, b: &Batch) -> Result<Outputs, GpuError> {
        let (ctx, params, n) = (&&self.ctx, b.params, b.states.len());
        let device = &ctx.device;
        let channels = params.channels as usize;
        let fatigue = params.fatigue as usize;
        let turning = n * fatigue * params.turning_capacity as usize;
        let series = b.kept * params.samples as usize * channels;
        for (what, bytes) in [
            ("turning-point bytes", turning * size_of::<f32>()),
            ("kept series bytes", series * size_of::<f32>()),
            ("statistics bytes", n * channels * size_of::<ChannelStats>()),
        ] {
            check_binding_size(ctx, what, bytes)?;
        }
        let elements = b.sys.rotor.num_blades * b.sys.rotor.elements.len();
        // A binding may not be empty: one value's room where nothing is kept.
        Ok(Outputs {
            states: readable_storage(device, "states", b.states),
            stats: output_buffer::<ChannelStats>(device, "stats", n * channels),
            turning: output_buffer::<f32>(device, "turning points", turning.max(1)),
            meta: output_buffer::<TurningMeta>(device, "turning meta", (n * fatigue).max(1)),
            series: output_buffer::<f32>(device, "series", series.max(1)),
            line_out: output_buffer::<LineOutput>(
                device,
                "line out",
                n * b.sys.mooring.lines.len(),
            ),
            bem_phi: output_buffer::<f32>(device, "bem phi", n * elements),
            aero: readable_storage(device, "aero", b.aero),
        })
    }
}
