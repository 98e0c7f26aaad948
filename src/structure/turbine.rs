//! FEM models of a turbine's tower and blade from its turbine definition.

use super::fem::{BeamFem, Mesh, NodeMass};
use super::section::StructureError;
use crate::turbine::Turbine;

/// What the tower top carries in the tower model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TopMass {
    /// The `[tower_top]` rigid body: mass, centre-of-mass offset and inertias.
    RigidBody,
    /// The `[tower_top]` mass as a point mass at the tower top (no offset, no inertia).
    PointMass,
    /// Nothing: the bare tower.
    None,
    /// The rigid body less the rotor's polar inertia about the shaft, taken as the x axis (the
    /// coupled model spins the rotor and generator on their own degrees of freedom, so their
    /// inertia about the shaft must not also roll rigidly with the nacelle).
    NacelleWithSpinningRotor,
}

/// Default number of tower elements (ElastoDyn's TwrNodes for the NREL 5-MW is 20).
pub const TOWER_ELEMENTS: usize = 20;
/// Default longest blade element (m): every blade station is a node, longer intervals split.
pub const BLADE_MAX_ELEMENT_M: f64 = 1.5;

fn missing(section: &str) -> StructureError {
    StructureError::Properties {
        what: "turbine".into(),
        message: format!("has no [{section}] section in turbine.toml"),
    }
}

/// The tower as a clamped-free beam with `elements` elements (at least one per station
/// interval) and the tower-top mass as chosen.
pub fn tower_fem(
    turbine: &Turbine,
    top: TopMass,
    elements: usize,
) -> Result<BeamFem, StructureError> {
    let props = turbine.tower.as_ref().ok_or_else(|| missing("tower"))?;
    let mesh = Mesh::stations(props, props.length() / elements.max(1) as f64);
    let top_node = mesh.nodes.len() - 1;
    let masses = match top {
        TopMass::None => vec![],
        TopMass::RigidBody | TopMass::PointMass | TopMass::NacelleWithSpinningRotor => {
            let t = turbine
                .tower_top
                .as_ref()
                .ok_or_else(|| missing("tower_top"))?;
            let rigid = top != TopMass::PointMass;
            let mut inertia = if rigid { t.inertia_kg_m2 } else { [0.0; 3] };
            if top == TopMass::NacelleWithSpinningRotor {
                inertia[0] -= turbine.rotor.inertia_kg_m2;
                if inertia[0] <= 0.0 {
                    return Err(StructureError::Properties {
                        what: "tower_top".into(),
                        message: format!(
                            "inertia_kg_m2[0] = {} kg·m² must exceed the rotor inertia {} kg·m² (it includes the rotor's polar inertia)",
                            t.inertia_kg_m2[0], turbine.rotor.inertia_kg_m2
                        ),
                    });
                }
            }
            vec![NodeMass {
                node: top_node,
                mass: t.mass_kg,
                offset: if rigid { t.cm_offset_m } else { [0.0; 3] },
                inertia,
            }]
        }
    };
    BeamFem::build(props, &mesh, &masses, None)
}

/// One blade as a clamped-free beam rotating about the shaft at hub radius, elements no longer
/// than `max_element_m` (m).
pub fn blade_fem(turbine: &Turbine, max_element_m: f64) -> Result<BeamFem, StructureError> {
    let props = turbine
        .blade_structure
        .as_ref()
        .ok_or_else(|| missing("blade_structure"))?;
    let mesh = Mesh::stations(props, max_element_m);
    BeamFem::build(props, &mesh, &[], Some(turbine.rotor.hub_radius_m))
}
