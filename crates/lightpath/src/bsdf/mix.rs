//! Mitsuba 3's `blendbsdf` and `mask`: BSDFs made of nested materials.
//!
//! - **blend**: `f = (1 − w)·f₀ + w·f₁`, sampled by picking BSDF 1 when `uc ≤ w` (Mitsuba's
//!   order), with the mixture's f and pdf for non-delta samples (as Mitsuba 3.9.1 returns
//!   them) and the picked delta lobe's weight and probability scaled by the pick's
//!   probability otherwise. When a nested BSDF is stochastic (`coateddiffuse`, whose `eval`
//!   and `pdf` are estimates and whose sample density has no closed form) the mixture's
//!   `eval/pdf` would not be the weight of the sample, so non-delta samples then carry the
//!   picked BSDF's own weight `f_i/pdf_i` with the mixture pdf as their MIS density: the
//!   one-sample estimator of the mixture (E = Σ wᵢ ∫ fᵢ), which is what pbrt-v4's `mix`
//!   material computes by picking one material per shading point.
//! - **mask**: `f = opacity·f_nested`; sampling picks the nested material with probability
//!   `opacity` and otherwise a null interaction: `wi = −wo`, a delta transmission of weight 1
//!   and probability 1 − opacity. The path tracer treats it like any delta lobe, as Mitsuba's
//!   `path` integrator treats `BSDFFlags::Null` (part of its `Delta` flags): light found
//!   through it gets full weight, it counts as a bounce for `max_depth`, and shadow rays are
//!   blocked by masked surfaces whatever their opacity (Mitsuba's `ray_test` does not look at
//!   BSDFs), so light behind a cut-out arrives by BSDF sampling only. The null lobe carries
//!   `BsdfFlags::NULL` so that the path tracer can apply Mitsuba's rule for paths that only
//!   pass through masks (see `integrator::path`).
//!
//! Nested materials keep their own sidedness: a one-sided model is black from behind, a
//! `twosided` one evaluates its back BSDF with the local frame mirrored (z → −z, Mitsuba's
//! `twosided`). So blends and masks see both sides themselves.

use super::{Bsdf, BsdfFlags, BsdfSample, TransportMode};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::scene::MaterialDesc;
use crate::texture::TextureContext;

/// A nested material at one point: its front BSDF and, when `twosided`, its back one, both in
/// the local frame of the front.
#[derive(Clone, Debug)]
pub struct Sided {
    front: Bsdf,
    back: Option<Bsdf>,
}

fn mirror(w: Vec3, mirrored: bool) -> Vec3 {
    if mirrored {
        Vec3::new(w.x, w.y, -w.z)
    } else {
        w
    }
}

impl Sided {
    /// The material's BSDFs at `ctx` (normal and bump maps are not supported inside).
    pub fn new(m: &MaterialDesc, ctx: &TextureContext) -> Sided {
        debug_assert!(!m.front.is_perturbed() && !m.back.as_ref().is_some_and(|b| b.is_perturbed()));
        Sided { front: m.front.evaluate(ctx), back: m.back.as_ref().map(|b| b.evaluate(ctx)) }
    }

    /// See [`Bsdf::reorient_layers`]; the back's frame is the front's mirrored.
    pub(super) fn reorient_layers(&mut self, to_base: &dyn Fn(Vec3) -> Vec3) {
        self.front.reorient_layers(to_base);
        if let Some(back) = &mut self.back {
            back.reorient_layers(&|v| mirror(to_base(mirror(v, true)), true));
        }
    }

    /// The BSDF seen from `wo` and whether its frame is mirrored, as `Material` chooses it.
    fn side(&self, wo: Vec3) -> Option<(&Bsdf, bool)> {
        if wo.z > 0.0 || (self.back.is_none() && self.front.handles_both_sides()) {
            Some((&self.front, false))
        } else if wo.z < 0.0 {
            self.back.as_ref().map(|b| (b, true))
        } else {
            None
        }
    }

    fn eval(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        self.side(wo).map_or(Rgb::BLACK, |(b, m)| b.eval(mirror(wo, m), mirror(wi, m), mode))
    }

    fn pdf(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> f32 {
        self.side(wo).map_or(0.0, |(b, m)| b.pdf(mirror(wo, m), mirror(wi, m), mode))
    }

    fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        let (b, m) = self.side(wo)?;
        let s = b.sample(mirror(wo, m), uc, u, mode)?;
        Some(BsdfSample { wi: mirror(s.wi, m), ..s })
    }

    fn flags(&self) -> BsdfFlags {
        self.back.as_ref().map_or(self.front.flags(), |b| self.front.flags() | b.flags())
    }

    fn is_stochastic(&self) -> bool {
        self.front.is_stochastic() || self.back.as_ref().is_some_and(Bsdf::is_stochastic)
    }
}

/// Mitsuba's `blendbsdf` at one point.
#[derive(Clone, Debug)]
pub struct Blend {
    weight: f32,
    bsdfs: Box<[Sided; 2]>,
}

impl Blend {
    /// See [`Bsdf::reorient_layers`].
    pub(super) fn reorient_layers(&mut self, to_base: &dyn Fn(Vec3) -> Vec3) {
        self.bsdfs.iter_mut().for_each(|b| b.reorient_layers(to_base));
    }

    /// `(1 − weight)·bsdfs[0] + weight·bsdfs[1]`, the weight clamped to [0, 1] as in Mitsuba.
    pub fn new(weight: f32, bsdfs: [Sided; 2]) -> Blend {
        Blend { weight: weight.clamp(0.0, 1.0), bsdfs: Box::new(bsdfs) }
    }

    /// The mixture f, without the cosine.
    pub fn eval(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        let [a, b] = &*self.bsdfs;
        a.eval(wo, wi, mode) * (1.0 - self.weight) + b.eval(wo, wi, mode) * self.weight
    }

    /// The mixture pdf.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> f32 {
        let [a, b] = &*self.bsdfs;
        a.pdf(wo, wi, mode) * (1.0 - self.weight) + b.pdf(wo, wi, mode) * self.weight
    }

    /// Samples one of the two by `uc` (rescaled for the nested BSDF's own lobe choice).
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        let w = self.weight;
        let (s, pick) = if uc > w || w == 0.0 {
            (self.bsdfs[0].sample(wo, (uc - w) / (1.0 - w), u, mode)?, 1.0 - w)
        } else {
            (self.bsdfs[1].sample(wo, uc / w, u, mode)?, w)
        };
        if s.is_specular() {
            return Some(BsdfSample { f: s.f * pick, pdf: s.pdf * pick, ..s });
        }
        let pdf = self.pdf(wo, s.wi, mode);
        if self.is_stochastic() {
            let weight = s.f / s.pdf;
            return (pdf > 0.0 && weight.is_finite()).then(|| BsdfSample { f: weight * pdf, pdf, ..s });
        }
        (pdf > 0.0).then(|| BsdfSample { f: self.eval(wo, s.wi, mode), pdf, ..s })
    }

    /// The lobes of both.
    pub fn flags(&self) -> BsdfFlags {
        self.bsdfs[0].flags() | self.bsdfs[1].flags()
    }

    /// True when either nested BSDF is stochastic.
    pub fn is_stochastic(&self) -> bool {
        self.bsdfs.iter().any(Sided::is_stochastic)
    }
}

/// Mitsuba's `mask` at one point.
#[derive(Clone, Debug)]
pub struct Mask {
    opacity: f32,
    material: Box<Sided>,
}

impl Mask {
    /// See [`Bsdf::reorient_layers`].
    pub(super) fn reorient_layers(&mut self, to_base: &dyn Fn(Vec3) -> Vec3) {
        self.material.reorient_layers(to_base);
    }

    /// The material with probability `opacity` (clamped to [0, 1], as in Mitsuba), else a
    /// pass-through.
    pub fn new(opacity: f32, material: Sided) -> Mask {
        Mask { opacity: opacity.clamp(0.0, 1.0), material: Box::new(material) }
    }

    /// opacity·f of the material (the null lobe is a delta).
    pub fn eval(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        self.material.eval(wo, wi, mode) * self.opacity
    }

    /// opacity·pdf of the material.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> f32 {
        self.material.pdf(wo, wi, mode) * self.opacity
    }

    /// The material's sample with probability `opacity`, else the pass-through `−wo`.
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        let o = self.opacity;
        if uc < o {
            let s = self.material.sample(wo, uc / o, u, mode)?;
            return Some(BsdfSample { f: s.f * o, pdf: s.pdf * o, ..s });
        }
        (wo.z != 0.0).then(|| BsdfSample {
            wi: -wo,
            f: Rgb::splat((1.0 - o) / wo.z.abs()),
            pdf: 1.0 - o,
            flags: BsdfFlags::TRANSMISSION | BsdfFlags::SPECULAR | BsdfFlags::NULL,
            eta: 1.0,
        })
    }

    /// The probability of the pass-through, 1 − opacity.
    pub fn null_transmission(&self) -> f32 {
        1.0 - self.opacity
    }

    /// The material's lobes and the null (delta transmission) one.
    pub fn flags(&self) -> BsdfFlags {
        self.material.flags() | BsdfFlags::TRANSMISSION | BsdfFlags::SPECULAR | BsdfFlags::NULL
    }

    /// True when the masked material is stochastic.
    pub fn is_stochastic(&self) -> bool {
        self.material.is_stochastic()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::microfacet::{Masking, MicrofacetKind};
    use crate::bsdf::testutil::{assert_sample_matches_pdf, check_consistency_both_sides, grazing_wos};
    use crate::bsdf::{ConductorDesc, RoughConductorDesc, RoughDielectricDesc};
    use crate::scene::BsdfDesc;
    use crate::texture::Texture;

    const R: TransportMode = TransportMode::Radiance;
    /// χ² tests in this module (Šidák family).
    const FAMILY: usize = 4;

    fn dir(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3::new(x, y, z).normalize()
    }

    fn diffuse(c: Rgb) -> BsdfDesc {
        BsdfDesc::Diffuse { reflectance: Texture::Constant(c) }
    }

    /// Mitsuba's `material = none`: η = 0, k = 1, a perfect mirror.
    fn rough_mirror(alpha: f32) -> BsdfDesc {
        BsdfDesc::RoughConductor(RoughConductorDesc {
            distribution: MicrofacetKind::Ggx,
            alpha_u: Texture::value(alpha),
            alpha_v: Texture::value(alpha),
            eta: Texture::value(0.0),
            k: Texture::value(1.0),
            specular_reflectance: Texture::value(1.0),
            masking: Masking::Separable,
        })
    }

    fn sided(m: MaterialDesc) -> Sided {
        Sided::new(&m, &TextureContext::default())
    }

    /// 0.7·diffuse (0.3, 0.5, 0.7) + 0.3·rough mirror (GGX 0.2), one-sided.
    fn blend() -> Blend {
        Blend::new(
            0.3,
            [
                sided(MaterialDesc::one_sided(diffuse(Rgb::new(0.3, 0.5, 0.7)))),
                sided(MaterialDesc::one_sided(rough_mirror(0.2))),
            ],
        )
    }

    /// A two-sided white-ish diffuse of opacity 0.4.
    fn mask() -> Mask {
        Mask::new(0.4, sided(MaterialDesc::two_sided(diffuse(Rgb::splat(0.6)))))
    }

    #[test]
    fn sampling_chi2() {
        let (b, m) = (blend(), mask());
        let wos = grazing_wos();
        let flip = |w: Vec3| Vec3::new(w.x, w.y, -w.z);
        let cases: [(&str, &dyn Fn(Vec3, f32, Vec2) -> Option<BsdfSample>, &dyn Fn(Vec3, Vec3) -> f32, Vec3); FAMILY] = [
            ("blend_0", &|wo, uc, u| b.sample(wo, uc, u, R), &|wo, wi| b.pdf(wo, wi, R), wos[1]),
            ("blend_1", &|wo, uc, u| b.sample(wo, uc, u, R), &|wo, wi| b.pdf(wo, wi, R), wos[3]),
            ("mask_0", &|wo, uc, u| m.sample(wo, uc, u, R), &|wo, wi| m.pdf(wo, wi, R), wos[1]),
            ("mask_1", &|wo, uc, u| m.sample(wo, uc, u, R), &|wo, wi| m.pdf(wo, wi, R), flip(wos[2])),
        ];
        for (name, sample, pdf, wo) in cases {
            assert_sample_matches_pdf(name, FAMILY, wo, sample, pdf);
        }
    }

    /// Including delta lobes (a smooth mirror in the blend, the mask's null lobe) and nested
    /// models that see both sides (a rough dielectric).
    #[test]
    fn consistency() {
        let mirror = BsdfDesc::Conductor(ConductorDesc {
            eta: Texture::value(0.0),
            k: Texture::value(1.0),
            specular_reflectance: Texture::value(1.0),
        });
        let glass = BsdfDesc::RoughDielectric(RoughDielectricDesc::default());
        let b = Blend::new(
            0.6,
            [sided(MaterialDesc::one_sided(mirror)), sided(MaterialDesc::two_sided(diffuse(Rgb::splat(0.8))))],
        );
        let m = Mask::new(0.7, sided(MaterialDesc::one_sided(glass)));
        check_consistency_both_sides(
            |wo, uc, u| b.sample(wo, uc, u, R),
            |wo, wi| b.eval(wo, wi, R),
            |wo, wi| b.pdf(wo, wi, R),
        );
        check_consistency_both_sides(
            |wo, uc, u| m.sample(wo, uc, u, R),
            |wo, wi| m.eval(wo, wi, R),
            |wo, wi| m.pdf(wo, wi, R),
        );
        // The mirror's delta sample: picked with probability 1 − 0.6, weight 1 unchanged.
        let wo = dir(0.3, 0.2, 0.9);
        let s = b.sample(wo, 0.9, Vec2::new(0.3, 0.3), R).unwrap();
        assert!(s.is_specular() && (s.pdf - 0.4).abs() < 1e-6);
        assert!((s.f.r * s.wi.z / s.pdf - 1.0).abs() < 1e-5, "{s:?}");
    }

    /// The null lobe passes `wo` straight through with weight 1 and probability 1 − opacity,
    /// from either side, also where the masked material is one-sided and black.
    #[test]
    fn null_lobe_passes_through() {
        let one_sided = Mask::new(0.25, sided(MaterialDesc::one_sided(diffuse(Rgb::splat(0.5)))));
        for wo in [dir(0.3, 0.2, 0.9), dir(0.3, 0.2, -0.9)] {
            let s = one_sided.sample(wo, 0.6, Vec2::new(0.3, 0.3), R).unwrap();
            assert!(s.is_specular() && s.flags.is_transmission() && s.flags.is_null() && s.wi == -wo && s.eta == 1.0);
            assert!((s.pdf - 0.75).abs() < 1e-6 && (s.f.r * s.wi.z.abs() / s.pdf - 1.0).abs() < 1e-6);
        }
        let behind = dir(0.3, 0.2, -0.9);
        assert!(one_sided.sample(behind, 0.1, Vec2::new(0.3, 0.3), R).is_none());
        assert!(one_sided.eval(behind, dir(0.1, 0.0, -0.5), R).is_black());
        assert!(!one_sided.eval(-behind, dir(0.1, 0.0, 0.5), R).is_black());
    }

    /// f (divided by |cos θi|) and pdf of Mitsuba 3.9.1's `blendbsdf` and `mask` (scalar_rgb)
    /// for `blend()` and `mask()`, from `bsdf.eval`/`bsdf.pdf` with `si.wi` = wo and the
    /// direction argument = wi in the local frame: reflection from the front (two pairs), from
    /// behind, and through the surface.
    #[test]
    fn matches_mitsuba() {
        let pairs = [
            (dir(0.3, 0.1, 0.8), dir(-0.2, 0.3, 0.9)),
            (dir(0.3, 0.1, 0.8), dir(-0.3, -0.1, 0.8)),
            (dir(0.3, 0.1, -0.8), dir(-0.2, 0.1, -0.9)),
            (dir(0.3, 0.1, 0.8), dir(-0.2, -0.1, -0.9)),
        ];
        let blend_expected = [
            ([0.194533, 0.239096, 0.28366], 0.325556),
            ([0.754783, 0.799346, 0.84391], 0.847983),
            ([0.0; 3], 0.0),
            ([0.0; 3], 0.0),
        ];
        let mask_expected =
            [([0.0763944; 3], 0.118192), ([0.0763944; 3], 0.118409), ([0.0763944; 3], 0.123567), ([0.0; 3], 0.0)];
        let close = |a: f32, b: f32| (a - b).abs() <= 2e-4 * b.abs() + 1e-7;
        let (b, m) = (blend(), mask());
        for (i, (wo, wi)) in pairs.into_iter().enumerate() {
            for (name, (f, p), ours, pdf) in [
                ("blend", blend_expected[i], b.eval(wo, wi, R), b.pdf(wo, wi, R)),
                ("mask", mask_expected[i], m.eval(wo, wi, R), m.pdf(wo, wi, R)),
            ] {
                assert!((0..3).all(|c| close(ours[c], f[c])) && close(pdf, p), "{name} {wo} {wi}: {ours:?} {pdf}");
            }
        }
    }
}
