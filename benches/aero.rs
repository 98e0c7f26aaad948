//! Cost of the aerodynamics per blade element per RK4 stage, with every correction on and with
//! every correction off, and of one element's BEM solve alone. Run with
//! `cargo bench --bench aero`; criterion reports the time per rotor evaluation (one RK4 stage
//! of one instance: 3 blades × 17 elements of the NREL 5-MW), and "elements/s" throughput, whose
//! inverse is the cost per element per stage.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gale::kernel::aero::{RotorInput, rotor_loads};
use gale::kernel::bem::{BemRotor, ElementInflow, solve_element};
use gale::kernel::types::AERO_ALL;
use gale::model::{
    AeroSettings, InitialOverride, Shear, StepSettings, build, initial_aero, initial_state,
};
use gale::turbine::Turbine;
use std::hint::black_box;

fn model(aero: AeroSettings) -> gale::model::ModelData {
    build(
        &Turbine::nrel5mw(),
        &StepSettings {
            aero,
            structure: gale::model::StructureSettings::rigid(),
            ..StepSettings::default()
        },
    )
    .expect("model")
}

fn bench(c: &mut Criterion) {
    let on = model(AeroSettings {
        flags: AERO_ALL,
        ..AeroSettings::default()
    });
    let off = model(AeroSettings {
        flags: 0,
        shear: Shear::None,
        ..AeroSettings::default()
    });
    let wind = 11.0f32;
    let per_stage = (on.params.n_blades * on.params.n_elements) as u64;
    let mut g = c.benchmark_group("aero");
    g.throughput(Throughput::Elements(per_stage));
    for (name, m) in [
        ("rotor_stage_all_corrections", &on),
        ("rotor_stage_no_corrections", &off),
    ] {
        let s = initial_state(m, wind, &InitialOverride::default());
        let mut aero = initial_aero(m, wind, &s);
        let b = m.buffers();
        g.bench_function(name, |bench| {
            bench.iter(|| {
                black_box(rotor_loads(
                    &b,
                    &[],
                    &mut aero,
                    &RotorInput {
                        wind_speed: wind,
                        omega: s.omega,
                        azimuth: black_box(1.0),
                        pitch: s.pitch,
                        stage: 1,
                        dt: 0.0125,
                        ..RotorInput::default()
                    },
                ))
            })
        });
    }
    g.throughput(Throughput::Elements(1));
    let el = off.elements[10];
    let p = off.params;
    g.bench_function("bem_element", |bench| {
        bench.iter(|| {
            black_box(solve_element(
                &el,
                &off.polars,
                &BemRotor::of(&p),
                black_box(&ElementInflow {
                    vx: 11.0,
                    vy: 40.0,
                    theta: el.twist,
                    hint: f32::NAN,
                }),
            ))
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
