// Equations of motion of the coupled turbine at one state.
// CPU twin: src/kernel/dynamics.rs (same names and order; the model is described there).

const N_STATE: u32 = 34u;
const BQ: u32 = 16u;
const BQD: u32 = 25u;

struct Evaluation {
    dy: array<f32, 34>,
    loads: RotorLoads,
    drag: vec4<f32>,
    acc: array<f32, 8>,
    top_disp: vec3<f32>,
    shaft_torque: f32,
    spin_moment: f32,
    hub_acc: vec3<f32>,
    nacelle_acc: vec3<f32>,
    blade_acc: array<f32, 9>,
    flex_force: vec3<f32>,
    flex_moment: vec3<f32>,
    pitch: f32,
}

struct Coupling {
    b: array<array<f32, 9>, 8>,
    db: array<array<f32, 9>, 8>,
}

struct Solved {
    acc: array<f32, 8>,
    accb: array<f32, 9>,
}

struct Forces {
    loads: RotorLoads,
    drag: vec4<f32>,
    f: array<f32, 8>,
    fb: array<f32, 9>,
    c: Coupling,
    spin: vec2<f32>,
    top_disp: vec3<f32>,
    shaft: f32,
    q_aero: f32,
}

fn pack(s: InstanceState) -> array<f32, 34> {
    var y = array<f32, 34>();
    y[0] = s.azimuth;
    y[1] = s.omega;
    y[2] = s.torsion;
    y[3] = s.torsion_rate;
    for (var i = 0u; i < MAX_TOWER_MODES; i++) {
        y[4u + i] = s.q[i];
        y[4u + MAX_TOWER_MODES + i] = s.qd[i];
    }
    for (var k = 0u; k < N_BLADE_DOF; k++) {
        y[BQ + k] = s.bq[k];
        y[BQD + k] = s.bqd[k];
    }
    return y;
}

fn unpack(y: array<f32, 34>, s_in: InstanceState) -> InstanceState {
    var s = s_in;
    s.azimuth = y[0];
    s.omega = y[1];
    s.torsion = y[2];
    s.torsion_rate = y[3];
    for (var i = 0u; i < MAX_TOWER_MODES; i++) {
        s.q[i] = y[4u + i];
        s.qd[i] = y[4u + MAX_TOWER_MODES + i];
    }
    for (var k = 0u; k < N_BLADE_DOF; k++) {
        s.bq[k] = y[BQ + k];
        s.bqd[k] = y[BQD + k];
    }
    return s;
}

fn shaft_axis(p: Params) -> vec3<f32> {
    return vec3<f32>(cos(p.tilt), 0.0, -sin(p.tilt));
}

// The rotor's force on the low-speed shaft along the shaft axis, positive downwind (N):
// ElastoDyn's RotThrust. Rust twin: kernel::dynamics::shaft_thrust.
fn shaft_thrust(p: Params, ev: Evaluation) -> f32 {
    let e = shaft_axis(p);
    let g = vec3<f32>(0.0, 0.0, -p.gravity);
    var f = ev.loads.thrust + dot3(ev.flex_force, e);
    for (var k = 0u; k < 3u; k++) {
        f += p.rotor_mass * (g[k] - ev.hub_acc[k]) * e[k];
    }
    return f;
}

fn rot(p: Params, i: u32) -> vec3<f32> {
    let m = p.tower_modes[i];
    return vec3<f32>(m.rx, m.ry, m.rz);
}

fn trans(p: Params, i: u32) -> vec3<f32> {
    let m = p.tower_modes[i];
    return vec3<f32>(m.ux, m.uy, m.uz);
}

fn blade_dof(p: Params) -> u32 {
    if p.n_blade_modes > 0u {
        return p.n_blades * MAX_BLADE_MODES;
    }
    return 0u;
}

fn hub_shape(p: Params, i: u32) -> vec3<f32> {
    let rh = vec3<f32>(p.hub_dx, 0.0, p.hub_dz);
    let g = cross3(rot(p, i), rh);
    let a = trans(p, i);
    return vec3<f32>(a.x + g.x, a.y + g.y, a.z + g.z);
}

fn mode_vectors(p: Params, ax: array<vec3<f32>, 2>, j: u32) -> array<vec3<f32>, 3> {
    let md = p.blade_modes[j];
    var v = array<vec3<f32>, 3>();
    for (var k = 0u; k < 3u; k++) {
        v[0][k] = md.ax * ax[0][k] + md.ay * ax[1][k];
        v[1][k] = md.bx * ax[0][k] + md.by * ax[1][k];
        v[2][k] = md.sx * ax[0][k] + md.sy * ax[1][k];
    }
    return v;
}

fn axes_derivative(p: Params, fr: BladeFrame, cp: f32, sp: f32) -> array<vec3<f32>, 2> {
    let sb = sin(p.precone);
    var out = array<vec3<f32>, 2>();
    for (var k = 0u; k < 3u; k++) {
        out[0][k] = cp * sb * fr.t[k] - sp * fr.d[k];
        out[1][k] = -cp * fr.d[k] - sp * sb * fr.t[k];
    }
    return out;
}

fn coupling(p: Params, azimuth: f32, pitch: f32) -> Coupling {
    var c = Coupling(array<array<f32, 9>, 8>(), array<array<f32, 9>, 8>());
    let nt = p.n_tower_modes;
    let nbm = p.n_blade_modes;
    let cp = cos(pitch);
    let sp = sin(pitch);
    let cb = cos(p.precone);
    let rotor_free = p.n_dof > nt;
    for (var b = 0u; b < p.n_blades; b++) {
        let psi = azimuth + 2.0 * PI * f32(b) / f32(p.n_blades);
        let fr = blade_frame(p, psi);
        let ax = blade_axes(fr, cp, sp);
        let dax = axes_derivative(p, fr, cp, sp);
        let deb = vec3<f32>(cb * fr.t.x, cb * fr.t.y, cb * fr.t.z);
        for (var j = 0u; j < nbm; j++) {
            let k = b * MAX_BLADE_MODES + j;
            let v = mode_vectors(p, ax, j);
            let dv = mode_vectors(p, dax, j);
            for (var i = 0u; i < nt; i++) {
                let a = hub_shape(p, i);
                let re = cross3(rot(p, i), fr.eb);
                let rde = cross3(rot(p, i), deb);
                c.b[i][k] = dot3(a, v[0]) + dot3(re, v[1]);
                c.db[i][k] = dot3(a, dv[0]) + dot3(rde, v[1]) + dot3(re, dv[1]);
            }
            if rotor_free {
                c.b[nt][k] = cb * dot3(fr.t, v[1]);
            }
        }
    }
    return c;
}

fn solve(p: Params, c: Coupling, n: u32, nbd: u32, rotor: u32, rotor_inertia: f32, fa: array<f32, 8>, fb: array<f32, 9>) -> Solved {
    var l = array<f32, 64>();
    var rhs = array<f32, 8>();
    for (var r = 0u; r < n; r++) {
        var sum = fa[r];
        for (var k = 0u; k < nbd; k++) {
            sum -= c.b[r][k] * fb[k];
        }
        rhs[r] = sum;
        for (var col = 0u; col < n; col++) {
            var m = p.mass0[r * MAX_DOF + col];
            for (var k = 0u; k < nbd; k++) {
                m -= c.b[r][k] * c.b[col][k];
            }
            if r == rotor && col == rotor {
                m += rotor_inertia;
            }
            l[r * MAX_DOF + col] = m;
        }
    }
    for (var j = 0u; j < n; j++) {
        var d = l[j * MAX_DOF + j];
        for (var k = 0u; k < j; k++) {
            d -= l[j * MAX_DOF + k] * l[j * MAX_DOF + k];
        }
        let djj = sqrt(max(d, 1e-30));
        l[j * MAX_DOF + j] = djj;
        for (var i = j + 1u; i < n; i++) {
            var v = l[i * MAX_DOF + j];
            for (var k = 0u; k < j; k++) {
                v -= l[i * MAX_DOF + k] * l[j * MAX_DOF + k];
            }
            l[i * MAX_DOF + j] = v / djj;
        }
    }
    var z = array<f32, 8>();
    for (var i = 0u; i < n; i++) {
        var v = rhs[i];
        for (var k = 0u; k < i; k++) {
            v -= l[i * MAX_DOF + k] * z[k];
        }
        z[i] = v / l[i * MAX_DOF + i];
    }
    var acc = array<f32, 8>();
    for (var ii = 0u; ii < n; ii++) {
        let i = n - 1u - ii;
        var v = z[i];
        for (var k = i + 1u; k < n; k++) {
            v -= l[k * MAX_DOF + i] * acc[k];
        }
        acc[i] = v / l[i * MAX_DOF + i];
    }
    var accb = array<f32, 9>();
    for (var k = 0u; k < nbd; k++) {
        var v = fb[k];
        for (var r = 0u; r < n; r++) {
            v -= c.b[r][k] * acc[r];
        }
        accb[k] = v;
    }
    return Solved(acc, accb);
}

fn modal_load(p: Params, loads: RotorLoads, drag: f32, i: u32) -> f32 {
    return dot3(loads.force, hub_shape(p, i)) + dot3(loads.moment, rot(p, i)) + drag + p.tower_modes[i].gravity;
}

fn blade_mode_load(p: Params, fr: BladeFrame, ax: array<vec3<f32>, 2>, om: f32, q: array<f32, 3>, qd: array<f32, 3>, j: u32) -> f32 {
    let md = p.blade_modes[j];
    let v = mode_vectors(p, ax, j);
    var f = om * om * cos(p.precone) * dot3(fr.d, v[1]) - p.gravity * v[0].z;
    f -= md.w2 * q[j] + md.c * qd[j];
    for (var l = 0u; l < p.n_blade_modes; l++) {
        f -= om * om * md.kc[l] * q[l];
    }
    return f;
}

fn spin_inertia(p: Params, y: array<f32, 34>, pitch: f32) -> vec2<f32> {
    let nbm = p.n_blade_modes;
    let cb = cos(p.precone);
    let cp = cos(pitch);
    let sp = sin(pitch);
    var g = 0.0;
    var gd = 0.0;
    for (var b = 0u; b < p.n_blades; b++) {
        let psi = y[0] + 2.0 * PI * f32(b) / f32(p.n_blades);
        let fr = blade_frame(p, psi);
        let ax = blade_axes(fr, cp, sp);
        for (var j = 0u; j < nbm; j++) {
            let k = b * MAX_BLADE_MODES + j;
            let v = mode_vectors(p, ax, j);
            let c = cb * dot3(fr.d, v[1]);
            g += c * y[BQ + k];
            gd += c * y[BQD + k];
            for (var l = 0u; l < nbm; l++) {
                let kc = p.blade_modes[j].kc[l];
                let ql = y[BQ + b * MAX_BLADE_MODES + l];
                let qdl = y[BQD + b * MAX_BLADE_MODES + l];
                g -= 0.5 * y[BQ + k] * kc * ql;
                gd -= y[BQ + k] * kc * qdl;
            }
        }
    }
    return vec2<f32>(g, gd);
}

fn evaluate(p: Params, wind_speed: f32, wbase: u32, inst: u32, y: array<f32, 34>, pitch: f32, gen_tq: f32, x_t: f32, stage: u32) -> Evaluation {
    let fo = forces(p, wind_speed, wbase, inst, y, pitch, gen_tq, x_t, stage);
    let sol = solve(p, fo.c, p.n_dof, blade_dof(p), p.n_tower_modes, 2.0 * fo.spin.x, fo.f, fo.fb);
    return finish(p, y, fo, sol, pitch);
}

fn forces(p: Params, wind_speed: f32, wbase: u32, inst: u32, y: array<f32, 34>, pitch: f32, gen_tq: f32, x_t: f32, stage: u32) -> Forces {
    let nt = p.n_tower_modes;
    let nbm = p.n_blade_modes;
    let nbd = blade_dof(p);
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
    var bq = array<f32, 9>();
    var bqd = array<f32, 9>();
    for (var k = 0u; k < N_BLADE_DOF; k++) {
        bq[k] = y[BQ + k];
        bqd[k] = y[BQD + k];
    }
    // `x_t` is the field time of the tower's axis; the rotor, upwind, sees the field ahead.
    let inp = RotorInput(
        wind_speed,
        x_t + wind_lag(p, wind_speed),
        y[1],
        y[0],
        pitch,
        vec3<f32>(u.x + tr.x, u.y + tr.y, u.z + tr.z),
        vec3<f32>(ud.x + trd.x, ud.y + trd.y, ud.z + trd.z),
        thd,
        bq,
        bqd,
        stage,
        p.dt,
    );
    let loads = rotor_loads(p, wbase, inst, inp);
    var td = TowerDrag(vec4<f32>(0.0, 0.0, 0.0, 0.0), array<f32, 6>());
    if (p.aero_flags & AERO_TOWER_DRAG) != 0u {
        var qd = array<f32, 6>();
        for (var k = 0u; k < MAX_TOWER_MODES; k++) {
            qd[k] = y[4u + MAX_TOWER_MODES + k];
        }
        td = tower_drag(p, wbase, x_t, wind_speed, qd);
    }
    let torsion = p.drivetrain == DRIVETRAIN_TORSION;
    let q_aero = dot3(loads.moment, e);
    let tors_rate = y[3];
    let shaft = p.dt_stiffness * y[2] + p.dt_damping * tors_rate;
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
                f[nt + 1u] = shaft - p.gear_ratio * gen_tq / p.gear_eff;
            }
        } else {
            f[nt] = q_aero - p.gear_ratio * gen_tq / p.gear_eff;
        }
    }
    let om = y[1];
    let c = coupling(p, y[0], pitch);
    let cp = cos(pitch);
    let sp = sin(pitch);
    var fb = array<f32, 9>();
    for (var b = 0u; b < p.n_blades; b++) {
        let psi = y[0] + 2.0 * PI * f32(b) / f32(p.n_blades);
        let fr = blade_frame(p, psi);
        let ax = blade_axes(fr, cp, sp);
        var q = array<f32, 3>();
        var qd = array<f32, 3>();
        for (var j = 0u; j < nbm; j++) {
            q[j] = y[BQ + b * MAX_BLADE_MODES + j];
            qd[j] = y[BQD + b * MAX_BLADE_MODES + j];
        }
        for (var j = 0u; j < nbm; j++) {
            let k = b * MAX_BLADE_MODES + j;
            var v = loads.blade_force[k] + blade_mode_load(p, fr, ax, om, q, qd, j);
            for (var i = 0u; i < nt; i++) {
                v -= om * c.db[i][k] * y[4u + MAX_TOWER_MODES + i];
            }
            fb[k] = v;
        }
    }
    let spin = spin_inertia(p, y, pitch);
    if rotor_free {
        f[nt] -= 2.0 * om * spin.y;
    }
    for (var i = 0u; i < nt; i++) {
        var gyro = 0.0;
        for (var k = 0u; k < nbd; k++) {
            gyro += c.db[i][k] * y[BQD + k];
        }
        f[i] -= om * gyro;
        if rotor_free {
            f[nt] += y[4u + MAX_TOWER_MODES + i] * gyro;
        }
    }
    return Forces(loads, td.loads, f, fb, c, spin, u, shaft, q_aero);
}

fn finish(p: Params, y: array<f32, 34>, fo: Forces, sol: Solved, pitch: f32) -> Evaluation {
    let nt = p.n_tower_modes;
    let nbm = p.n_blade_modes;
    let e = shaft_axis(p);
    let torsion = p.drivetrain == DRIVETRAIN_TORSION;
    let n_dof = p.n_dof;
    let rotor_free = n_dof > nt;
    let tors_rate = y[3];
    var shaft = fo.shaft;
    let cp = cos(pitch);
    let sp = sin(pitch);
    let acc = sol.acc;
    let blade_acc = sol.accb;
    var dy = array<f32, 34>();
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
    for (var k = 0u; k < N_BLADE_DOF; k++) {
        dy[BQ + k] = y[BQD + k];
        dy[BQD + k] = blade_acc[k];
    }
    var roll_acc = 0.0;
    for (var i = 0u; i < nt; i++) {
        roll_acc += acc[i] * dot3(rot(p, i), e);
    }
    let gen_acc = p.gear_ratio * gen_rel + roll_acc;
    let spin_moment = p.inertia_rotor * (dy[1] + roll_acc) + p.inertia_gen * gen_acc;
    if !torsion {
        shaft = fo.q_aero - p.inertia_rotor * (dy[1] + roll_acc);
    }
    var hub_acc = vec3<f32>(0.0, 0.0, 0.0);
    var nacelle_acc = vec3<f32>(0.0, 0.0, 0.0);
    for (var i = 0u; i < nt; i++) {
        let r = rot(p, i);
        let a = hub_shape(p, i);
        for (var k = 0u; k < 3u; k++) {
            hub_acc[k] += acc[i] * a[k];
            nacelle_acc[k] += acc[i] * r[k];
        }
    }
    var flex_force = vec3<f32>(0.0, 0.0, 0.0);
    var flex_moment = vec3<f32>(0.0, 0.0, 0.0);
    for (var b = 0u; b < p.n_blades; b++) {
        let psi = y[0] + 2.0 * PI * f32(b) / f32(p.n_blades);
        let fr = blade_frame(p, psi);
        let ax = blade_axes(fr, cp, sp);
        for (var j = 0u; j < nbm; j++) {
            let a = blade_acc[b * MAX_BLADE_MODES + j];
            let q = y[BQ + b * MAX_BLADE_MODES + j];
            let v = mode_vectors(p, ax, j);
            let mo = cross3(fr.eb, v[1]);
            // The weight of the deflected mass at its arm (kernel::dynamics::finish).
            let mw = cross3(v[0], vec3<f32>(0.0, 0.0, -p.gravity));
            for (var k = 0u; k < 3u; k++) {
                flex_force[k] -= a * v[0][k];
                flex_moment[k] += q * mw[k] - a * mo[k];
            }
        }
    }
    return Evaluation(dy, fo.loads, fo.drag, acc, fo.top_disp, shaft, spin_moment, hub_acc, nacelle_acc, blade_acc, flex_force, flex_moment, pitch);
}

fn blade_root_moments(p: Params, ev: Evaluation, y: array<f32, 34>, b: u32) -> vec2<f32> {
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
    var m = cross3(fr.eb, f);
    let ax = blade_axes(fr, cos(ev.pitch), sin(ev.pitch));
    var arm_acc = vec3<f32>(0.0, 0.0, 0.0);
    var arm_cf = vec3<f32>(0.0, 0.0, 0.0);
    var defl_r = vec3<f32>(0.0, 0.0, 0.0);
    var defl_m = vec3<f32>(0.0, 0.0, 0.0);
    for (var j = 0u; j < p.n_blade_modes; j++) {
        let k = b * MAX_BLADE_MODES + j;
        let q = y[BQ + k];
        let v = mode_vectors(p, ax, j);
        let se = dot3(v[2], e);
        for (var c = 0u; c < 3u; c++) {
            arm_acc[c] += ev.blade_acc[k] * v[2][c];
            arm_cf[c] += q * (v[2][c] - se * e[c]);
            defl_r[c] += q * v[1][c];
            defl_m[c] += q * v[0][c];
        }
    }
    let m_acc = cross3(fr.eb, arm_acc);
    let m_cf = cross3(fr.eb, arm_cf);
    let m_arm = cross3(defl_r, fr.d);
    let m_w = cross3(defl_m, vec3<f32>(0.0, 0.0, 1.0));
    for (var c = 0u; c < 3u; c++) {
        m[c] += -m_acc[c] + om * om * (m_cf[c] + cb * m_arm[c]) - p.gravity * m_w[c];
    }
    return vec2<f32>(ev.loads.root_mxc[b] + dot3(m, fr.nrm), ev.loads.root_myc[b] - dot3(m, fr.t));
}

fn tip_deflection(p: Params, ev: Evaluation, y: array<f32, 34>, b: u32) -> vec2<f32> {
    let cp = cos(ev.pitch);
    let sp = sin(ev.pitch);
    var out = vec2<f32>(0.0, 0.0);
    for (var j = 0u; j < p.n_blade_modes; j++) {
        let md = p.blade_modes[j];
        let q = y[BQ + b * MAX_BLADE_MODES + j];
        out.x += q * (md.tip_x * cp - md.tip_y * sp);
        out.y -= q * (md.tip_x * sp + md.tip_y * cp);
    }
    return out;
}

fn hub_loads_force(ev: Evaluation) -> vec3<f32> {
    var f = vec3<f32>(0.0, 0.0, 0.0);
    for (var k = 0u; k < 3u; k++) {
        f[k] = ev.loads.force[k] + ev.flex_force[k];
    }
    return f;
}

fn hub_loads_moment(ev: Evaluation) -> vec3<f32> {
    var m = vec3<f32>(0.0, 0.0, 0.0);
    for (var k = 0u; k < 3u; k++) {
        m[k] = ev.loads.moment[k] + ev.flex_moment[k];
    }
    return m;
}

fn yaw_bearing_moments(p: Params, ev: Evaluation) -> vec2<f32> {
    let e = shaft_axis(p);
    let rh = vec3<f32>(p.hub_dx, 0.0, p.hub_dz);
    let force = hub_loads_force(ev);
    let moment = hub_loads_moment(ev);
    let ma = cross3(rh, force);
    var mx = ma.x + moment.x - ev.spin_moment * e.x;
    var my = ma.y + moment.y + p.rna_cm_x * p.rna_mass * p.gravity;
    for (var i = 0u; i < p.n_tower_modes; i++) {
        mx -= p.tower_modes[i].top_mx * ev.acc[i];
        my -= p.tower_modes[i].top_my * ev.acc[i];
    }
    return vec2<f32>(mx, my);
}

fn tower_base_moments(p: Params, ev: Evaluation, y: array<f32, 34>) -> vec2<f32> {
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
    let force = hub_loads_force(ev);
    let moment = hub_loads_moment(ev);
    let ma = cross3(hub, force);
    let w = p.rna_mass * p.gravity;
    let cx = ev.top_disp.x + rc.x + dc.x;
    let cy = ev.top_disp.y + rc.y + dc.y;
    var mx = ma.x + moment.x + ev.drag.z - cy * w - ev.spin_moment * e.x;
    var my = ma.y + moment.y + ev.drag.w + cx * w;
    for (var i = 0u; i < p.n_tower_modes; i++) {
        mx -= p.tower_modes[i].base_mx * ev.acc[i];
        my -= p.tower_modes[i].base_my * ev.acc[i];
    }
    return vec2<f32>(mx, my);
}
