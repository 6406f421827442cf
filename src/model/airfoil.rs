//! Airfoil polars: lift, drag and pitching-moment coefficients against angle of attack.
//!
//! Tables cover −180°..180° (AeroDyn's convention, Jonkman et al. 2009 §3) and are
//! interpolated linearly, as AeroDyn v14 does for a single-Reynolds-number table.

use std::f64::consts::PI;

/// One airfoil's static polar. Angles in rad, strictly increasing from −π to π.
#[derive(Debug, Clone, PartialEq)]
pub struct Polar {
    /// Name (the file stem it was read from).
    pub name: String,
    /// Angle of attack, rad.
    pub alpha: Vec<f64>,
    /// Lift coefficient.
    pub cl: Vec<f64>,
    /// Drag coefficient.
    pub cd: Vec<f64>,
    /// Pitching-moment coefficient about the quarter chord.
    pub cm: Vec<f64>,
}

/// Coefficients at one angle of attack.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// Pitching-moment coefficient.
    pub cm: f64,
}

/// Wraps an angle into [−π, π).
pub fn wrap_angle(alpha: f64) -> f64 {
    let shifted = alpha + PI;
    // In range, `rem_euclid` returns its argument unchanged: the same bits without its
    // `fmod` (the usual case: one per BEM residual evaluation).
    if (0.0..2.0 * PI).contains(&shifted) {
        shifted - PI
    } else {
        shifted.rem_euclid(2.0 * PI) - PI
    }
}

impl Polar {
    /// Linear interpolation at `alpha` (rad, any value: wrapped into [−π, π)).
    pub fn coefficients(&self, alpha: f64) -> Coefficients {
        let a = wrap_angle(alpha);
        self.interpolate(self.alpha.partition_point(|&x| x <= a), a)
    }

    /// Linear interpolation at the wrapped angle `a` on the segment ending at row `upper`,
    /// the first row with alpha > a (kept inside [1, n − 1] so that (i − 1, i) is a segment).
    fn interpolate(&self, upper: usize, a: f64) -> Coefficients {
        let i = upper.clamp(1, self.alpha.len() - 1);
        let (a0, a1) = (self.alpha[i - 1], self.alpha[i]);
        let w = ((a - a0) / (a1 - a0)).clamp(0.0, 1.0);
        let lerp = |v: &[f64]| v[i - 1] + w * (v[i] - v[i - 1]);
        Coefficients {
            cl: lerp(&self.cl),
            cd: lerp(&self.cd),
            cm: lerp(&self.cm),
        }
    }
}

/// A uniform-grid index into one polar's rows, so that a look-up finds its table segment in
/// a fixed, small number of steps instead of a binary search over up to ~140 rows.
///
/// The angle range [−π, π) is cut into equal bins; each bin stores the number of rows below
/// its start (less [`PolarIndex::MARGIN`], which absorbs the rounding of the bin arithmetic).
/// A look-up counts forward from there over at most `steps` rows, the most any (widened) bin
/// holds. It finds exactly the segment of [`Polar::coefficients`], so the interpolated
/// values are bit-for-bit the same: nothing is resampled. Bins are halved until no bin holds
/// more than [`PolarIndex::TARGET_ROWS`] rows (the NREL 5 MW DU35 table has rows 0.04° apart:
/// 8192 bins of 0.044°, 16 KiB).
#[derive(Debug, Clone, PartialEq)]
pub struct PolarIndex {
    /// Bins per radian.
    bins_per_rad: f64,
    /// Rows with alpha < bin start − MARGIN, per bin.
    below: Vec<u16>,
    /// Forward steps that always reach the segment: the most rows one widened bin holds.
    steps: usize,
}

impl PolarIndex {
    /// Widening of each bin at both ends, rad; far above the rounding of `(a + π) · bins/rad`
    /// (~1e-15 rad) and far below any row spacing.
    const MARGIN: f64 = 1e-9;
    /// Most rows per bin the bin count is refined to.
    const TARGET_ROWS: usize = 2;
    /// Upper limit on the bins per polar (u16 row counts, 128 KiB).
    const MAX_BINS: usize = 1 << 16;

    /// The index of `polar` (rows strictly increasing, at most 65 535 rows).
    pub fn new(polar: &Polar) -> Self {
        let mut bins = 256;
        loop {
            let index = Self::with_bins(polar, bins);
            if index.steps <= Self::TARGET_ROWS || bins >= Self::MAX_BINS {
                return index;
            }
            bins *= 2;
        }
    }

    fn with_bins(polar: &Polar, bins: usize) -> Self {
        let width = 2.0 * PI / bins as f64;
        let count_below = |x: f64| polar.alpha.partition_point(|&a| a < x);
        let start = |b: usize| -PI + b as f64 * width - Self::MARGIN;
        let below: Vec<u16> = (0..bins)
            .map(|b| u16::try_from(count_below(start(b))).expect("polar has < 65536 rows"))
            .collect();
        let steps = (0..bins)
            .map(|b| count_below(start(b + 1) + 2.0 * Self::MARGIN) - usize::from(below[b]))
            .max()
            .unwrap_or(0);
        Self {
            bins_per_rad: bins as f64 / (2.0 * PI),
            below,
            steps,
        }
    }

    /// [`Polar::coefficients`] of `polar` (the one this index was built from) at `alpha`.
    pub fn coefficients(&self, polar: &Polar, alpha: f64) -> Coefficients {
        let a = wrap_angle(alpha);
        let bin = (((a + PI) * self.bins_per_rad) as usize).min(self.below.len() - 1);
        let mut upper = usize::from(self.below[bin]);
        // Fixed count; the comparison makes each step a no-op once the segment is reached.
        for _ in 0..self.steps {
            upper += usize::from(polar.alpha.get(upper).is_some_and(|&x| x <= a));
        }
        polar.interpolate(upper, a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn polar() -> Polar {
        Polar {
            name: "test".into(),
            alpha: vec![-PI, 0.0, 0.1, PI],
            cl: vec![0.0, 0.0, 1.0, 0.0],
            cd: vec![1.0, 0.01, 0.02, 1.0],
            cm: vec![0.0, 0.0, -0.1, 0.0],
        }
    }

    #[test]
    fn interpolates_between_rows() {
        let c = polar().coefficients(0.05);
        assert!((c.cl - 0.5).abs() < 1e-12);
        assert!((c.cd - 0.015).abs() < 1e-12);
        assert!((c.cm + 0.05).abs() < 1e-12);
    }

    #[test]
    fn hits_table_rows_exactly_and_wraps() {
        let p = polar();
        assert_eq!(p.coefficients(0.1).cl, 1.0);
        // 2π + 0.1 is the same angle as 0.1.
        assert!((p.coefficients(0.1 + 2.0 * PI).cl - 1.0).abs() < 1e-9);
        assert_eq!(p.coefficients(PI).cd, 1.0);
    }

    #[test]
    fn index_finds_the_binary_search_segment() {
        // Rows 0.04° apart (the NREL 5 MW DU35 spacing) next to 10° steps; probes at, just
        // below and just above every row and on a fine sweep: the values must be identical.
        let mut alpha: Vec<f64> = (-18..=18).map(|k| f64::from(k) * 10.0).collect();
        alpha.extend((1..50).map(|k| 20.0 + f64::from(k) * 0.04));
        alpha.sort_by(f64::total_cmp);
        let alpha: Vec<f64> = alpha.iter().map(|a| a.to_radians()).collect();
        let n = alpha.len();
        let p = Polar {
            name: "fine".into(),
            cl: (0..n).map(|i| (i as f64 * 0.37).sin()).collect(),
            cd: (0..n).map(|i| (i as f64 * 0.11).cos()).collect(),
            cm: (0..n).map(|i| i as f64 * 1e-3).collect(),
            alpha,
        };
        let index = PolarIndex::new(&p);
        assert!(index.steps <= PolarIndex::TARGET_ROWS);
        let probes = p
            .alpha
            .iter()
            .flat_map(|&a| [a, a - 1e-12, a + 1e-12])
            .chain((0..20_000).map(|k| -4.0 + f64::from(k) * 4e-4));
        for a in probes {
            assert_eq!(index.coefficients(&p, a), p.coefficients(a), "alpha {a}");
        }
    }
}
