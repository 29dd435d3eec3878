use glam::Vec3;

/// A ray `o + t·d`. Intersections are reported for `t` in the open interval `(0, t_max)`;
/// `d` is unit length except for shadow rays to a point, where `t = 1` is the point.
#[derive(Clone, Copy, Debug)]
pub struct Ray {
    /// Origin.
    pub o: Vec3,
    /// Direction.
    pub d: Vec3,
}

impl Ray {
    /// A ray from its origin and direction.
    pub fn new(o: Vec3, d: Vec3) -> Ray {
        Ray { o, d }
    }
    /// The point at parameter `t`.
    pub fn at(&self, t: f32) -> Vec3 {
        self.o + self.d * t
    }
}
