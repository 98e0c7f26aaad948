// Inflow from a full turbulence field. CPU twin: src/kernel/inflow.rs (same names and order).
// The wind buffer binding is declared by the stage that includes this file.

fn lerp(a: f32, b: f32, t: f32) -> f32 {
    return a + (b - a) * t;
}

struct Cell {
    i: u32,
    t: f32,
}

fn cell(x: f32, n: u32) -> Cell {
    let c = clamp(x, 0.0, f32(n - 1u));
    let i = min(u32(floor(c)), n - 2u);
    return Cell(i, c - f32(i));
}

fn wind_at(base: u32, s: u32, j: u32, i: u32, k: u32, ny: u32, nz: u32) -> f32 {
    return wind[base + ((s * nz + j) * ny + i) * 3u + k];
}

// Keep in sync with `wind_lag` in src/kernel/inflow.rs.
fn wind_lag(p: Params, wind_speed: f32) -> f32 {
    var u = wind_speed;
    if p.wind_convection > 0.0 {
        u = p.wind_convection;
    }
    if p.wind_convection < 0.0 || u <= 0.0 {
        return 0.0;
    }
    return max(-p.hub_dx / (u * p.wind_dt), 0.0);
}

fn field_wind(p: Params, base: u32, y: f32, z: f32, x_t: f32) -> vec3<f32> {
    let cy = cell((y - p.wind_y0) / p.wind_dy, p.wind_ny);
    let cz = cell((z - p.wind_z0) / p.wind_dz, p.wind_nz);
    let ct = cell(x_t, p.wind_slices);
    let ny = p.wind_ny;
    let nz = p.wind_nz;
    var out = vec3<f32>(0.0, 0.0, 0.0);
    for (var k = 0u; k < 3u; k++) {
        let a0 = lerp(wind_at(base, ct.i, cz.i, cy.i, k, ny, nz), wind_at(base, ct.i, cz.i, cy.i + 1u, k, ny, nz), cy.t);
        let a1 = lerp(wind_at(base, ct.i, cz.i + 1u, cy.i, k, ny, nz), wind_at(base, ct.i, cz.i + 1u, cy.i + 1u, k, ny, nz), cy.t);
        let b0 = lerp(wind_at(base, ct.i + 1u, cz.i, cy.i, k, ny, nz), wind_at(base, ct.i + 1u, cz.i, cy.i + 1u, k, ny, nz), cy.t);
        let b1 = lerp(wind_at(base, ct.i + 1u, cz.i + 1u, cy.i, k, ny, nz), wind_at(base, ct.i + 1u, cz.i + 1u, cy.i + 1u, k, ny, nz), cy.t);
        out[k] = lerp(lerp(a0, a1, cz.t), lerp(b0, b1, cz.t), ct.t);
    }
    return out;
}
