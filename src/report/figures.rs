//! The report's SVG figures, drawn with [`crate::analysis::svg`].

use super::worst::Worst;
use super::{Extreme, FatigueResult};
use crate::analysis::svg::{Axis, Marker, Panel, Series, Style, figure};
use crate::stats::extremes::{Fit, Model};

/// Points of each fitted curve.
const CURVE_POINTS: usize = 120;
/// Bins of a histogram of maxima: about √n, at least 3 (Davies & Goldsmith 1972 rule of thumb).
const MIN_HISTOGRAM_BINS: usize = 3;
/// A return level further from the sample than this many times the Gumbel level's distance
/// is left off the plot (a GEV fit to a few values can put it decades away, which would
/// squash the data); the tables list it.
const MAX_SPAN: f64 = 3.0;
/// Panels per row.
const COLUMNS: usize = 3;

const COLOURS: [&str; 4] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"];

/// The exceedance curve `1 − F(sign · x)` of a fit from the smallest sample value to the
/// Gumbel return level, so the fit is seen both over the data and out to the level.
fn curve(fit: &Fit, sign: f64, from: f64, to: f64, colour: &'static str) -> Series {
    let points = (0..=CURVE_POINTS)
        .map(|k| {
            let x = from + (to - from) * k as f64 / CURVE_POINTS as f64;
            (x, 1.0 - fit.dist.cdf(sign * x))
        })
        .collect();
    Series {
        points,
        style: Style::Line,
        colour,
    }
}

fn exceedance_panel(e: &Extreme, draws: f64) -> Panel {
    let empirical = crate::stats::extremes::exceedance(&e.sample)
        .into_iter()
        .map(|(x, p)| if e.sign > 0.0 { (x, p) } else { (x, 1.0 - p) })
        .collect();
    let mut series = vec![Series {
        points: empirical,
        style: Style::Dots,
        colour: "#222",
    }];
    let mut markers = Vec::new();
    let lo = e.sign
        * e.sample
            .iter()
            .map(|x| e.sign * x)
            .fold(f64::INFINITY, f64::min);
    let level = |model| {
        e.levels
            .iter()
            .find(|(m, _)| *m == model)
            .map(|(_, i)| i.estimate)
    };
    let gumbel_to = level(Model::Gumbel).unwrap_or(lo);
    let far = lo + MAX_SPAN * (gumbel_to - lo);
    let shown = |x: f64| x.is_finite() && e.sign * (x - far) <= 0.0;
    for (k, (model, fit)) in [(Model::Gumbel, &e.gumbel), (Model::Gev, &e.gev)]
        .into_iter()
        .enumerate()
    {
        let Some(fit) = fit else { continue };
        let colour = COLOURS[k];
        let level = level(model).filter(|&x| shown(x));
        series.push(curve(fit, e.sign, lo, level.unwrap_or(gumbel_to), colour));
        if let Some(level) = level {
            series.push(Series {
                points: vec![(level, 1.0 / draws)],
                style: Style::Dots,
                colour,
            });
            markers.push(Marker {
                x: level,
                label: format!("{model:?} return level"),
                colour,
            });
        }
    }
    let p = if e.sign > 0.0 {
        "P(max > x)"
    } else {
        "P(min < x)"
    };
    Panel {
        title: format!("{} exceedance", e.name),
        x: Axis::linear(format!("{} ({})", e.name, e.unit)),
        y: Axis::log(p),
        series,
        markers,
        empty_note: "no finite values".into(),
    }
}

/// Exceedance probability (log y) of every extreme: empirical points, the Gumbel and GEV
/// curves and their return levels (dashed markers, and a point at probability 1/N).
pub fn exceedance(ex: &[Extreme], draws: f64) -> String {
    let panels: Vec<Panel> = ex.iter().map(|e| exceedance_panel(e, draws)).collect();
    figure(&panels, COLUMNS)
}

/// A histogram as a closed step polyline of counts.
fn steps(edges: &[f64], counts: &[usize]) -> Vec<(f64, f64)> {
    let mut p = vec![(edges[0], 0.0)];
    for (k, c) in counts.iter().enumerate() {
        p.push((edges[k], *c as f64));
        p.push((edges[k + 1], *c as f64));
    }
    p.push((edges[counts.len()], 0.0));
    p
}

fn histogram_panel(e: &Extreme) -> Panel {
    let bins = ((e.sample.len() as f64).sqrt().ceil() as usize).max(MIN_HISTOGRAM_BINS);
    let (lo, hi) = e
        .sample
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let series = if e.sample.is_empty() {
        Vec::new()
    } else {
        let width = if hi > lo {
            (hi - lo) / bins as f64
        } else {
            1.0
        };
        let edges: Vec<f64> = (0..=bins).map(|k| lo + width * k as f64).collect();
        let mut counts = vec![0usize; bins];
        for &x in &e.sample {
            counts[(((x - lo) / width) as usize).min(bins - 1)] += 1;
        }
        vec![Series {
            points: steps(&edges, &counts),
            style: Style::Line,
            colour: COLOURS[0],
        }]
    };
    Panel {
        title: format!("{} histogram", e.name),
        x: Axis::linear(format!("{} ({})", e.name, e.unit)),
        y: Axis::linear("realisations"),
        series,
        markers: Vec::new(),
        empty_note: "no finite values".into(),
    }
}

/// Histograms of every extreme's per-realisation values.
pub fn histograms(ex: &[Extreme]) -> String {
    let panels: Vec<Panel> = ex.iter().map(histogram_panel).collect();
    figure(&panels, COLUMNS)
}

/// DEL per bin (bars as steps over bin k ± 0.4), one panel per fatigue channel, one colour per
/// Wöhler exponent.
pub fn del_per_bin(results: &[FatigueResult]) -> String {
    let mut panels: Vec<Panel> = Vec::new();
    for r in results {
        if panels
            .last()
            .is_none_or(|p| !p.title.starts_with(&format!("{} ", r.channel)))
        {
            panels.push(Panel {
                title: format!("{} DEL per bin", r.channel),
                x: Axis::linear("bin (−1: whole study)"),
                y: Axis::linear(format!("DEL ({})", r.unit)),
                series: Vec::new(),
                markers: Vec::new(),
                empty_note: "no realisations".into(),
            });
        }
        let Some(panel) = panels.last_mut() else {
            continue;
        };
        let colour = COLOURS[panel.series.len() % COLOURS.len()];
        let mut points = Vec::new();
        for &(b, _, _, del) in &r.bins {
            let x = b as f64;
            points.extend([
                (x - 0.4, 0.0),
                (x - 0.4, del),
                (x + 0.4, del),
                (x + 0.4, 0.0),
            ]);
        }
        panel.series.push(Series {
            points,
            style: Style::Line,
            colour,
        });
    }
    figure(&panels, COLUMNS)
}

/// The kept time series of an extreme's worst realisation, its peak marked (dashed line and a
/// point); None when the series was not kept.
pub fn worst_series(w: &Worst) -> Option<String> {
    let k = w.series.as_ref()?;
    let kind = if w.sign > 0.0 { "max" } else { "min" };
    let panel = Panel {
        title: format!("{}: realisation {} (seed {})", w.extreme, w.index, w.seed),
        x: Axis::linear("Time (s)"),
        y: Axis::linear(format!("{} ({})", w.channel, w.unit)),
        series: vec![
            Series {
                points: k
                    .time
                    .iter()
                    .copied()
                    .zip(k.values.iter().copied())
                    .collect(),
                style: Style::Line,
                colour: COLOURS[0],
            },
            Series {
                points: vec![(k.peak_time, w.value)],
                style: Style::Dots,
                colour: COLOURS[1],
            },
        ],
        markers: vec![Marker {
            x: k.peak_time,
            label: format!("{kind} {:.4e} {} at {:.3} s", w.value, w.unit, k.peak_time),
            colour: COLOURS[1],
        }],
        empty_note: "no finite values".into(),
    };
    Some(figure(&[panel], 1))
}
