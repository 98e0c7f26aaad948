//! Diagnostic (not kept): drivetrain torsion decay from an untwisted start, as OpenFAST starts.
mod common;
use gale::kernel::types::N_CHANNELS;
use gale::model::channels::index_of;

#[test]
#[ignore]
fn dt_diag() {
    let mut prep = common::prepared(
        r#"
name = "dt decay"
wind_speeds = [12.0, 18.0]
duration_s = 30.0
transient_s = 0.0
dt_s = 0.0125
decimation = 1
[aero]
shear = "none"
dynamic_wake = false
"#,
    );
    for s in prep.initial.iter_mut() {
        s.torsion = 0.0;
    }
    let out = common::run_cpu(&prep, true);
    let c = index_of("LSShftTq").unwrap();
    let g = index_of("GenSpeed").unwrap();
    for (k, x) in out.timeseries.unwrap().iter().enumerate() {
        let n = x.len() / N_CHANNELS;
        let mut f = String::from("Time,LSShftTq,GenSpeed\n");
        for i in 0..n {
            f += &format!("{},{},{}\n", i as f64 * 0.0125, x[i * N_CHANNELS + c], x[i * N_CHANNELS + g]);
        }
        std::fs::write(format!("/tmp/diag/dt{k}.csv"), f).unwrap();
    }
}
