//! Randomly damaged OBJ and PLY files load or fail with an error, but never panic.
//! (Few iterations each: writing the temporary files dominates the time.)

use std::path::{Path, PathBuf};

use turbid_scene::mesh::{load_obj, load_ply, MeshData, MeshError};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/meshes")
        .join(name)
}

/// xorshift64*: a fixed sequence, so failures reproduce.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Applies a few random edits (overwrite, delete, duplicate, truncate) to `bytes`.
fn mutate(rng: &mut Rng, bytes: &[u8]) -> Vec<u8> {
    const INTERESTING: &[u8] = b"0123456789-+.e /\n\tnanif";
    let mut out = bytes.to_vec();
    for _ in 0..1 + rng.below(4) {
        if out.is_empty() {
            break;
        }
        let at = rng.below(out.len());
        match rng.below(5) {
            0 => out[at] = INTERESTING[rng.below(INTERESTING.len())],
            1 => out[at] = rng.next() as u8,
            2 => {
                out.remove(at);
            }
            3 => {
                let end = (at + rng.below(16)).min(out.len());
                let piece = out[at..end].to_vec();
                out.splice(at..at, piece);
            }
            _ => out.truncate(at),
        }
    }
    out
}

fn run(name: &str, seed: u64, load: impl Fn(&Path) -> Result<MeshData, MeshError>) {
    let original = std::fs::read(data(name)).unwrap();
    let path = std::env::temp_dir().join(format!("turbid-scene-{}-mut-{name}", std::process::id()));
    let mut rng = Rng(seed);
    let mut failures = 0;
    for _ in 0..400 {
        std::fs::write(&path, mutate(&mut rng, &original)).unwrap();
        match load(&path) {
            Ok(mesh) => {
                let n = mesh.positions.len() as u32;
                assert!(mesh.indices.iter().flatten().all(|&i| i < n));
                assert!(mesh.positions.iter().flatten().all(|c| c.is_finite()));
            }
            Err(e) => {
                assert!(!e.message.is_empty());
                failures += 1;
            }
        }
    }
    std::fs::remove_file(&path).ok();
    assert!(failures > 0, "no mutation of {name} was detected");
}

#[test]
fn damaged_obj_files() {
    run("cube.obj", 0x9e37_79b9_7f4a_7c15, |p| load_obj(p, true));
}

#[test]
fn damaged_ascii_ply_files() {
    run("cube_ascii.ply", 0x1234_5678_9abc_def1, load_ply);
}

#[test]
fn damaged_binary_ply_files() {
    // A binary copy of the ASCII cube: each value written as the header declares it.
    let text = std::fs::read_to_string(data("cube_ascii.ply")).unwrap();
    let (header, body) = text.split_once("end_header\n").unwrap();
    let types: Vec<Vec<&str>> = header
        .lines()
        .filter(|l| l.starts_with("property"))
        .map(|l| l.split_whitespace().skip(1).collect())
        .collect();
    // Row layout of the fixture: camera (float, list uchar float), vertex (3 float, uchar,
    // 5 float), face (uchar, list uchar int), edge (int, list int int).
    let scalar = |t: &str, v: f64, out: &mut Vec<u8>| match t {
        "float" => out.extend_from_slice(&(v as f32).to_le_bytes()),
        "uchar" => out.push(v as u8),
        "int" => out.extend_from_slice(&(v as i32).to_le_bytes()),
        other => panic!("{other}"),
    };
    let mut out = header
        .replace("format ascii", "format binary_little_endian")
        .into_bytes();
    out.extend_from_slice(b"end_header\n");
    let elements = [(0usize, 2usize, 1usize), (2, 9, 8), (11, 2, 6), (13, 2, 2)];
    let mut values = body.split_whitespace().map(|t| t.parse::<f64>().unwrap());
    for (first, count, rows) in elements {
        for _ in 0..rows {
            for ty in &types[first..first + count] {
                if ty[0] == "list" {
                    let n = values.next().unwrap();
                    scalar(ty[1], n, &mut out);
                    for _ in 0..n as usize {
                        scalar(ty[2], values.next().unwrap(), &mut out);
                    }
                } else {
                    scalar(ty[0], values.next().unwrap(), &mut out);
                }
            }
        }
    }
    let path =
        std::env::temp_dir().join(format!("turbid-scene-{}-cube_bin.ply", std::process::id()));
    std::fs::write(&path, &out).unwrap();
    let binary = load_ply(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(binary, load_ply(&data("cube_ascii.ply")).unwrap());
    let mut rng = Rng(0x0bad_cafe_f00d_d00d);
    for _ in 0..400 {
        std::fs::write(&path, mutate(&mut rng, &out)).unwrap();
        if let Ok(mesh) = load_ply(&path) {
            let n = mesh.positions.len() as u32;
            assert!(mesh.indices.iter().flatten().all(|&i| i < n));
        }
    }
    std::fs::remove_file(&path).ok();
}
