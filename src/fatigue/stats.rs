//! Streaming mean, standard deviation, minimum and maximum (Welford's algorithm).

/// Running statistics of one signal, numerically stable for long records.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stats {
    n: u64,
    mean: f64,
    m2: f64,
    min: f64,
    max: f64,
}

impl Stats {
    /// Adds one sample.
    pub fn push(&mut self, x: f64) {
        if self.n == 0 {
            self.min = x;
            self.max = x;
        } else {
            self.min = self.min.min(x);
            self.max = self.max.max(x);
        }
        self.n += 1;
        let d = x - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (x - self.mean);
    }

    /// Samples seen.
    pub fn count(&self) -> u64 {
        self.n
    }

    /// Mean (units of the signal); NaN before the first sample.
    pub fn mean(&self) -> f64 {
        if self.n == 0 { f64::NAN } else { self.mean }
    }

    /// Population standard deviation (units of the signal), as OpenFAST's and pCrunch's
    /// summaries give it; NaN before the first sample.
    pub fn std(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            (self.m2 / self.n as f64).sqrt()
        }
    }

    /// Smallest sample; NaN before the first.
    pub fn min(&self) -> f64 {
        if self.n == 0 { f64::NAN } else { self.min }
    }

    /// Largest sample; NaN before the first.
    pub fn max(&self) -> f64 {
        if self.n == 0 { f64::NAN } else { self.max }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Expected values computed by hand: samples 2, 4, 4, 4, 5, 5, 7, 9 have mean 5 and
    /// population standard deviation 2 (the classic textbook example).
    #[test]
    fn textbook_example() {
        let mut s = Stats::default();
        for x in [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0] {
            s.push(x);
        }
        assert_eq!(s.mean(), 5.0);
        assert!((s.std() - 2.0).abs() < 1e-15);
        assert_eq!((s.min(), s.max(), s.count()), (2.0, 9.0, 8));
    }

    /// A large offset must not destroy the variance (the failure of the naive sum of squares).
    #[test]
    fn stable_under_offset() {
        let mut s = Stats::default();
        for x in [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0] {
            s.push(1e9 + x);
        }
        assert!((s.std() - 2.0).abs() < 1e-6);
    }
}
