//! `fowt modes`: the six natural periods and damping ratios (free decays) beside the
//! linearised frequencies, and with the flexible DOFs the coupled model's structural modes
//! (none of the platform's when it is held).

use super::{Format, ScenarioArgs};
use crate::cpu::modes::{modes, system_modes};
use serde_json::json;

/// Free-decay amplitudes: 5 m, 5 m, 2 m, 5°, 5°, 5° (small enough to stay linear, large
/// enough to stand above the numerical noise).
const AMPLITUDES: [f64; 6] = [5.0, 5.0, 2.0, 0.0872665, 0.0872665, 0.0872665];

/// Runs `fowt modes`.
pub fn run(a: &ScenarioArgs) -> Result<(), Box<dyn std::error::Error>> {
    let s = a.load()?;
    // A held platform (the land-based turbine) has no rigid-body modes to decay.
    let modes = if s.platform_held {
        Vec::new()
    } else {
        modes(&s, &AMPLITUDES)?
    };
    // With a flexible tower, blades or drivetrain, the coupled model's undamped modes too.
    let system = if s.tower.is_some() || s.blades.is_some() || s.torsion.is_some() {
        system_modes(&s)?
    } else {
        Vec::new()
    };
    match a.format {
        Format::Json => {
            let rows: Vec<_> = modes
                .iter()
                .map(|m| {
                    json!({"dof": m.dof, "linear_frequency_hz": m.linear_frequency_hz,
                           "period_s": m.decay.map(|d| d.period_s),
                           "frequency_hz": m.decay.map(|d| d.frequency_hz),
                           "damping_ratio": m.decay.map(|d| d.damping_ratio)})
                })
                .collect();
            let system: Vec<_> = system
                .iter()
                .map(|m| {
                    json!({"coordinate": m.coordinate, "name": m.name,
                                "frequency_hz": m.frequency_hz})
                })
                .collect();
            let out = json!({"modes": rows, "system_modes": system});
            println!("{}", serde_json::to_string_pretty(&out)?);
        }
        Format::Table => {
            if !modes.is_empty() {
                println!(
                    "{:<6} {:>14} {:>14} {:>12} {:>10}",
                    "dof", "decay f (Hz)", "period (s)", "linear f (Hz)", "damping"
                );
            }
            for m in &modes {
                let (f, t, z) = m.decay.map_or((f64::NAN, f64::NAN, f64::NAN), |d| {
                    (d.frequency_hz, d.period_s, d.damping_ratio)
                });
                println!(
                    "{:<6} {f:>14.5} {t:>14.2} {:>12.5} {z:>10.4}",
                    m.dof, m.linear_frequency_hz
                );
            }
            if !system.is_empty() {
                println!("\ncoupled model with its flexible DOFs (undamped, linearised)");
                println!("{:<26} {:<10} {:>10}", "mode", "largest", "f (Hz)");
                for m in &system {
                    println!(
                        "{:<26} {:<10} {:>10.5}",
                        m.name, m.coordinate, m.frequency_hz
                    );
                }
            }
        }
    }
    Ok(())
}
