//! Case expansion: wind speeds × seeds, each case with its own seed.

/// One case of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Stable identifier, e.g. `ws08.00_s0`.
    pub id: String,
    /// Hub-height wind speed (m/s).
    pub wind_speed: f64,
    /// Seed index within the wind speed (-).
    pub seed_index: u32,
    /// The case's random-stream seed, derived from (sweep seed, wind speed, seed index) only.
    pub seed: u64,
}

/// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Seed of one case: depends on the sweep seed, the wind speed (to the mm/s) and the seed
/// index, never on which other cases the sweep holds.
pub fn case_seed(sweep_seed: u64, wind_speed: f64, seed_index: u32) -> u64 {
    let ws_mm = (wind_speed * 1000.0).round() as u64;
    mix(mix(mix(sweep_seed) ^ ws_mm) ^ seed_index as u64)
}

/// Expands wind speeds and seeds into cases, wind speed major.
pub fn expand(wind_speeds: &[f64], seeds: u32, sweep_seed: u64) -> Vec<Case> {
    let mut cases = Vec::new();
    for &ws in wind_speeds {
        for s in 0..seeds {
            cases.push(Case {
                id: format!("ws{ws:05.2}_s{s}"),
                wind_speed: ws,
                seed_index: s,
                seed: case_seed(sweep_seed, ws, s),
            });
        }
    }
    cases
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_are_distinct_and_independent_of_the_sweep() {
        let a = expand(&[4.0, 6.0], 3, 7);
        let b = expand(&[6.0], 3, 7);
        assert_eq!(a.len(), 6);
        assert_eq!(a[3..], b[..]);
        let mut seeds: Vec<u64> = a.iter().map(|c| c.seed).collect();
        seeds.sort();
        seeds.dedup();
        assert_eq!(seeds.len(), 6);
        assert_ne!(expand(&[6.0], 1, 8)[0].seed, b[0].seed);
        assert_eq!(a[0].id, "ws04.00_s0");
    }
}
