//! Start-up (DLC 3.1), normal shutdown (DLC 4.1) and grid loss (a DLC 2.4 fault) on the NREL
//! 5-MW in steady wind (issue 22): the traces follow the sequence of `[supervisory]` in the turbine's `turbine.toml`, and
//! the rotor's energy balance over the event closes.
//!
//! The expected values come from the sequence's own parameters (the pitch rate, the
//! engagement speed, the torque rate of `ensembles/turbines/nrel5mw/turbine.toml`), from the
//! steady operating point of the 5-MW at rated (12.1 rpm, 5 MW: Jonkman et al. 2009, table
//! 7-1), and, for the energy balance, from the equation of motion of a rigid rotor and
//! drivetrain: ½ J (Ω₁² − Ω₀²) = ∫ (Q_aero − N Q_gen / η) Ω dt, with J the rotor's inertia
//! plus N² times the generator's, which the integration must satisfy to its own accuracy.

mod common;

use gale::model::channels::{CHANNELS, index_of};

const DT: f64 = 0.0125;
/// The 5-MW's `[supervisory]` values (ensembles/turbines/nrel5mw/turbine.toml).
const PITCH_RATE_DEG_S: f64 = 2.0;
const ENGAGE_RPM: f64 = 600.0;
const TORQUE_RATE_KNM_S: f64 = 15.0;
/// How far the pitch may stray from its ramp (deg): the kernel adds the rate's step of
/// 0.44 mrad to the f32 pitch at every controller step, so the rounding of up to 4,000 sums
/// (a half ulp of 1.5 rad, 6e-8 rad, each) accumulates to at most 0.014°. A rate 1 % off
/// strays 0.4° from the ramp in 20 s.
const PITCH_TOL_DEG: f64 = 0.02;

/// Every analysed sample of every case of `text`, `[case][sample][channel]`, with the
/// prepared ensemble.
fn traces(text: &str) -> (gale::ensemble::Prepared, Vec<Vec<Vec<f64>>>) {
    let prep = common::prepared(text);
    let out = common::run_cpu(&prep, true);
    for r in &out.results {
        assert_eq!(r.status.as_str(), "ok", "{}", r.case.id);
    }
    let n = CHANNELS.len();
    let series = out
        .timeseries
        .unwrap()
        .iter()
        .map(|c| {
            c.chunks(n)
                .map(|s| s.iter().map(|&x| x as f64).collect())
                .collect()
        })
        .collect();
    (prep, series)
}

fn spec(mode: &str, winds: &str, duration: f64, extra: &str) -> String {
    format!(
        "name = \"{mode}\"\nmode = \"{mode}\"\nwind_speeds = {winds}\nduration_s = {duration}\ntransient_s = 0.0\nevent_time_s = 5.0\ndt_s = {DT}\n[aero]\nshear = \"none\"\n{extra}"
    )
}

#[test]
fn a_startup_pitches_at_its_rate_engages_at_its_speed_and_hands_over() {
    let text = spec("startup", "[8.0, 13.4, 25.0]", 110.0, "");
    let (_, cases) = traces(&text);
    let (pitch, gen_tq, gen_speed, rot, pwr) = (
        index_of("BldPitch1").unwrap(),
        index_of("GenTq").unwrap(),
        index_of("GenSpeed").unwrap(),
        index_of("RotSpeed").unwrap(),
        index_of("GenPwr").unwrap(),
    );
    for (case, wind) in cases.iter().zip([8.0, 13.4, 25.0]) {
        let t = |i: usize| i as f64 * DT;
        let engaged = case
            .iter()
            .position(|s| s[gen_tq] > 0.0)
            .unwrap_or_else(|| panic!("{wind} m/s: the generator never engaged"));
        eprintln!(
            "start-up at {wind} m/s: engaged at {:.2} s, {:.1} rpm generator, pitch {:.2} deg",
            t(engaged),
            case[engaged][gen_speed],
            case[engaged][pitch]
        );
        for (i, s) in case[..engaged].iter().enumerate() {
            // Idling until the event, then the ramp (the sample of step n follows the
            // controller's update at n, so the ramp has taken n - n_event + 1 steps).
            let ramp = if t(i) < 5.0 - 1e-9 {
                0.0
            } else {
                PITCH_RATE_DEG_S * (t(i) - 5.0 + DT)
            };
            let want = (90.0 - ramp).max(0.0);
            assert!(
                (s[pitch] - want).abs() < PITCH_TOL_DEG,
                "{wind} m/s, {:.4} s: pitch {} deg, the sequence gives {want}",
                t(i),
                s[pitch]
            );
            assert_eq!(s[gen_tq], 0.0);
        }
        // The generator engages once the filtered speed reaches 600 rpm: the speed itself,
        // ahead of its filter while the rotor speeds up, is then at least that.
        assert!(case[engaged][gen_speed] >= ENGAGE_RPM);
        assert!(case[engaged - 1][gen_speed] < ENGAGE_RPM + 60.0);
        // Normal control at the end: the steady operating point.
        let last = &case[case.len() - 400..];
        let mean = |k: usize| last.iter().map(|s| s[k]).sum::<f64>() / last.len() as f64;
        if wind > 12.0 {
            assert!((mean(rot) - 12.1).abs() < 0.1, "{wind}: {} rpm", mean(rot));
            assert!(
                (mean(pwr) - 5000.0).abs() < 50.0,
                "{wind}: {} kW",
                mean(pwr)
            );
        } else {
            // Region 2 at 8 m/s: below rated speed, making power.
            assert!(mean(rot) > 8.0 && mean(rot) < 10.0, "{}", mean(rot));
            assert!(mean(pwr) > 1000.0 && mean(pwr) < 3000.0, "{}", mean(pwr));
        }
    }
}

#[test]
fn a_shutdown_feathers_at_its_rate_and_ramps_the_torque_down() {
    let text = spec("shutdown", "[13.4, 25.0]", 70.0, "");
    let (_, cases) = traces(&text);
    let (pitch, gen_tq, rot) = (
        index_of("BldPitch1").unwrap(),
        index_of("GenTq").unwrap(),
        index_of("RotSpeed").unwrap(),
    );
    for (case, wind) in cases.iter().zip([13.4, 25.0]) {
        let i0 = (5.0 / DT) as usize;
        let (p0, q0) = (case[i0 - 1][pitch], case[i0 - 1][gen_tq]);
        assert!(q0 > 40.0, "{wind}: producing before the event ({q0} kN·m)");
        for (j, s) in case[i0..].iter().enumerate() {
            let steps = (j + 1) as f64;
            let want_p = (p0 + PITCH_RATE_DEG_S * DT * steps).min(90.0);
            let want_q = (q0 - TORQUE_RATE_KNM_S * DT * steps).max(0.0);
            assert!(
                (s[pitch] - want_p).abs() < PITCH_TOL_DEG,
                "{wind} m/s, sample {j} after the event: pitch {} deg, the sequence gives {want_p}",
                s[pitch]
            );
            assert!(
                (s[gen_tq] - want_q).abs() < 1e-3,
                "{wind} m/s, sample {j} after the event: torque {} kN·m, the sequence gives {want_q}",
                s[gen_tq]
            );
        }
        let end = case[case.len() - 1][rot];
        eprintln!("shutdown at {wind} m/s: {end:.3} rpm at the end");
        assert!(end.abs() < 1.0, "{wind} m/s: still at {end} rpm");
    }
}

/// A grid loss (DLC 2.4) at 13.4 and 25 m/s: from the first controller step after the event
/// the generator torque is 0; the pitch ramps at the grid-loss rate (8°/s) to feather within
/// the f32 rounding of the summed steps; the rotor, unloaded, speeds up before the pitch
/// brakes it (its peak above the 12.1 rpm it ran at) and has run down below 1 rpm at the end.
#[test]
fn a_grid_loss_drops_the_torque_and_feathers_at_its_rate() {
    let rate = 8.0;
    let text = spec("grid_loss", "[13.4, 25.0]", 60.0, "");
    let (_, cases) = traces(&text);
    let (pitch, gen_tq, rot) = (
        index_of("BldPitch1").unwrap(),
        index_of("GenTq").unwrap(),
        index_of("RotSpeed").unwrap(),
    );
    for (case, wind) in cases.iter().zip([13.4, 25.0]) {
        let i0 = (5.0 / DT) as usize;
        let (p0, q0, w0) = (case[i0 - 1][pitch], case[i0 - 1][gen_tq], case[i0 - 1][rot]);
        assert!(q0 > 40.0, "{wind}: producing before the event ({q0} kN·m)");
        for (j, s) in case[i0..].iter().enumerate() {
            let want_p = (p0 + rate * DT * (j + 1) as f64).min(90.0);
            assert!(
                (s[pitch] - want_p).abs() < PITCH_TOL_DEG,
                "{wind} m/s, sample {j} after the event: pitch {} deg, the sequence gives {want_p}",
                s[pitch]
            );
            assert_eq!(s[gen_tq], 0.0, "{wind} m/s, sample {j} after the event");
        }
        let peak = case[i0..].iter().map(|s| s[rot]).fold(f64::MIN, f64::max);
        let end = case[case.len() - 1][rot];
        eprintln!(
            "grid loss at {wind} m/s: {w0:.3} rpm before, peak {peak:.3} rpm, {end:.3} rpm at the end"
        );
        assert!(peak > w0 + 0.1, "{wind} m/s: no overspeed ({peak} rpm)");
        assert!(end.abs() < 1.0, "{wind} m/s: still at {end} rpm");
    }
}

#[test]
fn the_rotor_energy_balance_closes_over_a_startup_and_a_shutdown() {
    // A controller step of 8 integrator steps: the pitch is held over each and changes at
    // its start, so the torque at the end of the last step of a hold (under the old pitch) is
    // extrapolated from the two samples before it instead of read from the next sample
    // (under the new pitch). With a new pitch every step, the trapezoid across each change
    // would count half of it as work: 9 kN·m on the 5-MW pitching at 2°/s.
    //
    // With Øye's dynamic stall. Beddoes–Leishman's lags (the default) answer each pitch change
    // with a transient of the attached flow's lift over 0.02–0.2 s, which the trapezoid over
    // the 0.0125 s samples follows less closely: the shutdown's balance then misses by 4.5e-5
    // of the gross work (measured 2026-12-24); with the step and samples at 0.003125 s it
    // closes to 3.7e-6, so the miss is the quadrature's, not the model's.
    let rigid = "controller_dt_s = 0.1\n[model]\ntower = \"rigid\"\nblades = \"rigid\"\ndrivetrain = \"rigid\"\n";
    for (mode, duration) in [("startup", 70.0), ("shutdown", 50.0), ("grid_loss", 40.0)] {
        let text = spec(mode, "[13.4]", duration, "stall_model = \"oye\"\n")
            .replace("[aero]", &format!("{rigid}[aero]"));
        let (prep, cases) = traces(&text);
        let p = &prep.model.params;
        let j = p.inertia_rotor as f64 + (p.gear_ratio as f64).powi(2) * p.inertia_gen as f64;
        let n = p.gear_ratio as f64 / p.gear_eff as f64;
        let (rot, aero, gen_tq, pitch) = (
            index_of("RotSpeed").unwrap(),
            index_of("RtAeroMxh").unwrap(),
            index_of("GenTq").unwrap(),
            index_of("BldPitch1").unwrap(),
        );
        let c = &cases[0];
        let omega = |i: usize| c[i][rot] * std::f64::consts::PI / 30.0;
        let (mut e_aero, mut e_gen, mut gross) = (0.0, 0.0, 0.0);
        for i in 0..c.len() - 1 {
            let w = 0.5 * (omega(i) + omega(i + 1));
            let q_end = if c[i + 1][pitch] != c[i][pitch] && i > 0 {
                2.0 * c[i][aero] - c[i - 1][aero]
            } else {
                c[i + 1][aero]
            };
            // Aerodynamic power by the trapezoidal rule; the generator torque is held over
            // each step at the value its sample shows.
            let pa = 0.5 * (c[i][aero] * omega(i) + q_end * omega(i + 1));
            e_aero += pa * DT;
            e_gen += n * c[i][gen_tq] * 1e3 * w * DT;
            gross += pa.abs() * DT;
        }
        let kinetic = 0.5 * j * (omega(c.len() - 1).powi(2) - omega(0).powi(2));
        let miss = kinetic - (e_aero - e_gen);
        eprintln!(
            "{mode}: kinetic energy change {kinetic:.4e} J, aerodynamic work {e_aero:.4e} J, generator work {e_gen:.4e} J, balance {miss:.3e} J ({:.2e} of the gross aerodynamic work)",
            miss / gross
        );
        assert!(gross > 1e7, "{mode}: the event did too little ({gross} J)");
        assert!(
            miss.abs() < 2e-5 * gross,
            "{mode}: the energy balance misses by {miss:.4e} J of {gross:.4e} J"
        );
    }
}

#[test]
fn a_turbine_without_a_supervisory_section_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("t");
    common::copy_dir(
        std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/ensembles/turbines/nrel5mw"
        )),
        &t,
    );
    let toml = std::fs::read_to_string(t.join("turbine.toml")).unwrap();
    let cut = toml.find("[supervisory]").unwrap();
    let end = cut + toml[cut..].find("\n\n").unwrap();
    std::fs::write(
        t.join("turbine.toml"),
        format!("{}{}", &toml[..cut], &toml[end..]),
    )
    .unwrap();
    let spec_path = dir.path().join("s.toml");
    let text =
        spec("shutdown", "[12.0]", 10.0, "").replace("dt_s", "turbine = \"t/turbine.toml\"\ndt_s");
    let spec = gale::ensemble::Spec::parse(&text, spec_path.to_str().unwrap()).unwrap();
    let e = match gale::ensemble::prepare(&spec, spec_path.to_str().unwrap()) {
        Ok(_) => panic!("a shutdown without [supervisory] was accepted"),
        Err(e) => e.to_string(),
    };
    assert!(
        e.contains("[supervisory]") && e.contains("shutdown") && e.contains("turbine.toml"),
        "{e}"
    );
}
