use gale::kernel::bem::{ElementInflow, induction, residual, solve_element};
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
    let p = m.params;
    let el = m.elements.last().unwrap();
    let inflow = ElementInflow {
        vx: 5.0,
        vy: 9.0f32 * std::f32::consts::PI / 30.0 * el.r,
        theta: el.twist + 2f32.to_radians(),
    };
    let sol = solve_element(el, &m.polars, 1.5, p.r_tip, p.r_hub, p.rho, &inflow);
    println!("solver phi {} res {}", sol.phi, sol.ind.residual);
    for k in 0..30 {
        let phi = 0.043805f32 + k as f32 * 0.000001;
        let ind = induction(el, &m.polars, 1.5, p.r_tip, p.r_hub, &inflow, phi);
        println!(
            "{phi:.7} res {:.4e} a {:.6} ap {:.6} cn {:.6}",
            ind.residual, ind.a, ind.ap, ind.cn
        );
    }
    for phi in [1e-4f32] {
        println!(
            "f({phi}) = {:.4e}",
            residual(el, &m.polars, 1.5, p.r_tip, p.r_hub, &inflow, phi)
        );
    }
    for i in 0..0u32 {
        let phi = 0.02 + i as f32 * 0.002;
        let ind = induction(el, &m.polars, 1.5, p.r_tip, p.r_hub, &inflow, phi);
        println!(
            "{phi:.4} {:.5e} a {:.4} ",
            residual(el, &m.polars, 1.5, p.r_tip, p.r_hub, &inflow, phi),
            ind.a
        );
    }
}
#[allow(dead_code)]
fn unused() {}
