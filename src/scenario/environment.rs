//! Each realisation's sea and wind, built from the checked load case and the realisation's
//! random streams ([`crate::seeds`]).

use super::Scenario;
use super::schema::{SpectrumName, WaveKind};
use crate::model::waves::{FrequencyGrid, Sea, WaveSpectrum};
use crate::model::wind::{TurbulenceParams, TurbulenceSpectrum, WindSeries};
use crate::seeds::{Stream, stream_seed};

impl Scenario {
    /// The sea of realisation `index`: still, regular, or irregular with phases from the
    /// realisation's wave stream.
    pub fn sea(&self, index: u64) -> Sea {
        let env = &self.environment;
        let w = &self.waves;
        let (depth, g, current) = (env.water_depth, env.gravity, self.current);
        let spectrum = match w.kind {
            WaveKind::Still => {
                return Sea::new(depth, g, Vec::new(), current);
            }
            WaveKind::Regular => {
                return Sea::regular(w.height, w.period, w.direction, depth, g, current);
            }
            WaveKind::Jonswap => WaveSpectrum::Jonswap {
                hs: w.hs,
                tp: w.tp,
                gamma: w.gamma,
            },
            WaveKind::PiersonMoskowitz => WaveSpectrum::PiersonMoskowitz { hs: w.hs, tp: w.tp },
        };
        let grid = FrequencyGrid::around_peak(spectrum.peak_omega(), w.components);
        let seed = stream_seed(self.seed, index, Stream::Waves);
        Sea::irregular(&spectrum, &grid, w.direction, depth, g, current, seed)
    }

    /// The turbulence spectrum `wind.spectrum` names.
    pub fn turbulence_spectrum(&self) -> TurbulenceSpectrum {
        match self.wind.spectrum {
            SpectrumName::Kaimal => TurbulenceSpectrum::Kaimal,
            SpectrumName::VonKarman => TurbulenceSpectrum::VonKarman,
        }
    }

    /// The hub-height wind record of realisation `index`: steady when `wind.ti` is 0, else a
    /// turbulent record covering the duration (σ = TI·U, scaled to σ exactly as TurbSim's
    /// ScaleIEC does) sampled at [`WIND_DT`].
    pub fn wind_series(&self, index: u64) -> WindSeries {
        let w = &self.wind;
        if w.ti == 0.0 || w.speed == 0.0 {
            return WindSeries::steady(w.speed);
        }
        let params = TurbulenceParams {
            spectrum: self.turbulence_spectrum(),
            mean_speed: w.speed,
            sigma: w.ti * w.speed,
            hub_height: self.rotor.apex.z,
            scale_to_sigma: true,
        };
        let n = ((self.simulation.total_duration() / WIND_DT).ceil() as usize + 1).max(3);
        WindSeries::turbulent(
            &params,
            n,
            WIND_DT,
            stream_seed(self.seed, index, Stream::Wind),
        )
    }
}

/// Sampling step of turbulent wind records, s: resolves the Kaimal spectrum to 10 Hz, far
/// above the rotor's and platform's response.
pub const WIND_DT: f64 = 0.05;
