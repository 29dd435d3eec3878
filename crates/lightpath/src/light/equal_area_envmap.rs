//! An environment map in pbrt-v4's equal-area octahedral parameterisation (its
//! `ImageInfiniteLight`, `lights.h`/`lights.cpp`): radiance at infinity from a square image
//! whose pixels all cover the same solid angle.
//!
//! # Mapping
//!
//! A local direction `d` (the light's frame, `to_world` maps it to the world) has image
//! coordinates `uv = equal_area_sphere_to_square(d)` ([`crate::sampling::equal_area`]): the
//! image centre looks along +z, its corners along −z, the midpoints of its right, top, left
//! and bottom sides (uv (1, ½), (½, 1), …) along +x, +y, −x, −y. `v` runs down the image: row
//! `y` covers `v ∈ [y/N, (y + 1)/N)` from the top. The radiance is the nearest pixel's value
//! (pbrt's `LookupNearest`), with pbrt's octahedral-sphere wrap for the upper edges, where
//! `u = 1` or `v = 1` index one past the last pixel: the coordinate is mirrored back into the
//! image and the other one about its middle (an edge folds onto itself, see the mapping).
//!
//! # Sampling
//!
//! A pixel is chosen by a [`Distribution2D`](crate::sampling::Distribution2D) over the pixels
//! with weight the mean of its three channels (pbrt's `Image::GetSamplingDistribution`), and a
//! point uniformly inside it. Since
//! the mapping preserves area up to the factor 4π, the solid-angle pdf is the square's density
//! over 4π: constant per pixel, and positive exactly where the radiance is. For light samples
//! paired with BSDF samples by MIS ([`Coverage::MisCompensated`]) the weights are the pixel
//! means less their mean, clamped at 0, as in pbrt.
//!
//! Behind a [`Portal`] the map is sampled instead over the portal's rectified directions
//! within the window the shading point sees (pbrt's `PortalImageInfiniteLight`), for both
//! coverages: see [`EqualAreaEnvmapLight::with_portal`].

use super::env_distribution::EnvDistribution;
use super::envmap::{check_scale_and_pixels, rotation_part};
use super::{Coverage, EnvImage, LightSample, ShadowTarget};
use crate::color::Rgb;
use crate::math::{Frame, Vec2, Vec3};
use crate::sampling::{equal_area_sphere_to_square, equal_area_square_to_sphere, WindowedDistribution2D};
use glam::{Mat3, Mat4};
use std::f32::consts::PI;

/// Radiance at infinity from an equal-area octahedral image (pbrt-v4 `infinite` with a
/// `filename`).
#[derive(Clone, Debug)]
pub struct EqualAreaEnvmapLight {
    /// Pixels per side.
    size: usize,
    /// Scaled radiance, row-major from the top.
    data: Vec<Rgb>,
    /// Over the pixels, complete and compensated.
    distribution: EnvDistribution,
    /// Local (light) frame to world, for directions; and its inverse.
    to_world: Mat3,
    to_local: Mat3,
    /// Mean radiance over the sphere of directions (RGB average): the pixel mean, since every
    /// pixel covers the same solid angle.
    mean_radiance: f32,
    scene_radius: f32,
    /// pbrt's portal, if any: the map is seen only through it, and sampled over the part of
    /// it a shading point sees.
    portal: Option<(Portal, WindowedDistribution2D)>,
}

/// pbrt-v4's light portal (its `PortalImageInfiniteLight`): a rectangle, given by four
/// world-space corners, through which alone the environment is seen. Its frame is pbrt's,
/// `x = p3 − p0`, `y = p1 − p0`, `z = x × y` (normalised): light arrives only along rays that
/// travel toward +z and cross the rectangle, from origins on its −z side.
#[derive(Clone, Copy, Debug)]
pub struct Portal {
    corners: [Vec3; 4],
    frame: Frame,
}

impl Portal {
    /// The portal of `corners`, in pbrt's order around the rectangle. Fails, as pbrt does
    /// (to 10⁻³ in the cosines), unless opposite edges are parallel and adjacent ones
    /// perpendicular.
    pub fn new(corners: [Vec3; 4]) -> Result<Portal, String> {
        let [p0, p1, p2, p3] = corners;
        let edge = |a: Vec3, b: Vec3| (b - a).normalize_or_zero();
        let (p01, p12, p32, p03) = (edge(p0, p1), edge(p1, p2), edge(p3, p2), edge(p0, p3));
        let parallel = (p01.dot(p32) - 1.0).abs() <= 1e-3 && (p12.dot(p03) - 1.0).abs() <= 1e-3;
        let square = [p01.dot(p12), p12.dot(p32), p32.dot(p03), p03.dot(p01)].iter().all(|c| c.abs() <= 1e-3);
        if !(parallel && square) || corners.iter().any(|c| !c.is_finite()) {
            return Err(
                "the four corners are not a rectangle (opposite edges parallel, adjacent ones perpendicular)".into()
            );
        }
        Ok(Portal { corners, frame: Frame { s: p03, t: p01, n: p03.cross(p01) } })
    }

    /// True when the ray from `o` along `dir` crosses the portal toward its +z side: pbrt's
    /// test that the direction's (α, β) = (atan(x/z), atan(y/z)) in the portal's frame lies
    /// in the box that corners 0 and 2 span as seen from `o`.
    pub fn passes(&self, o: Vec3, dir: Vec3) -> bool {
        let f = &self.frame;
        let (d, a, b) = (f.to_local(dir), f.to_local(self.corners[0] - o), f.to_local(self.corners[2] - o));
        if !(d.z > 0.0 && a.z > 0.0 && b.z > 0.0) {
            return false;
        }
        let within = |v: f32, e0: f32, e1: f32| e0.min(e1) <= v && v <= e0.max(e1);
        within(d.x / d.z, a.x / a.z, b.x / b.z) && within(d.y / d.z, a.y / a.z, b.y / b.z)
    }

    /// dω/duv at the unit direction `w` of the portal's frame: π²(1 − x²)(1 − y²)/z.
    fn jacobian(w: Vec3) -> f32 {
        PI * PI * (1.0 - w.x * w.x) * (1.0 - w.y * w.y) / w.z
    }

    /// The world direction at rectified coordinates `uv` (pbrt's `ImageToRender`: angles
    /// α, β = (uv − ½)·π about the portal's y and x axes, the direction ∝ (tan α, tan β, 1) in
    /// its frame), and dω/duv there.
    fn direction(&self, uv: Vec2) -> (Vec3, f32) {
        let w = Vec3::new(((uv.x - 0.5) * PI).tan(), ((uv.y - 0.5) * PI).tan(), 1.0).normalize();
        (self.frame.to_world(w), Portal::jacobian(w))
    }

    /// The inverse of [`direction`](Self::direction): the rectified coordinates of a world
    /// direction and dω/duv, for a direction toward the portal's +z side.
    fn rectified(&self, dir: Vec3) -> Option<(Vec2, f32)> {
        let w = self.frame.to_local(dir).normalize_or_zero();
        if !(w.z > 0.0) {
            return None;
        }
        let uv = Vec2::new(w.x.atan2(w.z) / PI + 0.5, w.y.atan2(w.z) / PI + 0.5).clamp(Vec2::ZERO, Vec2::ONE);
        Some((uv, Portal::jacobian(w)))
    }

    /// The box of rectified coordinates through which `p` sees the portal (the directions to
    /// corners 0 and 2 span it, the parameterization being separable in x/z and y/z); `None`
    /// from the portal's +z side or its plane.
    fn window(&self, p: Vec3) -> Option<(Vec2, Vec2)> {
        let corner = |i: usize| self.rectified((self.corners[i] - p).normalize_or_zero()).map(|r| r.0);
        Some((corner(0)?, corner(2)?))
    }
}

impl EqualAreaEnvmapLight {
    /// The environment of `image` times `scale`, oriented by `to_world` (a rotation, whose
    /// translation is ignored), around a scene of bounding radius `scene_radius`. Fails, as
    /// pbrt does, for an image that is not square, and for negative or non-finite pixels or
    /// scale, a `to_world` that is not a rotation, or a black map.
    pub fn new(
        image: &EnvImage,
        scale: f32,
        to_world: Mat4,
        scene_radius: f32,
    ) -> Result<EqualAreaEnvmapLight, String> {
        let size = image.width();
        if image.height() != size {
            return Err(format!(
                "an equal-area environment map must be square, found {}×{} (an equirectangular map must be \
                 converted first, e.g. with pbrt-v4's `imgtool makeequiarea`)",
                image.width(),
                image.height()
            ));
        }
        check_scale_and_pixels(image, scale)?;
        let linear = rotation_part(to_world)?;
        let data: Vec<Rgb> = image.pixels().iter().map(|&[r, g, b]| Rgb::new(r, g, b) * scale).collect();
        let weights: Vec<f32> = data.iter().map(|c| c.average()).collect();
        // Every pixel covers the same solid angle: a measure of 1 per pixel.
        let distribution = EnvDistribution::new(&weights, size, size, |_| 1.0).ok_or("the environment map is black")?;
        let mean_radiance = (weights.iter().map(|&w| w as f64).sum::<f64>() / weights.len() as f64) as f32;
        Ok(EqualAreaEnvmapLight {
            size,
            data,
            distribution,
            to_world: linear,
            to_local: linear.inverse(),
            mean_radiance,
            scene_radius: scene_radius.max(1e-3),
            portal: None,
        })
    }

    /// The map seen only through `portal` (pbrt-v4's portal light), sampled as pbrt samples
    /// it: over the portal's rectified directions, in proportion to radiance × dω/duv, within
    /// the window a shading point sees. The distribution has the map's resolution (at least
    /// 64², at most 1024²); a cell's weight is the mean of 3×3 lookups, plus 1% of the mean
    /// weight so that no direction the map lights has density 0 (a small bright pixel
    /// between the lookups would otherwise go unsampled).
    pub fn with_portal(self, portal: Portal) -> EqualAreaEnvmapLight {
        let n = self.size.clamp(64, 1024);
        let mut weights: Vec<f32> = (0..n * n)
            .map(|i| {
                let (x, y) = (i % n, i / n);
                let mut sum = 0.0;
                for k in 0..9 {
                    let uv = Vec2::new(
                        (x as f32 + (k % 3) as f32 / 3.0 + 1.0 / 6.0) / n as f32,
                        (y as f32 + (k / 3) as f32 / 3.0 + 1.0 / 6.0) / n as f32,
                    );
                    let (dir, jac) = portal.direction(uv);
                    sum += self.pixel(self.uv(dir)).average() * jac;
                }
                sum / 9.0
            })
            .collect();
        let floor = 0.01 * weights.iter().map(|&w| w as f64).sum::<f64>() as f32 / (n * n) as f32;
        weights.iter_mut().for_each(|w| *w += floor);
        let sampling = WindowedDistribution2D::new(weights, n, n);
        EqualAreaEnvmapLight { portal: Some((portal, sampling)), ..self }
    }

    /// With a portal: the density with which a light sample from `o` has direction `dir`
    /// (0 for one the portal hides from `o`, which lies outside the window).
    fn portal_pdf(&self, o: Vec3, dir: Vec3) -> Option<f32> {
        let (portal, sampling) = self.portal.as_ref()?;
        if !portal.passes(o, dir) {
            return Some(0.0);
        }
        let pdf = match (portal.window(o), portal.rectified(dir)) {
            (Some((a, b)), Some((uv, jac))) => sampling.pdf(uv, a, b) / jac,
            _ => 0.0,
        };
        Some(if pdf.is_finite() { pdf } else { 0.0 })
    }

    /// False when a portal hides the map along the ray from `o` in direction `dir`.
    fn seen(&self, o: Vec3, dir: Vec3) -> bool {
        self.portal.as_ref().is_none_or(|(p, _)| p.passes(o, dir))
    }

    /// The pixel holding `uv`: pbrt's nearest lookup, `(⌊u N⌋, ⌊v N⌋)`, with its
    /// octahedral-sphere wrap for indices past an edge.
    fn pixel(&self, uv: Vec2) -> Rgb {
        let n = self.size as i64;
        let (mut x, mut y) = ((uv.x * n as f32) as i64, (uv.y * n as f32) as i64);
        if x < 0 {
            (x, y) = (-x, n - 1 - y);
        } else if x >= n {
            (x, y) = (2 * n - 1 - x, n - 1 - y);
        }
        if y < 0 {
            (x, y) = (n - 1 - x, -y);
        } else if y >= n {
            (x, y) = (n - 1 - x, 2 * n - 1 - y);
        }
        let (x, y) = (x.clamp(0, n - 1) as usize, y.clamp(0, n - 1) as usize);
        self.data[y * self.size + x]
    }

    /// The image coordinates of a world direction.
    fn uv(&self, dir: Vec3) -> Vec2 {
        equal_area_sphere_to_square((self.to_local * dir).normalize_or_zero())
    }

    /// Radiance arriving along an escaping ray from `o` in direction `dir`.
    pub fn le(&self, o: Vec3, dir: Vec3) -> Rgb {
        if !self.seen(o, dir) {
            return Rgb::BLACK;
        }
        self.pixel(self.uv(dir))
    }

    /// Solid-angle pdf of `sample_li` from `o` with `coverage` returning direction `dir`: the
    /// square's density / 4π, or through a portal the window's density / (dω/duv).
    pub fn pdf_le(&self, o: Vec3, dir: Vec3, coverage: Coverage) -> f32 {
        self.portal_pdf(o, dir).unwrap_or_else(|| self.pdf_uv(self.uv(dir), coverage))
    }

    /// [`pdf_le`](Self::pdf_le) of the direction at `uv` on the square.
    fn pdf_uv(&self, uv: Vec2, coverage: Coverage) -> f32 {
        self.distribution.get(coverage).pdf(uv) / (4.0 * PI)
    }

    /// [`le`](Self::le) and [`pdf_le`](Self::pdf_le) of one direction, mapped to the square
    /// once.
    pub fn le_and_pdf(&self, o: Vec3, dir: Vec3, coverage: Coverage) -> (Rgb, f32) {
        // A direction the portal hides has neither light nor light-sample density.
        if !self.seen(o, dir) {
            return (Rgb::BLACK, 0.0);
        }
        let uv = self.uv(dir);
        (self.pixel(uv), self.portal_pdf(o, dir).unwrap_or_else(|| self.pdf_uv(uv, coverage)))
    }

    /// A direction chosen in proportion to the pixels' mean value, or to its excess over the
    /// mean for [`Coverage::MisCompensated`]; `None` for one that a portal hides from `p`.
    pub fn sample_li(&self, p: Vec3, u: Vec2, coverage: Coverage) -> Option<LightSample> {
        if let Some((portal, sampling)) = &self.portal {
            // Through a portal: a direction of the window `p` sees, with the density `pdf_le`
            // gives it (but for one on a cell's edge, which either cell may claim); one on the
            // window's edge that rounds outside the portal has no light.
            let (a, b) = portal.window(p)?;
            let (uv, pdf_uv) = sampling.sample(u, a, b)?;
            let (wi, jac) = portal.direction(uv);
            let (radiance, pdf) = (self.le(p, wi), pdf_uv / jac);
            return (pdf > 0.0 && pdf.is_finite() && radiance != Rgb::BLACK).then_some(LightSample {
                radiance,
                wi,
                pdf,
                target: ShadowTarget::Infinity,
                delta: false,
            });
        }
        let (uv, _) = self.distribution.get(coverage).sample_continuous(u);
        let wi = (self.to_world * equal_area_square_to_sphere(uv)).normalize_or_zero();
        if wi == Vec3::ZERO || !self.seen(p, wi) {
            return None;
        }
        // Radiance and pdf from the direction itself, as `le` and `pdf_le` see it, so the
        // light sample and a BSDF sample of the same direction agree (a sample on a pixel
        // boundary may round into the neighbour); the portal was asked above.
        let uv = self.uv(wi);
        let (radiance, pdf) = (self.pixel(uv), self.pdf_uv(uv, coverage));
        if pdf <= 0.0 {
            return None;
        }
        Some(LightSample { radiance, wi, pdf, target: ShadowTarget::Infinity, delta: false })
    }

    /// Power through the scene's bounding disk, π · (π r²) · mean radiance, as for the other
    /// environments.
    pub fn power(&self) -> f32 {
        PI * PI * self.scene_radius * self.scene_radius * self.mean_radiance
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;
    use crate::testing::Chi2Test;

    /// χ² tests in this module (Šidák family size).
    const FAMILY: usize = 6; // three maps, each with both coverages

    fn image(n: usize, f: impl Fn(usize, usize) -> [f32; 3]) -> EnvImage {
        EnvImage::new(n, n, (0..n * n).map(|i| f(i % n, i / n)).collect()).unwrap()
    }

    /// χ² of the sampled directions against the pdf, for complete and compensated sampling.
    fn check(name: &str, light: &EqualAreaEnvmapLight) {
        for (coverage, suffix) in [(Coverage::Complete, ""), (Coverage::MisCompensated, "_compensated")] {
            Chi2Test::spherical(format!("{name}{suffix}"))
                .test_count(FAMILY)
                .run(
                    |u| light.sample_li(Vec3::ZERO, u, coverage).map(|s| s.wi),
                    |w: Vec3| light.pdf_le(Vec3::ZERO, w, coverage),
                )
                .assert_passed();
        }
    }

    /// Behind a portal the samples follow `pdf_le` from the shading point, for one that faces
    /// the portal and one that sees it obliquely, over a map with a hot pixel and a gradient
    /// (Šidák family of two); every sample crosses the portal, and from the far side there is
    /// none.
    #[test]
    fn chi2_through_a_portal() {
        let img =
            image(
                32,
                |x, y| if (x, y) == (17, 12) { [40.0; 3] } else { [0.2 + x as f32 * 0.05, 0.3, 0.1 + y as f32 * 0.02] },
            );
        let portal = Portal::new([
            Vec3::new(-1.0, 0.5, 3.0),
            Vec3::new(-1.0, 1.5, 3.0),
            Vec3::new(1.0, 1.5, 3.0),
            Vec3::new(1.0, 0.5, 3.0),
        ])
        .unwrap();
        let light = EqualAreaEnvmapLight::new(&img, 1.0, Mat4::from_rotation_x(0.4), 1.0).unwrap().with_portal(portal);
        for (k, p) in [Vec3::new(0.0, 1.0, 2.0), Vec3::new(2.5, -1.0, 0.5)].into_iter().enumerate() {
            // The pdf steps at the window's edges: integrate the expected counts finely. Four
            // million samples: at one million the name's seed gave p = 0.0045 on the first
            // point (six other seeds: p = 0.06 to 0.95, no cell pattern), so the test draws
            // more samples for more power rather than picking a seed that passes.
            Chi2Test::spherical(format!("equal_area_envmap_portal_{k}"))
                .test_count(2)
                .samples(4_000_000)
                .integration_resolution(32)
                .run(
                    |u| {
                        let s = light.sample_li(p, u, Coverage::Complete)?;
                        assert!(portal.passes(p, s.wi), "{} misses the portal", s.wi);
                        Some(s.wi)
                    },
                    |w: Vec3| light.pdf_le(p, w, Coverage::Complete),
                )
                .assert_passed();
        }
        assert!(light.sample_li(Vec3::new(0.0, 1.0, 4.0), Vec2::splat(0.5), Coverage::Complete).is_none());
    }

    /// One lit pixel of a 16² black map (≈ 0.05 sr), rotated off the grid's poles.
    #[test]
    fn chi2_hot_pixel() {
        let img = image(16, |x, y| if (x, y) == (5, 9) { [1.0; 3] } else { [0.0; 3] });
        let m = Mat4::from_translation(Vec3::ONE) * Mat4::from_rotation_x(1.1) * Mat4::from_rotation_z(0.3);
        check("equal_area_envmap_hot_pixel", &EqualAreaEnvmapLight::new(&img, 1.0, m, 1.0).unwrap());
    }

    /// A constant map: the uniform density 1/4π everywhere.
    #[test]
    fn chi2_constant() {
        let light = EqualAreaEnvmapLight::new(&image(8, |_, _| [2.0; 3]), 1.0, Mat4::IDENTITY, 1.0).unwrap();
        for d in [Vec3::Z, -Vec3::Z, Vec3::X, Vec3::new(0.3, -0.5, 0.2).normalize()] {
            assert!((light.pdf_le(Vec3::ZERO, d, Coverage::Complete) - 1.0 / (4.0 * PI)).abs() < 1e-6);
        }
        check("equal_area_envmap_constant", &light);
    }

    /// A coloured gradient with a black band, a bright corner pixel (−z) and a bright edge
    /// pixel (an edge folds onto itself), under a tilted rotation.
    #[test]
    fn chi2_gradient() {
        let img = image(24, |x, y| {
            let base = if y == 11 { 0.0 } else { 0.05 + (x as f32 * 0.4 + y as f32 * 0.2).sin().abs() };
            let hot = if (x, y) == (0, 0) || (x, y) == (23, 7) { 8.0 } else { 0.0 };
            [base + hot, 0.3 * base, base * y as f32 / 23.0]
        });
        let m = Mat4::from_axis_angle(Vec3::new(1.0, 2.0, 0.5).normalize(), 0.7);
        check("equal_area_envmap_gradient", &EqualAreaEnvmapLight::new(&img, 0.5, m, 1.0).unwrap());
    }

    /// Each pixel's value is the radiance toward the direction of its centre, on a synthetic
    /// image whose pixels encode their own indices; the landmarks of the octahedral layout
    /// (centre +z, corners −z, side midpoints ±x, ±y) read the expected pixels; `to_world`
    /// rotates the map; the upper edges wrap onto the image.
    #[test]
    fn lookups_follow_the_octahedral_layout() {
        let n = 8;
        let img = image(n, |x, y| [x as f32, y as f32, 1.0]);
        let light = EqualAreaEnvmapLight::new(&img, 1.0, Mat4::IDENTITY, 1.0).unwrap();
        for y in 0..n {
            for x in 0..n {
                let uv = Vec2::new((x as f32 + 0.5) / n as f32, (y as f32 + 0.5) / n as f32);
                let l = light.le(Vec3::ZERO, equal_area_square_to_sphere(uv));
                assert_eq!((l.r, l.g), (x as f32, y as f32), "pixel ({x}, {y})");
            }
        }
        let at = |d: Vec3| {
            let l = light.le(Vec3::ZERO, d.normalize());
            (l.r as usize, l.g as usize)
        };
        // +z: the centre (pixels 3–4); nudged toward +x and +y it is pixel (4, 4).
        assert_eq!(at(Vec3::new(1e-3, 1e-3, 1.0)), (4, 4));
        assert_eq!(at(Vec3::new(-1e-3, -1e-3, 1.0)), (3, 3));
        // Just below the +x midpoint of the right side: the last column, rows 3 and 4.
        assert_eq!(at(Vec3::new(1.0, -1e-3, 1e-3)), (7, 3));
        assert_eq!(at(Vec3::new(1.0, 1e-3, 1e-3)), (7, 4));
        // +y is the top side's midpoint: the last row (v = 1 is the image bottom, row 7).
        assert_eq!(at(Vec3::new(1e-3, 1.0, 1e-3)), (4, 7));
        assert_eq!(at(Vec3::new(1e-3, -1.0, 1e-3)), (4, 0));
        // −z: a corner.
        assert_eq!(at(Vec3::new(1e-3, 1e-3, -1.0)), (7, 7));
        assert_eq!(at(Vec3::new(-1e-3, -1e-3, -1.0)), (0, 0));
        // uv exactly on the upper edges wraps: (1, v) is pixel (N − 1, N − 1 − ⌊vN⌋), the
        // mirrored row, which is the same direction as (1, 1 − v) read without wrapping.
        assert_eq!(light.pixel(Vec2::new(1.0, 0.2)), light.pixel(Vec2::new(0.999, 0.8)));
        assert_eq!(light.pixel(Vec2::new(0.3, 1.0)), light.pixel(Vec2::new(0.7, 0.999)));
        // A rotation of 90° about z turns world +y into the map's +x.
        let rot = EqualAreaEnvmapLight::new(&img, 3.0, Mat4::from_rotation_z(PI / 2.0), 1.0).unwrap();
        let l = rot.le(Vec3::ZERO, Vec3::new(1e-3, 1.0, -1e-3).normalize());
        assert_eq!((l.r, l.g, l.b), (21.0, 9.0, 3.0), "pixel (7, 3) scaled by 3");
    }

    /// Samples' radiance and pdf are `le` and `pdf_le` of their directions, the pdf is the
    /// pixel weight over the mean weight over 4π, and the estimate of ∫L dω from samples
    /// matches the pixel sum · 4π/N² within 4σ of its standard error.
    #[test]
    fn samples_match_le_and_pdf() {
        let img = image(12, |x, y| [(x * y) as f32 * 0.1, 1.0 + x as f32, if y < 6 { 0.0 } else { 2.0 }]);
        let light = EqualAreaEnvmapLight::new(&img, 1.0, Mat4::from_rotation_y(0.4), 1.0).unwrap();
        let mean_weight = img.pixels().iter().map(|p| (p[0] + p[1] + p[2]) / 3.0).sum::<f32>() / 144.0;
        let exact: f64 = img.pixels().iter().map(|p| p[1] as f64).sum::<f64>() * 4.0 * std::f64::consts::PI / 144.0;
        let mut rng = Pcg32::new(5, 2);
        let n = 200_000;
        let (mut sum, mut sum_sq) = (0.0f64, 0.0f64);
        for _ in 0..n {
            let s = light.sample_li(Vec3::ZERO, Vec2::new(rng.next_f32(), rng.next_f32()), Coverage::Complete).unwrap();
            assert_eq!(s.pdf, light.pdf_le(Vec3::ZERO, s.wi, Coverage::Complete));
            assert_eq!(s.radiance, light.le(Vec3::ZERO, s.wi));
            let weight = s.radiance.average() / mean_weight;
            assert!((s.pdf * 4.0 * PI - weight).abs() < 1e-4 * weight, "{} vs {weight}", s.pdf * 4.0 * PI);
            let g = (s.radiance.g / s.pdf) as f64;
            sum += g;
            sum_sq += g * g;
        }
        let mean = sum / n as f64;
        let std_err = ((sum_sq / n as f64 - mean * mean) / n as f64).sqrt();
        assert!((mean - exact).abs() < 4.0 * std_err, "{mean} vs {exact} (σ {std_err})");
    }

    #[test]
    fn rejects_bad_input_and_computes_power() {
        let bad = EnvImage::new(8, 4, vec![[1.0; 3]; 32]).unwrap();
        let e = EqualAreaEnvmapLight::new(&bad, 1.0, Mat4::IDENTITY, 1.0).unwrap_err();
        assert!(e.contains("square") && e.contains("8×4"), "{e}");
        assert!(EqualAreaEnvmapLight::new(&image(4, |_, _| [0.0; 3]), 1.0, Mat4::IDENTITY, 1.0).is_err());
        assert!(EqualAreaEnvmapLight::new(&image(4, |_, _| [f32::INFINITY; 3]), 1.0, Mat4::IDENTITY, 1.0).is_err());
        assert!(EqualAreaEnvmapLight::new(&image(4, |_, _| [1.0; 3]), -1.0, Mat4::IDENTITY, 1.0).is_err());
        let sheared = Mat4::from_scale(Vec3::new(1.0, 2.0, 1.0));
        assert!(EqualAreaEnvmapLight::new(&image(4, |_, _| [1.0; 3]), 1.0, sheared, 1.0).is_err());
        // A constant map of radiance L has the constant light's power π·πr²·L.
        let l = EqualAreaEnvmapLight::new(&image(16, |_, _| [0.5, 1.0, 1.5]), 2.0, Mat4::IDENTITY, 3.0).unwrap();
        let want = PI * PI * 9.0 * 2.0;
        assert!((l.power() - want).abs() < 1e-4 * want, "{} vs {want}", l.power());
    }
}
