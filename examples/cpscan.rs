use gale::model::{StepSettings, build};
use gale::turbine::Turbine;
fn main() {
    let t = Turbine::nrel5mw();
    let m = build(
        &t,
        &StepSettings {
            dt: 0.01,
            controller_dt: 0.01,
            decimation: 1,
            chunk_samples: 1,
        },
    )
    .unwrap();
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    for ch in args.chunks(2) {
        let c = gale::aero::rotor_coefficients(&m, ch[0], ch[1].to_radians(), 11.4);
        println!("{} {} {:.6} {:.6}", ch[0], ch[1], c.cp, c.ct);
    }
}
