//! Vertex normals for meshes that have none, as Mitsuba 3's `Mesh::recompute_vertex_normals`:
//! each face's unit normal, weighted by the face's angle at the vertex (Thürmer & Wüthrich 1998,
//! "Computing vertex normals from polygonal facets", JGT 3).

use glam::Vec3;

use super::MeshData;

/// The angle between unit vectors `a` and `b`, accurate also near 0 and π (Mitsuba's
/// `unit_angle`).
fn unit_angle(a: Vec3, b: Vec3) -> f32 {
    if a.dot(b) < 0.0 {
        std::f32::consts::PI - 2.0 * ((a + b).length() * 0.5).min(1.0).asin()
    } else {
        2.0 * ((b - a).length() * 0.5).min(1.0).asin()
    }
}

/// Replaces `mesh.normals` by angle-weighted vertex normals in single precision, as Mitsuba
/// does: degenerate faces contribute nothing, and a vertex that receives nothing gets the
/// placeholder normal (1, 0, 0).
pub fn recompute_vertex_normals(mesh: &mut MeshData) {
    let p = |i: u32| Vec3::from_array(mesh.positions[i as usize]);
    let mut normals = vec![Vec3::ZERO; mesh.positions.len()];
    for &[i0, i1, i2] in &mesh.indices {
        let v = [p(i0), p(i1), p(i2)];
        let n = (v[1] - v[0]).cross(v[2] - v[0]);
        let length_sqr = n.length_squared();
        if !(length_sqr > 0.0 && length_sqr.is_finite()) {
            continue;
        }
        let n = n / length_sqr.sqrt();
        for (j, &index) in [i0, i1, i2].iter().enumerate() {
            let to_next = (v[(j + 1) % 3] - v[j]).normalize();
            let to_prev = (v[(j + 2) % 3] - v[j]).normalize();
            let angle = unit_angle(to_next, to_prev);
            if angle.is_finite() {
                normals[index as usize] += n * angle;
            }
        }
    }
    let normals = normals
        .into_iter()
        .map(|n| {
            let length = n.length();
            if length != 0.0 && length.is_finite() {
                (n / length).to_array()
            } else {
                [1.0, 0.0, 0.0]
            }
        })
        .collect();
    mesh.normals = Some(normals);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles() {
        assert!((unit_angle(Vec3::X, Vec3::Y) - std::f32::consts::FRAC_PI_2).abs() < 1e-6);
        assert!((unit_angle(Vec3::X, -Vec3::X) - std::f32::consts::PI).abs() < 1e-6);
        assert_eq!(unit_angle(Vec3::X, Vec3::X), 0.0);
    }

    #[test]
    fn corner_of_a_cube_weights_by_angle() {
        // Three faces meeting at the origin: one triangle in each coordinate plane, with
        // angles π/2 at the shared corner; the corner normal is the normalised diagonal.
        let mut mesh = MeshData {
            positions: vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            indices: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2]],
            ..MeshData::default()
        };
        recompute_vertex_normals(&mut mesh);
        let normals = mesh.normals.unwrap();
        let expected = Vec3::splat(-1.0).normalize();
        assert!(
            Vec3::from_array(normals[0]).abs_diff_eq(expected, 1e-6),
            "{:?}",
            normals[0]
        );
        // Vertex 1 is in faces 0 (normal −z) and 1 (normal −y), both with angle π/4.
        let n1 = Vec3::new(0.0, -1.0, -1.0).normalize();
        assert!(Vec3::from_array(normals[1]).abs_diff_eq(n1, 1e-6));
    }

    #[test]
    fn degenerate_faces_and_lonely_vertices() {
        let mut mesh = MeshData {
            positions: vec![[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [5.0; 3]],
            indices: vec![[0, 1, 2]],
            ..MeshData::default()
        };
        recompute_vertex_normals(&mut mesh);
        assert_eq!(mesh.normals.unwrap(), vec![[1.0, 0.0, 0.0]; 4]);
    }
}
