//! Triangle meshes of a displaced patch (y up, counter-clockwise seen from above) and their
//! OBJ / PLY writers.

use crate::par::for_each_chunk;
use crate::synthesis::OceanPatch;
use std::io::{self, Write};
use std::path::Path;

/// An indexed triangle mesh: positions (m), unit shading normals, triangles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions (x, y, z), m; y is up.
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals of the displaced surface.
    pub normals: Vec<[f32; 3]>,
    /// Triangles, counter-clockwise seen from +y (geometric normal up).
    pub indices: Vec<[u32; 3]>,
}

impl Mesh {
    /// The displaced patch as a grid of (tiles·N + 1)² vertices centred on the origin, tiling
    /// the periodic patch `tiles` × `tiles` times (the seam vertices repeat the first row).
    pub fn from_patch(patch: &OceanPatch, tiles: usize) -> Self {
        let n = patch.params().resolution;
        let tiles = tiles.max(1);
        let m = tiles * n;
        let v = m + 1;
        assert!(v * v <= u32::MAX as usize, "mesh too large for u32 indices");
        let dx = patch.spacing() as f32;
        let half = 0.5 * m as f32 * dx;
        let f = patch.fields();
        let mut grid_normals = vec![[0.0f32; 3]; n * n];
        for_each_chunk(&mut grid_normals, n, |iz, row| {
            for (ix, o) in row.iter_mut().enumerate() {
                *o = patch.normal(ix, iz);
            }
        });
        let mut positions = vec![[0.0f32; 3]; v * v];
        let mut normals = vec![[0.0f32; 3]; v * v];
        for_each_chunk(&mut positions, v, |j, row| {
            for (i, o) in row.iter_mut().enumerate() {
                let g = (j % n) * n + i % n;
                *o = [
                    i as f32 * dx - half + f.disp_x[g],
                    f.height[g],
                    j as f32 * dx - half + f.disp_z[g],
                ];
            }
        });
        for_each_chunk(&mut normals, v, |j, row| {
            for (i, o) in row.iter_mut().enumerate() {
                *o = grid_normals[(j % n) * n + i % n];
            }
        });
        let mut indices = vec![[0u32; 3]; 2 * m * m];
        for_each_chunk(&mut indices, 2 * m, |j, row| {
            for i in 0..m {
                let v00 = (j * v + i) as u32;
                let (v10, v01, v11) = (v00 + 1, v00 + v as u32, v00 + v as u32 + 1);
                // (v01 − v00) × (v11 − v00) points to +y.
                row[2 * i] = [v00, v01, v11];
                row[2 * i + 1] = [v00, v11, v10];
            }
        });
        Self {
            positions,
            normals,
            indices,
        }
    }

    /// Writes Wavefront OBJ (`v`, `vn`, `f a//a b//b c//c`, 1-based).
    pub fn write_obj(&self, w: impl Write) -> io::Result<()> {
        let mut w = io::BufWriter::with_capacity(1 << 20, w);
        writeln!(w, "# turbid-ocean patch: {} vertices", self.positions.len())?;
        for p in &self.positions {
            writeln!(w, "v {} {} {}", p[0], p[1], p[2])?;
        }
        for n in &self.normals {
            writeln!(w, "vn {} {} {}", n[0], n[1], n[2])?;
        }
        for t in &self.indices {
            let (a, b, c) = (t[0] + 1, t[1] + 1, t[2] + 1);
            writeln!(w, "f {a}//{a} {b}//{b} {c}//{c}")?;
        }
        w.flush()
    }

    /// Writes binary little-endian PLY with float x y z nx ny nz and uchar/int faces.
    pub fn write_ply(&self, w: impl Write) -> io::Result<()> {
        let mut w = io::BufWriter::with_capacity(1 << 20, w);
        write!(
            w,
            "ply\nformat binary_little_endian 1.0\ncomment turbid-ocean patch\n\
             element vertex {}\nproperty float x\nproperty float y\nproperty float z\n\
             property float nx\nproperty float ny\nproperty float nz\n\
             element face {}\nproperty list uchar int vertex_indices\nend_header\n",
            self.positions.len(),
            self.indices.len()
        )?;
        let mut buf = Vec::with_capacity(24 * self.positions.len().min(1 << 16));
        for (p, n) in self.positions.iter().zip(&self.normals) {
            for x in p.iter().chain(n) {
                buf.extend_from_slice(&x.to_le_bytes());
            }
            if buf.len() >= 1 << 20 {
                w.write_all(&buf)?;
                buf.clear();
            }
        }
        for t in &self.indices {
            buf.push(3);
            for i in t {
                buf.extend_from_slice(&(*i as i32).to_le_bytes());
            }
            if buf.len() >= 1 << 20 {
                w.write_all(&buf)?;
                buf.clear();
            }
        }
        w.write_all(&buf)?;
        w.flush()
    }

    /// Writes OBJ or PLY by the extension of `path` (`.obj`, `.ply`).
    pub fn write_file(&self, path: &Path) -> io::Result<()> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        let file = std::fs::File::create(path)?;
        match ext.as_str() {
            "obj" => self.write_obj(file),
            "ply" => self.write_ply(file),
            _ => Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "mesh must end in .obj or .ply",
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DirectionalSpectrum, Jonswap, PatchParams, Spectrum, Spreading};

    fn patch() -> OceanPatch {
        let s = DirectionalSpectrum::new(
            Spectrum::Jonswap(Jonswap::new(10.0, 1e5)),
            Spreading::Mitsuyasu,
            0.5,
        );
        let p = PatchParams {
            size: 100.0,
            resolution: 16,
            choppiness: 0.8,
            seed: 1,
            loop_period: None,
        };
        OceanPatch::new(s, p)
    }

    #[test]
    fn grid_counts_winding_and_seamless_tiles() {
        let p = patch();
        let m = Mesh::from_patch(&p, 2);
        assert_eq!(m.positions.len(), 33 * 33);
        assert_eq!(m.indices.len(), 2 * 32 * 32);
        for t in &m.indices {
            let [a, b, c] = t.map(|i| m.positions[i as usize]);
            let e1 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let e2 = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
            let ny = e1[2] * e2[0] - e1[0] * e2[2];
            assert!(ny > 0.0, "triangle faces down");
        }
        assert!(m
            .normals
            .iter()
            .all(|n| n[1] > 0.0 && (n[0].hypot(n[1]).hypot(n[2]) - 1.0).abs() < 1e-5));
        // Periodicity: the vertex one patch (16 cells) further along x is the same point + L.
        let (a, b) = (m.positions[3 * 33 + 2], m.positions[3 * 33 + 18]);
        assert!((b[0] - a[0] - 100.0).abs() < 1e-3 && (b[1] - a[1]).abs() < 1e-6);
    }

    #[test]
    fn writers_produce_well_formed_files() {
        let m = Mesh::from_patch(&patch(), 1);
        let mut obj = Vec::new();
        m.write_obj(&mut obj).unwrap();
        let text = String::from_utf8(obj).unwrap();
        assert_eq!(
            text.lines().filter(|l| l.starts_with("v ")).count(),
            17 * 17
        );
        assert_eq!(
            text.lines().filter(|l| l.starts_with("f ")).count(),
            2 * 16 * 16
        );
        let mut ply = Vec::new();
        m.write_ply(&mut ply).unwrap();
        let end = b"end_header\n";
        let pos = ply.windows(end.len()).position(|w| w == end).unwrap() + end.len();
        assert_eq!(ply.len() - pos, 17 * 17 * 24 + 2 * 16 * 16 * 13);
    }
}
