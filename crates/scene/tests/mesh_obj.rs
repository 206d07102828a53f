//! OBJ loading: fixtures, agreement with PLY, the Stanford bunny, vertex normals, errors.

use std::path::PathBuf;
use std::time::Instant;

use turbid_scene::mesh::{load_obj, load_ply, recompute_vertex_normals, MeshData, MeshPlace};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/meshes")
        .join(name)
}

/// Per triangle corner: (position, uv, normal), so meshes with differently ordered vertices
/// compare equal when they describe the same triangles.
fn corners(m: &MeshData) -> Vec<([f32; 3], [f32; 2], [f32; 3])> {
    m.indices
        .iter()
        .flatten()
        .map(|&i| {
            let i = i as usize;
            (
                m.positions[i],
                m.uvs.as_ref().map_or([0.0; 2], |u| u[i]),
                m.normals.as_ref().map_or([0.0; 3], |n| n[i]),
            )
        })
        .collect()
}

#[test]
fn quad_fixture() {
    let m = load_obj(&data("quad.obj"), false).unwrap();
    assert_eq!(m.positions.len(), 4);
    assert_eq!(m.indices, [[0, 1, 2], [0, 2, 3]]);
    assert_eq!(m.normals.as_ref().unwrap(), &vec![[0.0, 0.0, 1.0]; 4]);
    assert_eq!(m.uvs.as_ref().unwrap()[2], [1.0, 1.0]);
    assert_eq!(m.uvs.unwrap()[1], [1.0, 0.0]);
    let flipped = load_obj(&data("quad.obj"), true).unwrap();
    assert_eq!(flipped.uvs.unwrap()[1], [1.0, 1.0], "v becomes 1 − v");
}

#[test]
fn obj_and_ply_agree() {
    let obj = load_obj(&data("cube.obj"), false).unwrap();
    let ply = load_ply(&data("cube_ascii.ply")).unwrap();
    assert_eq!(
        obj.positions.len(),
        8,
        "groups and objects merge into one mesh"
    );
    assert_eq!(obj.indices.len(), 12);
    let (a, b) = (corners(&obj), corners(&ply));
    assert_eq!(a.len(), b.len());
    for (a, b) in a.iter().zip(&b) {
        assert_eq!((a.0, a.1), (b.0, b.1));
        assert!((0..3).all(|k| (a.2[k] - b.2[k]).abs() < 1e-6));
    }
}

#[test]
fn stanford_bunny_loads_fast() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/meshes/stanford-bunny.obj");
    let start = Instant::now();
    let m = load_obj(&path, true).unwrap_or_else(|e| panic!("{e}"));
    let elapsed = start.elapsed();
    println!(
        "stanford-bunny.obj: {} triangles in {elapsed:?}",
        m.indices.len()
    );
    assert_eq!(m.indices.len(), 27864);
    assert_eq!(m.positions.len(), 13934);
    // Generous: the test profile is optimised, but the machine is shared.
    assert!(elapsed.as_secs_f64() < 2.0, "{elapsed:?}");
    // Recomputed angle-weighted normals agree with the file's (MeshLab's) normals.
    let given = m.normals.clone().unwrap();
    let mut recomputed = m.clone();
    recompute_vertex_normals(&mut recomputed);
    let recomputed = recomputed.normals.unwrap();
    let mean_cos = given
        .iter()
        .zip(&recomputed)
        .map(|(a, b)| {
            let la = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / la
        })
        .sum::<f32>()
        / given.len() as f32;
    assert!(mean_cos > 0.95, "mean cosine {mean_cos}");
}

#[test]
fn errors_name_file_and_line() {
    let path = std::env::temp_dir().join(format!("turbid-scene-{}-bad.obj", std::process::id()));
    let cases = [
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\n# comment\nf 1 2 4\n",
            5,
            "vertex index 4",
        ),
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/2 2/1 3/1\n",
            5,
            "texture coordinate index 2",
        ),
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n",
            4,
            "normal index 1",
        ),
        ("v 0 0 0\nv 1 inf 0\n", 2, "non-finite"),
        ("v 0 0 0\nvn 1 0\n", 2, "expected 3 numbers"),
        ("v 0 0 0\nf 1 1 a\n", 2, "\"a\""),
        ("v 0 0 0\nf 1 1 -2\n", 2, "out of range"),
        ("v 0 0 0\nf 1 1\n", 2, "at least 3"),
    ];
    for (text, line, part) in cases {
        std::fs::write(&path, text).unwrap();
        let e = load_obj(&path, false).unwrap_err();
        assert_eq!(e.file, path);
        assert_eq!(e.place, Some(MeshPlace::Line(line)), "{e}");
        let msg = e.to_string();
        assert!(msg.contains(part) && msg.contains("bad.obj:"), "{msg}");
    }
    std::fs::write(&path, "v 0 0 0\n").unwrap();
    assert!(load_obj(&path, false)
        .unwrap_err()
        .to_string()
        .contains("no faces"));
    std::fs::remove_file(&path).ok();
    assert!(load_obj(&data("absent.obj"), false).is_err());
}
