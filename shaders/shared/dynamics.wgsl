// Equations of motion of the coupled turbine at one state.
// CPU twin: src/kernel/dynamics.rs (same names and order; the model is described there).

const N_STATE: u32 = 16u;

struct Evaluation {
    dy: array<f32, 16>,
    loads: RotorLoads,
    drag: vec4<f32>,
    acc: array<f32, 8>,
    top_disp: vec3<f32>,
    shaft_torque: f32,
    spin_moment: f32,
    hub_acc: vec3<f32>,
    nacelle_acc: vec3<f32>,
}

fn pack(s: InstanceState) -> array<f32, 16> {
    var y = array<f32, 16>();
    y[0] = s.azimuth;
    y[1] = s.omega;
    y[2] = s.torsion;
    y[3] = s.torsion_rate;
    for (var i = 0u; i < MAX_TOWER_MODES; i++) {
        y[4u + i] = s.q[i];
        y[4u + MAX_TOWER_MODES + i] = s.qd[i];
    }
    return y;
}

fn unpack(y: array<f32, 16>, s_in: InstanceState) -> InstanceState {
    var s = s_in;
    s.azimuth = y[0];
    s.omega = y[1];
    s.torsion = y[2];
    s.torsion_rate = y[3];
    for (var i = 0u; i < MAX_TOWER_MODES; i++) {
        s.q[i] = y[4u + i];
        s.qd[i] = y[4u + MAX_TOWER_MODES + i];
    }
    return s;
}

fn shaft_axis(p: Params) -> vec3<f32> {
    return vec3<f32>(cos(p.tilt), 0.0, -sin(p.tilt));
}

fn rot(p: Params, i: u32) -> vec3<f32> {
    let m = p.tower_modes[i];
    return vec3<f32>(m.rx, m.ry, m.rz);
}

fn trans(p: Params, i: u32) -> vec3<f32> {
    let m = p.tower_modes[i];
    return vec3<f32>(m.ux, m.uy, m.uz);
}

fn modal_load(p: Params, loads: RotorLoads, drag: f32, i: u32) -> f32 {
    let rh = vec3<f32>(p.hub_dx, 0.0, p.hub_dz);
    let g = cross3(rot(p, i), rh);
    let a = trans(p, i);
    let hub_shape = vec3<f32>(a.x + g.x, a.y + g.y, a.z + g.z);
    return dot3(loads.force, hub_shape) + dot3(loads.moment, rot(p, i)) + drag + p.tower_modes[i].gravity;
}

fn evaluate(p: Params, wind_speed: f32, wbase: u32, abase: u32, y: array<f32, 16>, pitch: f32, gen_tq: f32, x_t: f32, stage: u32) -> Evaluation {
    let nt = p.n_tower_modes;
    let rh = vec3<f32>(p.hub_dx, 0.0, p.hub_dz);
    let e = shaft_axis(p);
    var u = vec3<f32>(0.0, 0.0, 0.0);
    var th = vec3<f32>(0.0, 0.0, 0.0);
    var ud = vec3<f32>(0.0, 0.0, 0.0);
    var thd = vec3<f32>(0.0, 0.0, 0.0);
    for (var i = 0u; i < nt; i++) {
        let q = y[4u + i];
        let qd = y[4u + MAX_TOWER_MODES + i];
        let a = trans(p, i);
        let r = rot(p, i);
        for (var k = 0u; k < 3u; k++) {
            u[k] += q * a[k];
            th[k] += q * r[k];
            ud[k] += qd * a[k];
            thd[k] += qd * r[k];
        }
    }
    let tr = cross3(th, rh);
    let trd = cross3(thd, rh);
    let inp = RotorInput(
        wind_speed,
        x_t,
        y[1],
        y[0],
        pitch,
        vec3<f32>(u.x + tr.x, u.y + tr.y, u.z + tr.z),
        vec3<f32>(ud.x + trd.x, ud.y + trd.y, ud.z + trd.z),
        thd,
        stage,
        p.dt,
    );
    let loads = rotor_loads(p, wbase, abase, inp);
    var td = TowerDrag(vec4<f32>(0.0, 0.0, 0.0, 0.0), array<f32, 6>());
    if (p.aero_flags & AERO_TOWER_DRAG) != 0u {
        td = tower_drag(p, wbase, x_t, wind_speed);
    }
    let torsion = p.drivetrain == DRIVETRAIN_TORSION;
    let q_aero = dot3(loads.moment, e);
    let tors_rate = y[3];
    var shaft = p.dt_stiffness * y[2] + p.dt_damping * tors_rate;
    var f = array<f32, 8>();
    for (var i = 0u; i < nt; i++) {
        let md = p.tower_modes[i];
        f[i] = modal_load(p, loads, td.modal[i], i)
            - md.c * y[4u + MAX_TOWER_MODES + i]
            - md.w2 * y[4u + i];
    }
    let n_dof = p.n_dof;
    let rotor_free = n_dof > nt;
    if rotor_free {
        if torsion {
            f[nt] = q_aero - shaft;
            if n_dof > nt + 1u {
                f[nt + 1u] = shaft - p.gear_ratio * gen_tq;
            }
        } else {
            f[nt] = q_aero - p.gear_ratio * gen_tq;
        }
    }
    var acc = array<f32, 8>();
    for (var r = 0u; r < n_dof; r++) {
        var sum = 0.0;
        for (var c = 0u; c < n_dof; c++) {
            sum += p.minv[r * MAX_DOF + c] * f[c];
        }
        acc[r] = sum;
    }
    var dy = array<f32, 16>();
    dy[0] = y[1];
    if rotor_free {
        dy[1] = acc[nt];
    }
    var gen_rel = dy[1];
    if torsion {
        dy[2] = tors_rate;
        gen_rel = 0.0;
        if n_dof > nt + 1u {
            gen_rel = acc[nt + 1u];
        }
        dy[3] = dy[1] - gen_rel;
    }
    for (var i = 0u; i < nt; i++) {
        dy[4u + i] = y[4u + MAX_TOWER_MODES + i];
        dy[4u + MAX_TOWER_MODES + i] = acc[i];
    }
    var roll_acc = 0.0;
    for (var i = 0u; i < nt; i++) {
        roll_acc += acc[i] * dot3(rot(p, i), e);
    }
    let gen_acc = p.gear_ratio * gen_rel + roll_acc;
    let spin = p.inertia_rotor * (dy[1] + roll_acc) + p.inertia_gen * gen_acc;
    if !torsion {
        shaft = q_aero - p.inertia_rotor * (dy[1] + roll_acc);
    }
    var hub_acc = vec3<f32>(0.0, 0.0, 0.0);
    var nacelle_acc = vec3<f32>(0.0, 0.0, 0.0);
    for (var i = 0u; i < nt; i++) {
        let r = rot(p, i);
        let g = cross3(r, rh);
        let a = trans(p, i);
        for (var k = 0u; k < 3u; k++) {
            hub_acc[k] += acc[i] * (a[k] + g[k]);
            nacelle_acc[k] += acc[i] * r[k];
        }
    }
    return Evaluation(dy, loads, td.loads, acc, u, shaft, spin, hub_acc, nacelle_acc);
}

fn blade_root_moments(p: Params, ev: Evaluation, y: array<f32, 16>, b: u32) -> vec2<f32> {
    let psi = y[0] + 2.0 * PI * f32(b) / f32(p.n_blades);
    let fr = blade_frame(p, psi);
    let e = shaft_axis(p);
    let om = y[1];
    let alpha = vec3<f32>(
        ev.nacelle_acc.x + ev.dy[1] * e.x,
        ev.nacelle_acc.y + ev.dy[1] * e.y,
        ev.nacelle_acc.z + ev.dy[1] * e.z,
    );
    let ae = cross3(alpha, fr.eb);
    let cb = cos(p.precone);
    var f = vec3<f32>(0.0, 0.0, 0.0);
    for (var k = 0u; k < 3u; k++) {
        f[k] = -(p.blade_s1 * ev.hub_acc[k] + p.blade_srs * ae[k]
            - om * om * p.blade_srs * cb * fr.d[k]);
    }
    f.z -= p.blade_s1 * p.gravity;
    let m = cross3(fr.eb, f);
    return vec2<f32>(ev.loads.root_mxc[b] + dot3(m, fr.nrm), ev.loads.root_myc[b] - dot3(m, fr.t));
}

fn yaw_bearing_moments(p: Params, ev: Evaluation) -> vec2<f32> {
    let e = shaft_axis(p);
    let rh = vec3<f32>(p.hub_dx, 0.0, p.hub_dz);
    let ma = cross3(rh, ev.loads.force);
    var mx = ma.x + ev.loads.moment.x - ev.spin_moment * e.x;
    var my = ma.y + ev.loads.moment.y + p.rna_cm_x * p.rna_mass * p.gravity;
    for (var i = 0u; i < p.n_tower_modes; i++) {
        mx -= p.tower_modes[i].top_mx * ev.acc[i];
        my -= p.tower_modes[i].top_my * ev.acc[i];
    }
    return vec2<f32>(mx, my);
}

fn tower_base_moments(p: Params, ev: Evaluation, y: array<f32, 16>) -> vec2<f32> {
    let e = shaft_axis(p);
    var th = vec3<f32>(0.0, 0.0, 0.0);
    for (var i = 0u; i < p.n_tower_modes; i++) {
        let r = rot(p, i);
        for (var k = 0u; k < 3u; k++) {
            th[k] += y[4u + i] * r[k];
        }
    }
    let rh = vec3<f32>(p.hub_dx, 0.0, p.hub_dz);
    let rc = vec3<f32>(p.rna_cm_x, 0.0, p.rna_cm_z);
    let dh = cross3(th, rh);
    let dc = cross3(th, rc);
    let hub = vec3<f32>(
        ev.top_disp.x + rh.x + dh.x,
        ev.top_disp.y + rh.y + dh.y,
        p.top_height + rh.z + dh.z,
    );
    let ma = cross3(hub, ev.loads.force);
    let w = p.rna_mass * p.gravity;
    let cx = ev.top_disp.x + rc.x + dc.x;
    let cy = ev.top_disp.y + rc.y + dc.y;
    var mx = ma.x + ev.loads.moment.x + ev.drag.z - cy * w - ev.spin_moment * e.x;
    var my = ma.y + ev.loads.moment.y + ev.drag.w + cx * w;
    for (var i = 0u; i < p.n_tower_modes; i++) {
        mx -= p.tower_modes[i].base_mx * ev.acc[i];
        my -= p.tower_modes[i].base_my * ev.acc[i];
    }
    return vec2<f32>(mx, my);
}
