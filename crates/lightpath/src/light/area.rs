//! Diffuse area emission from a triangle mesh, sampled uniformly by area.
//!
//! A light emits from its front faces (Mitsuba's `area`, pbrt-v4's default), or from both
//! sides (pbrt-v4's `twosided` diffuse area light: the same radiance leaves either face, so the
//! power doubles). Both cases use one rule for the cosine at the light, `cos θ_light` against
//! the front normal or its absolute value, in `sample_li` and `pdf_li` alike, so the light
//! sample and the BSDF ray that finds the same point get the same pdf for their MIS weights.
//!
//! The radiance may be a texture, evaluated at the surface point's uv both where a ray hits
//! the light and at the points `sample_li` picks. Mitsuba 3 (`src/emitters/area.cpp`) samples
//! a spatially varying radiance differently: it draws a uv from the texture's own
//! distribution and maps it onto the shape through the inverse of its uv parameterisation,
//! which needs a one-to-one uv map (an unmapped or tiled region would never be sampled).
//! lightpath keeps uniform area sampling for every radiance: the same expectation for any uv
//! layout, and the pdf stays the one `pdf_li` gives the MIS weight of emission found by BSDF
//! rays. The price is more variance than Mitsuba's under high-contrast textures.

use super::{LightBounds, LightSample, ShadowTarget};
use crate::color::Rgb;
use crate::geometry::triangle::triangle_position_error;
use crate::geometry::{offset_ray_origin, sphere_uv};
use crate::math::{Mat4, Vec2, Vec3};
use crate::sampling::{area_to_solid_angle_pdf, sample_uniform_triangle, Distribution1D};
use crate::texture::{Texture, TextureContext};
use std::f32::consts::PI;

/// How a point of the light's surface gets its texture coordinates: the rules of
/// [`Scene::intersect`](crate::scene::Scene::intersect), so a textured radiance reads the
/// same texel whether a ray hits the point or `sample_li` picks it.
#[derive(Clone, Debug, PartialEq)]
pub enum SurfaceUv {
    /// The barycentrics (b1, b2), Mitsuba's fallback for meshes without uvs.
    Barycentric,
    /// Interpolated corner uvs, one triple per triangle.
    Vertex(Vec<[Vec2; 3]>),
    /// Mitsuba's analytic sphere parameterisation; the matrix is world to object.
    Sphere(Mat4),
}

/// A mesh that emits `radiance` from its front faces (Mitsuba: counter-clockwise side), or
/// from both sides.
#[derive(Clone, Debug)]
pub struct AreaLight {
    triangles: Vec<[Vec3; 3]>,
    /// Triangle selection in proportion to area.
    by_area: Distribution1D,
    area: f32,
    radiance: Texture,
    uv: SurfaceUv,
    /// Emits from the back faces too.
    two_sided: bool,
}

impl AreaLight {
    /// The light of a mesh given as triangles, with texture coordinates from `uv` (read only
    /// where `radiance` varies), emitting from the front faces or, when `two_sided`, from both;
    /// `None` when its total area is zero.
    pub fn new(triangles: Vec<[Vec3; 3]>, radiance: Texture, uv: SurfaceUv, two_sided: bool) -> Option<AreaLight> {
        let areas: Vec<f32> = triangles.iter().map(|t| 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length()).collect();
        let by_area = Distribution1D::new(&areas)?;
        let area = areas.iter().map(|&a| a as f64).sum::<f64>() as f32;
        if let SurfaceUv::Vertex(uvs) = &uv {
            assert_eq!(uvs.len(), triangles.len(), "one uv triple per triangle");
        }
        Some(AreaLight { triangles, by_area, area, radiance, uv, two_sided })
    }

    /// True when the back faces emit too.
    pub fn is_two_sided(&self) -> bool {
        self.two_sided
    }

    /// The cosine between the emitted direction `w` and the surface normal `n` that counts for
    /// emission: `n·w` for a front-only light (≤ 0 from behind: no emission), `|n·w|` for a
    /// two-sided one.
    fn emitting_cos(&self, n: Vec3, w: Vec3) -> f32 {
        let c = n.dot(w);
        if self.two_sided {
            c.abs()
        } else {
            c
        }
    }

    /// Total surface area.
    pub fn area(&self) -> f32 {
        self.area
    }

    /// Emitted radiance toward `w` from the point of `ctx` with geometric normal `n`: from the
    /// front faces only unless two-sided.
    pub fn l(&self, ctx: &TextureContext, n: Vec3, w: Vec3) -> Rgb {
        if self.emitting_cos(n, w) > 0.0 {
            self.radiance.eval(ctx)
        } else {
            Rgb::BLACK
        }
    }

    /// The radiance at barycentrics `b` of triangle `i` (at the point `q`).
    fn radiance_at(&self, i: usize, b: [f32; 3], q: Vec3) -> Rgb {
        if let Texture::Constant(c) = self.radiance {
            return c;
        }
        let uv = match &self.uv {
            SurfaceUv::Barycentric => Vec2::new(b[1], b[2]),
            SurfaceUv::Vertex(uvs) => {
                let [a, c, d] = uvs[i];
                b[0] * a + b[1] * c + b[2] * d
            }
            SurfaceUv::Sphere(to_object) => sphere_uv(to_object.transform_point3(q)),
        };
        // The point and normal too, for textures that read them (mapped or direction-mixed
        // ones), as `l` sees them at a hit.
        let [p0, p1, p2] = self.triangles[i];
        let n_geometric = (p1 - p0).cross(p2 - p0).normalize_or_zero();
        self.radiance.eval(&TextureContext { p: q, uv, n_geometric, ..TextureContext::default() })
    }

    /// A point chosen uniformly on the surface (pdf 1/area), converted to a direction from `p`.
    pub fn sample_li(&self, p: Vec3, u: Vec2) -> Option<LightSample> {
        let (i, _, ux) = self.by_area.sample_discrete(u.x);
        self.sample_point(i, Vec2::new(ux, u.y), p, 1.0 / self.area)
    }

    /// A point chosen uniformly on triangle `i` alone (pdf 1/its area), for light samplers
    /// that pick triangles themselves ([`super::LightBvh`]).
    pub fn sample_li_on(&self, i: u32, p: Vec3, u: Vec2) -> Option<LightSample> {
        self.sample_point(i as usize, u, p, 1.0 / self.triangle_area(i as usize))
    }

    /// A uniform point of triangle `i` from `u`, whose density over the surface is `area_pdf`,
    /// as a direction from `p` with its solid-angle pdf.
    fn sample_point(&self, i: usize, u: Vec2, p: Vec3, area_pdf: f32) -> Option<LightSample> {
        let [p0, p1, p2] = self.triangles[i];
        let b = sample_uniform_triangle(u);
        let q = b[0] * p0 + b[1] * p1 + b[2] * p2;
        let n = (p1 - p0).cross(p2 - p0).normalize();
        let to_light = q - p;
        let dist_sq = to_light.length_squared();
        if dist_sq == 0.0 {
            return None;
        }
        let wi = to_light / dist_sq.sqrt();
        let cos_light = self.emitting_cos(n, -wi);
        if cos_light <= 0.0 {
            // The shading point sees a back face that does not emit (or the light edge-on).
            return None;
        }
        let pdf = area_to_solid_angle_pdf(area_pdf, dist_sq, cos_light);
        let err = triangle_position_error(p0, p1, p2, b[0], b[1], b[2]);
        let target = offset_ray_origin(q, err, n, -wi);
        let radiance = self.radiance_at(i, b, q);
        Some(LightSample { radiance, wi, pdf, target: ShadowTarget::Point(target), delta: false })
    }

    /// Solid-angle pdf of `sample_li` from `p` producing the point `q` with geometric normal `n`.
    pub fn pdf_li(&self, p: Vec3, q: Vec3, n: Vec3) -> f32 {
        self.pdf_point(1.0 / self.area, p, q, n)
    }

    /// Solid-angle pdf of `sample_li_on(i, …)` from `p` producing the point `q` (on triangle
    /// `i`) with geometric normal `n`.
    pub fn pdf_li_on(&self, i: u32, p: Vec3, q: Vec3, n: Vec3) -> f32 {
        self.pdf_point(1.0 / self.triangle_area(i as usize), p, q, n)
    }

    /// The solid-angle density at `p` of points `q` drawn with density `area_pdf` by area.
    fn pdf_point(&self, area_pdf: f32, p: Vec3, q: Vec3, n: Vec3) -> f32 {
        let to_light = q - p;
        let dist_sq = to_light.length_squared();
        if dist_sq == 0.0 {
            return 0.0;
        }
        let cos_light = self.emitting_cos(n, -to_light / dist_sq.sqrt());
        if cos_light <= 0.0 {
            return 0.0;
        }
        area_to_solid_angle_pdf(area_pdf, dist_sq, cos_light)
    }

    fn triangle_area(&self, i: usize) -> f32 {
        let [p0, p1, p2] = self.triangles[i];
        0.5 * (p1 - p0).cross(p2 - p0).length()
    }

    /// The bounds of each triangle for [`super::LightBvh`], with its share of the power by
    /// area; `None` for a triangle of zero area, which never emits.
    pub fn triangle_bounds(&self) -> Vec<Option<LightBounds>> {
        let power = self.power();
        self.triangles
            .iter()
            .map(|&[p0, p1, p2]| {
                let cross = (p1 - p0).cross(p2 - p0);
                let phi = power * (0.5 * cross.length() / self.area);
                (phi > 0.0).then(|| LightBounds::triangle([p0, p1, p2], cross.normalize(), phi, self.two_sided))
            })
            .collect()
    }

    /// Power of a Lambertian emitter: π · area · radiance per emitting side, with a textured
    /// radiance's mean over its uv domain (exact when the uv map covers the unit square evenly).
    pub fn power(&self) -> f32 {
        let sides = if self.two_sided { 2.0 } else { 1.0 };
        sides * PI * self.area * self.radiance.average().average()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::triangle::intersect_triangle;
    use crate::math::Ray;
    use crate::testing::Chi2Test;

    /// Chi-square tests in this module (Šidák family size).
    const FAMILY: usize = 5;

    fn white() -> Texture {
        Texture::value(1.0)
    }

    /// A parallelogram around `c` with half-edges `a` and `b`; its normal is `b × a`.
    fn quad(c: Vec3, a: Vec3, b: Vec3) -> [[Vec3; 3]; 2] {
        let (p0, p1, p2, p3) = (c - a - b, c + a - b, c + a + b, c - a + b);
        [[p0, p1, p2], [p0, p2, p3]]
    }

    /// The exact density of directions `sample_li` produces from `p`: the solid-angle pdf of
    /// every front-facing surface point along `w` (points hidden behind others are sampled too,
    /// since sampling does not test visibility).
    fn direction_pdf(light: &AreaLight, p: Vec3, w: Vec3) -> f32 {
        let ray = Ray::new(p, w);
        light
            .triangles
            .iter()
            .filter_map(|&[a, b, c]| {
                let hit = intersect_triangle(&ray, a, b, c, f32::INFINITY)?;
                let n = (b - a).cross(c - a).normalize();
                Some(light.pdf_li(p, ray.at(hit.t), n))
            })
            .sum()
    }

    fn check(name: &str, light: &AreaLight, p: Vec3) {
        Chi2Test::spherical(name)
            .test_count(FAMILY)
            .run(|u| light.sample_li(p, u).map(|s| s.wi), |w: Vec3| direction_pdf(light, p, w))
            .assert_passed();
    }

    /// A single quad above the point, facing it (normal −z).
    #[test]
    fn sample_li_chi2_facing_quad() {
        let tris = quad(Vec3::new(0.2, 0.0, 1.0), Vec3::new(0.0, 0.5, 0.0), Vec3::new(0.7, 0.0, 0.0));
        let light = AreaLight::new(tris.to_vec(), white(), SurfaceUv::Barycentric, false).unwrap();
        check("area_light_facing_quad", &light, Vec3::ZERO);
    }

    /// Two quads of different sizes and distances, one seen almost edge-on: exercises the
    /// area-proportional triangle choice and the cosine at the light.
    #[test]
    fn sample_li_chi2_two_quads_grazing() {
        let mut tris = quad(Vec3::new(0.0, 0.0, 2.0), Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.0, 0.0, 0.0)).to_vec();
        tris.extend(quad(Vec3::new(1.0, 0.0, 0.05), Vec3::new(0.0, 0.3, 0.0), Vec3::new(0.0, 0.0, 0.04)));
        tris.extend(quad(Vec3::new(-0.8, 0.6, 0.4), Vec3::new(0.0, 0.2, 0.0), Vec3::new(0.0, 0.0, 0.3)));
        // Orient all front faces toward the origin.
        for t in &mut tris {
            let n = (t[1] - t[0]).cross(t[2] - t[0]);
            if n.dot(t[0]) > 0.0 {
                t.swap(1, 2);
            }
        }
        let light = AreaLight::new(tris, white(), SurfaceUv::Barycentric, false).unwrap();
        check("area_light_two_quads_grazing", &light, Vec3::ZERO);
    }

    /// A large light very close to the point: most directions of the hemisphere.
    #[test]
    fn sample_li_chi2_large_and_close() {
        // Normal (3, 0, 0) × (0, 3, 0) ∝ −z: facing down, toward the origin.
        let tris = quad(Vec3::new(0.0, 0.0, 0.1), Vec3::new(0.0, 3.0, 0.0), Vec3::new(3.0, 0.0, 0.0)).to_vec();
        let light = AreaLight::new(tris, white(), SurfaceUv::Barycentric, false).unwrap();
        check("area_light_large_close", &light, Vec3::ZERO);
    }

    /// Seen from behind, the light emits nothing and sampling never succeeds; `l` is front-only.
    #[test]
    fn back_faces_do_not_emit() {
        let tris = quad(Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.5, 0.0, 0.0), Vec3::new(0.0, 0.5, 0.0));
        let light = AreaLight::new(tris.to_vec(), Texture::value(2.0), SurfaceUv::Barycentric, false).unwrap();
        // The quad's normal is +z: the origin, below it, sees its back.
        assert!((0..100).all(|i| light.sample_li(Vec3::ZERO, Vec2::new(i as f32 / 100.0, 0.3)).is_none()));
        assert!(light.sample_li(Vec3::new(0.0, 0.0, 2.0), Vec2::splat(0.4)).is_some());
        let ctx = TextureContext::default();
        assert!(light.l(&ctx, Vec3::Z, Vec3::Z) == Rgb::splat(2.0) && light.l(&ctx, Vec3::Z, -Vec3::Z).is_black());
    }

    /// A two-sided light between the point and a one-sided-looking arrangement: one quad faces
    /// the origin, the other turns its back to it (and would never be sampled if front-only),
    /// so the direction density mixes a front and a back face.
    #[test]
    fn sample_li_chi2_two_sided_front_and_back() {
        // Normal +z (a × b): the origin below sees its back.
        let mut tris = quad(Vec3::new(0.3, 0.0, 1.0), Vec3::new(0.5, 0.0, 0.0), Vec3::new(0.0, 0.6, 0.0)).to_vec();
        // Normal toward −x, facing the origin, smaller and farther.
        tris.extend(quad(Vec3::new(2.0, 0.4, 0.5), Vec3::new(0.0, 0.0, 0.4), Vec3::new(0.0, 0.3, 0.0)));
        let light = AreaLight::new(tris, white(), SurfaceUv::Barycentric, true).unwrap();
        check("area_light_two_sided_front_and_back", &light, Vec3::ZERO);
    }

    /// Two large, tilted two-sided quads close to the point, one above it showing its back, one
    /// below showing its front, crossing each other: most of the sphere of directions, and
    /// directions where both faces overlap.
    #[test]
    fn sample_li_chi2_two_sided_around_the_point() {
        let tris = quad(Vec3::new(0.0, 0.0, 0.3), Vec3::new(2.0, 0.0, 0.0), Vec3::new(0.0, 2.0, -0.5)).to_vec();
        let mut below = quad(Vec3::new(0.0, 0.0, -0.4), Vec3::new(2.0, 0.0, 0.0), Vec3::new(0.0, 2.0, 0.5)).to_vec();
        below.extend(tris);
        let light = AreaLight::new(below, white(), SurfaceUv::Barycentric, true).unwrap();
        check("area_light_two_sided_around", &light, Vec3::ZERO);
    }

    /// Two-sided: both faces emit the same radiance, sampling succeeds from either side with
    /// the pdf of the mirrored configuration, and the power doubles.
    #[test]
    fn two_sided_emits_from_both_faces() {
        let tris = quad(Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.5, 0.0, 0.0), Vec3::new(0.0, 0.5, 0.0));
        let one = AreaLight::new(tris.to_vec(), Texture::value(2.0), SurfaceUv::Barycentric, false).unwrap();
        let two = AreaLight::new(tris.to_vec(), Texture::value(2.0), SurfaceUv::Barycentric, true).unwrap();
        assert!(two.is_two_sided() && !one.is_two_sided());
        let ctx = TextureContext::default();
        assert_eq!(two.l(&ctx, Vec3::Z, -Vec3::Z), Rgb::splat(2.0));
        assert_eq!(two.l(&ctx, Vec3::Z, Vec3::Z), Rgb::splat(2.0));
        assert!(two.l(&ctx, Vec3::Z, Vec3::X).is_black(), "edge-on");
        // From below (the back) and from the mirrored point above (the front): the same pdf.
        for i in 0..16 {
            let u = Vec2::new((i % 4) as f32 / 4.0 + 0.1, (i / 4) as f32 / 4.0 + 0.05);
            let below = two.sample_li(Vec3::ZERO, u).unwrap();
            let above = two.sample_li(Vec3::new(0.0, 0.0, 2.0), u).unwrap();
            assert!((below.pdf - above.pdf).abs() <= 1e-4 * above.pdf, "{} vs {}", below.pdf, above.pdf);
            assert_eq!(below.radiance, Rgb::splat(2.0));
            assert!((below.pdf - direction_pdf(&two, Vec3::ZERO, below.wi)).abs() <= 1e-3 * below.pdf);
            assert!(one.sample_li(Vec3::ZERO, u).is_none());
        }
        assert!((two.power() - 2.0 * one.power()).abs() < 1e-6 * two.power());
        assert!((one.power() - PI * 1.0 * 2.0).abs() < 1e-5, "π · area 1 · L 2: {}", one.power());
    }

    /// sample_li's pdf and radiance agree with pdf_li and l at the sampled point.
    #[test]
    fn sample_matches_pdf_li() {
        let tris = quad(Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.0, 0.5, 0.0), Vec3::new(0.5, 0.0, 0.0));
        let light = AreaLight::new(tris.to_vec(), white(), SurfaceUv::Barycentric, false).unwrap();
        for i in 0..64 {
            let u = Vec2::new((i % 8) as f32 / 8.0 + 0.01, (i / 8) as f32 / 8.0 + 0.02);
            let s = light.sample_li(Vec3::ZERO, u).unwrap();
            let pdf = direction_pdf(&light, Vec3::ZERO, s.wi);
            assert!((pdf - s.pdf).abs() <= 1e-3 * s.pdf, "{pdf} vs {}", s.pdf);
        }
    }
}
