//! The tower's influence on the wind it stands in: CPU twin of `shaders/shared/tower.wgsl`.
//!
//! Upwind of the tower the flow is the potential flow around a circular cylinder of the local
//! diameter (a doublet in a uniform stream, as AeroDyn's `TwrPotent = 1`); downwind, where
//! potential flow does not hold because the real flow separates, the empirical wake deficit of
//! Powles (1983), as AeroDyn's `TwrShadow = 1`, with the distances scaled by the tower radius.
//! Positions are in the ground frame with the tower axis at x = y = 0, x downwind. Both are
//! continuous across x = 0 only in the limit of a vanishing deficit; no upwind rotor's blade
//! reaches x = 0.

use super::clampf;
use super::types::{Params, TowerNode};

use std::f32::consts::PI;

/// Diameter (m) and drag coefficient (-) of the tower at height `z` (m): linear between
/// nodes, the end values beyond them.
pub fn tower_section(p: &Params, tower: &[TowerNode], z: f32) -> [f32; 2] {
    let mut out = [tower[0].d, tower[0].cd];
    for i in 1..p.n_tower as usize {
        let a = tower[i - 1];
        let b = tower[i];
        if z > a.z {
            let t = ((z - a.z) / (b.z - a.z)).min(1.0);
            out = [a.d + t * (b.d - a.d), a.cd + t * (b.cd - a.cd)];
        }
    }
    out
}

/// Wind (m/s) at (x, y) (m) from the tower axis, upwind of a cylinder of `radius` (m), for an
/// undisturbed wind `u` along x: u(1 - R²(x² - y²)/r⁴) along x and -2uR²xy/r⁴ added across
/// (r² = x² + y², held at R² or more).
pub fn potential_flow(u: [f32; 3], x: f32, y: f32, radius: f32) -> [f32; 3] {
    let r2 = (x * x + y * y).max(radius * radius);
    let r4 = r2 * r2;
    let a2 = radius * radius;
    [
        u[0] * (1.0 - a2 * (x * x - y * y) / r4),
        u[1] - u[0] * 2.0 * a2 * x * y / r4,
        u[2],
    ]
}

/// Wind (m/s) at (x, y) (m) downwind of a tower of `radius` (m) and drag coefficient `cd`
/// (-): the Powles deficit u(1 - cd/√x̄ · cos²(π ȳ / (2√x̄))) inside |ȳ| ≤ √x̄, with
/// x̄ = x/R (held at 1 or more) and ȳ = y/R.
pub fn wake_deficit(u: [f32; 3], x: f32, y: f32, radius: f32, cd: f32) -> [f32; 3] {
    let xb = (x / radius).max(1.0);
    let yb = y / radius;
    let sq = xb.sqrt();
    let mut out = u;
    if yb.abs() <= sq {
        let c = (0.5 * PI * yb / sq).cos();
        out[0] = u[0] * (1.0 - cd / sq * c * c);
    }
    out
}

/// The undisturbed wind `u` (m/s) at `pos` (m) changed by the tower: potential flow where
/// x ≤ 0, the wake deficit where x > 0, nothing below the tower base. Above the tower top the
/// disturbance fades out linearly over one top diameter: a cut-off at the top would make the
/// inflow, and with it every blade load, jump as an element crosses that height (a blade
/// passing sideways at the tower-top height sees a 0.3 % step in the wind otherwise).
pub fn tower_shadow(p: &Params, tower: &[TowerNode], pos: [f32; 3], u: [f32; 3]) -> [f32; 3] {
    let sec = tower_section(p, tower, pos[2]);
    let fade = clampf((p.tower_height - pos[2]) / sec[0] + 1.0, 0.0, 1.0);
    if pos[2] < 0.0 || fade <= 0.0 {
        return u;
    }
    let radius = 0.5 * sec[0];
    let mut v = wake_deficit(u, pos[0], pos[1], radius, sec[1]);
    if pos[0] <= 0.0 {
        v = potential_flow(u, pos[0], pos[1], radius);
    }
    [
        u[0] + fade * (v[0] - u[0]),
        u[1] + fade * (v[1] - u[1]),
        u[2] + fade * (v[2] - u[2]),
    ]
}
