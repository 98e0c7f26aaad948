//! Turbulence fields kept in temporary files instead of memory, so that a sweep's memory does
//! not grow with its duration or its number of cases: the generator writes each field once,
//! and a run reads the slices of each chunk back as it needs them.
//!
//! A field is `3 · points` series (series `c = k · points + p`: component k of grid point p),
//! `nt` slices each, in f32. On disk the slices are cut into tiles of [`TILE`] slices (the last
//! may be shorter); a tile holds every series' slices of it, series after series. So the
//! generator, which finishes whole series, writes one contiguous run per tile and block of
//! series, and a reader of a chunk of slices reads whole tiles, one read each.
//!
//! The files are anonymous temporary files (`tempfile::tempfile`, in `TMPDIR` or the system's
//! temporary directory): the operating system removes them when the field is dropped or the
//! process ends, however it ends. The page cache may keep them in memory while memory is free.

use std::fs::File;
use std::io;

/// Slices per tile (-).
pub const TILE: usize = 64;

/// One field in a temporary file.
#[derive(Debug)]
pub struct SpilledField {
    file: File,
    points: usize,
    nt: usize,
}

/// Reads exactly `buf.len()` bytes at `offset` of `f`.
pub(crate) fn read_at(f: &File, buf: &mut [u8], offset: u64) -> io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileExt;
        f.read_exact_at(buf, offset)
    }
    #[cfg(windows)]
    {
        use std::os::windows::fs::FileExt;
        let mut done = 0;
        while done < buf.len() {
            match f.seek_read(&mut buf[done..], offset + done as u64)? {
                0 => return Err(io::ErrorKind::UnexpectedEof.into()),
                k => done += k,
            }
        }
        Ok(())
    }
}

/// Writes all of `buf` at `offset` of `f`.
pub(crate) fn write_at(f: &File, buf: &[u8], offset: u64) -> io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileExt;
        f.write_all_at(buf, offset)
    }
    #[cfg(windows)]
    {
        use std::os::windows::fs::FileExt;
        let mut done = 0;
        while done < buf.len() {
            done += f.seek_write(&buf[done..], offset + done as u64)?;
        }
        Ok(())
    }
}

impl SpilledField {
    /// An empty field of `points` grid points and `nt` slices in a new temporary file.
    pub fn create(points: usize, nt: usize) -> io::Result<SpilledField> {
        let file = tempfile::tempfile()?;
        file.set_len((3 * points * nt * 4) as u64)?;
        Ok(SpilledField { file, points, nt })
    }

    fn tile_len(&self, tile: usize) -> usize {
        TILE.min(self.nt - tile * TILE)
    }

    /// Byte offset of series `c` in `tile`.
    fn offset(&self, tile: usize, c: usize) -> u64 {
        ((tile * TILE * 3 * self.points + c * self.tile_len(tile)) * 4) as u64
    }

    /// Writes whole series `c0 ..`: `data` holds them one after another, `nt` values each
    /// (m/s).
    pub fn write_series(&self, c0: usize, data: &[f32]) -> io::Result<()> {
        let k = data.len() / self.nt;
        let mut bytes: Vec<u8> = Vec::with_capacity(k * TILE * 4);
        for tile in 0..self.nt.div_ceil(TILE) {
            let (t0, len) = (tile * TILE, self.tile_len(tile));
            bytes.clear();
            for i in 0..k {
                let run = &data[i * self.nt + t0..i * self.nt + t0 + len];
                bytes.extend_from_slice(bytemuck::cast_slice(run));
            }
            write_at(&self.file, &bytes, self.offset(tile, c0))?;
        }
        Ok(())
    }

    /// Appends slices `slice0 .. slice0 + slices` to `out`, the slice index wrapping after the
    /// last (the generated fields are periodic): per slice, per grid point, u, v, w (m/s).
    pub fn read_slices(&self, slice0: usize, slices: usize, out: &mut Vec<f32>) -> io::Result<()> {
        let n = self.points;
        let base = out.len();
        out.resize(base + slices * n * 3, 0.0);
        let mut tile_buf: Vec<f32> = Vec::new();
        let mut s = 0;
        while s < slices {
            let t = (slice0 + s) % self.nt;
            let tile = t / TILE;
            let len = self.tile_len(tile);
            let t_in = t - tile * TILE;
            let take = (len - t_in).min(slices - s);
            tile_buf.resize(3 * n * len, 0.0);
            read_at(
                &self.file,
                bytemuck::cast_slice_mut(&mut tile_buf),
                self.offset(tile, 0),
            )?;
            for c in 0..3 * n {
                let (k, p) = (c / n, c % n);
                let run = &tile_buf[c * len + t_in..c * len + t_in + take];
                for (i, v) in run.iter().enumerate() {
                    out[base + ((s + i) * n + p) * 3 + k] = *v;
                }
            }
            s += take;
        }
        Ok(())
    }

    /// The whole field in memory: u, v, w per slice and grid point (m/s).
    pub fn load(&self) -> io::Result<Vec<[f32; 3]>> {
        let mut flat = Vec::with_capacity(3 * self.points * self.nt);
        self.read_slices(0, self.nt, &mut flat)?;
        Ok(flat.chunks_exact(3).map(|v| [v[0], v[1], v[2]]).collect())
    }
}
