//! TurbSim binary full-field files (`.bts`), as TurbSim writes them and OpenFAST's InflowWind
//! reads them (little-endian):
//!
//! ```text
//! i16  ID: 7 not periodic, 8 periodic (InflowWind reads 8 as periodic; TurbSim writes 8 for
//!      a periodic field, `UsableTime = "ALL"`)
//! i32  nz, ny, n_tower, nt
//! f32  dz, dy, dt (m, m, s), mean hub-height speed (m/s), hub height (m), grid bottom z (m)
//! f32  slope_u, offset_u, slope_v, offset_v, slope_w, offset_w
//! i32  description length, then that many bytes
//! per time step: i16 (u, v, w) for iy fastest then iz over the grid, then (u, v, w) for each
//! tower point (below the grid, from the top down)
//! value = (stored − offset) / slope
//! ```
//!
//! [`Bts`] holds the file's own integers and scales, so a file read and written again is the
//! same file, bit for bit.

use std::path::Path;

use super::field::TurbulentField;

/// Errors reading a `.bts` file.
#[derive(Debug, thiserror::Error)]
pub enum BtsError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not a valid TurbSim full-field file.
    #[error("{path}: {message}")]
    Format {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
}

/// The content of a `.bts` file.
#[derive(Clone, Debug, PartialEq)]
pub struct Bts {
    /// 7 (not periodic) or 8 (periodic).
    pub id: i16,
    /// Grid points up.
    pub nz: usize,
    /// Grid points across.
    pub ny: usize,
    /// Tower points below the grid.
    pub n_tower: usize,
    /// Time steps.
    pub nt: usize,
    /// Vertical spacing (m).
    pub dz: f32,
    /// Lateral spacing (m).
    pub dy: f32,
    /// Time step (s).
    pub dt: f32,
    /// Mean hub-height wind speed (m/s).
    pub u_hub: f32,
    /// Hub height (m).
    pub z_hub: f32,
    /// Height of the grid's lowest row (m).
    pub z_bottom: f32,
    /// Scale of u, v, w (per m/s).
    pub slope: [f32; 3],
    /// Offset of u, v, w.
    pub offset: [f32; 3],
    /// Description.
    pub description: String,
    /// Grid values: index ((it · nz + iz) · ny + iy) · 3 + k.
    pub grid: Vec<i16>,
    /// Tower values: index (it · n_tower + i) · 3 + k.
    pub tower: Vec<i16>,
}

struct Cursor<'a> {
    path: &'a str,
    b: &'a [u8],
    at: usize,
}

impl Cursor<'_> {
    fn take<const N: usize>(&mut self, what: &str) -> Result<[u8; N], BtsError> {
        if self.at + N > self.b.len() {
            return Err(BtsError::Format {
                path: self.path.into(),
                message: format!(
                    "the file ends at byte {} while reading {what}",
                    self.b.len()
                ),
            });
        }
        let mut out = [0u8; N];
        out.copy_from_slice(&self.b[self.at..self.at + N]);
        self.at += N;
        Ok(out)
    }
    fn i16(&mut self, w: &str) -> Result<i16, BtsError> {
        Ok(i16::from_le_bytes(self.take::<2>(w)?))
    }
    fn i32(&mut self, w: &str) -> Result<i32, BtsError> {
        Ok(i32::from_le_bytes(self.take::<4>(w)?))
    }
    fn f32(&mut self, w: &str) -> Result<f32, BtsError> {
        Ok(f32::from_le_bytes(self.take::<4>(w)?))
    }
}

impl Bts {
    /// Parses the bytes of a `.bts` file; `path` names it in errors.
    pub fn parse(path: &str, bytes: &[u8]) -> Result<Bts, BtsError> {
        let bad = |message: String| BtsError::Format {
            path: path.into(),
            message,
        };
        let mut c = Cursor {
            path,
            b: bytes,
            at: 0,
        };
        let id = c.i16("the format ID")?;
        if id != 7 && id != 8 {
            return Err(bad(format!(
                "format ID {id}: a TurbSim full-field file has 7 or 8"
            )));
        }
        let dims = [
            c.i32("nz")?,
            c.i32("ny")?,
            c.i32("the tower points")?,
            c.i32("nt")?,
        ];
        if dims[0] < 1 || dims[1] < 1 || dims[2] < 0 || dims[3] < 1 {
            return Err(bad(format!(
                "grid {} × {}, {} tower points, {} steps",
                dims[0], dims[1], dims[2], dims[3]
            )));
        }
        let [nz, ny, n_tower, nt] = dims.map(|d| d as usize);
        let (dz, dy, dt) = (c.f32("dz")?, c.f32("dy")?, c.f32("dt")?);
        let (u_hub, z_hub, z_bottom) = (
            c.f32("the hub speed")?,
            c.f32("the hub height")?,
            c.f32("the grid bottom")?,
        );
        let mut slope = [0f32; 3];
        let mut offset = [0f32; 3];
        for k in 0..3 {
            slope[k] = c.f32("the scales")?;
            offset[k] = c.f32("the scales")?;
            if slope[k] == 0.0 || !slope[k].is_finite() {
                return Err(bad(format!(
                    "component {}: scale {} cannot be inverted",
                    k + 1,
                    slope[k]
                )));
            }
        }
        let n_desc = c.i32("the description length")?;
        if n_desc < 0 || c.at + n_desc as usize > bytes.len() {
            return Err(bad(format!(
                "description length {n_desc} does not fit the file"
            )));
        }
        let description =
            String::from_utf8_lossy(&bytes[c.at..c.at + n_desc as usize]).into_owned();
        c.at += n_desc as usize;
        // Checked: the four sizes come from the header, and their product must not wrap
        // round to a length that happens to fit.
        let expected = ny
            .checked_mul(nz)
            .and_then(|p| p.checked_add(n_tower))
            .and_then(|p| p.checked_mul(6))
            .and_then(|p| p.checked_mul(nt))
            .and_then(|p| p.checked_add(c.at));
        let Some(expected) = expected.filter(|&e| e == bytes.len()) else {
            return Err(bad(format!(
                "{} bytes; a {nz} × {ny} grid with {n_tower} tower points over {nt} steps needs {}",
                bytes.len(),
                expected.map_or("more than can be addressed".to_string(), |e| e.to_string())
            )));
        };
        if bytes.len() != expected {
            return Err(bad(format!(
                "{} bytes; a {nz} × {ny} grid with {n_tower} tower points over {nt} steps needs {expected}",
                bytes.len()
            )));
        }
        let mut grid = Vec::with_capacity(3 * nt * ny * nz);
        let mut tower = Vec::with_capacity(3 * nt * n_tower);
        for _ in 0..nt {
            for _ in 0..3 * ny * nz {
                grid.push(c.i16("the grid")?);
            }
            for _ in 0..3 * n_tower {
                tower.push(c.i16("the tower points")?);
            }
        }
        Ok(Bts {
            id,
            nz,
            ny,
            n_tower,
            nt,
            dz,
            dy,
            dt,
            u_hub,
            z_hub,
            z_bottom,
            slope,
            offset,
            description,
            grid,
            tower,
        })
    }

    /// Reads a `.bts` file.
    pub fn read(path: &Path) -> Result<Bts, BtsError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| BtsError::Io {
            path: name.clone(),
            source,
        })?;
        Bts::parse(&name, &bytes)
    }

    /// The file's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut b = Vec::with_capacity(
            70 + self.description.len() + 2 * (self.grid.len() + self.tower.len()),
        );
        b.extend(self.id.to_le_bytes());
        for d in [self.nz, self.ny, self.n_tower, self.nt] {
            b.extend((d as i32).to_le_bytes());
        }
        for v in [
            self.dz,
            self.dy,
            self.dt,
            self.u_hub,
            self.z_hub,
            self.z_bottom,
        ] {
            b.extend(v.to_le_bytes());
        }
        for k in 0..3 {
            b.extend(self.slope[k].to_le_bytes());
            b.extend(self.offset[k].to_le_bytes());
        }
        b.extend((self.description.len() as i32).to_le_bytes());
        b.extend(self.description.as_bytes());
        let (g, t) = (3 * self.ny * self.nz, 3 * self.n_tower);
        for it in 0..self.nt {
            for v in &self.grid[it * g..(it + 1) * g] {
                b.extend(v.to_le_bytes());
            }
            for v in &self.tower[it * t..(it + 1) * t] {
                b.extend(v.to_le_bytes());
            }
        }
        b
    }

    /// Velocity (u, v, w) at grid point (iz, iy), time step `it` (m/s).
    pub fn velocity(&self, it: usize, iz: usize, iy: usize) -> [f32; 3] {
        let i = ((it * self.nz + iz) * self.ny + iy) * 3;
        std::array::from_fn(|k| (self.grid[i + k] as f32 - self.offset[k]) / self.slope[k])
    }

    /// Velocity at tower point `i` (0 just below the grid), time step `it` (m/s).
    pub fn tower_velocity(&self, it: usize, i: usize) -> [f32; 3] {
        let j = (it * self.n_tower + i) * 3;
        std::array::from_fn(|k| (self.tower[j + k] as f32 - self.offset[k]) / self.slope[k])
    }

    /// Quantises a field as TurbSim does: per component, the range of the values over the
    /// whole field maps onto the int16 range (slope = 65535 / (max − min), offset = −32768 −
    /// slope · min); periodic (ID 8), as an FFT-generated field is.
    pub fn from_field(field: &TurbulentField, description: &str) -> Bts {
        let s = &field.spec;
        let mut slope = [1f32; 3];
        let mut offset = [0f32; 3];
        for k in 0..3 {
            let (lo, hi) = field
                .data
                .iter()
                .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), v| {
                    (a.min(v[k]), b.max(v[k]))
                });
            let span = (hi - lo).max(1e-6);
            slope[k] = 65535.0 / span;
            offset[k] = -32768.0 - slope[k] * lo;
        }
        let grid = field
            .data
            .iter()
            .flat_map(|v| {
                (0..3).map(move |k| {
                    (slope[k] * v[k] + offset[k])
                        .round()
                        .clamp(-32768.0, 32767.0) as i16
                })
            })
            .collect();
        Bts {
            id: 8,
            nz: s.nz,
            ny: s.ny,
            n_tower: 0,
            nt: s.nt,
            dz: (s.height_m / (s.nz - 1) as f64) as f32,
            dy: (s.width_m / (s.ny - 1) as f64) as f32,
            dt: s.dt_s as f32,
            u_hub: s.kaimal.v_hub as f32,
            z_hub: s.hub_height_m as f32,
            z_bottom: field.z[0] as f32,
            slope,
            offset,
            description: description.into(),
            grid,
            tower: Vec::new(),
        }
    }
}
