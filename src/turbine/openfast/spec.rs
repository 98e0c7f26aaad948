//! A spec that follows the OpenFAST model's settings, written by `gale import` as
//! `spec.toml`: ElastoDyn's DOF switches as `[model]`, its initial conditions as `[initial]`,
//! AeroDyn's switches as `[aero]`, and InflowWind's wind (steady speed and shear, or a TurbSim
//! field) as the sweep's wind. What does not map is a note.

use std::fmt::Write as _;

use super::{InputFile, num, quoted};
use crate::turbine::TurbineError;

/// ElastoDyn's flag `key`, false where the key is absent.
fn on(f: &InputFile, key: &str) -> Result<bool, TurbineError> {
    f.flag_or(key, false)
}

/// The `[model]` section for ElastoDyn's DOFs. gale's modes come in frequency order (blade:
/// flap 1, edge 1, flap 2; tower without torsion: side-side 1, fore-aft 1, side-side 2,
/// fore-aft 2), so a switch that leaves out a mode below one kept cannot be followed exactly
/// and is a note.
fn model(ed: &InputFile, notes: &mut Vec<String>) -> Result<String, TurbineError> {
    let (f1, e1, f2) = (on(ed, "FlapDOF1")?, on(ed, "EdgeDOF")?, on(ed, "FlapDOF2")?);
    let blades = match (f1, e1, f2) {
        (false, false, false) => 0,
        (true, false, false) => 1,
        (true, true, false) => 2,
        (true, true, true) => 3,
        _ => {
            notes.push(format!(
                "{}: FlapDOF1 {f1}, EdgeDOF {e1}, FlapDOF2 {f2}: gale keeps blade modes in frequency order (flap 1, edge 1, flap 2), so spec.toml keeps all three",
                ed.origin
            ));
            3
        }
    };
    let fa = [on(ed, "TwFADOF1")?, on(ed, "TwFADOF2")?];
    let ss = [on(ed, "TwSSDOF1")?, on(ed, "TwSSDOF2")?];
    let tower = if !fa[0] && !ss[0] && !fa[1] && !ss[1] {
        0
    } else if fa[1] || ss[1] {
        4
    } else {
        2
    };
    if fa != ss {
        notes.push(format!(
            "{}: TwFADOF {fa:?} and TwSSDOF {ss:?} differ: gale keeps tower modes in pairs (side-side and fore-aft), so spec.toml keeps {tower}",
            ed.origin
        ));
    }
    if !on(ed, "GenDOF")? {
        notes.push(format!(
            "{}: GenDOF False (the rotor turns at a fixed speed): gale's rotor speed is always free; spec.toml does not follow this",
            ed.origin
        ));
    }
    let mut s = String::from("\n[model]   # ElastoDyn's DOF switches\n");
    if tower == 0 {
        s.push_str("tower = \"rigid\"\n");
    } else {
        let _ = writeln!(
            s,
            "tower = \"modal\"\ntower_modes = {tower}\ntower_torsion = false"
        );
    }
    if blades == 0 {
        s.push_str("blades = \"rigid\"\n");
    } else {
        let _ = writeln!(s, "blades = \"modal\"\nblade_modes = {blades}");
    }
    let dt = if on(ed, "DrTrDOF")? {
        "torsion"
    } else {
        "rigid"
    };
    let _ = writeln!(s, "drivetrain = {}", quoted(dt));
    Ok(s)
}

/// The spec's text. `aero` is the `[aero]` keys that follow AeroDyn's switches, `hub_height`
/// the turbine's (m).
pub(super) fn spec(
    fst: &InputFile,
    ed: &InputFile,
    aero: &str,
    hub_height: f64,
    notes: &mut Vec<String>,
) -> Result<String, TurbineError> {
    let name = std::path::Path::new(&fst.origin)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "imported".into());
    let tmax = fst.number("TMax")?;
    let mut wind = 12.0;
    let mut shear = 0.2;
    let mut turbulence = String::new();
    match super::first_path(fst, &["InflowFile"]).ok().flatten() {
        Some(path) => match InputFile::read(&path) {
            Ok(ifw) => {
                let kind = ifw.integer("WindType")?;
                let exp = if ifw.find("PLExp").is_some() {
                    "PLExp"
                } else {
                    "PLexp"
                };
                shear = ifw.number(exp)?;
                let ref_ht = ifw.number("RefHt")?;
                if (ref_ht - hub_height).abs() > 0.01 {
                    notes.push(format!(
                        "{}: RefHt {ref_ht} m is not the hub height {hub_height:.3} m; gale's wind speeds and shear are referred to the hub height",
                        ifw.origin
                    ));
                }
                match kind {
                    1 => wind = ifw.number("HWindSpeed")?,
                    3 => {
                        let bts = ifw.path("FileName_BTS")?.ok_or_else(|| {
                            ifw.err("FileName_BTS", "WindType 3 names no TurbSim file".into())
                        })?;
                        // spec.toml lives elsewhere: the path must not be relative.
                        let bts = std::path::absolute(&bts).unwrap_or(bts);
                        let _ = writeln!(
                            turbulence,
                            "\n[turbulence]   # InflowWind WindType 3\nbts = {}",
                            quoted(&bts.display().to_string())
                        );
                        notes.push(format!(
                            "{}: a TurbSim field ({}); spec.toml names it by the path as found, and its wind_speeds entry must be the field's mean hub-height speed (12 m/s is written; check it)",
                            ifw.origin,
                            bts.display()
                        ));
                    }
                    k => notes.push(format!(
                        "{}: WindType {k} is not read; spec.toml has steady wind at 12 m/s",
                        ifw.origin
                    )),
                }
            }
            Err(e) => notes.push(format!(
                "InflowWind not read ({e}); spec.toml has steady wind at 12 m/s"
            )),
        },
        None => notes.push(format!(
            "{}: no InflowFile; spec.toml has steady wind at 12 m/s",
            fst.origin
        )),
    }
    let mut s = format!(
        "# A spec that follows the OpenFAST model {} (gale import): one case; widen wind_speeds,\n# seeds and duration_s for a sweep. See docs/specs-and-outputs.md.\n",
        fst.origin
    );
    let _ = writeln!(s, "name = {}", quoted(&name));
    s.push_str("turbine = \"turbine.toml\"\n");
    let _ = writeln!(s, "wind_speeds = [{}]", num(wind));
    s.push_str("seeds = 1\n");
    let _ = writeln!(s, "duration_s = {}   # .fst TMax", num(tmax));
    s.push_str(
        "transient_s = 0.0\ndt_s = 0.0125   # gale's RK4 step (the .fst's DT is OpenFAST's)\n",
    );
    let _ = writeln!(
        s,
        "\n[initial]   # ElastoDyn's initial conditions\nrotor_speed_rpm = {}\npitch_deg = {}",
        num(ed.number("RotSpeed")?),
        num(ed.number("BlPitch(1)")?)
    );
    s.push_str(&model(ed, notes)?);
    let _ = writeln!(
        s,
        "\n[aero]   # AeroDyn's switches, InflowWind's shear\n{aero}shear = \"power\"\nshear_exponent = {}",
        num(shear)
    );
    s.push_str(&turbulence);
    Ok(s)
}
