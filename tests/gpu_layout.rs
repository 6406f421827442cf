//! The CPU↔GPU structs of src/gpu/layout.rs against their WGSL declarations in
//! shaders/common.wgsl: naga (the WGSL front end wgpu itself uses) computes each struct's
//! size and member offsets, and they must equal Rust's `size_of`/`offset_of!` with the same
//! field names in the same order. Also checks that every kernel source parses and validates,
//! so a shader error fails on a machine without any GPU, and that every constant and binding
//! the host and the kernels share comes from the one table of src/gpu/constants.rs: its
//! generated WGSL reads back as the Rust values, no shader declares one by hand or binds a
//! global by a literal number, and the channel columns are the kernel's output slots.

use fowt::gpu::layout::*;
use fowt::gpu::{COMMON_WGSL, catenary_source};
use std::mem::{offset_of, size_of};

/// Name, size and (field, offset) list of one Rust struct.
struct RustLayout {
    name: &'static str,
    size: usize,
    fields: Vec<(&'static str, usize)>,
}

macro_rules! rust_layout {
    ($t:ident { $($f:ident),* $(,)? }) => {
        RustLayout {
            name: stringify!($t),
            size: size_of::<$t>(),
            fields: vec![$((stringify!($f), offset_of!($t, $f))),*],
        }
    };
}

/// Every shared struct. A struct added to common.wgsl without an entry here fails below.
fn rust_layouts() -> Vec<RustLayout> {
    vec![
        rust_layout!(Params {
            realisations,
            lines,
            max_iterations,
            max_halvings,
            max_decrease,
            relative_tolerance,
            _pad0,
            _pad1
        }),
        rust_layout!(LineParams {
            length,
            weight,
            compliance,
            seabed_friction
        }),
        rust_layout!(MooringLineGpu {
            properties,
            anchor,
            fairlead
        }),
        rust_layout!(PoseInput {
            translation,
            rotation
        }),
        rust_layout!(LineOutput {
            hf,
            vf,
            ha,
            va,
            grounded_length,
            residual,
            iterations,
            status
        }),
        rust_layout!(WrenchOutput { force, moment }),
        // Morison strips and wave kinematics.
        rust_layout!(MorisonParams {
            realisations,
            strips,
            water_density,
            drag,
            added_mass,
            keel_drag,
            keel_z,
            keel_area,
            keel_added_volume,
            _pad0,
            _pad1,
            _pad2
        }),
        rust_layout!(StripGpu {
            z,
            length,
            diameter,
            area,
            area_change
        }),
        rust_layout!(SeaGpu {
            first_component,
            components,
            depth,
            current_speed,
            current_exponent,
            current_cos,
            current_sin,
            _pad0
        }),
        rust_layout!(WaveComponentGpu {
            omega,
            k,
            phase,
            cos_direction,
            sin_direction,
            e2,
            velocity_amplitude,
            pressure_amplitude,
            turns_hi,
            turns_lo,
            skip_depth
        }),
        rust_layout!(MorisonInput {
            pose,
            velocity,
            angular_velocity,
            step,
            remainder,
            _pad0,
            _pad1
        }),
        rust_layout!(MorisonOutput {
            force,
            moment,
            added_mass,
            wet_points,
            component_terms,
            _pad0
        }),
        // BEM rotor.
        rust_layout!(BemParams {
            realisations,
            blades,
            elements,
            brent_iterations,
            element_outputs,
            flags,
            _pad0,
            _pad1,
            hub_radius,
            tip_radius,
            precone,
            shaft_tilt,
            apex,
            air_density,
            phi_tolerance,
            min_velocity,
            _pad2
        }),
        rust_layout!(BladeElementGpu {
            r,
            dr,
            chord,
            twist,
            polar,
            _pad0,
            _pad1,
            _pad2,
            shapes
        }),
        rust_layout!(PolarGpu {
            first_row,
            rows,
            first_bin,
            bins,
            bins_per_rad,
            steps,
            separated,
            alpha0,
            lift_slope,
            attached_drag,
            a1,
            a2,
            b1,
            b2,
            t_p,
            t_f0
        }),
        rust_layout!(PolarRow { alpha, cl, cd, cm }),
        rust_layout!(RotorStateGpu {
            azimuth,
            speed,
            pitch,
            _pad0
        }),
        rust_layout!(InflowGpu {
            hub_speed,
            shear_exponent,
            hub_height,
            field,
            time,
            _pad0,
            _pad1,
            _pad2
        }),
        rust_layout!(BemInput {
            pose,
            velocity,
            angular_velocity,
            rotor,
            inflow
        }),
        rust_layout!(BemOutput {
            force,
            moment,
            thrust,
            torque,
            power,
            iterations,
            solved,
            not_converged,
            _pad0,
            _pad1
        }),
        rust_layout!(ElementOutput {
            phi,
            alpha,
            a,
            a_prime,
            normal_force,
            tangential_force,
            relative_speed,
            residual,
            phi_bracket,
            iterations,
            converged,
            _pad0
        }),
        // The coupled simulation.
        rust_layout!(MassGpu {
            mass,
            _pad0,
            _pad1,
            _pad2,
            cg,
            inertia
        }),
        rust_layout!(SimParams {
            realisations,
            total_steps,
            output_every,
            evaluations,
            channels,
            fatigue,
            turning_capacity,
            samples,
            dt,
            gravity,
            gyroscopic,
            lines,
            max_tilt,
            max_heave,
            max_rotor_speed,
            shear_exponent,
            gearbox_ratio,
            shaft_inertia,
            spin_inertia,
            rotor_inertia,
            generator_efficiency,
            rotor_mass,
            tower_base_z,
            blade_first_moment,
            blade_second_moment,
            window_start,
            tower_top_z,
            _pad2,
            structure,
            topside,
            rna,
            damping,
            stiffness,
            torsion,
            torsion_spring,
            torsion_damping,
            generator_inertia,
            tower,
            blades
        }),
        rust_layout!(BladesGpu {
            num_blades,
            _pad0,
            _pad1,
            _pad2,
            shaft,
            mass,
            stiffness,
            damping,
            centrifugal,
            gravity_axial,
            products,
            first,
            moment,
            tip
        }),
        rust_layout!(TowerGpu {
            enabled,
            _pad0,
            _pad1,
            _pad2,
            top,
            top_translation,
            top_rotation,
            first_moment,
            angular_moment,
            rna_first_moment,
            rna_angular_moment,
            centripetal,
            rotor_inertia,
            mass,
            stiffness,
            damping
        }),
        rust_layout!(StateGpu {
            position,
            angles,
            velocity,
            omega,
            azimuth,
            speed,
            twist,
            twist_rate,
            tower,
            tower_rate,
            blade,
            blade_rate
        }),
        rust_layout!(SimState {
            x,
            k_sum,
            k_prev,
            controller,
            step,
            phase,
            status,
            samples,
            keep_slot,
            cause,
            cause_value,
            fail_step
        }),
        rust_layout!(ChannelStats { min, max, mean, m2 }),
        rust_layout!(TurningMeta {
            count,
            overflowed,
            samples,
            _pad0
        }),
    ]
    .into_iter()
    .chain(model_layouts())
    .collect()
}

#[test]
fn wgsl_structs_match_rust_layout() {
    let module = naga::front::wgsl::parse_str(COMMON_WGSL).expect("common.wgsl parses");
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).expect("layouts computed");
    let rust = rust_layouts();
    let mut seen = Vec::new();
    for (handle, ty) in module.types.iter() {
        let naga::TypeInner::Struct { members, span } = &ty.inner else {
            continue;
        };
        let name = ty.name.as_deref().expect("named struct");
        let r = rust
            .iter()
            .find(|r| r.name == name)
            .unwrap_or_else(|| panic!("WGSL struct {name} has no Rust twin in rust_layouts()"));
        assert_eq!(*span as usize, r.size, "{name}: WGSL size vs Rust size_of");
        assert_eq!(
            layouter[handle].size, *span,
            "{name}: naga layouter vs span"
        );
        let wgsl: Vec<(&str, usize)> = members
            .iter()
            .map(|m| (m.name.as_deref().unwrap(), m.offset as usize))
            .collect();
        assert_eq!(wgsl, r.fields, "{name}: WGSL vs Rust (field, offset)");
        seen.push(name.to_string());
    }
    for r in &rust {
        assert!(
            seen.iter().any(|s| s == r.name),
            "{} not declared in common.wgsl",
            r.name
        );
    }
}

/// Uniform buffers need a size that is a multiple of 16 bytes (WGSL §14.4.4 address-space
/// layout constraints for `uniform`).
#[test]
fn params_fits_a_uniform() {
    assert_eq!(size_of::<Params>() % 16, 0);
}

// ---- Hydrostatics, controller and wind (src/gpu/hydrostatics.rs, controller.rs, wind.rs) ----

/// The structs of the hydrostatics, controller and wind ports, chained onto
/// [`rust_layouts`].
fn model_layouts() -> Vec<RustLayout> {
    vec![
        rust_layout!(HydrostaticsParams {
            rho_g,
            keel_z,
            top_z,
            sections
        }),
        rust_layout!(SparSectionGpu {
            z0,
            z1,
            diameter,
            slope,
            volume_below,
            moment_below,
            _pad0,
            _pad1
        }),
        rust_layout!(BuoyancyOutput {
            force,
            moment,
            centre,
            volume,
            _pad0,
            _pad1,
            _pad2
        }),
        rust_layout!(ControllerGpu {
            corner_frequency,
            cut_in_speed,
            region2_speed,
            rated_speed,
            region2_gain,
            rated_power,
            max_torque,
            max_torque_rate,
            region3_min_pitch,
            region3,
            reference_speed,
            kp,
            ki,
            kk,
            min_pitch,
            max_pitch,
            max_pitch_rate,
            synchronous_speed,
            slope15,
            slope25,
            transition_speed,
            rated_torque,
            _pad0,
            _pad1
        }),
        rust_layout!(ControllerStateGpu {
            filtered_speed,
            speed_error_integral,
            pitch,
            torque
        }),
        rust_layout!(ControllerInput {
            state,
            generator_speed,
            dt,
            _pad0,
            _pad1
        }),
        rust_layout!(WindGpu {
            first_sample,
            samples,
            inverse_dt,
            _pad0
        }),
        rust_layout!(WindQuery { realisation, t }),
        rust_layout!(FieldGpu {
            ny,
            nz,
            nt,
            periodic,
            slot_steps,
            slot0_first,
            slot1_first,
            sample_offset,
            slot_stride,
            inverse_dy,
            inverse_dz,
            inverse_dt,
            inverse_speed,
            half_width,
            z_bottom,
            x0,
            hub_height,
            _pad0,
            _pad1,
            _pad2
        }),
    ]
}

/// Parses and validates a complete kernel source, printing naga's diagnostic on failure.
fn validated(name: &str, source: &str) -> naga::Module {
    let module = naga::front::wgsl::parse_str(source)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .unwrap_or_else(|e| panic!("{name} invalid: {e:?}"));
    module
}

/// The uniforms of the model ports have sizes that are multiples of 16 bytes.
#[test]
fn model_uniforms_fit() {
    assert_eq!(size_of::<HydrostaticsParams>() % 16, 0);
    assert_eq!(size_of::<ControllerGpu>() % 16, 0);
}

/// Every kernel as wgpu will compile it parses and validates: the simulation kernel joins
/// every model file into one module, so a name two model files both declare fails here.
#[test]
fn every_kernel_validates() {
    for (name, source) in &kernels() {
        let module = validated(name, source);
        assert!(
            module.entry_points.iter().any(|e| e.name == "main"),
            "{name}"
        );
    }
}

/// Every kernel's name and complete source, as wgpu compiles it.
fn kernels() -> [(&'static str, String); 8] {
    [
        (
            "simulate (thread per realisation)",
            fowt::gpu::simulation_source(fowt::gpu::kernels::SIMULATE_THREAD),
        ),
        (
            "simulate (workgroup per realisation)",
            fowt::gpu::simulation_source(fowt::gpu::kernels::SIMULATE_WORKGROUP),
        ),
        ("catenary", catenary_source()),
        ("morison", fowt::gpu::morison_source()),
        ("bem", fowt::gpu::bem_source()),
        ("hydrostatics", fowt::gpu::hydrostatics_kernel_source()),
        ("controller", fowt::gpu::controller_kernel_source()),
        ("wind", fowt::gpu::wind_kernel_source()),
    ]
}

/// The workgroup kernel's workgroup memory as the host counts it (src/gpu/simulation.rs
/// `LOADS_BYTES`, `REQUEST_BYTES`) is naga's layout of its structs.
#[test]
fn workgroup_memory_is_counted_right() {
    use fowt::gpu::simulation::{LOADS_BYTES, REQUEST_BYTES};
    let source = fowt::gpu::simulation_source(fowt::gpu::kernels::SIMULATE_WORKGROUP);
    let module = validated("simulate (workgroup)", &source);
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).expect("layouts computed");
    let size = |name: &str| {
        let (handle, _) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("no struct {name}"));
        layouter[handle].size
    };
    assert_eq!(size("Loads"), LOADS_BYTES);
    assert_eq!(size("Request"), REQUEST_BYTES);
}

// ---- The shared constants and bindings (src/gpu/constants.rs) ----

use fowt::channels::{FIXED_CHANNELS, Fixed, channels};
use fowt::gpu::constants::{self, MAX_CHANNELS, MAX_LINES, Value};
use std::collections::HashMap;

/// The value of a constant's initialiser as naga evaluated it.
fn naga_value(module: &naga::Module, init: naga::Handle<naga::Expression>) -> Value {
    match &module.global_expressions[init] {
        naga::Expression::Literal(naga::Literal::U32(v)) => Value::U32(*v),
        naga::Expression::Literal(naga::Literal::F32(v)) => Value::F32(*v),
        naga::Expression::Compose { components, .. } => Value::F32Array(
            components
                .iter()
                .map(|&c| match naga_value(module, c) {
                    Value::F32(x) => x,
                    other => panic!("array element {other:?} is not an f32"),
                })
                .collect(),
        ),
        other => panic!("unexpected initialiser {other:?}"),
    }
}

/// A value's bits: f32s compared bit for bit, so a NaN or a rounded digit cannot pass.
fn bits(v: &Value) -> Vec<u32> {
    match v {
        Value::U32(u) => vec![*u],
        Value::F32(x) => vec![x.to_bits()],
        Value::F32Array(xs) => xs.iter().map(|x| x.to_bits()).collect(),
    }
}

/// The named constants of `module` that `keep` selects, with their values.
fn module_constants(module: &naga::Module, keep: impl Fn(&str) -> bool) -> HashMap<String, Value> {
    module
        .constants
        .iter()
        .filter_map(|(_, c)| {
            let name = c.name.clone().expect("named constant");
            keep(&name).then(|| (name, naga_value(module, c.init)))
        })
        .collect()
}

/// The generated block parses and validates on its own, and naga reads back every table
/// entry with exactly the Rust value (type and bits): the block's literals lose nothing.
#[test]
fn generated_constants_are_the_rust_values() {
    let table = constants::table();
    let module = validated("constants", &constants::wgsl());
    let wgsl = module_constants(&module, |_| true);
    assert_eq!(wgsl.len(), table.len(), "one WGSL constant per table entry");
    for c in &table {
        let v = wgsl
            .get(&c.name)
            .unwrap_or_else(|| panic!("{} not declared", c.name));
        assert_eq!(
            std::mem::discriminant(v),
            std::mem::discriminant(&c.value),
            "{}: type",
            c.name
        );
        assert_eq!(
            bits(v),
            bits(&c.value),
            "{}: {v:?} vs {:?}",
            c.name,
            c.value
        );
    }
    // The CPU's f64 constants reach the kernels rounded to the nearest f32.
    let get = |name: &str| bits(&wgsl[name]);
    assert_eq!(
        get("PHI_EPSILON"),
        vec![(fowt::model::bem::PHI_EPSILON as f32).to_bits()]
    );
    let widths = fowt::model::bem::WARM_HALF_WIDTHS.map(|w| (w as f32).to_bits());
    assert_eq!(get("WARM_HALF_WIDTHS"), widths.to_vec());
}

/// Every `.wgsl` file under shaders/, with its path relative to it.
fn shader_files() -> Vec<(String, String)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut files = Vec::new();
    for dir in [root.clone(), root.join("kernels")] {
        for e in std::fs::read_dir(&dir).expect("shaders/ readable") {
            let path = e.expect("directory entry").path();
            if path.extension().is_some_and(|x| x == "wgsl") {
                let name = path.strip_prefix(&root).unwrap().display().to_string();
                files.push((name, std::fs::read_to_string(&path).expect("readable")));
            }
        }
    }
    files.sort();
    assert!(files.len() >= 22, "found {} shader files", files.len());
    files
}

/// No shader declares a table constant by hand (it would shadow the generated one, or
/// fail to compile only once assembled).
#[test]
fn no_shader_declares_a_shared_constant() {
    let names = table_by_name();
    for (file, source) in shader_files() {
        for line in source.lines() {
            let line = line.trim_start();
            let Some(rest) = line
                .strip_prefix("const ")
                .or_else(|| line.strip_prefix("override "))
            else {
                continue;
            };
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            assert!(
                !names.contains_key(&name),
                "{file} declares {name}, a constant of src/gpu/constants.rs"
            );
        }
    }
}

/// One resource declaration of a shader file: `@group(G) @binding(B) var<…> name`.
#[derive(Debug)]
struct Declared {
    file: String,
    group: String,
    binding: String,
    name: String,
}

/// The text between `open` and the next `)` after it.
fn argument<'a>(line: &'a str, open: &str) -> Option<&'a str> {
    let start = line.find(open)? + open.len();
    let len = line[start..].find(')')?;
    Some(&line[start..start + len])
}

/// Every resource declaration of every shader file.
fn declared_bindings() -> Vec<Declared> {
    let mut out = Vec::new();
    for (file, source) in shader_files() {
        for line in source.lines().filter(|l| l.contains("@binding(")) {
            let group = argument(line, "@group(").unwrap_or_else(|| panic!("{file}: {line}"));
            let binding = argument(line, "@binding(").unwrap();
            let after = &line[line.find("> ").unwrap_or_else(|| panic!("{file}: {line}")) + 2..];
            let name = after[..after.find(':').unwrap()].trim();
            out.push(Declared {
                file: file.clone(),
                group: group.to_string(),
                binding: binding.to_string(),
                name: name.to_string(),
            });
        }
    }
    out
}

/// The table of src/gpu/constants.rs by name.
fn table_by_name() -> HashMap<String, Value> {
    constants::table()
        .into_iter()
        .map(|c| (c.name, c.value))
        .collect()
}

/// Every global's group and binding name a table constant, never a number: the group one
/// of the three, the binding `NAME_BINDING` for the global `name` (a standalone kernel's
/// input and output array `INPUT_BINDING`, `OUTPUT_BINDING`), so the host's `entry` calls,
/// which use the same names, bind what the kernel reads. Every binding of the table is used.
#[test]
fn every_binding_is_named_by_the_table() {
    let table = table_by_name();
    let declared = declared_bindings();
    for d in &declared {
        assert!(
            ["MODEL_GROUP", "IO_GROUP", "ENVIRONMENT_GROUP"].contains(&d.group.as_str()),
            "{}: {} in @group({})",
            d.file,
            d.name,
            d.group
        );
        let own = format!("{}_BINDING", d.name.to_uppercase());
        let standalone_io = d.file.starts_with("kernels/")
            && !d.file.contains("simulate")
            && d.group == "IO_GROUP"
            && ["INPUT_BINDING", "OUTPUT_BINDING"].contains(&d.binding.as_str());
        assert!(
            d.binding == own || standalone_io,
            "{}: {} at @binding({}), expected {own}",
            d.file,
            d.name,
            d.binding
        );
        assert!(table.contains_key(&d.binding), "{}: {}", d.file, d.binding);
    }
    for name in table.keys().filter(|n| n.ends_with("_BINDING")) {
        assert!(
            declared.iter().any(|d| &d.binding == name),
            "{name} binds no global"
        );
    }
}

/// In every kernel as compiled, each global sits at the numbers of the table constants its
/// declaration names, and no two globals share a binding.
#[test]
fn every_kernel_binds_at_the_table_numbers() {
    let table = table_by_name();
    let number = |name: &str| match table[name] {
        Value::U32(v) => v,
        ref other => panic!("{name} = {other:?}"),
    };
    let mut names: HashMap<String, (u32, u32)> = HashMap::new();
    for d in declared_bindings() {
        let at = (number(&d.group), number(&d.binding));
        let before = names.insert(d.name.clone(), at);
        assert!(before.is_none_or(|b| b == at), "{}: {}", d.file, d.name);
    }
    for (kernel, source) in &kernels() {
        let module = validated(kernel, source);
        let mut seen = HashMap::new();
        for (_, g) in module.global_variables.iter() {
            let Some(b) = &g.binding else { continue };
            let name = g.name.clone().expect("named global");
            assert_eq!(
                Some(&(b.group, b.binding)),
                names.get(&name),
                "{kernel}: {name}"
            );
            if let Some(other) = seen.insert((b.group, b.binding), name.clone()) {
                panic!("{kernel}: {name} and {other} share {b:?}");
            }
        }
        assert!(!seen.is_empty(), "{kernel} binds nothing");
    }
}

/// The channel list of src/channels.rs is the kernel's output slots: every fixed channel's
/// column is its `CH_` constant in the compiled ensemble kernel, the line tensions follow at
/// FIXED_CHANNELS, every mooring the kernel accepts fits MAX_CHANNELS, the channels the
/// kernel writes as one vector are consecutive columns, and the kernel names every slot it
/// writes.
#[test]
fn channel_columns_are_the_kernels_slots() {
    let source = fowt::gpu::simulation_source(fowt::gpu::kernels::SIMULATE_THREAD);
    let names = table_by_name();
    let kernel = module_constants(&validated("simulate", &source), |n| names.contains_key(n));
    let u32_of = |name: &str| match kernel.get(name) {
        Some(Value::U32(v)) => *v as usize,
        other => panic!("{name}: {other:?}"),
    };
    assert_eq!(u32_of("MAX_CHANNELS"), MAX_CHANNELS);
    assert_eq!(u32_of("FIXED_CHANNELS"), FIXED_CHANNELS);
    assert_eq!(FIXED_CHANNELS, 39, "the fixed channels of `fowt run`");
    for &f in Fixed::ALL {
        assert_eq!(u32_of(&format!("CH_{}", f.name())), f.index(), "{f:?}");
    }
    for lines in 0..=MAX_LINES {
        let list = channels(lines);
        assert_eq!(list.len(), FIXED_CHANNELS + 2 * lines);
        assert!(list.len() <= MAX_CHANNELS, "{lines} lines");
        for &f in Fixed::ALL {
            assert_eq!(list[f.index()].name, f.name());
        }
        for i in 0..lines {
            assert_eq!(list[FIXED_CHANNELS + i].name, format!("FAIRTEN{}", i + 1));
            let anchor = &list[FIXED_CHANNELS + lines + i].name;
            assert_eq!(*anchor, format!("ANCHTEN{}", i + 1));
        }
        // The flexible tower's channels follow the tensions, as the kernel writes them.
        let flexible = fowt::channels::with_tower(lines, true);
        assert!(
            flexible.len() <= MAX_CHANNELS,
            "{lines} lines, flexible tower"
        );
        for (i, name) in fowt::channels::TOWER_CHANNELS.iter().enumerate() {
            assert_eq!(flexible[FIXED_CHANNELS + 2 * lines + i].name, *name);
        }
    }
    use Fixed::*;
    for run in [
        [PtfmSurge, PtfmSway, PtfmHeave],
        [PtfmRoll, PtfmPitch, PtfmYaw],
        [PtfmTVxt, PtfmTVyt, PtfmTVzt],
        [PtfmTAxt, PtfmTAyt, PtfmTAzt],
        [YawBrFxp, YawBrFyp, YawBrFzp],
        [YawBrMxp, YawBrMyp, YawBrMzp],
    ] {
        let first = run[0].index();
        let columns: Vec<usize> = run.iter().map(|c| c.index()).collect();
        assert_eq!(columns, vec![first, first + 1, first + 2], "{run:?}");
    }
    let simulate = fowt::gpu::kernels::SIMULATE;
    let by_number = simulate
        .match_indices("v[")
        .any(|(i, _)| simulate[i + 2..].starts_with(|c: char| c.is_ascii_digit()));
    assert!(
        !by_number,
        "kernels/simulate.wgsl writes a channel slot by number"
    );
}
