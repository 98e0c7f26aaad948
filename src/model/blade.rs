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
    let shapes: Vec<Vec<f64>> = (0..n)
        .map(|j| modal.phi.iter().map(|row| row[j]).collect())
        .collect();
    axial_reduction(nodes, &shapes, r_hub, elements);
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

/// The mode pairs of [`Element::ax_red`]: (0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2).
pub const AX_RED_PAIRS: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];

/// Each element's axial-reduction integrals (`Element::ax_red`): ½ ∫₀ˢ (φx'_j φx'_k +
/// φy'_j φy'_k) ds from the root to its span s, over the FEM mesh with each segment's slope
/// (the shapes are linear between nodes here), linear in s between the nodes.
fn axial_reduction(nodes: &[f64], shapes: &[Vec<f64>], r_hub: f64, elements: &mut [Element]) {
    let mut cum = vec![[0.0f64; 6]; nodes.len()];
    for i in 1..nodes.len() {
        let ds = nodes[i] - nodes[i - 1];
        let slope = |j: usize, dof: usize| {
            shapes.get(j).map_or(0.0, |phi| {
                (phi[i * NODE_DOF + dof] - phi[(i - 1) * NODE_DOF + dof]) / ds
            })
        };
        cum[i] = cum[i - 1];
        for (p, &(j, k)) in AX_RED_PAIRS.iter().enumerate() {
            let prod = slope(j, UX) * slope(k, UX) + slope(j, UY) * slope(k, UY);
            cum[i][p] += 0.5 * prod * ds;
        }
    }
    let tip = nodes.len() - 1;
    for el in elements.iter_mut() {
        let s = (el.r as f64 - r_hub).clamp(0.0, nodes[tip]);
        let (k, t) = super::tower::bracket(nodes, s);
        for (p, g) in el.ax_red.iter_mut().enumerate() {
            *g = (cum[k - 1][p] * (1.0 - t) + cum[k][p] * t) as f32;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against the closed form: for φ = (s/L)² along x, ½ ∫₀ˢ (φ')² ds = (2/3) s³/L⁴; for
    /// φ = (s/L)³ along y, ½ ∫₀ˢ (φ')² = (9/10) s⁵/L⁶; the cross term of shapes along x and y
    /// is 0, and of (s/L)² and (s/L)³ both along x it is (3/4) s⁴/L⁵. The FEM's shapes
    /// are taken linear between nodes (0.5 m apart here), so the sums carry O(h²).
    #[test]
    fn axial_reduction_matches_the_closed_form() {
        let l = 50.0f64;
        let nodes: Vec<f64> = (0..=100).map(|i| l * i as f64 / 100.0).collect();
        let shape = |f: &dyn Fn(f64) -> [f64; 2]| -> Vec<f64> {
            let mut v = vec![0.0; nodes.len() * NODE_DOF];
            for (i, &s) in nodes.iter().enumerate() {
                let [x, y] = f(s / l);
                v[i * NODE_DOF + UX] = x;
                v[i * NODE_DOF + UY] = y;
            }
            v
        };
        let shapes = vec![
            shape(&|u| [u * u, 0.0]),
            shape(&|u| [0.0, u * u * u]),
            shape(&|u| [u * u * u, 0.0]),
        ];
        let r_hub = 2.0;
        let mut el = [Element {
            r: (r_hub + 40.0) as f32,
            ..Element::default()
        }];
        axial_reduction(&nodes, &shapes, r_hub, &mut el);
        let s = 40.0f64;
        let expect = [
            2.0 / 3.0 * s.powi(3) / l.powi(4),
            0.0,
            0.5 * 1.5 * s.powi(4) / l.powi(5),
            0.9 * s.powi(5) / l.powi(6),
            0.0,
            0.9 * s.powi(5) / l.powi(6),
        ];
        for (p, (&got, want)) in el[0].ax_red.iter().zip(expect).enumerate() {
            assert!(
                (got as f64 - want).abs() <= 1e-3 * want.abs() + 1e-9,
                "pair {:?}: {got} vs {want}",
                AX_RED_PAIRS[p]
            );
        }
    }
}
