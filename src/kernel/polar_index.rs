//! A bin index over the polar table that lets the CPU find an angle's cell with one table
//! read and a step or two instead of the eight-step binary search. CPU only, and no twin:
//! the angles of a polar increase strictly (checked when the index is built), so an angle's
//! cell, the last row at or below it, is one and the same however it is searched for; the
//! shader's binary search finds it too (`tests/bem_lanes.rs` compares the two lane by lane).
//!
//! The angle range -π..π is cut into `bins` equal bins, and each polar keeps, per bin, the
//! last row that lies in an earlier bin. The bin of an angle is computed by one f32 formula,
//! [`PolarIndex::bin`], for the rows when the index is built and for the angles looked up, so
//! that rounding cannot put an angle in a bin before that of a row below it; from the bin's row
//! the search steps up over the rows that share the angle's bin, [`PolarIndex::steps`] at most.

use super::types::PolarRow;

use std::f32::consts::PI;

/// Fewest and most bins per polar (-); the bins double from the fewest until no bin holds more
/// than [`TARGET_STEPS`] rows.
const BINS: (u32, u32) = (256, 4096);
/// Rows per bin the bin count aims at (-).
const TARGET_STEPS: u32 = 2;

/// The bin index of every polar of a table.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PolarIndex {
    /// Bins per polar (-).
    bins: u32,
    /// Bins per radian (1/rad), `bins / 2π`.
    scale: f32,
    /// Per row that starts a polar: where its bins start in `first`; `u32::MAX` for the rows
    /// that start none (-).
    base: Vec<u32>,
    /// Per polar and bin: the last row (from the polar's start) in an earlier bin, or 0 (-).
    first: Vec<u32>,
    /// Steps that reach any angle's cell from its bin's row: the most rows in one bin (-).
    steps: u32,
}

/// A polar whose angles do not increase strictly in f32.
#[derive(Debug, thiserror::Error)]
#[error("polar starting at table row {start}: angle {alpha} rad at row {row} does not increase")]
pub struct NotIncreasing {
    /// First row of the polar (-).
    pub start: u32,
    /// The offending row, from the polar's start (-).
    pub row: u32,
    /// Its angle (rad).
    pub alpha: f32,
}

impl PolarIndex {
    /// The index of the polars `polars` (first row, rows) in `rows`.
    pub fn new(rows: &[PolarRow], polars: &[(u32, u32)]) -> Result<PolarIndex, NotIncreasing> {
        for &(start, len) in polars {
            for i in 1..len {
                let (a0, a1) = (rows[(start + i - 1) as usize], rows[(start + i) as usize]);
                if a1.alpha.is_nan() || a1.alpha <= a0.alpha {
                    return Err(NotIncreasing {
                        start,
                        row: i,
                        alpha: a1.alpha,
                    });
                }
            }
        }
        let mut bins = BINS.0;
        loop {
            let index = PolarIndex::with_bins(rows, polars, bins);
            if index.steps <= TARGET_STEPS || bins >= BINS.1 {
                return Ok(index);
            }
            bins *= 2;
        }
    }

    fn with_bins(rows: &[PolarRow], polars: &[(u32, u32)], bins: u32) -> PolarIndex {
        let mut index = PolarIndex {
            bins,
            scale: bins as f32 / (2.0 * PI),
            base: vec![u32::MAX; rows.len()],
            first: Vec::with_capacity(polars.len() * bins as usize),
            steps: 0,
        };
        for &(start, len) in polars {
            if index.base[start as usize] != u32::MAX {
                continue;
            }
            index.base[start as usize] = index.first.len() as u32;
            // Rows that can be a cell's lower row: 0 ..= len - 2.
            let bin_of: Vec<u32> = (0..len - 1)
                .map(|i| index.bin(rows[(start + i) as usize].alpha))
                .collect();
            let mut row = 0u32;
            for b in 0..bins {
                while row + 1 < len - 1 && bin_of[(row + 1) as usize] < b {
                    row += 1;
                }
                index.first.push(row);
            }
            let mut in_bin = vec![0u32; bins as usize];
            for &b in &bin_of {
                in_bin[b as usize] += 1;
            }
            index.steps = index.steps.max(in_bin.into_iter().max().unwrap_or(0));
        }
        index
    }

    /// The bin of `alpha` (rad, wrapped into -π..π), clamped to the bins (NaN: the first).
    #[inline(always)]
    pub fn bin(&self, alpha: f32) -> u32 {
        // Truncation is the floor for the non-negative values it sees (and no libm call).
        (((alpha + PI) * self.scale).max(0.0) as u32).min(self.bins - 1)
    }

    /// Steps up from a bin's row that reach the cell of any angle in the bin (-).
    pub fn steps(&self) -> u32 {
        self.steps
    }

    /// Bins per polar (-).
    pub fn bins(&self) -> u32 {
        self.bins
    }

    /// The search's first row (from the polar's start) for an angle in bin `bin` of the polar
    /// that starts at table row `start`.
    #[inline(always)]
    pub fn first_row(&self, start: u32, bin: u32) -> u32 {
        self.first[(self.base[start as usize] + bin) as usize]
    }
}
