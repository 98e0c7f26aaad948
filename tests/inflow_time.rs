//! The field time of a TurbSim file, as OpenFAST's InflowWind takes it: the frozen field passes
//! along x at the file's mean hub-height speed U, a point at x (downwind) sees field time
//! t − x / U, and a field that is not periodic (format ID 7) starts with the whole grid upwind
//! of the tower, half its width ahead (InflowWind_IO.f90: `InitXPosition = YHWid` unless the
//! file is periodic; IfW_FlowField.f90: `TimeShifted = Time + (InitXPosition − PosX) / MeanWS`).
//! A uniform field whose u steps up at one field time shows when each point sees it.
mod common;
use gale::kernel::types::N_CHANNELS;
use gale::model::channels::index_of;
use gale::wind::bts::Bts;

/// Field time of the step in u (s), from 12 to 14 m/s over one field step.
const STEP_AT: f64 = 20.0;

/// A uniform 15 × 15 field over 145 m, 0.05 s, 40 s: u = 12 m/s, then 14 m/s from `STEP_AT`.
fn step_field(id: i16) -> Bts {
    let (ny, nz, nt) = (15, 15, 801);
    let dt = 0.05f32;
    let raw = |it: usize| {
        if it as f64 * dt as f64 >= STEP_AT {
            14000i16
        } else {
            12000
        }
    };
    Bts {
        id,
        nz,
        ny,
        n_tower: 0,
        nt,
        dz: 145.0 / 14.0,
        dy: 145.0 / 14.0,
        dt,
        u_hub: 12.0,
        z_hub: 90.0,
        z_bottom: 17.5,
        slope: [1000.0; 3],
        offset: [0.0; 3],
        description: "inflow_time test field".into(),
        grid: (0..nt)
            .flat_map(|it| (0..nz * ny).flat_map(move |_| [raw(it), 0, 0]))
            .collect(),
        tower: Vec::new(),
    }
}

/// gale's `Wind1VelX` and `RtAeroFxh` over 30 s of the NREL 5-MW (rigid, so that only the
/// wind moves the loads) in the field of format `id`, sampled every 0.0125 s.
fn run(id: i16) -> (Vec<f64>, Vec<f64>) {
    let dir = std::env::temp_dir().join(format!("gale-inflow-time-{id}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("step.bts"), step_field(id).to_bytes()).unwrap();
    let spec = r#"
name = "inflow time"
wind_speeds = [12.0]
duration_s = 30.0
transient_s = 0.0
dt_s = 0.0125
decimation = 1
[turbulence]
bts = "step.bts"
[model]
tower = "rigid"
blades = "rigid"
drivetrain = "rigid"
[aero]
dynamic_wake = false
tower_shadow = false
shear = "none"
"#;
    // `shear = "none"`: the element states start in the steady inflow of the mean wind with
    // the spec's profile (`model::initial::initial_aero`), and this field is uniform. With the
    // default power law they start 1 % off in thrust, Beddoes–Leishman's lags settle in 0.2 s
    // and the kick sets the pitch loop swinging (±11 kN of thrust at 0.07 Hz).
    let path = dir.join("spec.toml");
    std::fs::write(&path, spec).unwrap();
    let s = gale::ensemble::Spec::read(&path).unwrap();
    let prep = gale::ensemble::prepare(&s, path.to_str().unwrap()).unwrap();
    let out = common::run_cpu(&prep, true);
    let x = &out.timeseries.unwrap()[0];
    let col = |name: &str| {
        let c = index_of(name).unwrap();
        x.iter()
            .skip(c)
            .step_by(N_CHANNELS)
            .map(|v| *v as f64)
            .collect::<Vec<f64>>()
    };
    std::fs::remove_dir_all(&dir).ok();
    (col("Wind1VelX"), col("RtAeroFxh"))
}

/// The first sample time (s, sample k at k · 0.0125 s) at which `x` has risen by `by` over its
/// first value.
fn first_rise(x: &[f64], by: f64) -> f64 {
    let k = x.iter().position(|v| *v > x[0] + by).expect("a rise");
    k as f64 * 0.0125
}

/// Wind1VelX, on the tower's axis, sees the step at STEP_AT − 72.5 m / 12 m/s (the half grid
/// width ahead) in the file that is not periodic, at STEP_AT in the periodic one; the rotor,
/// 5.0 m upwind (OverHang · cos tilt), 5.0 / 12 = 0.418 s earlier still. Bounds: one field step
/// (0.05 s) on the axis (the step is spread over one field step by the linear interpolation);
/// 0.1 s on the rotor (its thrust starts to rise as the ramp reaches it).
#[test]
fn turbsim_fields_arrive_when_inflowwind_says() {
    let lead = 5.0191 * 5f64.to_radians().cos() / 12.0;
    for (id, ahead) in [(7i16, 72.5 / 12.0), (8, 0.0)] {
        let (wind, thrust) = run(id);
        let axis = first_rise(&wind, 0.01);
        let rotor = first_rise(&thrust, 1000.0);
        let want = STEP_AT - ahead;
        eprintln!(
            "ID {id}: Wind1VelX rises at {axis:.4} s (InflowWind {:.4} s), the thrust at {rotor:.4} s (rotor centre {:.4} s)",
            want - 0.05,
            want - 0.05 - lead
        );
        assert!(
            (axis - (want - 0.05)).abs() <= 0.05,
            "ID {id}: axis at {axis} s"
        );
        assert!(
            (rotor - (want - 0.05 - lead)).abs() <= 0.1,
            "ID {id}: rotor at {rotor} s"
        );
    }
}
