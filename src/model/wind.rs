//! Wind: the instantaneous inflow seen by the rotor.
//!
//! Steady wind follows the power-law shear profile `U(z) = U_hub (z / z_hub)^α`
//! (IEC 61400-1 normal wind profile; α = 0.14 offshore per IEC 61400-3). Turbulence is a
//! hub-height longitudinal time series added uniformly over the rotor, as the model paper
//! does (Barooni et al., §2.1: free-stream speed at hub height, steady or turbulent, von
//! Kármán spectrum).
//!
//! The series is synthesised by the spectral method (Shinozuka & Deodatis 1991; Veers 1988,
//! SAND88-0152, as in TurbSim): a periodic record of `N` samples at `dt` is the sum of the
//! harmonics `f_k = k/(N dt)`, `k = 1 … ⌊(N−1)/2⌋`, with deterministic amplitudes
//! `a_k = √(2 S(f_k) Δf)` and independent uniform random phases, summed by one inverse FFT.
//! The Nyquist harmonic is left out: its variance would depend on its phase. Because the
//! amplitudes are deterministic, the record's variance is exactly `Σ S(f_k) Δf` whatever the
//! seed; the part of σ² outside `[Δf, 1/(2 dt)]` is missing unless
//! [`TurbulenceParams::scale_to_sigma`] rescales the record to σ exactly (TurbSim's
//! `ScaleIEC = 1`, hub scaling).
//!
//! A realisation's [`Wind`] is either that hub-point series or a full field
//! ([`crate::model::wind_field`]); the rotor samples either through [`FreeStream`].

use crate::model::frame::Vec3;
use crate::model::waves::uniform_phase;
use crate::model::wind_field::WindField;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;
use std::sync::Arc;

/// What the blade elements sample: the undisturbed wind velocity at an inertial point at one
/// instant.
pub trait FreeStream {
    /// Wind velocity (inertial axes) at the inertial point p, m/s.
    fn velocity_at(&self, p: &Vec3) -> Vec3;

    /// The hub-height speed that scales the rotor's thrust and power coefficients, m/s.
    fn hub_speed(&self) -> f64;
}

/// The free-stream wind at one instant, along +x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inflow {
    /// Speed at hub height, m/s.
    pub hub_speed: f64,
    /// Power-law shear exponent α (0 = uniform).
    pub shear_exponent: f64,
    /// Reference (undisplaced hub) height above SWL, m.
    pub hub_height: f64,
}

impl Inflow {
    /// Uniform wind (no shear).
    pub fn uniform(hub_speed: f64, hub_height: f64) -> Self {
        Self {
            hub_speed,
            shear_exponent: 0.0,
            hub_height,
        }
    }

    /// Wind speed at height z above SWL (zero at and below the surface).
    pub fn speed_at(&self, z: f64) -> f64 {
        if self.shear_exponent == 0.0 {
            return self.hub_speed;
        }
        if z <= 0.0 {
            return 0.0;
        }
        self.hub_speed * (z / self.hub_height).powf(self.shear_exponent)
    }
}

impl FreeStream for Inflow {
    /// The sheared profile along +x at the point's height: the hub-point series' inflow.
    fn velocity_at(&self, p: &Vec3) -> Vec3 {
        Vec3::new(self.speed_at(p.z), 0.0, 0.0)
    }

    fn hub_speed(&self) -> f64 {
        self.hub_speed
    }
}

/// The wind of one realisation (`wind.kind`).
#[derive(Debug, Clone, PartialEq)]
pub enum Wind {
    /// A hub-height record applied over the rotor with the shear profile (`"hub"`).
    Hub(WindSeries),
    /// A full three-component field over the rotor (`"field"`, `"turbsim"`), shared by the
    /// realisations that read the same file.
    Field(Arc<WindField>),
}

impl Wind {
    /// What the rotor samples at time t: the series' sheared inflow (shear exponent and
    /// reference height as [`WindSeries::inflow_at`]) or the field at t.
    pub fn inflow_at(&self, t: f64, shear_exponent: f64, hub_height: f64) -> RotorInflow<'_> {
        match self {
            Self::Hub(series) => {
                RotorInflow::Profile(series.inflow_at(t, shear_exponent, hub_height))
            }
            Self::Field(field) => RotorInflow::Field { field, t },
        }
    }

    /// The wind at the undisplaced hub point (0, 0, `hub_height`) at t, inertial, m/s: the
    /// series there (its shear factor is 1), or the field's (InflowWind's `Wind1VelX`,
    /// `Wind1VelY`, `Wind1VelZ` at that point, the field's own hub height).
    pub fn hub_velocity(&self, t: f64) -> Vec3 {
        match self {
            Self::Hub(series) => Vec3::new(series.speed_at(t), 0.0, 0.0),
            Self::Field(field) => Vec3::from(field.hub_velocity(t)),
        }
    }

    /// The hub-point series, when the wind is one.
    pub fn hub_series(&self) -> Option<&WindSeries> {
        match self {
            Self::Hub(series) => Some(series),
            Self::Field(_) => None,
        }
    }
}

/// The free stream of one instant: a sheared profile, or a field sampled at each point
/// ([`WindField::velocity`]: bilinear in space, linear in time, frozen-turbulence advection).
#[derive(Debug, Clone, Copy)]
pub enum RotorInflow<'a> {
    /// The hub-point series' profile.
    Profile(Inflow),
    /// A full field at time `t`, s.
    Field {
        /// The field.
        field: &'a WindField,
        /// Simulation time, s.
        t: f64,
    },
}

impl FreeStream for RotorInflow<'_> {
    fn velocity_at(&self, p: &Vec3) -> Vec3 {
        match self {
            Self::Profile(inflow) => inflow.velocity_at(p),
            Self::Field { field, t } => Vec3::from(field.velocity(p.x, p.y, p.z, *t)),
        }
    }

    /// The field's u at the hub point (InflowWind's `Wind1VelX`).
    fn hub_speed(&self) -> f64 {
        match self {
            Self::Profile(inflow) => inflow.hub_speed,
            Self::Field { field, t } => field.hub_velocity(*t)[0],
        }
    }
}

/// IEC 61400-1 ed.3 turbulence category (§6.3, table 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TurbulenceClass {
    /// Higher turbulence, I_ref = 0.16.
    A,
    /// Medium turbulence, I_ref = 0.14.
    B,
    /// Lower turbulence, I_ref = 0.12.
    C,
}

impl TurbulenceClass {
    /// Expected turbulence intensity at 15 m/s, I_ref (IEC 61400-1 ed.3, table 1).
    pub fn reference_intensity(self) -> f64 {
        match self {
            Self::A => 0.16,
            Self::B => 0.14,
            Self::C => 0.12,
        }
    }

    /// Normal turbulence model σ₁ = I_ref (0.75 V_hub + b), b = 5.6 m/s
    /// (IEC 61400-1 ed.3, §6.3.1.3), m/s.
    pub fn ntm_sigma(self, hub_speed: f64) -> f64 {
        self.reference_intensity() * (0.75 * hub_speed + 5.6)
    }
}

/// One-sided spectrum of the longitudinal turbulence at hub height.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TurbulenceSpectrum {
    /// IEC 61400-1 ed.3 Annex B (Kaimal model, table B.1):
    /// `S₁(f) = 4σ₁² L₁/V / (1 + 6 f L₁/V)^{5/3}`, `L₁ = 8.1 Λ₁`, with the ed.3 scale
    /// parameter `Λ₁ = 0.7 z` for z ≤ 60 m, 42 m above (§6.3).
    Kaimal,
    /// IEC 61400-1 ed.2 (1999) §6.3.1.3 / Annex B:
    /// `S₁(f) = 4σ₁² L/V / (1 + 70.8 (f L/V)²)^{5/6}`, `L = 3.5 Λ₁`, with the ed.2 scale
    /// parameter `Λ₁ = 0.7 z` for z < 30 m, 21 m above. The model paper's choice
    /// (Barooni et al., §2.1, ref. 45). TurbSim's IECVKM uses the same L with 71 for 70.8.
    VonKarman,
}

impl TurbulenceSpectrum {
    /// Integral length scale L of the longitudinal component at height z, m.
    pub fn length_scale(self, z: f64) -> f64 {
        match self {
            Self::Kaimal => 8.1 * 0.7 * z.min(60.0),
            Self::VonKarman => 3.5 * 0.7 * z.min(30.0),
        }
    }

    /// Spectral density S₁(f) in (m/s)²/Hz at frequency f (Hz) for standard deviation σ,
    /// mean speed V and height z. Both integrate to σ² over 0 < f < ∞ (von Kármán to
    /// 0.9999, 70.8 being a rounded constant).
    pub fn density(self, f: f64, sigma: f64, mean_speed: f64, z: f64) -> f64 {
        let t = self.length_scale(z) / mean_speed;
        match self {
            Self::Kaimal => kaimal_density(f, sigma, t),
            Self::VonKarman => von_karman_longitudinal_density(f, sigma, t),
        }
    }
}

/// Kaimal spectral density `4σ² T / (1 + 6 f T)^{5/3}`, (m/s)²/Hz, of a component with
/// standard deviation σ and time scale `T = L_k / V` (IEC 61400-1 ed.3 Annex B, table B.1;
/// the same form for u, v and w with their own σ_k and L_k).
pub fn kaimal_density(f: f64, sigma: f64, time_scale: f64) -> f64 {
    let x = f * time_scale;
    4.0 * sigma * sigma * time_scale / (1.0 + 6.0 * x).powf(5.0 / 3.0)
}

/// Von Kármán longitudinal density `4σ² T / (1 + 70.8 (f T)²)^{5/6}`, (m/s)²/Hz, with
/// `T = L / V` (IEC 61400-1 ed.2 §6.3.1.3).
pub fn von_karman_longitudinal_density(f: f64, sigma: f64, time_scale: f64) -> f64 {
    let x = f * time_scale;
    4.0 * sigma * sigma * time_scale / (1.0 + 70.8 * x * x).powf(5.0 / 6.0)
}

/// Von Kármán lateral and vertical density
/// `4σ² T (1 + 755.2 (f T)²) / (1 + 283.2 (f T)²)^{11/6}`, (m/s)²/Hz, with `T = L / V`
/// (IEC 61400-1 ed.2 Annex B, isotropic model; TurbSim's IECVKM).
pub fn von_karman_transverse_density(f: f64, sigma: f64, time_scale: f64) -> f64 {
    let x2 = (f * time_scale).powi(2);
    4.0 * sigma * sigma * time_scale * (1.0 + 755.2 * x2) / (1.0 + 283.2 * x2).powf(11.0 / 6.0)
}

/// What a turbulent hub-height series is made from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurbulenceParams {
    /// Spectrum shape.
    pub spectrum: TurbulenceSpectrum,
    /// Mean hub-height speed V, m/s.
    pub mean_speed: f64,
    /// Standard deviation σ₁ of the longitudinal component, m/s (turbulence intensity × V;
    /// see [`TurbulenceClass::ntm_sigma`]).
    pub sigma: f64,
    /// Hub height z, m (sets the length scale).
    pub hub_height: f64,
    /// Rescale the record so its standard deviation is σ exactly (TurbSim `ScaleIEC = 1`);
    /// otherwise it keeps the spectrum's level and lacks the variance outside the
    /// resolved band.
    pub scale_to_sigma: bool,
}

/// A periodic hub-height wind-speed record sampled at a fixed step.
#[derive(Debug, Clone, PartialEq)]
pub struct WindSeries {
    /// Sample spacing, s.
    pub dt: f64,
    /// Hub-height speeds at t = 0, dt, 2 dt, …; the record repeats with period `len · dt`.
    pub speeds: Vec<f64>,
}

impl WindSeries {
    /// A constant wind (one sample; every time gives it).
    pub fn steady(speed: f64) -> Self {
        Self {
            dt: 1.0,
            speeds: vec![speed],
        }
    }

    /// A turbulent record of `n` samples at `dt` (period `n dt`), by the spectral method of
    /// the module docs. Phases are one [`uniform_phase`] per harmonic in increasing
    /// frequency from `Xoshiro256PlusPlus::seed_from_u64(seed)`. The same seed gives the same
    /// phases everywhere and a bit-identical record on the same machine; across CPUs the
    /// FFT's SIMD path and libm's `powf` may differ in the last bits.
    pub fn turbulent(params: &TurbulenceParams, n: usize, dt: f64, seed: u64) -> Self {
        assert!(
            n >= 3 && dt > 0.0,
            "a turbulent record needs n ≥ 3 samples and dt > 0"
        );
        let df = 1.0 / (n as f64 * dt);
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut bins = vec![Complex64::new(0.0, 0.0); n];
        let mut variance = 0.0;
        for k in 1..=(n - 1) / 2 {
            let s = params.spectrum.density(
                k as f64 * df,
                params.sigma,
                params.mean_speed,
                params.hub_height,
            );
            variance += s * df;
            // a cos(ωt + φ) = (a/2) e^{i(ωt+φ)} + c.c.: bin k and its mirror N − k.
            let half = 0.5 * (2.0 * s * df).sqrt();
            let bin = Complex64::from_polar(half, uniform_phase(&mut rng));
            bins[k] = bin;
            bins[n - k] = bin.conj();
        }
        FftPlanner::new().plan_fft_inverse(n).process(&mut bins);
        let gain = if params.scale_to_sigma && variance > 0.0 {
            params.sigma / variance.sqrt()
        } else {
            1.0
        };
        let speeds = bins
            .iter()
            .map(|c| params.mean_speed + gain * c.re)
            .collect();
        Self { dt, speeds }
    }

    /// Duration of one period of the record, s.
    pub fn period(&self) -> f64 {
        self.speeds.len() as f64 * self.dt
    }

    /// Hub-height speed at time t, linearly interpolated and periodic in t (the record's end
    /// joins its start, as the synthesis makes it periodic), m/s.
    pub fn speed_at(&self, t: f64) -> f64 {
        let n = self.speeds.len();
        let s = (t / self.dt).rem_euclid(n as f64);
        let i = (s.floor() as usize).min(n - 1);
        let frac = s - i as f64;
        let a = self.speeds[i];
        let b = self.speeds[(i + 1) % n];
        a + frac * (b - a)
    }

    /// The inflow at time t for a rotor with this shear exponent and hub height.
    pub fn inflow_at(&self, t: f64, shear_exponent: f64, hub_height: f64) -> Inflow {
        Inflow {
            hub_speed: self.speed_at(t),
            shear_exponent,
            hub_height,
        }
    }
}
