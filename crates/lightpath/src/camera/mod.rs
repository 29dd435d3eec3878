//! Cameras: Mitsuba's `perspective` (pinhole), `thinlens` and `orthographic` sensors, its
//! measuring sensors ([`meter`]), and pbrt's `spherical` and `realistic` cameras.
//!
//! Camera space is Mitsuba's: +Z looks forward, +Y is up and +X points to the image's left, so
//! film position (0, 0) (the top-left corner) looks along (+tan x, +tan y, 1).

pub mod meter;
pub mod realistic;

use crate::math::{AnimatedTransform, Mat4, Ray, Vec2, Vec3};
use crate::sampling::{equal_area_square_to_sphere, sample_uniform_disk_concentric};
#[cfg(test)]
use crate::scene::CameraMotion;
use crate::scene::{CameraDesc, FovAxis, Projection, SphereMapping};

/// Where on the film and the lens a camera ray starts.
#[derive(Clone, Copy, Debug)]
pub struct CameraSample {
    /// Film position in pixels, (0, 0) being the top-left corner of the image.
    pub p_film: Vec2,
    /// Lens sample in [0, 1)².
    pub p_lens: Vec2,
    /// Where in the shutter interval, in [0, 1).
    pub time: f32,
}

/// A camera ray: where it starts and goes in world space, how far it may go, and its weight
/// (1 but for a lens system's rays, whose weight may be 0 where the lenses block them).
#[derive(Clone, Copy, Debug)]
pub struct CameraRay {
    /// Unit direction, from the near plane (or the front lens).
    pub ray: Ray,
    /// The ray distance to the far plane.
    pub t_max: f32,
    /// The factor on the radiance the ray brings back.
    pub weight: f32,
}

/// A perspective camera with an optional thin lens, or an orthographic one.
#[derive(Clone, Debug)]
pub struct Camera {
    projection: Projection,
    to_world: Mat4,
    /// tan of the half field of view along x and y.
    tan_half: Vec2,
    /// The whole film's size in pixels.
    resolution: Vec2,
    /// Where the image starts on the film (a crop window), in pixels.
    offset: Vec2,
    near_clip: f32,
    far_clip: f32,
    aperture_radius: f32,
    focus_distance: f32,
    /// Added to the position on the film in [0, 1]² (Mitsuba's principal point offset).
    principal_point: Vec2,
    /// The shutter's opening and closing times.
    shutter: [f32; 2],
    /// A lens system's film size in metres (pbrt's physical extent), else zero.
    film_extent: Vec2,
    /// A moving camera's motion and the camera-space change applied before it.
    motion: Option<Box<(AnimatedTransform, Mat4)>>,
    /// The scene's bounding sphere (centre, radius), where a `distant` sensor's rays start.
    scene_sphere: (Vec3, f32),
    /// A batch's sub-cameras, each for its slice of the film (see [`Projection::Batch`]).
    batch: std::sync::Arc<[Camera]>,
}

/// The tangents of the half fields of view along x and y of a `w × h` image whose full field
/// of view along `axis` is `fov_degrees` (Mitsuba's `fov_axis` rules, shared by the
/// perspective sensors and the projector emitter).
pub fn tan_half_fov(fov_degrees: f32, axis: FovAxis, w: f32, h: f32) -> Vec2 {
    let t = (0.5 * fov_degrees.to_radians()).tan();
    let aspect = w / h;
    let axis_x = match axis {
        FovAxis::X => true,
        FovAxis::Y => false,
        FovAxis::Smaller => w <= h,
        FovAxis::Larger => w > h,
        FovAxis::Diagonal => {
            let diag = (w * w + h * h).sqrt();
            return Vec2::new(t * w / diag, t * h / diag);
        }
    };
    if axis_x {
        Vec2::new(t, t / aspect)
    } else {
        Vec2::new(t * aspect, t)
    }
}

impl Camera {
    /// The camera of `desc` for a `width × height` film. Fails on a field of view outside
    /// (0°, 180°), non-positive clip distances or a degenerate transform.
    pub fn new(desc: &CameraDesc, width: u32, height: u32) -> Result<Camera, String> {
        if desc.projection == Projection::Perspective && !(desc.fov_degrees > 0.0 && desc.fov_degrees < 180.0) {
            return Err(format!("field of view {}° is outside (0°, 180°)", desc.fov_degrees));
        }
        if !(desc.near_clip > 0.0 && desc.far_clip > desc.near_clip) {
            return Err(format!("clip range [{}, {}] is invalid", desc.near_clip, desc.far_clip));
        }
        if !(desc.aperture_radius >= 0.0 && desc.focus_distance > 0.0) {
            return Err("aperture radius must be ≥ 0 and focus distance > 0".into());
        }
        let degenerate = |m: &Mat4| !m.determinant().is_finite() || m.determinant() == 0.0 || !m.is_finite();
        if degenerate(&desc.to_world) {
            return Err("camera to_world transform is degenerate".into());
        }
        if let Some(m) = &desc.motion {
            if [m.start, m.end, m.local].iter().any(degenerate) {
                return Err("a transform of the camera's motion is degenerate".into());
            }
            let [t0, t1] = m.times;
            if !(t0.is_finite() && t1.is_finite() && t0 < t1) {
                return Err(format!("the camera motion's times {t0} and {t1} must be finite and increasing"));
            }
        }
        let (w, h) = (width as f32, height as f32);
        let aspect = w / h;
        if let Projection::Batch(cameras) = &desc.projection {
            let n = cameras.len() as u32;
            if n == 0 || width % n != 0 {
                return Err(format!("a batch of {n} cameras needs a film width ({width}) that they divide evenly"));
            }
            let batch = cameras.iter().map(|c| Camera::new(c, width / n, height)).collect::<Result<_, _>>()?;
            return Ok(Camera { batch, ..Camera::with_tan(desc, Vec2::ONE, w, h) });
        }
        if desc.projection == Projection::Orthographic {
            return Ok(Camera::with_tan(desc, Vec2::new(1.0, 1.0 / aspect), w, h));
        }
        if let Projection::Realistic(lens) = &desc.projection {
            // pbrt's physical extent: the film's diagonal split by the image's aspect.
            let x = lens.film_diagonal() / (1.0 + 1.0 / (aspect * aspect)).sqrt();
            let film_extent = Vec2::new(x, x / aspect);
            return Ok(Camera { film_extent, ..Camera::with_tan(desc, Vec2::ONE, w, h) });
        }
        Ok(Camera::with_tan(desc, tan_half_fov(desc.fov_degrees, desc.fov_axis, w, h), w, h))
    }

    fn with_tan(desc: &CameraDesc, tan_half: Vec2, w: f32, h: f32) -> Camera {
        Camera {
            projection: desc.projection.clone(),
            to_world: desc.to_world,
            tan_half,
            resolution: Vec2::new(w, h),
            offset: Vec2::ZERO,
            near_clip: desc.near_clip,
            far_clip: desc.far_clip,
            aperture_radius: desc.aperture_radius,
            focus_distance: desc.focus_distance,
            principal_point: desc.principal_point_offset,
            shutter: desc.shutter,
            film_extent: Vec2::ZERO,
            motion: desc.motion.as_ref().map(|m| Box::new((AnimatedTransform::new(m.start, m.end, m.times), m.local))),
            scene_sphere: (Vec3::ZERO, 0.0),
            batch: std::sync::Arc::new([]),
        }
    }

    /// The camera for a scene within the sphere (`centre`, `radius`), which only a `distant`
    /// sensor needs (its rays start outside it). The radius is widened a little, as Mitsuba
    /// widens it, so that no surface lies on the sphere.
    pub fn fit_to_scene(self, centre: Vec3, radius: f32) -> Camera {
        let batch = self.batch.iter().map(|c| c.clone().fit_to_scene(centre, radius)).collect();
        Camera { scene_sphere: (centre, (radius * (1.0 + 1e-4)).max(1e-4)), batch, ..self }
    }

    /// The camera for an image that starts at pixel `offset` of its film (a crop window):
    /// `generate_ray` takes the image's film coordinates.
    pub fn with_offset(self, offset: Vec2) -> Camera {
        Camera { offset, ..self }
    }

    /// True when `generate_ray` reads the lens position (a thin lens of non-zero aperture,
    /// or a lens system).
    pub fn has_lens(&self) -> bool {
        match self.projection {
            Projection::Perspective => self.aperture_radius > 0.0,
            Projection::Realistic(_) | Projection::Irradiancemeter(_) => true,
            Projection::Distant(ref target) => !matches!(target, meter::DistantTarget::Point(_)),
            Projection::Orthographic | Projection::Spherical(_) | Projection::Radiancemeter => false,
            Projection::Batch(_) => self.batch.iter().any(Camera::has_lens),
        }
    }

    /// True when the camera moves during the shutter interval: its rays then need a time.
    pub fn moves(&self) -> bool {
        self.motion.is_some()
    }

    /// The world-space ray through `s` (unit direction, starting on the near plane), the ray
    /// distance to the far plane and the ray's weight, at its time in the shutter interval,
    /// from where the camera is then.
    pub fn generate_ray(&self, s: &CameraSample) -> CameraRay {
        if !self.batch.is_empty() {
            return self.batch_ray(s);
        }
        let [open, close] = self.shutter;
        let time = open + (close - open) * s.time;
        let to_world = match self.motion.as_deref() {
            None => self.to_world,
            Some((motion, local)) => motion.at(time) * *local,
        };
        let (ray, t_max, weight) = match &self.projection {
            Projection::Realistic(lens) => self.lens_system_ray(lens, s, &to_world),
            Projection::Radiancemeter | Projection::Distant(_) | Projection::Irradiancemeter(_) => {
                self.meter_ray(s, &to_world)
            }
            _ => {
                let (ray, t_max) = self.generate_still_ray(s, &to_world);
                (ray, t_max, 1.0)
            }
        };
        CameraRay { ray: ray.at_time(time), t_max, weight }
    }

    /// [`generate_ray`](Self::generate_ray) from camera space placed by `to_world`, for the
    /// cameras whose rays all have weight 1.
    #[inline(always)]
    fn generate_still_ray(&self, s: &CameraSample, to_world: &Mat4) -> (Ray, f32) {
        if let Projection::Spherical(mapping) = self.projection {
            return self.spherical_ray(mapping, s, to_world);
        }
        let ndc = (s.p_film + self.offset) / self.resolution + self.principal_point;
        if matches!(self.projection, Projection::Orthographic) {
            // `tan_half` holds the half extents of the view square in camera space.
            let o =
                Vec3::new((1.0 - 2.0 * ndc.x) * self.tan_half.x, (1.0 - 2.0 * ndc.y) * self.tan_half.y, self.near_clip);
            let d = to_world.transform_vector3(Vec3::Z);
            let scale = d.length();
            let ray = Ray::new(to_world.transform_point3(o), d / scale);
            return (ray, (self.far_clip - self.near_clip) * scale);
        }
        // Direction of the pinhole ray in camera space, on the plane z = 1.
        let d = Vec3::new((1.0 - 2.0 * ndc.x) * self.tan_half.x, (1.0 - 2.0 * ndc.y) * self.tan_half.y, 1.0);
        let (o_cam, d_cam) = if self.aperture_radius > 0.0 {
            // Thin lens: every ray through the lens meets the pinhole ray on the focus plane.
            let lens = self.aperture_radius * sample_uniform_disk_concentric(s.p_lens);
            let o = Vec3::new(lens.x, lens.y, 0.0);
            (o, d * self.focus_distance - o)
        } else {
            (Vec3::ZERO, d)
        };
        let d_cam = d_cam.normalize();
        // Clip distances are measured along the view axis, as in Mitsuba.
        let inv_z = 1.0 / d_cam.z;
        let o_cam = o_cam + d_cam * (self.near_clip * inv_z);
        let origin = to_world.transform_point3(o_cam);
        let dir_world = to_world.transform_vector3(d_cam);
        let scale = dir_world.length();
        let ray = Ray::new(origin, dir_world / scale);
        (ray, (self.far_clip - self.near_clip) * inv_z * scale)
    }

    /// A lens system's ray (pbrt-v4's `RealisticCamera::GenerateRay`) and its weight; a ray
    /// the lenses block has weight 0. The film point of pixel position `uv` ∈ [0, 1]² is
    /// (−(u − ½)·width, (v − ½)·height) in pbrt's camera space (the lens inverts the image),
    /// whose x is lightpath's −x.
    #[cold]
    #[inline(never)]
    fn lens_system_ray(&self, lens: &realistic::LensSystem, s: &CameraSample, to_world: &Mat4) -> (Ray, f32, f32) {
        let uv = (s.p_film + self.offset) / self.resolution;
        let film = Vec2::new(-(uv.x - 0.5) * self.film_extent.x, (uv.y - 0.5) * self.film_extent.y);
        let mirror = |v: Vec3| Vec3::new(-v.x, v.y, v.z);
        let (o, d, weight) = lens.sample_ray(film, s.p_lens).unwrap_or((Vec3::ZERO, Vec3::Z, 0.0));
        let dir_world = to_world.transform_vector3(mirror(d));
        let scale = dir_world.length();
        (Ray::new(to_world.transform_point3(mirror(o)), dir_world / scale), self.far_clip * scale, weight)
    }

    /// A batch's ray: from the sub-camera whose slice of the film the film position falls in,
    /// at the position within that slice, at the batch's shutter time.
    #[cold]
    #[inline(never)]
    fn batch_ray(&self, s: &CameraSample) -> CameraRay {
        let x = s.p_film.x + self.offset.x;
        let slice = self.resolution.x / self.batch.len() as f32;
        let k = ((x / slice).max(0.0) as usize).min(self.batch.len() - 1);
        let [open, close] = self.shutter;
        let time = open + (close - open) * s.time;
        let local =
            CameraSample { p_film: Vec2::new(x - k as f32 * slice, s.p_film.y + self.offset.y), time: 0.0, ..*s };
        let ray = self.batch[k].generate_ray(&local);
        CameraRay { ray: ray.ray.at_time(time), ..ray }
    }

    /// A measuring sensor's ray ([`meter`]) and its weight; these rays are not clipped.
    #[cold]
    #[inline(never)]
    fn meter_ray(&self, s: &CameraSample, to_world: &Mat4) -> (Ray, f32, f32) {
        let d = to_world.transform_vector3(Vec3::Z).normalize();
        let (o, d, weight) = match &self.projection {
            Projection::Distant(target) => {
                let (centre, radius) = self.scene_sphere;
                (meter::distant_origin(target, &crate::math::Frame::from_z(d), d, centre, radius, s.p_lens), d, 1.0)
            }
            Projection::Irradiancemeter(surface) => {
                // The film position picks the point (on a one-pixel film, uniformly over the
                // surface), as Mitsuba passes it to the shape's `sample_position`.
                let uv =
                    ((s.p_film + self.offset) / self.resolution).clamp(Vec2::ZERO, Vec2::splat(1.0 - f32::EPSILON));
                let (o, d) = meter::irradiance_ray(surface, uv, s.p_lens);
                (o, d, std::f32::consts::PI)
            }
            _ => (to_world.transform_point3(Vec3::ZERO), d, 1.0),
        };
        (Ray::new(o, d), f32::INFINITY, weight)
    }

    /// A spherical camera's ray (kept out of line: the other projections' path is the hot one).
    #[cold]
    #[inline(never)]
    fn spherical_ray(&self, mapping: SphereMapping, s: &CameraSample, to_world: &Mat4) -> (Ray, f32) {
        let d = sphere_direction(mapping, (s.p_film + self.offset) / self.resolution);
        let dir_world = to_world.transform_vector3(Vec3::new(-d.x, d.y, d.z));
        let scale = dir_world.length();
        (Ray::new(to_world.transform_point3(Vec3::ZERO), dir_world / scale), self.far_clip * scale)
    }
}

/// The direction in pbrt's camera space of film point `uv` of a spherical camera (pbrt-v4's
/// `SphericalCamera::GenerateRay`): the mapping's direction with its y and z swapped, so that
/// the image's top looks up. Points beyond the square (a filter's tails) fold back onto it as
/// the sphere does: an equal-area square's across the nearer edge's midpoint, latitude and
/// longitude by their periods.
fn sphere_direction(mapping: SphereMapping, uv: Vec2) -> Vec3 {
    let d = match mapping {
        SphereMapping::Equirectangular => {
            let (theta, phi) = (std::f32::consts::PI * uv.y, std::f32::consts::TAU * uv.x);
            let (sin_theta, cos_theta) = theta.sin_cos();
            Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta)
        }
        SphereMapping::EqualArea => equal_area_square_to_sphere(wrap_equal_area_square(uv)),
    };
    Vec3::new(d.x, d.z, d.y)
}

/// pbrt's `WrapEqualAreaSquare`: a point just outside the unit square mirrored back in, about
/// the midpoint of the edge it crossed (the same direction under the equal-area mapping).
fn wrap_equal_area_square(mut uv: Vec2) -> Vec2 {
    if uv.x < 0.0 {
        (uv.x, uv.y) = (-uv.x, 1.0 - uv.y);
    } else if uv.x > 1.0 {
        (uv.x, uv.y) = (2.0 - uv.x, 1.0 - uv.y);
    }
    if uv.y < 0.0 {
        (uv.x, uv.y) = (1.0 - uv.x, -uv.y);
    } else if uv.y > 1.0 {
        (uv.x, uv.y) = (1.0 - uv.x, 2.0 - uv.y);
    }
    uv
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::look_at;

    fn desc(aperture_radius: f32, fov_axis: FovAxis) -> CameraDesc {
        CameraDesc {
            projection: Projection::Perspective,
            to_world: look_at(Vec3::new(1.0, 2.0, 3.0), Vec3::new(1.0, 2.0, 4.0), Vec3::Y).unwrap(),
            fov_degrees: 90.0,
            fov_axis,
            near_clip: 0.01,
            far_clip: 100.0,
            aperture_radius,
            focus_distance: 5.0,
            principal_point_offset: glam::Vec2::ZERO,
            medium: None,
            shutter: [0.0, 0.0],
            motion: None,
        }
    }

    fn sample(x: f32, y: f32) -> CameraSample {
        CameraSample { p_film: Vec2::new(x, y), p_lens: Vec2::splat(0.5), time: 0.0 }
    }

    /// A principal point offset (dx, dy) shifts the image: the shifted camera's ray through a
    /// pixel is the plain camera's through the pixel (dx·w, dy·h) further right and down, so
    /// the content moves left and up (as Mitsuba 3.9.1 renders it: +0.1 moves a light 6.4
    /// pixels left on a 64-pixel-wide film).
    #[test]
    fn principal_point_offset_shifts_the_image() {
        let plain = Camera::new(&desc(0.0, FovAxis::X), 64, 48).unwrap();
        let shifted_desc = CameraDesc { principal_point_offset: Vec2::new(0.1, -0.25), ..desc(0.0, FovAxis::X) };
        let shifted = Camera::new(&shifted_desc, 64, 48).unwrap();
        for (x, y) in [(0.5, 0.5), (32.0, 24.0), (60.25, 3.5)] {
            let a = shifted.generate_ray(&sample(x, y)).ray;
            let b = plain.generate_ray(&sample(x + 6.4, y - 12.0)).ray;
            assert!((a.d - b.d).length() < 1e-6 && (a.o - b.o).length() < 1e-5, "{a:?} vs {b:?}");
        }
    }

    /// Mitsuba's camera space: the image's left edge looks toward +X, its top toward +Y.
    #[test]
    fn pinhole_orientation_and_field_of_view() {
        let cam = Camera::new(&desc(0.0, FovAxis::X), 200, 100).unwrap();
        let centre = cam.generate_ray(&sample(100.0, 50.0)).ray;
        assert!((centre.d - Vec3::Z).length() < 1e-6);
        let left = cam.generate_ray(&sample(0.0, 50.0)).ray;
        // fov 90° along x: the left edge is 45° off axis toward +X.
        assert!((left.d - Vec3::new(1.0, 0.0, 1.0).normalize()).length() < 1e-6, "{:?}", left.d);
        let top = cam.generate_ray(&sample(100.0, 0.0)).ray;
        assert!(top.d.y > 0.0 && (top.d.y / top.d.z - 0.5).abs() < 1e-6, "aspect 2: tan y = 0.5");
        // Rays start on the near plane, 0.01 along the view axis.
        assert!((left.o.z - 3.01).abs() < 1e-5);
        let cam_y = Camera::new(&desc(0.0, FovAxis::Y), 200, 100).unwrap();
        let top = cam_y.generate_ray(&sample(100.0, 0.0)).ray;
        assert!((top.d.y / top.d.z - 1.0).abs() < 1e-6);
    }

    /// Every lens sample of a film point passes through the same point on the focus plane.
    #[test]
    fn thin_lens_focuses_on_the_focus_plane() {
        let cam = Camera::new(&desc(0.5, FovAxis::X), 64, 64).unwrap();
        let mut focus_points = Vec::new();
        for (i, j) in [(0.1, 0.2), (0.9, 0.5), (0.5, 0.99), (0.3, 0.7)] {
            let ray = cam
                .generate_ray(&CameraSample { p_film: Vec2::new(10.0, 20.0), p_lens: Vec2::new(i, j), time: 0.0 })
                .ray;
            // The focus plane is z = 3 + 5 in world space.
            let t = (8.0 - ray.o.z) / ray.d.z;
            focus_points.push(ray.at(t));
        }
        for p in &focus_points[1..] {
            assert!((*p - focus_points[0]).length() < 1e-4, "{focus_points:?}");
        }
        let a = cam
            .generate_ray(&CameraSample { p_film: Vec2::new(10.0, 20.0), p_lens: Vec2::new(0.1, 0.2), time: 0.0 })
            .ray;
        let b = cam
            .generate_ray(&CameraSample { p_film: Vec2::new(10.0, 20.0), p_lens: Vec2::new(0.9, 0.5), time: 0.0 })
            .ray;
        assert!((a.o - b.o).length() > 0.1, "the lens has an aperture");
    }

    /// Mitsuba's orthographic camera: parallel rays from x ∈ [-1, 1] over the width,
    /// y ∈ [-1/aspect, 1/aspect], +X to the image's left; `to_world` scales the extent.
    #[test]
    fn orthographic_rays_are_parallel() {
        let mut d = desc(0.0, FovAxis::X);
        d.projection = Projection::Orthographic;
        d.to_world = d.to_world * Mat4::from_scale(Vec3::splat(2.0));
        let cam = Camera::new(&d, 200, 100).unwrap();
        let left = cam.generate_ray(&sample(0.0, 50.0)).ray;
        let top = cam.generate_ray(&sample(100.0, 0.0)).ray;
        assert!((left.d - Vec3::Z).length() < 1e-6 && (top.d - Vec3::Z).length() < 1e-6);
        // Camera origin (1, 2, 3); extent scaled by 2: left edge at x = 1 + 2, top at y = 2 + 1.
        assert!((left.o.x - 3.0).abs() < 1e-5 && (left.o.y - 2.0).abs() < 1e-5, "{:?}", left.o);
        assert!((top.o.y - 3.0).abs() < 1e-5 && (top.o.x - 1.0).abs() < 1e-5, "{:?}", top.o);
    }

    /// A moving camera: rays at the shutter's opening come from the start transform, at its
    /// closing from the end one, between from the interpolation (halfway along a translation,
    /// a rotation's angle halved), with the camera-space change applied before the motion; the
    /// ray's time is the shutter time.
    #[test]
    fn moving_camera_rays_follow_the_motion() {
        let start = look_at(Vec3::new(1.0, 2.0, 3.0), Vec3::new(1.0, 2.0, 4.0), Vec3::Y).unwrap();
        let end = Mat4::from_translation(Vec3::new(4.0, 0.0, 0.0)) * Mat4::from_rotation_y(0.8) * start;
        let local = Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
        let d = CameraDesc {
            to_world: start * local,
            shutter: [2.0, 4.0],
            motion: Some(CameraMotion { start, end, times: [2.0, 4.0], local }),
            ..desc(0.0, FovAxis::X)
        };
        let cam = Camera::new(&d, 64, 64).unwrap();
        assert!(cam.moves());
        let still =
            |m: Mat4| Camera::new(&CameraDesc { to_world: m * local, ..desc(0.0, FovAxis::X) }, 64, 64).unwrap();
        let at = |c: &Camera, time: f32| c.generate_ray(&CameraSample { time, ..sample(5.0, 40.0) }).ray;
        for (time, pose) in [(0.0, start), (1.0, end)] {
            let (a, b) = (at(&cam, time), at(&still(pose), 0.0));
            assert!((a.o - b.o).length() < 1e-4 && (a.d - b.d).length() < 1e-5, "{a:?} vs {b:?}");
        }
        let half = Mat4::from_translation(Vec3::new(2.0, 0.0, 0.0)) * Mat4::from_rotation_y(0.4) * start;
        let (a, b) = (at(&cam, 0.5), at(&still(half), 0.0));
        // The rotation is halved, the camera's position (its transform's translation) moves
        // in a straight line: the ray starts near the midpoint (0.01 along it, the near plane).
        assert!((a.d - b.d).length() < 1e-5, "{:?} vs {:?}", a.d, b.d);
        let midpoint = 0.5 * (start.w_axis.truncate() + end.w_axis.truncate());
        assert!((a.o - midpoint).length() < 0.02, "{:?} vs {midpoint:?}", a.o);
        assert_eq!(at(&cam, 0.25).time, 2.5);
        let bad = CameraDesc { motion: Some(CameraMotion { start, end, times: [1.0, 1.0], local }), ..d.clone() };
        assert!(Camera::new(&bad, 8, 8).unwrap_err().contains("increasing"));
    }

    /// A spherical camera's film points just beyond the square (a wide filter's) look in
    /// nearly the directions of their neighbours just inside: the equal-area square folds
    /// back across each edge, latitude and longitude wrap.
    #[test]
    fn spherical_film_points_beyond_the_square_wrap() {
        let e = 1e-3;
        for mapping in [SphereMapping::EqualArea, SphereMapping::Equirectangular] {
            for (inside, outside) in [
                (Vec2::new(e, 0.3), Vec2::new(-e, 0.3)),
                (Vec2::new(1.0 - e, 0.8), Vec2::new(1.0 + e, 0.8)),
                (Vec2::new(0.3, e), Vec2::new(0.3, -e)),
                (Vec2::new(0.6, 1.0 - e), Vec2::new(0.6, 1.0 + e)),
            ] {
                let (a, b) = (sphere_direction(mapping, inside), sphere_direction(mapping, outside));
                assert!((a - b).length() < 0.02, "{mapping:?}: {inside} → {a}, {outside} → {b}");
                assert!((b.length() - 1.0).abs() < 1e-5);
            }
        }
    }

    #[test]
    fn rejects_bad_parameters() {
        let mut d = desc(0.0, FovAxis::X);
        d.fov_degrees = 180.0;
        assert!(Camera::new(&d, 8, 8).is_err());
        let mut d = desc(0.0, FovAxis::X);
        d.to_world = Mat4::ZERO;
        assert!(Camera::new(&d, 8, 8).is_err());
    }
}
