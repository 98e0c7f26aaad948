//! The FEM tower in the time domain (`[model] tower = "fem"`, `model::fem_tower`) against
//! independent expectations: its RK4 step limit is enforced with a clear error; parked, its
//! free decay oscillates at the full-system tower frequencies of NREL/TP-500-38060 Table 9-1;
//! and in operation the whole turbine on the FEM tower follows the same turbine on six tower
//! modes within the modal truncation error the paper reports (Table 1: below 1 % from six
//! modes on). The two share only the FEM beam: one integrates its physical DOFs and solves the
//! full coupled mass matrix, the other integrates six mass-normalised modal coordinates.

mod common;

use gale::kernel::aero::RotorLoads;
use gale::kernel::dynamics::modal_load;
use gale::kernel::types::{AERO_NONE, CaseInput, Dispatch, InstanceState, N_CHANNELS};
use gale::model::fem_tower::FemState;
use gale::model::tower::StructureSettings;
use gale::model::{ModelData, ModelError, build};
use gale::turbine::Turbine;

/// The FEM tower's stable step on the NREL 5-MW is about 1.05e-4 s (its highest mode is near
/// 3.9 kHz); 1e-4 s divides the 0.0125 s controller step.
const DT: f64 = 1e-4;

fn fem_model(dt: f64, flags: u32, samples: u32) -> Result<ModelData, ModelError> {
    let structure = StructureSettings {
        gen_locked: true,
        tower_fem: true,
        ..StructureSettings::default()
    };
    build(
        &Turbine::nrel5mw(),
        &common::still_air(dt, structure, flags, samples),
    )
}

#[test]
fn fem_tower_refuses_a_step_beyond_its_stability_limit() {
    let err = fem_model(0.0125, AERO_NONE, 1).expect_err("0.0125 s is far beyond the limit");
    let ModelError::Setting { field, message } = &err else {
        panic!("unexpected error {err:?}");
    };
    assert_eq!(*field, "dt_s");
    assert!(
        message.contains("Hz") && message.contains("0.0125"),
        "{message}"
    );
    let m = fem_model(DT, AERO_NONE, 1).expect("1e-4 s is within the limit");
    let fem = m.fem_tower.as_ref().expect("FEM tower");
    eprintln!(
        "FEM tower: {} DOF, highest mode {:.0} Hz, RK4 step limit {:.3e} s",
        fem.n, fem.highest_hz, fem.max_stable_dt
    );
    assert!(DT <= fem.max_stable_dt);
    // The GPU kernels do not step it: the spec's backend choice says so before any device.
    let prep = common::prepared(
        "name = \"fem\"\nwind_speeds = [12.0]\nseeds = 1\nduration_s = 0.01\ntransient_s = 0.0\ndt_s = 1e-4\ncontroller_dt_s = 0.0125\ndecimation = 1\n[model]\ntower = \"fem\"\n",
    );
    let err = gale::backend::make_stepper(gale::backend::BackendChoice::Gpu, &prep, &mut |_| {})
        .err()
        .expect("the GPU refuses the FEM tower");
    assert!(err.to_string().contains("CPU only"), "{err}");
}

/// Parked, generator locked, no aerodynamics, no weight: the tower released from its static
/// deflection under a 200 kN hub force along x (then y) swings at the first fore-aft
/// (side-side) frequency of the full system, NREL/TP-500-38060 Table 9-1: 0.324 Hz and
/// 0.312 Hz, within the 3 % the modal model's test allows (`tests/coupled_model.rs`). FAST's
/// tower has no torsion; the FEM tower has, which moves these two modes by less than 0.1 % in
/// the modal model (`gale modes --coupled` with and without `--no-tower-torsion`). The six-mode
/// modal tower released from its own static deflection under the same force, measured the same
/// way, gives the same frequency within 0.2 % (both come out about 0.6 % below the coupled
/// eigenvalues, 0.3196 and 0.3167 Hz, because the release excites more than one mode).
#[test]
fn parked_fem_tower_swings_at_the_published_frequencies() {
    let samples = 100u32;
    let mut m = fem_model(DT, AERO_NONE, samples).expect("model");
    common::structural(&mut m);
    m.params.decimation = 100;
    let fem = m.fem_tower.clone().expect("FEM tower");
    for (axis, channel, published) in [(0usize, "TTDspFA", 0.324), (1, "TTDspSS", 0.312)] {
        let mut loads = RotorLoads::default();
        loads.force[axis] = 2e5;
        let x = fem.static_deflection(&m.buffers(), &loads, 0.0);
        let mut st = FemState {
            v: x.clone() * 0.0,
            x,
        };
        let mut s = InstanceState::default();
        for i in 0..6 {
            s.q[i] = st.x[fem.top[i]] as f32;
        }
        // 10 s: three periods; one sample every 100 steps (0.01 s).
        let chunks = 10;
        let c = gale::model::channels::index_of(channel).expect("channel");
        let mut signal = Vec::new();
        let mut out = vec![0.0f32; samples as usize * N_CHANNELS];
        for k in 0..chunks {
            let d = Dispatch {
                step0: k * samples * 100,
                n_steps: samples * 100,
                record: 1,
                n_instances: 1,
                ..Dispatch::default()
            };
            fem.step_instance(
                &m.buffers(),
                &CaseInput::default(),
                &[],
                &mut [],
                &mut s,
                &mut st,
                &d,
                &mut out,
            );
            signal.extend(out.iter().skip(c).step_by(N_CHANNELS).map(|v| *v as f64));
        }
        let f = common::crossing_frequency(&signal, 100.0 * DT, 5);
        let f_modal = modal_free_decay(axis, channel);
        eprintln!(
            "{channel}: FEM tower free decay {f:.4} Hz, six modes {f_modal:.4} Hz, Table 9-1 {published} Hz"
        );
        assert!(
            (f - published).abs() < 0.03 * published,
            "{channel}: {f} Hz against {published} Hz"
        );
        assert!(
            (f - f_modal).abs() < 2e-3 * f_modal,
            "{channel}: FEM {f} Hz against six modes {f_modal} Hz"
        );
    }
}

/// The free decay of `parked_fem_tower_swings_at_the_published_frequencies` on the six-mode
/// modal tower at its usual 0.0125 s step: frequency (Hz) of `channel` after release from the
/// static deflection q = F·φ_hub / ω² under a 200 kN hub force along `axis`.
fn modal_free_decay(axis: usize, channel: &str) -> f64 {
    let dt = 0.0125;
    let steps = 800u32;
    let structure = StructureSettings {
        gen_locked: true,
        tower_modes: 6,
        ..StructureSettings::default()
    };
    let mut m = common::model(dt, structure, AERO_NONE, steps);
    common::structural(&mut m);
    let mut loads = RotorLoads::default();
    loads.force[axis] = 2e5;
    let mut s = InstanceState::default();
    for i in 0..6 {
        s.q[i] = modal_load(&m.params, &loads, 0.0, i) / m.params.tower_modes[i].w2;
    }
    let out = common::step_alone(&m, &mut s, steps);
    let c = gale::model::channels::index_of(channel).expect("channel");
    let signal: Vec<f64> = out
        .iter()
        .skip(c)
        .step_by(N_CHANNELS)
        .map(|v| *v as f64)
        .collect();
    common::crossing_frequency(&signal, dt, 5)
}

/// Operating at 12 m/s in sheared steady wind, controller on, every correction on: 2 s of the
/// whole turbine on the FEM tower and on the six-mode modal tower at the same step (so that
/// the step is not what differs). Every channel stays within 1 % of its largest value: the
/// modal truncation error the paper reports from six modes on (Table 1). Measured: at most
/// 0.66 % (TTDspSS, whose static side-side deflection under the rotor torque the six modes
/// carry 0.6 % short) and 0.56 % (YawBrMyp).
///
/// The tower's damping is taken as 1 % of each coupled mode (`damping_basis =
/// "coupled_mode"`, the paper's setting), on a copy of the built-in turbine: with ElastoDyn's
/// meaning of the same 1 % (the built-in `tower_alone`, 0.35 % on the first modes) the start's
/// transient rings longer, and RotTorq's difference reached 1.00 % of scale.
#[test]
fn whole_turbine_on_the_fem_tower_follows_six_tower_modes() {
    let dir = tempfile::tempdir().unwrap();
    let src = concat!(env!("CARGO_MANIFEST_DIR"), "/ensembles/turbines/nrel5mw");
    common::copy_dir(std::path::Path::new(src), dir.path());
    let toml = dir.path().join("turbine.toml");
    let text = std::fs::read_to_string(&toml).unwrap();
    let coupled = text.replace(
        "damping_basis = \"tower_alone\"",
        "damping_basis = \"coupled_mode\"",
    );
    assert_ne!(
        coupled, text,
        "the built-in turbine names its damping basis"
    );
    std::fs::write(&toml, coupled).unwrap();
    let spec = |tower: &str| {
        format!(
            "name = \"fem\"\nturbine = {:?}\nwind_speeds = [12.0]\nseeds = 1\nduration_s = 2.0\ntransient_s = 0.0\ndt_s = 1e-4\ncontroller_dt_s = 0.0125\ndecimation = 125\n[model]\n{tower}\n",
            toml.display().to_string()
        )
    };
    let fem = common::run_cpu(&common::prepared(&spec("tower = \"fem\"")), true);
    let modal = common::run_cpu(
        &common::prepared(&spec("tower = \"modal\"\ntower_modes = 6")),
        true,
    );
    let a = &fem.timeseries.as_ref().expect("series")[0];
    let b = &modal.timeseries.as_ref().expect("series")[0];
    assert_eq!(a.len(), b.len());
    assert_eq!(a.len(), 160 * N_CHANNELS);
    for (c, ch) in gale::model::channels::CHANNELS.iter().enumerate() {
        let xa: Vec<f64> = a
            .iter()
            .skip(c)
            .step_by(N_CHANNELS)
            .map(|v| *v as f64)
            .collect();
        let xb: Vec<f64> = b
            .iter()
            .skip(c)
            .step_by(N_CHANNELS)
            .map(|v| *v as f64)
            .collect();
        let scale = xa.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-9);
        let diff = xa
            .iter()
            .zip(&xb)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        eprintln!(
            "{:10} FEM vs 6 modes: {:.2e} of scale",
            ch.name,
            diff / scale
        );
        assert!(
            diff <= 0.01 * scale,
            "{}: FEM and modal tower differ by {diff} ({} of scale {scale})",
            ch.name,
            diff / scale
        );
    }
}
