//! Materials: the textured BSDF description of each side of a surface, evaluated at a hit
//! into a [`Bsdf`] placed in world space ([`SurfaceBsdf`]).

use super::microfacet::Microfacet;
use super::normalmap::{shading_frame, side_at, Unperturbed};
use super::{
    Blend, Bsdf, BsdfFlags, BsdfSample, Conductor, ConductorFresnel, Diffuse, DiffuseTransmission, Mask, Measured,
    RoughConductor, Sided, TransportMode,
};
use crate::color::Rgb;
use crate::math::{Frame, Vec2, Vec3};
use crate::scene::{BsdfDesc, MaterialDesc};
use crate::spectrum::Dispersion;
use crate::texture::TextureContext;
use std::sync::Arc;

impl BsdfDesc {
    /// True for a mask, under normal or bump maps or not.
    pub fn is_mask(&self) -> bool {
        match self {
            BsdfDesc::Mask { .. } => true,
            BsdfDesc::NormalMap { bsdf, .. } | BsdfDesc::BumpMap { bsdf, .. } => bsdf.is_mask(),
            _ => false,
        }
    }

    /// True when the index of refraction of some part varies with wavelength, so that a path
    /// must fix its wavelength before evaluating it ([`crate::spectrum`]).
    pub fn disperses(&self) -> bool {
        let varies = |d: &Option<Arc<Dispersion>>| d.as_ref().is_some_and(|d| d.varies());
        match self {
            BsdfDesc::Dielectric(d) => varies(&d.dispersion),
            BsdfDesc::RoughDielectric(d) => varies(&d.dispersion),
            BsdfDesc::ThinDielectric(d) => varies(&d.dispersion),
            BsdfDesc::Principled(d) => varies(&d.dispersion),
            BsdfDesc::Coated(d) => varies(&d.dispersion),
            BsdfDesc::Blend { bsdfs, .. } => bsdfs.iter().any(MaterialDesc::disperses),
            BsdfDesc::Mask { material, .. } => material.disperses(),
            BsdfDesc::NormalMap { bsdf, .. } | BsdfDesc::BumpMap { bsdf, .. } => bsdf.disperses(),
            _ => false,
        }
    }

    /// The BSDF with its textured parameters evaluated at `ctx`.
    pub fn evaluate(&self, ctx: &TextureContext) -> Bsdf {
        match self {
            BsdfDesc::Diffuse { reflectance } => Bsdf::Diffuse(Diffuse::new(reflectance.eval(ctx))),
            BsdfDesc::Plastic(d) => Bsdf::Plastic(d.evaluate(ctx)),
            BsdfDesc::RoughPlastic(d) => Bsdf::RoughPlastic(d.evaluate(ctx)),
            BsdfDesc::PolarizedPlastic(d) => Bsdf::PolarizedPlastic(d.evaluate(ctx)),
            BsdfDesc::Principled(d) => Bsdf::Principled(d.evaluate(ctx)),
            BsdfDesc::PrincipledThin(d) => Bsdf::PrincipledThin(d.evaluate(ctx)),
            BsdfDesc::Conductor(d) => Bsdf::Conductor(Conductor::new(
                ConductorFresnel::Complex { eta: d.eta.eval(ctx), k: d.k.eval(ctx) },
                d.specular_reflectance.eval(ctx),
            )),
            BsdfDesc::RoughConductor(d) => Bsdf::RoughConductor(
                RoughConductor::new(
                    Microfacet::new(d.distribution, d.alpha_u.eval_f32(ctx), d.alpha_v.eval_f32(ctx)),
                    ConductorFresnel::Complex { eta: d.eta.eval(ctx), k: d.k.eval(ctx) },
                    d.specular_reflectance.eval(ctx),
                )
                .with_masking(d.masking),
            ),
            BsdfDesc::Dielectric(d) => Bsdf::Dielectric(d.evaluate(ctx)),
            BsdfDesc::RoughDielectric(d) => Bsdf::RoughDielectric(d.evaluate(ctx)),
            BsdfDesc::ThinDielectric(d) => Bsdf::ThinDielectric(d.evaluate(ctx)),
            BsdfDesc::DiffuseTransmission { reflectance, transmittance } => {
                // pbrt clamps both to [0, 1].
                let clamp01 = |c: Rgb| c.map(|v| v.clamp(0.0, 1.0));
                Bsdf::DiffuseTransmission(DiffuseTransmission::new(
                    clamp01(reflectance.eval(ctx)),
                    clamp01(transmittance.eval(ctx)),
                ))
            }
            BsdfDesc::Hair(d) => Bsdf::Hair(d.evaluate(ctx)),
            BsdfDesc::Measured(d) => Bsdf::Measured(Measured::new(d.clone())),
            BsdfDesc::Coated(d) => Bsdf::Coated(d.evaluate(ctx)),
            BsdfDesc::Blend { weight, bsdfs } => {
                Bsdf::Blend(Blend::new(weight.eval_f32(ctx), [Sided::new(&bsdfs[0], ctx), Sided::new(&bsdfs[1], ctx)]))
            }
            BsdfDesc::Mask { opacity, material } => {
                Bsdf::Mask(Mask::new(opacity.eval_f32(ctx), Sided::new(material, ctx)))
            }
            // The perturbed frame is built by `Material::at`; the model is the nested one.
            BsdfDesc::NormalMap { bsdf, .. } | BsdfDesc::BumpMap { bsdf, .. } => bsdf.evaluate(ctx),
        }
    }
}

/// A surface's BSDFs. Mitsuba semantics: reflection-only models are one-sided (black from
/// behind, the side being decided by `wo` against the shading normal) unless wrapped in
/// `twosided`, which gives the back a BSDF of its own, evaluated with the normal flipped.
/// Models that transmit light tell the sides apart themselves.
#[derive(Clone, Debug)]
pub struct Material {
    front: BsdfDesc,
    back: Option<BsdfDesc>,
}

impl Material {
    /// The material a description names.
    pub fn new(desc: &MaterialDesc) -> Material {
        Material { front: desc.front.clone(), back: desc.back.clone() }
    }

    /// True when a side is a mask ([`Bsdf::null_transmission`] may be positive).
    pub fn has_mask(&self) -> bool {
        self.front.is_mask() || self.back.as_ref().is_some_and(BsdfDesc::is_mask)
    }

    /// True when a side disperses light ([`BsdfDesc::disperses`]).
    pub fn disperses(&self) -> bool {
        self.front.disperses() || self.back.as_ref().is_some_and(BsdfDesc::disperses)
    }

    /// The BSDF seen from direction `wo` (world space, pointing away from the surface) at a
    /// point with shading normal `n_shading`; `None` when that side does not scatter.
    // Always inlined: with a second caller (shadow rays through masks) the inliner outlined
    // it, and the path loop then copied the BSDF it returns (BENCHMARKS.md).
    #[inline(always)]
    pub fn at(&self, n_shading: Vec3, wo: Vec3, ctx: &TextureContext) -> Option<SurfaceBsdf> {
        let cos = n_shading.dot(wo);
        if self.front.is_perturbed() || self.back.as_ref().is_some_and(BsdfDesc::is_perturbed) {
            return self.perturbed_at(n_shading, wo, ctx, cos);
        }
        // Each BSDF is evaluated only for the side `wo` sees, in place.
        match &self.back {
            None => {
                let front = self.front.evaluate(ctx);
                (cos > 0.0 || front.handles_both_sides()).then(|| SurfaceBsdf {
                    frame: shading_frame(n_shading, ctx),
                    bsdf: front,
                    guard: None,
                })
            }
            Some(_) if cos > 0.0 => {
                Some(SurfaceBsdf { frame: shading_frame(n_shading, ctx), bsdf: self.front.evaluate(ctx), guard: None })
            }
            Some(back) if cos < 0.0 => {
                Some(SurfaceBsdf { frame: shading_frame(-n_shading, ctx), bsdf: back.evaluate(ctx), guard: None })
            }
            Some(_) => None,
        }
    }

    /// [`at`](Self::at) for a material with a normal- or bump-mapped side (Mitsuba semantics,
    /// see the `normalmap` module): a one-sided mapped BSDF decides the side in its perturbed
    /// frame; `twosided` decides it by the unperturbed shading normal.
    fn perturbed_at(&self, n_shading: Vec3, wo: Vec3, ctx: &TextureContext, cos: f32) -> Option<SurfaceBsdf> {
        match &self.back {
            None => side_at(&self.front, n_shading, 1.0, wo, ctx),
            Some(_) if cos > 0.0 => side_at(&self.front, n_shading, 1.0, wo, ctx),
            Some(back) if cos < 0.0 => side_at(back, n_shading, -1.0, wo, ctx),
            Some(_) => None,
        }
    }
}

/// A BSDF placed at a hit: world-space directions in, world-space directions out.
#[derive(Clone, Debug)]
pub struct SurfaceBsdf {
    frame: Frame,
    bsdf: Bsdf,
    /// For normal- and bump-mapped BSDFs, the unperturbed normal: directions `wi` on opposite
    /// sides of it and of the perturbed normal do not scatter (Mitsuba's rule), and it sets the
    /// terminator shadowing.
    guard: Option<Unperturbed>,
}

impl SurfaceBsdf {
    /// A BSDF in `frame`, restricted by the unperturbed normal `guard` when given.
    pub(crate) fn with_guard(frame: Frame, bsdf: Bsdf, guard: Option<Unperturbed>) -> SurfaceBsdf {
        SurfaceBsdf { frame, bsdf, guard }
    }
    /// False when `wi` is on opposite sides of the unperturbed and the perturbed normal.
    fn guard_allows(&self, wi: Vec3) -> bool {
        self.guard.is_none_or(|g| g.n.dot(wi) * self.frame.n.dot(wi) > 0.0)
    }
    /// The terminator shadowing factor of f for light direction `wi` (1 without a map).
    fn shadowing(&self, wi: Vec3) -> f32 {
        self.guard.map_or(1.0, |g| g.shadowing(wi))
    }
    /// The shading normal of the local frame (+z).
    pub fn normal(&self) -> Vec3 {
        self.frame.n
    }
    /// f(wo, wi) without the cosine.
    pub fn eval(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        if !self.guard_allows(wi) {
            return Rgb::BLACK;
        }
        self.bsdf.eval(self.frame.to_local(wo), self.frame.to_local(wi), mode) * self.shadowing(wi)
    }
    /// Solid-angle pdf of sampling `wi`.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> f32 {
        if !self.guard_allows(wi) {
            return 0.0;
        }
        self.bsdf.pdf(self.frame.to_local(wo), self.frame.to_local(wi), mode)
    }
    /// Samples a world-space direction.
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        let s = self.bsdf.sample(self.frame.to_local(wo), uc, u, mode)?;
        let wi = self.frame.to_world(s.wi);
        self.guard_allows(wi).then(|| BsdfSample { wi, f: s.f * self.shadowing(wi), ..s })
    }
    /// The lobes of the BSDF.
    pub fn flags(&self) -> BsdfFlags {
        self.bsdf.flags()
    }
    /// The fraction a mask lets through unchanged ([`Bsdf::null_transmission`]).
    pub fn null_transmission(&self) -> f32 {
        self.bsdf.null_transmission()
    }
    /// Whether `sample` reads its lobe number ([`Bsdf::uses_lobe_number`]).
    pub fn uses_lobe_number(&self) -> bool {
        self.bsdf.uses_lobe_number()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::microfacet::{Masking, MicrofacetKind};
    use crate::bsdf::{ConductorDesc, RoughConductorDesc};
    use crate::texture::{two_colours as checker, Texture};

    /// A dispersive model, for a path with a wavelength, is the model of constant index η(λ);
    /// for a path without one, the model of its nominal index; and it says that it disperses,
    /// under a mask too.
    #[test]
    fn dispersive_models_take_the_index_at_the_paths_wavelength() {
        use crate::bsdf::{CoatedDesc, DielectricDesc, PrincipledDesc, RoughDielectricDesc, ThinDielectricDesc};
        let d = Some(Arc::new(Dispersion::from_points(&[(400.0, 1.7), (700.0, 1.4)]).unwrap()));
        let with = |eta: f32, dispersion: Option<Arc<Dispersion>>| {
            [
                BsdfDesc::Dielectric(DielectricDesc {
                    int_ior: eta,
                    dispersion: dispersion.clone(),
                    ..Default::default()
                }),
                BsdfDesc::RoughDielectric(RoughDielectricDesc {
                    int_ior: eta,
                    dispersion: dispersion.clone(),
                    ..Default::default()
                }),
                BsdfDesc::ThinDielectric(ThinDielectricDesc {
                    int_ior: eta,
                    dispersion: dispersion.clone(),
                    ..Default::default()
                }),
                BsdfDesc::Principled(PrincipledDesc {
                    eta,
                    dispersion: dispersion.clone(),
                    ..PrincipledDesc::mitsuba_default()
                }),
                BsdfDesc::Coated(CoatedDesc {
                    base: crate::bsdf::CoatedBase::Diffuse { reflectance: Texture::value(0.5) },
                    alpha_u: Texture::value(0.1),
                    alpha_v: Texture::value(0.1),
                    thickness: Texture::value(0.01),
                    eta,
                    dispersion,
                    albedo: Texture::value(0.0),
                    g: Texture::value(0.0),
                    max_depth: 10,
                    samples: 1,
                }),
            ]
        };
        let at = |wavelength| TextureContext { wavelength, ..TextureContext::default() };
        for ((dispersive, at_500), nominal) in with(1.5, d.clone()).iter().zip(with(1.6, None)).zip(with(1.5, None)) {
            let show = |b: &BsdfDesc, ctx: &TextureContext| format!("{:?}", b.evaluate(ctx));
            assert_eq!(show(dispersive, &at(Some(500.0))), show(&at_500, &at(None)));
            assert_eq!(show(dispersive, &at(None)), show(&nominal, &at(None)));
            assert!(dispersive.disperses() && !nominal.disperses());
            let masked = MaterialDesc::one_sided(BsdfDesc::Mask {
                opacity: crate::texture::Texture::value(0.5),
                material: Box::new(MaterialDesc::one_sided(dispersive.clone())),
            });
            assert!(masked.disperses());
        }
    }

    /// Textured η, k and roughness are looked up per hit: at each square the BSDF equals the
    /// one built from that square's constants.
    #[test]
    fn conductor_parameters_follow_their_textures() {
        let (eta0, eta1) = (Rgb::new(0.2, 0.9, 1.1), Rgb::new(1.5, 1.0, 0.5));
        let (k0, k1) = (Rgb::new(3.9, 2.4, 1.6), Rgb::new(2.0, 3.0, 4.0));
        let (wo, wi) = (Vec3::new(0.3, 0.1, 0.9).normalize(), Vec3::new(-0.2, 0.0, 0.95).normalize());
        let smooth = BsdfDesc::Conductor(ConductorDesc {
            eta: checker(eta0, eta1),
            k: checker(k0, k1),
            specular_reflectance: Texture::value(1.0),
        });
        let rough = BsdfDesc::RoughConductor(RoughConductorDesc {
            distribution: MicrofacetKind::Ggx,
            alpha_u: checker(Rgb::splat(0.1), Rgb::splat(0.5)),
            alpha_v: Texture::value(0.3),
            eta: checker(eta0, eta1),
            k: Texture::Constant(k0),
            specular_reflectance: Texture::value(1.0),
            masking: Masking::Separable,
        });
        // (A scalar lookup of a checkerboard shows the other square than a colour lookup, as in
        // Mitsuba; see `Checkerboard::eval_f32`.)
        for (uv, eta, k, alpha) in [(Vec2::new(0.25, 0.25), eta0, k0, 0.5), (Vec2::new(0.75, 0.25), eta1, k1, 0.1)] {
            let ctx = TextureContext::at_uv(uv);
            let fresnel = ConductorFresnel::Complex { eta, k };
            let s = smooth.evaluate(&ctx).sample(wo, 0.5, Vec2::splat(0.5), TransportMode::Radiance).unwrap();
            let expect =
                Conductor::new(fresnel, Rgb::splat(1.0)).sample(wo, 0.5, Vec2::splat(0.5), TransportMode::Radiance);
            assert_eq!(s.f, expect.unwrap().f);
            let fresnel = ConductorFresnel::Complex { eta, k: k0 };
            let expect =
                RoughConductor::new(Microfacet::new(MicrofacetKind::Ggx, alpha, 0.3), fresnel, Rgb::splat(1.0));
            assert_eq!(
                rough.evaluate(&ctx).eval(wo, wi, TransportMode::Radiance),
                expect.eval(wo, wi, TransportMode::Radiance)
            );
        }
        // The two squares differ.
        let at =
            |x: f32| rough.evaluate(&TextureContext::at_uv(Vec2::new(x, 0.25))).eval(wo, wi, TransportMode::Radiance);
        assert_ne!(at(0.25), at(0.75));
    }
}
