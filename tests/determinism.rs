//! Reproducibility of the CPU path: the same spec twice gives bit-identical results, and the
//! thread count changes who computes an instance, never what is computed (1 thread and 4
//! threads give the same bits).

mod common;

const SPEC: &str = r#"
name = "determinism"
wind_speeds = [7.0, 12.0, 19.0]
seeds = 2
sweep_seed = 42
duration_s = 8.0
transient_s = 2.0
dt_s = 0.0125
decimation = 2
[initial]
rotor_speed_rpm = 11.0
pitch_deg = 4.0
"#;

fn bits(out: &gale::ensemble::RunOutput) -> Vec<u64> {
    let mut v = Vec::new();
    for r in &out.results {
        v.push(r.case.seed);
        for c in &r.channels {
            for x in [
                c.stats.mean(),
                c.stats.std(),
                c.stats.min(),
                c.stats.max(),
                c.del,
            ] {
                v.push(x.to_bits());
            }
        }
    }
    for s in out.timeseries.as_ref().expect("captured") {
        v.extend(s.iter().map(|x| x.to_bits() as u64));
    }
    v
}

fn run_with_threads(n: usize) -> Vec<u64> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .expect("pool");
    pool.install(|| {
        let prep = common::prepared(SPEC);
        bits(&common::run_cpu(&prep, true))
    })
}

#[test]
fn same_spec_twice_is_bit_identical() {
    let a = run_with_threads(2);
    let b = run_with_threads(2);
    assert!(a.len() > 1000);
    assert!(a == b, "two runs of the same spec differ");
}

#[test]
fn thread_count_does_not_change_results() {
    assert!(
        run_with_threads(1) == run_with_threads(4),
        "1 and 4 threads differ"
    );
}

/// Sanity: the instances really move (the comparison above is not of constants).
#[test]
fn the_compared_signals_vary() {
    let prep = common::prepared(SPEC);
    let out = common::run_cpu(&prep, false);
    let pitch = gale::model::channels::index_of("BldPitch1").expect("channel");
    let s = out.results[2].channels[pitch].stats;
    assert!(
        s.max() - s.min() > 0.5,
        "pitch range {} deg",
        s.max() - s.min()
    );
}

/// The chunk size (output samples per dispatch and readback) and the instances run beside a
/// case change nothing: chunks of 100, 7 and 1 samples, and each case run alone, give the same
/// bits.
#[test]
fn chunk_size_and_company_do_not_change_results() {
    let prep = common::prepared(SPEC);
    let reference = bits(&common::run_cpu(&prep, true));
    for chunk in [7u32, 1] {
        let mut p = prep.clone();
        p.model.params.chunk_samples = chunk;
        assert!(
            bits(&common::run_cpu(&p, true)) == reference,
            "chunks of {chunk} samples differ"
        );
    }
    let all = common::run_cpu(&prep, true);
    for i in [0usize, 3, 5] {
        let alone = common::run_cpu(&prep.subset(&[i]), true);
        let a = &all.timeseries.as_ref().unwrap()[i];
        let b = &alone.timeseries.as_ref().unwrap()[0];
        assert!(
            a.iter()
                .map(|x| x.to_bits())
                .eq(b.iter().map(|x| x.to_bits())),
            "case {i} alone differs from case {i} among six"
        );
    }
}
