//! Normal and bump mapping (Mitsuba 3's `normalmap` and `bumpmap` BSDF adapters): the nested
//! BSDF is evaluated in a perturbed shading frame.
//!
//! Mitsuba 3.9.1's conventions (`src/bsdfs/perturbed_bsdf.h`), followed here:
//! - the unperturbed frame is the shading normal n with s = ∂p/∂u made orthogonal to n
//!   (Gram–Schmidt) and t = n × s, so a normal map's red and green channels tilt the normal
//!   toward +∂p/∂u and toward n × ∂p/∂u;
//! - `normalmap`: n′ = normalize(2·rgb − 1) in that frame;
//! - `bumpmap` (Blinn 1978, "Simulation of Wrinkled Surfaces"): the surface displaced by
//!   h = scale·texture along n has ∂p′/∂u = ∂p/∂u + (∂h/∂u − n·∂p/∂u)·n (and likewise for v,
//!   Mitsuba's form, which also removes the tangents' normal components), n′ = normalize(∂p′/∂u
//!   × ∂p′/∂v), flipped to the side of the geometric normal;
//! - `flip_invalid_normals` (on by default since Mitsuba 3.7.1; Schüssler et al. 2017,
//!   "Microfacet-based Normal Mapping for Robust Monte Carlo Path Tracing"): where `wo` sees
//!   the perturbed normal from the other side than the unperturbed one, the perturbation is
//!   mirrored in the tangent plane, (x, y, z) → (−x, −y, z), so near silhouettes the camera
//!   still sees the front of the perturbed surface instead of black;
//! - the perturbed frame's tangent is the unperturbed s made orthogonal to n′;
//! - a direction toward the light (`wi`) contributes only when it lies on the same side of both
//!   the unperturbed and the perturbed normal ([`SurfaceBsdf`] keeps the unperturbed one);
//!   the camera-side `wo` is judged by the nested BSDF in the perturbed frame;
//! - `use_shadowing_function` (also on by default since 3.7.1; Conty Estevez, Lecocq and
//!   Stein 2019, "A Microfacet-Based Shadowing Function to Solve the Bump Terminator
//!   Problem", Ray Tracing Gems ch. 12): f is multiplied by
//!   G = 2 / (1 + √(1 + α²·tan²θi)), α² = min(tan²θ′ / 8, 1), with θi the angle of `wi` to the
//!   unperturbed normal and θ′ that of n′; the pdf is unchanged (the factor is part of f).
//!   Mitsuba's `flip_invalid_normals` and `use_shadowing_function` parameters themselves are
//!   not read: both are always on.
//!
//! Behind a `twosided` surface Mitsuba mirrors the local frame (z → −z); the perturbation,
//! given in the front's local coordinates, is mirrored with it.

use super::{Bsdf, SurfaceBsdf};
use crate::math::{Frame, Vec3};
use crate::scene::BsdfDesc;
use crate::texture::TextureContext;

impl BsdfDesc {
    /// The BSDF that normal and bump maps wrap (the model itself for other descriptions).
    pub fn unperturbed(&self) -> &BsdfDesc {
        match self {
            BsdfDesc::NormalMap { bsdf, .. } | BsdfDesc::BumpMap { bsdf, .. } => bsdf.unperturbed(),
            other => other,
        }
    }
    /// True for a normal- or bump-mapped description.
    pub fn is_perturbed(&self) -> bool {
        matches!(self, BsdfDesc::NormalMap { .. } | BsdfDesc::BumpMap { .. })
    }
}

/// `v` made orthogonal to the unit vector `n` and normalised, or `None` when `v` is (nearly)
/// parallel to `n` or not finite.
fn orthogonalize(v: Vec3, n: Vec3) -> Option<Vec3> {
    let w = v - n * n.dot(v);
    let l2 = w.length_squared();
    (l2 > 1e-12 * v.length_squared().max(f32::MIN_POSITIVE) && l2.is_finite()).then(|| w * (1.0 / l2.sqrt()))
}

/// Mitsuba's shading frame at a point with unit normal `n` and tangent `dpdu`: s is `dpdu`
/// made orthogonal to `n`, t = n × s. When `dpdu` is parallel to `n` or zero, any frame
/// around `n`.
pub fn tangent_frame(n: Vec3, dpdu: Vec3) -> Frame {
    match orthogonalize(dpdu, n) {
        Some(s) => Frame { s, t: n.cross(s), n },
        None => Frame::from_z(n),
    }
}

/// The unperturbed shading frame around the unit normal `n` at `ctx`: with vertex tangents
/// (glTF's), s is the tangent made orthogonal to `n` and t = w·(n × s), the bitangent the
/// glTF spec defines (w = −1 where the texture is mirrored); otherwise Mitsuba's
/// [`tangent_frame`] of ∂p/∂u. A left-handed frame (w = −1) is still orthonormal, so local
/// coordinates map to world ones as for any other.
pub fn shading_frame(n: Vec3, ctx: &TextureContext) -> Frame {
    match ctx.tangent {
        Some(tangent) => match orthogonalize(tangent.truncate(), n) {
            Some(s) => Frame { s, t: n.cross(s) * tangent.w.signum(), n },
            None => tangent_frame(n, ctx.dpdu),
        },
        None => tangent_frame(n, ctx.dpdu),
    }
}

/// The frame with normal `n` (unit) whose tangent is `base.s` made orthogonal to `n`, else
/// `base.t` (Mitsuba's Gram–Schmidt of the local x axis, with local y as the fallback).
fn frame_around(n: Vec3, base: &Frame) -> Frame {
    match orthogonalize(base.s, n).or_else(|| orthogonalize(base.t, n)) {
        Some(s) => Frame { s, t: n.cross(s), n },
        None => Frame::from_z(n),
    }
}

/// Mitsuba's `flip_invalid_normals`: the perturbed normal `l` and the camera-side `wo`, both
/// in the local coordinates of the unperturbed frame, with the perturbation mirrored in the
/// tangent plane when `wo` is on different sides of the two normals.
fn flip_invalid(l: Vec3, wo: Vec3) -> Vec3 {
    if wo.z * wo.dot(l) <= 0.0 {
        Vec3::new(-l.x, -l.y, l.z)
    } else {
        l
    }
}

/// The shadowing term's roughness α² = min(tan²θ′ / 8, 1) for a perturbed normal at cosine
/// `cos` to the unperturbed one (Conty Estevez et al. 2019, eq. 4).
fn shadowing_alpha2(cos: f32) -> f32 {
    (0.125 * tan2(cos)).min(1.0)
}

/// tan²θ from cos θ.
fn tan2(cos: f32) -> f32 {
    (1.0 - cos * cos).max(0.0) / (cos * cos)
}

/// The unperturbed normal of a normal- or bump-mapped BSDF and what it decides: which light
/// directions count, and the terminator shadowing.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Unperturbed {
    /// The unperturbed shading normal of this side.
    pub n: Vec3,
    /// α² of the shadowing term.
    pub alpha2: f32,
}

impl Unperturbed {
    /// The shadowing term G = 2 / (1 + √(1 + α²·tan²θi)) for the light direction `wi`.
    pub fn shadowing(&self, wi: Vec3) -> f32 {
        2.0 / (1.0 + (1.0 + self.alpha2 * tan2(self.n.dot(wi))).sqrt())
    }
}

/// The perturbed normal of `desc` (a normal or bump map) in the local coordinates of the
/// front's unperturbed frame `front`; `None` for other models or a degenerate map value.
fn local_normal(desc: &BsdfDesc, front: &Frame, ctx: &TextureContext) -> Option<Vec3> {
    match desc {
        BsdfDesc::NormalMap { normalmap, .. } => {
            let c = normalmap.eval(ctx);
            let v = Vec3::new(2.0 * c.r - 1.0, 2.0 * c.g - 1.0, 2.0 * c.b - 1.0);
            let l = v.length();
            (l > 0.0 && l.is_finite()).then(|| v / l)
        }
        BsdfDesc::BumpMap { texture, scale, .. } => {
            let g = texture.eval_f32_grad(ctx) * *scale;
            let n = front.n;
            let dpdu = ctx.dpdu + n * (g.x - n.dot(ctx.dpdu));
            let dpdv = ctx.dpdv + n * (g.y - n.dot(ctx.dpdv));
            let mut np = dpdu.cross(dpdv).normalize_or_zero();
            if np == Vec3::ZERO || !np.is_finite() {
                return None;
            }
            if np.dot(ctx.n_geometric) < 0.0 {
                np = -np;
            }
            Some(front.to_local(np))
        }
        _ => None,
    }
}

/// The frame of one side of a perturbed material seen from `wo`: `front` is the front's
/// unperturbed tangent frame, `sign` −1 for the back (mirrored) side. Nested maps perturb the
/// result again.
pub(crate) fn perturbed_frame(desc: &BsdfDesc, front: &Frame, sign: f32, wo: Vec3, ctx: &TextureContext) -> Frame {
    let side = Frame { s: front.s, t: front.t, n: front.n * sign };
    let frame = match local_normal(desc, front, ctx) {
        Some(l) => {
            let l = flip_invalid(l, side.to_local(wo));
            frame_around(side.to_world(l).normalize(), &side)
        }
        None => side,
    };
    match desc {
        BsdfDesc::NormalMap { bsdf, .. } | BsdfDesc::BumpMap { bsdf, .. } if bsdf.is_perturbed() => {
            perturbed_frame(bsdf, &frame, 1.0, wo, ctx)
        }
        _ => frame,
    }
}

/// One side of a material of which some side is normal- or bump-mapped; `sign` is +1 for the
/// front, −1 for the back. `None` when a reflection-only BSDF sees `wo` from behind.
pub(crate) fn side_at(
    desc: &BsdfDesc,
    n_shading: Vec3,
    sign: f32,
    wo: Vec3,
    ctx: &TextureContext,
) -> Option<SurfaceBsdf> {
    let mut bsdf: Bsdf = desc.evaluate(ctx);
    // With nested maps the guard and the shadowing term use the outermost unperturbed normal
    // and the final perturbed one.
    let (frame, guard) = if desc.is_perturbed() {
        let front = shading_frame(n_shading, ctx);
        let frame = perturbed_frame(desc, &front, sign, wo, ctx);
        let side = Frame { s: front.s, t: front.t, n: front.n * sign };
        bsdf.reorient_layers(&|v| frame.to_local(side.to_world(v)));
        let n = n_shading * sign;
        (frame, Some(Unperturbed { n, alpha2: shadowing_alpha2(frame.n.dot(n)) }))
    } else {
        (Frame::from_z(n_shading * sign), None)
    };
    if !bsdf.handles_both_sides() && frame.n.dot(wo) <= 0.0 {
        return None;
    }
    Some(SurfaceBsdf::with_guard(frame, bsdf, guard))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::{Material, TransportMode};
    use crate::color::Rgb;
    use crate::math::Vec2;
    use crate::scene::MaterialDesc;
    use crate::texture::{BitmapTexture, FilterType, Texture, UvTransform, WrapMode};
    use std::sync::Arc;

    fn diffuse() -> Box<BsdfDesc> {
        Box::new(BsdfDesc::Diffuse { reflectance: Texture::value(0.5) })
    }

    /// A flat surface z = 0 with uv = (x, y).
    fn ctx(uv: Vec2) -> TextureContext {
        TextureContext { uv, dpdu: Vec3::X, dpdv: Vec3::Y, n_geometric: Vec3::Z, ..Default::default() }
    }

    fn normal_of(desc: BsdfDesc, c: &TextureContext) -> Vec3 {
        let m = Material::new(&MaterialDesc::one_sided(desc));
        m.at(Vec3::Z, Vec3::new(0.0, 0.3, 1.0).normalize(), c).unwrap().normal()
    }

    #[test]
    fn shading_frame_follows_dpdu() {
        let f = tangent_frame(Vec3::Z, Vec3::new(2.0, 0.0, 1.0));
        assert!((f.s - Vec3::X).length() < 1e-6 && (f.t - Vec3::Y).length() < 1e-6);
        let f = tangent_frame(Vec3::Z, Vec3::Z * 3.0);
        assert!(f.s.dot(Vec3::Z).abs() < 1e-6 && (f.s.cross(f.t) - Vec3::Z).length() < 1e-5);
    }

    #[test]
    fn flat_normal_map_leaves_the_frame_unchanged() {
        let nm = BsdfDesc::NormalMap { normalmap: Texture::Constant(Rgb::new(0.5, 0.5, 1.0)), bsdf: diffuse() };
        let n = normal_of(nm, &ctx(Vec2::ZERO));
        assert!((n - Vec3::Z).length() < 1e-6, "{n}");
    }

    #[test]
    fn tilted_normal_map_rotates_toward_dpdu() {
        // rgb (1, 0.5, 0.5) encodes (1, 0, 0)·… normalised with z: use (0.5+0.5·sin, 0.5, 0.5+0.5·cos).
        let a = 0.4f32;
        let c = Rgb::new(0.5 + 0.5 * a.sin(), 0.5, 0.5 + 0.5 * a.cos());
        let nm = BsdfDesc::NormalMap { normalmap: Texture::Constant(c), bsdf: diffuse() };
        // With ∂p/∂u = +Y on this surface, the red channel tilts the normal toward +Y.
        let cy = TextureContext { dpdu: Vec3::Y, dpdv: -Vec3::X, ..ctx(Vec2::ZERO) };
        let n = normal_of(nm.clone(), &cy);
        let want = Vec3::new(0.0, a.sin(), a.cos());
        assert!((n - want).length() < 1e-5, "{n} vs {want}");
        // The green channel tilts toward t = n × s.
        let c = Rgb::new(0.5, 0.5 + 0.5 * a.sin(), 0.5 + 0.5 * a.cos());
        let nm = BsdfDesc::NormalMap { normalmap: Texture::Constant(c), bsdf: diffuse() };
        let n = normal_of(nm, &ctx(Vec2::ZERO));
        let want = Vec3::new(0.0, a.sin(), a.cos());
        assert!((n - want).length() < 1e-5, "{n} vs {want}");
    }

    #[test]
    fn light_below_either_normal_is_black() {
        let a = 0.6f32;
        let c = Rgb::new(0.5 + 0.5 * a.sin(), 0.5, 0.5 + 0.5 * a.cos());
        let nm = BsdfDesc::NormalMap { normalmap: Texture::Constant(c), bsdf: diffuse() };
        let m = Material::new(&MaterialDesc::one_sided(nm));
        let wo = Vec3::new(0.2, 0.0, 1.0).normalize();
        let b = m.at(Vec3::Z, wo, &ctx(Vec2::ZERO)).unwrap();
        const R: TransportMode = TransportMode::Radiance;
        // Above the perturbed normal (tilted toward +x) but below the geometric one.
        let wi = Vec3::new(1.0, 0.0, -0.2).normalize();
        assert!(b.normal().dot(wi) > 0.0);
        assert!(b.eval(wo, wi, R).is_black() && b.pdf(wo, wi, R) == 0.0);
        // Above both.
        let wi = Vec3::new(0.5, 0.0, 1.0).normalize();
        assert!(!b.eval(wo, wi, R).is_black() && b.pdf(wo, wi, R) > 0.0);
        // Sampled directions never go below the unperturbed normal.
        for i in 0..200 {
            let u = Vec2::new((i as f32 + 0.5) / 200.0, ((i * 37) % 200) as f32 / 200.0);
            if let Some(s) = b.sample(wo, 0.5, u, R) {
                assert!(s.wi.z > 0.0);
            }
        }
    }

    /// Mitsuba 3.9.1's `normalmap` (defaults: `flip_invalid_normals`, `use_shadowing_function`)
    /// around `diffuse` of albedo 0.5 with the normal tilted 0.6 rad toward +x, as computed
    /// there (Mitsuba's `si.wi` is `wo` here): f·cos and pdf where `wo` is below the perturbed
    /// normal, which the flip turns from black into lit, and where it is above both; the
    /// shadowing term takes f·cos from 0.0760916 to 0.0757715 and from 0.0547561 to 0.0539779.
    #[test]
    fn matches_mitsuba_flip_and_shadowing() {
        const R: TransportMode = TransportMode::Radiance;
        let a = 0.6f32;
        let c = Rgb::new(0.5 + 0.5 * a.sin(), 0.5, 0.5 + 0.5 * a.cos());
        let nm = BsdfDesc::NormalMap { normalmap: Texture::Constant(c), bsdf: diffuse() };
        let m = Material::new(&MaterialDesc::one_sided(nm));
        for (wo, wi, f_cos, pdf) in [
            (Vec3::new(-1.0, 0.0, 0.3), Vec3::new(0.5, 0.2, 1.0), 0.0757715, 0.15218319),
            (Vec3::new(0.2, 0.1, 1.0), Vec3::new(-0.3, 0.4, 0.5), 0.0539779, 0.10951227),
        ] {
            let (wo, wi) = (wo.normalize(), wi.normalize());
            let b = m.at(Vec3::Z, wo, &ctx(Vec2::ZERO)).expect("the perturbed normal faces wo");
            let got = b.eval(wo, wi, R).g * wi.dot(b.normal()).abs();
            assert!((got - f_cos).abs() < 2e-6, "{wo}: f·cos {got} vs Mitsuba's {f_cos}");
            assert!((b.pdf(wo, wi, R) - pdf).abs() < 2e-6, "{wo}: pdf {} vs Mitsuba's {pdf}", b.pdf(wo, wi, R));
            // Sampling returns the same shadowed f and the unshadowed pdf that eval and pdf give.
            for i in 0..64 {
                let u = Vec2::new((i as f32 + 0.5) / 64.0, ((i * 23) % 64) as f32 / 64.0 + 0.004);
                let Some(s) = b.sample(wo, 0.5, u, R) else { continue };
                let (f, p) = (b.eval(wo, s.wi, R), b.pdf(wo, s.wi, R));
                assert!((s.f.g - f.g).abs() < 1e-5 * f.g.max(1.0) && (s.pdf - p).abs() < 1e-4 * p.max(1.0));
            }
        }
    }

    #[test]
    fn bump_ramp_tilts_by_the_analytic_angle() {
        // h(u, v) = scale · 0.5·u on a 2-texel ramp: ∂h/∂u = scale · 0.5.
        let tex =
            BitmapTexture::new(2, 1, 1, vec![0.25, 0.75], FilterType::Bilinear, WrapMode::Clamp, UvTransform::IDENTITY)
                .unwrap();
        // Between the texel centres (u ∈ [0.25, 0.75]) the bilinear ramp has slope 0.5/0.5 = 1.
        let scale = 0.7;
        let bm = BsdfDesc::BumpMap { texture: Texture::Bitmap(Arc::new(tex)), scale, bsdf: diffuse() };
        let n = normal_of(bm, &ctx(Vec2::new(0.5, 0.5)));
        // Surface (u, v, scale·h(u)): normal ∝ (−scale·h′, 0, 1), tilted by atan(scale·h′).
        let angle = n.dot(Vec3::Z).acos();
        assert!((angle - (scale * 1.0f32).atan()).abs() < 1e-5, "{angle}");
        assert!(n.x < 0.0 && n.y.abs() < 1e-6, "{n}");
    }

    #[test]
    fn back_of_twosided_mirrors_the_perturbation() {
        let a = 0.4f32;
        let c = Rgb::new(0.5 + 0.5 * a.sin(), 0.5, 0.5 + 0.5 * a.cos());
        let nm = BsdfDesc::NormalMap { normalmap: Texture::Constant(c), bsdf: diffuse() };
        let m = Material::new(&MaterialDesc::two_sided(nm));
        let n = m.at(Vec3::Z, Vec3::new(0.0, 0.1, -1.0).normalize(), &ctx(Vec2::ZERO)).unwrap().normal();
        let want = Vec3::new(a.sin(), 0.0, -a.cos());
        assert!((n - want).length() < 1e-5, "{n} vs {want}");
    }
}
