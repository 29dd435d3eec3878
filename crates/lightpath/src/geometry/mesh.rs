use crate::color::Rgb;
use glam::{Mat4, Vec2, Vec3, Vec4, Vec4Swizzles};

/// An indexed triangle mesh in world space.
///
/// Front faces wind counter-clockwise: the geometric normal of triangle (p0, p1, p2) is
/// `normalize((p1 - p0) × (p2 - p0))`, as in Mitsuba. Vertex `normals`, when present, are
/// interpolated for shading; without them shading uses the face normal (`face_normals`).
#[derive(Clone, Debug, Default)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Optional per-vertex shading normals (same length as `positions`).
    pub normals: Option<Vec<Vec3>>,
    /// Optional per-vertex texture coordinates (same length as `positions`).
    pub uvs: Option<Vec<Vec2>>,
    /// Optional second set of per-vertex texture coordinates (glTF's `TEXCOORD_1`), read by
    /// textures that ask for [`UvSet::Second`](crate::texture::UvSet::Second).
    pub uvs1: Option<Vec<Vec2>>,
    /// Optional per-vertex tangents (glTF's `TANGENT`): xyz the direction of the shading
    /// frame's first axis, w = ±1 its handedness, the bitangent being w·(n × xyz). Without
    /// them the frame follows ∂p/∂u with w = +1 (Mitsuba's).
    pub tangents: Option<Vec<Vec4>>,
    /// Vertex indices, three per triangle.
    pub indices: Vec<[u32; 3]>,
    /// Optional per-vertex colours (Mitsuba's `vertex_color` attribute; same length as
    /// `positions`), interpolated at hits for `mesh_attribute` textures.
    pub vertex_colors: Option<Vec<Rgb>>,
    /// Optional per-vertex alphas (glTF's `COLOR_0` alpha; same length as `positions`),
    /// interpolated at hits for `mesh_attribute` textures.
    pub vertex_alphas: Option<Vec<f32>>,
    /// Optional per-triangle colours (Mitsuba's `face_color`; a polygon's colour repeated
    /// for each triangle of its fan; same length as `indices`).
    pub face_colors: Option<Vec<Rgb>>,
}

impl TriangleMesh {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }
    /// The three corners of triangle `i`.
    pub fn triangle(&self, i: usize) -> [Vec3; 3] {
        let [a, b, c] = self.indices[i];
        [self.positions[a as usize], self.positions[b as usize], self.positions[c as usize]]
    }
    /// Applies an affine transform to positions, and its inverse transpose to normals. A
    /// transform that mirrors (negative determinant) would turn front faces into back faces,
    /// so the winding is reversed to keep the geometric normal on the transformed side.
    pub fn transform(&mut self, m: &Mat4) {
        let m = Placement::new(*m);
        for p in &mut self.positions {
            *p = m.point(*p);
        }
        if let Some(ns) = &mut self.normals {
            for n in ns.iter_mut() {
                *n = m.normal(*n);
            }
        }
        if let Some(ts) = &mut self.tangents {
            for t in ts.iter_mut() {
                *t = m.tangent(*t);
            }
        }
        if m.mirrors() {
            self.flip_winding();
        }
    }
    /// Reverses the winding of every triangle, turning front faces into back faces.
    pub fn flip_winding(&mut self) {
        for t in &mut self.indices {
            t.swap(1, 2);
        }
    }
    /// Mitsuba's `flip_normals`: the geometric and shading normals both point the other way.
    pub fn flip_normals(&mut self) {
        self.flip_winding();
        if let Some(ns) = &mut self.normals {
            for n in ns.iter_mut() {
                *n = -*n;
            }
        }
        // The bitangent w·(n × t) keeps its direction with the normal reversed.
        if let Some(ts) = &mut self.tangents {
            for t in ts.iter_mut() {
                t.w = -t.w;
            }
        }
    }
    /// A mesh of the vertices `source` names (vertex `i` is this mesh's vertex `source[i]`,
    /// with every per-vertex attribute), without triangles or face colours: for loaders that
    /// split or re-index vertices.
    pub fn with_vertices(&self, source: &[u32]) -> TriangleMesh {
        fn pick<T: Copy>(values: &[T], source: &[u32]) -> Vec<T> {
            source.iter().map(|&v| values[v as usize]).collect()
        }
        TriangleMesh {
            positions: pick(&self.positions, source),
            normals: self.normals.as_deref().map(|v| pick(v, source)),
            uvs: self.uvs.as_deref().map(|v| pick(v, source)),
            uvs1: self.uvs1.as_deref().map(|v| pick(v, source)),
            tangents: self.tangents.as_deref().map(|v| pick(v, source)),
            vertex_colors: self.vertex_colors.as_deref().map(|v| pick(v, source)),
            vertex_alphas: self.vertex_alphas.as_deref().map(|v| pick(v, source)),
            indices: Vec::new(),
            face_colors: None,
        }
    }
    /// Appends another mesh's triangles (used by loaders that gather several groups). An
    /// attribute survives only if both meshes have it (or this one is empty).
    pub fn append(&mut self, other: &TriangleMesh) {
        let base = self.positions.len() as u32;
        let first = self.positions.is_empty();
        concat_attribute(&mut self.normals, other.normals.as_deref(), first);
        concat_attribute(&mut self.uvs, other.uvs.as_deref(), first);
        concat_attribute(&mut self.uvs1, other.uvs1.as_deref(), first);
        concat_attribute(&mut self.tangents, other.tangents.as_deref(), first);
        concat_attribute(&mut self.vertex_colors, other.vertex_colors.as_deref(), first);
        concat_attribute(&mut self.vertex_alphas, other.vertex_alphas.as_deref(), first);
        concat_attribute(&mut self.face_colors, other.face_colors.as_deref(), first);
        self.positions.extend_from_slice(&other.positions);
        self.indices.extend(other.indices.iter().map(|t| [t[0] + base, t[1] + base, t[2] + base]));
    }
}

/// An affine transform as it moves a mesh's vertices: positions by the matrix, normals by its
/// inverse transpose, tangents as surface directions. [`TriangleMesh::transform`] and the
/// hits on instances (which transform one triangle's vertices) share it, so an instance is
/// shaded exactly as its flattened copy.
#[derive(Clone, Copy, Debug)]
pub struct Placement {
    to_world: Mat4,
    /// The inverse transpose of `to_world` (so its transpose is the inverse).
    normal_matrix: Mat4,
    /// The determinant is negative.
    mirrors: bool,
}

impl Placement {
    /// True when `m` is finite and invertible in f32 (a normal, non-zero determinant and a
    /// finite inverse): what an instance's transform must be, as rays are moved by the inverse.
    pub fn is_invertible(m: &Mat4) -> bool {
        m.is_finite() && m.determinant().is_normal() && m.inverse().is_finite()
    }
    /// The placement by `to_world` (which must be invertible for normals to be defined).
    pub fn new(to_world: Mat4) -> Placement {
        Placement { to_world, normal_matrix: to_world.inverse().transpose(), mirrors: to_world.determinant() < 0.0 }
    }
    /// The matrix.
    pub fn to_world(&self) -> &Mat4 {
        &self.to_world
    }
    /// Its inverse.
    pub fn to_object(&self) -> Mat4 {
        self.normal_matrix.transpose()
    }
    /// A position moved.
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.to_world.transform_point3(p)
    }
    /// A unit normal moved (zero if it was zero).
    pub fn normal(&self, n: Vec3) -> Vec3 {
        self.normal_matrix.transform_vector3(n).normalize_or_zero()
    }
    /// A tangent moved: a mirror reverses the frame's handedness (n × t turns the other way
    /// against the mirrored bitangent).
    pub fn tangent(&self, t: Vec4) -> Vec4 {
        let handedness = if self.mirrors { -1.0 } else { 1.0 };
        self.to_world.transform_vector3(t.xyz()).normalize_or_zero().extend(t.w * handedness)
    }
    /// True when the transform mirrors (negative determinant): the winding must be reversed
    /// for front faces to stay on the normals' side.
    pub fn mirrors(&self) -> bool {
        self.mirrors
    }
}

/// `a` followed by `b` where both exist (or `a` is the attribute of an empty mesh); `None`
/// otherwise.
fn concat_attribute<T: Clone>(a: &mut Option<Vec<T>>, b: Option<&[T]>, first: bool) {
    *a = match (a.take(), b) {
        (Some(mut a), Some(b)) => {
            a.extend_from_slice(b);
            Some(a)
        }
        (None, Some(b)) if first => Some(b.to_vec()),
        _ => None,
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every per-vertex attribute follows the selected vertices; triangles and face colours
    /// are the caller's.
    #[test]
    fn with_vertices_picks_every_vertex_attribute() {
        let mesh = TriangleMesh {
            positions: vec![Vec3::X, Vec3::Y, Vec3::Z],
            normals: Some(vec![Vec3::X, Vec3::Y, Vec3::Z]),
            uvs1: Some(vec![Vec2::ZERO, Vec2::X, Vec2::Y]),
            vertex_alphas: Some(vec![0.1, 0.2, 0.3]),
            indices: vec![[0, 1, 2]],
            face_colors: Some(vec![Rgb::WHITE]),
            ..Default::default()
        };
        let m = mesh.with_vertices(&[2, 0, 2]);
        assert_eq!(m.positions, [Vec3::Z, Vec3::X, Vec3::Z]);
        assert_eq!(m.normals.as_deref(), Some(&[Vec3::Z, Vec3::X, Vec3::Z][..]));
        assert_eq!(m.uvs1.as_deref(), Some(&[Vec2::Y, Vec2::ZERO, Vec2::Y][..]));
        assert_eq!(m.vertex_alphas.as_deref(), Some(&[0.3, 0.1, 0.3][..]));
        assert!(m.uvs.is_none() && m.tangents.is_none() && m.vertex_colors.is_none());
        assert!(m.indices.is_empty() && m.face_colors.is_none());
    }

    /// Tangents turn with the mesh; a mirror and `flip_normals` reverse their handedness, so
    /// the bitangent w·(n × t) keeps following the surface.
    #[test]
    fn tangents_keep_their_bitangent_through_transforms() {
        let mut mesh = TriangleMesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            normals: Some(vec![Vec3::Z; 3]),
            tangents: Some(vec![Vec4::new(1.0, 0.0, 0.0, 1.0); 3]),
            indices: vec![[0, 1, 2]],
            ..Default::default()
        };
        let bitangent = |m: &TriangleMesh| {
            let (n, t) = (m.normals.as_ref().unwrap()[0], m.tangents.as_ref().unwrap()[0]);
            n.cross(t.xyz()) * t.w
        };
        assert_eq!(bitangent(&mesh), Vec3::Y);
        // Mirror x: the surface's +y direction is still +y.
        mesh.transform(&Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)));
        assert_eq!(mesh.tangents.as_ref().unwrap()[0], Vec4::new(-1.0, 0.0, 0.0, -1.0));
        assert!((bitangent(&mesh) - Vec3::Y).length() < 1e-6);
        // A quarter turn about z takes +y to −x.
        mesh.transform(&Mat4::from_rotation_z(std::f32::consts::FRAC_PI_2));
        assert!((bitangent(&mesh) + Vec3::X).length() < 1e-6);
        mesh.flip_normals();
        assert!((bitangent(&mesh) + Vec3::X).length() < 1e-6);
    }
}
