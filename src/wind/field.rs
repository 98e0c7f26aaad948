//! Seeded full-field turbulence on a y-z grid, spectral in time as in Veers' method (Veers
//! 1988, SAND88-0152): per frequency, spatially correlated complex amplitudes of the grid points
//! with the coherence C of the IEC model, then an inverse FFT per point gives the time series.
//!
//! The correlation of u is imposed by circulant embedding (Dietrich & Newsam 1997): on a regular
//! grid the coherence depends only on the separation, so C is block-Toeplitz and embeds in a
//! block-circulant matrix on the (2(ny−1)) × (2(nz−1)) torus around the grid, whose eigenvalues
//! are the 2-D FFT of its first row. Where they are all non-negative (all but the lowest few
//! frequencies: 10 of 533 coherent ones on a 15 × 15 grid of 145 m, 14 of 1200 on 31 × 31;
//! `tests/wind.rs`) a field with exactly the covariance C follows from one 2-D FFT
//! of complex Gaussian noise scaled by √λ: O(M log M) per frequency and seed instead of the
//! O(n³) Cholesky factorisation. Where an embedding has a negative eigenvalue, that frequency
//! falls back to the exact factor H Hᵀ = C applied to seeded unit phases. Either way the
//! per-frequency work that does not depend on the seed (the eigenvalues or the factor) is done
//! once for all seeds [`generate`] is given. u has random (Rayleigh) amplitudes per frequency;
//! v and w keep deterministic amplitudes with random phases.
//!
//! Spectra and coherence are the IEC Kaimal model ([`super::iec::Kaimal`]). The IEC coherence
//! model is defined for u only; v and w are generated without spatial coherence between points.
//! Where the coherence at the smallest spacing has fallen below [`COHERENCE_CUTOFF`] the matrix
//! is taken as the identity (the error in any coherence is below the cut-off). A coherence matrix
//! that is numerically not positive definite (fine grids at low frequency, where TurbSim stops
//! with an error) is factored through its symmetric eigendecomposition instead, with eigenvalues
//! below zero (round-off) set to zero: H = V √Λ⁺, the nearest positive semi-definite factor.
//!
//! Random numbers come from ChaCha8 keyed by the case seed, one ChaCha stream per frequency, so a
//! field depends on its seed only, never on the other seeds, the thread count or the order.

use nalgebra::{DMatrix, DVector};
use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};
use rayon::prelude::*;
use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

use super::iec::Kaimal;
use super::spill::{SpilledField, read_at, write_at};
use std::fs::File;

/// Coherence below which the points are treated as uncorrelated (-).
pub const COHERENCE_CUTOFF: f64 = 1e-4;

/// Errors of field generation.
#[derive(Debug, thiserror::Error)]
pub enum WindError {
    /// A setting is out of range.
    #[error("{what}: {message}")]
    Setting {
        /// Which setting.
        what: &'static str,
        /// What was expected.
        message: String,
    },
    /// A temporary file of the generator could not be written or read.
    #[error("turbulence spill: {0}")]
    Spill(String),
}

/// Grid, time and turbulence of a field.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldSpec {
    /// Points across (y) (-).
    pub ny: usize,
    /// Points up (z) (-).
    pub nz: usize,
    /// Grid width (m), centred on the hub.
    pub width_m: f64,
    /// Grid height (m), centred on the hub.
    pub height_m: f64,
    /// Hub height (m).
    pub hub_height_m: f64,
    /// Time step (s).
    pub dt_s: f64,
    /// Time steps; even (-).
    pub nt: usize,
    /// Power-law shear exponent of the mean wind (-), 0.2 for the IEC normal wind profile.
    pub shear_exponent: f64,
    /// Spectra and coherence.
    pub kaimal: Kaimal,
}

/// A generated (or read) field: velocities on the grid, time major.
#[derive(Clone, Debug, PartialEq)]
pub struct TurbulentField {
    /// The spec it was made from.
    pub spec: FieldSpec,
    /// Lateral positions (m), increasing.
    pub y: Vec<f64>,
    /// Heights (m), increasing.
    pub z: Vec<f64>,
    /// u, v, w at index (it · nz + iz) · ny + iy, mean wind included in u (m/s).
    pub data: Vec<[f32; 3]>,
}

impl FieldSpec {
    fn check(&self) -> Result<(), WindError> {
        let bad = |what, message: String| Err(WindError::Setting { what, message });
        if self.ny < 2 || self.nz < 2 {
            return bad(
                "grid",
                format!(
                    "needs at least 2 × 2 points, found {} × {}",
                    self.ny, self.nz
                ),
            );
        }
        if self.nt < 4 || !self.nt.is_multiple_of(2) {
            return bad(
                "time steps",
                format!("need an even count >= 4, found {}", self.nt),
            );
        }
        if !(self.dt_s > 0.0 && self.width_m > 0.0 && self.height_m > 0.0) {
            return bad("grid", "dt, width and height must be positive".into());
        }
        if self.hub_height_m - 0.5 * self.height_m <= 0.0 {
            return bad(
                "grid",
                format!(
                    "the grid reaches below the ground: hub {} m, height {} m",
                    self.hub_height_m, self.height_m
                ),
            );
        }
        if !self.kaimal.v_hub.is_finite() || self.kaimal.v_hub <= 0.0 {
            return bad(
                "wind speed",
                format!("must be positive, found {}", self.kaimal.v_hub),
            );
        }
        Ok(())
    }

    /// Grid positions (y, z) (m).
    pub fn grid(&self) -> (Vec<f64>, Vec<f64>) {
        let y = (0..self.ny)
            .map(|j| -0.5 * self.width_m + self.width_m * j as f64 / (self.ny - 1) as f64)
            .collect();
        let z0 = self.hub_height_m - 0.5 * self.height_m;
        let z = (0..self.nz)
            .map(|i| z0 + self.height_m * i as f64 / (self.nz - 1) as f64)
            .collect();
        (y, z)
    }
}

impl TurbulentField {
    /// Velocity at grid point (iz, iy) and time step `it` (m/s).
    pub fn at(&self, it: usize, iz: usize, iy: usize) -> [f32; 3] {
        self.data[(it * self.spec.nz + iz) * self.spec.ny + iy]
    }

    /// Time series of component `k` at grid point (iz, iy) (m/s).
    pub fn series(&self, k: usize, iz: usize, iy: usize) -> Vec<f64> {
        (0..self.spec.nt)
            .map(|t| self.at(t, iz, iy)[k] as f64)
            .collect()
    }
}

/// Factor H with H Hᵀ = C: Cholesky, or the eigendecomposition with negative eigenvalues set
/// to zero where Cholesky fails.
pub fn factor(c: DMatrix<f64>) -> DMatrix<f64> {
    match c.clone().cholesky() {
        Some(ch) => ch.l(),
        None => {
            let e = nalgebra::SymmetricEigen::new(c);
            let s = DVector::from_iterator(
                e.eigenvalues.len(),
                e.eigenvalues.iter().map(|l| l.max(0.0).sqrt()),
            );
            &e.eigenvectors * DMatrix::from_diagonal(&s)
        }
    }
}

/// Whether the circulant embedding of the u coherence at frequency `f` (Hz) is positive
/// semi-definite, so that the field's covariance is exactly the coherence matrix.
pub fn embedding_is_exact(spec: &FieldSpec, f: f64) -> bool {
    let mut planner = FftPlanner::<f64>::new();
    let fy = planner.plan_fft_forward(2 * (spec.ny - 1));
    let fz = planner.plan_fft_forward(2 * (spec.nz - 1));
    embedding(spec, f, fy.as_ref(), fz.as_ref()).is_some()
}

/// Circulant embedding of the u coherence on the (2(ny−1)) × (2(nz−1)) torus around the grid
/// (Dietrich & Newsam 1997): the eigenvalues of the block-circulant matrix are the 2-D FFT of
/// its first row. Returns √(λ/M) per torus point, or `None` where the embedding is not
/// positive semi-definite (eigenvalues below −1e-10 of the largest), when the exact factor is
/// used instead.
fn embedding(
    spec: &FieldSpec,
    f: f64,
    fft_y: &dyn rustfft::Fft<f64>,
    fft_z: &dyn rustfft::Fft<f64>,
) -> Option<Vec<f64>> {
    let (my, mz) = (2 * (spec.ny - 1), 2 * (spec.nz - 1));
    let dy = spec.width_m / (spec.ny - 1) as f64;
    let dz = spec.height_m / (spec.nz - 1) as f64;
    let mut c: Vec<Complex<f64>> = (0..my * mz)
        .map(|i| {
            let (jy, jz) = (i % my, i / my);
            let ry = dy * jy.min(my - jy) as f64;
            let rz = dz * jz.min(mz - jz) as f64;
            Complex::new(spec.kaimal.coherence((ry * ry + rz * rz).sqrt(), f), 0.0)
        })
        .collect();
    fft2(&mut c, my, mz, fft_y, fft_z);
    let max = c.iter().map(|v| v.re).fold(0.0, f64::max);
    if c.iter().any(|v| v.re < -1e-10 * max) {
        return None;
    }
    let m = (my * mz) as f64;
    Some(c.iter().map(|v| (v.re.max(0.0) / m).sqrt()).collect())
}

/// In-place 2-D FFT of an `my` × `mz` array stored y fastest.
fn fft2(
    x: &mut [Complex<f64>],
    my: usize,
    mz: usize,
    fft_y: &dyn rustfft::Fft<f64>,
    fft_z: &dyn rustfft::Fft<f64>,
) {
    for row in x.chunks_mut(my) {
        fft_y.process(row);
    }
    let mut col = vec![Complex::new(0.0, 0.0); mz];
    for jy in 0..my {
        for jz in 0..mz {
            col[jz] = x[jz * my + jy];
        }
        fft_z.process(&mut col);
        for jz in 0..mz {
            x[jz * my + jy] = col[jz];
        }
    }
}

/// A unit circular complex Gaussian (E|ξ|² = 1) by Box-Muller.
fn gaussian(rng: &mut ChaCha8Rng) -> Complex<f64> {
    let u1 = ((rng.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
    let u2 = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    Complex::from_polar((-u1.ln()).sqrt(), 2.0 * std::f64::consts::PI * u2)
}

fn phase(rng: &mut ChaCha8Rng) -> Complex<f64> {
    let x = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    Complex::from_polar(1.0, 2.0 * std::f64::consts::PI * x)
}

/// Bytes of spectra the second pass of [`generate_spilled`] holds at once, whole series of
/// f64 complex amplitudes: its default block (16 MiB).
pub const BLOCK_BYTES: usize = 16 << 20;

/// Frequencies the first pass of [`generate_spilled`] computes at once (-).
const FREQ_BLOCK: usize = 128;

fn spill_error(e: std::io::Error) -> WindError {
    WindError::Spill(format!(
        "a temporary file in {}: {e}",
        std::env::temp_dir().display()
    ))
}

/// Generates one field per seed, each in memory: [`generate_spilled`], read back.
pub fn generate(spec: &FieldSpec, seeds: &[u64]) -> Result<Vec<TurbulentField>, WindError> {
    let (y, z) = spec.grid();
    generate_spilled(spec, seeds, BLOCK_BYTES)?
        .iter()
        .map(|f| {
            Ok(TurbulentField {
                spec: spec.clone(),
                y: y.clone(),
                z: z.clone(),
                data: f.load().map_err(spill_error)?,
            })
        })
        .collect()
}

/// Generates one field per seed into temporary files, in two passes whose memory does not
/// grow with the duration. First, frequency by frequency ([`FREQ_BLOCK`] at a time), every
/// seed's complex amplitudes of every series are written to a file of spectra per seed.
/// Then, per seed, whole series are read back in blocks of at most `block_bytes` bytes of
/// spectra, each inverse-transformed into its time series and written to the field's file
/// ([`SpilledField`]). The amplitudes, and so the fields, are the same bits however the
/// blocks fall.
pub fn generate_spilled(
    spec: &FieldSpec,
    seeds: &[u64],
    block_bytes: usize,
) -> Result<Vec<SpilledField>, WindError> {
    spec.check()?;
    let (y, z) = spec.grid();
    let n = spec.ny * spec.nz;
    let pts: Vec<(f64, f64)> = (0..n).map(|p| (y[p % spec.ny], z[p / spec.ny])).collect();
    let nf = spec.nt / 2;
    let df = 1.0 / (spec.nt as f64 * spec.dt_s);
    let r_min = (spec.width_m / (spec.ny - 1) as f64).min(spec.height_m / (spec.nz - 1) as f64);
    let (my, mz) = (2 * (spec.ny - 1), 2 * (spec.nz - 1));
    let mut planner = FftPlanner::<f64>::new();
    let fft_y = planner.plan_fft_forward(my);
    let fft_z = planner.plan_fft_forward(mz);
    let ifft = planner.plan_fft_inverse(spec.nt);
    let series = 3 * n;
    // Spectra files: per frequency 1..nf-1 (DC and Nyquist are zero) a record of every
    // series' amplitude, series c = k·n + p, as f64 (re, im).
    let record = (series * 16) as u64;
    let spectra: Vec<File> = seeds
        .iter()
        .map(|_| tempfile::tempfile().map_err(spill_error))
        .collect::<Result<_, _>>()?;
    let amplitudes = |kf: usize| -> Vec<[Vec<Complex<f64>>; 3]> {
        let f = kf as f64 * df;
        let amp: [f64; 3] = std::array::from_fn(|k| (spec.kaimal.psd(k, f) * df / 2.0).sqrt());
        let coherent = spec.kaimal.coherence(r_min, f) >= COHERENCE_CUTOFF;
        let emb = if coherent {
            embedding(spec, f, fft_y.as_ref(), fft_z.as_ref())
        } else {
            None
        };
        let h = (coherent && emb.is_none()).then(|| {
            // Only the few frequencies whose embedding is not exact build the full matrix.
            factor(DMatrix::from_fn(n, n, |i, j| {
                if i == j {
                    1.0
                } else {
                    let (a, b) = (pts[i], pts[j]);
                    let r = ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt();
                    spec.kaimal.coherence(r, f)
                }
            }))
        });
        seeds
            .iter()
            .map(|&s| {
                let mut rng = ChaCha8Rng::seed_from_u64(s);
                rng.set_stream(kf as u64);
                let mut out: [Vec<Complex<f64>>; 3] = Default::default();
                if let Some(sl) = &emb {
                    let mut x: Vec<Complex<f64>> =
                        sl.iter().map(|l| gaussian(&mut rng) * *l).collect();
                    fft2(&mut x, my, mz, fft_y.as_ref(), fft_z.as_ref());
                    out[0] = (0..n)
                        .map(|p| x[(p / spec.ny) * my + p % spec.ny] * amp[0])
                        .collect();
                }
                for (k, o) in out.iter_mut().enumerate() {
                    if k == 0 && emb.is_some() {
                        continue;
                    }
                    let e: Vec<Complex<f64>> = (0..n).map(|_| phase(&mut rng)).collect();
                    *o = match (&h, k) {
                        (Some(h), 0) => {
                            let re = h * DVector::from_iterator(n, e.iter().map(|x| x.re));
                            let im = h * DVector::from_iterator(n, e.iter().map(|x| x.im));
                            (0..n)
                                .map(|i| Complex::new(re[i], im[i]) * amp[0])
                                .collect()
                        }
                        _ => e.iter().map(|x| x * amp[k]).collect(),
                    };
                }
                out
            })
            .collect()
    };
    let mut kf0 = 1;
    while kf0 < nf {
        let kf1 = (kf0 + FREQ_BLOCK).min(nf);
        let block: Vec<Vec<[Vec<Complex<f64>>; 3]>> =
            (kf0..kf1).into_par_iter().map(amplitudes).collect();
        for (si, file) in spectra.iter().enumerate() {
            let mut vals: Vec<f64> = Vec::with_capacity((kf1 - kf0) * series * 2);
            for per_seed in &block {
                for comp in &per_seed[si] {
                    for z in comp {
                        vals.extend_from_slice(&[z.re, z.im]);
                    }
                }
            }
            write_at(file, bytemuck::cast_slice(&vals), (kf0 - 1) as u64 * record)
                .map_err(spill_error)?;
        }
        kf0 = kf1;
    }
    let per_block = (block_bytes / (16 * nf.max(1))).clamp(1, series);
    let mut fields = Vec::with_capacity(seeds.len());
    for file in &spectra {
        let field = SpilledField::create(n, spec.nt).map_err(spill_error)?;
        let mut c0 = 0;
        while c0 < series {
            let cb = per_block.min(series - c0);
            // The block's amplitudes, frequency by frequency: [kf - 1][series in block].
            let mut amps = vec![0.0f64; (nf - 1) * cb * 2];
            for (r, chunk) in amps.chunks_exact_mut(cb * 2).enumerate() {
                read_at(
                    file,
                    bytemuck::cast_slice_mut(chunk),
                    r as u64 * record + (c0 * 16) as u64,
                )
                .map_err(spill_error)?;
            }
            let mut data = vec![0.0f32; cb * spec.nt];
            data.par_chunks_mut(spec.nt)
                .enumerate()
                .for_each(|(i, out)| {
                    let c = c0 + i;
                    let (k, p) = (c / n, c % n);
                    let mut buf = vec![Complex::new(0.0, 0.0); spec.nt];
                    for kf in 1..nf {
                        let at = ((kf - 1) * cb + i) * 2;
                        let zc = Complex::new(amps[at], amps[at + 1]);
                        buf[kf] = zc;
                        buf[spec.nt - kf] = zc.conj();
                    }
                    ifft.process(&mut buf);
                    let mean = if k == 0 {
                        spec.kaimal.v_hub * (pts[p].1 / spec.hub_height_m).powf(spec.shear_exponent)
                    } else {
                        0.0
                    };
                    for (o, x) in out.iter_mut().zip(&buf) {
                        *o = (mean + x.re) as f32;
                    }
                });
            field.write_series(c0, &data).map_err(spill_error)?;
            c0 += cb;
        }
        fields.push(field);
    }
    Ok(fields)
}
