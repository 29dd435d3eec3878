//! Mitsuba 3's `projector` (`src/emitters/projector.cpp`): a pinhole that projects an
//! irradiance image, the reciprocal of a perspective camera; and pbrt-v4's `projection`
//! light, whose image is the intensity itself.

use super::{LightSample, ShadowTarget};
use crate::math::{Vec2, Vec3};
use crate::texture::{Texture, TextureContext};
use glam::Mat4;
use std::f32::consts::PI;

/// What a projector's image holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProjectedImage {
    /// Mitsuba's: the irradiance (over π) that a plane at local z = 1 facing the light
    /// receives, so the intensity is π · scale · E / cos³θ.
    Irradiance,
    /// pbrt-v4's: the intensity, scale · image(uv), looked up without the cos³θ.
    Intensity,
}

/// A delta-position light at `to_world`'s origin looking along its local +Z. The image plane
/// lies at local z = 1, spanning x ∈ [−tan_x, tan_x] (image u from 1 to 0: local +X is the
/// image's left, as for Mitsuba's cameras) and y ∈ [−tan_y, tan_y] (v from 1 to 0). For an
/// irradiance image its radiance is scaled so that a plane at z = 1 facing the light receives
/// irradiance `π · scale · irradiance(uv)`, a constant for a constant image, whatever the
/// angle.
#[derive(Clone, Debug)]
pub struct ProjectorLight {
    position: Vec3,
    to_local: Mat4,
    /// `to_world` applied to the local +Z (not normalised, as in Mitsuba).
    axis: Vec3,
    image: Texture,
    holds: ProjectedImage,
    scale: f32,
    /// tan of the half field of view along x and y.
    tan_half: Vec2,
}

impl ProjectorLight {
    /// A projector; `None` when `to_world` is not invertible or a field of view is not in
    /// (0°, 180°).
    pub fn new(
        to_world: Mat4,
        image: Texture,
        holds: ProjectedImage,
        scale: f32,
        tan_half: Vec2,
    ) -> Option<ProjectorLight> {
        let det = to_world.determinant();
        let fov_ok = tan_half.x > 0.0 && tan_half.y > 0.0 && tan_half.is_finite();
        if !(det.is_finite() && det != 0.0 && fov_ok) {
            return None;
        }
        Some(ProjectorLight {
            position: to_world.w_axis.truncate(),
            to_local: to_world.inverse(),
            axis: to_world.transform_vector3(Vec3::Z),
            image,
            holds,
            scale,
            tan_half,
        })
    }

    /// The only direction toward the light from `p`, with pdf 1; `None` behind the light and
    /// outside its image.
    pub fn sample_li(&self, p: Vec3) -> Option<LightSample> {
        let local = self.to_local.transform_point3(p);
        if local.z <= 0.0 {
            return None;
        }
        let uv = Vec2::splat(0.5) - 0.5 * local.truncate() / (local.z * self.tan_half);
        if !(uv.cmpge(Vec2::ZERO).all() && uv.cmple(Vec2::ONE).all()) {
            return None;
        }
        let d = self.position - p;
        let dist = d.length();
        let wi = d / dist;
        // dist² cos³θ = z² cos θ: the inverse of a perspective camera's importance.
        let cos = -self.axis.dot(wi);
        if cos <= 0.0 {
            return None;
        }
        let e = self.image.eval(&TextureContext::at_uv(uv));
        let radiance = match self.holds {
            ProjectedImage::Irradiance => e * (PI * self.scale / (local.z * local.z * cos)),
            ProjectedImage::Intensity => e * (self.scale / (dist * dist)),
        };
        if radiance.is_black() {
            return None;
        }
        Some(LightSample { radiance, wi, pdf: 1.0, target: ShadowTarget::Point(self.position), delta: true })
    }

    /// Where the pinhole is.
    pub fn position(&self) -> Vec3 {
        self.position
    }

    /// Emitted power: the intensity integrated over the image's solid angle, dω = cos³θ dA on
    /// the plane z = 1 of area 4 tan_x tan_y. For an irradiance image, `π · scale · mean(E) ·
    /// area`; for an intensity image, `scale · mean(I cos³θ) · area`, the mean taken over a
    /// 64 × 64 grid of the plane.
    pub fn power(&self) -> f32 {
        let area = 4.0 * self.tan_half.x * self.tan_half.y;
        match self.holds {
            ProjectedImage::Irradiance => PI * self.scale * self.image.average().average() * area,
            ProjectedImage::Intensity => {
                const N: usize = 64;
                let mut sum = 0.0;
                for j in 0..N {
                    for i in 0..N {
                        let uv = Vec2::new((i as f32 + 0.5) / N as f32, (j as f32 + 0.5) / N as f32);
                        let xy = (Vec2::ONE - 2.0 * uv) * self.tan_half;
                        let cos3 = (1.0 + xy.length_squared()).powf(-1.5);
                        sum += self.image.eval(&TextureContext::at_uv(uv)).average() * cos3;
                    }
                }
                self.scale * sum / (N * N) as f32 * area
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::Rgb;
    use crate::texture::{BitmapTexture, FilterType, UvTransform, WrapMode};
    use std::sync::Arc;

    /// Mitsuba 3.9.1 (scalar_rgb): a projector at (1, 2, 3) looking toward −z (`look_at`
    /// target (1, 2, −1), up +y), fov 40° along x, scale 2, projecting a 4×2 EXR with
    /// nearest filtering whose texel (x, y) is (0.1 + 0.2x, 0.3 + 0.5y, 1); the weights of
    /// `sample_direction` at these points (zero outside the image and behind the light).
    #[test]
    fn sample_li_matches_mitsuba() {
        let texels: Vec<f32> =
            (0..2).flat_map(|y| (0..4).flat_map(move |x| [0.1 + 0.2 * x as f32, 0.3 + 0.5 * y as f32, 1.0])).collect();
        let image = BitmapTexture::new(4, 2, 3, texels, FilterType::Nearest, WrapMode::Repeat, UvTransform::IDENTITY);
        let to_world = crate::math::look_at(Vec3::new(1.0, 2.0, 3.0), Vec3::new(1.0, 2.0, -1.0), Vec3::Y).unwrap();
        let tan_x = 20f32.to_radians().tan();
        let tan_half = Vec2::new(tan_x, tan_x / 2.0);
        let light = ProjectorLight::new(
            to_world,
            Texture::Bitmap(Arc::new(image.unwrap())),
            ProjectedImage::Irradiance,
            2.0,
            tan_half,
        )
        .unwrap();
        for (p, want) in [
            // On the axis: π · 2 · (0.5, 0.8, 1) / 2².
            ([1.0, 2.0, 1.0], Some([0.25 * PI, 0.4 * PI, 0.5 * PI])),
            ([1.3, 2.0, 1.0], Some([0.794185, 1.270696, 1.588369])),
            ([0.7, 2.1, 1.0], Some([0.477093, 0.477093, 1.59031])),
            ([1.5, 1.85, 0.0], Some([0.354311, 0.566898, 0.708622])),
            ([0.2, 2.3, -2.0], Some([0.076491, 0.076491, 0.25497])),
            ([5.0, 2.0, 1.0], None),
            ([1.0, 2.0, 4.0], None),
        ] {
            let p = Vec3::from(p);
            let got = light.sample_li(p);
            match (got, want) {
                (None, None) => {}
                (Some(ls), Some(w)) => {
                    let w = Rgb::new(w[0], w[1], w[2]);
                    assert!(
                        (ls.radiance - w).max_component().abs().max((w - ls.radiance).max_component()) < 1e-5,
                        "{p}: {:?} vs {w:?}",
                        ls.radiance
                    );
                    assert!(
                        ls.delta
                            && ls.pdf == 1.0
                            && (ls.wi - (Vec3::new(1.0, 2.0, 3.0) - p).normalize()).length() < 1e-6
                    );
                }
                (got, want) => panic!("{p}: {got:?} vs {want:?}"),
            }
        }
    }

    /// A plane at local z = 1 receives irradiance π · scale · E everywhere in the image (the
    /// point of the cos³ factor), and the power formula is that irradiance over the image.
    #[test]
    fn constant_image_gives_constant_irradiance_on_the_image_plane() {
        let tan_half = Vec2::new(0.7, 0.4);
        let light = ProjectorLight::new(Mat4::IDENTITY, Texture::value(0.5), ProjectedImage::Irradiance, 3.0, tan_half)
            .unwrap();
        for (x, y) in [(0.0f32, 0.0f32), (0.6, 0.3), (-0.69, 0.39), (0.2, -0.35)] {
            let p = Vec3::new(x, y, 1.0);
            let ls = light.sample_li(p).unwrap();
            let irradiance = ls.radiance.r * -ls.wi.z; // cos at the plane, whose normal −z faces the light
            assert!((irradiance - PI * 1.5).abs() < 1e-5 * PI * 1.5, "({x}, {y}): {irradiance}");
        }
        assert!(light.sample_li(Vec3::new(0.71, 0.0, 1.0)).is_none());
        let area = 4.0 * 0.7 * 0.4;
        assert!((light.power() - PI * 1.5 * area).abs() < 1e-5);
    }

    /// An intensity image: the radiance at distance d is scale · I(uv) / d² whatever the
    /// angle, and the power is that intensity over the image's solid angle (here checked
    /// against the closed form for a constant image: 4·atan(tx·ty / √(1 + tx² + ty²)) sr).
    #[test]
    fn intensity_image_falls_off_with_distance_only() {
        let tan_half = Vec2::new(0.7, 0.4);
        let light =
            ProjectorLight::new(Mat4::IDENTITY, Texture::value(0.5), ProjectedImage::Intensity, 3.0, tan_half).unwrap();
        for p in [Vec3::new(0.0, 0.0, 2.0), Vec3::new(0.6, 0.3, 1.0), Vec3::new(-1.2, 0.7, 2.0)] {
            let ls = light.sample_li(p).unwrap();
            let want = 1.5 / p.length_squared();
            assert!((ls.radiance.g - want).abs() < 1e-6 * want, "{p}: {:?}", ls.radiance);
        }
        let solid_angle = 4.0 * (0.7f32 * 0.4 / (1.0f32 + 0.49 + 0.16).sqrt()).atan();
        assert!((light.power() - 1.5 * solid_angle).abs() < 1e-3 * 1.5 * solid_angle, "{}", light.power());
    }
}
