//! Tower influence on the blade elements' inflow: potential flow around the tower (AeroDyn
//! `TwrPotent = 1`) and, optionally, Powles' downwind shadow (AeroDyn `TwrShadow = 1`).
//!
//! # Potential flow
//! The tower section is a circular cylinder of radius R_t = D/2 in the wind W normal to its
//! axis. The complex potential of uniform flow past a cylinder, F(ζ) = W (ζ + R_t²/ζ) with
//! ζ = x + i y (x along the wind, y across it; Batchelor 1967, "An Introduction to Fluid
//! Dynamics", §6.4), gives the velocity u − i v = dF/dζ = W (1 − R_t²/ζ²), i.e. in polar
//! coordinates (r, θ) about the tower axis
//!
//! ```text
//! u = W (1 − (R_t/r)² cos 2θ),   v = −W (R_t/r)² sin 2θ
//! ```
//! and in the coordinates normalised by the tower radius, x̄ = x/R_t, ȳ = y/R_t,
//! r̄² = x̄² + ȳ², the disturbance (AeroDyn `CalculateTowerInfluence`, `TwrPotent_baseline`)
//!
//! ```text
//! u/W − 1 = (ȳ² − x̄²) / r̄⁴,   v/W = −2 x̄ ȳ / r̄⁴.
//! ```
//!
//! # Powles shadow
//! Downwind of the tower (x̄ > 0) inside the wake width |ȳ| < √r̄ (AeroDyn theory manual,
//! "Tower shadow models"; Powles 1983, "The effects of tower shadow on the dynamics of a
//! horizontal-axis wind turbine", Wind Engineering 7):
//!
//! ```text
//! u_shadow/W = −C_d / √r̄ · cos²(π ȳ / (2 √r̄)),   limited to ≥ −0.5
//! ```
//! with C_d the tower's drag coefficient.
//!
//! # Geometry (AeroDyn `TwrInfl_NearestLine2Element`)
//! x̂ is the relative wind at the tower (wind minus tower motion) with its component along the
//! tower axis t̂ removed, normalised; ŷ = t̂ × x̂; W = V_rel · x̂. The element's offset from the
//! nearest point on the tower axis gives x̄, ȳ; the disturbance u_d W x̂ + v_d W ŷ is added to
//! the element's undisturbed inflow. As AeroDyn (`getLocalTowerProps`), an element more than
//! 20 D from the tower surface, or within 0.01 D of it (a tower strike), is left undisturbed.
//! An element whose projection falls off the tower (above its top) is the caller's to leave
//! undisturbed (AeroDyn then uses the nearest tower node and applies the influence within one
//! tower radius of it).
//!
//! # In the rotor ([`Tower::disturbed_wind`])
//! The tower stands on the platform's centreline: its axis is the z axis through the origin
//! of the frame the rotor's loads are computed in, with
//! AeroDyn's tower nodes (`TwrElev`, `TwrDiam`, `TwrCd`) as stations up that axis and the
//! diameter and drag coefficient linear between them (as AeroDyn's line-2 elements). A blade
//! element at body position p is compared with the tower point at its own height, (0, 0, p_z):
//! the offset is p's horizontal part and D, C_d are the tower's there; an element above the
//! tower's top (the upper half of the rotor) or below its base is left undisturbed. The
//! relative wind at the tower is the element's undisturbed free-stream wind minus the tower
//! point's velocity from platform motion: the free stream is taken at the element rather
//! than resampled at the tower point, at the same height and a few metres away (the
//! disturbance decays as (R_t/r)², so what matters lies within a few diameters of the tower).
//! The disturbance is added to the element's wind before its velocity is subtracted, as
//! AeroDyn's `DisturbedInflow`.
//!
//! That frame is the platform's for a rigid tower. With the flexible tower
//! (`[model.dofs]`, [`crate::model::structure::tower`]) it is the nacelle frame, the rigid
//! frame of the deflected tower top, so the tower is taken as the straight line along the top's
//! deflected axis: the bending of the tower below its top is neglected. For a top deflection
//! δ and a tower bent as φ(x) ≈ x² that misplaces the tower at height fraction x by
//! ≈ δ (1 − x)², ≈ 0.6 δ where the blade tips pass (x ≈ 0.23), against blade–tower distances
//! of 5–13 m there: ≈ 0.3 m at a rated δ ≈ 0.5 m, a few per cent of a 5 % deficit.

use crate::model::frame::{Motion, Vec3};

/// Which tower-influence models are on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TowerInfluenceModels {
    /// Potential flow around the tower (AeroDyn `TwrPotent = 1`).
    pub potential: bool,
    /// Powles' downwind shadow (AeroDyn `TwrShadow = 1`).
    pub shadow: bool,
}

impl TowerInfluenceModels {
    /// Whether any model is on.
    pub fn any(&self) -> bool {
        self.potential || self.shadow
    }
}

/// The tower as the rotor's blade elements see it (module docs, "In the rotor").
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Tower {
    /// Which influence models are on; none leaves every element's wind as it is.
    pub models: TowerInfluenceModels,
    /// Station heights on the tower axis above the PRP (body z), strictly rising, m.
    pub elevation: Vec<f64>,
    /// Outer diameter at each station, m.
    pub diameter: Vec<f64>,
    /// Drag coefficient at each station (the Powles shadow's C_d).
    pub drag: Vec<f64>,
}

impl Tower {
    /// The diameter (m) and drag coefficient at body height `z`, linear between the stations,
    /// or `None` below the first station or above the last.
    pub fn section(&self, z: f64) -> Option<(f64, f64)> {
        let n = self.elevation.len();
        if n < 2 || !(self.elevation[0]..=self.elevation[n - 1]).contains(&z) {
            return None;
        }
        let i = self.elevation.partition_point(|&e| e <= z).clamp(1, n - 1);
        let (z0, z1) = (self.elevation[i - 1], self.elevation[i]);
        let w = (z - z0) / (z1 - z0);
        let lerp = |v: &[f64]| v[i - 1] + w * (v[i] - v[i - 1]);
        Some((lerp(&self.diameter), lerp(&self.drag)))
    }

    /// The undisturbed free-stream `wind` (inertial axes, m/s) at the blade element at body
    /// position `point` of the platform in `motion`, disturbed by the tower (module docs, "In
    /// the rotor"). Returns `wind` itself, bit for bit, where no model is on, off the tower's
    /// height range and beyond [`FAR_CLEARANCE`] diameters, before any other work.
    pub fn disturbed_wind(&self, point: Vec3, wind: Vec3, motion: &Motion) -> Vec3 {
        if !self.models.any() {
            return wind;
        }
        let Some((diameter, drag)) = self.section(point.z) else {
            return wind;
        };
        let offset = Vec3::new(point.x, point.y, 0.0);
        if offset.norm_squared() > ((FAR_CLEARANCE + 0.5) * diameter).powi(2) {
            return wind;
        }
        let rot = &motion.pose.rotation;
        let tower_point = Vec3::new(0.0, 0.0, point.z);
        let relative = rot.transpose() * (wind - motion.point_velocity(&tower_point));
        let added = added_velocity(self.models, offset, Vec3::z(), diameter, drag, relative);
        wind + rot * added
    }
}

/// Beyond this clearance from the tower surface, in tower diameters, no influence
/// (AeroDyn `getLocalTowerProps`).
pub const FAR_CLEARANCE: f64 = 20.0;
/// Within this clearance, in tower diameters, no influence (stagnation point; AeroDyn).
pub const NEAR_CLEARANCE: f64 = 0.01;
/// Lower limit on the Powles shadow's velocity fraction (AeroDyn `CalculateTowerInfluence`).
pub const MAX_SHADOW_DEFICIT: f64 = -0.5;

/// The disturbance as fractions of W: (u/W − 1 along the wind, v/W across it) at the
/// normalised position (x̄, ȳ) (see the module doc).
pub fn disturbance(models: TowerInfluenceModels, xbar: f64, ybar: f64, drag: f64) -> [f64; 2] {
    let r2 = xbar * xbar + ybar * ybar;
    let [mut u, mut v] = [0.0, 0.0];
    if models.potential {
        let r4 = r2 * r2;
        u += (ybar * ybar - xbar * xbar) / r4;
        v -= 2.0 * xbar * ybar / r4;
    }
    if models.shadow && xbar > 0.0 {
        let root = r2.sqrt().sqrt();
        if ybar.abs() < root {
            let c = (std::f64::consts::FRAC_PI_2 * ybar / root).cos();
            u += (-drag / root * c * c).max(MAX_SHADOW_DEFICIT);
        }
    }
    [u, v]
}

/// The velocity to add to an element's inflow, m/s.
///
/// `offset`: the element's position minus the nearest point on the tower axis, m (normal to
/// the axis); `axis`: the tower axis direction (unit); `diameter`, `drag`: the tower's local
/// diameter (m) and drag coefficient there; `relative_wind`: the wind minus the tower's
/// velocity at that point, m/s.
pub fn added_velocity(
    models: TowerInfluenceModels,
    offset: Vec3,
    axis: Vec3,
    diameter: f64,
    drag: f64,
    relative_wind: Vec3,
) -> Vec3 {
    let clearance = offset.norm() - 0.5 * diameter;
    let normal_wind = relative_wind - relative_wind.dot(&axis) * axis;
    let w = normal_wind.norm();
    if clearance > FAR_CLEARANCE * diameter || clearance <= NEAR_CLEARANCE * diameter || w == 0.0 {
        return Vec3::zeros();
    }
    let x_hat = normal_wind / w;
    let y_hat = axis.cross(&x_hat);
    let scale = 2.0 / diameter;
    let [u, v] = disturbance(
        models,
        scale * offset.dot(&x_hat),
        scale * offset.dot(&y_hat),
        drag,
    );
    w * (u * x_hat + v * y_hat)
}

#[cfg(test)]
mod tests {
    use super::*;

    const BOTH: TowerInfluenceModels = TowerInfluenceModels {
        potential: true,
        shadow: true,
    };

    #[test]
    fn shadow_only_downwind_and_limited() {
        let shadow = TowerInfluenceModels {
            potential: false,
            shadow: true,
        };
        assert_eq!(disturbance(shadow, -3.0, 0.0, 1.0), [0.0, 0.0]);
        // On the centreline at x̄ = 4: −C_d / √4.
        assert!((disturbance(shadow, 4.0, 0.0, 1.0)[0] + 0.5).abs() < 1e-15);
        // Close behind the tower the deficit is limited to −0.5.
        assert_eq!(disturbance(shadow, 1.1, 0.0, 1.0)[0], MAX_SHADOW_DEFICIT);
        // Outside the wake width |ȳ| < √r̄ nothing.
        assert_eq!(disturbance(shadow, 4.0, 2.5, 1.0)[0], 0.0);
    }

    #[test]
    fn far_and_inside_are_undisturbed() {
        let axis = Vec3::z();
        let wind = Vec3::new(10.0, 0.0, 0.0);
        let far = Vec3::new(-(20.5 * 6.0 + 3.0), 0.0, 0.0);
        assert_eq!(
            added_velocity(BOTH, far, axis, 6.0, 1.0, wind),
            Vec3::zeros()
        );
        let inside = Vec3::new(-2.0, 0.0, 0.0);
        assert_eq!(
            added_velocity(BOTH, inside, axis, 6.0, 1.0, wind),
            Vec3::zeros()
        );
    }
}
