//! A spot light: a point light restricted to a cone, with Mitsuba 3's linear falloff
//! (`src/emitters/spot.cpp`) or pbrt-v4's smoothstep (`SpotLight::I` in `lights.cpp`),
//! optionally projecting a texture.

use super::{LightBounds, LightSample, ShadowTarget};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::texture::{Texture, TextureContext};
use glam::{Mat3, Mat4};

/// How a spot's intensity falls from the full beam (angle `b` from the axis) to the cutoff
/// (angle `c`), where it reaches 0.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SpotFalloff {
    /// Mitsuba's `spot`: linear in the angle θ, `(c − θ) / (c − b)`.
    #[default]
    Linear,
    /// pbrt-v4's `spot`: the smoothstep `t²(3 − 2t)` of `t = (cos θ − cos c) / (cos b − cos c)`,
    /// in the cosine.
    SmoothStep,
}

/// Intensity `intensity` (W/sr) at the centre of a cone around the local +Z axis: full inside
/// `beam_width`, falling to 0 at `cutoff_angle` by the [`SpotFalloff`] curve, and 0 beyond
/// (Mitsuba and pbrt-v4 `spot`).
#[derive(Clone, Debug)]
pub struct SpotLight {
    position: Vec3,
    /// World directions to the light's local frame (inverse of `to_world`'s linear part).
    to_local: Mat3,
    intensity: Rgb,
    cutoff: f32,
    beam: f32,
    cos_cutoff: f32,
    cos_beam: f32,
    falloff: SpotFalloff,
    /// A texture multiplying the intensity, mapped onto the cone as Mitsuba maps it: the
    /// plane z = 1 of the local frame, with the cutoff's edge at uv 0 and 1 along both axes.
    texture: Option<Texture>,
}

impl SpotLight {
    /// A spot at `to_world`'s origin pointing along its +Z axis, with angles in radians. A
    /// `beam_width` larger than `cutoff_angle` acts as `cutoff_angle`, as it does in Mitsuba
    /// (a hard-edged cone; pbrt-v4's smoothstep with equal ends is a hard edge too). `None`
    /// when `to_world` is not invertible or the angles are not finite and positive.
    pub fn new(
        to_world: Mat4,
        intensity: Rgb,
        cutoff_angle: f32,
        beam_width: f32,
        falloff: SpotFalloff,
        texture: Option<Texture>,
    ) -> Option<SpotLight> {
        let linear = Mat3::from_mat4(to_world);
        let det = linear.determinant();
        if !(det.is_finite() && det != 0.0 && cutoff_angle > 0.0 && cutoff_angle.is_finite() && beam_width >= 0.0) {
            return None;
        }
        let beam = beam_width.min(cutoff_angle);
        Some(SpotLight {
            position: to_world.w_axis.truncate(),
            to_local: linear.inverse(),
            intensity,
            cutoff: cutoff_angle,
            beam,
            cos_cutoff: cutoff_angle.cos(),
            cos_beam: beam.cos(),
            falloff,
            texture,
        })
    }

    /// The projected texture's value toward local direction `d` (white without a texture):
    /// Mitsuba's uv = ½ + ½ (x, y) / (z · tan cutoff), from the unnormalised local direction.
    fn texture_at(&self, d: Vec3) -> Rgb {
        let Some(t) = &self.texture else { return Rgb::WHITE };
        let k = 0.5 / (d.z * self.cutoff.tan());
        t.eval(&TextureContext::at_uv(Vec2::new(0.5 + d.x * k, 0.5 + d.y * k)))
    }

    /// The falloff factor in [0, 1] for a local direction `d` (not necessarily unit):
    /// 1 within the beam, the [`SpotFalloff`] curve between, 0 from the cutoff on.
    fn falloff(&self, d: Vec3) -> f32 {
        let cos_theta = d.normalize_or_zero().z;
        if !(cos_theta > self.cos_cutoff) {
            0.0
        } else if cos_theta >= self.cos_beam {
            1.0
        } else {
            match self.falloff {
                SpotFalloff::Linear => {
                    ((self.cutoff - cos_theta.clamp(-1.0, 1.0).acos()) / (self.cutoff - self.beam)).clamp(0.0, 1.0)
                }
                SpotFalloff::SmoothStep => {
                    let t = ((cos_theta - self.cos_cutoff) / (self.cos_beam - self.cos_cutoff)).clamp(0.0, 1.0);
                    t * t * (3.0 - 2.0 * t)
                }
            }
        }
    }

    /// The only direction toward the light, with `I · falloff / r²` and pdf 1; `None` at the
    /// light itself and outside the cone.
    pub fn sample_li(&self, p: Vec3) -> Option<LightSample> {
        let d = self.position - p;
        let dist_sq = d.length_squared();
        if !(dist_sq > 0.0) {
            return None;
        }
        let wi = d / dist_sq.sqrt();
        let local = self.to_local * -wi;
        let falloff = self.falloff(local);
        if falloff <= 0.0 {
            return None;
        }
        Some(LightSample {
            radiance: self.intensity * self.texture_at(local) * (falloff / dist_sq),
            wi,
            pdf: 1.0,
            target: ShadowTarget::Point(self.position),
            delta: true,
        })
    }

    /// Bounds for [`super::LightBvh`]: a point emitting within the cutoff of its axis, or in
    /// every direction when its transform shears or scales unevenly (its beam in world space
    /// is then no circular cone). The cone is a milliradian wider than the cutoff, so that
    /// rounding never puts a lit point outside it.
    pub fn light_bounds(&self) -> LightBounds {
        let m = self.to_local;
        let (a, b, c) = (m.x_axis, m.y_axis, m.z_axis);
        let s = a.length_squared();
        let similar = [a.dot(b), b.dot(c), c.dot(a)].iter().all(|d| d.abs() <= 1e-5 * s)
            && [b.length_squared(), c.length_squared()].iter().all(|l| (l - s).abs() <= 1e-5 * s);
        match m.inverse().z_axis.try_normalize() {
            Some(axis) if similar => LightBounds::point(self.position, self.power(), axis, self.cutoff + 1e-3),
            _ => LightBounds::point(self.position, self.power(), Vec3::Z, std::f32::consts::PI),
        }
    }

    /// Emitted power `I · ∫ falloff dω`: for cutoff `c` and beam `b`, linear:
    /// `2π I [1 − (sin c − sin b) / (c − b)]` (the cone 2π(1 − cos b) plus the ramp:
    /// ∫_b^c (c − θ)/(c − b) sin θ dθ = cos b − (sin c − sin b)/(c − b)); smoothstep:
    /// `2π I [(1 − cos b) + (cos b − cos c)/2]` (the smoothstep's mean over its interval is ½,
    /// pbrt-v4's `SpotLight::Phi`); `2π I (1 − cos c)` for a hard edge. A projected texture
    /// contributes its mean over uv (the cone's share of the uv square is not weighed: this
    /// is a light-selection weight, not a measured quantity).
    pub fn power(&self) -> f32 {
        let (c, b) = (self.cutoff as f64, self.beam as f64);
        let solid = match self.falloff {
            _ if c - b <= 1e-4 => 1.0 - c.cos(),
            SpotFalloff::Linear => 1.0 - (c.sin() - b.sin()) / (c - b),
            SpotFalloff::SmoothStep => (1.0 - b.cos()) + 0.5 * (b.cos() - c.cos()),
        };
        let texture = self.texture.as_ref().map_or(1.0, |t| t.average().average());
        (std::f64::consts::TAU * solid) as f32 * self.intensity.average() * texture
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::TAU;

    fn spot() -> SpotLight {
        // At the origin, looking along +Z: cutoff 30°, beam 10°, as probed in Mitsuba.
        SpotLight::new(
            Mat4::IDENTITY,
            Rgb::new(1.0, 2.0, 3.0),
            30f32.to_radians(),
            10f32.to_radians(),
            SpotFalloff::Linear,
            None,
        )
        .unwrap()
    }

    /// Mitsuba 3.9.1 (scalar_rgb) at distance 2, angle θ off the axis: (1, 2, 3)/4 · falloff
    /// with falloff 1 up to 10°, 0.75 at 15°, 0.5 at 20°, 0.25 at 25°, 0.005 at 29.9°, 0 from
    /// 30° on.
    #[test]
    fn falloff_matches_mitsuba() {
        let s = spot();
        for (deg, f) in [
            (0.0f32, 1.0f32),
            (5.0, 1.0),
            (10.0, 1.0),
            (15.0, 0.75),
            (20.0, 0.5),
            (25.0, 0.25),
            (29.9, 0.005),
            (30.0, 0.0),
            (35.0, 0.0),
            (120.0, 0.0),
        ] {
            let a = deg.to_radians();
            let p = Vec3::new(2.0 * a.sin(), 0.0, 2.0 * a.cos());
            let got = s.sample_li(p).map_or(0.0, |ls| {
                assert!(ls.delta && ls.pdf == 1.0);
                assert!((ls.wi + p / 2.0).length() < 1e-6);
                ls.radiance.r
            });
            assert!((got - 0.25 * f).abs() < 2e-5, "{deg}°: {got} vs {}", 0.25 * f);
        }
    }

    /// to_world orients the cone (lookat from (0, 1, 0) toward +Y) and a scale in it changes
    /// nothing (Mitsuba normalises the local direction): (0, 3, 0) is on the axis at distance 2.
    #[test]
    fn oriented_and_scaled() {
        let look = crate::math::look_at(Vec3::Y, Vec3::new(0.0, 5.0, 0.0), Vec3::X).unwrap();
        let s = SpotLight::new(
            look * Mat4::from_scale(Vec3::splat(3.0)),
            Rgb::splat(1.0),
            0.3,
            0.2,
            SpotFalloff::Linear,
            None,
        )
        .unwrap();
        let ls = s.sample_li(Vec3::new(0.0, 3.0, 0.0)).unwrap();
        assert!((ls.radiance.g - 0.25).abs() < 1e-6 && (ls.wi + Vec3::Y).length() < 1e-6);
        assert!(s.sample_li(Vec3::new(0.0, -3.0, 0.0)).is_none());
        assert!(s.sample_li(Vec3::Y).is_none());
    }

    /// pbrt-v4's smoothstep in the cosine (coneangle 30°, conedeltaangle 20°: cutoff 30°,
    /// beam 10°): 1 inside the beam, 0 from the cutoff on, ½ where cos θ is halfway between
    /// cos 10° and cos 30°, and t²(3 − 2t) elsewhere, against values worked by hand.
    #[test]
    fn smoothstep_falloff_is_pbrts() {
        let (c, b) = (30f32.to_radians(), 10f32.to_radians());
        let s = SpotLight::new(Mat4::IDENTITY, Rgb::splat(4.0), c, b, SpotFalloff::SmoothStep, None).unwrap();
        let at = |cos: f32| s.falloff(Vec3::new((1.0 - cos * cos).sqrt(), 0.0, cos));
        assert_eq!(at(1.0), 1.0);
        assert_eq!(at(b.cos() + 1e-6), 1.0);
        assert_eq!(at(c.cos()), 0.0);
        assert!((at(0.5 * (b.cos() + c.cos())) - 0.5).abs() < 1e-4);
        // t = 0.25: 0.0625 · 2.5 = 0.15625.
        assert!((at(c.cos() + 0.25 * (b.cos() - c.cos())) - 0.15625).abs() < 1e-4);
        // Differs from Mitsuba's linear ramp at 20° (0.5 there).
        let twenty = at(20f32.to_radians().cos());
        assert!((twenty - 0.5).abs() > 0.01, "{twenty}");
        let ls = s.sample_li(Vec3::new(0.0, 0.0, 2.0)).unwrap();
        assert_eq!(ls.radiance, Rgb::splat(1.0), "I / r² on the axis");
    }

    /// The power formulas against a numerical integral of the falloff over the sphere, for
    /// both curves, and the hard-edged limit.
    #[test]
    fn power_is_integrated_intensity() {
        let (c, b) = (30f32.to_radians(), 10f32.to_radians());
        for falloff in [SpotFalloff::Linear, SpotFalloff::SmoothStep] {
            let s = SpotLight::new(Mat4::IDENTITY, Rgb::new(1.0, 2.0, 3.0), c, b, falloff, None).unwrap();
            let n = 200_000;
            let integral: f64 = (0..n)
                .map(|i| {
                    let z = -1.0 + 2.0 * (i as f64 + 0.5) / n as f64;
                    let d = Vec3::new((1.0 - z * z).sqrt() as f32, 0.0, z as f32);
                    s.falloff(d) as f64
                })
                .sum::<f64>()
                * 2.0
                / n as f64
                * std::f64::consts::TAU;
            let want = integral * 2.0; // RGB average of (1, 2, 3)
            assert!((s.power() as f64 - want).abs() < 1e-4 * want, "{falloff:?}: {} vs {want}", s.power());
        }
        let hard = SpotLight::new(Mat4::IDENTITY, Rgb::splat(1.0), 0.5, 0.7, SpotFalloff::Linear, None).unwrap();
        assert!((hard.power() - TAU * (1.0 - 0.5f32.cos())).abs() < 1e-5);
        assert!(SpotLight::new(Mat4::ZERO, Rgb::splat(1.0), 0.5, 0.3, SpotFalloff::Linear, None).is_none());
    }

    /// Mitsuba 3.9.1 (scalar_rgb) with a projected checkerboard (0.9 / 0.1, `to_uv` scaled
    /// by (4, 2), so that swapping or mirroring u and v changes the values), cutoff 30°, beam 10°, intensity (1, 2, 3), at distance 2 along the direction
    /// (tan a, tan b, 1): `sample_direction`'s weight, red channel (green and blue are twice
    /// and three times it).
    #[test]
    fn projected_texture_matches_mitsuba() {
        use crate::texture::{Checkerboard, UvTransform};
        let board = Checkerboard {
            color0: Texture::value(0.9),
            color1: Texture::value(0.1),
            to_uv: UvTransform::scale_offset(Vec2::new(4.0, 2.0), Vec2::ZERO),
        };
        let t = Texture::Checkerboard(std::sync::Arc::new(board));
        let s = SpotLight::new(
            Mat4::IDENTITY,
            Rgb::new(1.0, 2.0, 3.0),
            30f32.to_radians(),
            10f32.to_radians(),
            SpotFalloff::Linear,
            Some(t),
        )
        .unwrap();
        for (a, b, want) in [
            (0.0f32, 0.0f32, 0.225f32),
            (3.0, 1.0, 0.225),
            (-5.0, 2.0, 0.025),
            (8.0, -6.0, 0.025),
            (12.0, 4.0, 0.021_733_8),
            (4.0, 12.0, 0.195_604_5),
            (-15.0, -15.0, 0.011_558),
            (20.0, 0.0, 0.1125),
            (0.0, -25.0, 0.05625),
        ] {
            let p = Vec3::new(a.to_radians().tan(), b.to_radians().tan(), 1.0).normalize() * 2.0;
            let ls = s.sample_li(p).unwrap();
            assert!((ls.radiance.r - want).abs() < 2e-5 * want.max(1.0), "({a}°, {b}°): {} vs {want}", ls.radiance.r);
            assert!((ls.radiance.b - 3.0 * ls.radiance.r).abs() < 1e-5);
        }
    }
}
