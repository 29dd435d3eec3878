//! An environment map: radiance at infinity from a latitude–longitude image (Mitsuba 3's
//! `envmap` emitter), importance-sampled by a piecewise-constant distribution over the image.
//!
//! # Mapping (Mitsuba 3's conventions, `src/emitters/envmap.cpp`)
//!
//! In the emitter's local frame (+Y up) a unit direction `d` has texture coordinates
//! `u = atan2(d.x, −d.z) / 2π` (wrapped into `[0, 1)`) and `v = acos(d.y) / π`, so `v = 0` is
//! straight up (the image's top row) and `u = 0` looks along −Z, `u = ¼` along +X, `u = ½`
//! along +Z. World directions are taken to the local frame by the inverse of `to_world`.
//!
//! Radiance is interpolated bilinearly between *pixel values placed on a vertex grid*: image
//! column `x` sits at `u = (x + ½) / W` and row `y` at `v = y / (H − 1)`, so the first and last
//! rows lie on the poles, and the grid wraps around in `u` (an extra column repeats column 0).
//! A pixel's value is exactly the radiance in the direction of its grid vertex.
//!
//! # Sampling
//!
//! The `W × (H − 1)` grid cells between vertices get the weight `avg(luminance of the 4
//! corners) · Δcos θ`: proportional to the cell's solid angle, and positive wherever the
//! interpolated radiance is. A cell is chosen by a [`Distribution2D`] and a direction inside it
//! uniformly in `(φ, cos θ)`, so the solid-angle pdf is constant per cell (bounded at the poles)
//! and the sampling weight `L / pdf` is at most 4× the weight of perfect luminance sampling.
//! For light samples paired with BSDF samples by MIS ([`Coverage::MisCompensated`]) the cells'
//! luminance is first reduced by its solid-angle mean, clamped at 0.
//!
//! [`Distribution2D`]: crate::sampling::Distribution2D

use super::env_distribution::EnvDistribution;
use super::{Coverage, LightSample, ShadowTarget};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use glam::{Mat3, Mat4};
use std::f32::consts::{PI, TAU};

/// A linear-RGB image, rows top to bottom, each row left to right.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvImage {
    width: usize,
    height: usize,
    pixels: Vec<[f32; 3]>,
}

impl EnvImage {
    /// An image of `width × height` pixels given row by row from the top; `None` when the
    /// pixel count does not match or a side is 0.
    pub fn new(width: usize, height: usize, pixels: Vec<[f32; 3]>) -> Option<EnvImage> {
        (width > 0 && height > 0 && width.checked_mul(height) == Some(pixels.len())).then_some(EnvImage {
            width,
            height,
            pixels,
        })
    }
    /// Width in pixels.
    pub fn width(&self) -> usize {
        self.width
    }
    /// Height in pixels.
    pub fn height(&self) -> usize {
        self.height
    }
    /// The pixel in column `x` of row `y` (row 0 at the top).
    pub fn pixel(&self, x: usize, y: usize) -> [f32; 3] {
        self.pixels[y * self.width + x]
    }
    /// All pixels, row by row from the top.
    pub fn pixels(&self) -> &[[f32; 3]] {
        &self.pixels
    }
}

/// Refuses a negative or non-finite `scale` and negative or non-finite pixels.
pub(super) fn check_scale_and_pixels(image: &EnvImage, scale: f32) -> Result<(), String> {
    if !(scale.is_finite() && scale >= 0.0) {
        return Err(format!("scale must be finite and ≥ 0, found {scale}"));
    }
    if let Some(p) = image.pixels.iter().find(|p| p.iter().any(|c| !c.is_finite() || *c < 0.0)) {
        return Err(format!("pixel values must be finite and ≥ 0, found {p:?}"));
    }
    Ok(())
}

/// The linear part of an environment's `to_world`, which must be a rotation (or reflection):
/// directions are mapped by it unnormalised, and the pdf of a mapped direction is the pdf of
/// the map's own only for an orthogonal matrix.
pub(super) fn rotation_part(to_world: Mat4) -> Result<Mat3, String> {
    let linear = Mat3::from_mat4(to_world);
    let gram = linear.transpose() * linear;
    if !gram.is_finite() || !gram.abs_diff_eq(Mat3::IDENTITY, 1e-3) {
        return Err("to_world must be a rotation (no scale or shear)".into());
    }
    Ok(linear)
}

/// Radiance at infinity from an equirectangular image (Mitsuba `envmap`).
#[derive(Clone, Debug)]
pub struct EnvmapLight {
    /// Image width `W` (the vertex grid has `W + 1` columns, the last repeating the first).
    width: usize,
    /// Image height `H` (vertex rows, poles included).
    height: usize,
    /// Scaled radiance at the vertices, `(W + 1) × H`, row-major from the top.
    data: Vec<Rgb>,
    /// `cos θ` of each vertex row: `cos(π y / (H − 1))`.
    cos_theta: Vec<f32>,
    /// Over the `W × (H − 1)` cells, complete and compensated.
    distribution: EnvDistribution,
    /// Local (emitter) frame to world, for directions; and its inverse.
    to_world: Mat3,
    to_local: Mat3,
    /// Mean radiance over the sphere of directions (RGB average), for the power estimate.
    mean_radiance: f32,
    scene_radius: f32,
}

impl EnvmapLight {
    /// The environment of `image` times `scale`, oriented by `to_world` (its rotation acts on
    /// directions; a translation is ignored), around a scene of bounding radius
    /// `scene_radius`. Fails, like Mitsuba, for images smaller than 2 × 3, and for negative or
    /// non-finite pixels, a `to_world` that is not a rotation, or a black map.
    pub fn new(image: &EnvImage, scale: f32, to_world: Mat4, scene_radius: f32) -> Result<EnvmapLight, String> {
        let (w, h) = (image.width, image.height);
        if w < 2 || h < 3 {
            return Err(format!("the environment map resolution must be at least 2×3 pixels, found {w}×{h}"));
        }
        check_scale_and_pixels(image, scale)?;
        // Mitsuba maps directions by the unnormalised linear part, which only makes sense for
        // rotations (and reflections): anything else is refused rather than silently differing.
        let linear = rotation_part(to_world)?;
        let mut data = Vec::with_capacity((w + 1) * h);
        for y in 0..h {
            for x in 0..=w {
                let [r, g, b] = image.pixel(x % w, y);
                data.push(Rgb::new(r, g, b) * scale);
            }
        }
        let cos_theta: Vec<f32> = (0..h).map(|y| (PI * y as f32 / (h - 1) as f32).cos()).collect();
        // Solid angle of a cell of row y, over 2π/W.
        let row_dz = |y: usize| (cos_theta[y] - cos_theta[y + 1]).max(0.0);
        let mut weights = Vec::with_capacity(w * (h - 1));
        let mut radiance_sum = 0.0f64;
        for y in 0..h - 1 {
            let dz = row_dz(y);
            for x in 0..w {
                let corners = [
                    data[y * (w + 1) + x],
                    data[y * (w + 1) + x + 1],
                    data[(y + 1) * (w + 1) + x],
                    data[(y + 1) * (w + 1) + x + 1],
                ];
                let lum: f32 = corners.iter().map(|c| c.luminance().max(0.0)).sum::<f32>() * 0.25;
                let avg: f32 = corners.iter().map(|c| c.average()).sum::<f32>() * 0.25;
                weights.push(lum * dz);
                radiance_sum += avg as f64 * dz as f64;
            }
        }
        let distribution = EnvDistribution::new(&weights, w, h - 1, row_dz).ok_or("the environment map is black")?;
        // Σ avg·Δz·(2π/W) approximates ∫L dω; divided by 4π it is the mean radiance.
        let mean_radiance = (radiance_sum * (std::f64::consts::TAU / w as f64) / (4.0 * std::f64::consts::PI)) as f32;
        Ok(EnvmapLight {
            width: w,
            height: h,
            data,
            cos_theta,
            distribution,
            to_world: linear,
            to_local: linear.inverse(),
            mean_radiance,
            scene_radius: scene_radius.max(1e-3),
        })
    }

    /// Half a texel in `u`: the vertex grid is shifted so that column `x` sits at `(x + ½)/W`.
    fn half_texel(&self) -> f32 {
        0.5 / self.width as f32
    }

    /// Mitsuba's latitude–longitude coordinates of a unit local direction.
    fn direction_to_uv(d: Vec3) -> Vec2 {
        Vec2::new(d.x.atan2(-d.z) * (0.5 / PI), d.y.clamp(-1.0, 1.0).acos() * (1.0 / PI))
    }

    /// `u` shifted onto the vertex grid and wrapped into `[0, 1]`.
    fn grid_u(&self, u: f32) -> f32 {
        let s = u - self.half_texel();
        s - s.floor()
    }

    /// Bilinearly interpolated radiance at texture coordinates `uv` (Mitsuba's `eval_spectrum`).
    fn eval_uv(&self, uv: Vec2) -> Rgb {
        self.eval_grid(self.grid_u(uv.x), uv.y)
    }

    /// [`eval_uv`](Self::eval_uv) with `u` already on the vertex grid (in `[0, 1]`).
    fn eval_grid(&self, grid_u: f32, v: f32) -> Rgb {
        let (w, h) = (self.width, self.height);
        let x = grid_u * w as f32;
        let y = v.clamp(0.0, 1.0) * (h - 1) as f32;
        let (px, py) = ((x as usize).min(w - 1), (y as usize).min(h - 2));
        let (fx, fy) = (x - px as f32, y - py as f32);
        let row = w + 1;
        let at = |i: usize, j: usize| self.data[(py + j) * row + px + i];
        let top = at(0, 0) * (1.0 - fx) + at(1, 0) * fx;
        let bottom = at(0, 1) * (1.0 - fx) + at(1, 1) * fx;
        top * (1.0 - fy) + bottom * fy
    }

    /// A world direction in the local frame, normalised.
    fn local(&self, dir: Vec3) -> Vec3 {
        (self.to_local * dir).normalize_or_zero()
    }

    /// Radiance arriving along an escaping ray of direction `dir`.
    pub fn le(&self, dir: Vec3) -> Rgb {
        self.eval_uv(Self::direction_to_uv(self.local(dir)))
    }

    /// [`le`](Self::le) and [`pdf_le`](Self::pdf_le) of one direction, for an escaping ray's
    /// emission and MIS weight: one conversion to texture coordinates serves both.
    pub fn le_and_pdf(&self, dir: Vec3, coverage: Coverage) -> (Rgb, f32) {
        let uv = Self::direction_to_uv(self.local(dir));
        (self.eval_uv(uv), self.pdf_uv(uv, coverage))
    }

    /// Solid-angle pdf of a local direction under `sample_li` with `coverage`.
    fn pdf_local(&self, d: Vec3, coverage: Coverage) -> f32 {
        self.pdf_uv(Self::direction_to_uv(d), coverage)
    }

    /// [`EnvmapLight::pdf_local`] of the direction with texture coordinates `uv`.
    fn pdf_uv(&self, uv: Vec2, coverage: Coverage) -> f32 {
        let rows = self.height - 1;
        let j = ((uv.y * rows as f32) as usize).min(rows - 1);
        let dz = self.cos_theta[j] - self.cos_theta[j + 1];
        if dz <= 0.0 {
            return 0.0;
        }
        // The distribution's density is constant per cell: look it up at the cell's centre row.
        let p = self.distribution.get(coverage).pdf(Vec2::new(self.grid_u(uv.x), (j as f32 + 0.5) / rows as f32));
        // x = φ/2π (shifted), y = (j + t)/(H − 1) with cos θ linear in t over the row:
        // dω = dφ d(cos θ) = 2π · (H − 1)·Δz · dx dy.
        p / (TAU * rows as f32 * dz)
    }

    /// Solid-angle pdf of `sample_li` with `coverage` returning direction `dir`.
    pub fn pdf_le(&self, dir: Vec3, coverage: Coverage) -> f32 {
        self.pdf_local(self.local(dir), coverage)
    }

    /// A direction chosen in proportion to the (cell-averaged) luminance, or to its excess
    /// over the mean for [`Coverage::MisCompensated`].
    ///
    /// Radiance and pdf come from the sampled grid point itself, as in pbrt-v4's
    /// `ImageInfiniteLight::SampleLi` and Mitsuba's `sample_direction`: no round trip through
    /// `atan2`/`acos` of the direction. `pdf_le` of the returned direction gives the same
    /// density but on the cells' boundaries, a set of measure zero.
    pub fn sample_li(&self, u: Vec2, coverage: Coverage) -> Option<LightSample> {
        let (s, p) = self.distribution.get(coverage).sample_continuous(u);
        let rows = self.height - 1;
        let y = s.y as f64 * rows as f64;
        let j = (y as usize).min(rows - 1);
        let t = (y - j as f64) as f32;
        let dz = self.cos_theta[j] - self.cos_theta[j + 1];
        // A sampled cell has positive weight, hence positive Δz; the guard keeps that explicit.
        if dz <= 0.0 {
            return None;
        }
        let z = self.cos_theta[j] - t * dz;
        let sin_theta = (1.0 - z * z).max(0.0).sqrt();
        let (sin_phi, cos_phi) = (TAU * (s.x + self.half_texel())).sin_cos();
        let local = Vec3::new(sin_phi * sin_theta, z, -cos_phi * sin_theta);
        let wi = (self.to_world * local).normalize_or_zero();
        if wi == Vec3::ZERO {
            return None;
        }
        let radiance = self.eval_grid(s.x, z.clamp(-1.0, 1.0).acos() * (1.0 / PI));
        // The change of variables of `pdf_uv`: dω = 2π · (H − 1)·Δz · dx dy.
        let pdf = p / (TAU * rows as f32 * dz);
        Some(LightSample { radiance, wi, pdf, target: ShadowTarget::Infinity, delta: false })
    }

    /// Power through the scene's bounding disk: π · (π r²) · mean radiance, as for the
    /// constant environment.
    pub fn power(&self) -> f32 {
        PI * PI * self.scene_radius * self.scene_radius * self.mean_radiance
    }

    /// The world direction of the grid vertex of pixel `(x, y)`: the direction in which `le`
    /// returns exactly that pixel's (scaled) value.
    pub fn pixel_direction(&self, x: usize, y: usize) -> Vec3 {
        let theta = PI * y as f32 / (self.height - 1) as f32;
        let phi = TAU * (x as f32 + 0.5) / self.width as f32;
        let local = Vec3::new(phi.sin() * theta.sin(), theta.cos(), -phi.cos() * theta.sin());
        (self.to_world * local).normalize()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;
    use crate::testing::Chi2Test;

    /// χ² tests in this module (Šidák family size).
    const FAMILY: usize = 8; // four maps, each with both coverages

    fn image(w: usize, h: usize, f: impl Fn(usize, usize) -> [f32; 3]) -> EnvImage {
        EnvImage::new(w, h, (0..w * h).map(|i| f(i % w, i / w)).collect()).unwrap()
    }

    /// A rotation about a tilted axis, with a translation (which directions ignore).
    fn tilted() -> Mat4 {
        Mat4::from_translation(Vec3::new(3.0, -1.0, 2.0))
            * Mat4::from_axis_angle(Vec3::new(1.0, 2.0, 0.5).normalize(), 0.7)
    }

    /// χ² of the sampled directions against the pdf, for complete and compensated sampling.
    fn check(name: &str, light: &EnvmapLight) {
        for (coverage, suffix) in [(Coverage::Complete, ""), (Coverage::MisCompensated, "_compensated")] {
            Chi2Test::spherical(format!("{name}{suffix}"))
                .test_count(FAMILY)
                .run(|u| light.sample_li(u, coverage).map(|s| s.wi), |w: Vec3| light.pdf_le(w, coverage))
                .assert_passed();
        }
    }

    /// Mitsuba's first case: 10 × 100 black image with one pixel on (row 40, column 5).
    fn hot_pixel() -> EnvImage {
        image(10, 100, |x, y| if (x, y) == (5, 40) { [1.0; 3] } else { [0.0; 3] })
    }

    #[test]
    fn chi2_hot_pixel() {
        // The lit patch (≈ 0.06 sr) sits at local (−0.29, 0.30, 0.91); this rotation brings it
        // near the world equator, where the χ² grid's cells are not degenerate (near the
        // grid's pole a patch this small slips between the pdf integration points).
        let m = Mat4::from_translation(Vec3::ONE) * Mat4::from_rotation_x(-1.0);
        check("envmap_hot_pixel", &EnvmapLight::new(&hot_pixel(), 1.0, m, 1.0).unwrap());
    }

    #[test]
    fn chi2_constant_64x32() {
        let img = image(64, 32, |_, _| [1.0; 3]);
        check("envmap_constant_64x32", &EnvmapLight::new(&img, 2.0, tilted(), 1.0).unwrap());
    }

    /// Mitsuba's smallest legal image: 2 wide, 3 high.
    #[test]
    fn chi2_constant_2x3() {
        let img = image(2, 3, |_, _| [1.0; 3]);
        check("envmap_constant_2x3", &EnvmapLight::new(&img, 1.0, Mat4::IDENTITY, 1.0).unwrap());
    }

    /// A coloured gradient with a dark band and a bright column across the seam.
    #[test]
    fn chi2_gradient() {
        let img = image(24, 13, |x, y| {
            let base = if y == 6 { 0.0 } else { 0.1 + (x as f32 * 0.3 + y as f32).sin().abs() };
            let seam = if x == 0 || x == 23 { 5.0 } else { 0.0 };
            [base + seam, 0.5 * base, 2.0 * base * (y as f32 / 12.0)]
        });
        let m = Mat4::from_rotation_x(0.4) * Mat4::from_rotation_y(2.0);
        check("envmap_gradient", &EnvmapLight::new(&img, 0.7, m, 1.0).unwrap());
    }

    /// The compensated distribution leaves out exactly the cells at or below the mean
    /// luminance, and falls back to the complete one for a constant map.
    #[test]
    fn compensated_pdf_is_zero_below_the_mean() {
        let img = image(16, 9, |x, _| if x < 4 { [8.0; 3] } else { [1.0; 3] });
        let light = EnvmapLight::new(&img, 1.0, Mat4::IDENTITY, 1.0).unwrap();
        for y in 1..8 {
            for x in 0..16 {
                // Pixel directions are cell corners: step into the cell right of and below it.
                let d = light.pixel_direction(x, y) + 0.02 * light.pixel_direction((x + 1) % 16, y + 1);
                let (complete, compensated) =
                    (light.pdf_le(d, Coverage::Complete), light.pdf_le(d, Coverage::MisCompensated));
                assert!(complete > 0.0);
                // Cells between columns 0..3 have all four corners bright; cell 15 and 3 straddle.
                match x {
                    0..=2 => assert!(compensated > complete, "{x},{y}: {compensated} vs {complete}"),
                    4..=14 => assert_eq!(compensated, 0.0, "{x},{y}"),
                    _ => {}
                }
            }
        }
        let constant = EnvmapLight::new(&image(8, 5, |_, _| [3.0; 3]), 1.0, tilted(), 1.0).unwrap();
        for d in [Vec3::X, Vec3::new(0.2, -0.9, 0.3).normalize()] {
            assert_eq!(constant.pdf_le(d, Coverage::MisCompensated), constant.pdf_le(d, Coverage::Complete));
        }
    }

    /// The estimate of ∫ L_lum cos θ dω over the hemisphere around `normal` by the pair the
    /// path tracer forms: a cosine-weighted "BSDF" sample and, unless `coverage` is `None`, a
    /// light sample, combined by the power heuristic. Returns the mean and its variance.
    fn pair_estimate(light: &EnvmapLight, normal: Vec3, coverage: Option<Coverage>, seed: u64) -> (f64, f64) {
        use crate::sampling::{cosine_hemisphere_pdf, power_heuristic, sample_cosine_hemisphere};
        let frame = crate::math::Frame::from_z(normal);
        let mut rng = Pcg32::new(seed, 3);
        let n = 400_000;
        let (mut sum, mut sum_sq) = (0.0f64, 0.0f64);
        for _ in 0..n {
            let mut f = 0.0f64;
            let u_bsdf = Vec2::new(rng.next_f32(), rng.next_f32());
            let u_light = Vec2::new(rng.next_f32(), rng.next_f32());
            let wi = frame.to_world(sample_cosine_hemisphere(u_bsdf));
            let cos = wi.dot(normal);
            if cos > 0.0 {
                let p_bsdf = cosine_hemisphere_pdf(cos);
                let w = coverage.map_or(1.0, |c| power_heuristic(p_bsdf, light.pdf_le(wi, c)));
                f += (light.le(wi).luminance() * cos * w / p_bsdf) as f64;
            }
            if let Some(ls) = coverage.and_then(|c| light.sample_li(u_light, c)) {
                let cos = ls.wi.dot(normal);
                if cos > 0.0 {
                    let w = power_heuristic(ls.pdf, cosine_hemisphere_pdf(cos));
                    f += (ls.radiance.luminance() * cos * w / ls.pdf) as f64;
                }
            }
            sum += f;
            sum_sq += f * f;
        }
        let mean = sum / n as f64;
        (mean, (sum_sq / n as f64 - mean * mean) / n as f64)
    }

    /// With the compensated light pdf the pair estimates the same integral as with the
    /// complete one and as the cosine sampler alone: the means agree within 4σ of their own
    /// sample variances (fixed seeds). On a map of two levels both techniques carry weight
    /// everywhere, so a pdf mismatch (say, weighting BSDF samples with the complete pdf) moves
    /// the mean by many σ; under a small sun the compensated pair has the lower variance,
    /// which is the point of it.
    #[test]
    fn compensated_mis_pair_is_unbiased() {
        let two_level = image(24, 13, |x, y| if x < 8 { [4.0, 3.0, 5.0] } else { [1.0, 0.5 + 0.1 * y as f32, 1.0] });
        let sun = image(24, 13, |x, y| {
            let sun = if (x, y) == (7, 4) { 200.0 } else { 0.0 };
            [0.2 + 0.05 * y as f32 + sun, 0.3 + sun, 0.1 * x as f32 + sun]
        });
        let normal = Vec3::new(0.3, 0.8, -0.2).normalize();
        for (name, img) in [("two levels", two_level), ("sun", sun)] {
            let light = EnvmapLight::new(&img, 1.0, Mat4::from_rotation_y(0.3), 1.0).unwrap();
            let compensated = pair_estimate(&light, normal, Some(Coverage::MisCompensated), 2);
            let complete = pair_estimate(&light, normal, Some(Coverage::Complete), 1);
            let cosine = pair_estimate(&light, normal, None, 3);
            for (other_name, other) in [("complete", complete), ("cosine only", cosine)] {
                let sigma = (compensated.1 + other.1).sqrt();
                assert!(
                    (compensated.0 - other.0).abs() < 4.0 * sigma,
                    "{name}: compensated {} vs {other_name} {} (σ {sigma})",
                    compensated.0,
                    other.0
                );
            }
            if name == "sun" {
                assert!(compensated.1 < complete.1, "variance {} vs {}", compensated.1, complete.1);
            }
        }
    }

    /// Each pixel's value is the radiance at its grid vertex: column x at φ = 2π(x + ½)/W
    /// (φ = 0 along −Z, ¼ turn along +X), row y at θ = πy/(H − 1) from +Y. The two checks at
    /// fixed world directions pin the orientation independently of `pixel_direction`.
    #[test]
    fn orientation_matches_mitsuba() {
        let (w, h) = (4, 3);
        let img = image(w, h, |x, y| [x as f32 + 1.0, (y as f32 + 1.0) * 10.0, 100.0]);
        let light = EnvmapLight::new(&img, 1.0, Mat4::IDENTITY, 1.0).unwrap();
        // Interior rows (the poles are degenerate, every column meets there).
        for x in 0..w {
            let l = light.le(light.pixel_direction(x, 1));
            let want = Rgb::new(x as f32 + 1.0, 20.0, 100.0);
            assert!((l.r - want.r).abs() < 1e-4 && (l.g - want.g).abs() < 1e-3, "{x}: {l:?}");
        }
        // Mitsuba 3.9.1 (scalar_rgb) on this image: −Z gives (2.5, 20, 100) (halfway between
        // columns 3 and 0 across the seam), +X gives (1.5, 20, 100).
        let l = light.le(-Vec3::Z);
        assert!((l.r - 2.5).abs() < 1e-4 && (l.g - 20.0).abs() < 1e-3, "{l:?}");
        let l = light.le(Vec3::X);
        assert!((l.r - 1.5).abs() < 1e-4 && (l.g - 20.0).abs() < 1e-3, "{l:?}");
        // Mitsuba: direction (0, cos 0.3, sin 0.3) gives g = 11.9099 (linear in θ between rows).
        let l = light.le(Vec3::new(0.0, 0.3f32.cos(), 0.3f32.sin()));
        assert!((l.r - 2.5).abs() < 1e-4 && (l.g - 11.9099).abs() < 1e-3, "{l:?}");
        // Near the poles: the top row's values, interpolated along φ.
        let near_top = Vec3::new(1e-4, 1.0, 0.0).normalize();
        assert!((light.le(near_top).g - 10.0).abs() < 1e-2);
        assert!((light.le(-near_top).g - 30.0).abs() < 1e-2);
        // to_world: Mitsuba with rotate(y, 90°) sees at world +X what the identity sees at +Z.
        let rot = EnvmapLight::new(&img, 1.0, Mat4::from_rotation_y(PI / 2.0), 1.0).unwrap();
        let (a, b) = (rot.le(Vec3::X), light.le(Vec3::Z));
        assert!((a.r - b.r).abs() < 1e-4 && (a.r - 2.5).abs() < 1e-4, "{a:?} {b:?}");
        // Scale applies to everything.
        let scaled = EnvmapLight::new(&img, 3.0, Mat4::IDENTITY, 1.0).unwrap();
        assert!((scaled.le(Vec3::X).r - 4.5).abs() < 1e-4);
    }

    /// Radiance is continuous across the φ seam (u = 0 ≡ 1) and a pixel at a tilted to_world
    /// still maps to its vertex.
    #[test]
    fn seam_continuity() {
        let img = image(8, 5, |x, y| [x as f32 * 3.0 + y as f32, 1.0, 0.5]);
        let light = EnvmapLight::new(&img, 1.0, tilted(), 1.0).unwrap();
        for y in 1..4 {
            // φ = 0 in the local frame is between columns 7 and 0.
            let theta = PI * y as f32 / 4.0 + 0.05;
            for eps in [1e-3f32, -1e-3] {
                let local = Vec3::new(eps.sin() * theta.sin(), theta.cos(), -eps.cos() * theta.sin());
                let a = light.le(light.to_world * local);
                let local0 = Vec3::new(0.0, theta.cos(), -theta.sin());
                let b = light.le(light.to_world * local0);
                assert!((a.r - b.r).abs() < 0.05, "y={y} eps={eps}: {a:?} vs {b:?}");
            }
            for x in 0..8 {
                let l = light.le(light.pixel_direction(x, y));
                assert!((l.r - img.pixel(x, y)[0]).abs() < 1e-3, "({x},{y}) {l:?}");
            }
        }
    }

    /// The sample's radiance and pdf are what `le` and `pdf_le` give for its direction, the
    /// pdf is finite and positive everywhere the map is lit (poles included), and the
    /// luminance weight L/pdf stays within 4× of ∫lum dω (Mitsuba's "sampling weights remain
    /// bounded" check, for this sampling scheme).
    #[test]
    fn sampling_weights_bounded() {
        for (img, m) in [(hot_pixel(), tilted()), (image(16, 9, |x, y| [(x + y) as f32, 1.0, 0.2]), Mat4::IDENTITY)] {
            let light = EnvmapLight::new(&img, 1.0, m, 1.0).unwrap();
            // ∫ lum dω of the cell-averaged luminance: Σ w_cell · 2π / W.
            let w = img.width();
            let h = img.height();
            let mut integral = 0.0f64;
            for y in 0..h - 1 {
                let dz = (light.cos_theta[y] - light.cos_theta[y + 1]) as f64;
                for x in 0..w {
                    let c = |i: usize, j: usize| light.data[(y + j) * (w + 1) + x + i].luminance() as f64;
                    integral += 0.25 * (c(0, 0) + c(1, 0) + c(0, 1) + c(1, 1)) * dz * std::f64::consts::TAU / w as f64;
                }
            }
            // The largest change of red between neighbouring vertices, and four ulps of 1 in
            // vertex units, the rounding allowed to a lookup's grid coordinates.
            let red = |x: usize, y: usize| light.data[y * (w + 1) + x].r;
            let max_jump = (0..h)
                .flat_map(|y| (0..w).map(move |x| (x, y)))
                .map(|(x, y)| {
                    let below = if y + 1 < h { (red(x, y + 1) - red(x, y)).abs() } else { 0.0 };
                    (red(x + 1, y) - red(x, y)).abs().max(below)
                })
                .fold(0.0f32, f32::max);
            let coordinate_error = 4.0 * f32::EPSILON * w.max(h) as f32;
            let mut rng = Pcg32::new(17, 4);
            let (mut mean, mut boundary) = (0.0f64, 0);
            let n = 100_000;
            for _ in 0..n {
                let s = light.sample_li(Vec2::new(rng.next_f32(), rng.next_f32()), Coverage::Complete).unwrap();
                assert!(s.pdf.is_finite() && s.pdf > 0.0 && !s.delta);
                // The sample's own density and radiance are those `pdf_le` and `le` give its
                // direction, but where rounding moves the direction across a cell boundary.
                let pdf_le = light.pdf_le(s.wi, Coverage::Complete);
                if (pdf_le - s.pdf).abs() > 1e-5 * s.pdf {
                    boundary += 1;
                }
                // `le` finds its grid point from the rounded direction (atan2, acos), the
                // sample from its own coordinates: they differ by a few ulps (1.4e-7 in u seen),
                // which the interpolation turns into up to `coordinate_error · jump` (the
                // gradient map's seam jumps by 15 per texel). A half-texel error is ~1e-2.
                let le = light.le(s.wi);
                let tolerance = 1e-5 * (1.0 + le.r) + coordinate_error * max_jump;
                assert!((le.r - s.radiance.r).abs() <= tolerance, "{le:?} vs {:?}", s.radiance);
                let weight = s.radiance.luminance() as f64 / s.pdf as f64;
                assert!(weight <= 4.0 * integral * 1.001, "weight {weight} vs ∫ = {integral}");
                mean += weight / n as f64;
            }
            assert!(boundary <= n / 1000, "{boundary} of {n} samples' pdf differs from pdf_le");
            // The estimate of ∫L_lum dω (bilinear radiance) is close to the cell-average one.
            assert!((mean / integral - 1.0).abs() < 0.05, "{mean} vs {integral}");
        }
    }

    /// Every lit direction has positive pdf: the hot pixel's neighbourhood at fine resolution.
    #[test]
    fn lit_directions_have_positive_pdf() {
        let light = EnvmapLight::new(&hot_pixel(), 1.0, Mat4::IDENTITY, 1.0).unwrap();
        let mut lit = 0;
        for i in 0..400 {
            for j in 0..400 {
                let theta = PI * (0.3 + 0.2 * i as f32 / 400.0);
                let phi = TAU * j as f32 / 400.0;
                let d = Vec3::new(phi.sin() * theta.sin(), theta.cos(), -phi.cos() * theta.sin());
                if !light.le(d).is_black() {
                    lit += 1;
                    assert!(light.pdf_le(d, Coverage::Complete) > 0.0, "{d}");
                }
            }
        }
        assert!(lit > 100);
        // Poles: finite pdf of a constant map.
        let c = EnvmapLight::new(&image(8, 4, |_, _| [1.0; 3]), 1.0, Mat4::IDENTITY, 1.0).unwrap();
        for d in [Vec3::Y, -Vec3::Y, Vec3::new(1e-6, 1.0, 0.0).normalize()] {
            let p = c.pdf_le(d, Coverage::Complete);
            assert!(p.is_finite() && (p - 1.0 / (4.0 * PI)).abs() < 1e-3, "{d}: {p}");
        }
    }

    #[test]
    fn rejects_bad_input_and_computes_power() {
        assert!(EnvmapLight::new(&image(1, 3, |_, _| [1.0; 3]), 1.0, Mat4::IDENTITY, 1.0).is_err());
        assert!(EnvmapLight::new(&image(2, 2, |_, _| [1.0; 3]), 1.0, Mat4::IDENTITY, 1.0).is_err());
        assert!(EnvmapLight::new(&image(2, 3, |_, _| [0.0; 3]), 1.0, Mat4::IDENTITY, 1.0).is_err());
        assert!(EnvmapLight::new(&image(2, 3, |_, _| [f32::NAN, 0.0, 0.0]), 1.0, Mat4::IDENTITY, 1.0).is_err());
        assert!(EnvmapLight::new(&image(2, 3, |_, _| [1.0; 3]), 1.0, Mat4::ZERO, 1.0).is_err());
        assert!(EnvmapLight::new(&image(2, 3, |_, _| [1.0; 3]), 1.0, Mat4::from_scale(Vec3::splat(2.0)), 1.0).is_err());
        assert!(EnvmapLight::new(&image(2, 3, |_, _| [1.0; 3]), 1.0, Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)), 1.0)
            .is_ok());
        // A constant map of radiance L has the constant light's power π·πr²·L.
        let l = EnvmapLight::new(&image(32, 16, |_, _| [0.5, 1.0, 1.5]), 2.0, Mat4::IDENTITY, 3.0).unwrap();
        let want = PI * PI * 9.0 * 2.0;
        assert!((l.power() - want).abs() < 1e-3 * want, "{} vs {want}", l.power());
    }
}
