//! Mitsuba's built-in shapes as triangle meshes, in their object space.

use glam::{Vec2, Vec3};
use lightpath::geometry::TriangleMesh;
use std::f64::consts::PI;
use std::sync::OnceLock;

/// `rectangle`: the square [−1, 1]² in the z = 0 plane, front face (normal) +Z, uv in [0, 1]².
pub fn rectangle() -> TriangleMesh {
    TriangleMesh {
        positions: vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ],
        normals: None,
        uvs: Some(vec![Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 1.0)]),
        indices: vec![[0, 1, 2], [0, 2, 3]],
        ..Default::default()
    }
}

/// `cube`: [−1, 1]³, 12 triangles (4 vertices per face), outward face normals, flat shading.
/// Faces, corner order and texture coordinates follow Mitsuba 3's cube mesh, so textures land
/// on the same places: each face's corners, counter-clockwise seen from outside, carry the
/// uvs (0, 1), (1, 1), (1, 0), (0, 0).
pub fn cube() -> TriangleMesh {
    // Per face: the corners, as signs of (x, y, z).
    const FACES: [[[f32; 3]; 4]; 6] = [
        [[1., -1., -1.], [1., -1., 1.], [-1., -1., 1.], [-1., -1., -1.]], // −y
        [[1., 1., -1.], [-1., 1., -1.], [-1., 1., 1.], [1., 1., 1.]],     // +y
        [[1., -1., -1.], [1., 1., -1.], [1., 1., 1.], [1., -1., 1.]],     // +x
        [[1., -1., 1.], [1., 1., 1.], [-1., 1., 1.], [-1., -1., 1.]],     // +z
        [[-1., -1., 1.], [-1., 1., 1.], [-1., 1., -1.], [-1., -1., -1.]], // −x
        [[1., 1., -1.], [1., -1., -1.], [-1., -1., -1.], [-1., 1., -1.]], // −z
    ];
    let corner_uvs = [Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(1.0, 0.0), Vec2::new(0.0, 0.0)];
    let mut m = TriangleMesh { uvs: Some(Vec::new()), ..Default::default() };
    for face in FACES {
        let base = m.positions.len() as u32;
        m.positions.extend(face.iter().map(|&c| Vec3::from(c)));
        m.uvs.as_mut().unwrap().extend(corner_uvs);
        m.indices.push([base, base + 1, base + 2]);
        m.indices.push([base + 3, base, base + 2]);
    }
    m
}

/// Number of segments of the tessellated disk.
pub const DISK_SEGMENTS: usize = 256;

/// `disk`: the unit disk in z = 0, front face +Z, as a fan of [`DISK_SEGMENTS`] triangles.
/// The rim radius is enlarged slightly (by ≈ 0.005 %) so that the polygon's area is exactly π,
/// the area of the unit disk: emitted power and light-sampling densities then match Mitsuba's
/// analytic disk. Texture coordinates are Mitsuba's uv = (r, φ/2π) (r 1 on the rim): the rim
/// has its own seam column, and each triangle its own centre vertex at the φ of its middle.
pub fn disk() -> TriangleMesh {
    let n = DISK_SEGMENTS;
    let r = (2.0 * PI / (n as f64 * (2.0 * PI / n as f64).sin())).sqrt();
    let mut m = TriangleMesh { uvs: Some(Vec::new()), ..Default::default() };
    for i in 0..=n {
        let phi = 2.0 * PI * i as f64 / n as f64;
        m.positions.push(Vec3::new((r * phi.cos()) as f32, (r * phi.sin()) as f32, 0.0));
        m.uvs.as_mut().unwrap().push(Vec2::new(1.0, i as f32 / n as f32));
    }
    for i in 0..n as u32 {
        m.positions.push(Vec3::ZERO);
        m.uvs.as_mut().unwrap().push(Vec2::new(0.0, (i as f32 + 0.5) / n as f32));
        m.indices.push([n as u32 + 1 + i, i, i + 1]);
    }
    m
}

/// Segments around the tessellated cylinder.
pub const CYLINDER_SEGMENTS: usize = 256;

/// `cylinder`: the open tube of radius 1 around the z axis from z = 0 to z = 1, normals
/// outward, no caps (Mitsuba's cylinder). A prism of [`CYLINDER_SEGMENTS`] sides whose radius
/// is enlarged so that its area equals the tube's, 2π; vertex normals are the exact radial
/// ones, and uv = (φ/2π, z) as in Mitsuba.
pub fn cylinder() -> TriangleMesh {
    let n = CYLINDER_SEGMENTS;
    // A regular n-gon of circumradius r has perimeter 2n·r·sin(π/n).
    let r = PI / (n as f64 * (PI / n as f64).sin());
    let mut m = TriangleMesh { normals: Some(Vec::new()), uvs: Some(Vec::new()), ..Default::default() };
    // n + 1 columns so that the uv seam has its own vertices.
    for i in 0..=n {
        let phi = 2.0 * PI * i as f64 / n as f64;
        let (s, c) = phi.sin_cos();
        for z in [0.0f32, 1.0] {
            m.positions.push(Vec3::new((r * c) as f32, (r * s) as f32, z));
            m.normals.as_mut().unwrap().push(Vec3::new(c as f32, s as f32, 0.0));
            m.uvs.as_mut().unwrap().push(Vec2::new(i as f32 / n as f32, z));
        }
    }
    for i in 0..n as u32 {
        let (a, b, c, d) = (2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3);
        // Counter-clockwise seen from outside: (bottom i, bottom i+1, top i+1).
        m.indices.push([a, c, d]);
        m.indices.push([a, d, b]);
    }
    m
}

/// Subdivision level of the sphere's icosphere: 20·4⁶ = 81 920 triangles.
pub const SPHERE_SUBDIVISIONS: u32 = 6;

/// The icosphere on the unit sphere before area correction (vertices exactly at radius 1).
pub fn unit_icosphere(levels: u32) -> TriangleMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut pos: Vec<[f64; 3]> = vec![
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    let norm = |p: [f64; 3]| {
        let l = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        [p[0] / l, p[1] / l, p[2] / l]
    };
    for p in &mut pos {
        *p = norm(*p);
    }
    let mut faces: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut cache = std::collections::HashMap::new();
        let mut mid = |a: u32, b: u32, pos: &mut Vec<[f64; 3]>| -> u32 {
            let key = (a.min(b), a.max(b));
            *cache.entry(key).or_insert_with(|| {
                let (p, q) = (pos[a as usize], pos[b as usize]);
                pos.push(norm([p[0] + q[0], p[1] + q[1], p[2] + q[2]]));
                (pos.len() - 1) as u32
            })
        };
        let mut next = Vec::with_capacity(faces.len() * 4);
        for [a, b, c] in faces {
            let ab = mid(a, b, &mut pos);
            let bc = mid(b, c, &mut pos);
            let ca = mid(c, a, &mut pos);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        faces = next;
    }
    let positions: Vec<Vec3> = pos.iter().map(|p| Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32)).collect();
    TriangleMesh { normals: Some(positions.clone()), positions, indices: faces, ..Default::default() }
}

/// Surface area of a mesh (sum of triangle areas, in f64).
pub fn mesh_area(m: &TriangleMesh) -> f64 {
    (0..m.triangle_count())
        .map(|i| {
            let [a, b, c] = m.triangle(i).map(|p| p.as_dvec3());
            0.5 * (b - a).cross(c - a).length()
        })
        .sum()
}

/// `sphere` of radius 1 at the origin, as a documented approximation: an icosphere with
/// [`SPHERE_SUBDIVISIONS`] subdivision levels (81 920 triangles). At this resolution the
/// inscribed polyhedron's area is below the sphere's by less than 0.1 % (7.5·10⁻⁵ relative), and the
/// vertices are then pushed out to the radius that makes the tessellated area exactly 4π, so
/// emitted power and uniform-area sampling match the analytic sphere; the surface deviates
/// from the true sphere by < 0.005 % of the radius. Shading normals are the exact sphere
/// normals at the vertices (interpolated across triangles).
pub fn sphere() -> TriangleMesh {
    static SPHERE: OnceLock<TriangleMesh> = OnceLock::new();
    SPHERE
        .get_or_init(|| {
            let mut m = unit_icosphere(SPHERE_SUBDIVISIONS);
            let k = (4.0 * PI / mesh_area(&m)).sqrt() as f32;
            for p in &mut m.positions {
                *p *= k;
            }
            m
        })
        .clone()
}
