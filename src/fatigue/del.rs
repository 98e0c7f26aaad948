//! Damage-equivalent load: the constant range that, applied `n_eq` times, does the damage of
//! the counted cycles under Miner's rule with a Wöhler curve of exponent m:
//! DEL = (Σ nᵢ Sᵢᵐ / n_eq)^(1/m).

use super::rainflow::Cycle;

/// Accumulates Σ nᵢ Sᵢᵐ for one Wöhler exponent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DamageSum {
    /// Wöhler exponent m (-).
    pub m: f64,
    /// Σ nᵢ Sᵢᵐ (units of the signal to the power m).
    pub sum: f64,
}

impl DamageSum {
    /// An empty sum for exponent `m`.
    pub fn new(m: f64) -> DamageSum {
        DamageSum { m, sum: 0.0 }
    }

    /// Adds one counted cycle.
    pub fn add(&mut self, c: Cycle) {
        self.sum += c.count * c.range.powf(self.m);
    }

    /// DEL at `n_eq` equivalent cycles (units of the signal).
    pub fn del(&self, n_eq: f64) -> f64 {
        (self.sum / n_eq).powf(1.0 / self.m)
    }
}

/// DEL of a list of cycles at `n_eq` equivalent cycles and Wöhler exponent `m`.
pub fn damage_equivalent_load(cycles: &[Cycle], m: f64, n_eq: f64) -> f64 {
    let mut d = DamageSum::new(m);
    for &c in cycles {
        d.add(c);
    }
    d.del(n_eq)
}

#[cfg(test)]
mod tests {
    use super::super::rainflow::count;
    use super::*;

    /// A cosine of amplitude A over k whole periods, starting and ending on a crest, is
    /// 2k half cycles of range 2A under ASTM E1049 with the residue counted as halves: with
    /// n_eq = k its DEL is 2A exactly, for any m.
    #[test]
    fn cosine_del_is_its_range() {
        let a = 3.0;
        let k = 50;
        let signal: Vec<f64> = (0..=k * 40)
            .map(|i| a * (2.0 * std::f64::consts::PI * i as f64 / 40.0).cos())
            .collect();
        let cycles = count(&signal);
        for m in [4.0, 10.0] {
            let del = damage_equivalent_load(&cycles, m, k as f64);
            assert!((del - 2.0 * a).abs() < 1e-9 * a, "m {m}: DEL {del}");
        }
        // A Wöhler exponent weights large ranges: adding one cycle of range 4A to the
        // 50 of range 2A raises the m = 10 DEL by (1 + 2^10/50)^(1/10).
        let mut more = cycles.clone();
        more.push(Cycle {
            range: 4.0 * a,
            mean: 0.0,
            count: 1.0,
        });
        let del = damage_equivalent_load(&more, 10.0, k as f64);
        let expected = 2.0 * a * (1.0f64 + 1024.0 / 50.0).powf(0.1);
        assert!((del - expected).abs() < 1e-9 * expected);
    }
}
