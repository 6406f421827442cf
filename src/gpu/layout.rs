//! Every struct the CPU and the GPU share, defined once here and once in
//! `shaders/common.wgsl` with the same names, fields and order. `#[repr(C)]` with only
//! 4-byte scalars and `[f32; 4]` (WGSL `vec4<f32>`, 16-byte aligned there) makes the two
//! layouts identical without implicit padding; tests/gpu_layout.rs proves it by parsing the
//! WGSL with naga and comparing every size and field offset.
//!
//! Buffers are arrays of structs (one [`PoseInput`] per realisation, one [`LineOutput`] per
//! realisation and line, realisation-major): each invocation reads and writes 32-byte
//! records, which vec4 loads fetch whole. The ensemble state of issue 4 will be
//! structure-of-arrays.

use crate::model::catenary::{LineProperties, MooringLine};
use bytemuck::{Pod, Zeroable};

/// Counts and solver budget of one catenary dispatch (a uniform; size a multiple of 16 bytes
/// as uniform buffers require).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct Params {
    /// Poses in the batch.
    pub realisations: u32,
    /// Lines of the mooring system.
    pub lines: u32,
    /// Newton iterations run per line, all of them on every lane.
    pub max_iterations: u32,
    /// Step halvings tried by the backtracking line search.
    pub max_halvings: u32,
    /// Fraction of H_F or V_F that one Newton step may remove at most.
    pub max_decrease: f32,
    /// Residual below which a line counts as converged, relative to its length.
    pub relative_tolerance: f32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
}

/// One homogeneous line, f32: [`LineProperties`] with EA as its compliance.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct LineParams {
    /// Unstretched length L, m.
    pub length: f32,
    /// Apparent weight in water per unit length w, N/m.
    pub weight: f32,
    /// Extensional compliance 1/EA, 1/N; 0 for an inextensible line, since WGSL
    /// implementations may assume that no value is infinite.
    pub compliance: f32,
    /// Seabed static-friction drag coefficient C_B.
    pub seabed_friction: f32,
}

impl From<&LineProperties> for LineParams {
    fn from(p: &LineProperties) -> Self {
        Self {
            length: p.length as f32,
            weight: p.weight as f32,
            compliance: (1.0 / p.ea) as f32,
            seabed_friction: p.seabed_friction as f32,
        }
    }
}

/// One line of the mooring system, f32, points vec4-padded.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct MooringLineGpu {
    /// Line properties.
    pub properties: LineParams,
    /// Anchor position, inertial frame, m (w unused).
    pub anchor: [f32; 4],
    /// Fairlead position in the body frame relative to the PRP, m (w unused).
    pub fairlead: [f32; 4],
}

impl From<&MooringLine> for MooringLineGpu {
    fn from(line: &MooringLine) -> Self {
        let pad = |v: &crate::model::frame::Vec3| [v.x as f32, v.y as f32, v.z as f32, 0.0];
        Self {
            properties: (&line.properties).into(),
            anchor: pad(&line.anchor),
            fairlead: pad(&line.fairlead),
        }
    }
}

/// One realisation's platform pose: the DOFs of
/// [`Pose::from_dofs`](crate::model::frame::Pose::from_dofs), f32.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct PoseInput {
    /// Surge, sway, heave, m (w unused).
    pub translation: [f32; 4],
    /// Roll, pitch, yaw, rad (w unused).
    pub rotation: [f32; 4],
}

impl PoseInput {
    /// From surge, sway, heave (m), roll, pitch, yaw (rad).
    pub fn from_dofs(q: &[f64; 6]) -> Self {
        let f = |i: usize| q[i] as f32;
        Self {
            translation: [f(0), f(1), f(2), 0.0],
            rotation: [f(3), f(4), f(5), 0.0],
        }
    }
}

/// One line's solution on the device: `catenary::LineSolution` in f32, with a status.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct LineOutput {
    /// Horizontal fairlead tension H_F, N.
    pub hf: f32,
    /// Vertical fairlead tension V_F, N.
    pub vf: f32,
    /// Horizontal anchor tension H_A, N.
    pub ha: f32,
    /// Vertical anchor tension V_A, N.
    pub va: f32,
    /// Unstretched length on the seabed L_B, m.
    pub grounded_length: f32,
    /// Final geometric residual max(|x − x_F|, |z − z_F|), m.
    pub residual: f32,
    /// Newton iterations the device ran: the full budget, or 0 for the closed-form `H_F = 0`.
    pub iterations: u32,
    /// [`LINE_OK`], [`LINE_NOT_CONVERGED`] or [`LINE_INVALID_GEOMETRY`].
    pub status: u32,
}

/// [`LineOutput::status`]: solved, residual within tolerance.
pub const LINE_OK: u32 = 0;
/// [`LineOutput::status`]: the iteration budget ended with the residual above tolerance.
pub const LINE_NOT_CONVERGED: u32 = 1;
/// [`LineOutput::status`]: the fairlead is not above the anchor, a coordinate is not finite,
/// or an inextensible line cannot span its chord.
pub const LINE_INVALID_GEOMETRY: u32 = 2;

impl LineOutput {
    /// Fairlead tension magnitude √(H_F² + V_F²), N (as `LineSolution::fairlead_tension`).
    pub fn fairlead_tension(&self) -> f32 {
        self.hf.hypot(self.vf)
    }

    /// Anchor tension magnitude √(H_A² + V_A²), N (as `LineSolution::anchor_tension`).
    pub fn anchor_tension(&self) -> f32 {
        self.ha.hypot(self.va)
    }
}

/// The total mooring load of one realisation: force and moment about the displaced PRP,
/// inertial axes (as [`Wrench`](crate::model::frame::Wrench)).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct WrenchOutput {
    /// Force, N (w unused).
    pub force: [f32; 4],
    /// Moment, N·m (w unused).
    pub moment: [f32; 4],
}

// ---- Morison strips and wave kinematics (src/gpu/morison.rs, shaders/waves.wgsl,
// shaders/morison.wgsl) ----

/// The Morison model and the water of one dispatch (a uniform, 48 bytes):
/// [`Morison`](crate::model::morison::Morison) without its strips, and the water density.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct MorisonParams {
    /// Realisations in the batch.
    pub realisations: u32,
    /// Strips of the spar.
    pub strips: u32,
    /// Water density ρ, kg/m³.
    pub water_density: f32,
    /// Transverse drag coefficient C_d.
    pub drag: f32,
    /// Transverse added-mass coefficient C_a.
    pub added_mass: f32,
    /// Keel axial drag coefficient.
    pub keel_drag: f32,
    /// Keel height, body frame, m.
    pub keel_z: f32,
    /// Keel area π R², m².
    pub keel_area: f32,
    /// Keel added-mass volume, m³.
    pub keel_added_volume: f32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
    /// Padding.
    pub _pad2: u32,
}

/// One strip of the spar, f32 ([`Strip`](crate::model::spar::Strip)).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct StripGpu {
    /// Height of the strip's centre, body frame, m.
    pub z: f32,
    /// Axial length, m.
    pub length: f32,
    /// Diameter at the centre, m.
    pub diameter: f32,
    /// Mean cross-section area, m².
    pub area: f32,
    /// A(top) − A(bottom), m².
    pub area_change: f32,
}

impl From<&crate::model::spar::Strip> for StripGpu {
    fn from(s: &crate::model::spar::Strip) -> Self {
        Self {
            z: s.z as f32,
            length: s.length as f32,
            diameter: s.diameter as f32,
            area: s.area as f32,
            area_change: s.area_change as f32,
        }
    }
}

/// One realisation's sea: its range of [`WaveComponentGpu`] in the shared component buffer,
/// the depth and the current ([`Sea`](crate::model::waves::Sea)).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct SeaGpu {
    /// Index of the first component.
    pub first_component: u32,
    /// Number of components.
    pub components: u32,
    /// Water depth h, m.
    pub depth: f32,
    /// Current speed at the SWL, m/s.
    pub current_speed: f32,
    /// Power-law exponent of the current profile (0 for a uniform current).
    pub current_exponent: f32,
    /// cos of the current's direction.
    pub current_cos: f32,
    /// sin of the current's direction.
    pub current_sin: f32,
    /// Padding.
    pub _pad0: u32,
}

/// One wave component, f32, with the constants of `waves.rs`'s `Terms` folded in and its
/// time phase per time quantum τ as a 64-bit binary fraction of a turn (see
/// [`crate::gpu::morison`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct WaveComponentGpu {
    /// Angular frequency ω, rad/s.
    pub omega: f32,
    /// Wave number k, rad/m.
    pub k: f32,
    /// Phase φ reduced to [−π, π), rad.
    pub phase: f32,
    /// cos β of the direction of travel.
    pub cos_direction: f32,
    /// sin β of the direction of travel.
    pub sin_direction: f32,
    /// e^{−2kh}.
    pub e2: f32,
    /// Velocity amplitude ω a/(1 − e^{−2kh}), m/s.
    pub velocity_amplitude: f32,
    /// Pressure amplitude g a/(1 + e^{−2kh}), m²/s².
    pub pressure_amplitude: f32,
    /// High 32 bits of frac(ω τ/2π)·2⁶⁴.
    pub turns_hi: u32,
    /// Low 32 bits of frac(ω τ/2π)·2⁶⁴.
    pub turns_lo: u32,
    /// Depth z (m, SWL up) below which the component's terms are skipped as negligible
    /// ([`crate::gpu::morison`], "Skipped deep terms").
    pub skip_depth: f32,
}

/// One realisation's input to the Morison kernel: the platform [`Motion`] and the time
/// `t = step·τ + remainder`.
///
/// [`Motion`]: crate::model::frame::Motion
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct MorisonInput {
    /// The pose (DOFs of [`Pose::dofs`](crate::model::frame::Pose::dofs)).
    pub pose: PoseInput,
    /// PRP velocity, inertial, m/s (w unused).
    pub velocity: [f32; 4],
    /// Angular velocity, inertial, rad/s (w unused).
    pub angular_velocity: [f32; 4],
    /// Whole time quanta τ in t.
    pub step: u32,
    /// t − step·τ, s, in [0, τ).
    pub remainder: f32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
}

/// One realisation's Morison loads (`MorisonLoads`, f32) and the device's loop counts.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct MorisonOutput {
    /// Force, N (w unused).
    pub force: [f32; 4],
    /// Moment about the displaced PRP, N·m (w unused).
    pub moment: [f32; 4],
    /// Added mass about the displaced PRP, the upper triangle row by row:
    /// (0,0), (0,1) … (0,5), (1,1) … (5,5).
    pub added_mass: [f32; 21],
    /// Wet points (strips and keel) evaluated.
    pub wet_points: u32,
    /// Component terms summed over all wet points, counted in the loop so that a loop the
    /// driver cut short shows: `wet_points × components` when complete.
    pub component_terms: u32,
    /// Padding.
    pub _pad0: u32,
}

impl Default for MorisonOutput {
    fn default() -> Self {
        Self::zeroed()
    }
}

// ---- BEM rotor (src/gpu/bem.rs, shaders/bem.wgsl, shaders/airfoil.wgsl) ----

/// The rotor and solver settings of one BEM dispatch (a uniform, 80 bytes):
/// [`Rotor`](crate::model::bem::Rotor) less its tables, in f32.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct BemParams {
    /// Realisations in the batch.
    pub realisations: u32,
    /// Blades B.
    pub blades: u32,
    /// Elements per blade.
    pub elements: u32,
    /// Brent iterations run per element, all of them on every lane.
    pub brent_iterations: u32,
    /// The first `element_outputs` realisations also write their per-element solutions.
    pub element_outputs: u32,
    /// [`BEM_TIP_LOSS`] | [`BEM_HUB_LOSS`] | [`BEM_SWIRL`] | [`BEM_AXIAL_DRAG`] |
    /// [`BEM_TANGENTIAL_DRAG`] | [`BEM_SKEWED_WAKE`] | [`BEM_TOWER_POTENTIAL`] |
    /// [`BEM_TOWER_SHADOW`] | [`BEM_DYNAMIC_INFLOW`] | [`BEM_UNSTEADY_AIRFOIL`].
    pub flags: u32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
    /// Apex to blade root, m.
    pub hub_radius: f32,
    /// Apex to blade tip, m.
    pub tip_radius: f32,
    /// Precone, rad.
    pub precone: f32,
    /// Shaft tilt, rad.
    pub shaft_tilt: f32,
    /// Rotor apex in the body frame, m (w unused).
    pub apex: [f32; 4],
    /// Air density, kg/m³.
    pub air_density: f32,
    /// Bracket width at which Brent stops refining φ, rad.
    pub phi_tolerance: f32,
    /// Below this relative-velocity component an element gets no induction, m/s.
    pub min_velocity: f32,
    /// Padding.
    pub _pad2: u32,
}

/// [`BemParams::flags`]: Prandtl tip loss on.
pub const BEM_TIP_LOSS: u32 = 1;
/// [`BemParams::flags`]: Prandtl hub loss on.
pub const BEM_HUB_LOSS: u32 = 2;
/// [`BemParams::flags`]: tangential induction on.
pub const BEM_SWIRL: u32 = 4;
/// [`BemParams::flags`]: drag in the axial induction.
pub const BEM_AXIAL_DRAG: u32 = 8;
/// [`BemParams::flags`]: drag in the tangential induction.
pub const BEM_TANGENTIAL_DRAG: u32 = 16;
/// [`BemParams::flags`]: Pitt–Peters skewed-wake correction.
pub const BEM_SKEWED_WAKE: u32 = 32;
/// [`BemParams::flags`]: potential flow around the tower.
pub const BEM_TOWER_POTENTIAL: u32 = 64;
/// [`BemParams::flags`]: Powles' tower shadow.
pub const BEM_TOWER_SHADOW: u32 = 128;
/// [`BemParams::flags`]: Øye's dynamic inflow, the loads from the filter states of
/// `shaders/dynamic_inflow.wgsl` (the ensemble kernel only: the standalone kernel gives the
/// quasi-steady loads, as `bem::rotor_loads` without states).
pub const BEM_DYNAMIC_INFLOW: u32 = 256;
/// [`BemParams::flags`]: the HGM unsteady airfoil, C_l and C_d of the elements whose polar has
/// unsteady data from the states of `shaders/unsteady_airfoil.wgsl` (the ensemble kernel only:
/// the standalone kernel gives the static polar's, as `bem::rotor_loads` without states).
pub const BEM_UNSTEADY_AIRFOIL: u32 = 512;

/// One blade element, f32 ([`BladeElement`](crate::model::bem::BladeElement)).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct BladeElementGpu {
    /// Apex to element centre along the blade axis, m.
    pub r: f32,
    /// Element length, m.
    pub dr: f32,
    /// Chord, m.
    pub chord: f32,
    /// Aerodynamic twist, rad.
    pub twist: f32,
    /// Index into the polar table.
    pub polar: u32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
    /// Padding.
    pub _pad2: u32,
    /// The flexible blades' twisted shapes (Φ, Ψ) at the element
    /// ([`FlexibleBlades::elements`](crate::model::structure::blade::FlexibleBlades)): (Φ₁,
    /// Ψ₁, Φ₂, Ψ₂) of flap 1 and flap 2, then (Φ₃, Ψ₃) of edge 1; zero for rigid blades.
    pub shapes: [[f32; 4]; 2],
}

/// Where one polar's rows and its uniform-bin segment index lie in the shared tables.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct PolarGpu {
    /// First row in the row table.
    pub first_row: u32,
    /// Rows of this polar.
    pub rows: u32,
    /// First bin in the bin table.
    pub first_bin: u32,
    /// Bins of this polar's index.
    pub bins: u32,
    /// Bins per radian.
    pub bins_per_rad: f32,
    /// Forward steps that always reach the segment from a bin's start.
    pub steps: u32,
    /// The HGM unsteady airfoil's fully separated polar (C_l,fs; another entry of the
    /// table), or [`NO_POLAR`] for a polar without unsteady data and for the separated
    /// polars themselves ([`HgmAirfoil`](crate::model::unsteady_airfoil::HgmAirfoil)).
    pub separated: u32,
    /// The HGM zero-lift angle α₀ of the table, rad.
    pub alpha0: f32,
    /// The HGM attached-flow lift slope C_lα, 1/rad.
    pub lift_slope: f32,
    /// The static C_d at α₀.
    pub attached_drag: f32,
    /// Wagner constant A₁.
    pub a1: f32,
    /// Wagner constant A₂.
    pub a2: f32,
    /// Wagner constant b₁.
    pub b1: f32,
    /// Wagner constant b₂.
    pub b2: f32,
    /// Leading-edge pressure time constant T_p.
    pub t_p: f32,
    /// Separation-point time constant T_f.
    pub t_f0: f32,
}

/// [`PolarGpu::separated`]: no unsteady data.
pub const NO_POLAR: u32 = u32::MAX;

/// One row of a polar, f32.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct PolarRow {
    /// Angle of attack, rad.
    pub alpha: f32,
    /// Lift coefficient.
    pub cl: f32,
    /// Drag coefficient.
    pub cd: f32,
    /// Pitching-moment coefficient.
    pub cm: f32,
}

/// [`RotorState`](crate::model::bem::RotorState), f32.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct RotorStateGpu {
    /// Azimuth of blade 1, rad.
    pub azimuth: f32,
    /// Rotor speed, rad/s.
    pub speed: f32,
    /// Collective pitch, rad.
    pub pitch: f32,
    /// Padding.
    pub _pad0: u32,
}

/// [`Inflow`](crate::model::wind::Inflow), f32.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct InflowGpu {
    /// Speed at hub height, m/s.
    pub hub_speed: f32,
    /// Power-law shear exponent.
    pub shear_exponent: f32,
    /// Reference height, m.
    pub hub_height: f32,
    /// The realisation whose full field ([`FieldGpu`]) the rotor samples instead of the
    /// sheared profile, or [`NO_FIELD`].
    pub field: u32,
    /// Simulation time at which the field is sampled, s.
    pub time: f32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
    /// Padding.
    pub _pad2: u32,
}

/// [`InflowGpu::field`]: the rotor samples the sheared profile of the hub speed.
pub const NO_FIELD: u32 = u32::MAX;

/// One realisation's input to the BEM kernel: the platform
/// [`Motion`](crate::model::frame::Motion), the rotor state and the inflow.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct BemInput {
    /// Platform pose (DOFs).
    pub pose: PoseInput,
    /// PRP velocity, inertial, m/s (w unused).
    pub velocity: [f32; 4],
    /// Angular velocity, inertial, rad/s (w unused).
    pub angular_velocity: [f32; 4],
    /// Rotor state.
    pub rotor: RotorStateGpu,
    /// Inflow.
    pub inflow: InflowGpu,
}

/// One realisation's rotor loads (`RotorLoads` less Cp, Ct), with the device's loop count.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct BemOutput {
    /// Aerodynamic force on the rotor, inertial, N (w unused).
    pub force: [f32; 4],
    /// Its moment about the displaced PRP, inertial, N·m (w unused).
    pub moment: [f32; 4],
    /// Thrust along x_s, N.
    pub thrust: f32,
    /// Torque about x_s, N·m.
    pub torque: f32,
    /// Power torque × Ω, W.
    pub power: f32,
    /// Brent iterations the device ran over all elements, counted in the loop.
    pub iterations: u32,
    /// Elements solved by Brent (the others had |V_x| or |V_y| below `min_velocity`).
    pub solved: u32,
    /// Elements whose final bracket fails Brent's stopping test.
    pub not_converged: u32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
}

/// One element's solution ([`ElementSolution`](crate::model::bem::ElementSolution)), f32.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct ElementOutput {
    /// Inflow angle, rad.
    pub phi: f32,
    /// Angle of attack, rad.
    pub alpha: f32,
    /// Axial induction.
    pub a: f32,
    /// Tangential induction.
    pub a_prime: f32,
    /// Normal force per length, N/m.
    pub normal_force: f32,
    /// Tangential force per length, N/m.
    pub tangential_force: f32,
    /// Relative speed, m/s.
    pub relative_speed: f32,
    /// Ning's residual at φ.
    pub residual: f32,
    /// Final bracket width on φ, rad.
    pub phi_bracket: f32,
    /// Brent iterations run (the full budget, or 0 without induction).
    pub iterations: u32,
    /// 1 when the final bracket meets Brent's stopping test (or there is no induction).
    pub converged: u32,
    /// Padding.
    pub _pad0: u32,
}

impl From<&crate::model::bem::BladeElement> for BladeElementGpu {
    fn from(e: &crate::model::bem::BladeElement) -> Self {
        Self {
            r: e.r as f32,
            dr: e.dr as f32,
            chord: e.chord as f32,
            twist: e.twist as f32,
            polar: e.polar as u32,
            ..Default::default()
        }
    }
}

impl From<&crate::model::bem::RotorState> for RotorStateGpu {
    fn from(s: &crate::model::bem::RotorState) -> Self {
        Self {
            azimuth: s.azimuth as f32,
            speed: s.speed as f32,
            pitch: s.pitch as f32,
            _pad0: 0,
        }
    }
}

impl From<&crate::model::wind::Inflow> for InflowGpu {
    fn from(i: &crate::model::wind::Inflow) -> Self {
        Self {
            hub_speed: i.hub_speed as f32,
            shear_exponent: i.shear_exponent as f32,
            hub_height: i.hub_height as f32,
            field: NO_FIELD,
            ..Default::default()
        }
    }
}

impl BemInput {
    /// From the platform DOFs (as [`PoseInput::from_dofs`]), the PRP velocity and angular
    /// velocity (inertial), the rotor state and the inflow.
    pub fn new(
        dofs: &[f64; 6],
        velocity: &crate::model::frame::Vec3,
        angular_velocity: &crate::model::frame::Vec3,
        rotor: &crate::model::bem::RotorState,
        inflow: &crate::model::wind::Inflow,
    ) -> Self {
        let pad = |v: &crate::model::frame::Vec3| [v.x as f32, v.y as f32, v.z as f32, 0.0];
        Self {
            pose: PoseInput::from_dofs(dofs),
            velocity: pad(velocity),
            angular_velocity: pad(angular_velocity),
            rotor: rotor.into(),
            inflow: inflow.into(),
        }
    }
}

// ---- The coupled simulation (src/gpu/simulation.rs, shaders/kernels/simulate.wgsl) ----

/// Mass, centre of mass and inertia about the centre of mass, body frame, f32
/// ([`crate::model::rigid_body::MassProperties`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct MassGpu {
    /// kg.
    pub mass: f32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
    /// Padding.
    pub _pad2: u32,
    /// Centre of mass relative to the PRP, m (w unused).
    pub cg: [f32; 4],
    /// Inertia about the centre of mass, columns (w unused), kg·m².
    pub inertia: [[f32; 4]; 3],
}

/// Everything the simulation kernel needs beyond the load models' own data (a uniform).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct SimParams {
    /// Realisations in the batch.
    pub realisations: u32,
    /// Steps of the run.
    pub total_steps: u32,
    /// Steps between output samples.
    pub output_every: u32,
    /// RK4 stages and output evaluations per dispatch.
    pub evaluations: u32,
    /// Output channels.
    pub channels: u32,
    /// Fatigue channels.
    pub fatigue: u32,
    /// Turning points kept per fatigue channel.
    pub turning_capacity: u32,
    /// Output samples of the run.
    pub samples: u32,
    /// Step, s.
    pub dt: f32,
    /// m/s².
    pub gravity: f32,
    /// 1 when the gyroscopic moment is on.
    pub gyroscopic: u32,
    /// Mooring lines.
    pub lines: u32,
    /// Largest |roll| or |pitch| before a realisation diverges, rad.
    pub max_tilt: f32,
    /// Largest |heave|, m (the draft).
    pub max_heave: f32,
    /// Largest |rotor speed|, rad/s.
    pub max_rotor_speed: f32,
    /// Power-law wind shear exponent.
    pub shear_exponent: f32,
    /// Gearbox ratio N.
    pub gearbox_ratio: f32,
    /// J_r + N² J_g, kg·m².
    pub shaft_inertia: f32,
    /// J_r + N J_g, kg·m².
    pub spin_inertia: f32,
    /// J_r, kg·m².
    pub rotor_inertia: f32,
    /// Generator efficiency.
    pub generator_efficiency: f32,
    /// Rotor mass, kg.
    pub rotor_mass: f32,
    /// Tower-base height, body frame, m.
    pub tower_base_z: f32,
    /// Blade first mass moment about the root, kg·m.
    pub blade_first_moment: f32,
    /// Blade second mass moment about the root, kg·m².
    pub blade_second_moment: f32,
    /// Index of the first output sample of the analysis window: statistics and turning points
    /// take the samples from it on, a kept series every sample.
    pub window_start: u32,
    /// Tower-top (yaw bearing) height, body frame, m.
    pub tower_top_z: f32,
    /// Padding.
    pub _pad2: u32,
    /// The whole floating system.
    pub structure: MassGpu,
    /// Tower, nacelle and rotor above the tower base.
    pub topside: MassGpu,
    /// Nacelle and rotor on the yaw bearing.
    pub rna: MassGpu,
    /// OC3 additional linear damping, surge..yaw.
    pub damping: [[f32; 4]; 2],
    /// OC3 additional linear stiffness, surge..yaw.
    pub stiffness: [[f32; 4]; 2],
    /// 1 when the drivetrain's torsion is a DOF.
    pub torsion: u32,
    /// Its spring K, N·m/rad.
    pub torsion_spring: f32,
    /// Its damper C, N·m·s/rad.
    pub torsion_damping: f32,
    /// J_g, the generator's inertia about the high-speed shaft, kg·m².
    pub generator_inertia: f32,
    /// The flexible tower (all zero for the rigid one).
    pub tower: TowerGpu,
    /// The flexible blades (all zero for rigid ones).
    pub blades: BladesGpu,
}

/// The flexible blades' data ([`crate::model::structure::blade::FlexibleBlades`]; the kernel
/// compiled with them on, `shaders/bem.wgsl`'s `FLEXIBLE_BLADES`), f32: every
/// 3 × 3 matrix over the modes (flap 1, flap 2, edge 1) as its three columns (w unused),
/// every per-mode (Φ, Ψ) pair as one vec4 per mode (x Φ, y Ψ); the shapes at the elements are
/// [`BladeElementGpu::shapes`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct BladesGpu {
    /// Blades on the rotor.
    pub num_blades: u32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
    /// Padding.
    pub _pad2: u32,
    /// The shaft axis x_s, body frame (w unused).
    pub shaft: [f32; 4],
    /// Generalised mass M (the identity's row for a mode off).
    pub mass: [[f32; 4]; 3],
    /// Generalised stiffness K.
    pub stiffness: [[f32; 4]; 3],
    /// Generalised damping C.
    pub damping: [[f32; 4]; 3],
    /// Centrifugal stiffening per Ω², `K_c`.
    pub centrifugal: [[f32; 4]; 3],
    /// Axial stiffness of the weight per unit specific force along z_b, `K_g`.
    pub gravity_axial: [[f32; 4]; 3],
    /// `Σ m a_m b_n` for (a, b) in (Φ, Φ), (Φ, Ψ), (Ψ, Ψ), three columns each.
    pub products: [[f32; 4]; 9],
    /// `Σ m (Φ_m, Ψ_m)`.
    pub first: [[f32; 4]; 3],
    /// `Σ m R (Φ_m, Ψ_m)`.
    pub moment: [[f32; 4]; 3],
    /// The shapes at the tip.
    pub tip: [[f32; 4]; 3],
}

/// The flexible tower's matrices ([`crate::model::structure::tower::FlexibleTower`]), f32:
/// every per-mode vector as one vec4 per mode (w unused), every 4 × 4 matrix as its four
/// columns (mode b's column b).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct TowerGpu {
    /// 1 when any tower mode is a DOF.
    pub enabled: u32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
    /// Padding.
    pub _pad2: u32,
    /// Tower top, body frame, m (w unused).
    pub top: [f32; 4],
    /// Tower-top translation per unit coordinate `t_a`.
    pub top_translation: [[f32; 4]; 4],
    /// Tower-top rotation per unit coordinate `ω_a`.
    pub top_rotation: [[f32; 4]; 4],
    /// `S_a`.
    pub first_moment: [[f32; 4]; 4],
    /// `H_a` about the PRP.
    pub angular_moment: [[f32; 4]; 4],
    /// `S_a` of the nacelle and rotor.
    pub rna_first_moment: [[f32; 4]; 4],
    /// `H_a` of the nacelle and rotor, about the PRP.
    pub rna_angular_moment: [[f32; 4]; 4],
    /// `P_a = Σ m T_a rᵀ`, mode a's three columns at `3a..3a + 3`.
    pub centripetal: [[f32; 4]; 12],
    /// The rotor's non-spinning inertia about the apex, columns.
    pub rotor_inertia: [[f32; 4]; 3],
    /// Generalised mass.
    pub mass: [[f32; 4]; 4],
    /// Generalised stiffness.
    pub stiffness: [[f32; 4]; 4],
    /// Generalised damping.
    pub damping: [[f32; 4]; 4],
}

/// The mechanical states of [`crate::model::coupled::State`] and its blades' (the aerodynamic
/// states are in `shaders/bem.wgsl`'s `aero`), f32, vec4-padded.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct StateGpu {
    /// Surge, sway, heave, m.
    pub position: [f32; 4],
    /// Roll, pitch, yaw, rad.
    pub angles: [f32; 4],
    /// PRP velocity, inertial, m/s.
    pub velocity: [f32; 4],
    /// Angular velocity, inertial, rad/s.
    pub omega: [f32; 4],
    /// Rotor azimuth, rad (wrapped to [0, 2π) on the device).
    pub azimuth: f32,
    /// Rotor speed, rad/s.
    pub speed: f32,
    /// Drivetrain twist, rad (zero for a rigid shaft).
    pub twist: f32,
    /// Its rate, rad/s.
    pub twist_rate: f32,
    /// Tower modal coordinates FA1, FA2, SS1, SS2, m.
    pub tower: [f32; 4],
    /// Their rates, m/s.
    pub tower_rate: [f32; 4],
    /// Blade k's modal coordinates flap 1, flap 2, edge 1 (xyz, w unused), m; zero for
    /// rigid blades.
    pub blade: [[f32; 4]; 3],
    /// Their rates, m/s.
    pub blade_rate: [[f32; 4]; 3],
}

/// One realisation's progress between dispatches.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct SimState {
    /// State at the start of the step.
    pub x: StateGpu,
    /// Weighted sum of the RK4 stage derivatives so far.
    pub k_sum: StateGpu,
    /// The latest stage derivative.
    pub k_prev: StateGpu,
    /// Controller: filtered generator speed, speed-error integral, pitch, torque.
    pub controller: [f32; 4],
    /// Step about to be taken.
    pub step: u32,
    /// [`SIM_PHASE_SAMPLE`], or the RK4 stage (1 to 4, [`SIM_PHASE_K1`] first).
    pub phase: u32,
    /// [`SIM_RUNNING`], [`SIM_DONE`] or [`SIM_DIVERGED`].
    pub status: u32,
    /// Output samples taken.
    pub samples: u32,
    /// Slot of the kept series, or [`SIM_NOT_KEPT`].
    pub keep_slot: u32,
    /// Why it diverged: [`SIM_CAUSE_NONE`] or another `SIM_CAUSE_*`.
    pub cause: u32,
    /// The cause's number: state component, degrees, m, rpm or line.
    pub cause_value: f32,
    /// The step at whose start (or, for an absurd state, end) it failed.
    pub fail_step: u32,
}

/// Still running.
pub const SIM_RUNNING: u32 = 0;
/// Finished every step.
pub const SIM_DONE: u32 = 1;
/// Stopped early.
pub const SIM_DIVERGED: u32 = 2;
/// No series kept.
pub const SIM_NOT_KEPT: u32 = u32::MAX;

/// [`SimState::phase`]: before the step: its controller call, then stage 1, whose evaluation is
/// also the step's output sample (if due).
pub const SIM_PHASE_SAMPLE: u32 = 0;
/// [`SimState::phase`]: the first RK4 stage; the next three follow it.
pub const SIM_PHASE_K1: u32 = 1;

/// [`SimState::cause`]: not diverged.
pub const SIM_CAUSE_NONE: u32 = 0;
/// [`SimState::cause`]: a state component is not finite (value: its index in the state).
pub const SIM_CAUSE_NOT_FINITE: u32 = 1;
/// [`SimState::cause`]: roll beyond the tilt limit (value: degrees).
pub const SIM_CAUSE_ROLL: u32 = 2;
/// [`SimState::cause`]: pitch beyond the tilt limit (value: degrees).
pub const SIM_CAUSE_PITCH: u32 = 3;
/// [`SimState::cause`]: heave beyond the draft (value: m).
pub const SIM_CAUSE_HEAVE: u32 = 4;
/// [`SimState::cause`]: rotor speed beyond its limit (value: rpm).
pub const SIM_CAUSE_ROTOR_SPEED: u32 = 5;
/// [`SimState::cause`]: a mooring line could not be solved (value: its index).
pub const SIM_CAUSE_MOORING: u32 = 6;
/// [`SimState::cause`]: the coupled mass matrix is singular.
pub const SIM_CAUSE_SINGULAR: u32 = 7;
/// [`SimState::cause`]: the rotor would sample its wind field outside the chunk loaded on the
/// device (value: the simulation time, s).
pub const SIM_CAUSE_FIELD_WINDOW: u32 = 8;

/// One channel's running statistics (Welford), f32.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct ChannelStats {
    /// Smallest sample.
    pub min: f32,
    /// Largest sample.
    pub max: f32,
    /// Mean.
    pub mean: f32,
    /// Sum of squared deviations from the mean.
    pub m2: f32,
}

/// One fatigue channel's turning-point buffer state.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct TurningMeta {
    /// Points stored.
    pub count: u32,
    /// 1 when a reversal found the buffer full.
    pub overflowed: u32,
    /// Samples the stored points describe.
    pub samples: u32,
    /// Padding.
    pub _pad0: u32,
}

// ---- Hydrostatics, controller and wind (src/gpu/hydrostatics.rs, controller.rs, wind.rs;
// shaders/hydrostatics.wgsl, controller.wgsl, wind.wgsl) ----

/// The spar's hydrostatic constants (a uniform, 16 bytes), built by
/// [`HydrostaticsParams::new`] (src/gpu/hydrostatics.rs).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct HydrostaticsParams {
    /// Water density times gravity ρ g, N/m³.
    pub rho_g: f32,
    /// Keel height of the body, body frame, m.
    pub keel_z: f32,
    /// Top height of the body, body frame, m.
    pub top_z: f32,
    /// Cylinder and frustum pieces in the [`SparSectionGpu`] array.
    pub sections: u32,
}

/// One cylinder or frustum piece of the spar between two stations, f32.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct SparSectionGpu {
    /// Bottom station height, body frame, m.
    pub z0: f32,
    /// Top station height, body frame, m.
    pub z1: f32,
    /// Diameter at `z0`, m.
    pub diameter: f32,
    /// dD/dz along the piece (computed in f64).
    pub slope: f32,
    /// Volume ∫A dz of the pieces below `z0`, m³ (summed in f64).
    pub volume_below: f32,
    /// First moment ∫A z dz of the pieces below `z0`, m⁴ (summed in f64).
    pub moment_below: f32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
}

/// One pose's buoyancy ([`Buoyancy`](crate::model::hydrostatics::Buoyancy), f32).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct BuoyancyOutput {
    /// ρ g V ẑ, N (w unused).
    pub force: [f32; 4],
    /// Its moment about the displaced PRP, inertial, N·m (w unused).
    pub moment: [f32; 4],
    /// Centre of buoyancy, inertial, m (w unused).
    pub centre: [f32; 4],
    /// Submerged volume, m³.
    pub volume: f32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
    /// Padding.
    pub _pad2: u32,
}

/// The controller's parameters and its torque law's derived constants, f32 (a uniform, 96
/// bytes), built by [`ControllerGpu::new`] (src/gpu/controller.rs) from
/// [`ControllerParams`](crate::model::controller::ControllerParams) and its
/// [`TorqueLaw`](crate::model::controller::TorqueLaw). Generator side: rad, s, N·m, W.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct ControllerGpu {
    /// Corner frequency of the generator-speed filter, rad/s.
    pub corner_frequency: f32,
    /// Cut-in generator speed, rad/s.
    pub cut_in_speed: f32,
    /// Region 1½ / 2 boundary, rad/s.
    pub region2_speed: f32,
    /// Rated generator speed of the torque law, rad/s.
    pub rated_speed: f32,
    /// Region 2 gain K, N·m/(rad/s)².
    pub region2_gain: f32,
    /// Rated mechanical power, W.
    pub rated_power: f32,
    /// Maximum generator torque, N·m.
    pub max_torque: f32,
    /// Maximum torque rate, N·m/s.
    pub max_torque_rate: f32,
    /// Pitch above which the torque law is region 3, rad.
    pub region3_min_pitch: f32,
    /// [`CONTROLLER_CONSTANT_POWER`] or [`CONTROLLER_CONSTANT_TORQUE`].
    pub region3: u32,
    /// Reference generator speed of the pitch controller, rad/s.
    pub reference_speed: f32,
    /// Proportional gain at zero pitch, s.
    pub kp: f32,
    /// Integral gain at zero pitch.
    pub ki: f32,
    /// Pitch at which the pitch sensitivity has doubled, rad.
    pub kk: f32,
    /// Minimum pitch, rad.
    pub min_pitch: f32,
    /// Maximum pitch, rad.
    pub max_pitch: f32,
    /// Maximum pitch rate, rad/s.
    pub max_pitch_rate: f32,
    /// Synchronous speed of the region 2½ line, rad/s.
    pub synchronous_speed: f32,
    /// Slope of region 1½, N·m/(rad/s).
    pub slope15: f32,
    /// Slope of region 2½, N·m/(rad/s).
    pub slope25: f32,
    /// Region 2 / 2½ transition speed, rad/s.
    pub transition_speed: f32,
    /// Region-3 torque at the reference speed, N·m.
    pub rated_torque: f32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
}

/// [`ControllerGpu::region3`]: `T = P/ω_f` in region 3 (land-based baseline).
pub const CONTROLLER_CONSTANT_POWER: u32 = 0;
/// [`ControllerGpu::region3`]: `T = P/ω_ref` in region 3 (OC3-Hywind).
pub const CONTROLLER_CONSTANT_TORQUE: u32 = 1;

/// The controller's discrete states
/// ([`ControllerState`](crate::model::controller::ControllerState), f32).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct ControllerStateGpu {
    /// Filtered generator speed, rad/s.
    pub filtered_speed: f32,
    /// Integral of the speed error, rad.
    pub speed_error_integral: f32,
    /// Last pitch command, rad.
    pub pitch: f32,
    /// Last torque command, N·m.
    pub torque: f32,
}

impl From<&crate::model::controller::ControllerState> for ControllerStateGpu {
    fn from(s: &crate::model::controller::ControllerState) -> Self {
        Self {
            filtered_speed: s.filtered_speed as f32,
            speed_error_integral: s.speed_error_integral as f32,
            pitch: s.pitch as f32,
            torque: s.torque as f32,
        }
    }
}

impl From<&ControllerStateGpu> for crate::model::controller::ControllerState {
    fn from(s: &ControllerStateGpu) -> Self {
        Self {
            filtered_speed: s.filtered_speed as f64,
            speed_error_integral: s.speed_error_integral as f64,
            pitch: s.pitch as f64,
            torque: s.torque as f64,
        }
    }
}

/// One call of the standalone controller kernel: the state before it, the measured generator
/// speed and the time since the previous call.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct ControllerInput {
    /// The state before the call.
    pub state: ControllerStateGpu,
    /// Measured generator speed, rad/s.
    pub generator_speed: f32,
    /// Time since the previous call, s.
    pub dt: f32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
}

/// Where one realisation's hub-height wind record lies in the concatenated samples, built by
/// [`WindTables::new`](crate::gpu::wind::WindTables::new) from a
/// [`WindSeries`](crate::model::wind::WindSeries).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct WindGpu {
    /// Index of the record's first sample.
    pub first_sample: u32,
    /// Samples in the record (its period in samples; ≥ 1, 1 for a steady wind).
    pub samples: u32,
    /// 1/dt of the record, 1/s, rounded once from f64.
    pub inverse_dt: f32,
    /// Padding.
    pub _pad0: u32,
}

/// One realisation's full wind field on the device, built by
/// [`FieldStream`](crate::gpu::wind::FieldStream) from a
/// [`WindField`](crate::model::wind_field::WindField): its geometry, and the field steps of
/// the two chunk slots loaded now (the kernel reads one while the host writes the other).
/// Slot k holds the steps `slot_first[k] ..` `slot_first[k] + slot_steps`, counted unwrapped
/// (a periodic field's step k is its step k mod nt), each step every point (y fastest) and
/// component (u, v, w), from `sample_offset + k · slot_stride` in the field samples. `nt = 0`:
/// the realisation has no field.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct FieldGpu {
    /// Points across (y).
    pub ny: u32,
    /// Points up (z).
    pub nz: u32,
    /// Steps of the whole field (0: no field).
    pub nt: u32,
    /// 1 when the field is periodic in time (it wraps), 0 when it holds its end values.
    pub periodic: u32,
    /// Steps a slot holds.
    pub slot_steps: u32,
    /// First step of slot 0 (unwrapped), or [`FIELD_SLOT_EMPTY`].
    pub slot0_first: i32,
    /// First step of slot 1.
    pub slot1_first: i32,
    /// Index of slot 0's first sample.
    pub sample_offset: u32,
    /// Samples from slot 0 to slot 1.
    pub slot_stride: u32,
    /// 1/dy, 1/m.
    pub inverse_dy: f32,
    /// 1/dz, 1/m.
    pub inverse_dz: f32,
    /// 1/dt, 1/s.
    pub inverse_dt: f32,
    /// 1/(hub mean speed), the frozen-turbulence advection, s/m.
    pub inverse_speed: f32,
    /// Half the grid width, m.
    pub half_width: f32,
    /// Height of the lowest row above SWL, m.
    pub z_bottom: f32,
    /// The x of the grid plane at t = 0, m (0 for a periodic field, else half the width).
    pub x0: f32,
    /// Hub height of the field, m.
    pub hub_height: f32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
    /// Padding.
    pub _pad2: u32,
}

/// [`FieldGpu::slot0_first`]: a slot that holds no chunk yet (no step index reaches it).
pub const FIELD_SLOT_EMPTY: i32 = i32::MIN / 2;

/// One query of the standalone wind kernel: the hub-height speed of `realisation` at `t`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct WindQuery {
    /// Index of the realisation's [`WindGpu`].
    pub realisation: u32,
    /// Time, s.
    pub t: f32,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Infinite EA becomes zero compliance; the DOFs keep their order.
    #[test]
    fn conversions() {
        let p = LineProperties {
            length: 902.2,
            weight: 698.094,
            ea: f64::INFINITY,
            seabed_friction: 1.0,
        };
        assert_eq!(LineParams::from(&p).compliance, 0.0);
        let q = PoseInput::from_dofs(&[1.0, 2.0, 3.0, 0.1, 0.2, 0.3]);
        assert_eq!(q.translation, [1.0, 2.0, 3.0, 0.0]);
        assert_eq!(q.rotation, [0.1, 0.2, 0.3, 0.0]);
    }
}
