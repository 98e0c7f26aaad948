//! Structural data of a turbine: the `[tower]`, `[tower_top]` and `[blade_structure]` sections
//! of `turbine.toml` and the station tables they name (gale CSV or ElastoDyn files).

use serde::Deserialize;

use super::TurbineError;
use super::elastodyn;
use super::parse::{Source, number, rows};
use crate::structure::{BeamProperties, BeamStation};

/// Format of a structural table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TableFormat {
    /// gale's own CSV (header documented in docs/model.md).
    Csv,
    /// An OpenFAST ElastoDyn tower or blade file.
    Elastodyn,
}

/// Section `[tower]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TowerSpec {
    /// Station table, relative to the turbine file.
    pub file: String,
    /// Format of `file`.
    pub format: TableFormat,
    /// Tower height above its base (m); ElastoDyn's TowerHt − TowerBsHt.
    pub height_m: f64,
    /// Modal damping ratio (-); required for CSV, taken from the file for ElastoDyn (TwrFADmp(1))
    /// unless given here.
    pub damping_ratio: Option<f64>,
    /// What `damping_ratio` is the ratio of; `tower_alone` for an ElastoDyn table unless
    /// given, `coupled_mode` for a CSV table.
    pub damping_basis: Option<DampingBasis>,
}

/// What a tower's modal damping ratio ζ is the ratio of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DampingBasis {
    /// Of each mode of the tower carrying its top body: damping 2 ζ ω per unit modal mass.
    CoupledMode,
    /// Of the tower's mode without its top body, as ElastoDyn defines TwrFADmp and TwrSSDmp:
    /// the damping coefficient 2 ζ k / ω_bare stays when the body is added, where
    /// ω_bare² = k / m_bare is the Rayleigh quotient of the mode shape on the tower's own
    /// mass. Per unit modal mass that is 2 ζ ω √(m_bare / m), so the coupled mode's ratio is
    /// ζ √(m_bare / m): 0.35 ζ for the NREL 5-MW's first tower modes.
    TowerAlone,
}

/// Section `[tower_top]`: the rigid body (nacelle and rotor) carried by the tower top.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TowerTopSpec {
    /// Mass (kg).
    pub mass_kg: f64,
    /// Centre of mass from the tower top, x downwind, y lateral, z up (m).
    pub cm_offset_m: [f64; 3],
    /// Inertias about the centre of mass about x, y, z (kg·m²).
    pub inertia_kg_m2: [f64; 3],
}

/// Section `[blade_structure]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BladeStructureSpec {
    /// Station table, relative to the turbine file.
    pub file: String,
    /// Format of `file`.
    pub format: TableFormat,
    /// Modal damping ratio (-); required for CSV, from BldFlDmp(1) for ElastoDyn unless given.
    pub damping_ratio: Option<f64>,
    /// Factor on the mass per length (ElastoDyn AdjBlMs; for ElastoDyn files the file's own
    /// factor is used and this must be absent) (-).
    pub mass_factor: Option<f64>,
}

const TOWER_HEADER: [&str; 9] = [
    "height_m",
    "mass_kg_m",
    "fa_ei_nm2",
    "ss_ei_nm2",
    "ea_n",
    "gj_nm2",
    "polar_inertia_kg_m",
    "diameter_m",
    "wall_m",
];
const BLADE_HEADER: [&str; 8] = [
    "span_m",
    "mass_kg_m",
    "flap_ei_nm2",
    "edge_ei_nm2",
    "ea_n",
    "gj_nm2",
    "polar_inertia_kg_m",
    "twist_deg",
];

fn value_err(src: &Source, field: &str, message: String) -> TurbineError {
    TurbineError::Value {
        path: src.origin.clone(),
        field: field.into(),
        message,
    }
}

fn csv_stations(src: &Source, header: &[&str]) -> Result<Vec<BeamStation>, TurbineError> {
    let mut out = Vec::new();
    for (line, f) in rows(src, header)? {
        let v: Vec<f64> = header
            .iter()
            .zip(&f)
            .map(|(h, t)| number(src, line, h, t))
            .collect::<Result<_, _>>()?;
        let twist = if header == BLADE_HEADER {
            v[7].to_radians()
        } else {
            0.0
        };
        out.push((
            line,
            BeamStation {
                s: v[0],
                mass: v[1],
                ei1: v[2],
                ei2: v[3],
                ea: v[4],
                gj: v[5],
                polar_inertia: v[6],
                twist,
            },
        ));
    }
    for w in out.windows(2) {
        if w[1].1.s <= w[0].1.s {
            return Err(TurbineError::Table {
                path: src.origin.clone(),
                line: w[1].0,
                message: format!("{} must increase from row to row", header[0]),
            });
        }
    }
    for (line, st) in &out {
        for (name, v) in
            header[1..7]
                .iter()
                .zip([st.mass, st.ei1, st.ei2, st.ea, st.gj, st.polar_inertia])
        {
            if v <= 0.0 {
                return Err(TurbineError::Table {
                    path: src.origin.clone(),
                    line: *line,
                    message: format!("column `{name}`: expected a positive number, found {v}"),
                });
            }
        }
    }
    Ok(out.into_iter().map(|(_, s)| s).collect())
}

/// The damping ratio: `given` in the turbine file `src` under `field`, else `from_file`, the
/// first mode's damping of the ElastoDyn table `table` (whose name an error then gives).
fn damping(
    src: &Source,
    field: &str,
    given: Option<f64>,
    from_file: Option<f64>,
    table: &Source,
) -> Result<f64, TurbineError> {
    let d = given.or(from_file).ok_or_else(|| {
        value_err(
            src,
            field,
            "missing: give the modal damping ratio (-), e.g. 0.01".into(),
        )
    })?;
    if !(0.0..1.0).contains(&d) {
        let (at, what) = match given {
            Some(_) => (src, field.to_string()),
            None => (table, format!("{field} (its first mode's damping, in %)")),
        };
        return Err(value_err(
            at,
            &what,
            format!("expected 0 <= ratio < 1, found {d}"),
        ));
    }
    Ok(d)
}

/// Tower properties from `[tower]` and its table, with the basis of their damping ratio.
/// `turbine` is the turbine file (for errors).
pub(super) fn tower(
    turbine: &Source,
    spec: &TowerSpec,
    table: &Source,
) -> Result<(BeamProperties, DampingBasis), TurbineError> {
    if !spec.height_m.is_finite() || spec.height_m <= 0.0 {
        return Err(value_err(
            turbine,
            "tower.height_m",
            format!("expected a positive height, found {}", spec.height_m),
        ));
    }
    let basis = spec.damping_basis.unwrap_or(match spec.format {
        TableFormat::Csv => DampingBasis::CoupledMode,
        TableFormat::Elastodyn => DampingBasis::TowerAlone,
    });
    let (mut stations, axial_torsion, file_damping) = match spec.format {
        TableFormat::Csv => (csv_stations(table, &TOWER_HEADER)?, true, None),
        TableFormat::Elastodyn => {
            let t = elastodyn::tower(table)?;
            (t.stations, false, Some(t.damping_ratio))
        }
    };
    if spec.format == TableFormat::Elastodyn {
        for s in &mut stations {
            s.s *= spec.height_m;
        }
    }
    if stations.len() < 2 {
        return Err(value_err(
            table,
            "stations",
            format!(
                "{} station(s); the tower needs at least 2, from the base to the top",
                stations.len()
            ),
        ));
    }
    let top = stations.last().map_or(0.0, |s| s.s);
    if (top - spec.height_m).abs() > 1e-6 * spec.height_m || stations[0].s.abs() > 1e-9 {
        return Err(value_err(
            table,
            "height_m",
            format!(
                "the stations must run from 0 to tower.height_m = {} m ({}), found {} to {top} m",
                spec.height_m, turbine.origin, stations[0].s
            ),
        ));
    }
    let props = BeamProperties {
        name: "tower".into(),
        stations,
        axial: axial_torsion,
        torsion: axial_torsion,
        damping_ratio: damping(
            turbine,
            "tower.damping_ratio",
            spec.damping_ratio,
            file_damping,
            table,
        )?,
    };
    Ok((props, basis))
}

/// Blade properties from `[blade_structure]` and its table; `length` is the blade length (m).
pub(super) fn blade(
    turbine: &Source,
    spec: &BladeStructureSpec,
    table: &Source,
    length: f64,
) -> Result<BeamProperties, TurbineError> {
    let (mut stations, axial_torsion, file_damping, factor) = match spec.format {
        TableFormat::Csv => (
            csv_stations(table, &BLADE_HEADER)?,
            true,
            None,
            spec.mass_factor.unwrap_or(1.0),
        ),
        TableFormat::Elastodyn => {
            if spec.mass_factor.is_some() {
                return Err(value_err(
                    turbine,
                    "blade_structure.mass_factor",
                    "an ElastoDyn blade file carries its own AdjBlMs; remove this key".into(),
                ));
            }
            let b = elastodyn::blade(table)?;
            let mut st = b.stations;
            for s in &mut st {
                s.s *= length;
            }
            (st, false, Some(b.damping_ratio), 1.0)
        }
    };
    if !factor.is_finite() || factor <= 0.0 {
        return Err(value_err(
            turbine,
            "blade_structure.mass_factor",
            format!("expected a positive factor, found {factor}"),
        ));
    }
    for s in &mut stations {
        s.mass *= factor;
        s.polar_inertia *= factor;
    }
    if stations.len() < 2 {
        return Err(value_err(
            table,
            "stations",
            format!(
                "{} station(s); the blade needs at least 2, from the root to the tip",
                stations.len()
            ),
        ));
    }
    let tip = stations.last().map_or(0.0, |s| s.s);
    if (tip - length).abs() > 1e-3 || stations[0].s.abs() > 1e-9 {
        return Err(value_err(
            table,
            "span_m",
            format!(
                "the stations must run from the root (0 m) to the tip ({length} m = rotor.tip_radius_m - rotor.hub_radius_m of {}), found {} to {tip} m",
                turbine.origin, stations[0].s
            ),
        ));
    }
    if let Some(last) = stations.last_mut() {
        last.s = length;
    }
    Ok(BeamProperties {
        name: "blade".into(),
        stations,
        axial: axial_torsion,
        torsion: axial_torsion,
        damping_ratio: damping(
            turbine,
            "blade_structure.damping_ratio",
            spec.damping_ratio,
            file_damping,
            table,
        )?,
    })
}

/// Checks `[tower_top]`.
pub(super) fn tower_top(turbine: &Source, spec: &TowerTopSpec) -> Result<(), TurbineError> {
    if !spec.mass_kg.is_finite() || spec.mass_kg < 0.0 {
        return Err(value_err(
            turbine,
            "tower_top.mass_kg",
            format!("expected >= 0, found {}", spec.mass_kg),
        ));
    }
    if spec
        .inertia_kg_m2
        .iter()
        .any(|v| !v.is_finite() || *v < 0.0)
    {
        return Err(value_err(
            turbine,
            "tower_top.inertia_kg_m2",
            "expected three inertias >= 0 (kg·m²)".into(),
        ));
    }
    Ok(())
}
