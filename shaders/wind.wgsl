// The wind of each realisation, f32. The hub-height series: a port of src/model/wind.rs
// `WindSeries::speed_at`, the periodic linear interpolation of a record sampled at a fixed
// step (a steady wind is a one-sample record). Every realisation has its own record: a
// `WindGpu` in `winds` says where its samples lie in `wind_samples` (all records
// concatenated), how many there are and the inverse of its step.
// Differences from the CPU, for f32: s = t/Δt is formed as t · (1/Δt), with 1/Δt rounded
// once on the host, because a WGSL product is correctly rounded while its quotient may be
// off by 2.5 ulp; the record's period is applied to the integer sample index, which is exact,
// instead of to s, so the fraction s − ⌊s⌋ is exact too. The full field below. No loops.
// common.wgsl is prepended to this file by src/gpu/mod.rs.

@group(ENVIRONMENT_GROUP) @binding(WINDS_BINDING) var<storage, read> winds: array<WindGpu>;
@group(ENVIRONMENT_GROUP) @binding(WIND_SAMPLES_BINDING) var<storage, read> wind_samples: array<f32>;

// Hub-height wind speed (m/s) of realisation `realisation` at time t (s): its record
// linearly interpolated, periodic in t (the record's end joins its start).
fn hub_speed(realisation: u32, t: f32) -> f32 {
    let wind = winds[realisation];
    let s = t * wind.inverse_dt;
    let cell = floor(s);
    let n = i32(wind.samples);
    // rem_euclid on the sample index (WGSL % takes the dividend's sign); exact for
    // |s| < 2³¹, i.e. t < 2³¹ dt (3.4 years at 0.05 s).
    let i = (i32(cell) % n + n) % n;
    let a = wind_samples[wind.first_sample + u32(i)];
    let b = wind_samples[wind.first_sample + u32((i + 1) % n)];
    return a + (s - cell) * (b - a);
}

// ---- The full field (src/model/wind_field.rs `WindField::velocity`) ----
// Each realisation with a field has a `FieldGpu` in `fields` and two chunk slots in
// `field_samples`, which the host fills in turn (src/gpu/wind.rs `FieldStream`): a slot holds a
// span of the field's steps, unwrapped (a periodic field's step k is its step k mod nt), so the
// time cell of a sample is the CPU's without a wrap. Differences from the CPU, for f32: the
// divisions by dy, dz, dt and the mean speed are products with their inverses, rounded once on
// the host; the field time s (steps) is an f32 whose ulp at 600 s (12 000 steps of 0.05 s) is
// 2⁻¹⁰ of a step, so the time interpolation is off by up to that fraction of a step's change
// (≈ 3e-4 m/s for 0.3 m/s a step). A sample whose steps no loaded slot holds reads slot 0's nearest step (never memory
// outside the slots); `field_window_holds` tells the kernel to stop that realisation first.

@group(ENVIRONMENT_GROUP) @binding(FIELDS_BINDING) var<storage, read> fields: array<FieldGpu>;
@group(ENVIRONMENT_GROUP) @binding(FIELD_SAMPLES_BINDING) var<storage, read> field_samples: array<f32>;

// The cell [i0, i1] of an axis of n nodes that holds the fractional index s, and the fraction
// within it, s clamped to the axis (src/model/wind_field.rs `cell`).
struct AxisCell {
    i0: i32,
    i1: i32,
    f: f32,
}

fn cell(s: f32, n: u32) -> AxisCell {
    if n == 1u {
        return AxisCell(0, 0, 0.0);
    }
    let c = clamp(s, 0.0, f32(n - 1u));
    let i = min(i32(floor(c)), i32(n) - 2);
    return AxisCell(i, i + 1, c - f32(i));
}

// The time cell of field time s (steps): unwrapped for a periodic field, clamped to the
// record otherwise.
fn time_cell(field: FieldGpu, s: f32) -> AxisCell {
    if field.periodic != 0u {
        let i = floor(s);
        return AxisCell(i32(i), i32(i) + 1, s - i);
    }
    return cell(s, field.nt);
}

// Field time (steps) of the point at x (m) at time t (s): `TimeShifted = t + (x₀ − x)/V`.
fn field_time(field: FieldGpu, x: f32, t: f32) -> f32 {
    return (t + (field.x0 - x) * field.inverse_speed) * field.inverse_dt;
}

// Whether the slot starting at unwrapped step `first` holds steps first_step ..= last_step.
fn slot_holds(field: FieldGpu, first: i32, first_step: i32, last_step: i32) -> bool {
    return first_step >= first && last_step < first + i32(field.slot_steps);
}

// Index in `field_samples` of step `c.i0` of a loaded slot that holds c.i0 and c.i1 (slot 0's
// nearest step when none does).
fn step_sample(field: FieldGpu, c: AxisCell) -> u32 {
    let plane = field.ny * field.nz * 3u;
    if slot_holds(field, field.slot1_first, c.i0, c.i1) {
        return field.sample_offset + field.slot_stride + u32(c.i0 - field.slot1_first) * plane;
    }
    let k = clamp(c.i0 - field.slot0_first, 0, i32(field.slot_steps) - 1 - (c.i1 - c.i0));
    return field.sample_offset + u32(k) * plane;
}

// (u, v, w) at grid column iy, row iz of the step whose samples start at `step`.
fn field_node(field: FieldGpu, step: u32, iy: i32, iz: i32) -> vec3<f32> {
    let i = step + (u32(iz) * field.ny + u32(iy)) * 3u;
    return vec3<f32>(field_samples[i], field_samples[i + 1u], field_samples[i + 2u]);
}

// One step's (u, v, w) bilinear in (y, z), as `plane` of `WindField::velocity`.
fn field_plane(field: FieldGpu, step: u32, y: AxisCell, z: AxisCell) -> vec3<f32> {
    let a = field_node(field, step, y.i0, z.i0);
    let b = field_node(field, step, y.i1, z.i0);
    let c = field_node(field, step, y.i0, z.i1);
    let d = field_node(field, step, y.i1, z.i1);
    let low = a + y.f * (b - a);
    let high = c + y.f * (d - c);
    return low + z.f * (high - low);
}

// (u, v, w) of realisation r's field at the inertial point p (m) at time t (s), m/s: bilinear in
// (y, z), linear in time, frozen-turbulence advection, edge values held beyond the grid
// (src/model/wind_field.rs `WindField::velocity`).
fn field_velocity(r: u32, p: vec3<f32>, t: f32) -> vec3<f32> {
    let field = fields[r];
    let time = time_cell(field, field_time(field, p.x, t));
    let y = cell((p.y + field.half_width) * field.inverse_dy, field.ny);
    let z = cell((p.z - field.z_bottom) * field.inverse_dz, field.nz);
    let first = step_sample(field, time);
    let a = field_plane(field, first, y, z);
    let b = field_plane(field, first + u32(time.i1 - time.i0) * field.ny * field.nz * 3u, y, z);
    return a + time.f * (b - a);
}

// Whether one loaded slot of realisation r's field holds every step that points between
// x_min and x_max (inertial, m) sample at time t (s); true without a field. Field time
// falls as x grows, and each f32 operation of `field_time` is monotone, so the two ends
// bound every point's steps.
fn field_window_holds(r: u32, t: f32, x_min: f32, x_max: f32) -> bool {
    let field = fields[r];
    if field.nt == 0u {
        return true;
    }
    let first = time_cell(field, field_time(field, x_max, t)).i0;
    let last = time_cell(field, field_time(field, x_min, t)).i1;
    return slot_holds(field, field.slot0_first, first, last)
        || slot_holds(field, field.slot1_first, first, last);
}

// The realisation whose field the rotor of realisation r samples (`InflowGpu::field`).
fn field_of(r: u32) -> u32 {
    if fields[r].nt == 0u {
        return NO_FIELD;
    }
    return r;
}

// The wind at the undisplaced hub point (0, 0, hub height) at t, m/s: the hub-point series
// along x, or the field there (src/model/wind.rs `Wind::hub_velocity`: OpenFAST's
// Wind1VelX/Y/Z).
fn hub_wind(r: u32, t: f32) -> vec3<f32> {
    let field = fields[r];
    if field.nt == 0u {
        return vec3<f32>(hub_speed(r, t), 0.0, 0.0);
    }
    return field_velocity(r, vec3<f32>(0.0, 0.0, field.hub_height), t);
}
