//! Inflow from a full turbulence field: CPU twin of `shaders/shared/inflow.wgsl`.
//!
//! The wind buffer holds, per instance, `wind_slices` time slices of the field's y-z grid
//! (u, v, w per point, index ((slice · nz + iz) · ny + iy) · 3 + k). Taylor's frozen turbulence
//! with the rotor at x = 0: the field slice at time t is what the rotor plane sees at time t.
//! Sampling is trilinear in (time, height, lateral position), clamped at the grid's edges.

use super::clampf;
use super::types::Params;

fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a + (b - a) * t
}

/// Index and fraction of `x` on a grid of `n` ≥ 2 points, clamped as WGSL's `clamp` does.
fn cell(x: f32, n: u32) -> (u32, f32) {
    let c = clampf(x, 0.0, (n - 1) as f32);
    // c ≥ 0 (NaN clamps to 0), where truncation is the shader's floor, without a libm call.
    let i = (c as u32).min(n - 2);
    (i, c - i as f32)
}

/// Field slices by which the rotor's field time leads that of the tower's axis (x = 0) for a
/// case of hub-height wind speed `wind_speed` (m/s): the rotor centre's distance upwind
/// (`-hub_dx`) over the speed at which the field passes (`wind_convection`, or the case's
/// wind speed where that is 0; none where it is negative), as InflowWind's full fields.
pub fn wind_lag(p: &Params, wind_speed: f32) -> f32 {
    let u = if p.wind_convection > 0.0 {
        p.wind_convection
    } else {
        wind_speed
    };
    if p.wind_convection < 0.0 || u <= 0.0 {
        return 0.0;
    }
    (-p.hub_dx / (u * p.wind_dt)).max(0.0)
}

/// Wind (u, v, w) (m/s) at lateral position `y` (m), height `z` (m) and field time `x_t`
/// counted in slices from the buffer's first slice; `wind` is this instance's part of the
/// buffer.
pub fn field_wind(p: &Params, wind: &[f32], y: f32, z: f32, x_t: f32) -> [f32; 3] {
    let (iy, ty) = cell((y - p.wind_y0) / p.wind_dy, p.wind_ny);
    let (iz, tz) = cell((z - p.wind_z0) / p.wind_dz, p.wind_nz);
    let (it, tt) = cell(x_t, p.wind_slices);
    let ny = p.wind_ny as usize;
    let nz = p.wind_nz as usize;
    // The eight corners' values lie in one window of the buffer: `row` apart in height,
    // `plane` apart in time (one bounds check instead of 24).
    let (row, plane) = (3 * ny, 3 * ny * nz);
    let base = ((it as usize * nz + iz as usize) * ny + iy as usize) * 3;
    let win = &wind[base..base + plane + row + 6];
    let mut out = [0.0f32; 3];
    for k in 0..3 {
        let a0 = lerp(win[k], win[3 + k], ty);
        let a1 = lerp(win[row + k], win[row + 3 + k], ty);
        let b0 = lerp(win[plane + k], win[plane + 3 + k], ty);
        let b1 = lerp(win[plane + row + k], win[plane + row + 3 + k], ty);
        out[k] = lerp(lerp(a0, a1, tz), lerp(b0, b1, tz), tt);
    }
    out
}
