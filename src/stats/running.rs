//! Running min, max, mean and standard deviation of a channel (Welford 1962 update, stable in
//! one pass), as the GPU ensemble will keep them on the device.

use serde::Serialize;

/// One channel's running summary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Running {
    /// Samples seen.
    pub count: u64,
    /// Smallest sample.
    pub min: f64,
    /// Largest sample.
    pub max: f64,
    /// Mean.
    pub mean: f64,
    /// Sum of squared deviations from the mean (Welford's M2).
    #[serde(skip)]
    m2: f64,
}

impl Default for Running {
    fn default() -> Self {
        Self {
            count: 0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            mean: 0.0,
            m2: 0.0,
        }
    }
}

impl Running {
    /// A summary from its parts, as the GPU keeps them (`m2` the sum of squared deviations
    /// from the mean).
    pub fn from_parts(count: u64, min: f64, max: f64, mean: f64, m2: f64) -> Self {
        Self {
            count,
            min,
            max,
            mean,
            m2,
        }
    }

    /// Adds one sample.
    pub fn push(&mut self, x: f64) {
        self.count += 1;
        self.min = self.min.min(x);
        self.max = self.max.max(x);
        let delta = x - self.mean;
        self.mean += delta / self.count as f64;
        self.m2 += delta * (x - self.mean);
    }

    /// Population standard deviation (0 for fewer than two samples).
    pub fn std(&self) -> f64 {
        if self.count < 2 {
            0.0
        } else {
            (self.m2 / self.count as f64).sqrt()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_two_pass_formulas() {
        let xs = [1.0, 4.0, -2.0, 8.5, 3.25];
        let mut r = Running::default();
        xs.iter().for_each(|&x| r.push(x));
        let mean = xs.iter().sum::<f64>() / 5.0;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 5.0;
        assert!((r.mean - mean).abs() < 1e-14);
        assert!((r.std() - var.sqrt()).abs() < 1e-14);
        assert_eq!((r.min, r.max, r.count), (-2.0, 8.5, 5));
    }
}
