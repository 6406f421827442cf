//! The flexible tower of the coupled model: ElastoDyn's fore-aft and side-to-side assumed
//! modes (Jonkman 2007, NREL/TP-500-41958, ch. 2 and the ElastoDyn theory notes) on the
//! moving platform, coupled to its six rigid-body DOFs.
//!
//! # Kinematics
//! Mode a (fore-aft 1, 2 along x̂; side-to-side 1, 2 along ŷ of the platform body frame)
//! moves a tower point at height fraction x by `φ_a(x) e_a q_a`, φ_a the tower file's
//! sixth-order polynomial. The rotor–nacelle assembly (RNA) is rigid on the tower top: it
//! translates by `t_a = φ_a(1) e_a` and turns by `ω_a = φ_a'(1)/L ŷ` (fore-aft) or
//! `−φ_a'(1)/L x̂` (side-to-side), so an RNA point p moves by `T_a(p) = t_a + ω_a × (p − top)`.
//! Displacements are linear in q (small deflections, as ElastoDyn's first-order shapes).
//!
//! # Equations of motion (Kane's method with the partial velocities of the undeflected
//! geometry)
//! With the PRP acceleration A and angular acceleration α in body axes, each point's
//! acceleration `A + α × r_p + Ω × (Ω × r_p) + T_p q̈`, the modal equations are
//!
//! ```text
//! S_a·A + H_a·α + Σ_b M_ab q̈_b = Q_a − Σ_b (C_ab q̇_b + K_ab q_b)
//! S_a = Σ_p m_p T_a(p),   H_a = Σ_p m_p r_p × T_a(p) + J ω_a,   M_ab = Σ_p m_p T_a·T_b + ω_aᵀ J ω_b
//! Q_a = F_rotor·T_a(apex) + M_rotor,apex·ω_a + S_a·g_b − Σ_p m_p T_a·(Ω×(Ω×r_p))
//!       − ω_a·(Ω × J Ω) − ω_a·m_shaft
//! ```
//!
//! (all in body axes; g_b gravity in body axes; m_shaft the spin-up and gyroscopic moments the
//! spinning rotor puts on the nacelle, as the rigid model takes them out of the platform's
//! moment) and the platform's six equations gain `R S_a q̈_a` in the force and `R H_a q̈_a`
//! in the moment about the PRP, with the weight's moment `(R Σ S_a q_a) × g` of the
//! deflected masses. `J = J_t (1 − d dᵀ)` is the rotor's inertia transverse to the shaft d
//! (the blades' polar inertia halved, three equally spaced blades): about the shaft the rotor
//! turns freely on its own DOF, so its spin inertia does not follow the tower top.
//! Stiffness and damping are ElastoDyn's ([`super::generalised::tower`]: KTFA with the
//! gravity softening KTFAGrav, plus the RNA centre of mass dropping as the top turns) and its
//! modal damping. Left out, as second order at the platform's rates (|Ω| ≲ 0.05 rad/s): the
//! Coriolis terms `2 Ω × T q̇` and the change of the platform's inertia with the deflection.
//!
//! A DOF switched off keeps its state at zero (its row of the mass matrix is the identity and
//! its force zero), so the rigid model is the one with every tower DOF off.

use super::beam::TowerFile;
use super::generalised::{self, Nodes};
use super::modes::Polynomial;
use crate::model::frame::{Mat3, Motion, Pose, Vec3, Wrench};
use crate::scenario::error::ScenarioError;
use nalgebra::{Matrix4, Rotation3};
use std::path::Path;

/// Tower mode slots in the state: fore-aft 1, fore-aft 2, side-to-side 1, side-to-side 2
/// (ElastoDyn's TFA1, TFA2, TSS1, TSS2).
pub const TOWER_MODES: usize = 4;

/// Which tower modes are degrees of freedom (ElastoDyn TwFADOF1/2, TwSSDOF1/2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TowerDofs {
    /// Fore-aft modes 1, 2.
    pub fore_aft: [bool; 2],
    /// Side-to-side modes 1, 2.
    pub side_to_side: [bool; 2],
}

impl TowerDofs {
    /// The switches in slot order.
    pub fn slots(&self) -> [bool; TOWER_MODES] {
        let (f, s) = (self.fore_aft, self.side_to_side);
        [f[0], f[1], s[0], s[1]]
    }

    /// Whether any tower mode is on.
    pub fn any(&self) -> bool {
        self.slots().iter().any(|&on| on)
    }
}

/// The rigid bodies on the tower top, body frame of the undisplaced platform (PRP origin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopMasses {
    /// Tower top (yaw bearing), m.
    pub top: Vec3,
    /// Nacelle mass (kg) and centre of mass.
    pub nacelle: (f64, Vec3),
    /// Rotor (hub and blades) mass (kg) at the apex.
    pub rotor: (f64, Vec3),
    /// Rotor inertia about an axis through the apex normal to the shaft, kg·m².
    pub rotor_transverse_inertia: f64,
    /// Shaft axis (downwind).
    pub shaft: Vec3,
}

/// The flexible tower's matrices, built once per scenario (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct FlexibleTower {
    /// Which slots are DOFs.
    pub enabled: [bool; TOWER_MODES],
    /// Tower top in the body frame, m.
    pub top: Vec3,
    /// Rotor apex in the body frame, m.
    pub apex: Vec3,
    /// Tower-top translation per unit of each coordinate, `t_a`.
    pub top_translation: [Vec3; TOWER_MODES],
    /// Tower-top rotation per unit of each coordinate, `ω_a`, rad/m.
    pub top_rotation: [Vec3; TOWER_MODES],
    /// `S_a`, kg.
    pub first_moment: [Vec3; TOWER_MODES],
    /// `H_a` about the PRP, kg·m.
    pub angular_moment: [Vec3; TOWER_MODES],
    /// `S_a` of the nacelle and rotor alone (the part on the yaw bearing).
    pub rna_first_moment: [Vec3; TOWER_MODES],
    /// `H_a` of the nacelle and rotor alone, about the PRP.
    pub rna_angular_moment: [Vec3; TOWER_MODES],
    /// `Σ_p m_p T_a(p) r_pᵀ`, for the centripetal force.
    pub centripetal: [Mat3; TOWER_MODES],
    /// The rotor's non-spinning inertia `J` about the apex.
    pub rotor_inertia: Mat3,
    /// Generalised mass `M_ab`.
    pub mass: Matrix4<f64>,
    /// Generalised stiffness `K_ab`.
    pub stiffness: Matrix4<f64>,
    /// Generalised damping `C_ab`.
    pub damping: Matrix4<f64>,
}

/// A point mass and its displacement per unit of each coordinate.
struct Point {
    mass: f64,
    at: Vec3,
    shapes: [Vec3; TOWER_MODES],
}

impl FlexibleTower {
    /// The tower of `file` (its table next to `dir`, base and top heights above the PRP)
    /// carrying `masses`, under gravity `g`, with the modes `dofs` on.
    pub fn new(
        file: &TowerFile,
        dir: &Path,
        masses: &TopMasses,
        dofs: TowerDofs,
        g: f64,
    ) -> Result<Self, ScenarioError> {
        let beam = file.beam(dir)?;
        let nodes = Nodes::new(&beam, file.nodes);
        let l = beam.length;
        let shapes = [
            (Polynomial(file.fa1), Vec3::x()),
            (Polynomial(file.fa2), Vec3::x()),
            (Polynomial(file.ss1), Vec3::y()),
            (Polynomial(file.ss2), Vec3::y()),
        ];
        let enabled = dofs.slots();
        let on = |a: usize, v: Vec3| if enabled[a] { v } else { Vec3::zeros() };
        let top_translation = std::array::from_fn(|a| on(a, shapes[a].1 * shapes[a].0.value(1.0)));
        let top_rotation = std::array::from_fn(|a| {
            let slope = shapes[a].0.derivative(1.0, 1) / l;
            on(a, Vec3::z().cross(&shapes[a].1) * slope)
        });
        let top = masses.top;
        let rigid = |p: Vec3| -> [Vec3; TOWER_MODES] {
            std::array::from_fn(|a| top_translation[a] + top_rotation[a].cross(&(p - top)))
        };
        let mut points: Vec<Point> = nodes
            .fraction
            .iter()
            .zip(&nodes.sections)
            .map(|(&x, s)| Point {
                mass: s.mass * nodes.step,
                at: Vec3::new(0.0, 0.0, file.base_m + x * l),
                shapes: std::array::from_fn(|a| on(a, shapes[a].1 * shapes[a].0.value(x))),
            })
            .collect();
        for (mass, at) in [masses.nacelle, masses.rotor] {
            points.push(Point {
                mass,
                at,
                shapes: rigid(at),
            });
        }
        let d = masses.shaft;
        let rotor_inertia =
            masses.rotor_transverse_inertia * (Mat3::identity() - d * d.transpose());
        let sum_points = |f: &dyn Fn(&Point) -> f64| points.iter().map(f).sum::<f64>();
        let mut mass = Matrix4::from_fn(|a, b| {
            sum_points(&|p| p.mass * p.shapes[a].dot(&p.shapes[b]))
                + top_rotation[a].dot(&(rotor_inertia * top_rotation[b]))
        });
        let rna = &points[nodes.fraction.len()..];
        let first = |points: &[Point], a: usize| points.iter().map(|p| p.shapes[a] * p.mass).sum();
        let angular = |points: &[Point], a: usize| {
            points
                .iter()
                .map(|p| p.at.cross(&p.shapes[a]) * p.mass)
                .sum::<Vec3>()
                + rotor_inertia * top_rotation[a]
        };
        let first_moment = std::array::from_fn(|a| first(&points, a));
        let angular_moment = std::array::from_fn(|a| angular(&points, a));
        let rna_first_moment = std::array::from_fn(|a| first(rna, a));
        let rna_angular_moment = std::array::from_fn(|a| angular(rna, a));
        let centripetal = std::array::from_fn(|a| {
            points
                .iter()
                .map(|p| p.shapes[a] * p.at.transpose() * p.mass)
                .sum()
        });

        let top_mass = masses.nacelle.0 + masses.rotor.0;
        let top_moment = masses.nacelle.0 * (masses.nacelle.1.z - top.z)
            + masses.rotor.0 * (masses.rotor.1.z - top.z);
        let mut stiffness = Matrix4::zeros();
        let mut damping = Matrix4::zeros();
        for (dir, pair, ratios, offset) in [
            (0, [shapes[0].0, shapes[1].0], &file.fa_damping_pct, 0),
            (1, [shapes[2].0, shapes[3].0], &file.ss_damping_pct, 2),
        ] {
            let gm = generalised::tower(&nodes, &pair, dir, ratios);
            let kg = generalised::tower_gravity(&nodes, &pair, top_mass, g);
            for i in 0..2 {
                for j in 0..2 {
                    let (a, b) = (offset + i, offset + j);
                    if enabled[a] && enabled[b] {
                        let turn = -g * top_moment * top_rotation[a].dot(&top_rotation[b]);
                        stiffness[(a, b)] = gm.stiffness[(i, j)] + kg[(i, j)] + turn;
                        damping[(a, b)] = gm.damping[(i, j)];
                    }
                }
            }
        }
        for a in 0..TOWER_MODES {
            if !enabled[a] {
                mass[(a, a)] = 1.0;
            }
        }
        Ok(Self {
            enabled,
            top,
            apex: masses.rotor.1,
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
            damping,
        })
    }

    /// Tower-top translation and rotation (body axes) of modal coordinates `q`.
    pub fn top_deflection(&self, q: &[f64; TOWER_MODES]) -> (Vec3, Vec3) {
        (
            modes_sum(&self.top_translation, q),
            modes_sum(&self.top_rotation, q),
        )
    }

    /// The motion of the nacelle frame, the rigid frame of the deflected tower top: a point
    /// p of the RNA (undeflected body coordinates) is at `pose.point(p)` and moves with
    /// `point_velocity(p)`, to first order in the deflection (module docs).
    pub fn nacelle_motion(
        &self,
        platform: &Motion,
        q: &[f64; TOWER_MODES],
        rate: &[f64; TOWER_MODES],
    ) -> Motion {
        let (t, theta) = self.top_deflection(q);
        let (t_dot, theta_dot) = self.top_deflection(rate);
        let r = &platform.pose.rotation;
        let turn = Rotation3::new(theta).into_inner();
        let shift = t + self.top - turn * self.top;
        Motion {
            pose: Pose {
                position: platform.pose.position + r * shift,
                rotation: r * turn,
            },
            velocity: platform.velocity
                + platform.angular_velocity.cross(&(r * shift))
                + r * (t_dot - theta_dot.cross(&self.top)),
            angular_velocity: platform.angular_velocity + r * theta_dot,
        }
    }

    /// The generalised forces `Q_a` of the module docs (the stiffness and damping excluded):
    /// `rotor` the rotor's wrench about the PRP and `shaft_moment` the spinning parts' moment
    /// on the nacelle (both inertial), `rotation` the platform's, `omega` its angular velocity
    /// (inertial), gravity `g`.
    pub fn generalised_forces(
        &self,
        rotor: &Wrench,
        shaft_moment: &Vec3,
        platform: &Pose,
        omega: &Vec3,
        g: f64,
        q: &[f64; TOWER_MODES],
    ) -> [f64; TOWER_MODES] {
        let to_body = platform.rotation.transpose();
        let force = to_body * rotor.force;
        let (t, _) = self.top_deflection(q);
        let apex = self.apex + t;
        let apex_moment = to_body * rotor.moment - apex.cross(&force);
        let moment = apex_moment - to_body * shaft_moment;
        let gravity = to_body * Vec3::new(0.0, 0.0, -g);
        let w = to_body * omega;
        std::array::from_fn(|a| {
            let apex_shape =
                self.top_translation[a] + self.top_rotation[a].cross(&(self.apex - self.top));
            let p = &self.centripetal[a];
            let centripetal = w.dot(&(p * w)) - w.norm_squared() * p.trace()
                + self.top_rotation[a].dot(&w.cross(&(self.rotor_inertia * w)));
            force.dot(&apex_shape)
                + moment.dot(&self.top_rotation[a])
                + self.first_moment[a].dot(&gravity)
                - centripetal
        })
    }

    /// Elastic and damping forces `−K q − C q̇`.
    pub fn restoring(
        &self,
        q: &[f64; TOWER_MODES],
        rate: &[f64; TOWER_MODES],
    ) -> [f64; TOWER_MODES] {
        let (q, rate) = (nalgebra::Vector4::from(*q), nalgebra::Vector4::from(*rate));
        let f = -(self.stiffness * q + self.damping * rate);
        [f[0], f[1], f[2], f[3]]
    }

    /// `(Σ S_a x_a, Σ H_a x_a)` in body axes for modal values x (deflections or accelerations).
    pub fn moments_of(&self, x: &[f64; TOWER_MODES]) -> (Vec3, Vec3) {
        (
            modes_sum(&self.first_moment, x),
            modes_sum(&self.angular_moment, x),
        )
    }

    /// The correction of the rigid topside's tower-base load (body axes, moment about the
    /// base at height `base_z`) for the deflection q and modal acceleration `accel`: the
    /// modal inertia `−Σ S_a q̈_a`, `−Σ (H_a − r_b × S_a) q̈_a` and the weight's moment of the
    /// deflected masses `(Σ S_a q_a) × g_b`.
    pub fn base_load_correction(
        &self,
        rotation: &Mat3,
        g: f64,
        base_z: f64,
        q: &[f64; TOWER_MODES],
        accel: &[f64; TOWER_MODES],
    ) -> Wrench {
        let moments = (&self.first_moment, &self.angular_moment);
        modal_correction(moments, rotation, g, &Vec3::new(0.0, 0.0, base_z), q, accel)
    }

    /// The yaw-bearing load of the rigid nacelle and rotor `rigid` (body axes, moment about
    /// the undeflected tower top) as ElastoDyn's YawBr*p: with the RNA's share of
    /// [`Self::base_load_correction`]'s terms, the moment moved to the deflected top
    /// (`− t × F`) and both turned into the nacelle frame (`R(θ)ᵀ`).
    pub fn yaw_bearing_load(
        &self,
        rigid: &Wrench,
        rotation: &Mat3,
        g: f64,
        q: &[f64; TOWER_MODES],
        accel: &[f64; TOWER_MODES],
    ) -> Wrench {
        let moments = (&self.rna_first_moment, &self.rna_angular_moment);
        let c = modal_correction(moments, rotation, g, &self.top, q, accel);
        let (t, theta) = self.top_deflection(q);
        let force = rigid.force + c.force;
        let moment = rigid.moment + c.moment - t.cross(&force);
        let to_nacelle = Rotation3::new(theta).into_inner().transpose();
        Wrench {
            force: to_nacelle * force,
            moment: to_nacelle * moment,
        }
    }

    /// The apex's displacement per unit modal values `x`, body axes.
    pub fn apex_shape(&self, x: &[f64; TOWER_MODES]) -> Vec3 {
        let (t, w) = self.top_deflection(x);
        t + w.cross(&(self.apex - self.top))
    }

    /// The coupling block `[R S; R H]` of the platform's rows (6 × 4, inertial axes).
    pub fn coupling(&self, rotation: &Mat3) -> nalgebra::SMatrix<f64, 6, TOWER_MODES> {
        let mut c = nalgebra::SMatrix::<f64, 6, TOWER_MODES>::zeros();
        for a in 0..TOWER_MODES {
            let (s, h) = (
                rotation * self.first_moment[a],
                rotation * self.angular_moment[a],
            );
            for i in 0..3 {
                c[(i, a)] = s[i];
                c[(3 + i, a)] = h[i];
            }
        }
        c
    }

    /// The static deflection step `K⁻¹ r` of the modal residual `r = S·A + H·α + M q̈`
    /// (body axes) of an evaluation: zero at a static equilibrium of the tower under the
    /// evaluation's loads. Slots switched off get zero.
    pub fn static_step(
        &self,
        acceleration: &Vec3,
        angular_acceleration: &Vec3,
        modal_acceleration: &[f64; TOWER_MODES],
    ) -> [f64; TOWER_MODES] {
        let q_ddot = nalgebra::Vector4::from(*modal_acceleration);
        let inertia = self.mass * q_ddot;
        let residual = nalgebra::Vector4::from_fn(|a, _| {
            if self.enabled[a] {
                self.first_moment[a].dot(acceleration)
                    + self.angular_moment[a].dot(angular_acceleration)
                    + inertia[a]
            } else {
                0.0
            }
        });
        let mut k = self.stiffness;
        for a in 0..TOWER_MODES {
            if !self.enabled[a] {
                k[(a, a)] = 1.0;
            }
        }
        let step = k.lu().solve(&residual).unwrap_or_default();
        [step[0], step[1], step[2], step[3]]
    }
}

/// The modal terms of a part's load on the point `point` below it (body axes): `−Σ S_a q̈_a`,
/// `−Σ (H_a − r × S_a) q̈_a` and `(Σ S_a q_a) × g_b`, with the part's moments `(S, H)`.
fn modal_correction(
    (first, angular): (&[Vec3; TOWER_MODES], &[Vec3; TOWER_MODES]),
    rotation: &Mat3,
    g: f64,
    point: &Vec3,
    q: &[f64; TOWER_MODES],
    accel: &[f64; TOWER_MODES],
) -> Wrench {
    let (s, h) = (modes_sum(first, accel), modes_sum(angular, accel));
    let gravity = rotation.transpose() * Vec3::new(0.0, 0.0, -g);
    Wrench {
        force: -s,
        moment: -(h - point.cross(&s)) + modes_sum(first, q).cross(&gravity),
    }
}

/// `Σ_a v_a x_a` over the mode slots (shaders/tower.wgsl `modes_sum`).
fn modes_sum(v: &[Vec3; TOWER_MODES], x: &[f64; TOWER_MODES]) -> Vec3 {
    (0..TOWER_MODES).map(|a| v[a] * x[a]).sum()
}
