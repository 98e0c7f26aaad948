//! Turbulent inflow of an ensemble: which field each case runs in, generated per batch (IEC
//! Kaimal NTM seeded by the case's seed, one coherence factorisation per wind speed for all
//! seeds) or read from one TurbSim file, and the slices of each chunk the kernels sample.

use std::collections::BTreeMap;
use std::sync::Arc;

use super::cases::Case;
use crate::model::WindLayout;
use crate::wind::bts::Bts;
use crate::wind::field::WindError;
use crate::wind::gust_field::GustParams;
use crate::wind::iec::{Kaimal, ntm_sigma1};
use crate::wind::{FieldSpec, SpilledField, TurbulenceClass, generate_spilled};

/// Where the fields come from.
#[derive(Clone, Debug)]
pub enum WindSource {
    /// Generated per case.
    Generated {
        /// Grid, time and shear; the Kaimal model is set per wind speed.
        template: FieldSpec,
        /// I_ref of the turbulence class (-).
        iref: f64,
    },
    /// One file for every case: (u, v, w) per point, time major.
    File(Arc<Vec<[f32; 3]>>),
    /// A deterministic IEC event, one field per wind speed on the grid `y` × `z` (m).
    Gust {
        /// The event.
        params: GustParams,
        /// Lateral grid positions (m).
        y: Vec<f64>,
        /// Grid heights (m).
        z: Vec<f64>,
    },
}

/// The kernels' layout of an evenly spaced grid at positions `y` and `z` (m, at least two
/// each), `dt` (s) between slices.
fn grid_layout(y: &[f64], z: &[f64], dt: f64) -> WindLayout {
    WindLayout {
        ny: y.len() as u32,
        nz: z.len() as u32,
        y0: y[0],
        z0: z[0],
        dy: y[1] - y[0],
        dz: z[1] - z[0],
        dt,
        t_ahead: 0.0,
        convection: 0.0,
        slowest: 0.0,
    }
}

/// The inflow plan of an ensemble.
#[derive(Clone, Debug)]
pub struct WindPlan {
    /// The grid as the kernels see it.
    pub layout: WindLayout,
    /// Field time steps (-).
    pub nt: usize,
    /// Whether the field repeats after `nt` steps (generated fields and `.bts` ID 8 do; other
    /// files hold their last slice).
    pub periodic: bool,
    /// The fields' origin.
    pub source: WindSource,
}

/// One case's field: the file's velocities in memory, time major (index (it · nz + iz) · ny
/// + iy), or a generated field in a temporary file.
#[derive(Clone, Debug)]
pub enum FieldData {
    /// In memory (a TurbSim file, shared by every case).
    Memory(Arc<Vec<[f32; 3]>>),
    /// Generated and kept on disk.
    Spilled(Arc<SpilledField>),
}

impl WindPlan {
    /// A plan for generated fields covering `duration` (s) of simulation.
    pub fn generated(
        class: TurbulenceClass,
        grid: usize,
        size_m: f64,
        dt_s: f64,
        shear_exponent: f64,
        hub_height_m: f64,
        duration: f64,
    ) -> WindPlan {
        let mut nt = (duration / dt_s).ceil() as usize + 2;
        nt += nt % 2;
        let template = FieldSpec {
            ny: grid,
            nz: grid,
            width_m: size_m,
            height_m: size_m,
            hub_height_m,
            dt_s,
            nt,
            shear_exponent,
            kaimal: Kaimal::new(1.0, 0.0, hub_height_m),
        };
        let (y, z) = template.grid();
        WindPlan {
            layout: grid_layout(&y, &z, dt_s),
            nt,
            periodic: true,
            source: WindSource::Generated {
                template,
                iref: class.iref(),
            },
        }
    }

    /// A plan for a gust event over `duration` (s) of simulation: a grid of 5 × 15 points
    /// over the rotor of radius `r` (m) about the hub (10 % beyond the tip), 0.05 s apart.
    pub fn gust(params: GustParams, r: f64, duration: f64) -> WindPlan {
        let (ny, nz, dt) = (5usize, 15usize, 0.05);
        let half = 1.1 * r;
        let hub = params.hub_height_m;
        let y: Vec<f64> = (0..ny)
            .map(|i| -half + 2.0 * half * i as f64 / (ny - 1) as f64)
            .collect();
        let z: Vec<f64> = (0..nz)
            .map(|i| hub - half + 2.0 * half * i as f64 / (nz - 1) as f64)
            .collect();
        let nt = (duration / dt).ceil() as usize + 2;
        WindPlan {
            // A gust is given at the rotor: every point sees it at its time, without convection.
            layout: WindLayout {
                convection: -1.0,
                ..grid_layout(&y, &z, dt)
            },
            nt,
            periodic: false,
            source: WindSource::Gust { params, y, z },
        }
    }

    /// A plan for one TurbSim file (its grid points; tower points are not used).
    pub fn from_bts(b: &Bts) -> WindPlan {
        let mut data = Vec::with_capacity(b.nt * b.ny * b.nz);
        for it in 0..b.nt {
            for iz in 0..b.nz {
                for iy in 0..b.ny {
                    data.push(b.velocity(it, iz, iy));
                }
            }
        }
        WindPlan {
            layout: WindLayout {
                ny: b.ny as u32,
                nz: b.nz as u32,
                y0: -0.5 * (b.ny - 1) as f64 * b.dy as f64,
                z0: b.z_bottom as f64,
                dy: b.dy as f64,
                dz: b.dz as f64,
                dt: b.dt as f64,
                // InflowWind (`InflowWind_IO.f90`): a field that is not periodic starts with
                // the whole grid upwind of the tower, half its width ahead; every point at x
                // sees field time t - x / U with U the file's mean hub-height speed.
                t_ahead: if b.id == 8 {
                    0.0
                } else {
                    0.5 * (b.ny - 1) as f64 * b.dy as f64 / b.u_hub as f64
                },
                convection: b.u_hub as f64,
                slowest: b.u_hub as f64,
            },
            nt: b.nt,
            periodic: b.id == 8,
            source: WindSource::File(Arc::new(data)),
        }
    }

    /// Whether the grid covers a rotor of radius `r` (m) about the hub at `hub` (m).
    pub fn covers(&self, hub: f64, r: f64) -> bool {
        let l = &self.layout;
        let y1 = l.y0 + (l.ny - 1) as f64 * l.dy;
        let z1 = l.z0 + (l.nz - 1) as f64 * l.dz;
        l.y0 <= -r + 1e-6 && y1 >= r - 1e-6 && l.z0 <= hub - r + 1e-6 && z1 >= hub + r - 1e-6
    }

    /// The fields of `cases`, in their order. Generated fields are made per wind speed, all
    /// seeds of it together, into temporary files (`generate_spilled` with `block_bytes`); a
    /// case's field depends on its seed and wind speed only.
    pub fn fields(&self, cases: &[Case], block_bytes: usize) -> Result<Vec<FieldData>, WindError> {
        match &self.source {
            WindSource::File(d) => Ok(vec![FieldData::Memory(d.clone()); cases.len()]),
            WindSource::Gust { params, y, z } => {
                let mut by_speed: BTreeMap<u64, Arc<Vec<[f32; 3]>>> = BTreeMap::new();
                Ok(cases
                    .iter()
                    .map(|c| {
                        let f = by_speed.entry(c.wind_speed.to_bits()).or_insert_with(|| {
                            Arc::new(params.field(c.wind_speed, y, z, self.layout.dt, self.nt))
                        });
                        FieldData::Memory(f.clone())
                    })
                    .collect())
            }
            WindSource::Generated { template, iref } => {
                let mut by_speed: BTreeMap<u64, Vec<usize>> = BTreeMap::new();
                for (i, c) in cases.iter().enumerate() {
                    by_speed.entry(c.wind_speed.to_bits()).or_default().push(i);
                }
                let mut out: Vec<Option<FieldData>> = vec![None; cases.len()];
                for (bits, idx) in by_speed {
                    let v = f64::from_bits(bits);
                    let spec = FieldSpec {
                        kaimal: Kaimal::new(v, ntm_sigma1(*iref, v), template.hub_height_m),
                        ..template.clone()
                    };
                    let seeds: Vec<u64> = idx.iter().map(|&i| cases[i].seed).collect();
                    let made = generate_spilled(&spec, &seeds, block_bytes)?;
                    for (f, &i) in made.into_iter().zip(&idx) {
                        out[i] = Some(FieldData::Spilled(Arc::new(f)));
                    }
                }
                Ok(out
                    .into_iter()
                    .map(|f| f.expect("every case has a field"))
                    .collect())
            }
        }
    }

    /// Fills `buf` with the slices `slice0 ..` of every field (`slices` per field), as
    /// `kernel::inflow` reads them: periodic fields wrap, others hold their last slice.
    pub fn fill_chunk(
        &self,
        fields: &[FieldData],
        slice0: usize,
        slices: usize,
        buf: &mut Vec<f32>,
    ) -> Result<(), WindError> {
        let per_slice = (self.layout.ny * self.layout.nz) as usize;
        buf.clear();
        buf.reserve(fields.len() * slices * per_slice * 3);
        for f in fields {
            match f {
                FieldData::Spilled(s) => s.read_slices(slice0, slices, buf).map_err(|e| {
                    WindError::Spill(format!("reading a generated field back: {e}"))
                })?,
                FieldData::Memory(d) => {
                    for s in 0..slices {
                        let t = slice0 + s;
                        let t = if self.periodic {
                            t % self.nt
                        } else {
                            t.min(self.nt - 1)
                        };
                        for v in &d[t * per_slice..(t + 1) * per_slice] {
                            buf.extend_from_slice(v);
                        }
                    }
                }
            }
        }
        Ok(())
    }
}
