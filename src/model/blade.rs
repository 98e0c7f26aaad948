//! The blade part of the coupled model: the first modes of the FEM blade (clamped at the hub,
//! `[blade_structure]`), with the sums of their inertial loads that couple them with the
//! rigid-body motion, their shapes at the aerodynamic nodes and at the tip.

use super::ModelError;
use super::tower::{inertial_loads, interpolate};
use crate::kernel::types::{BladeMode, Element, MAX_BLADE_MODES};
use crate::structure::turbine::{BLADE_MAX_ELEMENT_M, blade_fem};
use crate::structure::{Component, ModalData, NODE_DOF, UX, UY};
use crate::turbine::Turbine;

/// The blade part of the kernel data.
#[derive(Clone, Debug)]
pub struct BladeData {
    /// The modes, `MAX_BLADE_MODES` entries, unused ones zero.
    pub modes: [BladeMode; MAX_BLADE_MODES],
    /// Modal data of the blade (for reports and tests).
    pub modal: Option<ModalData>,
}

/// Span over which the mode shapes' slopes at an element are taken (m).
pub const SLOPE_SPAN_M: f64 = 1.0;

/// The first `n` modes of the blade of `turbine`; `elements` (the aerodynamic nodes, radius
/// from the rotor centre) receive each mode's shape and slope at their span.
pub fn blade_data(
    turbine: &Turbine,
    n: usize,
    elements: &mut [Element],
) -> Result<BladeData, ModelError> {
    let mut modes = [BladeMode::default(); MAX_BLADE_MODES];
    if n == 0 {
        return Ok(BladeData { modes, modal: None });
    }
    let err = |message: String| ModelError::Setting {
        field: "model.blade_modes",
        message,
    };
    if n > MAX_BLADE_MODES {
        return Err(err(format!(
            "at most {MAX_BLADE_MODES} blade modes, asked for {n}"
        )));
    }
    if turbine.blade_structure.is_none() {
        return Err(err(
            "flexible blades need the [blade_structure] section of turbine.toml".into(),
        ));
    }
    let fem = blade_fem(turbine, BLADE_MAX_ELEMENT_M).map_err(|e| err(e.to_string()))?;
    let modal = ModalData::reduce(&fem, Component::Blade, n).map_err(|e| err(e.to_string()))?;
    let r_hub = turbine.rotor.hub_radius_m;
    let nodes = &fem.mesh.nodes;
    let tip = nodes.len() - 1;
    for (j, mode) in modes.iter_mut().take(n).enumerate() {
        let phi: Vec<f64> = modal.phi.iter().map(|row| row[j]).collect();
        let loads = inertial_loads(&fem, &phi);
        let mut sums = [0.0f64; 6];
        for (node, s) in nodes.iter().enumerate() {
            let lx = loads[node * NODE_DOF + UX];
            let ly = loads[node * NODE_DOF + UY];
            sums[0] += lx;
            sums[1] += ly;
            sums[2] += (r_hub + s) * lx;
            sums[3] += (r_hub + s) * ly;
            sums[4] += s * lx;
            sums[5] += s * ly;
        }
        let mut kc = [0.0f32; MAX_BLADE_MODES];
        for (l, v) in kc.iter_mut().take(n).enumerate() {
            *v = modal.centrifugal_stiffness[j][l] as f32;
        }
        *mode = BladeMode {
            w2: modal.stiffness[j][j] as f32,
            c: modal.damping[j][j] as f32,
            kc,
            ax: sums[0] as f32,
            ay: sums[1] as f32,
            bx: sums[2] as f32,
            by: sums[3] as f32,
            sx: sums[4] as f32,
            sy: sums[5] as f32,
            tip_x: phi[tip * NODE_DOF + UX] as f32,
            tip_y: phi[tip * NODE_DOF + UY] as f32,
            ..BladeMode::default()
        };
        for el in elements.iter_mut() {
            let s = (el.r as f64 - r_hub).clamp(0.0, nodes[tip]);
            el.phi_x[j] = interpolate(nodes, &phi, UX, s) as f32;
            el.phi_y[j] = interpolate(nodes, &phi, UY, s) as f32;
            // Slope along the span: central difference over SLOPE_SPAN_M, one-sided at the
            // root and tip.
            let (a, b) = (
                (s - 0.5 * SLOPE_SPAN_M).max(0.0),
                (s + 0.5 * SLOPE_SPAN_M).min(nodes[tip]),
            );
            let slope = |dof| {
                (interpolate(nodes, &phi, dof, b) - interpolate(nodes, &phi, dof, a)) / (b - a)
            };
            el.dphi_x[j] = slope(UX) as f32;
            el.dphi_y[j] = slope(UY) as f32;
        }
    }
    Ok(BladeData {
        modes,
        modal: Some(modal),
    })
}
