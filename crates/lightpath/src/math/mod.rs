//! Vector math: a thin layer over `glam` (rays, boxes, orthonormal frames, transforms).

mod aabb;
mod animated;
mod frame;
mod ray;

pub use aabb::Aabb;
pub use animated::AnimatedTransform;
pub use frame::Frame;
pub use glam::{Mat3, Mat4, UVec2, Vec2, Vec3, Vec4};
pub use ray::Ray;

/// Mitsuba's `lookat` camera-to-world transform: camera +Z looks at `target`, +Y is `up`
/// (made orthogonal), +X = up × forward points to the image's *left*. lightpath uses the same
/// camera space as Mitsuba so that scene files mean the same thing in both.
/// Returns `None` when `up` is parallel to the view direction or the points coincide.
pub fn look_at(origin: Vec3, target: Vec3, up: Vec3) -> Option<Mat4> {
    let dir = (target - origin).normalize_or_zero();
    let left = up.normalize_or_zero().cross(dir).normalize_or_zero();
    if dir == Vec3::ZERO || left == Vec3::ZERO {
        return None;
    }
    let new_up = dir.cross(left);
    Some(Mat4::from_cols(left.extend(0.0), new_up.extend(0.0), dir.extend(0.0), origin.extend(1.0)))
}
