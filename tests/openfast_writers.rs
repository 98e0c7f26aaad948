//! gale's OpenFAST writers against OpenFAST's own layout: Fortran's `ES15.7E2` and `F10.4`
//! (expected strings from gfortran's and C printf's `%15.7E`, which agree), the date of
//! OpenFAST's `CurDate`/`CurTime`, the eight header lines of the text output (OpenFAST's
//! glue code, FAST_Subs.f90 `FAST_InitOutput`: names on line 7, units on line 8), and the
//! binary formats 4 and 3 read back by gale's own reader (`gale fatigue` reads both).

use gale::io::openfast::{
    date_time, fortran_es, fortran_f4, to_out, to_outb, to_outb_uncompressed,
};
use gale::io::timeseries::{parse_out, parse_outb};

#[test]
fn fortran_number_formats() {
    assert_eq!(fortran_es(1.2, 15, 7), "  1.2000000E+00");
    assert_eq!(fortran_es(-0.000123, 15, 7), " -1.2300000E-04");
    assert_eq!(fortran_es(0.0, 15, 7), "  0.0000000E+00");
    assert_eq!(fortran_es(9.99999999, 15, 7), "  1.0000000E+01");
    assert_eq!(fortran_es(-3.4e38, 15, 7), " -3.4000000E+38");
    assert_eq!(fortran_es(f64::NAN, 15, 7), "            NaN");
    assert_eq!(fortran_f4(0.05, 10), "    0.0500");
    assert_eq!(fortran_f4(660.0, 10), "  660.0000");
}

#[test]
fn openfast_dates() {
    // Epoch seconds from Python's calendar.timegm.
    assert_eq!(date_time(0), ("01-Jan-1970".into(), "00:00:00".into()));
    assert_eq!(
        date_time(951_868_799),
        ("29-Feb-2000".into(), "23:59:59".into())
    );
    assert_eq!(
        date_time(1_797_532_205),
        ("17-Dec-2026".into(), "18:30:05".into())
    );
}

fn series() -> (Vec<f64>, Vec<Vec<f64>>) {
    let time: Vec<f64> = (1..=50).map(|k| 10.0 + 0.05 * k as f64).collect();
    let rows = time
        .iter()
        .map(|t| vec![12.1 + 0.01 * t.sin(), 5000.0 * (3.0 * t).cos(), 7.0])
        .collect();
    (time, rows)
}

const NAMES: [&str; 3] = ["RotSpeed", "GenPwr", "BldPitch1"];
const UNITS: [&str; 3] = ["rpm", "kW", "deg"];

#[test]
fn text_output_has_openfast_header_lines() {
    let (time, rows) = series();
    let text = String::from_utf8(to_out("a test", &NAMES, &UNITS, &time, &rows)).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "");
    assert!(
        lines[1].starts_with("Predictions were generated on ") && lines[1].contains(" using gale ")
    );
    assert!(lines[2].starts_with(" linked with "));
    assert_eq!(lines[3], "");
    assert_eq!(lines[4], "Description from the gale input: a test");
    assert_eq!(lines[5], "");
    assert_eq!(lines[6], "Time\tRotSpeed\tGenPwr\tBldPitch1");
    assert_eq!(lines[7], "(s)\t(rpm)\t(kW)\t(deg)");
    let first: Vec<&str> = lines[8].split('\t').collect();
    assert_eq!(first[0], "   10.0500");
    assert_eq!(first[3], "  7.0000000E+00");
    assert_eq!(lines.len(), 8 + time.len());
    let back = parse_out("t.out", &text).unwrap();
    assert_eq!(back.units, ["s", "rpm", "kW", "deg"]);
    for (k, r) in rows.iter().enumerate() {
        for (c, want) in r.iter().enumerate() {
            let v = back.columns[c + 1][k];
            assert!((v - want).abs() <= 5e-8 * want.abs(), "{v} vs {want}");
        }
    }
}

#[test]
fn binary_output_reads_back_within_its_quantisation() {
    let (time, rows) = series();
    let b = to_outb("a test", &NAMES, &UNITS, &time, &rows).unwrap();
    assert_eq!(i16::from_le_bytes([b[0], b[1]]), 4, "file format 4");
    let back = parse_outb("t.outb", &b).unwrap();
    assert_eq!(back.names, ["Time", "RotSpeed", "GenPwr", "BldPitch1"]);
    assert_eq!(back.units, ["s", "rpm", "kW", "deg"]);
    for (k, t) in time.iter().enumerate() {
        assert!((back.columns[0][k] - t).abs() < 1e-12);
    }
    for c in 0..3 {
        let col: Vec<f64> = rows.iter().map(|r| r[c]).collect();
        let (lo, hi) = col
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
        // Half an int16 step of the range, plus the f32 rounding of the stored offset.
        let scale = (65535.0 / (hi - lo).max(f64::MIN_POSITIVE)) as f32;
        let offset = (-32768.0 - scale as f64 * lo) as f32;
        let step = if hi > lo { 1.0 / scale as f64 } else { 0.0 };
        let ulp = (f32::from_bits(offset.abs().to_bits() + 1) - offset.abs()) as f64;
        let tol = if hi > lo {
            (0.5 + ulp) * step + 1e-12
        } else {
            0.0
        };
        for (k, v) in col.iter().enumerate() {
            let got = back.columns[c + 1][k];
            assert!(
                (got - v).abs() <= tol,
                "{} at {k}: {got} vs {v} (tol {tol})",
                NAMES[c]
            );
        }
    }
    // The constant channel comes back exactly.
    assert!(back.columns[3].iter().all(|v| *v == 7.0));

    let u = to_outb_uncompressed("a test", &NAMES, &UNITS, &time, &rows).unwrap();
    let back = parse_outb("t.outb", &u).unwrap();
    for c in 0..3 {
        for (k, r) in rows.iter().enumerate() {
            assert_eq!(back.columns[c + 1][k], r[c]);
        }
    }
    let long = ["AVeryLongChannelName"];
    let err = to_outb_uncompressed("", &long, &["m"], &time[..1], &[vec![1.0]]).unwrap_err();
    assert!(err.to_string().contains("AVeryLongChannelName"), "{err}");
    let mut uneven = time.clone();
    uneven[7] += 0.01;
    let err = to_outb("", &NAMES, &UNITS, &uneven, &rows).unwrap_err();
    assert!(err.to_string().contains("not constant"), "{err}");
}
