//! Assembly of a clamped-free beam: mesh, global stiffness and mass, point masses, the
//! centrifugal stiffness of a rotating blade, and static solutions.

use nalgebra::{DMatrix, DVector, Matrix3};

use super::element;
use super::section::{BeamProperties, BeamStation, StructureError};
use super::{NODE_DOF, RZ, UZ};

/// Node positions along the beam axis (m), root first.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Node positions from the root (m), strictly increasing, the first 0.
    pub nodes: Vec<f64>,
}

impl Mesh {
    /// `n` equal elements over length `l` (m).
    pub fn uniform(l: f64, n: usize) -> Mesh {
        Mesh {
            nodes: (0..=n).map(|i| l * i as f64 / n as f64).collect(),
        }
    }

    /// A node at every station, each interval split into equal elements no longer than
    /// `max_len` (m): element properties then never straddle a station.
    pub fn stations(props: &BeamProperties, max_len: f64) -> Mesh {
        let mut nodes = vec![0.0];
        for w in props.stations.windows(2) {
            let len = w[1].s - w[0].s;
            let k = (len / max_len - 1e-9).ceil().max(1.0) as usize;
            for j in 1..=k {
                nodes.push(w[0].s + len * j as f64 / k as f64);
            }
        }
        Mesh { nodes }
    }

    /// Number of elements.
    pub fn elements(&self) -> usize {
        self.nodes.len() - 1
    }
}

/// A rigid body attached to a node: mass, centre-of-mass offset from the node and principal
/// inertias about the centre of mass, all in the beam frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeMass {
    /// Node index (0 is the root).
    pub node: usize,
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass relative to the node (m).
    pub offset: [f64; 3],
    /// Inertias about the centre of mass, about x, y, z (kg·m²).
    pub inertia: [f64; 3],
}

impl NodeMass {
    /// The 6×6 nodal mass matrix: kinetic energy ½ m |v − d×ω|² + ½ ωᵀ J_c ω.
    pub fn matrix(&self) -> [[f64; 6]; 6] {
        let d = self.offset;
        let dx = Matrix3::new(0.0, -d[2], d[1], d[2], 0.0, -d[0], -d[1], d[0], 0.0);
        let jc = Matrix3::from_diagonal(&self.inertia.into());
        let jo = jc - self.mass * dx * dx;
        let mut out = [[0.0; 6]; 6];
        for i in 0..3 {
            out[i][i] = self.mass;
            for j in 0..3 {
                out[i][3 + j] = -self.mass * dx[(i, j)];
                out[3 + i][j] = self.mass * dx[(i, j)];
                out[3 + i][3 + j] = jo[(i, j)];
            }
        }
        out
    }
}

/// A clamped-free FEM beam: matrices over the free DOF (the root's six DOF are fixed, paper
/// eq. 9, as are axial and torsion DOF where the properties do not model them).
#[derive(Debug, Clone)]
pub struct BeamFem {
    /// Beam name for messages.
    pub name: String,
    /// The mesh.
    pub mesh: Mesh,
    /// Global DOF index (node · 6 + dof) of each free DOF, in matrix order.
    pub free: Vec<usize>,
    /// Stiffness over the free DOF (N/m, N, N·m/rad).
    pub k: DMatrix<f64>,
    /// Consistent mass over the free DOF (kg, kg·m, kg·m²).
    pub m: DMatrix<f64>,
    /// Centrifugal stiffness per (rad/s)² of spin about x (tension stiffening minus spin
    /// softening); zero for a beam that does not rotate. K(Ω) = k + Ω²·kc.
    pub kc: DMatrix<f64>,
    /// Modal damping ratio of every mode (-).
    pub damping_ratio: f64,
    /// Mass of the beam and its point masses (kg).
    pub total_mass: f64,
}

impl BeamFem {
    /// Builds the model. `spin_radius`: for a blade, the distance of the root from the spin
    /// axis (m), which sets the centrifugal tension; `None` for a beam that does not rotate.
    pub fn build(
        props: &BeamProperties,
        mesh: &Mesh,
        masses: &[NodeMass],
        spin_radius: Option<f64>,
    ) -> Result<BeamFem, StructureError> {
        props.validate()?;
        let n_nodes = mesh.nodes.len();
        let bad = |message: String| StructureError::Properties {
            what: props.name.clone(),
            message,
        };
        if n_nodes < 2 || (mesh.nodes[n_nodes - 1] - props.length()).abs() > 1e-6 {
            return Err(bad("the mesh must span the beam from root to tip".into()));
        }
        let n = n_nodes * NODE_DOF;
        let mut k = DMatrix::zeros(n, n);
        let mut m = DMatrix::zeros(n, n);
        let mut kc = DMatrix::zeros(n, n);
        // Each element: its section at the midpoint and its length (m).
        let sections: Vec<(BeamStation, f64)> = mesh
            .nodes
            .windows(2)
            .map(|w| (props.at(0.5 * (w[0] + w[1])), w[1] - w[0]))
            .collect();
        // Centrifugal tension per (rad/s)² at the outer end of each element: ∫ m (r0 + s) ds
        // over everything outboard, with each element's (constant) mass per length.
        let mut outboard_of = vec![0.0; sections.len()];
        let mut acc = 0.0;
        for e in (0..sections.len()).rev() {
            outboard_of[e] = acc;
            let (a, l) = (mesh.nodes[e], sections[e].1);
            acc += sections[e].0.mass * l * (spin_radius.unwrap_or(0.0) + a + 0.5 * l);
        }
        for (e, (s, l)) in sections.iter().enumerate() {
            let l = *l;
            let ke = element::stiffness(s, l);
            let me = element::mass(s, l);
            let base = e * NODE_DOF;
            let ge = if let Some(r0) = spin_radius {
                let (a, m) = (mesh.nodes[e], s.mass);
                // Tension at ξ: the outboard elements plus this element beyond x = a + ξ l.
                let n_at = |xi: f64| {
                    let x = a + xi * l;
                    outboard_of[e] + m * (a + l - x) * (r0 + 0.5 * (x + a + l))
                };
                element::geometric_stiffness(&n_at, l) - element::spin_softening(m, l)
            } else {
                element::ElementMatrix::zeros()
            };
            for i in 0..12 {
                for j in 0..12 {
                    k[(base + i, base + j)] += ke[(i, j)];
                    m[(base + i, base + j)] += me[(i, j)];
                    kc[(base + i, base + j)] += ge[(i, j)];
                }
            }
        }
        let mut total_mass: f64 = sections.iter().map(|(s, l)| s.mass * l).sum();
        for pm in masses {
            if pm.node >= n_nodes || pm.node == 0 {
                return Err(bad(format!(
                    "a point mass is attached to node {}, the free nodes are 1..={}",
                    pm.node,
                    n_nodes - 1
                )));
            }
            let mm = pm.matrix();
            let base = pm.node * NODE_DOF;
            for (i, row) in mm.iter().enumerate() {
                for (j, v) in row.iter().enumerate() {
                    m[(base + i, base + j)] += v;
                }
            }
            total_mass += pm.mass;
        }
        let free: Vec<usize> = (NODE_DOF..n)
            .filter(|&g| {
                let d = g % NODE_DOF;
                (props.axial || d != UZ) && (props.torsion || d != RZ)
            })
            .collect();
        let pick = |a: &DMatrix<f64>| {
            DMatrix::from_fn(free.len(), free.len(), |i, j| a[(free[i], free[j])])
        };
        Ok(BeamFem {
            name: props.name.clone(),
            mesh: mesh.clone(),
            k: pick(&k),
            m: pick(&m),
            kc: pick(&kc),
            free,
            damping_ratio: props.damping_ratio,
            total_mass,
        })
    }

    /// Number of free DOF.
    pub fn dof(&self) -> usize {
        self.free.len()
    }

    /// Stiffness at spin speed `omega` (rad/s): k + Ω²·kc.
    pub fn stiffness_at(&self, omega: f64) -> DMatrix<f64> {
        &self.k + &self.kc * (omega * omega)
    }

    /// Free-DOF vector of a load given per node: `loads[node][dof]` (N, N·m).
    pub fn load_vector(&self, loads: &[(usize, [f64; 6])]) -> DVector<f64> {
        let mut f = DVector::zeros(self.dof());
        for (row, g) in self.free.iter().enumerate() {
            for (node, l) in loads {
                if g / NODE_DOF == *node {
                    f[row] += l[g % NODE_DOF];
                }
            }
        }
        f
    }

    /// Global DOF vector (6 per node, root and constrained DOF zero) from a free-DOF vector.
    pub fn expand(&self, q: &DVector<f64>) -> DVector<f64> {
        let mut out = DVector::zeros(self.mesh.nodes.len() * NODE_DOF);
        for (row, &g) in self.free.iter().enumerate() {
            out[g] = q[row];
        }
        out
    }

    /// Row of free DOF `dof` of `node`, if free.
    pub fn row_of(&self, node: usize, dof: usize) -> Option<usize> {
        self.free.iter().position(|&g| g == node * NODE_DOF + dof)
    }

    /// Static solution K q = f over the free DOF (Cholesky; K is positive definite once the root
    /// is clamped).
    pub fn static_solve(&self, f: &DVector<f64>) -> Result<DVector<f64>, StructureError> {
        let chol = self
            .k
            .clone()
            .cholesky()
            .ok_or_else(|| StructureError::Properties {
                what: self.name.clone(),
                message: "the stiffness matrix is not positive definite".into(),
            })?;
        Ok(chol.solve(f))
    }
}
