//! Skewed inflow: the rotor's skew angle and the Pitt–Peters / Glauert skewed-wake correction
//! of the axial induction (AeroDyn `SkewMod`, "Pitt/Peters" redistribution, `BEM_Mod = 1`).
//!
//! # Skew angle
//! χ₀ is the angle between the rotor axis x̂ and the disc's relative wind V (the disc-averaged
//! wind minus the hub's translational velocity, so that platform motion tilts it), as AeroDyn
//! `SetInputsForBEMT`: χ₀ = acos(x̂ · V / |V|). The wake leaves the disc at the larger angle
//! χ = (1 + 0.6 a) χ₀ (Burton et al. 2011, "Wind Energy Handbook", 2nd ed., yawed rotor;
//! AeroDyn `ApplySkewedWakeCorrection`, as coded there), with a the element's axial induction.
//!
//! # Correction
//! The induction rises toward the downwind side of the disc, where the disc lies over the
//! skewed wake (Glauert 1926; Coleman, Feingold & Stempin 1945, NACA-WR-L-29 for tan(χ/2);
//! Pitt & Peters 1981, Vertica 5, for the factor 15π/32):
//!
//! ```text
//! a_skew = a (1 + 15π/32 · F · tan(χ/2) · (r/R) · cos(ψ − ψ_dw))
//! ```
//! with F the element's Prandtl tip/hub loss factor, r/R its span ratio and ψ − ψ_dw its
//! azimuth from the most downwind blade position (AeroDyn `psiSkewOffset`). For |χ| > π/2
//! tan(χ/2) is held at 1, as AeroDyn.
//!
//! # Azimuth convention
//! As [`crate::model::bem`]: blade radial direction e_r(ψ) = cos ψ ẑ_s + sin ψ (x̂_s × ẑ_s),
//! ψ = 0 along the in-plane "up" ẑ_s. The most downwind position is where e_r points along the
//! in-plane part of V.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::model::frame::Vec3;

/// Pitt and Peters' coefficient 15π/32 (AeroDyn `yawCorrFactor` default).
pub const PITT_PETERS: f64 = 15.0 * PI / 32.0;

/// The disc's relative wind: disc-averaged wind minus the hub's translational velocity, m/s.
pub fn relative_wind(disc_wind: Vec3, hub_velocity: Vec3) -> Vec3 {
    disc_wind - hub_velocity
}

/// χ₀ = acos(x̂ · V / |V|) in [0, π], rad; 0 for V = 0 (AeroDyn).
pub fn skew_angle(rotor_axis: Vec3, relative_wind: Vec3) -> f64 {
    let v = relative_wind.norm();
    if v == 0.0 {
        return 0.0;
    }
    (rotor_axis.dot(&relative_wind) / v).clamp(-1.0, 1.0).acos()
}

/// ψ_dw: the azimuth (convention above) at which the blade points along the in-plane part of
/// the relative wind; 0 where that part vanishes (no skew).
pub fn downwind_azimuth(rotor_axis: Vec3, rotor_up: Vec3, relative_wind: Vec3) -> f64 {
    let in_plane = relative_wind - relative_wind.dot(&rotor_axis) * rotor_axis;
    let side = rotor_axis.cross(&rotor_up);
    let (s, c) = (in_plane.dot(&side), in_plane.dot(&rotor_up));
    if s == 0.0 && c == 0.0 {
        0.0
    } else {
        s.atan2(c)
    }
}

/// The wake skew angle χ = (1 + 0.6 a) χ₀, rad.
pub fn wake_skew(skew: f64, axial_induction: f64) -> f64 {
    (1.0 + 0.6 * axial_induction) * skew
}

/// The corrected axial induction a_skew (module doc). `skew` is χ₀; `loss` is F;
/// `cos_azimuth_from_downwind` is cos(ψ − ψ_dw) (taken by the caller, once per blade).
/// χ₀ = 0 returns `axial_induction` unchanged.
pub fn skewed_induction(
    axial_induction: f64,
    skew: f64,
    span_ratio: f64,
    loss: f64,
    cos_azimuth_from_downwind: f64,
) -> f64 {
    let chi = wake_skew(skew.abs(), axial_induction);
    let tan_half = if chi > FRAC_PI_2 {
        1.0
    } else {
        (0.5 * chi).tan()
    };
    axial_induction * (1.0 + PITT_PETERS * loss * tan_half * span_ratio * cos_azimuth_from_downwind)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_wind_no_skew() {
        assert_eq!(skew_angle(Vec3::x(), Vec3::zeros()), 0.0);
        assert_eq!(
            downwind_azimuth(Vec3::x(), Vec3::z(), Vec3::new(5.0, 0.0, 0.0)),
            0.0
        );
    }

    #[test]
    fn large_wake_skew_holds_tan_at_one() {
        // χ₀ = 80°, a = 0.4: χ = 1.24 · 80° > 90°, so tan(χ/2) → 1.
        let a = skewed_induction(0.4, 80f64.to_radians(), 1.0, 1.0, 1.0);
        assert!((a - 0.4 * (1.0 + PITT_PETERS)).abs() < 1e-15);
    }
}
