//! Turbulence and gusts against the IEC 61400-1 ed. 3 models they implement (Annex B Kaimal
//! spectra and coherence, section 6.3 gusts), and TurbSim files against the format.

use gale::wind::bts::Bts;
use gale::wind::gusts;
use gale::wind::iec::{Kaimal, ntm_sigma1, scale_parameter};
use gale::wind::{FieldSpec, TurbulenceClass, generate};

fn kaimal() -> Kaimal {
    // Class B at 12 m/s, hub 90 m: σ1 = 0.14 (0.75·12 + 5.6) = 2.044 m/s (IEC NTM).
    Kaimal::new(12.0, ntm_sigma1(TurbulenceClass::B.iref(), 12.0), 90.0)
}

fn spec(n: usize, nt: usize) -> FieldSpec {
    FieldSpec {
        ny: n,
        nz: n,
        width_m: 60.0,
        height_m: 60.0,
        hub_height_m: 90.0,
        dt_s: 0.1,
        nt,
        shear_exponent: 0.2,
        kaimal: kaimal(),
    }
}

/// Discrete Fourier coefficient of x at bin k (unnormalised, e^{-i}).
fn dft(x: &[f64], k: usize) -> (f64, f64) {
    let n = x.len() as f64;
    let mut re = 0.0;
    let mut im = 0.0;
    for (t, v) in x.iter().enumerate() {
        let a = -2.0 * std::f64::consts::PI * k as f64 * t as f64 / n;
        re += v * a.cos();
        im += v * a.sin();
    }
    (re, im)
}

#[test]
fn ntm_and_kaimal_constants() {
    let k = kaimal();
    assert!((k.sigma[0] - 2.044).abs() < 1e-12);
    assert_eq!(scale_parameter(90.0), 42.0);
    assert!((scale_parameter(50.0) - 35.0).abs() < 1e-12);
    assert!(
        (k.sigma[1] / k.sigma[0] - 0.8).abs() < 1e-12
            && (k.sigma[2] / k.sigma[0] - 0.5).abs() < 1e-12
    );
    assert!(
        (k.length[0] - 340.2).abs() < 1e-9
            && (k.length[1] - 113.4).abs() < 1e-9
            && (k.length[2] - 27.72).abs() < 1e-9
    );
    // The Kaimal spectrum integrates to σ²: ∫ 4σ²(L/V)/(1+6fL/V)^(5/3) df = σ².
    for c in 0..3 {
        let (mut f, mut s) = (0.0, 0.0);
        let df = 1e-4;
        while f < 200.0 {
            s += k.psd(c, f + 0.5 * df) * df;
            f += df;
        }
        // Up to 200 Hz; the f^(-5/3) tail beyond holds well under 1 % of the variance.
        assert!(
            (s / k.sigma[c].powi(2) - 1.0).abs() < 0.01,
            "component {c}: {s}"
        );
    }
}

/// Over 48 seeds: the spectrum at the grid centre (the hub) band by band against the Kaimal
/// target of the discrete frequencies, σ of every component, the IEC coherence at three
/// separations, zero-mean fluctuations on the shear profile, and Gaussian skewness and kurtosis.
#[test]
fn statistics_over_many_seeds() {
    let s = spec(5, 1024); // 5 × 5 points 15 m apart, 102.4 s
    let seeds: Vec<u64> = (100..148).collect();
    let fields = generate(&s, &seeds).unwrap();
    let k = kaimal();
    let n = s.nt;
    let df = 1.0 / (n as f64 * s.dt_s);
    let centre = (2, 2);
    // Spectra: band averages of |X|² / (N² df / 2) against the target.
    for comp in 0..3 {
        let mut p = vec![0.0; n / 2];
        for f in &fields {
            let x = f.series(comp, centre.0, centre.1);
            for (kf, pk) in p.iter_mut().enumerate().skip(1).take(255) {
                let (re, im) = dft(&x, kf);
                *pk += (re * re + im * im) / (n as f64 * n as f64) * 2.0 / df / fields.len() as f64;
            }
        }
        for band in [(1, 8), (8, 32), (32, 96), (96, 256)] {
            let got: f64 = (band.0..band.1).map(|i| p[i]).sum();
            let want: f64 = (band.0..band.1).map(|i| k.psd(comp, i as f64 * df)).sum();
            let ratio = got / want;
            println!("component {comp}, bins {band:?}: spectrum ratio {ratio:.3}");
            // v and w have exact amplitudes (one phase term); u mixes points through the
            // coherence factor: 48 seeds × ≥ 7 bins leave a few % of scatter.
            let tol = if comp == 0 { 0.15 } else { 1e-6 };
            assert!(
                (ratio - 1.0).abs() < tol,
                "component {comp}, bins {band:?}: {ratio}"
            );
        }
    }
    // σ against the variance of the discrete target, and the mean on the shear law.
    for comp in 0..3 {
        let want: f64 = (1..n / 2)
            .map(|i| k.psd(comp, i as f64 * df) * df)
            .sum::<f64>();
        let mut var = 0.0;
        let mut pooled = Vec::new();
        for f in &fields {
            let x = f.series(comp, centre.0, centre.1);
            let m = x.iter().sum::<f64>() / n as f64;
            if comp == 0 {
                let expect = 12.0 * (f.z[centre.0] / 90.0).powf(0.2);
                assert!(
                    (m - expect).abs() < 1e-4,
                    "mean u {m} vs shear law {expect}"
                );
                let top = f.series(0, 4, 0);
                let mt = top.iter().sum::<f64>() / n as f64;
                let et = 12.0 * (f.z[4] / 90.0f64).powf(0.2);
                assert!((mt - et).abs() < 1e-4, "mean u at the top {mt} vs {et}");
            }
            var += x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / n as f64 / fields.len() as f64;
            pooled.extend(x.iter().map(|v| v - m));
        }
        println!(
            "component {comp}: σ {:.4} vs discrete target {:.4} (continuous {:.4})",
            var.sqrt(),
            want.sqrt(),
            k.sigma[comp]
        );
        assert!((var / want - 1.0).abs() < if comp == 0 { 0.1 } else { 1e-6 });
        let sd = (pooled.iter().map(|v| v * v).sum::<f64>() / pooled.len() as f64).sqrt();
        let skew = pooled.iter().map(|v| (v / sd).powi(3)).sum::<f64>() / pooled.len() as f64;
        let kurt = pooled.iter().map(|v| (v / sd).powi(4)).sum::<f64>() / pooled.len() as f64;
        println!("component {comp}: skewness {skew:.3}, kurtosis {kurt:.3}");
        assert!(
            skew.abs() < 0.1 && (kurt - 3.0).abs() < 0.25,
            "{skew} {kurt}"
        );
    }
    // Coherence of u between the centre and points 15, 30 m away (and a diagonal), against
    // exp(−12 √((f r/V)² + (0.12 r/Lc)²)): per frequency bin the real part of the coherency
    // from the seeds' cross-spectra (unbiased, as the generated coherency is real), averaged
    // over a band of bins.
    for (iz, iy) in [(2, 3), (2, 4), (3, 3)] {
        let r = (((iz as f64 - 2.0) * 15.0).powi(2) + ((iy as f64 - 2.0) * 15.0).powi(2)).sqrt();
        for band in [(1, 4), (4, 12)] {
            let (mut got, mut want) = (0.0, 0.0);
            let nb = (band.1 - band.0) as f64;
            for kf in band.0..band.1 {
                let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
                for f in &fields {
                    let a = dft(&f.series(0, 2, 2), kf);
                    let b = dft(&f.series(0, iz, iy), kf);
                    sxy += a.0 * b.0 + a.1 * b.1;
                    sxx += a.0 * a.0 + a.1 * a.1;
                    syy += b.0 * b.0 + b.1 * b.1;
                }
                got += sxy / (sxx * syy).sqrt() / nb;
                want += k.coherence(r, kf as f64 * df) / nb;
            }
            println!("r {r:.1} m, bins {band:?}: coherence {got:.3} vs IEC {want:.3}");
            assert!(
                (got - want).abs() < 0.1,
                "r {r}, bins {band:?}: {got} vs {want}"
            );
        }
    }
}

/// Same seed, same field, whatever else is generated beside it and however many threads run;
/// different seeds give independent phases.
#[test]
fn seeds_are_independent_and_reproducible() {
    let s = spec(3, 512);
    let together = generate(&s, &[7, 8, 9]).unwrap();
    let alone = generate(&s, &[9]).unwrap();
    assert_eq!(together[2], alone[0]);
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let single = one_thread.install(|| generate(&s, &[8]).unwrap());
    assert_eq!(single[0], together[1]);
    // Independence of the phase streams: per frequency bin the unit phasor X_a X_b* / |X_a X_b|
    // of two seeds' series (w at the centre, 2048 steps, 1023 bins) averages to a magnitude of
    // about 1/√1023 = 0.03 for independent seeds, and to 1 for a seed with itself.
    let long = spec(3, 2048);
    let pair = generate(&long, &[7, 8]).unwrap();
    let a = pair[0].series(2, 1, 1);
    let b = pair[1].series(2, 1, 1);
    let phasor_mean = |x: &[f64], y: &[f64]| {
        let (mut re, mut im) = (0.0, 0.0);
        for k in 1..1024 {
            let (xa, ya) = (dft(x, k), dft(y, k));
            let (pr, pi) = (xa.0 * ya.0 + xa.1 * ya.1, xa.1 * ya.0 - xa.0 * ya.1);
            let m = (pr * pr + pi * pi).sqrt().max(1e-300);
            re += pr / m;
            im += pi / m;
        }
        (re * re + im * im).sqrt() / 1023.0
    };
    let rho = phasor_mean(&a, &b);
    assert!((phasor_mean(&a, &a) - 1.0).abs() < 1e-9);
    println!("mean phasor of w between seeds 7 and 8: {rho:.3}");
    assert!(rho < 0.15, "seeds 7 and 8 correlate: {rho}");
}

/// A coherence matrix that Cholesky cannot factor (points so close that it is numerically
/// rank-deficient, TurbSim's known failure) is factored through its eigendecomposition: here
/// the all-ones matrix of coincident points, and the same with round-off that makes it
/// slightly indefinite. H Hᵀ reproduces C, and a field on a grid of 0.1 mm spacing is finite.
#[test]
fn near_singular_coherence_is_handled() {
    let ones = nalgebra::DMatrix::from_element(20, 20, 1.0);
    let mut indefinite = ones.clone();
    indefinite[(3, 7)] -= 1e-12;
    indefinite[(7, 3)] -= 1e-12;
    for c in [ones, indefinite] {
        assert!(
            c.clone().cholesky().is_none(),
            "Cholesky should fail on this matrix"
        );
        let h = gale::wind::field::factor(c.clone());
        let err = (&h * h.transpose() - &c).abs().max();
        assert!(err < 1e-9, "H Hᵀ differs from C by {err}");
    }
    let mut s = spec(12, 256);
    s.width_m = 0.0011;
    s.height_m = 0.0011;
    let f = generate(&s, &[1]).unwrap();
    assert!(f[0].data.iter().all(|v| v.iter().all(|x| x.is_finite())));
}

/// .bts: a field written and read back is the same file bit for bit, and values survive the
/// int16 quantisation to half a step; a file written here by hand from the format description
/// reads as its numbers say, tower points included.
#[test]
fn bts_round_trip_and_hand_written_file() {
    let s = spec(3, 64);
    let f = generate(&s, &[3]).unwrap().remove(0);
    let b = Bts::from_field(&f, "round trip");
    let bytes = b.to_bytes();
    let back = Bts::parse("mem.bts", &bytes).unwrap();
    assert_eq!(back, b);
    assert_eq!(back.to_bytes(), bytes);
    for it in [0, 17, 63] {
        let v = back.velocity(it, 1, 2);
        let w = f.at(it, 1, 2);
        for k in 0..3 {
            assert!(
                (v[k] - w[k]).abs() <= 0.51 / b.slope[k] + 1e-6,
                "step {it} comp {k}: {} vs {}",
                v[k],
                w[k]
            );
        }
    }
    // Hand-written: ID 8, nz 2, ny 2, 1 tower point, 2 steps.
    let mut h = Vec::new();
    h.extend(8i16.to_le_bytes());
    for v in [2i32, 2, 1, 2] {
        h.extend(v.to_le_bytes());
    }
    for v in [10.0f32, 20.0, 0.1, 12.0, 90.0, 85.0] {
        h.extend(v.to_le_bytes());
    }
    for v in [100.0f32, -1200.0, 200.0, 0.0, 400.0, 0.0] {
        h.extend(v.to_le_bytes()); // slope_u, offset_u, slope_v, offset_v, slope_w, offset_w
    }
    let desc = b"hand";
    h.extend((desc.len() as i32).to_le_bytes());
    h.extend(desc);
    for it in 0..2i16 {
        for p in 0..4i16 {
            // u = (raw + 1200) / 100, v = raw / 200, w = raw / 400
            h.extend((it * 100 + p * 10).to_le_bytes());
            h.extend((p * 200).to_le_bytes());
            h.extend((-p * 400).to_le_bytes());
        }
        h.extend((-1200 + it).to_le_bytes());
        h.extend(0i16.to_le_bytes());
        h.extend(4i16.to_le_bytes());
    }
    let b = Bts::parse("hand.bts", &h).unwrap();
    assert_eq!((b.id, b.nz, b.ny, b.n_tower, b.nt), (8, 2, 2, 1, 2));
    assert_eq!(
        (b.dz, b.dy, b.dt, b.u_hub, b.z_hub, b.z_bottom),
        (10.0, 20.0, 0.1, 12.0, 90.0, 85.0)
    );
    // Point p = iz · ny + iy = 3 at step 1: u = (100 + 30 + 1200)/100, v = 600/200, w = −1200/400.
    assert_eq!(b.velocity(1, 1, 1), [13.3, 3.0, -3.0]);
    assert_eq!(b.tower_velocity(1, 0), [0.01, 0.0, 0.01]);
    assert_eq!(b.description, "hand");
    let e = Bts::parse("short.bts", &h[..h.len() - 1])
        .unwrap_err()
        .to_string();
    assert!(e.contains("short.bts") && e.contains("bytes"), "{e}");
    // The format ID says whether the field repeats: OpenFAST's InflowWind reads ID 8 as
    // periodic and 7 (TurbSim's usual output) as not (InflowWind_IO.f90, `FileID == 8`).
    assert!(gale::ensemble::inflow::WindPlan::from_bts(&b).periodic);
    let once = Bts { id: 7, ..b };
    assert!(!gale::ensemble::inflow::WindPlan::from_bts(&once).periodic);
    // gale's generated fields are periodic and say so.
    let f = generate(&spec(4, 16), &[3]).unwrap();
    assert_eq!(Bts::from_field(&f[0], "gale").id, 8);
}

/// Gust histories at chosen instants against the formulas of IEC 61400-1 ed. 3, 6.3.2,
/// evaluated here by hand.
#[test]
fn gusts_follow_the_standard() {
    use std::f64::consts::PI;
    // EOG at V_hub = 12 m/s, class IB: V_ref = 50, V_e1 = 0.8 · 1.4 · 50 = 56 m/s at the hub,
    // σ1 = 2.044, D = 126 m, Λ1 = 42 m: V_gust = min(1.35 · 44, 3.3 · 2.044 / 1.3).
    let vg = gusts::eog_magnitude(56.0, 12.0, 2.044, 126.0, 42.0);
    assert!((vg - 3.3 * 2.044 / 1.3).abs() < 1e-12);
    for t in [0.0, 2.625, 5.25, 7.875, 10.5, 11.0] {
        let want = if t <= 10.5 {
            12.0 - 0.37 * vg * (3.0 * PI * t / 10.5).sin() * (1.0 - (2.0 * PI * t / 10.5).cos())
        } else {
            12.0
        };
        assert!((gusts::eog(12.0, vg, t) - want).abs() < 1e-12, "t {t}");
    }
    // At T/2 the gust is at its peak, + 0.74 V_gust.
    assert!((gusts::eog(12.0, vg, 5.25) - (12.0 + 0.74 * vg)).abs() < 1e-12);
    // EDC: θ_e = 4 arctan(σ1 / (V (1 + 0.1 D / Λ1))), half of it at T/2 = 3 s.
    let te = gusts::edc_magnitude(2.044, 12.0, 126.0, 42.0);
    assert!((te - (4.0 * (2.044f64 / (12.0 * 1.3)).atan()).to_degrees()).abs() < 1e-12);
    assert!((gusts::edc(te, 3.0) - 0.5 * te).abs() < 1e-12 && gusts::edc(te, 7.0) == te);
    // ECD at 10 m/s: θ_cg = 720/10 = 72°, halfway at 5 s: +7.5 m/s and 36°.
    let (v, th) = gusts::ecd(10.0, 10.0, 5.0);
    assert!((v - 17.5).abs() < 1e-12 && (th - 36.0).abs() < 1e-12);
    assert_eq!(gusts::ecd(3.0, 3.0, 20.0), (18.0, 180.0));
    // EWS: at the blade tip height (z − z_hub = D/2) and t = T/2 = 6 s the shear term is
    // doubled: (1/2)(2.5 + 0.2 · 6.4 · σ1 (D/Λ1)^(1/4)) · 2.
    let p = gusts::nwp(12.0, 153.0, 90.0);
    let want = p + 0.5 * (2.5 + 0.2 * 6.4 * 2.044 * (126.0f64 / 42.0).powf(0.25)) * 2.0;
    assert!((gusts::ews(p, 63.0, 126.0, 2.044, 42.0, 1.0, 6.0) - want).abs() < 1e-12);
    assert_eq!(gusts::ews(p, 63.0, 126.0, 2.044, 42.0, 1.0, 13.0), p);
}

/// `gale wind` writes a .bts that reads back with the grid, step and hub speed asked for;
/// a bad class is refused with the allowed values.
#[test]
fn wind_command() {
    let out = std::env::temp_dir().join(format!("gale-wind-{}.bts", std::process::id()));
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_gale"))
            .args(args)
            .env_remove("RUST_BACKTRACE")
            .output()
            .unwrap()
    };
    let o = run(&[
        "wind",
        "--speed",
        "10",
        "--class",
        "A",
        "--seed",
        "4",
        "--grid",
        "5",
        "--duration",
        "20",
        "--dt",
        "0.1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let b = Bts::read(&out).unwrap();
    assert_eq!(
        (b.nz, b.ny, b.nt, b.id),
        (5, 5, 200, 8),
        "a periodic field: ID 8"
    );
    assert!((b.dt - 0.1).abs() < 1e-7 && (b.u_hub - 10.0).abs() < 1e-6);
    let o = run(&[
        "wind",
        "--speed",
        "10",
        "--class",
        "D",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("A+, A, B or C"));
}

/// Where the circulant embedding is exact (no negative eigenvalue) on the grids of the
/// generation benchmark (15 × 15 and 31 × 31 over 145 m, 10-minute fields at 12 m/s, class B):
/// the lowest frequencies, where the coherence is nearly 1 over the whole grid, are not and take
/// the exact factor instead; every frequency from 0.05 Hz up embeds exactly (measured: 0.02 Hz).
#[test]
fn circulant_embedding_is_exact_on_the_benchmark_grids() {
    for (n, nt) in [(15usize, 12_000usize), (31, 12_600)] {
        let s = FieldSpec {
            width_m: 145.0,
            height_m: 145.0,
            dt_s: 0.05,
            ..spec(n, nt)
        };
        let df = 1.0 / (nt as f64 * 0.05);
        let r_min = 145.0 / (n - 1) as f64;
        let (mut exact, mut fallback, mut lowest_exact_from) = (0, 0, 0.0);
        for kf in 1..nt / 2 {
            let f = kf as f64 * df;
            if s.kaimal.coherence(r_min, f) < 1e-4 {
                break;
            }
            if gale::wind::field::embedding_is_exact(&s, f) {
                exact += 1;
            } else {
                fallback += 1;
                lowest_exact_from = f + df;
            }
        }
        println!(
            "{n}x{n}: {exact} frequencies embed exactly, {fallback} fall back (below {lowest_exact_from:.4} Hz)"
        );
        assert!(
            lowest_exact_from < 0.05,
            "{n}x{n}: fallback up to {lowest_exact_from} Hz"
        );
        assert!(
            exact > 50 * fallback.max(1) / 10,
            "{n}x{n}: {exact} exact, {fallback} fallback"
        );
    }
}

/// A generated field kept in its temporary file reads back chunk by chunk as it is in memory:
/// chunks of any length from any slice, across tile boundaries and across the wrap from the
/// last slice to the first (the field is periodic). And the generator's block of spectra
/// changes no bit: blocks of one series and of every series give the same field.
#[test]
fn spilled_fields_read_back_in_chunks_and_blocks_change_no_bit() {
    use gale::wind::generate_spilled;
    use gale::wind::spill::TILE;
    let s = spec(3, 2 * TILE + 22); // a short last tile
    let whole = generate_spilled(&s, &[5], 1 << 30).unwrap().remove(0);
    let single = generate_spilled(&s, &[5], 1).unwrap().remove(0);
    let field = whole.load().unwrap();
    assert_eq!(field, single.load().unwrap());
    assert_eq!(field, generate(&s, &[5]).unwrap().remove(0).data);
    let n = 9;
    for (slice0, slices) in [(0, 1), (3, TILE), (TILE - 1, 2), (100, 90), (s.nt - 5, 12)] {
        let mut out = Vec::new();
        whole.read_slices(slice0, slices, &mut out).unwrap();
        assert_eq!(out.len(), slices * n * 3);
        for i in 0..slices {
            let t = (slice0 + i) % s.nt;
            for p in 0..n {
                let v = field[t * n + p];
                assert_eq!(
                    &out[(i * n + p) * 3..(i * n + p) * 3 + 3],
                    &v[..],
                    "{slice0}+{i}"
                );
            }
        }
    }
}
