//! Mesh files (OBJ, PLY, Mitsuba's serialized) and the tessellated built-in shapes.

pub mod curves;
pub mod obj;
pub mod ply;
pub mod primitives;
pub mod serialized;

use glam::Vec3;
use lightpath::geometry::TriangleMesh;

/// Angle-weighted vertex normals (each face contributes its unit normal times the corner
/// angle), used when a mesh file has no normals and `face_normals` is false, as Mitsuba does.
/// Vertices touched only by degenerate faces get +Z.
pub fn recompute_vertex_normals(mesh: &mut TriangleMesh) {
    let mut acc = vec![Vec3::ZERO; mesh.positions.len()];
    for t in &mesh.indices {
        let p = [mesh.positions[t[0] as usize], mesh.positions[t[1] as usize], mesh.positions[t[2] as usize]];
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        let len = n.length();
        if len.is_nan() || len <= 0.0 || !len.is_finite() {
            continue;
        }
        let n = n / len;
        for i in 0..3 {
            let a = p[(i + 1) % 3] - p[i];
            let b = p[(i + 2) % 3] - p[i];
            let angle = a.normalize_or_zero().dot(b.normalize_or_zero()).clamp(-1.0, 1.0).acos();
            acc[t[i] as usize] += n * angle;
        }
    }
    mesh.normals = Some(acc.into_iter().map(|n| n.try_normalize().unwrap_or(Vec3::Z)).collect());
}

/// Fan-triangulates a polygon given by vertex indices, appending to `out`.
pub(crate) fn fan(poly: &[u32], out: &mut Vec<[u32; 3]>) {
    for i in 1..poly.len().saturating_sub(1) {
        out.push([poly[0], poly[i], poly[i + 1]]);
    }
}
