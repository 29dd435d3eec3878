//! Transforms that move over the shutter interval: two keyframes, at a start and an end
//! time, each split into translation T, rotation R and the remaining stretch S (M = T·R·S),
//! interpolated linearly in T and S and by spherical linear interpolation in R, as pbrt-v4's
//! `AnimatedTransform` does (Shoemake and Duff 1992, "Matrix animation and polar
//! decomposition"; PBR 4th ed. §3.10). R comes from the polar decomposition of the linear
//! part, so shears and non-uniform scales stay in S.

use glam::{DMat3, DMat4, DQuat, DVec3};

use super::{Aabb, Mat4, Vec3};

/// A transform moving from `start` at `times[0]` to `end` at `times[1]`; before and after
/// those times it holds the nearer keyframe.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimatedTransform {
    start: Mat4,
    end: Mat4,
    times: [f32; 2],
    parts: [Parts; 2],
}

/// One keyframe's factors.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Parts {
    translation: DVec3,
    rotation: DQuat,
    stretch: DMat3,
}

impl Parts {
    /// The factors of `m`'s affine part (its projective row is ignored).
    fn of(m: Mat4) -> Parts {
        let m = m.as_dmat4();
        let linear = DMat3::from_mat4(m);
        // Polar decomposition by averaging with the inverse transpose until it settles.
        let mut r = linear;
        for _ in 0..100 {
            let next = 0.5 * (r + r.inverse().transpose());
            let change = (0..3).map(|c| (next.col(c) - r.col(c)).abs().element_sum()).fold(0.0, f64::max);
            r = next;
            if change < 1e-12 {
                break;
            }
        }
        // A mirroring transform leaves a reflection in R: move its sign into S.
        if r.determinant() < 0.0 {
            r = -r;
        }
        Parts {
            translation: m.w_axis.truncate(),
            rotation: DQuat::from_mat3(&r).normalize(),
            stretch: r.transpose() * linear,
        }
    }
}

impl AnimatedTransform {
    /// The motion from `start` at `times[0]` to `end` at `times[1]` (`times[0] < times[1]`,
    /// both finite; the caller checks them).
    pub fn new(start: Mat4, end: Mat4, times: [f32; 2]) -> AnimatedTransform {
        let (a, mut b) = (Parts::of(start), Parts::of(end));
        // The shorter way round.
        if a.rotation.dot(b.rotation) < 0.0 {
            b.rotation = -b.rotation;
        }
        AnimatedTransform { start, end, times, parts: [a, b] }
    }

    /// The transform at `time`: each keyframe exactly at and beyond its time.
    pub fn at(&self, time: f32) -> Mat4 {
        let t = (time - self.times[0]) / (self.times[1] - self.times[0]);
        if !(t > 0.0) {
            return self.start;
        }
        if t >= 1.0 {
            return self.end;
        }
        let [a, b] = &self.parts;
        let t = t as f64;
        let translation = a.translation.lerp(b.translation, t);
        let rotation = a.rotation.slerp(b.rotation, t);
        let stretch = DMat3::from_cols(
            a.stretch.x_axis.lerp(b.stretch.x_axis, t),
            a.stretch.y_axis.lerp(b.stretch.y_axis, t),
            a.stretch.z_axis.lerp(b.stretch.z_axis, t),
        );
        let linear = DMat3::from_quat(rotation) * stretch;
        DMat4::from_cols(
            linear.x_axis.extend(0.0),
            linear.y_axis.extend(0.0),
            linear.z_axis.extend(0.0),
            translation.extend(1.0),
        )
        .as_mat4()
    }

    /// A box holding every point of `object` (an object-space box) at every time: the boxes
    /// at 65 evenly spaced instants of the motion, widened by how far any point can travel in
    /// half a step. A point x moves at most |ΔT| + θ·max(|S₀x|, |S₁x|) + ‖ΔS‖·|x| per unit of
    /// the interpolation parameter (θ the rotation's angle, constant in angular speed under
    /// slerp), and each of these is largest at a corner of the box.
    pub fn bounds(&self, object: Aabb) -> Aabb {
        if object.is_empty() {
            return Aabb::EMPTY;
        }
        let corners = object.corners();
        let [a, b] = &self.parts;
        let angle = 2.0 * a.rotation.dot(b.rotation).abs().min(1.0).acos();
        let stretch_change = (0..3).map(|c| (b.stretch.col(c) - a.stretch.col(c)).length_squared()).sum::<f64>().sqrt();
        let speed = corners
            .iter()
            .map(|c| {
                let x = c.as_dvec3();
                let stretched = (a.stretch * x).length().max((b.stretch * x).length());
                (b.translation - a.translation).length() + angle * stretched + stretch_change * x.length()
            })
            .fold(0.0, f64::max);
        const STEPS: usize = 64;
        let mut bounds = Aabb::EMPTY;
        for k in 0..=STEPS {
            let time = self.times[0] + (self.times[1] - self.times[0]) * k as f32 / STEPS as f32;
            let m = self.at(time);
            for c in corners {
                bounds = bounds.grow(m.transform_point3(c));
            }
        }
        // Half a step of travel, and a relative margin for the f32 rounding of the samples.
        let pad = (0.5 * speed / STEPS as f64) as f32 + 1e-5 * bounds.min.abs().max(bounds.max.abs()).max_element();
        Aabb::new(bounds.min - Vec3::splat(pad), bounds.max + Vec3::splat(pad))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;

    fn close(a: Mat4, b: Mat4, tol: f32) -> bool {
        a.abs_diff_eq(b, tol)
    }

    /// Keyframes are reproduced at and beyond their times; a translation moves linearly, a
    /// rotation at constant angular speed (90° about y is 45° halfway), a scale linearly, and a
    /// mirroring shear-and-scale keyframe is recovered exactly by its factors.
    #[test]
    fn interpolation_follows_the_factors() {
        let start = Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0));
        let end = Mat4::from_translation(Vec3::new(3.0, 2.0, -1.0))
            * Mat4::from_rotation_y(std::f32::consts::FRAC_PI_2)
            * Mat4::from_scale(Vec3::new(3.0, 1.0, 1.0));
        let m = AnimatedTransform::new(start, end, [0.0, 2.0]);
        assert_eq!(m.at(-1.0), start);
        assert_eq!(m.at(0.0), start);
        assert_eq!(m.at(2.0), end);
        assert_eq!(m.at(5.0), end);
        let want = Mat4::from_translation(Vec3::new(2.0, 2.0, 1.0))
            * Mat4::from_rotation_y(std::f32::consts::FRAC_PI_4)
            * Mat4::from_scale(Vec3::new(2.0, 1.0, 1.0));
        assert!(close(m.at(1.0), want, 1e-5), "{:?}", m.at(1.0));
        let sheared =
            Mat4::from_cols_array(&[1.0, 0.3, 0.0, 0.0, 0.5, -2.0, 0.1, 0.0, 0.0, 0.2, 1.5, 0.0, 4.0, 5.0, 6.0, 1.0]);
        assert!(sheared.determinant() < 0.0);
        let p = Parts::of(sheared);
        let rebuilt = DMat3::from_quat(p.rotation) * p.stretch;
        assert!(rebuilt.abs_diff_eq(DMat3::from_mat4(sheared.as_dmat4()), 1e-6), "{rebuilt:?}");
        let still = AnimatedTransform::new(sheared, sheared, [0.0, 1.0]);
        assert!(close(still.at(0.37), sheared, 1e-5));
    }

    /// The motion bounds hold the object box's points at every time: 20 000 random points of
    /// the box at random times, under a motion that translates, turns by 170° and stretches.
    #[test]
    fn bounds_hold_the_moving_box() {
        let start = Mat4::from_scale(Vec3::new(0.5, 2.0, 1.0));
        let end = Mat4::from_translation(Vec3::new(4.0, -1.0, 2.0))
            * Mat4::from_axis_angle(Vec3::new(1.0, 2.0, 0.5).normalize(), 170f32.to_radians())
            * Mat4::from_scale(Vec3::new(2.0, 0.7, 1.3));
        let m = AnimatedTransform::new(start, end, [0.0, 1.0]);
        let object = Aabb::new(Vec3::new(-1.0, 0.0, -0.5), Vec3::new(2.0, 1.0, 0.5));
        let b = m.bounds(object);
        let mut rng = Pcg32::new(3, 5);
        for _ in 0..20_000 {
            let x = object.min + (object.max - object.min) * Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
            let p = m.at(rng.next_f32()).transform_point3(x);
            assert!(p.cmpge(b.min).all() && p.cmple(b.max).all(), "{p} outside {b:?}");
        }
        // And they are not needlessly loose: within the sampled boxes' extent plus a margin.
        let sampled = (0..=1000).fold(Aabb::EMPTY, |acc, k| {
            let t = m.at(k as f32 / 1000.0);
            object.corners().into_iter().fold(acc, |acc, c| acc.grow(t.transform_point3(c)))
        });
        assert!((b.extent() - sampled.extent()).max_element() < 0.6, "{b:?} against {sampled:?}");
    }
}
