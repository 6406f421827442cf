// Structs shared between the CPU and the GPU. Each one mirrors a `#[repr(C)]` struct of
// src/gpu/layout.rs field by field; tests/gpu_layout.rs parses this file with naga and checks
// that every size and field offset equals the Rust one. Vectors are vec4-padded so that the
// WGSL storage layout (vec3 aligned to 16 bytes) and the Rust layout cannot drift apart.
// Their status, flag and cause codes are src/gpu/constants.rs `table`, generated and
// prepended to this file by src/gpu/mod.rs.

// Counts and the solver budget of one dispatch (src/gpu/layout.rs `Params`).
struct Params {
    // Poses in the batch.
    realisations: u32,
    // Lines of the mooring system.
    lines: u32,
    // Newton iterations run per line (fixed: every lane runs them all).
    max_iterations: u32,
    // Step halvings tried by the backtracking line search.
    max_halvings: u32,
    // Fraction of H_F or V_F one Newton step may remove at most.
    max_decrease: f32,
    // Residual below which a line counts as converged, relative to its length.
    relative_tolerance: f32,
    _pad0: u32,
    _pad1: u32,
}

// One homogeneous line (src/model/catenary.rs `LineProperties`).
struct LineParams {
    // Unstretched length L, m.
    length: f32,
    // Apparent weight in water per unit length w, N/m.
    weight: f32,
    // Extensional compliance 1/EA, 1/N (0 = inextensible; no infinities on the GPU).
    compliance: f32,
    // Seabed static-friction drag coefficient C_B.
    seabed_friction: f32,
}

// One line of the mooring system (src/model/catenary.rs `MooringLine`).
struct MooringLineGpu {
    properties: LineParams,
    // Anchor, inertial frame, m (w unused).
    anchor: vec4<f32>,
    // Fairlead, body frame relative to the PRP, m (w unused).
    fairlead: vec4<f32>,
}

// One realisation's platform pose (src/model/frame.rs `Pose::from_dofs`).
struct PoseInput {
    // Surge, sway, heave, m (w unused).
    translation: vec4<f32>,
    // Roll, pitch, yaw, rad (w unused); R = Rz(yaw) Ry(pitch) Rx(roll).
    rotation: vec4<f32>,
}

// One line's solution (src/model/catenary.rs `LineSolution`).
struct LineOutput {
    // Fairlead tension H_F, V_F and anchor tension H_A, V_A, N.
    hf: f32,
    vf: f32,
    ha: f32,
    va: f32,
    // Unstretched length on the seabed L_B, m.
    grounded_length: f32,
    // Final geometric residual max(|x - x_F|, |z - z_F|), m.
    residual: f32,
    // Newton iterations the device ran (the full budget, or 0 for the closed-form H_F = 0),
    // counted in the loop so that a loop cut short by the driver shows.
    iterations: u32,
    // LINE_OK, LINE_NOT_CONVERGED or LINE_INVALID_GEOMETRY.
    status: u32,
}

// The total mooring load of one realisation about the displaced PRP, inertial axes.
struct WrenchOutput {
    // Force, N (w unused).
    force: vec4<f32>,
    // Moment, N m (w unused).
    moment: vec4<f32>,
}

// Body → inertial rotation of `Pose::from_dofs` applied to a body vector:
// R = Rz(yaw) Ry(pitch) Rx(roll), the model paper's eq. 17–18.
fn rotate_body_to_inertial(angles: vec3<f32>, p: vec3<f32>) -> vec3<f32> {
    let cr = cos(angles.x);
    let sr = sin(angles.x);
    let cp = cos(angles.y);
    let sp = sin(angles.y);
    let cy = cos(angles.z);
    let sy = sin(angles.z);
    return vec3<f32>(
        cy * cp * p.x + (cy * sp * sr - sy * cr) * p.y + (cy * sp * cr + sy * sr) * p.z,
        sy * cp * p.x + (sy * sp * sr + cy * cr) * p.y + (sy * sp * cr - cy * sr) * p.z,
        -sp * p.x + cp * sr * p.y + cp * cr * p.z,
    );
}

// [e]x, the matrix of e x (src/model/rigid_body.rs `skew`).
fn cross_matrix(e: vec3<f32>) -> mat3x3<f32> {
    return mat3x3<f32>(
        vec3<f32>(0.0, e.z, -e.y),
        vec3<f32>(-e.z, 0.0, e.x),
        vec3<f32>(e.y, -e.x, 0.0),
    );
}

// ---- Morison strips and wave kinematics (src/gpu/morison.rs, shaders/waves.wgsl,
// shaders/morison.wgsl) ----

// The Morison model and the water of one dispatch (src/gpu/layout.rs `MorisonParams`).
struct MorisonParams {
    realisations: u32,
    strips: u32,
    // Water density rho, kg/m^3.
    water_density: f32,
    // Transverse drag and added-mass coefficients C_d, C_a; keel axial drag coefficient.
    drag: f32,
    added_mass: f32,
    keel_drag: f32,
    // Keel height (body frame, m), area pi R^2 (m^2), added-mass volume (m^3).
    keel_z: f32,
    keel_area: f32,
    keel_added_volume: f32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

// One strip of the spar (src/model/spar.rs `Strip`).
struct StripGpu {
    // Centre height (body frame), axial length, diameter at the centre, m.
    z: f32,
    length: f32,
    diameter: f32,
    // Mean cross-section area and A(top) - A(bottom), m^2.
    area: f32,
    area_change: f32,
}

// One realisation's sea: its components' range, the depth and the current.
struct SeaGpu {
    first_component: u32,
    components: u32,
    // Water depth h, m.
    depth: f32,
    // Current speed at the SWL (m/s), power-law exponent (0 = uniform), direction cos, sin.
    current_speed: f32,
    current_exponent: f32,
    current_cos: f32,
    current_sin: f32,
    _pad0: u32,
}

// One wave component with `Terms`' constants folded in (src/gpu/layout.rs `WaveComponentGpu`).
struct WaveComponentGpu {
    // omega (rad/s), k (rad/m), phase in [-pi, pi) (rad), direction cos and sin.
    omega: f32,
    k: f32,
    phase: f32,
    cos_direction: f32,
    sin_direction: f32,
    // e^{-2kh}; omega a/(1 - e^{-2kh}) (m/s); g a/(1 + e^{-2kh}) (m^2/s^2).
    e2: f32,
    velocity_amplitude: f32,
    pressure_amplitude: f32,
    // frac(omega tau / 2 pi) * 2^64, high and low words.
    turns_hi: u32,
    turns_lo: u32,
    // Depth (m) below which the component's terms are negligible and skipped.
    skip_depth: f32,
}

// One realisation's motion (src/model/frame.rs `Motion`) and time t = step * tau + remainder.
struct MorisonInput {
    pose: PoseInput,
    // PRP velocity and angular velocity, inertial (w unused).
    velocity: vec4<f32>,
    angular_velocity: vec4<f32>,
    step: u32,
    remainder: f32,
    _pad0: u32,
    _pad1: u32,
}

// One realisation's Morison loads (src/model/morison.rs `MorisonLoads`) and loop counts.
struct MorisonOutput {
    force: vec4<f32>,
    moment: vec4<f32>,
    // Added mass about the displaced PRP, upper triangle row by row.
    added_mass: array<f32, 21>,
    // Wet points evaluated; component terms summed (wet_points * components when complete).
    wet_points: u32,
    component_terms: u32,
    _pad0: u32,
}

// ---- BEM rotor (src/gpu/layout.rs `BemParams` … `ElementOutput`; shaders/bem.wgsl) ----

// The rotor and solver settings of one dispatch (a uniform).
struct BemParams {
    realisations: u32,
    blades: u32,
    // Elements per blade.
    elements: u32,
    // Brent iterations run per element (fixed: every lane runs them all).
    brent_iterations: u32,
    // The first `element_outputs` realisations also write their per-element solutions.
    element_outputs: u32,
    // BEM_TIP_LOSS | BEM_HUB_LOSS | BEM_SWIRL | BEM_AXIAL_DRAG | BEM_TANGENTIAL_DRAG.
    flags: u32,
    _pad0: u32,
    _pad1: u32,
    // Apex to blade root and to blade tip along the blade axis, m.
    hub_radius: f32,
    tip_radius: f32,
    // Precone and shaft tilt, rad.
    precone: f32,
    shaft_tilt: f32,
    // Rotor apex, body frame, m (w unused).
    apex: vec4<f32>,
    // kg/m^3.
    air_density: f32,
    // Bracket width at which Brent stops refining phi, rad.
    phi_tolerance: f32,
    // Below this |V_x| or |V_y| (m/s) an element gets no induction.
    min_velocity: f32,
    _pad2: u32,
}

// One blade element (src/model/bem.rs `BladeElement`).
struct BladeElementGpu {
    r: f32,
    dr: f32,
    chord: f32,
    twist: f32,
    polar: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
    // The flexible blades' twisted shapes at the element: (Phi, Psi) of flap 1 and flap 2,
    // then of edge 1 (zero for rigid blades).
    shapes: array<vec4<f32>, 2>,
}

// Where one polar's rows and its uniform-bin index lie in the shared tables.
struct PolarGpu {
    first_row: u32,
    rows: u32,
    first_bin: u32,
    bins: u32,
    bins_per_rad: f32,
    // Forward steps that always reach the segment from a bin's start.
    steps: u32,
    // The HGM unsteady airfoil (unsteady_airfoil.wgsl): its fully separated polar (an entry
    // of `polars`) or NO_POLAR, α₀ (rad), C_lα (1/rad), C_d(α₀), A₁, A₂, b₁, b₂, T_p, T_f.
    separated: u32,
    alpha0: f32,
    lift_slope: f32,
    attached_drag: f32,
    a1: f32,
    a2: f32,
    b1: f32,
    b2: f32,
    t_p: f32,
    t_f0: f32,
}

// One polar row: angle of attack (rad) and coefficients.
struct PolarRow {
    alpha: f32,
    cl: f32,
    cd: f32,
    cm: f32,
}

// src/model/bem.rs `RotorState`.
struct RotorStateGpu {
    azimuth: f32,
    speed: f32,
    pitch: f32,
    _pad0: u32,
}

// src/model/wind.rs `Inflow`, or the full field of realisation `field` at `time` (s)
// (NO_FIELD: the profile; src/gpu/layout.rs `InflowGpu`).
struct InflowGpu {
    hub_speed: f32,
    shear_exponent: f32,
    hub_height: f32,
    field: u32,
    time: f32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

// One realisation's motion, rotor state and inflow.
struct BemInput {
    pose: PoseInput,
    // PRP velocity and angular velocity, inertial (w unused).
    velocity: vec4<f32>,
    angular_velocity: vec4<f32>,
    rotor: RotorStateGpu,
    inflow: InflowGpu,
}

// One realisation's rotor loads and the device's loop count.
struct BemOutput {
    // Force and moment about the displaced PRP, inertial (w unused).
    force: vec4<f32>,
    moment: vec4<f32>,
    thrust: f32,
    torque: f32,
    power: f32,
    // Brent iterations run over all elements, counted in the loop.
    iterations: u32,
    // Elements solved by Brent; elements left with a bracket wider than the tolerance.
    solved: u32,
    not_converged: u32,
    _pad0: u32,
    _pad1: u32,
}

// One element's solution (src/model/bem.rs `ElementSolution`).
struct ElementOutput {
    phi: f32,
    alpha: f32,
    a: f32,
    a_prime: f32,
    normal_force: f32,
    tangential_force: f32,
    relative_speed: f32,
    residual: f32,
    phi_bracket: f32,
    // Brent iterations run (the full budget, or 0 without induction).
    iterations: u32,
    // 1 when the final bracket meets Brent's stopping test (or there is no induction).
    converged: u32,
    _pad0: u32,
}

// ---- The coupled simulation (src/gpu/simulation.rs; shaders/rigid_body.wgsl, structural.wgsl,
// coupled.wgsl, rk4.wgsl, kernels/simulate.wgsl) ----

// Mass, centre of mass and inertia about the centre of mass, body frame
// (src/model/rigid_body.rs `MassProperties`).
struct MassGpu {
    mass: f32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
    // Centre of mass relative to the PRP, m (w unused).
    cg: vec4<f32>,
    // Inertia about the centre of mass, columns (w unused), kg m^2.
    inertia: array<vec4<f32>, 3>,
}

// Everything the simulation needs beyond the load models' own data (model group, `sim`).
struct SimParams {
    realisations: u32,
    // Steps of the run; output sample every `output_every` steps.
    total_steps: u32,
    output_every: u32,
    // RK4 stages and output evaluations run per dispatch (the loop budget).
    evaluations: u32,
    // Output channels; fatigue channels (their indices in `fatigue_channels`); turning points
    // kept per fatigue channel; output samples of a kept series.
    channels: u32,
    fatigue: u32,
    turning_capacity: u32,
    samples: u32,
    // Step, s; gravity, m/s^2; 1 when the gyroscopic moment is on; mooring lines.
    dt: f32,
    gravity: f32,
    gyroscopic: u32,
    lines: u32,
    // Divergence limits: |roll|, |pitch| (rad), |heave| (m, the draft), |rotor speed| (rad/s).
    max_tilt: f32,
    max_heave: f32,
    max_rotor_speed: f32,
    // Power-law shear exponent of the wind.
    shear_exponent: f32,
    // Drivetrain (src/model/rigid_body.rs `Drivetrain`): gearbox ratio N, J_r + N^2 J_g,
    // J_r + N J_g, J_r (kg m^2), efficiency, rotor mass (kg).
    gearbox_ratio: f32,
    shaft_inertia: f32,
    spin_inertia: f32,
    rotor_inertia: f32,
    generator_efficiency: f32,
    rotor_mass: f32,
    // Tower-base height (body frame, m); blade first and second mass moments about the root.
    tower_base_z: f32,
    blade_first_moment: f32,
    blade_second_moment: f32,
    // First output sample of the analysis window: statistics and turning points from it on,
    // a kept series every sample.
    window_start: u32,
    // Tower-top (yaw bearing) height, body frame, m.
    tower_top_z: f32,
    _pad2: u32,
    // The whole floating system, the topside above the tower base, the nacelle and rotor on
    // the yaw bearing.
    structure: MassGpu,
    topside: MassGpu,
    rna: MassGpu,
    // OC3's additional linear damping and stiffness, surge..yaw (w of the second unused).
    damping: array<vec4<f32>, 2>,
    stiffness: array<vec4<f32>, 2>,
    // The drivetrain's torsion DOF (src/model/structure/drivetrain.rs): on (1), K, C; the
    // generator's inertia J_g (high-speed shaft, kg m^2).
    torsion: u32,
    torsion_spring: f32,
    torsion_damping: f32,
    generator_inertia: f32,
    tower: TowerGpu,
    blades: BladesGpu,
}

// The flexible blades (src/model/structure/blade.rs `FlexibleBlades`, src/gpu/layout.rs
// `BladesGpu`): 3 x 3 matrices over (flap 1, flap 2, edge 1) as columns, per-mode (Phi, Psi)
// pairs one vec4 per mode (x Phi, y Psi); read only by the kernel compiled with
// FLEXIBLE_BLADES (bem.wgsl).
struct BladesGpu {
    num_blades: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
    shaft: vec4<f32>,
    mass: array<vec4<f32>, 3>,
    stiffness: array<vec4<f32>, 3>,
    damping: array<vec4<f32>, 3>,
    centrifugal: array<vec4<f32>, 3>,
    gravity_axial: array<vec4<f32>, 3>,
    products: array<vec4<f32>, 9>,
    first: array<vec4<f32>, 3>,
    moment: array<vec4<f32>, 3>,
    tip: array<vec4<f32>, 3>,
}

// The flexible tower (src/model/structure/tower.rs `FlexibleTower`, src/gpu/layout.rs
// `TowerGpu`): per-mode vectors one vec4 per mode (w unused), 4 x 4 matrices as columns,
// P_a as columns 3a..3a+2 of `centripetal`; all zero for the rigid tower.
struct TowerGpu {
    enabled: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
    top: vec4<f32>,
    top_translation: array<vec4<f32>, 4>,
    top_rotation: array<vec4<f32>, 4>,
    first_moment: array<vec4<f32>, 4>,
    angular_moment: array<vec4<f32>, 4>,
    rna_first_moment: array<vec4<f32>, 4>,
    rna_angular_moment: array<vec4<f32>, 4>,
    centripetal: array<vec4<f32>, 12>,
    rotor_inertia: array<vec4<f32>, 3>,
    mass: array<vec4<f32>, 4>,
    stiffness: array<vec4<f32>, 4>,
    damping: array<vec4<f32>, 4>,
}

// The mechanical and the blades' continuous states (src/model/coupled.rs `State`), w
// components unused.
struct StateGpu {
    position: vec4<f32>,
    angles: vec4<f32>,
    velocity: vec4<f32>,
    omega: vec4<f32>,
    azimuth: f32,
    speed: f32,
    // Drivetrain twist (rad) and its rate, zero for a rigid shaft.
    twist: f32,
    twist_rate: f32,
    // Tower modal coordinates FA1, FA2, SS1, SS2 (m) and their rates.
    tower: vec4<f32>,
    tower_rate: vec4<f32>,
    // Blade k's modal coordinates flap 1, flap 2, edge 1 (xyz, m) and their rates; zero for
    // rigid blades.
    blade: array<vec4<f32>, 3>,
    blade_rate: array<vec4<f32>, 3>,
}

// One realisation's progress, kept between dispatches: the state at the start of the step,
// the RK4 stage sums, the controller's states (filtered speed, integral, pitch, torque) and
// where it stands.
struct SimState {
    x: StateGpu,
    k_sum: StateGpu,
    k_prev: StateGpu,
    controller: vec4<f32>,
    // Step about to be taken; SIM_PHASE_*; SIM_RUNNING, SIM_DONE or SIM_DIVERGED.
    step: u32,
    phase: u32,
    status: u32,
    // Output samples taken; slot of the kept series (SIM_NOT_KEPT when none).
    samples: u32,
    keep_slot: u32,
    // Why and when it diverged: SIM_CAUSE_*, its number (component, degrees, m, rpm, line),
    // the step at whose start (or, for a state found absurd, end) it failed.
    cause: u32,
    cause_value: f32,
    fail_step: u32,
}

// One channel's running statistics (Welford; src/stats/running.rs `Running`).
struct ChannelStats {
    min: f32,
    max: f32,
    mean: f32,
    m2: f32,
}

// One fatigue channel's turning-point buffer (src/stats/rainflow.rs `TurningPoints`).
struct TurningMeta {
    count: u32,
    overflowed: u32,
    samples: u32,
    _pad0: u32,
}

// ---- Hydrostatics, controller and wind (src/gpu/hydrostatics.rs, controller.rs, wind.rs;
// shaders/hydrostatics.wgsl, controller.wgsl, wind.wgsl) ----

// The spar's hydrostatic constants (src/gpu/layout.rs `HydrostaticsParams`, a uniform).
struct HydrostaticsParams {
    // Water density times gravity rho g, N/m^3.
    rho_g: f32,
    // Keel and top heights of the body, body frame, m.
    keel_z: f32,
    top_z: f32,
    // Cylinder and frustum pieces in `spar_sections`.
    sections: u32,
}

// One cylinder or frustum piece of the spar between two stations (src/model/spar.rs `Spar`).
struct SparSectionGpu {
    // Bottom and top station heights, body frame, m.
    z0: f32,
    z1: f32,
    // Diameter at z0 (m) and its slope dD/dz along the piece.
    diameter: f32,
    slope: f32,
    // Volume ∫A dz (m^3) and first moment ∫A z dz (m^4) of the pieces below z0 (f64 sums).
    volume_below: f32,
    moment_below: f32,
    _pad0: u32,
    _pad1: u32,
}

// One pose's buoyancy (src/model/hydrostatics.rs `Buoyancy`).
struct BuoyancyOutput {
    // rho g V z-hat (N) and its moment about the displaced PRP (N m), inertial (w unused).
    force: vec4<f32>,
    moment: vec4<f32>,
    // Centre of buoyancy, inertial, m (w unused).
    centre: vec4<f32>,
    // Submerged volume, m^3.
    volume: f32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

// The controller's parameters and its torque law's derived constants, f32 (src/gpu/layout.rs
// `ControllerGpu`, a uniform; src/model/controller.rs `ControllerParams`, `TorqueLaw`).
// Generator side: rad, s, N m, W.
struct ControllerGpu {
    // Speed-filter corner frequency, rad/s.
    corner_frequency: f32,
    // Cut-in, region 1½/2 and rated (region 2½/3) generator speeds of the torque law.
    cut_in_speed: f32,
    region2_speed: f32,
    rated_speed: f32,
    // Region 2 gain K, N m/(rad/s)^2; rated power, W.
    region2_gain: f32,
    rated_power: f32,
    // Torque cap (N m) and rate limit (N m/s).
    max_torque: f32,
    max_torque_rate: f32,
    // Pitch above which the torque law is region 3, rad.
    region3_min_pitch: f32,
    // CONTROLLER_CONSTANT_POWER or CONTROLLER_CONSTANT_TORQUE.
    region3: u32,
    // Reference speed of the pitch controller, rad/s; gains K_P (s), K_I, theta_K (rad).
    reference_speed: f32,
    kp: f32,
    ki: f32,
    kk: f32,
    // Pitch limits (rad) and rate limit (rad/s).
    min_pitch: f32,
    max_pitch: f32,
    max_pitch_rate: f32,
    // `TorqueLaw`: region 2½ synchronous speed, region 1½ and 2½ slopes, region 2/2½
    // transition speed, region-3 torque at the reference speed.
    synchronous_speed: f32,
    slope15: f32,
    slope25: f32,
    transition_speed: f32,
    rated_torque: f32,
    _pad0: u32,
    _pad1: u32,
}

// The controller's discrete states (src/model/controller.rs `ControllerState`).
struct ControllerStateGpu {
    // Filtered generator speed, rad/s.
    filtered_speed: f32,
    // Integral of the speed error, rad.
    speed_error_integral: f32,
    // Last pitch (rad) and torque (N m) commands.
    pitch: f32,
    torque: f32,
}

// One call of the standalone controller kernel: the state before, the measured generator
// speed (rad/s) and the time since the previous call (s).
struct ControllerInput {
    state: ControllerStateGpu,
    generator_speed: f32,
    dt: f32,
    _pad0: u32,
    _pad1: u32,
}

// Where one realisation's hub-height wind record lies in `wind_samples`
// (src/gpu/layout.rs `WindGpu`; src/model/wind.rs `WindSeries`).
struct WindGpu {
    // Index of its first sample and the number of samples (the period, in samples; >= 1).
    first_sample: u32,
    samples: u32,
    // 1/dt of the record, 1/s (rounded once from f64).
    inverse_dt: f32,
    _pad0: u32,
}

// One realisation's full wind field and its two loaded chunk slots (src/gpu/layout.rs
// `FieldGpu`, which documents the fields; src/model/wind_field.rs `WindField`). nt = 0: none.
struct FieldGpu {
    ny: u32,
    nz: u32,
    nt: u32,
    periodic: u32,
    slot_steps: u32,
    slot0_first: i32,
    slot1_first: i32,
    sample_offset: u32,
    slot_stride: u32,
    inverse_dy: f32,
    inverse_dz: f32,
    inverse_dt: f32,
    inverse_speed: f32,
    half_width: f32,
    z_bottom: f32,
    x0: f32,
    hub_height: f32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

// One query of the standalone wind kernel: the speed of `realisation` at t (s).
struct WindQuery {
    realisation: u32,
    t: f32,
}
