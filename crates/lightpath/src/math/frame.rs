use glam::Vec3;

/// An orthonormal frame (s, t, n); `n` is the local +z axis.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    /// Local +x.
    pub s: Vec3,
    /// Local +y.
    pub t: Vec3,
    /// Local +z.
    pub n: Vec3,
}

impl Frame {
    /// A frame around the unit vector `n`, built without branches on near-zero components
    /// (Duff et al. 2017, "Building an Orthonormal Basis, Revisited").
    pub fn from_z(n: Vec3) -> Frame {
        let sign = 1.0f32.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        let s = Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        let t = Vec3::new(b, sign + n.y * n.y * a, -n.y);
        Frame { s, t, n }
    }
    /// World direction to local coordinates.
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.s), v.dot(self.t), v.dot(self.n))
    }
    /// Local direction to world coordinates.
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        self.s * v.x + self.t * v.y + self.n * v.z
    }
    /// The frame with its normal (and `t`, to stay right-handed) reversed.
    pub fn flipped(&self) -> Frame {
        Frame { s: self.s, t: -self.t, n: -self.n }
    }
}
