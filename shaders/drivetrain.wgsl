// The drivetrain's torsion DOF, f32: a port of src/model/structure/drivetrain.rs (its module
// docs have the two-inertia equations) and of the rigid shaft's rotor-speed equation in
// src/model/coupled.rs. common.wgsl is prepended by src/gpu/mod.rs.

// The rotor's and the generator's (low-speed side) accelerations, rad/s^2.
struct ShaftAccelerations {
    rotor: f32,
    generator: f32,
}

// K δ + C δ' (`Torsion::shaft_torque`), N m.
fn shaft_torque(x: StateGpu) -> f32 {
    return sim.torsion_spring * x.twist + sim.torsion_damping * x.twist_rate;
}

// The accelerations under the aerodynamic torque and the generator torque (high-speed shaft):
// the rigid shaft's (J_r + N^2 J_g) Omega' = Q - N T, or `Torsion::accelerations`.
fn shaft_accelerations(x: StateGpu, aero_torque: f32, generator_torque: f32) -> ShaftAccelerations {
    if sim.torsion == 0u {
        let a = (aero_torque - sim.gearbox_ratio * generator_torque) / sim.shaft_inertia;
        return ShaftAccelerations(a, a);
    }
    let shaft = shaft_torque(x);
    let n = sim.gearbox_ratio;
    return ShaftAccelerations(
        (aero_torque - shaft) / sim.rotor_inertia,
        (shaft - n * generator_torque) / (n * n * sim.generator_inertia),
    );
}

// The spinning parts' angular momentum about the shaft and its rate (`coupled::spin`):
// J_s Omega, J_s Omega' for a rigid shaft, J_r Omega_r + N J_g Omega_g with the torsion.
fn spin_about_shaft(x: StateGpu, acc: ShaftAccelerations) -> vec2<f32> {
    if sim.torsion == 0u {
        return vec2<f32>(sim.spin_inertia * x.speed, sim.spin_inertia * acc.rotor);
    }
    let geared = sim.gearbox_ratio * sim.generator_inertia;
    return vec2<f32>(
        sim.rotor_inertia * x.speed + geared * (x.speed - x.twist_rate),
        sim.rotor_inertia * acc.rotor + geared * acc.generator,
    );
}
