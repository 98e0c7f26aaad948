//! ElastoDyn's geometry and masses as gale's `[rotor]` and `[tower_top]`: the rotor's inertia
//! and the tower-top body (nacelle, yaw bearing, hub and blades) lumped about its centre of
//! mass, computed from the parts the way ElastoDyn places them.

use std::path::Path;

use super::InputFile;
use crate::turbine::TurbineError;
use crate::turbine::parse::Source;

/// ElastoDyn's rotor and tower geometry, in ElastoDyn's signs.
#[derive(Clone, Debug)]
pub(super) struct Geometry {
    /// Number of blades (-).
    pub blades: u32,
    /// TipRad (m).
    pub tip_radius: f64,
    /// HubRad (m).
    pub hub_radius: f64,
    /// Hub height above ground (m).
    pub hub_height: f64,
    /// ShftTilt (deg), negative with the upwind end up.
    pub shft_tilt_deg: f64,
    /// PreCone (deg), negative coned upwind.
    pub precone_deg: f64,
    /// OverHang (m), negative upwind.
    pub overhang: f64,
    /// HubMass (kg).
    pub hub_mass: f64,
    /// TowerHt − TowerBsHt (m).
    pub tower_height: f64,
    /// TowerBsHt (m).
    pub tower_base: f64,
}

/// Reads the geometry, refusing what gale does not model (platform motion, teeter, furl,
/// unequal precone).
pub(super) fn geometry(ed: &InputFile) -> Result<Geometry, TurbineError> {
    let blades = ed.integer("NumBl")?;
    if !(1..=crate::kernel::types::MAX_BLADES as i64).contains(&blades) {
        return Err(ed.err(
            "NumBl",
            format!(
                "{blades}: expected 1 to {} blades",
                crate::kernel::types::MAX_BLADES
            ),
        ));
    }
    if blades == 2 && ed.flag_or("TeetDOF", false)? {
        return Err(ed.err(
            "TeetDOF",
            "a teetering rotor is not modelled by gale".into(),
        ));
    }
    for k in [
        "PtfmSgDOF",
        "PtfmSwDOF",
        "PtfmHvDOF",
        "PtfmRDOF",
        "PtfmPDOF",
        "PtfmYDOF",
    ] {
        if ed.find(k).is_some() && ed.flag(k)? {
            return Err(ed.err(
                k,
                "platform motion is not modelled by gale (land turbines only)".into(),
            ));
        }
    }
    if ed.flag_or("Furling", false)? {
        return Err(ed.err(
            "Furling",
            "rotor and tail furl are not modelled by gale".into(),
        ));
    }
    let precone = ed.number("PreCone(1)")?;
    for b in 2..=blades {
        let k = format!("PreCone({b})");
        if ed.find(&k).is_some() && (ed.number(&k)? - precone).abs() > 1e-9 {
            return Err(ed.err(
                &k,
                format!("differs from PreCone(1) = {precone}; gale models one precone"),
            ));
        }
    }
    let tilt = ed.number("ShftTilt")?;
    let overhang = ed.number("OverHang")?;
    let tower_ht = ed.number("TowerHt")?;
    let tower_base = ed.number("TowerBsHt")?;
    let twr2shft = ed.number("Twr2Shft")?;
    if tower_ht <= tower_base {
        return Err(ed.err(
            "TowerHt",
            format!("{tower_ht} m must exceed TowerBsHt = {tower_base} m"),
        ));
    }
    let (tip_radius, hub_radius) = (ed.number("TipRad")?, ed.number("HubRad")?);
    let most = crate::turbine::parse::MAX_TIP_RADIUS_M;
    if tip_radius > most {
        return Err(ed.err(
            "TipRad",
            format!("{tip_radius} m: beyond {most} m, larger than any turbine"),
        ));
    }
    if !(hub_radius > 0.0 && tip_radius > hub_radius) {
        return Err(ed.err(
            "HubRad",
            format!("{hub_radius} m: expected 0 < HubRad < TipRad = {tip_radius} m"),
        ));
    }
    if !(-90.0..=90.0).contains(&precone) || !(-90.0..=90.0).contains(&tilt) {
        return Err(ed.err(
            "ShftTilt",
            format!("ShftTilt {tilt} deg and PreCone(1) {precone} deg: expected -90..90 deg"),
        ));
    }
    Ok(Geometry {
        blades: blades as u32,
        tip_radius,
        hub_radius,
        hub_height: tower_ht + twr2shft + overhang * tilt.to_radians().sin(),
        shft_tilt_deg: tilt,
        precone_deg: precone,
        overhang,
        hub_mass: ed.number("HubMass")?,
        tower_height: tower_ht - tower_base,
        tower_base,
    })
}

/// The tower-top body and the rotor's inertia.
#[derive(Clone, Debug)]
pub(super) struct TopBody {
    /// Mass of nacelle, yaw bearing, hub, blades and tip masses (kg).
    pub mass: f64,
    /// Centre of mass from the tower top, x downwind, y lateral, z up (m).
    pub cm: [f64; 3],
    /// Inertias about the centre of mass about x, y, z (kg·m²), the rotor's about the shaft
    /// included.
    pub inertia: [f64; 3],
    /// The rotor's inertia about the shaft (kg·m²): HubIner and the blades.
    pub rotor_inertia: f64,
}

/// Mass, first and second mass moments about the root of one blade (kg, kg·m, kg·m²), summed
/// over ElastoDyn's BldNodes equal elements with the mass per length interpolated at their
/// centres, as ElastoDyn integrates them (its summary's "Mass", "First Mass Moment", "Second
/// Mass Moment"); the tip-brake mass at the tip.
fn blade_moments(ed: &InputFile, blade: &Source, length: f64) -> Result<[f64; 3], TurbineError> {
    let stations = crate::turbine::elastodyn::blade(blade)?.stations;
    let n = ed.integer("BldNodes")?;
    if !(1..=10_000).contains(&n) {
        return Err(ed.err("BldNodes", format!("{n}: expected 1 to 10000 nodes")));
    }
    let dr = length / n as f64;
    let mass_at = |frac: f64| {
        let k = stations
            .partition_point(|s| s.s <= frac)
            .clamp(1, stations.len() - 1);
        let (a, b) = (&stations[k - 1], &stations[k]);
        let t = if b.s > a.s {
            ((frac - a.s) / (b.s - a.s)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        a.mass + t * (b.mass - a.mass)
    };
    let mut m = [0.0; 3];
    for i in 0..n {
        let r = (i as f64 + 0.5) * dr;
        let dm = mass_at(r / length) * dr;
        m[0] += dm;
        m[1] += dm * r;
        m[2] += dm * r * r;
    }
    let tip = ed.number_or("TipMass(1)", 0.0)?;
    m[0] += tip;
    m[1] += tip * length;
    m[2] += tip * length * length;
    Ok(m)
}

/// The tower-top body from ElastoDyn's parts: the nacelle's mass at NacCM (its NacYIner about
/// the yaw axis), the yaw bearing's at the tower top, the hub's at HubCM along the shaft from
/// the rotor apex (HubIner about the shaft), and the blades as ElastoDyn integrates them,
/// coned by PreCone. The blades' and hub's diametral inertia: half the blades' inertia about
/// the shaft (a rotor of three or more equal blades); ElastoDyn gives the nacelle and the hub
/// no inertia about the other axes, and neither does this. The rotor's inertias are taken
/// about x and z, not the tilted shaft's axes (0.8 % of the rotor's, sin² of 5°, for the
/// NREL 5-MW), as gale's tower-top body takes the shaft along x.
/// `blade` is the ElastoDyn blade file.
pub(super) fn tower_top(
    ed: &InputFile,
    g: &Geometry,
    blade: &Source,
) -> Result<TopBody, TurbineError> {
    let length = g.tip_radius - g.hub_radius;
    let [mb, fm, sm] = blade_moments(ed, blade, length)?;
    let nb = g.blades as f64;
    let beta = g.precone_deg.to_radians();
    let (ct, st) = (
        g.shft_tilt_deg.to_radians().cos(),
        g.shft_tilt_deg.to_radians().sin(),
    );
    let rh = g.hub_radius;
    let hub_iner = ed.number("HubIner")?;
    let blades_iner = nb * beta.cos().powi(2) * (sm + 2.0 * rh * fm + rh * rh * mb);
    let rotor_inertia = hub_iner + blades_iner;
    let d = [ct, 0.0, st];
    let twr2shft = ed.number("Twr2Shft")?;
    let apex = [g.overhang * ct, 0.0, twr2shft + g.overhang * st];
    let along = |x: f64| [apex[0] + x * d[0], apex[1], apex[2] + x * d[2]];
    let blade_cm = (rh * mb + fm) / mb;
    let m_nac = ed.number("NacMass")?;
    let nac = [
        ed.number("NacCMxn")?,
        ed.number("NacCMyn")?,
        ed.number("NacCMzn")?,
    ];
    let parts = [
        (m_nac, nac),
        (ed.number("YawBrMass")?, [0.0; 3]),
        (g.hub_mass, along(ed.number("HubCM")?)),
        (nb * mb, along(blade_cm * beta.sin())),
    ];
    let mass: f64 = parts.iter().map(|p| p.0).sum();
    if mass <= 0.0 {
        return Err(ed.err("NacMass", "the tower-top body has no mass".into()));
    }
    let mut cm = [0.0; 3];
    for (m, p) in &parts {
        for k in 0..3 {
            cm[k] += m * p[k] / mass;
        }
    }
    // Own inertias: the rotor's about the shaft on x and its diametral one on y and z (gale's
    // tower-top body takes the shaft as its x axis and removes the rotor's inertia about it,
    // `TopMass::NacelleWithSpinningRotor`), the nacelle's about z.
    let diam = 0.5 * blades_iner;
    let mut inertia = [rotor_inertia, diam, diam];
    inertia[2] += ed.number("NacYIner")? - m_nac * (nac[0] * nac[0] + nac[1] * nac[1]);
    for (m, p) in &parts {
        let r = [p[0] - cm[0], p[1] - cm[1], p[2] - cm[2]];
        inertia[0] += m * (r[1] * r[1] + r[2] * r[2]);
        inertia[1] += m * (r[0] * r[0] + r[2] * r[2]);
        inertia[2] += m * (r[0] * r[0] + r[1] * r[1]);
    }
    let finite = [mass, rotor_inertia]
        .into_iter()
        .chain(cm)
        .chain(inertia)
        .all(f64::is_finite);
    if !finite || mass <= 0.0 || inertia.iter().any(|&i| i < 0.0) {
        return Err(ed.err(
            "NacMass",
            format!(
                "the hub, nacelle, yaw bearing and blades give a tower-top mass of {mass} kg at {cm:?} m with inertias {inertia:?} kg·m²; check HubMass, HubIner, NacMass, NacYIner, NacCMxn/yn/zn, YawBrMass and the masses of the blade file {}",
                blade.origin
            ),
        ));
    }
    Ok(TopBody {
        mass,
        cm,
        inertia,
        rotor_inertia,
    })
}

/// ElastoDyn's degrees of freedom and initial conditions, as notes on what a spec sets.
pub(super) fn dof_notes(ed: &InputFile) -> Result<Vec<String>, TurbineError> {
    let mut on = Vec::new();
    let mut off = Vec::new();
    for k in [
        "FlapDOF1", "FlapDOF2", "EdgeDOF", "DrTrDOF", "GenDOF", "YawDOF", "TwFADOF1", "TwFADOF2",
        "TwSSDOF1", "TwSSDOF2",
    ] {
        if ed.find(k).is_some() {
            if ed.flag(k)? { on.push(k) } else { off.push(k) }
        }
    }
    let mut notes = vec![format!(
        "{}: ElastoDyn DOFs on: {}; off: {}. spec.toml's [model] follows them (gale's defaults add the tower's first torsion mode, which ElastoDyn lacks); gale has no yaw DOF (the nacelle is held)",
        ed.origin,
        if on.is_empty() {
            "none".to_string()
        } else {
            on.join(", ")
        },
        if off.is_empty() {
            "none".to_string()
        } else {
            off.join(", ")
        },
    )];
    notes.push(format!(
        "{}: initial conditions RotSpeed {} rpm, BlPitch(1) {} deg: spec.toml's [initial] sets them; without [initial] gale starts from its own steady state",
        ed.origin,
        ed.string("RotSpeed")?,
        ed.string("BlPitch(1)")?
    ));
    Ok(notes)
}

/// A note where the tower file's damping differs between modes: gale takes TwrFADmp(1) for
/// every mode.
pub(super) fn tower_damping_notes(path: &Path, text: &str) -> Vec<String> {
    let f = InputFile::from_text(&path.display().to_string(), Default::default(), text);
    let keys = ["TwrFADmp(1)", "TwrFADmp(2)", "TwrSSDmp(1)", "TwrSSDmp(2)"];
    let v: Vec<Option<f64>> = keys.iter().map(|k| f.number(k).ok()).collect();
    if v.iter().flatten().any(|x| Some(*x) != v[0]) {
        vec![format!(
            "{}: TwrFADmp/TwrSSDmp differ between modes ({:?} %); gale gives every tower mode TwrFADmp(1)",
            f.origin, v
        )]
    } else {
        Vec::new()
    }
}
