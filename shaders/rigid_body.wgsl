// Rigid-body terms about the PRP, f32: a function-by-function port of
// src/model/rigid_body.rs (the model paper's eq. 29-37; its module docs have the derivation).
// 6x6 matrices are `Mat6`, indexed [row][column]; 3x3 ones are WGSL matrices, [column][row].
// Differences from the CPU: the mass matrix (with the flexible tower's rows, `MatSys`) is
// solved by an unpivoted Cholesky factorisation written out here (nalgebra's on the CPU; the
// same algorithm), failing on a pivot <= 0; the
// Euler-rate inverse is the closed form of E^-1, failing where cos(pitch) = 0.
// common.wgsl is prepended by src/gpu/mod.rs.

alias Mat6 = array<array<f32, 6>, 6>;

// A force and a moment about the displaced PRP, inertial axes (src/model/frame.rs `Wrench`).
struct Wrench {
    force: vec3<f32>,
    moment: vec3<f32>,
}

fn wrench_add(a: Wrench, b: Wrench) -> Wrench {
    return Wrench(a.force + b.force, a.moment + b.moment);
}

fn mat3_of(columns: array<vec4<f32>, 3>) -> mat3x3<f32> {
    return mat3x3<f32>(columns[0].xyz, columns[1].xyz, columns[2].xyz);
}

// Inertia about the PRP (the body origin) by the parallel-axis theorem,
// I + m (|d|^2 1 - d d^T), d the centre of mass (`MassProperties::inertia_about`).
fn inertia_about_prp(m: MassGpu) -> mat3x3<f32> {
    let d = m.cg.xyz;
    let shift = mat3x3<f32>(
        vec3<f32>(dot(d, d), 0.0, 0.0),
        vec3<f32>(0.0, dot(d, d), 0.0),
        vec3<f32>(0.0, 0.0, dot(d, d)),
    ) - mat3x3<f32>(d * d.x, d * d.y, d * d.z);
    return mat3_of(m.inertia) + m.mass * shift;
}

// [[m 1, -m [R c]x], [m [R c]x, R I_prp R^T]] (`MassProperties::mass_matrix`).
fn mass_matrix(m: MassGpu, rot: mat3x3<f32>) -> Mat6 {
    let x = cross_matrix(rot * m.cg.xyz);
    let ip = rot * inertia_about_prp(m) * transpose(rot);
    var out: Mat6;
    for (var i = 0u; i < 3u; i++) {
        out[i][i] = m.mass;
        for (var j = 0u; j < 3u; j++) {
            out[i][j + 3u] = -m.mass * x[j][i];
            out[i + 3u][j] = m.mass * x[j][i];
            out[i + 3u][j + 3u] = ip[j][i];
        }
    }
    return out;
}

// Gravity on the mass at its displaced centre (`MassProperties::weight`).
fn weight(m: MassGpu, rot: mat3x3<f32>, gravity: f32) -> Wrench {
    let force = vec3<f32>(0.0, 0.0, -m.mass * gravity);
    return Wrench(force, cross(rot * m.cg.xyz, force));
}

// The velocity-dependent inertial terms m w x (w x R c) and w x (I w)
// (`MassProperties::velocity_terms`).
fn velocity_terms(m: MassGpu, rot: mat3x3<f32>, omega: vec3<f32>) -> Wrench {
    let rc = rot * m.cg.xyz;
    let ip = rot * inertia_about_prp(m) * transpose(rot);
    return Wrench(m.mass * cross(omega, cross(omega, rc)), cross(omega, ip * omega));
}

// The coupled system's mass matrix over the platform's six DOFs and the tower's modes
// (src/model/coupled.rs `flexible_accelerations`), [row][column]; the rigid model fills the
// tower's block with the identity and no coupling, which leaves the platform's rows of the
// factorisation and the solution what the 6 x 6 solve gives.
alias MatSys = array<array<f32, SYSTEM_DOFS>, SYSTEM_DOFS>;

struct Solution {
    x: array<f32, SYSTEM_DOFS>,
    ok: bool,
}

// Solves M x = b by Cholesky (`rigid_body::accelerations`, `flexible_accelerations`); `ok`
// is false when M is not positive definite.
fn cholesky_solve(mass: MatSys, b: array<f32, SYSTEM_DOFS>) -> Solution {
    var l: MatSys;
    var ok = true;
    for (var j = 0u; j < SYSTEM_DOFS; j++) {
        var d = mass[j][j];
        for (var k = 0u; k < j; k++) {
            d -= l[j][k] * l[j][k];
        }
        ok = ok && d > 0.0;
        let ljj = sqrt(max(d, 1e-30));
        l[j][j] = ljj;
        for (var i = j + 1u; i < SYSTEM_DOFS; i++) {
            var s = mass[i][j];
            for (var k = 0u; k < j; k++) {
                s -= l[i][k] * l[j][k];
            }
            l[i][j] = s / ljj;
        }
    }
    var y: array<f32, SYSTEM_DOFS>;
    for (var i = 0u; i < SYSTEM_DOFS; i++) {
        var s = b[i];
        for (var k = 0u; k < i; k++) {
            s -= l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
    }
    var x: array<f32, SYSTEM_DOFS>;
    for (var n = 0u; n < SYSTEM_DOFS; n++) {
        let i = SYSTEM_DOFS - 1u - n;
        var s = y[i];
        for (var k = i + 1u; k < SYSTEM_DOFS; k++) {
            s -= l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
    return Solution(x, ok);
}

struct EulerRates {
    rates: vec3<f32>,
    ok: bool,
}

// Roll, pitch and yaw rates from the angular velocity w = E q' (`euler_rates`), with
// E = [[c_y c_p, -s_y, 0], [s_y c_p, c_y, 0], [-s_p, 0, 1]] inverted in closed form:
// roll' = (c_y w_x + s_y w_y) / c_p, pitch' = c_y w_y - s_y w_x, yaw' = w_z + s_p roll'.
fn euler_rates(angles: vec3<f32>, omega: vec3<f32>) -> EulerRates {
    let sp = sin(angles.y);
    let cp = cos(angles.y);
    let sy = sin(angles.z);
    let cy = cos(angles.z);
    let roll = (cy * omega.x + sy * omega.y) / cp;
    return EulerRates(vec3<f32>(roll, cy * omega.y - sy * omega.x, omega.z + sp * roll), cp != 0.0);
}
