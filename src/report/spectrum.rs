//! Power spectral density by Welch's method: Hann-windowed segments overlapping by half, each
//! with its mean removed, their periodograms averaged, one-sided (Welch 1967; the estimator
//! of `scipy.signal.welch` with its defaults, `detrend="constant"`, `scaling="density"`).

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// A one-sided spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Frequencies (Hz), from 0 to the Nyquist frequency.
    pub frequency_hz: Vec<f64>,
    /// Power spectral density at each frequency (signal units² per Hz).
    pub psd: Vec<f64>,
}

/// Welch's estimate of the PSD of `x`, sampled at `fs_hz`, in segments of `segment` samples
/// (clamped to the signal's length; at least 8 samples are needed). `None` for a signal too
/// short or a sampling rate that is not positive.
pub fn welch(x: &[f64], fs_hz: f64, segment: usize) -> Option<Spectrum> {
    let n = segment.min(x.len());
    if n < 8 || fs_hz.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let hop = n / 2;
    // Periodic Hann window, as scipy's `get_window("hann", n)`.
    let w: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos())
        .collect();
    let w2: f64 = w.iter().map(|v| v * v).sum();
    let fft = FftPlanner::new().plan_fft_forward(n);
    let bins = n / 2 + 1;
    let mut acc = vec![0.0; bins];
    let mut segments = 0usize;
    let mut buf = vec![Complex::new(0.0, 0.0); n];
    let mut start = 0;
    while start + n <= x.len() {
        let seg = &x[start..start + n];
        let mean = seg.iter().sum::<f64>() / n as f64;
        for (b, (v, wi)) in buf.iter_mut().zip(seg.iter().zip(&w)) {
            *b = Complex::new((v - mean) * wi, 0.0);
        }
        fft.process(&mut buf);
        for (a, c) in acc.iter_mut().zip(&buf) {
            *a += c.norm_sqr();
        }
        segments += 1;
        start += hop.max(1);
    }
    let scale = 1.0 / (fs_hz * w2 * segments as f64);
    let psd = acc
        .iter()
        .enumerate()
        .map(|(k, a)| {
            // One-sided: every bin but DC and (for even n) Nyquist holds both signs.
            let both = k != 0 && !(n.is_multiple_of(2) && k == n / 2);
            a * scale * if both { 2.0 } else { 1.0 }
        })
        .collect();
    let frequency_hz = (0..bins).map(|k| k as f64 * fs_hz / n as f64).collect();
    Some(Spectrum { frequency_hz, psd })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(f: f64, a: f64, fs: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| 3.0 + a * (2.0 * std::f64::consts::PI * f * i as f64 / fs).sin())
            .collect()
    }

    /// A pure sine's spectrum peaks at its frequency, and the PSD integrates to its variance
    /// a²/2 (Parseval; the mean is removed), both analytic.
    #[test]
    fn a_sine_peaks_at_its_frequency_and_integrates_to_its_variance() {
        let fs = 20.0;
        for f0 in [0.2, 0.6, 1.3, 3.7] {
            let s = welch(&sine(f0, 2.0, fs, 12_000), fs, 1024).unwrap();
            let k = (0..s.psd.len())
                .max_by(|a, b| s.psd[*a].total_cmp(&s.psd[*b]))
                .unwrap();
            let df = fs / 1024.0;
            assert!(
                (s.frequency_hz[k] - f0).abs() <= df / 2.0 + 1e-12,
                "peak at {} Hz for a {f0} Hz sine",
                s.frequency_hz[k]
            );
            let var: f64 = s.psd.iter().sum::<f64>() * df;
            assert!((var - 2.0).abs() < 0.02, "variance {var} for a²/2 = 2");
        }
    }

    /// White noise of variance σ² has the flat density σ²/(fs/2).
    #[test]
    fn white_noise_is_flat() {
        use rand_chacha::ChaCha8Rng;
        use rand_core::{RngCore, SeedableRng};
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        // Uniform on [-1, 1): variance 1/3.
        let x: Vec<f64> = (0..200_000)
            .map(|_| (rng.next_u32() as f64 / u32::MAX as f64) * 2.0 - 1.0)
            .collect();
        let s = welch(&x, 10.0, 256).unwrap();
        let mid: Vec<f64> = s.psd[5..120].to_vec();
        let mean = mid.iter().sum::<f64>() / mid.len() as f64;
        assert!((mean - (1.0 / 3.0) / 5.0).abs() < 0.003, "{mean}");
    }

    #[test]
    fn too_short_or_bad_rate_gives_none() {
        assert!(welch(&[1.0; 4], 10.0, 256).is_none());
        assert!(welch(&[1.0; 100], 0.0, 64).is_none());
        assert!(welch(&[1.0; 100], f64::NAN, 64).is_none());
    }
}
