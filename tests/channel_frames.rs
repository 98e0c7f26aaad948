//! Blade-root moments in ElastoDyn's frames. OpenFAST's b frame is the c frame turned by the
//! blade pitch θ about the pitch axis, so that (ElastoDyn's output documentation)
//! RootMxc1 = RootMxb1 cos θ + RootMyb1 sin θ and RootMyc1 = −RootMxb1 sin θ + RootMyb1 cos θ.
//! Checked sample by sample on a pitched rotor in turbulence (16 m/s, pitch near 12°), where
//! the old, opposite rotation was off by 2 · RootMyc1 · sin θ (over 1,000 kN·m).

mod common;

use gale::model::channels::index_of;

#[test]
fn b_frame_moments_turn_with_the_pitch_as_in_openfast() {
    let prep = common::prepared(
        r#"
name = "frames"
wind_speeds = [16.0]
duration_s = 5.0
transient_s = 5.0
dt_s = 0.0125
decimation = 4
turbulence_class = "B"
sweep_seed = 11
"#,
    );
    let out = common::run_cpu(&prep, true);
    let ts = &out.timeseries.as_ref().expect("captured")[0];
    let n = gale::model::channels::CHANNELS.len();
    let ch = |name: &str| index_of(name).unwrap_or_else(|| panic!("{name}"));
    let (pitch, mxc, myc, mxb, myb) = (
        ch("BldPitch1"),
        ch("RootMxc1"),
        ch("RootMyc1"),
        ch("RootMxb1"),
        ch("RootMyb1"),
    );
    let mut largest_pitch = 0.0f64;
    for row in ts.chunks(n) {
        let th = (row[pitch] as f64).to_radians();
        largest_pitch = largest_pitch.max(th);
        let (c, s) = (th.cos(), th.sin());
        let (xb, yb) = (row[mxb] as f64, row[myb] as f64);
        let scale = (row[mxc] as f64).abs() + (row[myc] as f64).abs();
        // f32 rounding of the four moments (kN·m): a few ulp of the larger one.
        let tol = 4e-6 * scale;
        let xc = xb * c + yb * s;
        let yc = -xb * s + yb * c;
        assert!(
            (xc - row[mxc] as f64).abs() <= tol,
            "RootMxc1 {} vs {xc}",
            row[mxc]
        );
        assert!(
            (yc - row[myc] as f64).abs() <= tol,
            "RootMyc1 {} vs {yc}",
            row[myc]
        );
    }
    assert!(
        largest_pitch > 8f64.to_radians(),
        "the rotor is pitched: {largest_pitch}"
    );
}
