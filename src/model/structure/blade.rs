//! The flexible blades of the coupled model: ElastoDyn's flap 1, flap 2 and edge 1 assumed
//! modes of each blade (Jonkman 2007, NREL/TP-500-41958, ch. 2 and the ElastoDyn theory
//! notes) on the spinning rotor, coupled to the platform's six rigid-body DOFs and the
//! tower's modes.
//!
//! # Kinematics
//! Blade k's frame is ElastoDyn's b frame: z_b the span (coned, [`Rotor::blade_axes`]),
//! x_b out of the chord plane (nominally downwind), y_b toward the trailing edge, turned with
//! the collective pitch θ: `x_b = n cos θ + t sin θ`, `y_b = n sin θ − t cos θ` (n, t the
//! coned-plane normal and the direction of rotation, as [`crate::model::structural`]). Mode m
//! moves the node at distance `R = h + r` from the apex by `s_m = Φ_m x_b + Ψ_m y_b`, with
//! (Φ, Ψ) the twisted shapes of [`TwistedShapes`] (structural twist couples flap and edge).
//! Displacements are linear in q (small deflections).
//!
//! # Equations of motion (Kane's method with the partial velocities of the undeflected
//! geometry)
//! With each node's acceleration `A + α × r_p + T_t(r_p) q̈_t + Ω̇ x_s × ρ − Ω² ρ_⊥ + s q̈`
//! (ρ = R z_b from the apex, ⊥ normal to the shaft x_s, Ω the rotor speed), the modal
//! equations of blade k are
//!
//! ```text
//! S_m·A + H_m·α + Σ_a C_am q̈_a + G_m Ω̇ + Σ_n M_mn q̈_n = Q_m − Σ_n (C_mn q̇_n + K*_mn q_n)
//! S_m = Σ m s_m,   H_m = Σ m r_p × s_m,   C_am = t_a·S_m + ω_a·(H_m − top × S_m)
//! G_m = Σ m s_m·(x_s × ρ),   Q_m = Σ_e dr s_m(e)·f_e + S_m·g_b + Ω² Σ m s_m·ρ_⊥
//! K*  = K + Ω² (K_c − M_⊥) + (g_b·z_b) K_g
//! ```
//!
//! (body axes; f_e the BEM element force per length, t_a and ω_a the tower top's translation
//! and rotation per tower coordinate, [`super::tower`], ω_a without its component about the
//! shaft: as the tower's own modal mass, which leaves the rotor's spin inertia out, the
//! rotor turns about the shaft on its own DOF, so the tower top's roll about the shaft does
//! not carry the blades' edge modes; their inertia on the spin is `G_m` below). K, C are ElastoDyn's KBF/KBE and
//! CBF/CBE ([`generalised::blade`]); `K_c` the centrifugal stiffening per Ω²
//! ([`generalised::centrifugal_tension`] at Ω = 1, [`TwistedShapes::axial_stiffness`]);
//! `M_⊥ = Σ m (s_m·s_n − (s_m·x_s)(s_n·x_s))` the centrifugal softening of the in-plane
//! (rotor-plane) deflection; `K_g` the axial stiffness of the weight outboard of each node
//! per unit specific gravity along z_b (the blade hanging down is stiffened, as in
//! [`super::system`]). The platform's six equations gain `R S_m q̈_m`, `R H_m q̈_m` and the
//! weight's moment `(R Σ S_m q_m) × g` of the deflected masses; the tower's rows gain C_am;
//! the rotor's spin equation gains `Σ G_m q̈_m` (`J Ω̇ + Σ G_m q̈_m = Q_aero − …`: the edge
//! mode's inertia on the shaft, which couples the collective edge mode with the drivetrain).
//!
//! Left out, as second order at these rates: the Coriolis terms of the rotor's spin (`2 Ω x_s
//! × ṡ`, their flap–edge cross terms scale with sin β ≈ 0.04 of the precone; ElastoDyn's
//! axial foreshortening that carries them is not modelled), the platform's angular rate in
//! the blades' centripetal terms (|ω| ≲ 0.05 rad/s against Ω ≈ 1.27 rad/s), and the
//! deflected masses' weight in the spin equation (it cancels over three blades to first
//! order).
//!
//! A mode switched off has zero shapes (its row of the mass matrix is the identity and its
//! force zero), so its state stays at zero.

use super::beam::{self, BladeFile};
use super::generalised::{self, Nodes, TwistedShapes};
use super::modes::Polynomial;
use crate::model::bem::Rotor;
use crate::model::frame::Vec3;
use crate::scenario::error::ScenarioError;
use nalgebra::{DMatrix, Matrix3, Vector3};
use std::path::Path;

/// Modes per blade: flap 1, flap 2, edge 1 (ElastoDyn's BF1, BF2, BE1).
pub const BLADE_MODES: usize = 3;
/// Blades the state has modal coordinates for (the NREL 5 MW's three).
pub const MAX_BLADES: usize = 3;
/// Blade modal coordinates in the state: `MAX_BLADES × BLADE_MODES`, blade-major.
pub const BLADE_COORDINATES: usize = MAX_BLADES * BLADE_MODES;

/// Which blade modes are degrees of freedom (ElastoDyn FlapDOF1/2, EdgeDOF), for every blade.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BladeDofs {
    /// Flap modes 1, 2.
    pub flap: [bool; 2],
    /// Edge mode 1.
    pub edge: bool,
}

impl BladeDofs {
    /// The switches in slot order.
    pub fn slots(&self) -> [bool; BLADE_MODES] {
        [self.flap[0], self.flap[1], self.edge]
    }

    /// Whether any blade mode is on.
    pub fn any(&self) -> bool {
        self.slots().iter().any(|&on| on)
    }
}

/// A mode's (out-of-plane Φ, in-plane Ψ) pair of some quantity.
pub type Pair = [f64; 2];

/// The blade's body-frame axes (module docs, "Kinematics").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BladeFrame {
    /// x_b: out of the chord plane, pitched.
    pub x: Vec3,
    /// y_b: toward the trailing edge, pitched.
    pub y: Vec3,
    /// z_b: the span, apex to tip.
    pub z: Vec3,
}

impl BladeFrame {
    /// Blade `k` of `rotor` at rotor azimuth `azimuth` and collective pitch `pitch` (rad).
    pub fn new(rotor: &Rotor, k: usize, azimuth: f64, pitch: f64) -> Self {
        let psi = azimuth + std::f64::consts::TAU * k as f64 / rotor.num_blades as f64;
        let axes = rotor.blade_axes(psi);
        let (s, c) = pitch.sin_cos();
        Self {
            x: axes.normal * c + axes.tangential * s,
            y: axes.normal * s - axes.tangential * c,
            z: axes.span,
        }
    }

    /// `Φ x_b + Ψ y_b`.
    pub fn vector(&self, p: &Pair) -> Vec3 {
        self.x * p[0] + self.y * p[1]
    }
}

/// The flexible blades' data, built once per scenario (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct FlexibleBlades {
    /// Which modes are DOFs.
    pub enabled: [bool; BLADE_MODES],
    /// Blades on the rotor (≤ [`MAX_BLADES`]).
    pub num_blades: usize,
    /// Rotor apex to blade root h, m.
    pub hub_radius: f64,
    /// The shaft axis x_s (body frame).
    pub shaft: Vec3,
    /// Generalised mass M (twisted shapes), kg.
    pub mass: Matrix3<f64>,
    /// Generalised stiffness K (KBF, KBE), N/m.
    pub stiffness: Matrix3<f64>,
    /// Generalised damping C (CBF, CBE), N·s/m.
    pub damping: Matrix3<f64>,
    /// Centrifugal stiffening per Ω², `K_c`, kg.
    pub centrifugal: Matrix3<f64>,
    /// Axial stiffness of the weight per unit specific force along z_b, `K_g`, kg.
    pub gravity_axial: Matrix3<f64>,
    /// `Σ m a_m b_n` for (a, b) in (Φ, Φ), (Φ, Ψ), (Ψ, Ψ), kg: the projections of M.
    pub products: [Matrix3<f64>; 3],
    /// `Σ m (Φ_m, Ψ_m)`, kg.
    pub first: [Pair; BLADE_MODES],
    /// `Σ m R (Φ_m, Ψ_m)`, kg·m.
    pub moment: [Pair; BLADE_MODES],
    /// The shapes at each BEM element's radius, per mode.
    pub elements: Vec<[Pair; BLADE_MODES]>,
    /// The shapes at the tip, per mode.
    pub tip: [Pair; BLADE_MODES],
}

/// `Σ_m pairs_m x_m` of one blade.
fn pair_sum(pairs: &[Pair; BLADE_MODES], x: &[f64]) -> Pair {
    let mut out = [0.0; 2];
    for (p, v) in pairs.iter().zip(x) {
        out[0] += p[0] * v;
        out[1] += p[1] * v;
    }
    out
}

/// Node values `v` at span fraction `x`: linear between the nodes, and along the end node's
/// slope `dv` (per span fraction) beyond the first and the last.
fn at_fraction(nodes: &Nodes, v: &[f64], dv: &[f64], x: f64) -> f64 {
    let f = &nodes.fraction;
    let last = f.len() - 1;
    if x <= f[0] {
        return v[0] + dv[0] * (x - f[0]);
    }
    if x >= f[last] {
        return v[last] + dv[last] * (x - f[last]);
    }
    let k = f.partition_point(|&g| g <= x).clamp(1, last);
    let t = (x - f[k - 1]) / (f[k] - f[k - 1]);
    v[k - 1] + t * (v[k] - v[k - 1])
}

fn matrix3(m: &DMatrix<f64>) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| m[(i, j)])
}

impl FlexibleBlades {
    /// The blades of `file` (its table next to `dir`) on `rotor`, with the modes `dofs` on.
    pub fn new(
        file: &BladeFile,
        dir: &Path,
        rotor: &Rotor,
        dofs: BladeDofs,
    ) -> Result<Self, ScenarioError> {
        let length = rotor.tip_radius - rotor.hub_radius;
        let beam = beam::read_blade(&dir.join(&file.table), length, file.mass_factor)?;
        let nodes = Nodes::new(&beam, file.nodes);
        let shapes = [
            Polynomial(file.flap1),
            Polynomial(file.flap2),
            Polynomial(file.edge1),
        ];
        let ratios = [
            file.flap_damping_pct[0],
            file.flap_damping_pct[1],
            file.edge_damping_pct,
        ];
        Ok(Self::from_nodes(&nodes, &shapes, &ratios, rotor, dofs))
    }

    /// [`Self::new`] of the blade's `nodes` and mode `shapes`, damping `ratios` (%).
    pub fn from_nodes(
        nodes: &Nodes,
        shapes: &[Polynomial; 3],
        ratios: &[f64; 3],
        rotor: &Rotor,
        dofs: BladeDofs,
    ) -> Self {
        let enabled = dofs.slots();
        let mut twisted = TwistedShapes::new(nodes, shapes);
        for (m, on) in enabled.iter().enumerate() {
            if !on {
                for v in [
                    &mut twisted.phi,
                    &mut twisted.psi,
                    &mut twisted.phi_slope,
                    &mut twisted.psi_slope,
                ] {
                    v[m].fill(0.0);
                }
            }
        }
        let g = generalised::blade(nodes, shapes, ratios);
        let keep = |a: usize, b: usize| enabled[a] && enabled[b];
        let masked =
            |m: &DMatrix<f64>| Matrix3::from_fn(|a, b| if keep(a, b) { m[(a, b)] } else { 0.0 });
        let mut mass = masked(&g.mass);
        for (a, on) in enabled.iter().enumerate() {
            if !on {
                mass[(a, a)] = 1.0;
            }
        }
        let h = rotor.hub_radius;
        let tension = generalised::centrifugal_tension(nodes, h, 1.0);
        let outboard = nodes.outboard(|_| 1.0);
        let weight: Vec<f64> = nodes.sections.iter().map(|s| s.mass * nodes.step).collect();
        let radius: Vec<f64> = nodes.span().map(|r| h + r).collect();
        let sum = |f: &dyn Fn(usize) -> f64| (0..weight.len()).map(f).sum::<f64>();
        let (phi, psi) = (&twisted.phi, &twisted.psi);
        let product = |a: &[Vec<f64>], b: &[Vec<f64>]| {
            Matrix3::from_fn(|m, n| sum(&|j| weight[j] * a[m][j] * b[n][j]))
        };
        let first = std::array::from_fn(|m| {
            [
                sum(&|j| weight[j] * phi[m][j]),
                sum(&|j| weight[j] * psi[m][j]),
            ]
        });
        let moment = std::array::from_fn(|m| {
            [
                sum(&|j| weight[j] * radius[j] * phi[m][j]),
                sum(&|j| weight[j] * radius[j] * psi[m][j]),
            ]
        });
        let l = nodes.length;
        let shape_at = |x: f64| -> [Pair; BLADE_MODES] {
            std::array::from_fn(|m| {
                let slope = |s: &[f64]| s.iter().map(|v| v * l).collect::<Vec<_>>();
                [
                    at_fraction(nodes, &phi[m], &slope(&twisted.phi_slope[m]), x),
                    at_fraction(nodes, &psi[m], &slope(&twisted.psi_slope[m]), x),
                ]
            })
        };
        Self {
            enabled,
            num_blades: rotor.num_blades,
            hub_radius: h,
            shaft: rotor.shaft_axis(),
            mass,
            stiffness: masked(&g.stiffness),
            damping: masked(&g.damping),
            centrifugal: matrix3(&twisted.axial_stiffness(nodes, &tension)),
            gravity_axial: matrix3(&twisted.axial_stiffness(nodes, &outboard)),
            products: [product(phi, phi), product(phi, psi), product(psi, psi)],
            first,
            moment,
            elements: rotor
                .elements
                .iter()
                .map(|e| shape_at((e.r - h) / l))
                .collect(),
            tip: shape_at(1.0),
        }
    }

    /// The effective stiffness K* of the module docs for a blade in `frame` at rotor speed
    /// `speed` (rad/s), shaft `shaft`, specific gravity `gravity` (body axes, m/s²).
    pub fn effective_stiffness(
        &self,
        frame: &BladeFrame,
        shaft: &Vec3,
        speed: f64,
        gravity: &Vec3,
    ) -> Matrix3<f64> {
        let (a, b) = (frame.x.dot(shaft), frame.y.dot(shaft));
        let [pp, ps, ss] = &self.products;
        let along = pp * (a * a) + (ps + ps.transpose()) * (a * b) + ss * (b * b);
        let perpendicular = pp + ss - along;
        self.stiffness
            + (self.centrifugal - perpendicular) * (speed * speed)
            + self.gravity_axial * gravity.dot(&frame.z)
    }

    /// `S_m` of a blade in `frame` (body axes), per mode.
    pub fn first_moments(&self, frame: &BladeFrame) -> [Vec3; BLADE_MODES] {
        self.first.map(|p| frame.vector(&p))
    }

    /// `H_m` about the PRP of a blade in `frame` with the rotor apex at `apex` (body axes).
    pub fn angular_moments(&self, frame: &BladeFrame, apex: &Vec3) -> [Vec3; BLADE_MODES] {
        std::array::from_fn(|m| {
            let [rp, rs] = self.moment[m];
            apex.cross(&frame.vector(&self.first[m]))
                + frame.z.cross(&frame.x) * rp
                + frame.z.cross(&frame.y) * rs
        })
    }

    /// The coupling `G_m = Σ m s_m·(x_s × ρ)` of a blade in `frame` to the rotor's spin, kg·m.
    pub fn spin_coupling(&self, frame: &BladeFrame, shaft: &Vec3) -> [f64; BLADE_MODES] {
        let arm = shaft.cross(&frame.z);
        self.moment.map(|p| frame.vector(&p).dot(&arm))
    }

    /// The generalised forces `Q_m − C q̇ − K* q` of one blade (module docs): `element_force`
    /// the BEM element forces per length along (normal, tangential) with the element lengths
    /// `dr`, `pitch` the collective pitch, rotor speed `speed`.
    #[allow(clippy::too_many_arguments)]
    pub fn generalised_forces(
        &self,
        frame: &BladeFrame,
        shaft: &Vec3,
        gravity: &Vec3,
        speed: f64,
        element_force: impl Iterator<Item = ([f64; 2], f64)>,
        pitch: f64,
        q: &[f64],
        rate: &[f64],
    ) -> [f64; BLADE_MODES] {
        let (s, c) = pitch.sin_cos();
        let mut aero = [0.0; BLADE_MODES];
        for (([fnormal, ftangential], dr), shapes) in element_force.zip(&self.elements) {
            let (fx, fy) = (fnormal * c + ftangential * s, fnormal * s - ftangential * c);
            for (q_m, [phi, psi]) in aero.iter_mut().zip(shapes) {
                *q_m += dr * (phi * fx + psi * fy);
            }
        }
        let k = self.effective_stiffness(frame, shaft, speed, gravity);
        let restoring =
            -(k * Vector3::from_column_slice(q) + self.damping * Vector3::from_column_slice(rate));
        std::array::from_fn(|m| {
            let first = frame.vector(&self.first[m]);
            let radial = frame.vector(&self.moment[m]);
            let centripetal = -frame.z.dot(shaft) * radial.dot(shaft);
            aero[m] + first.dot(gravity) + speed * speed * centripetal + restoring[m]
        })
    }

    /// The deflection (`Σ s_m x_m`, body axes) of a blade in `frame` at each BEM element
    /// for modal values x (coordinates or rates).
    pub fn element_deflections<'a>(
        &'a self,
        frame: &'a BladeFrame,
        x: &'a [f64],
    ) -> impl Iterator<Item = Vec3> + 'a {
        self.elements
            .iter()
            .map(move |s| frame.vector(&pair_sum(s, x)))
    }

    /// The tip deflection (out of plane, in plane) in the coned frame (ElastoDyn OoPDefl,
    /// IPDefl: along the coned-plane normal and toward the trailing edge at zero pitch),
    /// pitch `pitch`.
    pub fn tip_deflection(&self, q: &[f64], pitch: f64) -> Pair {
        let [x, y] = pair_sum(&self.tip, q);
        let (s, c) = pitch.sin_cos();
        [x * c + y * s, -x * s + y * c]
    }

    /// The modal terms of a blade's root moment (body axes, about the root; module docs of
    /// [`crate::model::structural`]): the modal inertia `−Σ m (ρ − ρ_root) × s q̈`, the
    /// deflected masses under the specific force `specific` (`Σ m u × f₀`) and the
    /// centrifugal load of the deflected masses at rotor speed `speed`.
    pub fn root_moment(
        &self,
        frame: &BladeFrame,
        shaft: &Vec3,
        speed: f64,
        specific: &Vec3,
        q: &[f64],
        accel: &[f64],
    ) -> Vec3 {
        let h = self.hub_radius;
        let vec = |p: &[Pair; BLADE_MODES], x: &[f64]| frame.vector(&pair_sum(p, x));
        let (sa, ra) = (vec(&self.first, accel), vec(&self.moment, accel));
        let (su, ru) = (vec(&self.first, q), vec(&self.moment, q));
        let z = frame.z;
        let arm = ru - su * h;
        let centrifugal = ru.cross(&z) - ru.cross(shaft) * z.dot(shaft) + z.cross(&arm)
            - z.cross(shaft) * arm.dot(shaft);
        -z.cross(&(ra - sa * h)) + su.cross(specific) + centrifugal * (speed * speed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::structure::beam::StructureFile;
    use crate::model::structure::modes::{self, Axial, TipBody, generalised_eigen};

    fn oc3() -> crate::scenario::Scenario {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/oc3_hywind.toml");
        crate::scenario::load(&path, &[]).expect("the default scenario loads")
    }

    fn blades() -> (FlexibleBlades, beam::Beam) {
        let s = oc3();
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/data/nrel5mw");
        let file: StructureFile =
            beam::read_toml(&dir.join("structure.toml")).expect("structure file");
        let all = BladeDofs {
            flap: [true; 2],
            edge: true,
        };
        let b = FlexibleBlades::new(&file.blade, &dir, &s.rotor, all).expect("blades");
        let length = s.rotor.tip_radius - s.rotor.hub_radius;
        let beam = beam::read_blade(&dir.join(&file.blade.table), length, file.blade.mass_factor)
            .expect("blade table");
        (b, beam)
    }

    fn frequencies(k: &Matrix3<f64>, m: &Matrix3<f64>) -> Vec<f64> {
        let d = |a: &Matrix3<f64>| DMatrix::from_fn(3, 3, |i, j| a[(i, j)]);
        let (values, _) = generalised_eigen(&d(k), &d(m)).expect("positive-definite mass");
        values
            .iter()
            .map(|l| l.max(0.0).sqrt() / std::f64::consts::TAU)
            .collect()
    }

    /// The clamped, non-rotating blade: the same integrals as [`generalised::blade`] (so the
    /// same frequencies to rounding) and, independently, the finite-element cantilever of the
    /// same distributed properties ([`modes::bending_modes`], 60 elements, as BModes).
    #[test]
    fn the_clamped_blade_has_the_isolated_blades_frequencies() {
        let (b, beam) = blades();
        let got = frequencies(&b.stiffness, &b.mass);
        let s = oc3();
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/data/nrel5mw");
        let file: StructureFile = beam::read_toml(&dir.join("structure.toml")).unwrap();
        let nodes = Nodes::new(&beam, file.blade.nodes);
        let shapes = [file.blade.flap1, file.blade.flap2, file.blade.edge1].map(Polynomial);
        let g = generalised::blade(&nodes, &shapes, &[0.0; 3]);
        let want = frequencies(&matrix3(&g.stiffness), &matrix3(&g.mass));
        assert_eq!(got.len(), 3);
        for (a, w) in got.iter().zip(&want) {
            // The same sums in the same order: equal to rounding.
            assert!((a / w - 1.0).abs() < 1e-12, "{got:?} vs {want:?}");
        }
        let fe = |dir| {
            modes::bending_modes(&beam, dir, &TipBody::default(), Axial::Free, 60, 1)
                .expect("FE modes")[0]
                .frequency_hz
        };
        let (flap, edge) = (fe(0), fe(1));
        println!("assumed modes {got:?} Hz; FE cantilever flap {flap:.4} edge {edge:.4} Hz");
        // The lowest assumed mode is the flap's and the next the edge's. The FE beam has no
        // structural twist (flap and edge planar), the assumed modes keep the blade file's
        // two flap polynomials (2.4–2.5 % stiffer than the blade under a static load,
        // tests/structure_modes.rs) and the twist's flap–edge coupling: bound 3 %. Measured
        // 0.6717 vs 0.6770 Hz (−0.8 %) flap, 1.0791 vs 1.0903 Hz (−1.0 %) edge.
        assert!(
            (got[0] / flap - 1.0).abs() < 0.03,
            "flap {} vs FE {flap}",
            got[0]
        );
        assert!(
            (got[1] / edge - 1.0).abs() < 0.03,
            "edge {} vs FE {edge}",
            got[1]
        );
        assert_eq!(s.rotor.elements.len(), b.elements.len());
    }

    /// Flap 1's tip is ElastoDyn's unit tip, mostly out of plane, edge 1's mostly in plane.
    #[test]
    fn the_flap_tip_is_the_polynomials_unit_tip() {
        let (b, _) = blades();
        println!("tips: flap 1 {:?}, edge 1 {:?}", b.tip[0], b.tip[2]);
        // TwistedSF integrates φ'' twice, turned by the structural twist: at the tip
        // √(Φ² + Ψ²) is φ(1) = 1 to the midpoint rule's and the twist's turning of the
        // curvature along the span (measured (0.991, −0.127), norm 0.9991; edge 1 (0.168,
        // 0.986)).
        let [x, y] = b.tip[0];
        let norm = x.hypot(y);
        assert!((norm - 1.0).abs() < 0.01, "flap 1 tip {x} {y}");
        assert!(x > 0.9, "flap 1 is mostly out of plane: {x} {y}");
        let [x, y] = b.tip[2];
        assert!(y.abs() > 0.9, "edge 1 is mostly in plane: {x} {y}");
    }
}
