// The tower's influence on the wind. CPU twin: src/kernel/tower.rs (same names and order).
// Needs module-scope `tower: array<TowerNode>`.

fn tower_section(p: Params, z: f32) -> vec2<f32> {
    var out = vec2<f32>(tower[0].d, tower[0].cd);
    for (var i = 1u; i < p.n_tower; i++) {
        let a = tower[i - 1u];
        let b = tower[i];
        if z > a.z {
            let t = min((z - a.z) / (b.z - a.z), 1.0);
            out = vec2<f32>(a.d + t * (b.d - a.d), a.cd + t * (b.cd - a.cd));
        }
    }
    return out;
}

fn potential_flow(u: vec3<f32>, x: f32, y: f32, radius: f32) -> vec3<f32> {
    let r2 = max(x * x + y * y, radius * radius);
    let r4 = r2 * r2;
    let a2 = radius * radius;
    return vec3<f32>(
        u.x * (1.0 - a2 * (x * x - y * y) / r4),
        u.y - u.x * 2.0 * a2 * x * y / r4,
        u.z,
    );
}

fn wake_deficit(u: vec3<f32>, x: f32, y: f32, radius: f32, cd: f32) -> vec3<f32> {
    let xb = max(x / radius, 1.0);
    let yb = y / radius;
    let sq = sqrt(xb);
    var out = u;
    if abs(yb) <= sq {
        let c = cos(0.5 * PI * yb / sq);
        out.x = u.x * (1.0 - cd / sq * c * c);
    }
    return out;
}

fn tower_shadow(p: Params, pos: vec3<f32>, u: vec3<f32>) -> vec3<f32> {
    let sec = tower_section(p, pos.z);
    let fade = clamp((p.tower_height - pos.z) / sec.x + 1.0, 0.0, 1.0);
    if pos.z < 0.0 || fade <= 0.0 {
        return u;
    }
    let radius = 0.5 * sec.x;
    var v = wake_deficit(u, pos.x, pos.y, radius, sec.y);
    if pos.x <= 0.0 {
        v = potential_flow(u, pos.x, pos.y, radius);
    }
    return vec3<f32>(
        u.x + fade * (v.x - u.x),
        u.y + fade * (v.y - u.y),
        u.z + fade * (v.z - u.z),
    );
}
