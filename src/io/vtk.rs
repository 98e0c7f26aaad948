//! The deflected turbine as VTK PolyData for ParaView: one `.vtp` file per frame (lines
//! through the tower, the shaft and each blade; ASCII XML, VTK's "PolyData" format 0.1) and
//! a `.pvd` collection that indexes them by time, as OpenFAST's WrVTK output is viewed.
//!
//! Geometry (ground frame of the kernels: x downwind, z up, m): the tower's nodes at their
//! heights displaced by Σ qᵢ φᵢ(z) (`TowerNode::phi_x`, `phi_y`; the base and the top only
//! where the turbine has no tower-aerodynamics nodes, the top moved by the modes' tower-top
//! translation), the rotor centre moved by the tower top's translation and rotation, and
//! each blade from the hub radius to its elements, moved by Σ bⱼ φⱼ along the pitched blade
//! axes, exactly as `kernel::aero::rotor_loads` places its elements. Point data:
//! `deflection` (m), each point's distance from its undeflected place.

use std::fmt::Write as _;
use std::path::Path;

use crate::kernel::aero::{blade_axes, blade_frame};
use crate::kernel::dynamics::hub_shape;
use crate::kernel::types::{InstanceState, MAX_BLADE_MODES, MAX_TOWER_MODES};
use crate::model::ModelData;

/// One frame: points and the polylines through them.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Point coordinates (m).
    pub points: Vec<[f32; 3]>,
    /// Each point's displacement from its undeflected position (m).
    pub deflection: Vec<f32>,
    /// Polylines: tower, shaft (tower top to rotor centre), then one per blade; point indices.
    pub lines: Vec<Vec<u32>>,
}

fn add(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(a: [f32; 3], k: f32) -> [f32; 3] {
    [a[0] * k, a[1] * k, a[2] * k]
}

fn norm(a: [f32; 3]) -> f32 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

impl Frame {
    fn push_line(&mut self, pts: &[([f32; 3], [f32; 3])]) {
        let first = self.points.len() as u32;
        for (p, d) in pts {
            self.points.push(add(*p, *d));
            self.deflection.push(norm(*d));
        }
        self.lines.push((first..first + pts.len() as u32).collect());
    }
}

/// The turbine of `m` in state `s`: the frame's geometry.
pub fn frame(m: &ModelData, s: &InstanceState) -> Frame {
    let p = &m.params;
    let nt = p.n_tower_modes as usize;
    let mut f = Frame {
        points: Vec::new(),
        deflection: Vec::new(),
        lines: Vec::new(),
    };
    // Tower: nodes (base to top) with the modes' displacements there.
    // Tower-top and rotor-centre translations, as the kernels carry them.
    let mut u = [0.0f32; 3];
    let mut hub_d = [0.0f32; 3];
    for i in 0..nt.min(MAX_TOWER_MODES) {
        let md = p.tower_modes[i];
        u = add(u, scale([md.ux, md.uy, md.uz], s.q[i]));
        hub_d = add(hub_d, scale(hub_shape(p, i), s.q[i]));
    }
    let top = [0.0, 0.0, p.top_height];
    let mut tower: Vec<([f32; 3], [f32; 3])> = Vec::new();
    if let Some(last) = m.tower.last() {
        let base = p.top_height - last.z;
        for node in &m.tower {
            let mut d = [0.0f32; 3];
            for i in 0..nt {
                d[0] += s.q[i] * node.phi_x[i];
                d[1] += s.q[i] * node.phi_y[i];
            }
            tower.push(([0.0, 0.0, base + node.z], d));
        }
    } else {
        tower.push(([0.0, 0.0, 0.0], [0.0; 3]));
    }
    tower.push((top, u));
    f.push_line(&tower);
    // Shaft: tower top to the rotor centre, carried by the top's translation and rotation.
    let hub = add(top, [p.hub_dx, 0.0, p.hub_dz]);
    f.push_line(&[(top, u), (hub, hub_d)]);
    // Blades: hub radius, then every element, along the coned blade, deflected by the modes.
    let (cp, sp) = (s.pitch.cos(), s.pitch.sin());
    let nbm = p.n_blade_modes as usize;
    for b in 0..p.n_blades as usize {
        let psi = s.azimuth + 2.0 * std::f32::consts::PI * b as f32 / p.n_blades as f32;
        let fr = blade_frame(p, psi);
        let ax = blade_axes(&fr, cp, sp);
        let mut pts = vec![(add(hub, scale(fr.eb, p.r_hub)), hub_d)];
        for el in &m.elements {
            let mut d = hub_d;
            for j in 0..nbm.min(MAX_BLADE_MODES) {
                let q = s.bq[b * MAX_BLADE_MODES + j];
                d = add(d, scale(ax[0], q * el.phi_x[j]));
                d = add(d, scale(ax[1], q * el.phi_y[j]));
            }
            pts.push((add(hub, scale(fr.eb, el.r)), d));
        }
        f.push_line(&pts);
    }
    f
}

/// The frame as a VTK XML PolyData document.
pub fn vtp(f: &Frame) -> String {
    let mut s = String::new();
    let n_conn: usize = f.lines.iter().map(Vec::len).sum();
    let _ = write!(
        s,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
        f.points.len(),
        f.lines.len()
    );
    s.push_str("<PointData Scalars=\"deflection\">\n<DataArray type=\"Float32\" Name=\"deflection\" format=\"ascii\">\n");
    for d in &f.deflection {
        let _ = write!(s, "{d:e} ");
    }
    s.push_str("\n</DataArray>\n</PointData>\n<Points>\n<DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for p in &f.points {
        let _ = writeln!(s, "{:e} {:e} {:e}", p[0], p[1], p[2]);
    }
    s.push_str("</DataArray>\n</Points>\n<Lines>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
    for l in &f.lines {
        for i in l {
            let _ = write!(s, "{i} ");
        }
    }
    let _ = write!(
        s,
        "\n</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n"
    );
    let mut off = 0;
    for l in &f.lines {
        off += l.len();
        let _ = write!(s, "{off} ");
    }
    debug_assert_eq!(off, n_conn);
    s.push_str("\n</DataArray>\n</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n");
    s
}

/// A `.pvd` collection of `(time (s), file name relative to the .pvd)`.
pub fn pvd(frames: &[(f64, String)]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n",
    );
    for (t, file) in frames {
        // Step times are whole multiples of the step: shown to the nanosecond.
        let t = (t * 1e9).round() / 1e9;
        let _ = writeln!(
            s,
            "<DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"{file}\"/>"
        );
    }
    s.push_str("</Collection>\n</VTKFile>\n");
    s
}

/// Writes frames into a directory as they come, then the `.pvd` index: every file atomic.
#[derive(Debug)]
pub struct VtkWriter {
    dir: std::path::PathBuf,
    stem: String,
    frames: Vec<(f64, String)>,
}

impl VtkWriter {
    /// A writer into `dir` (created), files named `<stem>.<n>.vtp` and `<stem>.pvd`.
    pub fn new(dir: &Path, stem: &str) -> std::io::Result<VtkWriter> {
        std::fs::create_dir_all(dir)?;
        Ok(VtkWriter {
            dir: dir.to_path_buf(),
            stem: stem.to_string(),
            frames: Vec::new(),
        })
    }

    /// Writes the frame at `time` (s).
    pub fn write(&mut self, time: f64, f: &Frame) -> std::io::Result<()> {
        let name = format!("{}.{:05}.vtp", self.stem, self.frames.len());
        super::write_atomic(&self.dir.join(&name), vtp(f).as_bytes())?;
        self.frames.push((time, name));
        Ok(())
    }

    /// Writes the `.pvd` index; returns its path and the number of frames.
    pub fn finish(self) -> std::io::Result<(std::path::PathBuf, usize)> {
        let p = self.dir.join(format!("{}.pvd", self.stem));
        super::write_atomic(&p, pvd(&self.frames).as_bytes())?;
        Ok((p, self.frames.len()))
    }
}
