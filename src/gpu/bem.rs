//! BEM rotor loads of a batch of realisations on the GPU: `shaders/bem.wgsl` (with
//! `shaders/airfoil.wgsl`), the f32 port of [`crate::model::bem::rotor_loads`].
//!
//! The rotor (elements, polars and their segment indices) is uploaded once in read-only
//! storage; each [`BemKernel::run`] uploads one [`BemInput`] per realisation (platform
//! motion, rotor state, inflow), dispatches `⌈n/64⌉` workgroups of one invocation per
//! realisation, and maps back one [`BemOutput`] per realisation and, for the first
//! `element_outputs` realisations, one [`ElementOutput`] per blade and element
//! (realisation-major, then blade-major as `RotorLoads::elements`).
//!
//! One thread per realisation loops over its B × n elements (51 for the NREL 5 MW): simple,
//! and enough to prove parity. Workgroup per realisation (one lane per element, a workgroup
//! reduction of the wrench) is the later step of issue 4 once the ensemble runs many steps
//! per dispatch and the decomposition can be measured (DESIGN.md §2).
//!
//! Every element is a cold start (Ning's bracketing) followed by the full Brent budget
//! [`BRENT_ITERATIONS`] of the CPU solver, so control flow is uniform across lanes.

use crate::gpu::buffers::{
    bind_group, check_binding_size, compute_pipeline, encode_dispatches, entry, output_buffer,
    read_back, staging_for, storage, uniform, workgroups,
};
use crate::gpu::constants::{
    AERO_BINDING, BEM_BINDING, BEM_PHI_BINDING, ELEMENT_OUT_BINDING, ELEMENTS_BINDING,
    INPUT_BINDING, IO_GROUP, KERNEL_WORKGROUP_SIZE, MODEL_GROUP, OUTPUT_BINDING,
    POLAR_BINS_BINDING, POLAR_ROWS_BINDING, POLARS_BINDING, TOWER_STATIONS_BINDING,
};
use crate::gpu::context::{GpuContext, GpuError};
use crate::gpu::layout::{
    BEM_AXIAL_DRAG, BEM_DYNAMIC_INFLOW, BEM_HUB_LOSS, BEM_SKEWED_WAKE, BEM_SWIRL,
    BEM_TANGENTIAL_DRAG, BEM_TIP_LOSS, BEM_TOWER_POTENTIAL, BEM_TOWER_SHADOW, BEM_UNSTEADY_AIRFOIL,
    BemInput, BemOutput, BemParams, BladeElementGpu, ElementOutput, NO_POLAR, PolarGpu, PolarRow,
};
use crate::model::airfoil::Polar;
use crate::model::bem::{BRENT_ITERATIONS, MIN_VELOCITY, Rotor};
use crate::model::structure::blade::FlexibleBlades;
use crate::model::tower_influence::Tower;
use crate::model::unsteady_airfoil::HgmAirfoil;
use std::f64::consts::PI;
use thiserror::Error;

/// Brent's stopping width on φ for the f32 solve, rad. The CPU's 1e-10 rad is below f32
/// resolution: the f32 residual R(φ) carries a rounding error of a few ulp of its terms
/// (|R| terms ≲ 1 + 1/λᵣ), i.e. ~1e-7·(1 + 1/λᵣ), and with |dR/dφ| from ~10 down to ~0.1
/// (outer elements, where the tip loss flattens R) that places the f32 root only to
/// ~1e-8..1e-5 rad anyway (measured against the f64 root: ≤ 1.0e-5 rad). 4e-7 rad, on top of Brent's own 2ε₃₂|φ|, stops at that
/// floor within the CPU's budget of 40 iterations (bisection alone would need 22 from π/2); the
/// device reports convergence per element, and the parity test checks that all converged.
pub const F32_PHI_TOLERANCE: f32 = 4e-7;

/// [`F32_PHI_TOLERANCE`] with drag in the tangential induction, rad. There k′ carries
/// c_d cot φ, so the loads depend on φ relative to itself where φ → 0 (a → 1: V_x(1 − a) ≈ 0,
/// reached at high tip-speed ratios): with the absolute 4e-7 rad, elements at φ ≈ 1e-5 rad got
/// a′ off by a few per cent and the rotor thrust off the CPU's by 1.2e-4 of its Σ|contributions|
/// (tests/gpu_parity_bem.rs). With 1e-9 rad Brent's relative 2ε₃₂|φ| governs down to
/// φ ≈ 1e-2 rad, and the steep residual there (|dR/dφ| ≫ 1) lets the root be placed that
/// finely; measured: every element still converged within the 40 iterations, thrust error
/// 5.8e-6.
pub const F32_PHI_TOLERANCE_TANGENTIAL_DRAG: f32 = 1e-9;

/// The f32 stopping width on φ for `rotor`'s options.
pub fn f32_phi_tolerance(rotor: &Rotor) -> f32 {
    if rotor.drag_in_tangential_induction && rotor.tangential_induction {
        F32_PHI_TOLERANCE_TANGENTIAL_DRAG
    } else {
        F32_PHI_TOLERANCE
    }
}

/// Why a rotor cannot be uploaded, or the kernel cannot run.
#[derive(Debug, Error)]
pub enum BemError {
    /// The device failed or a limit was exceeded.
    #[error(transparent)]
    Gpu(#[from] GpuError),
    /// The rotor is not one the kernel can run.
    #[error("rotor: {0}")]
    InvalidRotor(&'static str),
}

/// A uniform-bin segment index of one polar's f32 rows for the GPU's look-up
/// (`polar_coefficients` in `shaders/airfoil.wgsl`): the layout of the CPU's
/// [`PolarIndex`](crate::model::airfoil::PolarIndex), rebuilt because its margin must cover
/// the f32 rounding of the device's bin arithmetic rather than f64's.
///
/// The device computes bin = ⌊(a + π)·bins/rad⌋ in f32 with a wrapped f32 angle a; the sum,
/// the product and the rounding of bins/rad each add at most ~1 ulp of 2π (≈ 5e-7 rad), so
/// the bin found is off its exact position by less than 2e-6 rad. Each bin stores the rows
/// below its start less [`GpuPolarIndex::MARGIN`] = 1e-5 rad, and `steps` counts the rows of
/// the bin widened by the margin at both ends: every row skipped lies below a, and the
/// forward count reaches the first row above a. The margin is far below the NREL 5 MW's
/// finest row spacing (0.04° = 7e-4 rad), so the bins still hold ≤ 2 rows.
#[derive(Debug, Clone, PartialEq)]
pub struct GpuPolarIndex {
    /// Bins per radian.
    pub bins_per_rad: f32,
    /// Rows with alpha < bin start − margin, per bin.
    pub below: Vec<u32>,
    /// Forward steps that always reach the segment.
    pub steps: u32,
}

impl GpuPolarIndex {
    /// Widening of each bin at both ends, rad (see the type's docs).
    const MARGIN: f64 = 1e-5;
    /// Most rows per widened bin the bin count is refined to.
    const TARGET_ROWS: u32 = 2;
    /// Upper limit on the bins per polar.
    const MAX_BINS: usize = 1 << 16;

    /// The index of the f32 angles `alpha` (strictly increasing, rad).
    pub fn new(alpha: &[f32]) -> Self {
        let mut bins = 256;
        loop {
            let index = Self::with_bins(alpha, bins);
            if index.steps <= Self::TARGET_ROWS || bins >= Self::MAX_BINS {
                return index;
            }
            bins *= 2;
        }
    }

    fn with_bins(alpha: &[f32], bins: usize) -> Self {
        let width = 2.0 * PI / bins as f64;
        let count_below = |x: f64| alpha.partition_point(|&a| f64::from(a) < x) as u32;
        let start = |b: usize| -PI + b as f64 * width - Self::MARGIN;
        let below: Vec<u32> = (0..bins).map(|b| count_below(start(b))).collect();
        let steps = (0..bins)
            .map(|b| count_below(start(b + 1) + 2.0 * Self::MARGIN) - below[b])
            .max()
            .unwrap_or(0);
        Self {
            bins_per_rad: (bins as f64 / (2.0 * PI)) as f32,
            below,
            steps,
        }
    }
}

/// The shared tables of `shaders/airfoil.wgsl`.
#[derive(Debug, Default)]
struct PolarTables {
    /// One per polar.
    heads: Vec<PolarGpu>,
    /// All polars' rows.
    rows: Vec<PolarRow>,
    /// All polars' bins.
    bins: Vec<u32>,
}

/// The rotor's polars as [`PolarTables`], and after them the fully separated polar of each
/// that has an HGM unsteady airfoil in `unsteady` (empty with the model off), which its head's
/// [`PolarGpu::separated`] names.
fn polar_tables(
    polars: &[Polar],
    unsteady: &[Option<HgmAirfoil>],
) -> Result<PolarTables, BemError> {
    let mut tables = PolarTables::default();
    for polar in polars {
        tables.push(polar)?;
    }
    for (p, foil) in unsteady.iter().enumerate() {
        let Some(foil) = foil else { continue };
        let c = foil.unsteady_coefficients();
        tables.heads[p] = PolarGpu {
            separated: tables.heads.len() as u32,
            alpha0: foil.alpha0 as f32,
            lift_slope: foil.lift_slope as f32,
            attached_drag: foil.attached_drag() as f32,
            a1: c.a1 as f32,
            a2: c.a2 as f32,
            b1: c.b1 as f32,
            b2: c.b2 as f32,
            t_p: c.t_p as f32,
            t_f0: c.t_f0 as f32,
            ..tables.heads[p]
        };
        tables.push(foil.separated_polar())?;
    }
    Ok(tables)
}

impl PolarTables {
    /// Appends `polar`'s head, rows and bins (no unsteady data).
    fn push(&mut self, polar: &Polar) -> Result<(), BemError> {
        let n = polar.alpha.len();
        if n < 2 || polar.cl.len() != n || polar.cd.len() != n || polar.cm.len() != n {
            return Err(BemError::InvalidRotor(
                "a polar needs ≥ 2 rows of α, cl, cd, cm",
            ));
        }
        let alpha: Vec<f32> = polar.alpha.iter().map(|&a| a as f32).collect();
        if alpha.windows(2).any(|w| w[0] >= w[1]) {
            return Err(BemError::InvalidRotor(
                "polar angles must increase strictly in f32",
            ));
        }
        let index = GpuPolarIndex::new(&alpha);
        self.heads.push(PolarGpu {
            first_row: self.rows.len() as u32,
            rows: n as u32,
            first_bin: self.bins.len() as u32,
            bins: index.below.len() as u32,
            bins_per_rad: index.bins_per_rad,
            steps: index.steps,
            separated: NO_POLAR,
            ..Default::default()
        });
        self.rows.extend((0..n).map(|i| PolarRow {
            alpha: alpha[i],
            cl: polar.cl[i] as f32,
            cd: polar.cd[i] as f32,
            cm: polar.cm[i] as f32,
        }));
        self.bins.extend(index.below);
        Ok(())
    }
}

/// The tower's stations for `shaders/bem.wgsl` (`tower_section`): one row per station,
/// (height above the PRP on the body z axis, diameter, drag coefficient, unused), f32. A
/// tower without stations gets one zero row (a binding may not be empty), which the kernel
/// reads as no tower, as the CPU's [`Tower::section`] does for fewer than two stations.
pub fn tower_stations(tower: &Tower) -> Vec<[f32; 4]> {
    let mut rows: Vec<[f32; 4]> = (0..tower.elevation.len())
        .map(|i| {
            [
                tower.elevation[i] as f32,
                tower.diameter[i] as f32,
                tower.drag[i] as f32,
                0.0,
            ]
        })
        .collect();
    if rows.is_empty() {
        rows.push([0.0; 4]);
    }
    rows
}

/// A rotor's model data on the device, in the model group: `shaders/bem.wgsl`'s settings
/// ([`BEM_BINDING`], uploaded per dispatch), blade elements and tower stations,
/// `shaders/airfoil.wgsl`'s polar tables. Shared by the BEM kernel and the simulation kernel.
#[derive(Debug)]
pub struct RotorData {
    /// The rotor and solver settings (`realisations` and `element_outputs` left 0).
    pub params: BemParams,
    elements: wgpu::Buffer,
    polars: wgpu::Buffer,
    rows: wgpu::Buffer,
    bins: wgpu::Buffer,
    tower: wgpu::Buffer,
}

impl RotorData {
    /// Uploads `rotor` in air of density `air_density`.
    pub fn new(ctx: &GpuContext, rotor: &Rotor, air_density: f64) -> Result<Self, BemError> {
        Self::with_blades(ctx, rotor, air_density, None)
    }

    /// [`Self::new`] with the flexible `blades`' shapes at the elements
    /// ([`BladeElementGpu::shapes`], read by the simulation kernel compiled with its
    /// `FLEXIBLE_BLADES`); zero shapes for `None`.
    pub fn with_blades(
        ctx: &GpuContext,
        rotor: &Rotor,
        air_density: f64,
        blades: Option<&FlexibleBlades>,
    ) -> Result<Self, BemError> {
        if rotor.num_blades == 0 || rotor.elements.is_empty() {
            return Err(BemError::InvalidRotor("no blades or no elements"));
        }
        if rotor.elements.iter().any(|e| e.polar >= rotor.polars.len()) {
            return Err(BemError::InvalidRotor("an element names a missing polar"));
        }
        let tower = &rotor.tower;
        let n = tower.elevation.len();
        if tower.diameter.len() != n || tower.drag.len() != n {
            return Err(BemError::InvalidRotor(
                "tower stations need one diameter and drag coefficient each",
            ));
        }
        let tables = polar_tables(&rotor.polars, &rotor.unsteady_airfoils)?;
        let flag = |on: bool, bit: u32| if on { bit } else { 0 };
        let params = BemParams {
            blades: rotor.num_blades as u32,
            elements: rotor.elements.len() as u32,
            brent_iterations: BRENT_ITERATIONS as u32,
            flags: flag(rotor.tip_loss, BEM_TIP_LOSS)
                | flag(rotor.hub_loss, BEM_HUB_LOSS)
                | flag(rotor.tangential_induction, BEM_SWIRL)
                | flag(rotor.drag_in_axial_induction, BEM_AXIAL_DRAG)
                | flag(rotor.drag_in_tangential_induction, BEM_TANGENTIAL_DRAG)
                | flag(rotor.skewed_wake, BEM_SKEWED_WAKE)
                | flag(tower.models.potential, BEM_TOWER_POTENTIAL)
                | flag(tower.models.shadow, BEM_TOWER_SHADOW)
                | flag(rotor.dynamic_inflow, BEM_DYNAMIC_INFLOW)
                | flag(!rotor.unsteady_airfoils.is_empty(), BEM_UNSTEADY_AIRFOIL),
            hub_radius: rotor.hub_radius as f32,
            tip_radius: rotor.tip_radius as f32,
            precone: rotor.precone as f32,
            shaft_tilt: rotor.shaft_tilt as f32,
            apex: [
                rotor.apex.x as f32,
                rotor.apex.y as f32,
                rotor.apex.z as f32,
                0.0,
            ],
            air_density: air_density as f32,
            phi_tolerance: f32_phi_tolerance(rotor),
            min_velocity: MIN_VELOCITY as f32,
            ..Default::default()
        };
        let device = &ctx.device;
        let mut elements: Vec<BladeElementGpu> = rotor.elements.iter().map(Into::into).collect();
        if let Some(b) = blades {
            for (e, [s1, s2, s3]) in elements.iter_mut().zip(&b.elements) {
                let f = |v: f64| v as f32;
                e.shapes = [
                    [f(s1[0]), f(s1[1]), f(s2[0]), f(s2[1])],
                    [f(s3[0]), f(s3[1]), 0.0, 0.0],
                ];
            }
        }
        Ok(Self {
            params,
            elements: storage(device, "blade elements", &elements),
            polars: storage(device, "polars", &tables.heads),
            rows: storage(device, "polar rows", &tables.rows),
            bins: storage(device, "polar bins", &tables.bins),
            tower: storage(device, "tower stations", &tower_stations(tower)),
        })
    }

    /// The model-group entries, with `params` (a uniform [`BemParams`]) at [`BEM_BINDING`].
    pub fn entries<'a>(&'a self, params: &'a wgpu::Buffer) -> [wgpu::BindGroupEntry<'a>; 6] {
        [
            entry(BEM_BINDING, params),
            entry(ELEMENTS_BINDING, &self.elements),
            entry(POLARS_BINDING, &self.polars),
            entry(POLAR_ROWS_BINDING, &self.rows),
            entry(POLAR_BINS_BINDING, &self.bins),
            entry(TOWER_STATIONS_BINDING, &self.tower),
        ]
    }
}

/// The BEM kernel with a rotor resident on the device.
#[derive(Debug)]
pub struct BemKernel {
    pipeline: wgpu::ComputePipeline,
    rotor: RotorData,
}

/// Results of one batch.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BemBatch {
    /// Rotor loads per realisation.
    pub rotors: Vec<BemOutput>,
    /// Element solutions of the first `element_outputs` realisations,
    /// `elements[(realisation * blades + blade) * elements_per_blade + i]`.
    pub elements: Vec<ElementOutput>,
    /// Elements per realisation (blades × elements per blade).
    pub elements_per_rotor: usize,
}

impl BemBatch {
    /// The element solutions of `realisation` (< `element_outputs`), blade-major.
    pub fn elements_of(&self, realisation: usize) -> &[ElementOutput] {
        let n = self.elements_per_rotor;
        &self.elements[realisation * n..(realisation + 1) * n]
    }
}

impl BemKernel {
    /// Compiles the kernel and uploads `rotor`.
    pub fn new(ctx: &GpuContext, rotor: &Rotor, air_density: f64) -> Result<Self, BemError> {
        let rotor = RotorData::new(ctx, rotor, air_density)?;
        let pipeline = compute_pipeline(ctx, "bem", &crate::gpu::bem_source());
        Ok(Self { pipeline, rotor })
    }

    /// Rotor loads of every realisation of `inputs`, and the element solutions of the first
    /// `element_outputs` of them. Fails with [`GpuError::BatchTooLarge`] when the batch
    /// exceeds the device's binding size or workgroup count; split it then.
    pub fn run(
        &self,
        ctx: &GpuContext,
        inputs: &[BemInput],
        element_outputs: usize,
    ) -> Result<BemBatch, BemError> {
        let elements_per_rotor = (self.rotor.params.blades * self.rotor.params.elements) as usize;
        if inputs.is_empty() {
            return Ok(BemBatch {
                elements_per_rotor,
                ..Default::default()
            });
        }
        let element_outputs = element_outputs.min(inputs.len());
        let workgroups = check_batch(ctx, inputs.len(), element_outputs * elements_per_rotor)?;
        let device = &ctx.device;
        // The standalone kernel has no aerodynamic states: it gives the quasi-steady loads
        // on the static polars, as `bem::rotor_loads` without states does.
        let params = BemParams {
            realisations: inputs.len() as u32,
            element_outputs: element_outputs as u32,
            flags: self.rotor.params.flags & !(BEM_DYNAMIC_INFLOW | BEM_UNSTEADY_AIRFOIL),
            ..self.rotor.params
        };
        let params_buf = uniform(device, "bem params", &params);
        let inputs_buf = storage(device, "bem inputs", inputs);
        let rotor_out = output_buffer::<BemOutput>(device, "bem out", inputs.len());
        // A binding may not be empty: one element's room when none is asked for.
        let element_out = output_buffer::<ElementOutput>(
            device,
            "element out",
            (element_outputs * elements_per_rotor).max(1),
        );
        // Every element's inflow angle, which the cold-started kernel writes and never reads.
        let phi = output_buffer::<f32>(device, "bem phi", inputs.len() * elements_per_rotor);
        // The aerodynamic states' binding, never read without their flags: one value.
        let aero = output_buffer::<[f32; 4]>(device, "aero", 1);
        let pipeline = &self.pipeline;
        let model = bind_group(
            ctx,
            pipeline,
            MODEL_GROUP,
            "bem model",
            &self.rotor.entries(&params_buf),
        );
        let io = bind_group(
            ctx,
            pipeline,
            IO_GROUP,
            "bem io",
            &[
                entry(INPUT_BINDING, &inputs_buf),
                entry(OUTPUT_BINDING, &rotor_out),
                entry(ELEMENT_OUT_BINDING, &element_out),
                entry(BEM_PHI_BINDING, &phi),
                entry(AERO_BINDING, &aero),
            ],
        );
        let groups = [(MODEL_GROUP, &model), (IO_GROUP, &io)];
        let mut encoder = encode_dispatches(ctx, pipeline, &groups, workgroups, 1);
        let rotor_staging = staging_for(device, &mut encoder, &rotor_out);
        let element_staging = staging_for(device, &mut encoder, &element_out);
        ctx.queue.submit([encoder.finish()]);
        let rotors = read_back(ctx, &rotor_staging)?;
        let mut elements: Vec<ElementOutput> = read_back(ctx, &element_staging)?;
        elements.truncate(element_outputs * elements_per_rotor);
        Ok(BemBatch {
            rotors,
            elements,
            elements_per_rotor,
        })
    }
}

/// The workgroup count of a batch of `n` realisations writing `element_records` element
/// solutions, within the device limits.
fn check_batch(ctx: &GpuContext, n: usize, element_records: usize) -> Result<u32, GpuError> {
    check_binding_size(ctx, "input bytes", n * size_of::<BemInput>())?;
    check_binding_size(
        ctx,
        "element output bytes",
        element_records * size_of::<ElementOutput>(),
    )?;
    workgroups(ctx, n, KERNEL_WORKGROUP_SIZE)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every f32 angle, and angles just beside each row, find by the bin and the forward
    /// count the same segment as a binary search (the device's look-up, emulated in f32).
    #[test]
    fn gpu_index_finds_the_binary_search_segment() {
        let mut alpha: Vec<f64> = (-18..=18).map(|k| f64::from(k) * 10.0).collect();
        alpha.extend((1..50).map(|k| 20.0 + f64::from(k) * 0.04));
        alpha.sort_by(f64::total_cmp);
        let alpha: Vec<f32> = alpha.iter().map(|a| a.to_radians() as f32).collect();
        let index = GpuPolarIndex::new(&alpha);
        assert!(index.steps <= GpuPolarIndex::TARGET_ROWS);
        let pi = std::f32::consts::PI;
        let lookup = |a: f32| {
            let bin =
                (((a + pi) * index.bins_per_rad).max(0.0) as usize).min(index.below.len() - 1);
            let mut upper = index.below[bin] as usize;
            for _ in 0..index.steps {
                upper += usize::from(alpha.get(upper).is_some_and(|&x| x <= a));
            }
            upper
        };
        let probes = alpha
            .iter()
            .flat_map(|&a| [a, a - a.abs() * 1.2e-7, a + a.abs() * 1.2e-7])
            .chain((0..20_000).map(|k| -pi + k as f32 * 3.1e-4))
            .filter(|a| (-pi..pi).contains(a));
        for a in probes {
            assert_eq!(lookup(a), alpha.partition_point(|&x| x <= a), "alpha {a}");
        }
    }

    /// An HGM polar's head names its fully separated polar, appended after the static
    /// polars with the CPU's C_l,fs rows and its own index empty; a polar without unsteady
    /// data keeps [`NO_POLAR`].
    #[test]
    fn unsteady_polars_name_their_separated_polar() {
        use crate::model::unsteady_airfoil::tests::{coefficients, flat_plate};
        let polar = flat_plate();
        let n = polar.alpha.len();
        let foil = HgmAirfoil::new(&polar, coefficients()).unwrap();
        let tables = polar_tables(&[polar.clone(), polar], &[None, Some(foil.clone())]).unwrap();
        let heads = &tables.heads;
        assert_eq!(heads.len(), 3);
        assert_eq!(
            (heads[0].separated, heads[2].separated),
            (NO_POLAR, NO_POLAR)
        );
        assert_eq!(heads[1].separated, 2);
        assert_eq!(heads[1].lift_slope, foil.lift_slope as f32);
        assert_eq!(heads[1].t_p, 1.7f32);
        assert_eq!(heads[1].attached_drag, 0.01f32);
        let first = heads[2].first_row as usize;
        let separated: Vec<f32> = tables.rows[first..first + n].iter().map(|r| r.cl).collect();
        let expected: Vec<f32> = foil
            .separated_polar()
            .cl
            .iter()
            .map(|&c| c as f32)
            .collect();
        assert_eq!(separated, expected);
        // Attached rows (f = 1 at 5°, row 37) take C_l / 2 (HGM eq. 61's limit), not C_l.
        assert_eq!(separated[37], tables.rows[37].cl / 2.0);
    }
}
