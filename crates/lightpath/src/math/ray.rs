use glam::Vec3;

/// A ray `o + t·d` at an instant `time` of the shutter interval. Intersections are reported
/// for `t` in the open interval `(0, t_max)`; `d` is unit length except for shadow rays to a
/// point, where `t = 1` is the point. Every ray of a camera path carries the camera ray's
/// time, at which moving instances are placed.
#[derive(Clone, Copy, Debug)]
pub struct Ray {
    /// Origin.
    pub o: Vec3,
    /// Direction.
    pub d: Vec3,
    /// The instant it travels at (0 in scenes where nothing moves).
    pub time: f32,
}

impl Ray {
    /// A ray from its origin and direction, at time 0.
    pub fn new(o: Vec3, d: Vec3) -> Ray {
        Ray { o, d, time: 0.0 }
    }
    /// The same ray at `time`.
    pub fn at_time(self, time: f32) -> Ray {
        Ray { time, ..self }
    }
    /// The point at parameter `t`.
    pub fn at(&self, t: f32) -> Vec3 {
        self.o + self.d * t
    }
}
