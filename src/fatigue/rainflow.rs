//! Rainflow counting per ASTM E1049-85 (reapproved 2017), section 5.4.4, in streaming form.
//!
//! Samples arrive one at a time. Turning points (reversals) are extracted on the fly; each
//! reversal is pushed on a stack and the three-point rule of the standard is applied: with
//! X the newest range and Y the one before it, X ≥ Y closes Y, as a full cycle, or as a half
//! cycle when Y contains the starting point. Memory is the stack (the residue), which is all
//! that is kept between samples. [`Rainflow::finish`] counts what remains as half cycles,
//! the standard's default treatment of the residue.

/// A counted cycle: a range and how many times it occurred (0.5 or 1.0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cycle {
    /// Peak-to-valley range (units of the signal).
    pub range: f64,
    /// Mean of peak and valley (units of the signal).
    pub mean: f64,
    /// 0.5 for a half cycle, 1.0 for a full one.
    pub count: f64,
}

/// Streaming rainflow counter; cycles are passed to a sink as they close.
#[derive(Clone, Debug, Default)]
pub struct Rainflow {
    /// Reversal candidate: the running extreme since the last reversal.
    current: Option<f64>,
    /// +1 rising, -1 falling, 0 not yet known.
    direction: i8,
    /// Reversals not yet closed into cycles.
    stack: Vec<f64>,
}

fn cycle(a: f64, b: f64, count: f64) -> Cycle {
    Cycle {
        range: (a - b).abs(),
        mean: 0.5 * (a + b),
        count,
    }
}

impl Rainflow {
    /// A counter with no samples.
    pub fn new() -> Rainflow {
        Rainflow::default()
    }

    /// Reversals held in the residue (bounded by the signal's distinct nested extremes, not
    /// by its length).
    pub fn residue_len(&self) -> usize {
        self.stack.len()
    }

    fn reversal(&mut self, x: f64, sink: &mut impl FnMut(Cycle)) {
        self.stack.push(x);
        while self.stack.len() >= 3 {
            let n = self.stack.len();
            let x_range = (self.stack[n - 1] - self.stack[n - 2]).abs();
            let y_range = (self.stack[n - 2] - self.stack[n - 3]).abs();
            if x_range < y_range {
                break;
            }
            if n == 3 {
                sink(cycle(self.stack[0], self.stack[1], 0.5));
                self.stack.remove(0);
            } else {
                sink(cycle(self.stack[n - 3], self.stack[n - 2], 1.0));
                let last = self.stack[n - 1];
                self.stack.truncate(n - 3);
                self.stack.push(last);
            }
        }
    }

    /// Adds one sample; cycles that close are passed to `sink`. Non-finite samples are
    /// the caller's to reject.
    pub fn push(&mut self, x: f64, sink: &mut impl FnMut(Cycle)) {
        let Some(cur) = self.current else {
            self.current = Some(x);
            self.reversal(x, sink);
            return;
        };
        match self.direction {
            0 => {
                if x != cur {
                    self.direction = if x > cur { 1 } else { -1 };
                    self.current = Some(x);
                }
            }
            1 => {
                if x >= cur {
                    self.current = Some(x);
                } else {
                    self.reversal(cur, sink);
                    self.direction = -1;
                    self.current = Some(x);
                }
            }
            _ => {
                if x <= cur {
                    self.current = Some(x);
                } else {
                    self.reversal(cur, sink);
                    self.direction = 1;
                    self.current = Some(x);
                }
            }
        }
    }

    /// Ends the signal: the last sample is a reversal, and the residue is counted as half
    /// cycles.
    pub fn finish(mut self, sink: &mut impl FnMut(Cycle)) {
        if self.direction != 0
            && let Some(cur) = self.current
        {
            self.reversal(cur, sink);
        }
        for w in self.stack.windows(2) {
            sink(cycle(w[0], w[1], 0.5));
        }
    }
}

/// Counts a whole signal at once (convenience over the streaming counter).
pub fn count(signal: &[f64]) -> Vec<Cycle> {
    let mut out = Vec::new();
    let mut rf = Rainflow::new();
    let mut sink = |c: Cycle| out.push(c);
    for &x in signal {
        rf.push(x, &mut sink);
    }
    rf.finish(&mut sink);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Totals per range, sorted by range.
    fn histogram(cycles: &[Cycle]) -> Vec<(f64, f64)> {
        let mut h: Vec<(f64, f64)> = Vec::new();
        for c in cycles {
            match h.iter_mut().find(|(r, _)| *r == c.range) {
                Some(e) => e.1 += c.count,
                None => h.push((c.range, c.count)),
            }
        }
        h.sort_by(|a, b| a.0.total_cmp(&b.0));
        h
    }

    /// ASTM E1049-85 (2017), Fig. 6 and its table: the load history -2, 1, -3, 5, -1, 3,
    /// -4, 4, -2 counts ranges 3 (0.5), 4 (1.5), 6 (0.5), 8 (1.0) and 9 (0.5).
    #[test]
    fn astm_e1049_example() {
        let cycles = count(&[-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0]);
        assert_eq!(
            histogram(&cycles),
            vec![(3.0, 0.5), (4.0, 1.5), (6.0, 0.5), (8.0, 1.0), (9.0, 0.5)]
        );
    }

    /// Samples between the turning points (here, straight lines sampled densely, plateaus
    /// and repeated values) must not change the count.
    #[test]
    fn intermediate_samples_do_not_matter() {
        let peaks = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];
        let mut dense = Vec::new();
        for w in peaks.windows(2) {
            for k in 0..10 {
                dense.push(w[0] + (w[1] - w[0]) * k as f64 / 10.0);
            }
            dense.push(w[1]);
        }
        dense.push(-2.0);
        assert_eq!(histogram(&count(&dense)), histogram(&count(&peaks)));
    }

    /// A constant signal has no cycles; a single ramp has one half cycle of its range.
    #[test]
    fn degenerate_signals() {
        assert!(count(&[1.0; 10]).is_empty());
        assert_eq!(histogram(&count(&[0.0, 1.0, 2.0])), vec![(2.0, 0.5)]);
    }
}
