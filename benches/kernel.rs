//! Cost of one evaluation of the coupled equations of motion and of one RK4 step of one
//! instance (the NREL 5-MW with the default model: five tower modes, torsional drivetrain,
//! three modes per blade, every aerodynamic correction on, 3 × 17 blade elements), on one CPU
//! thread. Run with `cargo bench --bench kernel`.

use criterion::{Criterion, criterion_group, criterion_main};
use gale::kernel::dynamics::{evaluate, pack};
use gale::kernel::step::step_instance;
use gale::kernel::types::{CaseInput, Dispatch};
use gale::model::{InitialOverride, StepSettings, build, initial_aero, initial_state};
use gale::turbine::Turbine;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let m = build(&Turbine::nrel5mw(), &StepSettings::default()).expect("model");
    let wind = 11.0f32;
    let s0 = initial_state(&m, wind, &InitialOverride::default());
    let mut aero = initial_aero(&m, wind, &s0);
    let b = m.buffers();
    let mut g = c.benchmark_group("kernel");
    let y = pack(&s0);
    g.bench_function("derivative_evaluation", |bench| {
        bench.iter(|| {
            black_box(evaluate(
                &b,
                wind,
                &[],
                &mut aero,
                black_box(&y),
                s0.pitch,
                s0.gen_tq,
                0.0,
                1,
                None,
            ))
        })
    });
    let case = CaseInput {
        wind_speed: wind,
        ..CaseInput::default()
    };
    let mut s = s0;
    let mut out = [0.0f32; gale::kernel::types::N_CHANNELS];
    let mut step = 0u32;
    g.bench_function("rk4_step_one_instance", |bench| {
        bench.iter(|| {
            let d = Dispatch {
                step0: step,
                n_steps: 1,
                record: 1,
                n_instances: 1,
                ..Dispatch::default()
            };
            step_instance(&b, &case, &[], &mut aero, &mut s, &d, &mut out);
            step = step.wrapping_add(1);
            black_box(&out);
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
