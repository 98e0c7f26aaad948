// gale's built-in ROSCO, one discrete update in f32 (`[controller] kind = "rosco"`).
// CPU twin: src/kernel/rosco.rs (same names, same order of operations); the parameters are
// packed by src/kernel/rosco_tables.rs. Functions take and return their filters' memories
// by value (WGSL passes no pointers into struct members).
// Bindings 10 and 11 exist only in the stages built with ROSCO (gpu::shaders).

// Keep in sync with kernel::rosco::Lpf1.
struct Lpf1 {
    x: f32,
    y: f32,
}

// Keep in sync with kernel::rosco::Biquad.
struct Biquad {
    x: array<f32, 2>,
    y: array<f32, 2>,
}

// Keep in sync with kernel::rosco::Ekf.
struct Ekf {
    om_r: f32,
    v_t: f32,
    v_m: f32,
    p: array<f32, 9>,
    k: array<f32, 3>,
}

// Keep in sync with kernel::rosco::Measured.
struct Measured {
    gen_speed: f32,
    rot_speed: f32,
    gen_power: f32,
    hub_wind: f32,
    pitch: f32,
    time: f32,
}

// Keep in sync with kernel::rosco::Demand.
struct Demand {
    gen_torque: f32,
    pitch: f32,
}

// Keep in sync with kernel::rosco::RoscoState.
struct RoscoState {
    started: u32,
    f_gen: Lpf1,
    f_rot: Lpf1,
    f_gen2: Biquad,
    f_rot2: Biquad,
    f_notch: array<Biquad, 4>,
    f_we_vw: Lpf1,
    f_trq: Biquad,
    f_pitch: Biquad,
    f_hub: Lpf1,
    f_vs_ref: Lpf1,
    f_ss: Lpf1,
    f_pa1: Lpf1,
    f_pa2: Biquad,
    i_vs: f32,
    i_vs_br: f32,
    i_pc: f32,
    rl: array<f32, 4>,
    ekf: Ekf,
    we_vw: f32,
    we_op: u32,
    pc_min_pit: f32,
    ss_del_omega: f32,
    gen_tq: f32,
    last_gen_pwr: f32,
    pitch_act: f32,
    gen_ar_tq: f32,
    gen_br_tq: f32,
    sd_trigger: u32,
    sd_stage: u32,
    sd_stage_start: f32,
    sd_rates: array<f32, 2>,
    sd_com: array<f32, 2>,
    f_sd: array<Lpf1, 2>,
    su_stage: i32,
    su_stage_start: f32,
    f_su: Lpf1,
}

// Keep in sync with kernel::rosco_tables::RoscoHeader.
struct RoscoHeader {
    f_lpf_type: u32,
    f_lpf_corner: f32,
    f_lpf_damping: f32,
    notch_n: u32,
    notch_off: u32,
    f_ss_corner: f32,
    f_we_corner: f32,
    f_vs_ref_corner: f32,
    vs_control_mode: u32,
    vs_const_power: u32,
    gs_n: u32,
    gs_angles_off: u32,
    gs_kp_off: u32,
    gs_ki_off: u32,
    pc_max_pit: f32,
    pc_min_pit: f32,
    pc_max_rat: f32,
    pc_min_rat: f32,
    pc_ref_spd: f32,
    pc_fine_pit: f32,
    pc_switch: f32,
    vs_gen_eff_pct: f32,
    vs_ar_sat_tq: f32,
    vs_max_rat: f32,
    vs_max_tq: f32,
    vs_min_tq: f32,
    vs_min_om_spd: f32,
    vs_rgn2k: f32,
    vs_rt_pwr: f32,
    vs_rt_tq: f32,
    vs_ref_spd: f32,
    vs_kp: f32,
    vs_ki: f32,
    vs_tsr_opt: f32,
    ss_on: u32,
    ss_vs_gain: f32,
    ss_pc_gain: f32,
    we_mode: u32,
    we_blade_radius: f32,
    we_gearbox_ratio: f32,
    we_jtot: f32,
    we_rho_air: f32,
    we_n: u32,
    we_v_off: u32,
    we_poles_off: u32,
    ps_on: u32,
    ps_n: u32,
    ps_ws_off: u32,
    ps_pitch_off: u32,
    pa_mode: u32,
    pa_corner: f32,
    pa_damping: f32,
    sd_on: u32,
    sd_time_activate: f32,
    sd_on_pitch: u32,
    sd_max_pit: f32,
    sd_pitch_corner: f32,
    sd_on_yaw_error: u32,
    sd_max_yaw_error_deg: f32,
    sd_on_gen_speed: u32,
    sd_max_gen_spd: f32,
    sd_gen_spd_corner: f32,
    sd_on_time: u32,
    sd_time: f32,
    sd_method: u32,
    sd_stage_time_n: u32,
    sd_stage_time_off: u32,
    sd_stage_pitch_n: u32,
    sd_stage_pitch_off: u32,
    sd_rates_n: u32,
    sd_torque_rate_off: u32,
    sd_pitch_rate_off: u32,
    su_on: u32,
    su_start_time: f32,
    su_fw_min_duration: f32,
    su_rotor_speed_thresh: f32,
    su_rotor_speed_corner: f32,
    su_n: u32,
    su_load_off: u32,
    su_ramp_off: u32,
    su_hold_off: u32,
    perf_pitch_n: u32,
    perf_pitch_off: u32,
    perf_tsr_n: u32,
    perf_tsr_off: u32,
    cp_off: u32,
}

struct RoscoTab {
    h: RoscoHeader,
    data: array<f32>,
}

@group(0) @binding(10) var<storage, read> rosco_tab: RoscoTab;
@group(0) @binding(11) var<storage, read_write> rosco_states: array<RoscoState>;

// f32::EPSILON.
const F32_EPS: f32 = 1.1920929e-7;
// Rust's f32::to_degrees and to_radians factors.
const DEG_PER_RAD: f32 = 57.2957795130823208767981548141051703;
const RAD_PER_DEG: f32 = PI / 180.0;

fn rt(i: u32) -> f32 {
    return rosco_tab.data[i];
}

fn is_nan_f(x: f32) -> bool {
    let b = bitcast<u32>(x);
    return (b & 0x7f800000u) == 0x7f800000u && (b & 0x007fffffu) != 0u;
}

fn sat(x: f32, lo: f32, hi: f32) -> f32 {
    return min(max(x, lo), hi);
}

fn lpf1_step(f_in: Lpf1, u: f32, dt: f32, w: f32, reset: bool, init: f32) -> Lpf1 {
    var f = f_in;
    if reset {
        f.x = init;
        f.y = init;
    }
    let g = w * dt / (2.0 + w * dt);
    let y = f.y + g * (u + f.x - 2.0 * f.y);
    f.x = u;
    f.y = y;
    return f;
}

fn biquad_run(q_in: Biquad, u: f32, b: vec3<f32>, a: vec2<f32>, reset: bool) -> Biquad {
    var q = q_in;
    if reset {
        q.x = array<f32, 2>(u, u);
        q.y = array<f32, 2>(u, u);
    }
    let y0 = q.y[0];
    let y = y0 + b.x * (u - y0) + b.y * (q.x[0] - y0) + b.z * (q.x[1] - y0) - a.y * (q.y[1] - y0);
    q.x = array<f32, 2>(u, q.x[0]);
    q.y = array<f32, 2>(y, q.y[0]);
    return q;
}

fn biquad_low_pass(q: Biquad, u: f32, dt: f32, w: f32, z: f32, reset: bool) -> Biquad {
    let w2 = dt * dt * w * w;
    let a2 = w2 + 4.0 + 4.0 * z * w * dt;
    let a1 = 2.0 * w2 - 8.0;
    let a0 = w2 + 4.0 - 4.0 * z * w * dt;
    return biquad_run(q, u, vec3<f32>(w2 / a2, 2.0 * w2 / a2, w2 / a2), vec2<f32>(a1 / a2, a0 / a2), reset);
}

fn biquad_notch(q: Biquad, u: f32, dt: f32, w: f32, b_num: f32, b_den: f32, reset: bool) -> Biquad {
    let k = 2.0 / dt;
    let den = k * k + 2.0 * w * b_den * k + w * w;
    let b2 = (k * k + 2.0 * w * b_num * k + w * w) / den;
    let b1 = (2.0 * w * w - 2.0 * k * k) / den;
    let b0 = (k * k - 2.0 * w * b_num * k + w * w) / den;
    let a0 = (k * k - 2.0 * w * b_den * k + w * w) / den;
    return biquad_run(q, u, vec3<f32>(b2, b1, b0), vec2<f32>(b1, a0), reset);
}

struct RoscoCell {
    i: u32,
    f: f32,
}

// The cell of the increasing table at `off` (n entries) holding x, and the fraction across it,
// held at the ends.
fn rosco_cell(off: u32, n: u32, x: f32) -> RoscoCell {
    if n < 2u || is_nan_f(x) || x <= rt(off) {
        return RoscoCell(0u, 0.0);
    }
    if x >= rt(off + n - 1u) {
        return RoscoCell(n - 2u, 1.0);
    }
    var below = 0u;
    for (var j = 0u; j < n; j++) {
        if rt(off + j) < x {
            below += 1u;
        }
    }
    let i = clamp(below, 1u, n - 1u) - 1u;
    return RoscoCell(i, (x - rt(off + i)) / (rt(off + i + 1u) - rt(off + i)));
}

// Linear interpolation in the tables at xo and yo (n entries), held at the ends.
fn rosco_interp1(xo: u32, yo: u32, n: u32, x: f32) -> f32 {
    if n == 0u {
        return 0.0;
    }
    if x <= rt(xo) {
        return rt(yo);
    }
    if x >= rt(xo + n - 1u) {
        return rt(yo + n - 1u);
    }
    let c = rosco_cell(xo, n, x);
    return rt(yo + c.i) + (rt(yo + c.i + 1u) - rt(yo + c.i)) * c.f;
}

fn rosco_cp_at(r: RoscoHeader, pitch_deg: f32, tsr: f32) -> f32 {
    let ci = rosco_cell(r.perf_tsr_off, r.perf_tsr_n, tsr);
    let cj = rosco_cell(r.perf_pitch_off, r.perf_pitch_n, pitch_deg);
    let n = r.perf_pitch_n;
    let i = ci.i;
    let j = cj.i;
    let o = r.cp_off;
    let r0 = rt(o + i * n + j) + (rt(o + i * n + j + 1u) - rt(o + i * n + j)) * cj.f;
    let r1 = rt(o + (i + 1u) * n + j) + (rt(o + (i + 1u) * n + j + 1u) - rt(o + (i + 1u) * n + j)) * cj.f;
    return r0 + (r1 - r0) * ci.f;
}

fn min_om_tq(r: RoscoHeader) -> f32 {
    return r.vs_rgn2k * r.vs_min_om_spd * r.vs_min_om_spd;
}

fn max_om_tq(r: RoscoHeader) -> f32 {
    return r.vs_rgn2k * r.vs_ref_spd * r.vs_ref_spd;
}

// ROSCO's PI controller: (new integral, output).
fn rosco_pi(i: f32, err: f32, kp: f32, ki: f32, lo: f32, hi: f32, dt: f32, i0: f32, reset: bool) -> vec2<f32> {
    if reset {
        return vec2<f32>(i0, i0);
    }
    let ni = sat(i + dt * ki * err, lo, hi);
    return vec2<f32>(ni, sat(kp * err + ni, lo, hi));
}

// A rate limit on u; the output is also the limiter's new memory.
fn rate_limit(last: f32, u: f32, lo: f32, hi: f32, dt: f32, reset: bool, init: f32) -> f32 {
    if reset {
        return init;
    }
    return last + sat((u - last) / dt, lo, hi) * dt;
}

fn cube(x: f32) -> f32 {
    return x * x * x;
}

fn ekf_v_h(e: Ekf) -> f32 {
    return e.v_t + e.v_m;
}

// The estimator's update (WE_Mode 2, the extended Kalman filter, or 0, the filtered hub wind).
fn wind_estimate(r: RoscoHeader, st_in: RoscoState, rot_f: f32, trq_f: f32, pitch: f32, hub: f32, dt: f32, first: bool) -> RoscoState {
    var st = st_in;
    let floor_speed = 0.25 * r.vs_min_om_spd / r.we_gearbox_ratio;
    var speed = rot_f;
    if rot_f < floor_speed {
        speed = floor_speed + F32_EPS;
    }
    var max_pitch = 0.0;
    if r.we_mode > 0u {
        if r.perf_pitch_n > 0u {
            max_pitch = rt(r.perf_pitch_off + r.perf_pitch_n - 1u) * RAD_PER_DEG;
        }
    }
    let pitch_in = sat(pitch, r.pc_min_pit, max_pitch);
    var trq_in = trq_f;
    if trq_f < 1e-4 * r.vs_rt_tq {
        trq_in = 1e-4 * r.vs_rt_tq;
    }
    let op_last = st.we_op;
    st.we_op = select(0u, 1u, pitch_in == pitch && trq_in == trq_f && speed == rot_f);
    var restart = first;
    if r.we_mode > 0u && st.we_op != op_last {
        restart = true;
    }
    st.f_hub = lpf1_step(st.f_hub, hub, dt, r.f_we_corner / 10.0, restart, st.we_vw);
    let hub_f = st.f_hub.y;
    if r.we_mode != 2u || st.we_op == 0u {
        st.we_vw = hub_f;
        return st;
    }
    var e = st.ekf;
    if restart {
        e.om_r = speed;
        e.v_t = 0.0;
        e.v_m = max(hub_f, 3.0);
        e.p = array<f32, 9>(0.01, 0.0, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0, 1.0);
        e.k = array<f32, 3>(0.0, 0.0, 0.0);
        st.ekf = e;
        st.we_vw = ekf_v_h(e);
        return st;
    }
    let v_h = ekf_v_h(e);
    let l = 6.0 * r.we_blade_radius;
    let ti = 0.18;
    let r_m = 0.02;
    let a_op = rosco_interp1(r.we_v_off, r.we_poles_off, r.we_n, v_h);
    let tsr = max(speed, F32_EPS) * r.we_blade_radius / v_h;
    let cp_op = max(rosco_cp_at(r, pitch_in * DEG_PER_RAD, tsr), 0.0);
    let area = PI * r.we_blade_radius * r.we_blade_radius;
    let f12 = 1.0 / (2.0 * r.we_jtot) * r.we_rho_air * area / e.om_r * 3.0 * cp_op * v_h * v_h;
    let pi_l = PI / (2.0 * l);
    let f = array<f32, 9>(a_op, f12, f12, 0.0, -pi_l * e.v_m, -pi_l * e.v_t, 0.0, 0.0, 0.0);
    let q = array<f32, 3>(1e-5, PI * cube(e.v_m) * ti * ti / l, 4.0 / 600.0);
    let vw = max(st.we_vw, F32_EPS);
    let cp_tau = rosco_cp_at(r, pitch_in * DEG_PER_RAD, speed * r.we_blade_radius / vw);
    let tau_r = max(0.5 * r.we_rho_air * area * cube(st.we_vw) / speed * cp_tau, 0.0);
    let a = pi_l * e.v_m;
    var xh = array<f32, 3>(
        e.om_r + dt * (tau_r - r.we_gearbox_ratio * trq_in) / r.we_jtot,
        e.v_t + dt * (-a * e.v_t),
        e.v_m,
    );
    let p = e.p;
    var pn = array<f32, 9>();
    for (var i = 0u; i < 3u; i++) {
        for (var j = 0u; j < 3u; j++) {
            var fp = 0.0;
            var pf = 0.0;
            for (var k = 0u; k < 3u; k++) {
                fp += f[i * 3u + k] * p[k * 3u + j];
                pf += p[i * 3u + k] * f[j * 3u + k];
            }
            var qij = 0.0;
            if i == j {
                qij = q[i];
            }
            pn[i * 3u + j] = p[i * 3u + j] + dt * (fp + pf + qij - e.k[i] * r_m * e.k[j]);
        }
    }
    let s = pn[0] + r_m;
    let kg = array<f32, 3>(pn[0] / s, pn[3] / s, pn[6] / s);
    let innovation = speed - e.om_r;
    for (var i = 0u; i < 3u; i++) {
        xh[i] += kg[i] * innovation;
    }
    var pu = array<f32, 9>();
    for (var i = 0u; i < 3u; i++) {
        for (var j = 0u; j < 3u; j++) {
            pu[i * 3u + j] = pn[i * 3u + j] - kg[i] * pn[j];
        }
    }
    e.p = pu;
    e.k = kg;
    e.om_r = max(xh[0], F32_EPS);
    e.v_t = xh[1];
    e.v_m = xh[2];
    if is_nan_f(ekf_v_h(e)) {
        e.om_r = speed;
        e.v_t = 0.0;
        e.v_m = hub;
    }
    st.ekf = e;
    st.we_vw = ekf_v_h(e);
    return st;
}

// ROSCO's shutdown block (SD_Mode 1): the triggers, then the stage and its rates.
fn rosco_shutdown(r: RoscoHeader, st_in: RoscoState, m: Measured, pitch: f32, dt: f32, first: bool) -> RoscoState {
    var st = st_in;
    if first {
        st.sd_trigger = 0u;
    }
    st.f_sd[0] = lpf1_step(st.f_sd[0], pitch, dt, r.sd_pitch_corner, first, pitch);
    st.f_sd[1] = lpf1_step(st.f_sd[1], m.gen_speed, dt, r.sd_gen_spd_corner, first, m.gen_speed);
    let pitch_f = st.f_sd[0].y;
    let gen_f = st.f_sd[1].y;
    // The nacelle vane (yaw error) is 0 in gale.
    let yaw_error_deg = 0.0;
    if st.sd_trigger == 0u && m.time >= r.sd_time_activate {
        if r.sd_on_pitch != 0u && pitch_f > r.sd_max_pit {
            st.sd_trigger = 1u;
        }
        if r.sd_on_yaw_error != 0u && abs(yaw_error_deg) > r.sd_max_yaw_error_deg {
            st.sd_trigger = 2u;
        }
        if r.sd_on_gen_speed != 0u && gen_f > r.sd_max_gen_spd {
            st.sd_trigger = 3u;
        }
        if r.sd_on_time != 0u && m.time > r.sd_time {
            st.sd_trigger = 4u;
        }
    }
    let n = r.sd_rates_n;
    if st.sd_stage == 0u {
        if st.sd_trigger > 0u {
            st.sd_stage = 1u;
            st.sd_stage_start = m.time;
        }
        st.sd_rates = array<f32, 2>(0.0, 0.0);
        return st;
    }
    if r.sd_method == 2u {
        for (var i = 0u; i < r.sd_stage_pitch_n; i++) {
            if pitch >= rt(r.sd_stage_pitch_off + i) {
                st.sd_stage = i + 2u;
            }
        }
    }
    if st.sd_stage > n {
        st.sd_rates = array<f32, 2>(r.pc_max_rat, r.vs_max_rat);
    } else {
        let k = st.sd_stage - 1u;
        st.sd_rates = array<f32, 2>(rt(r.sd_pitch_rate_off + k), rt(r.sd_torque_rate_off + k));
        if r.sd_method == 1u && m.time >= st.sd_stage_start + rt(r.sd_stage_time_off + k) {
            st.sd_stage += 1u;
            st.sd_stage_start = m.time;
        }
    }
    return st;
}

// ROSCO's smooth step sigma from y0 at x0 to y1 at x1 (x1 > x0): 3s² − 2s³ in
// s = (x − x0)/(x1 − x0).
fn rosco_sigma(x: f32, x0: f32, x1: f32, y0: f32, y1: f32) -> f32 {
    if x < x0 {
        return y0;
    }
    if x > x1 {
        return y1;
    }
    let s = (x - x0) / (x1 - x0);
    return y0 + (y1 - y0) * (s * s * (3.0 - 2.0 * s));
}

struct RoscoStartup {
    st: RoscoState,
    // PRC_R_Speed and PRC_R_Torque (-).
    ratings: vec2<f32>,
}

// ROSCO's start-up block: advances the stage and gives the speed and torque ratings.
fn rosco_startup(r: RoscoHeader, st_in: RoscoState, m: Measured, dt: f32, first: bool) -> RoscoStartup {
    var st = st_in;
    st.f_su = lpf1_step(st.f_su, m.rot_speed, dt, r.su_rotor_speed_corner, first, m.rot_speed);
    let rot_f = st.f_su.y;
    if first {
        st.su_stage = -1;
    }
    let n = i32(r.su_n);
    if st.su_stage == -1 && m.time > r.su_start_time {
        st.su_stage = 1;
    }
    if st.su_stage == 1 && rot_f < 0.95 * r.su_rotor_speed_thresh {
        st.su_stage_start = m.time;
    }
    if st.su_stage == 1 && m.time >= r.su_fw_min_duration + st.su_stage_start {
        st.su_stage_start = m.time;
        st.su_stage = 2;
    }
    if st.su_stage >= 2 && st.su_stage <= n + 1 {
        let k = u32(st.su_stage - 2);
        if m.time >= st.su_stage_start + rt(r.su_ramp_off + k) + rt(r.su_hold_off + k) {
            st.su_stage += 1;
            st.su_stage_start = m.time;
        }
    }
    var r_speed = 1.0;
    var r_torque = 1.0;
    var prev = 0.0;
    let low = r.su_rotor_speed_thresh * r.we_gearbox_ratio / r.pc_ref_spd;
    if st.su_stage == 1 {
        r_speed = low;
    } else if st.su_stage == 2 {
        r_speed = rosco_sigma(m.time, st.su_stage_start, st.su_stage_start + rt(r.su_ramp_off), low, 1.0);
    } else if st.su_stage >= 3 && st.su_stage <= n + 1 {
        prev = rt(r.su_load_off + u32(st.su_stage - 3));
    } else if st.su_stage == n + 2 {
        st.su_stage = 0;
    }
    if st.su_stage == 1 || st.su_stage == -1 {
        r_torque = 0.0;
    } else if st.su_stage >= 2 && st.su_stage <= n + 1 {
        let k = u32(st.su_stage - 2);
        let end = st.su_stage_start + rt(r.su_ramp_off + k);
        if m.time < end {
            r_torque = rosco_sigma(m.time, st.su_stage_start, end, prev, rt(r.su_load_off + k));
        } else {
            r_torque = rt(r.su_load_off + k);
        }
    }
    return RoscoStartup(st, vec2<f32>(r_speed, r_torque));
}

struct RoscoOut {
    st: RoscoState,
    d: Demand,
}

// One call of the controller at step dt (s) with measurements m: the new memory and the
// demands. The first call (started 0) initialises every filter and integrator.
fn rosco_update(st_in: RoscoState, m: Measured, dt: f32) -> RoscoOut {
    let r = rosco_tab.h;
    var st = st_in;
    let first = st.started == 0u;
    let eff = r.vs_gen_eff_pct / 100.0;
    var gen_power = m.gen_power;
    if first {
        st.started = 1u;
        st.pitch_act = m.pitch;
        st.we_vw = m.hub_wind;
        st.we_op = 1u;
        st.ss_del_omega = 0.0;
        if m.gen_speed > 0.98 * r.pc_ref_spd {
            st.gen_tq = r.vs_rt_tq;
        } else {
            st.gen_tq = min(r.vs_rt_tq, r.vs_rgn2k * m.gen_speed * m.gen_speed);
        }
        gen_power = st.gen_tq * m.gen_speed * eff;
    }
    let pitch = st.pitch_act;

    // Measurement filters.
    var gen_f = 0.0;
    var rot_f = 0.0;
    if r.f_lpf_type == 2u {
        st.f_gen2 = biquad_low_pass(st.f_gen2, m.gen_speed, dt, r.f_lpf_corner, r.f_lpf_damping, first);
        st.f_rot2 = biquad_low_pass(st.f_rot2, m.rot_speed, dt, r.f_lpf_corner, r.f_lpf_damping, first);
        gen_f = st.f_gen2.y[0];
        rot_f = st.f_rot2.y[0];
    } else {
        st.f_gen = lpf1_step(st.f_gen, m.gen_speed, dt, r.f_lpf_corner, first, m.gen_speed);
        st.f_rot = lpf1_step(st.f_rot, m.rot_speed, dt, r.f_lpf_corner, first, m.rot_speed);
        gen_f = st.f_gen.y;
        rot_f = st.f_rot.y;
    }
    for (var k = 0u; k < min(r.notch_n, 4u); k++) {
        let o = r.notch_off + 3u * k;
        st.f_notch[k] = biquad_notch(st.f_notch[k], gen_f, dt, rt(o), rt(o + 1u), rt(o + 2u), first);
        gen_f = st.f_notch[k].y[0];
    }
    st.f_we_vw = lpf1_step(st.f_we_vw, st.we_vw, dt, r.f_we_corner, first, st.we_vw);
    let we_vw_f = st.f_we_vw.y;
    st.f_trq = biquad_low_pass(st.f_trq, st.gen_tq, dt, r.f_lpf_corner, 0.7, first);
    let trq_f = st.f_trq.y[0];
    st.f_pitch = biquad_low_pass(st.f_pitch, pitch, dt, r.f_lpf_corner * 0.25, 0.7, first);
    let pitch_f = st.f_pitch.y[0];

    if r.sd_on != 0u {
        st = rosco_shutdown(r, st, m, pitch, dt, first);
    }
    st = wind_estimate(r, st, rot_f, trq_f, pitch, m.hub_wind, dt, first);
    // The start-up's speed and torque ratings (1 and 1 without one).
    var r_speed = 1.0;
    var r_torque = 1.0;
    if r.su_on != 0u {
        let su = rosco_startup(r, st, m, dt, first);
        st = su.st;
        r_speed = su.ratings.x;
        r_torque = su.ratings.y;
    }
    let held = r.su_on != 0u && st.su_stage == -1;

    // Set points.
    let pc_ref_prc = r.pc_ref_spd * r_speed;
    var pc_ref = pc_ref_prc;
    if st.ss_del_omega < 0.0 {
        pc_ref = pc_ref_prc - st.ss_del_omega;
    }
    let pc_err = pc_ref - gen_f;
    var vs_ref_tsr = r.vs_ref_spd;
    if r.vs_control_mode == 2u {
        vs_ref_tsr = r.vs_tsr_opt * st.we_vw / r.we_blade_radius * r.we_gearbox_ratio;
    } else if r.vs_control_mode == 3u {
        let x = max(gen_power, 0.0) / eff / r.vs_rgn2k;
        vs_ref_tsr = select(0.0, pow(x, 1.0 / 3.0), x > 0.0);
    } else if r.vs_control_mode == 4u {
        vs_ref_tsr = sqrt(max(st.gen_tq, 0.0) / r.vs_rgn2k);
    }
    st.f_vs_ref = lpf1_step(st.f_vs_ref, vs_ref_tsr, dt, r.f_vs_ref_corner, first, vs_ref_tsr);
    var vs_ref = sat(st.f_vs_ref.y, r.vs_min_om_spd, r.vs_ref_spd * r_speed);
    if st.ss_del_omega > 0.0 {
        vs_ref -= st.ss_del_omega;
    }
    vs_ref = max(vs_ref, r.vs_min_om_spd);
    let vs_err = vs_ref - gen_f;
    let vs_err_br = r.vs_min_om_spd - gen_f;
    let rgn3_pitch = st.pc_min_pit + r.pc_switch;

    // State machine: whether the pitch controller is on, and the torque controller's region
    // (ROSCO's VS_State: 1 = 1½, 2, 3 = 2½, 4 constant torque, 5 constant power, 0 undefined).
    let above = select(4u, 5u, r.vs_const_power != 0u);
    var pc_on = true;
    var vs_state = 0u;
    if first {
        if pitch >= rgn3_pitch {
            vs_state = above;
        } else {
            pc_on = false;
            vs_state = 2u;
        }
    } else {
        if pitch >= rgn3_pitch {
            vs_state = above;
        } else if st.gen_ar_tq >= max_om_tq(r) * 1.01 {
            vs_state = 3u;
        } else if gen_f < r.vs_ref_spd && st.gen_br_tq >= min_om_tq(r) {
            vs_state = 2u;
        } else if st.gen_br_tq < min_om_tq(r) {
            vs_state = 1u;
        }
    }

    // Setpoint smoothing.
    if r.ss_on != 0u {
        let d = ((pitch - st.pc_min_pit) / 0.524 * r.ss_vs_gain
            - (r.vs_rt_pwr * (r_speed * r_torque) - st.last_gen_pwr) / r.vs_rt_pwr * r.ss_pc_gain) * r.pc_ref_spd;
        st.f_ss = lpf1_step(st.f_ss, d, dt, r.f_ss_corner, first, d);
        st.ss_del_omega = st.f_ss.y;
    } else {
        st.ss_del_omega = 0.0;
    }

    // Torque.
    let komega2 = r.vs_rgn2k * gen_f * gen_f;
    let const_pwr_tq = r.vs_rt_pwr / eff / gen_f * r_torque;
    var max_tq = r.vs_rt_tq * r_torque;
    if r.vs_const_power != 0u {
        max_tq = min(const_pwr_tq, r.vs_max_tq);
    }
    var tq = 0.0;
    if r.vs_control_mode >= 2u && r.vs_control_mode <= 4u {
        let o = rosco_pi(st.i_vs, vs_err, r.vs_kp, r.vs_ki, r.vs_min_tq, max_tq, dt, st.gen_tq, first);
        st.i_vs = o.x;
        tq = o.y;
    } else if r.vs_control_mode == 1u {
        let lo = min_om_tq(r);
        let hi = max_om_tq(r);
        let ar = rosco_pi(st.i_vs, vs_err, r.vs_kp, r.vs_ki, hi, r.vs_ar_sat_tq, dt, hi, first);
        st.i_vs = ar.x;
        st.gen_ar_tq = ar.y;
        let br = rosco_pi(st.i_vs_br, vs_err_br, r.vs_kp, r.vs_ki, r.vs_min_tq, lo, dt, lo, first);
        st.i_vs_br = br.x;
        st.gen_br_tq = br.y;
        if vs_state == 1u {
            tq = st.gen_br_tq;
        } else if vs_state == 2u {
            tq = komega2;
        } else if vs_state == 3u {
            tq = st.gen_ar_tq;
        } else if vs_state == 4u {
            tq = r.vs_rt_tq;
        } else if vs_state == 5u {
            tq = const_pwr_tq;
        } else {
            tq = st.gen_tq;
        }
    }
    if st.sd_trigger == 0u {
        st.sd_com[1] = tq;
    } else {
        st.sd_com[1] = sat(st.sd_com[1] - st.sd_rates[1] * dt, r.vs_min_tq, r.vs_max_tq);
        tq = st.sd_com[1];
    }
    tq = sat(tq, r.vs_min_tq, min(r.vs_max_tq, max_tq));
    tq = rate_limit(st.rl[0], tq, -r.vs_max_rat, r.vs_max_rat, dt, first, tq);
    st.rl[0] = tq;
    st.gen_tq = tq;
    st.last_gen_pwr = gen_power;

    // Pitch.
    var max_pit = r.pc_fine_pit;
    if pc_on {
        max_pit = r.pc_max_pit;
    }
    let kp = rosco_interp1(r.gs_angles_off, r.gs_kp_off, r.gs_n, pitch_f);
    let ki = rosco_interp1(r.gs_angles_off, r.gs_ki_off, r.gs_n, pitch_f);
    var min_pit = st.pc_min_pit;
    if held {
        // Before the start-up begins the pitch is held where it is.
        min_pit = pitch;
        max_pit = pitch;
    }
    let pc = rosco_pi(st.i_pc, pc_err, kp, ki, min_pit, max_pit, dt, pitch, first);
    st.i_pc = pc.x;
    var com = pc.y;
    if r.ps_on != 0u {
        st.pc_min_pit = max(rosco_interp1(r.ps_ws_off, r.ps_pitch_off, r.ps_n, we_vw_f), r.pc_fine_pit);
    } else {
        st.pc_min_pit = r.pc_fine_pit;
    }
    com = sat(com, st.pc_min_pit, r.pc_max_pit);
    com = rate_limit(st.rl[1], com, r.pc_min_rat, r.pc_max_rat, dt, first, pitch);
    st.rl[1] = com;
    var blade = sat(com, st.pc_min_pit, r.pc_max_pit);
    blade = rate_limit(st.rl[2], blade, r.pc_min_rat, r.pc_max_rat, dt, first, pitch);
    st.rl[2] = blade;
    if st.sd_trigger == 0u {
        st.sd_com[0] = blade;
    } else {
        st.sd_com[0] += st.sd_rates[0] * dt;
        blade = st.sd_com[0];
    }
    var act = blade;
    if r.pa_mode == 1u {
        st.f_pa1 = lpf1_step(st.f_pa1, blade, dt, r.pa_corner, first, blade);
        act = st.f_pa1.y;
    } else if r.pa_mode == 2u {
        st.f_pa2 = biquad_low_pass(st.f_pa2, blade, dt, r.pa_corner, r.pa_damping, first);
        act = st.f_pa2.y[0];
    }
    act = sat(act, r.pc_min_pit, r.pc_max_pit);
    act = rate_limit(st.rl[3], act, r.pc_min_rat, r.pc_max_rat, dt, first, pitch);
    st.rl[3] = act;
    st.pitch_act = act;
    return RoscoOut(st, Demand(max(tq, 0.0), act));
}
