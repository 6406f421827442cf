//! What a realisation will allocate, estimated from the scenario before anything is allocated,
//! and the refusal of a run or an ensemble batch that cannot fit in the machine's memory.
//!
//! The parts that scale with the simulated time (transient + duration) or the size of the
//! model: the recorded series (output samples × channels × 8 B), held twice while it is
//! written (the record and the output table built from it); the turbulent wind record
//! (n = time / [`WIND_DT`] + 1 samples: the complex spectrum and the FFT's scratch, 16 B each,
//! and the speeds, 8 B) or the generated full field (points × steps × 30 B); the sea's
//! components. Everything else (blade elements, Morison
//! strips, mooring lines) is a few kilobytes.

use super::Scenario;
use super::environment::WIND_DT;
use super::error::ScenarioError;
use super::schema::WaveKind;
use super::wind::WindSource;
use crate::model::waves::WaveComponent;

/// Memory assumed available when /proc/meminfo cannot be read (not Linux, or no MemAvailable):
/// 1 GiB, less than any machine this simulator is meant for has free.
pub const FALLBACK_AVAILABLE_BYTES: u64 = 1 << 30;

/// Bytes per recorded sample: f64, kept twice (record and output table).
const RECORD_SAMPLE_BYTES: f64 = 2.0 * 8.0;
/// Bytes per wind sample: complex spectrum + FFT scratch (2 × 16 B) and the speed (8 B).
const WIND_SAMPLE_BYTES: f64 = 40.0;
/// Bytes per point and step of a generated field (`wind.kind = "field"`, [`MemoryEstimate`]).
const FIELD_SAMPLE_BYTES: f64 = 12.0 + 6.0 + 12.0;

/// The estimated allocation of one realisation, by part, in bytes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemoryEstimate {
    /// Output samples per channel.
    pub samples: f64,
    /// Output channels.
    pub channels: usize,
    /// Recorded series (with the output table's copy).
    pub record: f64,
    /// Wind record (one sample for a steady wind).
    pub wind: f64,
    /// Wave components.
    pub sea: f64,
}

impl MemoryEstimate {
    /// All parts, in bytes (f64: the estimate of an absurd scenario overflows no integer).
    pub fn total(&self) -> f64 {
        self.record + self.wind + self.sea
    }
}

impl Scenario {
    /// The bytes one realisation of this scenario will allocate ([`MemoryEstimate`]).
    pub fn memory_estimate(&self) -> MemoryEstimate {
        let sim = &self.simulation;
        let steps = (sim.total_duration() / sim.dt).round();
        let every = (sim.output_dt / sim.dt).round().max(1.0);
        let samples = (steps / every).floor() + 1.0;
        let channels = self.channels().len();
        let turbulent = self.wind.ti != 0.0 && self.wind.speed != 0.0;
        let wind = match &self.wind.source {
            // At its peak the generated f32 field, its 16-bit storage and the field read back
            // from that (12 + 6 + 12 B a point and step), more than the generation's 12 + 16.
            WindSource::Field(g) => (g.points() * g.nt) as f64 * FIELD_SAMPLE_BYTES,
            // One file's field, shared by every realisation.
            WindSource::Turbsim(_) => 0.0,
            WindSource::Hub if turbulent => {
                ((sim.total_duration() / WIND_DT).ceil() + 1.0) * WIND_SAMPLE_BYTES
            }
            WindSource::Hub => WIND_SAMPLE_BYTES,
        };
        let components = match self.waves.kind {
            WaveKind::Still => 0,
            WaveKind::Regular => 1,
            WaveKind::Jonswap | WaveKind::PiersonMoskowitz => self.waves.components,
        };
        MemoryEstimate {
            samples,
            channels,
            record: samples * channels as f64 * RECORD_SAMPLE_BYTES,
            wind,
            sea: (components * std::mem::size_of::<WaveComponent>()) as f64,
        }
    }

    /// Refuses a batch of `batch` realisations that would not fit in the available memory
    /// ([`available_memory`]), naming the fields that drive the estimate.
    pub fn check_memory(&self, batch: usize) -> Result<(), ScenarioError> {
        let (available, source) = available_memory();
        check_fits(self, batch, available, source)
    }
}

/// The check of [`Scenario::check_memory`] against a given number of available bytes.
pub fn check_fits(
    s: &Scenario,
    batch: usize,
    available: u64,
    source: &str,
) -> Result<(), ScenarioError> {
    let e = s.memory_estimate();
    let needed = e.total() * batch.max(1) as f64;
    if needed <= available as f64 {
        return Ok(());
    }
    let sim = &s.simulation;
    let field = "simulation.duration";
    Err(ScenarioError::field(
        s.sources.file_of(field),
        field,
        format!(
            "{} s{} with simulation.output_dt = {} s (simulation.dt = {} s) records {:.3e} samples × \
             {} channels{}: {} needs {:.3e} bytes ({:.1} GiB), more than the {available} bytes \
             ({:.1} GiB) available ({source}); shorten simulation.duration or lengthen \
             simulation.output_dt",
            sim.duration,
            if sim.transient > 0.0 {
                format!(" after simulation.transient = {} s", sim.transient)
            } else {
                String::new()
            },
            sim.output_dt,
            sim.dt,
            e.samples,
            e.channels,
            if e.wind > WIND_SAMPLE_BYTES {
                " plus the turbulent wind record"
            } else {
                ""
            },
            if batch > 1 {
                format!("a batch of {batch} realisations")
            } else {
                "the run".to_string()
            },
            needed,
            needed / GIB,
            available as f64 / GIB,
        ),
    ))
}

const GIB: f64 = (1u64 << 30) as f64;

/// The memory available for new allocations, in bytes, and where the number came from:
/// `MemAvailable` of /proc/meminfo, else [`FALLBACK_AVAILABLE_BYTES`].
pub fn available_memory() -> (u64, &'static str) {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|text| mem_available(&text))
        .map_or(
            (
                FALLBACK_AVAILABLE_BYTES,
                "fallback: /proc/meminfo has no MemAvailable",
            ),
            |b| (b, "MemAvailable of /proc/meminfo"),
        )
}

/// `MemAvailable:  N kB` of a /proc/meminfo text, in bytes.
pub fn mem_available(meminfo: &str) -> Option<u64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let mut words = line.split_whitespace().skip(1);
    let n: u64 = words.next()?.parse().ok()?;
    match words.next() {
        Some("kB") => n.checked_mul(1024),
        None => Some(n),
        Some(_) => None,
    }
}
