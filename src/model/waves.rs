//! Airy (linear) waves in water of finite depth, and current.
//!
//! A sea is a sum of regular components `ηᵢ = aᵢ cos(kᵢ·(x cos βᵢ + y sin βᵢ) − ωᵢ t + φᵢ)`.
//! Particle kinematics follow linear Airy theory in finite depth h (e.g. Faltinsen 1990,
//! table 2.1), evaluated at the point itself for z ≤ 0 and zero above the still-water level
//! (no stretching, as HydroDyn with WaveStMod = 0):
//! - horizontal velocity `u = ω a cosh(k(z+h))/sinh(kh) · cos θ` along the heading,
//! - vertical velocity   `w = ω a sinh(k(z+h))/sinh(kh) · sin θ`,
//! - accelerations their time derivatives, and the dynamic pressure
//!   `p/ρ = g a cosh(k(z+h))/cosh(kh) · cos θ`.
//!
//! Irregular seas are long-crested (one heading, no spreading) and built by the
//! random-phase, deterministic-amplitude method: component i of n sits at the midpoint
//! `ωᵢ = ω_min + (i + ½) Δω` of n equal bins over `[ω_min, ω_max]` and has amplitude
//! `aᵢ = √(2 S(ωᵢ) Δω)` and a uniform random phase (the scheme of Jonkman 2007,
//! NREL/TP-500-41958, for the incident waves of HydroDyn, there on the FFT grid). Deterministic amplitudes
//! reproduce the spectrum exactly in every realisation but understate the scatter of
//! wave-group statistics (Tucker, Challenor & Carter 1984, Appl. Ocean Res. 6(2)). Equal
//! spacing makes the record repeat after `2π/Δω` (up to one common phase shift of all
//! components, so the wave groups recur), which should exceed the simulated time: 444 s for
//! 200 components on the default grid at Tp = 10 s; raise the count for longer runs.
//! Σ aᵢ²/2 is the variance of every realisation, whatever the seed.

use crate::model::frame::Vec3;
use rand::rngs::Xoshiro256PlusPlus;
use rand::{Rng, SeedableRng};
use std::f64::consts::TAU;

/// One regular wave component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveComponent {
    /// Amplitude, m.
    pub amplitude: f64,
    /// Angular frequency, rad/s.
    pub omega: f64,
    /// Wave number, rad/m (from [`wave_number`]).
    pub k: f64,
    /// Phase, rad.
    pub phase: f64,
    /// Direction of travel, rad from +x about +z.
    pub direction: f64,
}

/// Fluid kinematics at one point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kinematics {
    /// Fluid velocity (waves + current), m/s.
    pub velocity: Vec3,
    /// Fluid acceleration (waves), m/s².
    pub acceleration: Vec3,
    /// Dynamic wave pressure divided by the water density, m²/s².
    pub pressure: f64,
}

/// Finite-depth dispersion: the k that solves `ω² = g k tanh(k h)`, to machine precision.
///
/// Newton's method on `f(k) = g k tanh(kh) − ω²`, started from the larger of the deep-water
/// value `ω²/g` and the shallow-water value `ω/√(gh)`. Both are lower bounds of the root
/// (tanh(kh) ≤ 1 and tanh(kh) ≤ kh), and the larger is within 20 % of it everywhere (worst
/// at ω²h/g = 1, where kh = 1.1997); f is increasing, so Newton converges from there in a
/// handful of steps. 50 is a budget that is never reached.
pub fn wave_number(omega: f64, depth: f64, gravity: f64) -> f64 {
    if omega <= 0.0 {
        return 0.0;
    }
    let w2 = omega * omega;
    let mut k = (w2 / gravity).max(omega / (gravity * depth).sqrt());
    for _ in 0..50 {
        let t = (k * depth).tanh();
        let f = gravity * k * t - w2;
        let df = gravity * (t + k * depth * (1.0 - t * t));
        let step = f / df;
        k -= step;
        if step.abs() <= 1e-15 * k {
            break;
        }
    }
    k
}

/// A one-sided wave spectrum S(ω) in m²·s/rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WaveSpectrum {
    /// Pierson–Moskowitz, DNV-RP-C205 (2010) §3.5.5.1:
    /// `S(ω) = (5/16) Hs² ωp⁴ ω⁻⁵ exp(−(5/4)(ω/ωp)⁻⁴)`, ωp = 2π/Tp.
    PiersonMoskowitz {
        /// Significant wave height Hs, m.
        hs: f64,
        /// Peak period Tp, s.
        tp: f64,
    },
    /// JONSWAP, DNV-RP-C205 (2010) §3.5.5.2 and IEC 61400-3 (2009) Annex B:
    /// `S(ω) = (1 − 0.287 ln γ) S_PM(ω) γ^{exp(−½((ω−ωp)/(σ ωp))²)}`, σ = 0.07 for ω ≤ ωp and
    /// 0.09 above. `1 − 0.287 ln γ` is DNV's normalising factor (m0 = Hs²/16 to 0.35 % for
    /// 1 ≤ γ ≤ 5).
    Jonswap {
        /// Significant wave height Hs, m.
        hs: f64,
        /// Peak period Tp, s.
        tp: f64,
        /// Peak-enhancement factor γ; `None` takes [`default_gamma`].
        gamma: Option<f64>,
    },
}

impl WaveSpectrum {
    /// Peak angular frequency ωp = 2π/Tp, rad/s.
    pub fn peak_omega(&self) -> f64 {
        match *self {
            Self::PiersonMoskowitz { tp, .. } | Self::Jonswap { tp, .. } => TAU / tp,
        }
    }

    /// Spectral density at ω (rad/s), m²·s/rad; zero for ω ≤ 0.
    pub fn density(&self, omega: f64) -> f64 {
        if omega <= 0.0 {
            return 0.0;
        }
        match *self {
            Self::PiersonMoskowitz { hs, tp } => pierson_moskowitz(omega, hs, TAU / tp),
            Self::Jonswap { hs, tp, gamma } => {
                let wp = TAU / tp;
                let gamma = gamma.unwrap_or_else(|| default_gamma(hs, tp));
                let sigma = if omega <= wp { 0.07 } else { 0.09 };
                let r = (-0.5 * ((omega - wp) / (sigma * wp)).powi(2)).exp();
                (1.0 - 0.287 * gamma.ln()) * pierson_moskowitz(omega, hs, wp) * gamma.powf(r)
            }
        }
    }
}

/// `(5/16) Hs² ωp⁴ ω⁻⁵ exp(−(5/4)(ωp/ω)⁴)`.
fn pierson_moskowitz(omega: f64, hs: f64, wp: f64) -> f64 {
    let r4 = (wp / omega).powi(4);
    5.0 / 16.0 * hs * hs * r4 / omega * (-1.25 * r4).exp()
}

/// The JONSWAP peak-enhancement factor when none is given, from Tp (s) and Hs (m)
/// (IEC 61400-3 (2009) Annex B; DNV-RP-C205 (2010) §3.5.5.5):
/// γ = 5 for Tp/√Hs ≤ 3.6, `exp(5.75 − 1.15 Tp/√Hs)` for 3.6 < Tp/√Hs ≤ 5, 1 above.
pub fn default_gamma(hs: f64, tp: f64) -> f64 {
    let r = tp / hs.sqrt();
    if r <= 3.6 {
        5.0
    } else if r <= 5.0 {
        (5.75 - 1.15 * r).exp()
    } else {
        1.0
    }
}

/// Equally spaced angular frequencies: n bins over `[omega_min, omega_max]`, one component
/// at each bin's midpoint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyGrid {
    /// Number of components n.
    pub components: usize,
    /// Lower cutoff, rad/s.
    pub omega_min: f64,
    /// Upper cutoff, rad/s.
    pub omega_max: f64,
}

impl FrequencyGrid {
    /// The default grid for a spectrum peaking at ωp: n components over [ωp/2, 5 ωp].
    ///
    /// For PM the energy outside is `m0 (e^{−20} + 1 − e^{−1.25/625})` ≈ 0.2 % of m0
    /// (integrating the PM formula exactly: the cumulative PM spectrum is
    /// `(Hs²/16) exp(−1.25 (ωp/ω)⁴)`), a bias of 0.1 % in Hs; JONSWAP loses less.
    pub fn around_peak(peak_omega: f64, components: usize) -> Self {
        Self {
            components,
            omega_min: 0.5 * peak_omega,
            omega_max: 5.0 * peak_omega,
        }
    }

    /// Bin width Δω, rad/s; the sea's wave groups repeat after 2π/Δω.
    pub fn d_omega(&self) -> f64 {
        (self.omega_max - self.omega_min) / self.components as f64
    }

    /// Midpoint frequency of bin i, rad/s.
    pub fn omega(&self, i: usize) -> f64 {
        self.omega_min + (i as f64 + 0.5) * self.d_omega()
    }
}

/// Shape of the current's speed over depth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CurrentProfile {
    /// The same speed at every depth.
    Uniform,
    /// `U(z) = U₀ ((z + h)/h)^p`, the sub-surface (tidal) profile of IEC 61400-3 with p = 1/7.
    PowerLaw {
        /// Exponent p.
        exponent: f64,
    },
}

/// A steady current.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Current {
    /// Speed at the still-water level, m/s.
    pub speed: f64,
    /// Direction it flows toward, rad from +x about +z.
    pub direction: f64,
    /// Profile over depth.
    pub profile: CurrentProfile,
}

impl Current {
    /// No current.
    pub fn none() -> Self {
        Self {
            speed: 0.0,
            direction: 0.0,
            profile: CurrentProfile::Uniform,
        }
    }
}

/// Waves and current over a flat seabed.
///
/// Built by [`Sea::new`] (or [`Sea::still`], [`Sea::regular`], [`Sea::irregular`]), which also
/// derives the constants of [`Sea::kinematics_along`]'s wave sum that depend on the sea alone.
/// The fields are public to read; a sea with other fields is a new `Sea::new`, since one
/// changed in place would keep the constants of the old one.
#[derive(Debug, Clone)]
pub struct Sea {
    /// Water depth, m.
    pub depth: f64,
    /// Gravity, m/s².
    pub gravity: f64,
    /// The wave components (empty for still water).
    pub components: Vec<WaveComponent>,
    /// The current.
    pub current: Current,
    /// What the wave sum needs of each component and of the whole sea, derived once.
    derived: Derived,
}

/// Two seas are equal when their depth, gravity, components and current are (what is derived
/// from them follows).
impl PartialEq for Sea {
    fn eq(&self, other: &Self) -> bool {
        (self.depth, self.gravity, &self.components, &self.current)
            == (
                other.depth,
                other.gravity,
                &other.components,
                &other.current,
            )
    }
}

impl Sea {
    /// The sea of `components` and `current` over water `depth` (m) under `gravity` (m/s²).
    pub fn new(depth: f64, gravity: f64, components: Vec<WaveComponent>, current: Current) -> Self {
        let mut sea = Self {
            depth,
            gravity,
            components,
            current,
            derived: Derived::default(),
        };
        sea.derived = Derived::of(&sea);
        sea
    }

    /// Still water without current.
    pub fn still(depth: f64, gravity: f64) -> Self {
        Self::new(depth, gravity, Vec::new(), Current::none())
    }

    /// A regular Airy wave of height H (crest to trough, m) and period T (s) travelling
    /// toward `direction` (rad from +x), crest at the origin at t = 0: a = H/2, ω = 2π/T,
    /// k from [`wave_number`].
    pub fn regular(
        height: f64,
        period: f64,
        direction: f64,
        depth: f64,
        gravity: f64,
        current: Current,
    ) -> Self {
        let omega = TAU / period;
        let component = WaveComponent {
            amplitude: 0.5 * height,
            omega,
            k: wave_number(omega, depth, gravity),
            phase: 0.0,
            direction,
        };
        Self::new(depth, gravity, vec![component], current)
    }

    /// A long-crested irregular sea from `spectrum` on `grid` (module docs: midpoint
    /// frequencies, `aᵢ = √(2 S(ωᵢ) Δω)`), travelling toward `direction`. Phases are uniform
    /// on [0, 2π), one [`uniform_phase`] per component in increasing frequency from
    /// `Xoshiro256PlusPlus::seed_from_u64(seed)`: the same seed gives bit-identical phases
    /// everywhere and a bit-identical sea on the same machine (amplitudes go through libm's
    /// `exp`/`powf`, which may differ in the last bits between platforms).
    pub fn irregular(
        spectrum: &WaveSpectrum,
        grid: &FrequencyGrid,
        direction: f64,
        depth: f64,
        gravity: f64,
        current: Current,
        seed: u64,
    ) -> Self {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let d_omega = grid.d_omega();
        let components = (0..grid.components)
            .map(|i| {
                let omega = grid.omega(i);
                WaveComponent {
                    amplitude: (2.0 * spectrum.density(omega) * d_omega).sqrt(),
                    omega,
                    k: wave_number(omega, depth, gravity),
                    phase: uniform_phase(&mut rng),
                    direction,
                }
            })
            .collect();
        Self::new(depth, gravity, components, current)
    }

    /// Zeroth spectral moment of the discretised sea, m0 = Σ aᵢ²/2 (m²): the variance of
    /// the elevation, so the significant wave height is `4 √m0`.
    pub fn m0(&self) -> f64 {
        self.components
            .iter()
            .map(|c| 0.5 * c.amplitude * c.amplitude)
            .sum()
    }

    /// Free-surface elevation at (x, y), time t, m.
    pub fn elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        self.components
            .iter()
            .map(|c| {
                let (dsin, dcos) = c.direction.sin_cos();
                c.amplitude * phase(c, dcos * x + dsin * y, t).cos()
            })
            .sum()
    }

    /// Current velocity at depth z (zero above the still-water level and below the seabed).
    pub fn current_velocity(&self, z: f64) -> Vec3 {
        let c = &self.current;
        if z > 0.0 || z < -self.depth || c.speed == 0.0 {
            return Vec3::zeros();
        }
        let speed = match c.profile {
            CurrentProfile::Uniform => c.speed,
            CurrentProfile::PowerLaw { exponent } => {
                c.speed * ((z + self.depth) / self.depth).powf(exponent)
            }
        };
        Vec3::new(speed * c.direction.cos(), speed * c.direction.sin(), 0.0)
    }

    /// Fluid kinematics at inertial point `p`, time t; zero above the still-water level.
    ///
    /// Allocation-free; per component one `sin_cos` of the phase, one of the heading and
    /// three exponentials.
    pub fn kinematics(&self, p: &Vec3, t: f64) -> Kinematics {
        let mut out = Kinematics {
            velocity: self.current_velocity(p.z),
            ..Default::default()
        };
        if p.z > 0.0 {
            return out;
        }
        let zh = (p.z + self.depth).max(0.0);
        for c in &self.components {
            let (dsin, dcos) = c.direction.sin_cos();
            let (s, co) = phase(c, dcos * p.x + dsin * p.y, t).sin_cos();
            let d = DepthFactors::new(c.k, zh, self.depth);
            let wa = c.omega * c.amplitude;
            let u_h = wa * d.cosh_over_sinh * co;
            let u_z = wa * d.sinh_over_sinh * s;
            let a_h = c.omega * wa * d.cosh_over_sinh * s;
            let a_z = -c.omega * wa * d.sinh_over_sinh * co;
            out.velocity += Vec3::new(u_h * dcos, u_h * dsin, u_z);
            out.acceleration += Vec3::new(a_h * dcos, a_h * dsin, a_z);
            out.pressure += self.gravity * c.amplitude * d.cosh_over_cosh * co;
        }
        out
    }
}

/// Most runs one [`Sea::kinematics_along`] call anchors at once (a longer list of points is
/// taken in consecutive pieces of at most this many runs, each with its own anchors).
const MAX_RUNS: usize = 16;

/// A run of points of [`Sea::kinematics_along`]: `len` wet points at indices
/// `first, first + stride, …` whose parameters s advance by `ds` per step, to
/// `RUN_TOLERANCE`; traversed from its highest point down (see `kinematics_along`).
#[derive(Debug, Clone, Copy, Default)]
struct Run {
    first: usize,
    stride: isize,
    len: usize,
    ds: f64,
}

/// How far (in units of ε (|s₀| + |s_j|)) a point may lie from its run's arithmetic
/// progression `s₀ + m Δs`: a few roundings of strip centres built as `a + j L`. The
/// recurrence evaluates the progression, so this bounds the position error it adds
/// (≈ 1e-13 m on a 120 m spar; the phase error is k times it).
const RUN_TOLERANCE: f64 = 4.0 * f64::EPSILON;

impl Sea {
    /// Kinematics at the points `origin + s_j axis`, time t, into `out[j]`: the sums of
    /// [`Sea::kinematics`] at each point, reorganised for the strips of a spar (DESIGN.md §7),
    /// less the terms too deep to matter: to rounding (≈ 1e-13 of the summed magnitudes)
    /// plus at most [`SKIP_TOLERANCE`] times the surface scales `Σ ωᵢaᵢ` (velocity),
    /// `Σ ωᵢ²aᵢ` (acceleration) and `Σ g aᵢ` (pressure). Allocation-free.
    ///
    /// Consecutive wet points (−h ≤ z ≤ 0) equally spaced in s form runs. Along a run the
    /// phase `θ = θ₀ + m k (axis·d̂) Δs` and the depth exponentials `e^{kz}`, `e^{−k(z+2h)}` of
    /// the depth factors are geometric in m, so per component and run one `sin_cos` and one
    /// `exp` at the run's first point (the formulas of `kinematics`, with
    /// `e^{−k(z+2h)} = e^{−2kh}/e^{kz}`, in this module's lane-wise `sin_cos` and `exp`, each
    /// within about an ulp of libm's) and one `sin_cos` and one `exp` for the step replace
    /// the two `sin_cos` and three `exp` per point: each exponential times `e^{iθ}` is a
    /// phasor advanced per step by one complex product with `e^{±k δz} e^{iδ}`. Each step
    /// rounds once, so m steps drift by ≈ m ε. A run starts at its highest point and goes
    /// down, where `e^{kz}` only shrinks and can underflow only where it is truly
    /// negligible; `e^{−k(z+2h)}` grows from there and is lost only if `e^{−2kh}` underflows,
    /// i.e. where it is below `e^{−kh}` < 1e-154 at every point. The heading's `sin_cos` is
    /// shared by consecutive components of one heading, and components advance in groups of
    /// eight (`GROUP`) so that their recurrences overlap; a group adds its terms to running
    /// sums per point and lane (component i of every group into lane i), and the lanes are
    /// summed once per point after the last group, so a group's step at a point is a few
    /// vector operations with no sum across lanes.
    ///
    /// Two shortcuts follow from the depth decay (most of a spar's draft sees only the long
    /// waves):
    /// - *Skipped terms.* Component i's velocity term is at most `2 vᵢ e^{kᵢz}` in magnitude,
    ///   with `vᵢ = ωᵢaᵢ/(1 − e^{−2kᵢh})` (since `e^{−k(z+2h)} ≤ e^{kz}` for z ≥ −h), its
    ///   acceleration `2 ωᵢ vᵢ e^{kᵢz}` and its pressure `2 g aᵢ e^{kᵢz}/(1 + e^{−2kᵢh})`.
    ///   Dividing each by its surface scale and taking the largest gives a weight rᵢ with
    ///   every term ≤ rᵢ e^{kᵢz} × its scale. A group stops on a run (from its highest point
    ///   down) once `Σ rᵢ e^{kᵢz}` over its components is at most ε/G, G the number of
    ///   groups: from the first point, where the exponentials are computed anyway, the sum
    ///   shrinks at least as `e^{−k_min δz}` per step, which gives the last point it must
    ///   visit with one `ln`. At every point the skipped part of each sum is then at most
    ///   `Σ_skipped rᵢ e^{kᵢz}` × scale ≤ G (ε/G) × scale = ε × scale. A group negligible at
    ///   a run's first point costs no `sin_cos` there.
    /// - *Deep water.* Where `k(z+h) ≥ 30 ln 2` at every visited point of every component of
    ///   the group, `e^{−k(z+2h)} ≤ 2⁻⁶⁰ e^{kz}` is below the rounding of the sum it joins and
    ///   its phasor is not carried.
    ///
    /// For a spar's strips (equal lengths within each piece, as `Spar::strips` makes them)
    /// a run spans every equally long strip; the keel and a cut waterline strip are runs of
    /// their own. Points above the SWL get zero (waves and current stop there, as in
    /// `kinematics`); points below the seabed are evaluated one by one with `kinematics`.
    /// Unequal spacing only costs more runs, found once per call into a fixed `[_; 16]` on
    /// the stack; more runs, or more than 64 points (`PIECE`, the lane sums' room), are taken
    /// in pieces.
    ///
    /// # Panics
    /// If `s` and `out` differ in length.
    pub fn kinematics_along(
        &self,
        origin: &Vec3,
        axis: &Vec3,
        s: &[f64],
        t: f64,
        out: &mut [Kinematics],
    ) {
        assert_eq!(s.len(), out.len(), "one output per point");
        let point = |j: usize| origin + s[j] * axis;
        for (j, o) in out.iter_mut().enumerate() {
            let p = point(j);
            *o = if p.z < -self.depth {
                self.kinematics(&p, t)
            } else {
                Kinematics {
                    velocity: self.current_velocity(p.z),
                    ..Default::default()
                }
            };
        }
        if self.components.is_empty() {
            return;
        }
        let line = Line { origin, axis, s };
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2, just checked.
            return unsafe { self.add_waves_avx2(&line, t, out) };
        }
        self.add_waves(&line, t, out);
    }

    /// [`Sea::add_waves`] compiled with AVX2 (detected at run time: the default x86-64
    /// target has only SSE2). No FMA is enabled, so both versions round identically.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn add_waves_avx2(&self, line: &Line, t: f64, out: &mut [Kinematics]) {
        self.add_waves(line, t, out);
    }

    /// The wave terms of [`Sea::kinematics_along`] at the points of `line`, added to `out`.
    #[inline(always)]
    fn add_waves(&self, line: &Line, t: f64, out: &mut [Kinematics]) {
        let &Line { origin, axis, s } = line;
        let wet = |j: usize| {
            let z = (origin + s[j] * axis).z;
            (-self.depth..=0.0).contains(&z)
        };
        let mut runs = [Run::default(); MAX_RUNS];
        let mut next = 0;
        while next < s.len() {
            let start = next;
            let end = (start + PIECE).min(s.len());
            let mut count = 0;
            while count < MAX_RUNS && next < end {
                if wet(next) {
                    let run = run_from(&s[..end], next, &wet);
                    next += run.len;
                    runs[count] = oriented(run, axis.z);
                    count += 1;
                } else {
                    next += 1;
                }
            }
            let mut lanes = [[[0.0; GROUP]; SUMS]; PIECE];
            let mut sums = Sums {
                start,
                lanes: &mut lanes[..next - start],
            };
            let mut groups = self.components.chunks_exact(GROUP);
            let mut terms = self.derived.terms.chunks_exact(GROUP);
            let lanes = &self.derived.coefficients;
            for ((group, terms), k) in (&mut groups).zip(&mut terms).zip(lanes) {
                let group: &[WaveComponent; GROUP] = group.try_into().expect("chunks_exact");
                let terms: &[Terms; GROUP] = terms.try_into().expect("chunks_exact");
                let constants = GroupConstants {
                    terms,
                    coefficients: k,
                };
                self.add_group(group, constants, line, t, &runs[..count], &mut sums);
            }
            for (c, w) in groups.remainder().iter().zip(terms.remainder()) {
                let constants = GroupConstants {
                    terms: &[*w],
                    coefficients: &Coefficients::of(&[*w]),
                };
                self.add_group(&[*c], constants, line, t, &runs[..count], &mut sums);
            }
            for (o, sum) in out[start..next].iter_mut().zip(sums.lanes.iter()) {
                let total = sum.map(tree_sum);
                o.velocity += Vec3::new(total[0], total[1], total[2]);
                o.acceleration += Vec3::new(total[3], total[4], total[5]);
                o.pressure += total[6];
            }
        }
    }

    /// Adds the components of `group`, whose constants are `constants`, along `runs` of `line`
    /// to `sums` (see [`Sea::kinematics_along`]). Their recurrences are independent, so a
    /// group of [`GROUP`] runs side by side and hides their latency; each lane's terms join
    /// that lane's running sums at each point, which are summed across lanes once all groups
    /// are in.
    #[inline(always)]
    fn add_group<const N: usize>(
        &self,
        group: &[WaveComponent; N],
        constants: GroupConstants<N>,
        line: &Line,
        t: f64,
        runs: &[Run],
        sums: &mut Sums,
    ) {
        let GroupConstants {
            terms,
            coefficients,
        } = constants;
        let Line { origin, axis, s } = *line;
        // dθ/ds = k (axis · d̂) and d(kz)/ds = k axis_z along this line.
        let rate_phase = terms.map(|w| w.k * (w.heading.1 * axis.x + w.heading.0 * axis.y));
        let rate_depth = terms.map(|w| w.k * axis.z);
        // k(z + h) rises with k where z + h ≥ 0 (and rounding keeps that order), and no k
        // passes the deep-water test elsewhere: the group's least k decides for all of it.
        let least_k = terms.iter().map(|w| w.k).fold(f64::INFINITY, f64::min);
        for run in runs {
            let p = origin + s[run.first] * axis;
            let up = exp(&terms.map(|w| w.k * (p.z + self.depth) - w.kh));
            let len = visited(terms, &up, &rate_depth, run, self.derived.scales.budget);
            if len == 0 {
                continue;
            }
            let deepest = p.z + (len - 1) as f64 * run.ds * axis.z;
            let deep = least_k * (deepest + self.depth) >= DEEP_WATER_EXPONENT;
            let theta = std::array::from_fn(|i| {
                let (dsin, dcos) = terms[i].heading;
                phase(&group[i], dcos * p.x + dsin * p.y, t)
            });
            let angle = sin_cos(&theta);
            let (mut step_angle, mut step_up) = (([0.0; N], [1.0; N]), [1.0; N]);
            if len > 1 {
                step_angle = sin_cos(&rate_phase.map(|r| r * run.ds));
                step_up = exp(&rate_depth.map(|r| r * run.ds));
            }
            let mut lanes = Walk::new(terms, &up, &angle, &step_angle, &step_up);
            let run = Run { len, ..*run };
            if deep {
                lanes.walk::<true>(coefficients, &run, sums);
            } else {
                lanes.walk::<false>(coefficients, &run, sums);
            }
        }
    }
}

/// The relative bound ε on what [`Sea::kinematics_along`] skips: at every point the skipped
/// part of the velocity is at most `ε Σ ωᵢaᵢ`, of the acceleration `ε Σ ωᵢ²aᵢ` and of the
/// dynamic pressure `ε Σ g aᵢ` (sums over all components). 1e-10 of the surface scales is
/// far below the discretisation of any sea and below every tolerance of the loads built on
/// it, and costs only ≈ 23/k of extra depth per component over ε = 1e-6 (ln 1e4 ≈ 9.2).
pub const SKIP_TOLERANCE: f64 = 1e-10;

/// `30 ln 2`: where `k(z+h)` is at least this, `e^{−k(z+2h)}/e^{kz} = e^{−2k(z+h)} ≤ 2⁻⁶⁰`.
const DEEP_WATER_EXPONENT: f64 = 30.0 * std::f64::consts::LN_2;

/// The surface scales of [`SKIP_TOLERANCE`] and each group's share of it.
#[derive(Debug, Clone, Copy, Default)]
struct Scales {
    velocity: f64,
    acceleration: f64,
    pressure: f64,
    /// ε/G, G the number of groups ([`groups`]).
    budget: f64,
}

impl Scales {
    fn of(sea: &Sea) -> Self {
        let [velocity, acceleration, pressure] = sea.surface_scales();
        Self {
            velocity,
            acceleration,
            pressure,
            budget: SKIP_TOLERANCE / groups(sea.components.len()) as f64,
        }
    }
}

impl Sea {
    /// The surface scales `Σ ωa`, `Σ ω²a`, `Σ g a` (velocity, acceleration, pressure): the
    /// largest the sea's kinematics can be anywhere, which a skipped deep term is measured
    /// against (module docs, "Skipped deep terms"; the GPU's skip depths use the same).
    pub fn surface_scales(&self) -> [f64; 3] {
        self.components.iter().fold([0.0; 3], |[v, a, p], c| {
            let wa = c.omega * c.amplitude.abs();
            [
                v + wa,
                a + c.omega * wa,
                p + self.gravity * c.amplitude.abs(),
            ]
        })
    }

    /// Component `c`'s weight rᵢ = 2 max(vᵢ/Σωa, ωᵢvᵢ/Σω²a, pᵢ/Σga) against the sea's
    /// `scales` ([`Sea::surface_scales`]): every term of the component is at most `rᵢ e^{kz}`
    /// times its surface scale; vᵢ, pᵢ are its velocity and pressure amplitudes with the
    /// depth factors' denominators, `e2` = e^{−2kh}.
    pub fn skip_weight(&self, c: &WaveComponent, e2: f64, [vs, as_, ps]: [f64; 3]) -> f64 {
        let v = (c.omega * c.amplitude / (1.0 - e2)).abs();
        let p = (self.gravity * c.amplitude / (1.0 + e2)).abs();
        2.0 * (v / vs).max(c.omega * v / as_).max(p / ps)
    }
}

/// How many points of `run`, from its first (highest), the group of `terms` must visit:
/// past them `Σ rᵢ e^{kᵢz}` is at most the group's budget (see [`Sea::kinematics_along`]).
/// `up` holds the `e^{kᵢz}` at the first point, `rate_depth` the d(kᵢz)/ds. A NaN weight or
/// sum keeps every point.
fn visited<const N: usize>(
    terms: &[Terms; N],
    up: &[f64; N],
    rate_depth: &[f64; N],
    run: &Run,
    budget: f64,
) -> usize {
    let bound: f64 = terms.iter().zip(up).map(|(w, u)| w.weight * u).sum();
    if bound <= budget {
        return 0;
    }
    // One point (the keel, a cut waterline strip: most runs) is visited whatever the decay:
    // below, `steps as usize + 1` is 1 for every steps < 1, NaN and −∞ included.
    if run.len == 1 {
        return 1;
    }
    // Per step z falls by −axis_z Δs ≥ 0 (runs go down), so each e^{kz} shrinks by at
    // least e^{−k_min (−axis_z Δs)}.
    let decay = rate_depth
        .iter()
        .map(|r| -r * run.ds)
        .fold(f64::INFINITY, f64::min);
    let steps = (bound / budget).ln() / decay;
    if steps.is_finite() && steps < run.len as f64 {
        steps as usize + 1
    } else {
        run.len
    }
}

/// `Σᵢ pᵢ`, summed as a balanced tree (the upper half onto the lower, until one is left), a
/// fixed order that vector units can follow.
#[inline(always)]
fn tree_sum<const N: usize>(mut p: [f64; N]) -> f64 {
    let mut width = N;
    while width > 1 {
        let upper = width.div_ceil(2);
        for i in 0..width / 2 {
            p[i] += p[upper + i];
        }
        width = upper;
    }
    p[0]
}

/// Sums [`Sea::kinematics_along`] accumulates per point: velocity x, y, z, acceleration x,
/// y, z, dynamic pressure.
const SUMS: usize = 7;

/// Most points whose sums one piece of [`Sea::kinematics_along`] holds (longer lists are
/// taken in consecutive pieces): 28 KiB on the stack, zeroed per piece, so sized for the
/// spar's ≈ 62 points.
const PIECE: usize = 64;

/// The [`SUMS`] of one point, lane by lane: lane i holds the terms of the components at
/// position i of their groups, so that a group adds its terms with lane-wise vector
/// operations and the lanes are summed once per point, not once per group.
type LaneSums = [[f64; GROUP]; SUMS];

/// `lanes[i] += c[i] x[i]` for the group's lanes i < N.
#[inline(always)]
fn add_products<const N: usize>(lanes: &mut [f64; GROUP], c: &[f64; N], x: &[f64; N]) {
    for i in 0..N {
        lanes[i] += c[i] * x[i];
    }
}

/// The lane sums of the points `start, start + 1, …` of one piece.
struct Sums<'a> {
    start: usize,
    lanes: &'a mut [LaneSums],
}

/// Components [`Sea::kinematics_along`] advances side by side.
const GROUP: usize = 8;

/// How many groups [`Sea::kinematics_along`] takes n components in: full groups of
/// [`GROUP`], then the rest one by one.
fn groups(n: usize) -> usize {
    n / GROUP + n % GROUP
}

/// The last heading's `(β, sin β, cos β)`: long-crested seas take one `sin_cos` per sea.
struct Headings(f64, f64, f64);

impl Default for Headings {
    fn default() -> Self {
        Self(f64::NAN, 0.0, 0.0)
    }
}

impl Headings {
    fn of(&mut self, direction: f64) -> (f64, f64) {
        if direction != self.0 {
            let (dsin, dcos) = direction.sin_cos();
            *self = Self(direction, dsin, dcos);
        }
        (self.1, self.2)
    }
}

/// What [`Sea::kinematics_along`] needs of the sea alone, derived once by [`Sea::new`]: each
/// component's [`Terms`], each full group's amplitudes lane by lane (gathered from the terms
/// once, not per group and call) and the [`Scales`] of the skipped-term bound.
#[derive(Debug, Clone, Default)]
struct Derived {
    terms: Vec<Terms>,
    coefficients: Vec<Coefficients<GROUP>>,
    scales: Scales,
}

impl Derived {
    fn of(sea: &Sea) -> Self {
        let scales = Scales::of(sea);
        let mut headings = Headings::default();
        let terms: Vec<Terms> = sea
            .components
            .iter()
            .map(|c| Terms::new(sea, c, headings.of(c.direction), &scales))
            .collect();
        let coefficients = terms
            .chunks_exact(GROUP)
            .map(|g| Coefficients::of(g.try_into().expect("chunks_exact")))
            .collect();
        Self {
            terms,
            coefficients,
            scales,
        }
    }
}

/// A component's depth-independent constants, as the wave sum derives them once per sea
/// (`Terms`): `e^{−2kh}` and the amplitudes `ω a / (1 − e^{−2kh})` of the velocity and
/// `g a / (1 + e^{−2kh})` of the dynamic pressure (the depth factors' denominators folded in).
/// The GPU's component records take them from here (src/gpu/morison.rs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComponentConstants {
    /// `e^{−2kh}`.
    pub e2: f64,
    /// `ω a / (1 − e^{−2kh})`, m/s.
    pub velocity_amplitude: f64,
    /// `g a / (1 + e^{−2kh})`, m²/s² (pressure over density).
    pub pressure_amplitude: f64,
}

impl Sea {
    /// [`ComponentConstants`] of each component, in the order of `components`.
    pub fn component_constants(&self) -> impl ExactSizeIterator<Item = ComponentConstants> + '_ {
        self.derived.terms.iter().map(|t| ComponentConstants {
            e2: t.e2,
            velocity_amplitude: t.vel[2],
            pressure_amplitude: t.pressure,
        })
    }
}

/// One component's constants: the sine and cosine of its heading, the amplitudes of
/// [`Sea::kinematics`] with the depth factors' denominators `1 ∓ e^{−2kh}` folded in, and the
/// weight rᵢ of the skipped-term bound.
#[derive(Debug, Clone, Copy)]
struct Terms {
    heading: (f64, f64),
    k: f64,
    kh: f64,
    e2: f64,
    vel: [f64; 3],
    acc: [f64; 3],
    pressure: f64,
    /// rᵢ: every term of the component is at most `rᵢ e^{kz}` times its surface scale.
    weight: f64,
}

impl Terms {
    fn new(sea: &Sea, c: &WaveComponent, heading: (f64, f64), sc: &Scales) -> Self {
        let (dsin, dcos) = heading;
        let kh = c.k * sea.depth;
        let e2 = (-2.0 * kh).exp();
        let vel = c.omega * c.amplitude / (1.0 - e2);
        let pressure = sea.gravity * c.amplitude / (1.0 + e2);
        let weight = sea.skip_weight(c, e2, [sc.velocity, sc.acceleration, sc.pressure]);
        Self {
            heading,
            k: c.k,
            kh,
            e2,
            vel: [vel * dcos, vel * dsin, vel],
            acc: [c.omega * vel * dcos, c.omega * vel * dsin, -c.omega * vel],
            pressure,
            weight,
        }
    }
}

/// A group's [`Terms`] and their amplitudes lane by lane.
#[derive(Clone, Copy)]
struct GroupConstants<'a, const N: usize> {
    terms: &'a [Terms; N],
    coefficients: &'a Coefficients<N>,
}

/// The amplitudes of a group's [`Terms`], lane by lane, in the order of [`SUMS`].
#[derive(Debug, Clone)]
struct Coefficients<const N: usize>([[f64; N]; SUMS]);

impl<const N: usize> Coefficients<N> {
    fn of(terms: &[Terms; N]) -> Self {
        Self(std::array::from_fn(|d| {
            std::array::from_fn(|i| {
                let w = &terms[i];
                match d {
                    0..3 => w.vel[d],
                    3..6 => w.acc[d - 3],
                    _ => w.pressure,
                }
            })
        }))
    }
}

/// A group's complex numbers z, each advanced by `z ← z · step`, field by field, so that each
/// update is one vector operation over the group.
struct Lanes<const N: usize> {
    re: [f64; N],
    im: [f64; N],
    step_re: [f64; N],
    step_im: [f64; N],
}

impl<const N: usize> Lanes<N> {
    /// Moves every lane to the next point of the run.
    #[inline(always)]
    fn step(&mut self) {
        for i in 0..N {
            let (re, im) = (self.re[i], self.im[i]);
            self.re[i] = re * self.step_re[i] - im * self.step_im[i];
            self.im[i] = im * self.step_re[i] + re * self.step_im[i];
        }
    }
}

/// A group's `up` and `down` phasors along a run.
struct Walk<const N: usize> {
    up: Lanes<N>,
    down: Lanes<N>,
}

/// A `(sin, cos)` pair of lanes.
type SinCos<const N: usize> = ([f64; N], [f64; N]);

impl<const N: usize> Walk<N> {
    /// The phasors `e^{kz} e^{iθ}` and `e^{−k(z+2h)} e^{iθ}` at the run's first point, where
    /// `e^{kz}` is `up` and `(sin θ, cos θ)` is `angle`, with their factors per step from
    /// `step_up` = `e^{k δz}` and `step_angle` = `(sin δ, cos δ)`. Built lane-wise in place
    /// (the former per-component records, transposed, cost a copy and a call per group and run).
    #[inline(always)]
    fn new(
        terms: &[Terms; N],
        up: &[f64; N],
        (sin, cos): &SinCos<N>,
        (step_sin, step_cos): &SinCos<N>,
        step_up: &[f64; N],
    ) -> Self {
        // e^{kz} e^{−k(z+2h)} = e^{−2kh}; where e^{kz} underflows, so does e^{−2kh} ≤ e^{2kz}.
        let down = std::array::from_fn(|i| {
            if up[i] > 0.0 {
                terms[i].e2 / up[i]
            } else {
                0.0
            }
        });
        let step_down = step_up.map(|s| 1.0 / s);
        let lanes = |size: &[f64; N], step: &[f64; N]| Lanes {
            re: std::array::from_fn(|i| size[i] * cos[i]),
            im: std::array::from_fn(|i| size[i] * sin[i]),
            step_re: std::array::from_fn(|i| step[i] * step_cos[i]),
            step_im: std::array::from_fn(|i| step[i] * step_sin[i]),
        };
        Self {
            up: lanes(up, step_up),
            down: lanes(&down, &step_down),
        }
    }

    /// Adds the group's terms at the `run.len` points of `run` to their lane sums; `DEEP`
    /// leaves the `down` phasors out (see [`Sea::kinematics_along`]).
    #[inline(always)]
    fn walk<const DEEP: bool>(&mut self, k: &Coefficients<N>, run: &Run, sums: &mut Sums) {
        let mut j = run.first as isize - sums.start as isize;
        for _ in 0..run.len {
            let [chc, chs, shs, shc] = self.products::<DEEP>();
            let [vx, vy, vz, ax, ay, az, p] = &mut sums.lanes[j as usize];
            add_products(vx, &k.0[0], &chc);
            add_products(vy, &k.0[1], &chc);
            add_products(vz, &k.0[2], &shs);
            add_products(ax, &k.0[3], &chs);
            add_products(ay, &k.0[4], &chs);
            add_products(az, &k.0[5], &shc);
            add_products(p, &k.0[6], &chc);
            self.up.step();
            if !DEEP {
                self.down.step();
            }
            j += run.stride;
        }
    }

    /// `cosh·cos θ`, `cosh·sin θ`, `sinh·sin θ`, `sinh·cos θ` at the current point, with
    /// `cosh`, `sinh` the numerators `e^{kz} ± e^{−k(z+2h)}` of the depth factors.
    #[inline(always)]
    fn products<const DEEP: bool>(&self) -> [[f64; N]; 4] {
        let (u, d) = (&self.up, &self.down);
        if DEEP {
            return [u.re, u.im, u.im, u.re];
        }
        let f = |a: &[f64; N], b: &[f64; N], sign: f64| std::array::from_fn(|i| a[i] + sign * b[i]);
        [
            f(&u.re, &d.re, 1.0),
            f(&u.im, &d.im, 1.0),
            f(&u.im, &d.im, -1.0),
            f(&u.re, &d.re, -1.0),
        ]
    }
}

/// The points `origin + s_j axis` of [`Sea::kinematics_along`].
#[derive(Clone, Copy)]
struct Line<'a> {
    origin: &'a Vec3,
    axis: &'a Vec3,
    s: &'a [f64],
}

/// The longest run of wet, equally spaced points from index `first` on (forward).
fn run_from(s: &[f64], first: usize, wet: &impl Fn(usize) -> bool) -> Run {
    let mut run = Run {
        first,
        stride: 1,
        len: 1,
        ds: 0.0,
    };
    if first + 1 < s.len() && wet(first + 1) {
        run.ds = s[first + 1] - s[first];
        run.len = 2;
        let s0 = s[first];
        while first + run.len < s.len() {
            let j = first + run.len;
            let predicted = s0 + run.len as f64 * run.ds;
            let fits = (predicted - s[j]).abs() <= RUN_TOLERANCE * (s0.abs() + s[j].abs());
            if !(fits && wet(j)) {
                break;
            }
            run.len += 1;
        }
    }
    // Two points cost two anchors either way, and the second may start a longer run.
    if run.len == 2 {
        run.len = 1;
    }
    run
}

/// The run traversed from its highest point: reversed if z grows with the index there.
fn oriented(run: Run, axis_z: f64) -> Run {
    if axis_z * run.ds > 0.0 {
        Run {
            first: run.first + run.len - 1,
            stride: -1,
            len: run.len,
            ds: -run.ds,
        }
    } else {
        run
    }
}

/// A uniform phase in [0, 2π) from one xoshiro256++ draw u: `2π (u >> 11) 2⁻⁵³`.
///
/// xoshiro256++ (Blackman & Vigna) seeded through SplitMix64 by `seed_from_u64` is a fixed,
/// documented algorithm, unlike `StdRng`, so phases are reproducible across platforms and
/// `rand` versions, and a GPU port can regenerate them. Shared with the wind turbulence.
pub fn uniform_phase(rng: &mut Xoshiro256PlusPlus) -> f64 {
    TAU * (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// `(sin xᵢ, cos xᵢ)` of every lane, in a form vector units can run side by side (libm's
/// `sin_cos` is one call per value). Cody–Waite reduction `r = x − n π/2`, n the nearest
/// integer to 2x/π, with π/2 split in three parts of 33 bits each (fdlibm's `pio2_1..3`; the
/// rest, 8.5e-32, is dropped) so that `n · part` is exact for |n| < 2²⁰ (|x| < 1.6e6; larger
/// lanes go to libm), then the minimax
/// polynomials of fdlibm's `__kernel_sin`/`__kernel_cos` (Sun Microsystems 1993; error below
/// 2⁻⁵⁸ on [−π/4, π/4]) and the quadrant's swap and signs. Within about an ulp of libm: the
/// recurrence and `kinematics` agree to 1e-13 as before.
#[inline(always)]
fn sin_cos<const N: usize>(x: &[f64; N]) -> ([f64; N], [f64; N]) {
    const PIO2: [f64; 3] = [
        1.570_796_326_734_125_6,
        6.077_100_506_303_966e-11,
        2.022_266_248_711_166_5e-21,
    ];
    // Adding and subtracting 1.5·2⁵² rounds to the nearest integer (|v| < 2⁵¹).
    const ROUND: f64 = 6_755_399_441_055_744.0;
    const S: [f64; 6] = [
        -1.666_666_666_666_663_2e-1,
        8.333_333_333_322_49e-3,
        -1.984_126_982_985_795e-4,
        2.755_731_370_707_006_8e-6,
        -2.505_076_025_340_686_3e-8,
        1.589_690_995_211_55e-10,
    ];
    const C: [f64; 6] = [
        4.166_666_666_666_66e-2,
        -1.388_888_888_887_411e-3,
        2.480_158_728_947_673e-5,
        -2.755_731_435_139_066_3e-7,
        2.087_572_321_298_175e-9,
        -1.135_964_755_778_819_5e-11,
    ];
    let horner = |c: &[f64; 6], z: f64| c.iter().rev().fold(0.0, |acc, ci| acc * z + ci);
    let mut sin = [0.0; N];
    let mut cos = [0.0; N];
    for i in 0..N {
        let n = (x[i] * std::f64::consts::FRAC_2_PI + ROUND) - ROUND;
        let r = ((x[i] - n * PIO2[0]) - n * PIO2[1]) - n * PIO2[2];
        let z = r * r;
        let s = r + r * z * horner(&S, z);
        let c = 1.0 - 0.5 * z + z * z * horner(&C, z);
        let q = n as i64;
        let (sq, cq) = if q & 1 == 0 { (s, c) } else { (c, s) };
        sin[i] = if q & 2 == 0 { sq } else { -sq };
        cos[i] = if (q + 1) & 2 == 0 { cq } else { -cq };
    }
    let outside = |v: &f64| v.is_nan() || v.abs() >= 1.6e6;
    if x.iter().any(outside) {
        libm_lanes(x, outside, |v, i| (sin[i], cos[i]) = v.sin_cos());
    }
    (sin, cos)
}

/// `set(xᵢ, i)` for the lanes that are `outside` a lane-wise function's range. Out of line
/// and behind the caller's test, because libm's functions have no side effects: inlined,
/// the compiler may call them on every lane and keep the results it needs (it did for
/// `exp`: every lane's libm call, then a select).
#[cold]
#[inline(never)]
fn libm_lanes<const N: usize>(
    x: &[f64; N],
    outside: impl Fn(&f64) -> bool,
    mut set: impl FnMut(f64, usize),
) {
    for (i, v) in x.iter().enumerate() {
        if outside(v) {
            set(*v, i);
        }
    }
}

/// `e^{xᵢ}` of every lane, in a form vector units can run side by side (libm's `exp` is one
/// call per value): fdlibm's `__ieee754_exp` (Sun Microsystems 1993; error below an ulp)
/// without its branches. Reduction `r = x − n ln 2`, n the nearest integer to x/ln 2, with
/// ln 2 split in two parts (`ln2HI` has 32 significant bits, so `n · ln2HI` is exact for
/// |n| < 2²⁰), the rational approximation `e^r = 1 + 2r/(2 − c)` with c from fdlibm's
/// minimax polynomial in r² on [−ln 2/2, ln 2/2], and the scale 2ⁿ built from n's bits.
/// Lanes with |x| > 700 (where 2ⁿ would leave the normal range) or NaN go to libm.
#[inline(always)]
fn exp<const N: usize>(x: &[f64; N]) -> [f64; N] {
    const LN2_HI: f64 = 6.931_471_803_691_238e-1;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    const P: [f64; 5] = [
        1.666_666_666_666_660_2e-1,
        -2.777_777_777_701_559_3e-3,
        6.613_756_321_437_934e-5,
        -1.653_390_220_546_525_2e-6,
        4.138_136_797_057_238_5e-8,
    ];
    // Adding and subtracting 1.5·2⁵² rounds to the nearest integer (|v| < 2⁵¹); the low bits
    // of the sum are then n itself, two's complement, which builds 2ⁿ without a conversion.
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let mut out = [0.0; N];
    for i in 0..N {
        let shifted = x[i] * std::f64::consts::LOG2_E + ROUND;
        let n = shifted - ROUND;
        let hi = x[i] - n * LN2_HI;
        let lo = n * LN2_LO;
        let r = hi - lo;
        let t = r * r;
        let c = r - t * (P[0] + t * (P[1] + t * (P[2] + t * (P[3] + t * P[4]))));
        let y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
        let bits = shifted.to_bits().wrapping_sub(ROUND.to_bits());
        let scale = f64::from_bits(bits.wrapping_add(1023) << 52);
        out[i] = y * scale;
    }
    let outside = |v: &f64| v.is_nan() || v.abs() > 700.0;
    if x.iter().any(outside) {
        libm_lanes(x, outside, |v, i| out[i] = v.exp());
    }
    out
}

/// θ = k s − ω t + φ, with s = x cos β + y sin β the distance along the heading.
fn phase(c: &WaveComponent, along: f64, t: f64) -> f64 {
    c.k * along - c.omega * t + c.phase
}

/// The depth attenuation ratios of Airy theory at height zh = z + h ∈ [0, h] above the
/// seabed, written with `e^{kz}` and `e^{−k(z+2h)}` (both ≤ 1) so deep water (kh ≫ 1) cannot
/// overflow: `cosh(k zh)/sinh(kh) = (e^{kz} + e^{−k(z+2h)})/(1 − e^{−2kh})` etc.
struct DepthFactors {
    cosh_over_sinh: f64,
    sinh_over_sinh: f64,
    cosh_over_cosh: f64,
}

impl DepthFactors {
    fn new(k: f64, zh: f64, depth: f64) -> Self {
        let kh = k * depth;
        let up = (k * zh - kh).exp();
        let down = (-k * zh - kh).exp();
        let e2 = (-2.0 * kh).exp();
        Self {
            cosh_over_sinh: (up + down) / (1.0 - e2),
            sinh_over_sinh: (up - down) / (1.0 - e2),
            cosh_over_cosh: (up + down) / (1.0 + e2),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{exp, sin_cos};

    /// Runs `check` on the 40 000 lanes `input(j)`, eight at a time, and counts them.
    fn in_groups_of_eight(input: impl Fn(usize) -> f64, mut check: impl FnMut(&[f64; 8])) {
        let mut x = [0.0; 8];
        let mut count = 0;
        for j in 0..40_000 {
            x[j % 8] = input(j);
            if j % 8 == 7 {
                check(&x);
                count += 8;
            }
        }
        assert_eq!(count, 40_000);
    }

    /// `exp` against libm over the exponents the wave sum takes (`k(z+h) − kh` down to a few
    /// hundred, the steps `±k δz` near 0), the reduction's edges (odd multiples of ln 2 / 2),
    /// and beyond its range (libm's fallback: underflow, overflow, infinities, NaN). The
    /// bound, 2 ulps relative (libm and fdlibm are each within an ulp), would catch an error
    /// in a coefficient, the reduction or the scale, which shows as 1e-10 or more.
    #[test]
    fn exp_matches_libm() {
        let mut worst: f64 = 0.0;
        let input = |j: usize| {
            let v = -720.0 + j as f64 * 0.01813;
            let edge = (2 * (j % 97) as i64 - 97) as f64 * 0.5 * std::f64::consts::LN_2;
            match j % 5 {
                0 => v,
                1 => v * 1e-3,
                2 => edge,
                3 => -v * 1e-6,
                _ => v * 0.99,
            }
        };
        in_groups_of_eight(input, |x| {
            let e = exp(x);
            for i in 0..8 {
                let want = x[i].exp();
                assert!(e[i].is_finite() && e[i] >= 0.0, "{}", x[i]);
                worst = worst.max(((e[i] - want) / want).abs());
            }
        });
        assert!(worst <= 2.0 * f64::EPSILON, "worst {worst:e}");
        let special = [
            -800.0,
            710.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            0.0,
            -0.0,
        ];
        let e = exp(&special);
        for (x, e) in special.iter().zip(e) {
            assert!(e.to_bits() == x.exp().to_bits(), "{x}: {e}");
        }
    }

    /// `sin_cos` against libm over the phases a sea reaches (|θ| up to ~5e3 rad at 600 s,
    /// both signs, quadrant edges) and beyond its reduction range (libm's fallback). The
    /// bound, 4e-16 absolute, is two ulps of 1 (libm itself is within an ulp); an error in a
    /// coefficient, the reduction or a quadrant's sign would show as 1e-10 or more.
    #[test]
    fn sin_cos_matches_libm() {
        let mut worst: f64 = 0.0;
        let input = |j: usize| {
            let v = (j as f64 - 20_000.0) * 0.2503 + (j % 7) as f64 * std::f64::consts::FRAC_PI_4;
            if j % 1000 == 999 { v * 1e4 } else { v }
        };
        in_groups_of_eight(input, |x| {
            let (s, c) = sin_cos(x);
            for i in 0..8 {
                let (ws, wc) = x[i].sin_cos();
                worst = worst.max((s[i] - ws).abs()).max((c[i] - wc).abs());
                assert!(s[i].is_finite() && c[i].is_finite(), "{}", x[i]);
            }
        });
        assert!(worst <= 4e-16, "worst {worst:e}");
    }
}
