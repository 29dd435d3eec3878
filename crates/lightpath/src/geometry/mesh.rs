use glam::{Mat4, Vec2, Vec3};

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
    /// Vertex indices, three per triangle.
    pub indices: Vec<[u32; 3]>,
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
        for p in &mut self.positions {
            *p = m.transform_point3(*p);
        }
        let normal_matrix = m.inverse().transpose();
        if let Some(ns) = &mut self.normals {
            for n in ns.iter_mut() {
                *n = normal_matrix.transform_vector3(*n).normalize_or_zero();
            }
        }
        if m.determinant() < 0.0 {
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
    }
    /// Appends another mesh's triangles (used by loaders that gather several groups).
    pub fn append(&mut self, other: &TriangleMesh) {
        let base = self.positions.len() as u32;
        let has_n =
            self.positions.is_empty() && other.normals.is_some() || self.normals.is_some() && other.normals.is_some();
        let has_uv = self.positions.is_empty() && other.uvs.is_some() || self.uvs.is_some() && other.uvs.is_some();
        self.positions.extend_from_slice(&other.positions);
        self.normals = if has_n {
            let mut n = self.normals.take().unwrap_or_default();
            n.extend_from_slice(other.normals.as_deref().unwrap_or(&[]));
            Some(n)
        } else {
            None
        };
        self.uvs = if has_uv {
            let mut u = self.uvs.take().unwrap_or_default();
            u.extend_from_slice(other.uvs.as_deref().unwrap_or(&[]));
            Some(u)
        } else {
            None
        };
        self.indices.extend(other.indices.iter().map(|t| [t[0] + base, t[1] + base, t[2] + base]));
    }
}
