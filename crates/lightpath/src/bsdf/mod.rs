//! BSDFs in the local shading frame.
//!
//! Conventions (see ARCHITECTURE.md): `wo` points toward the previous path vertex (the camera
//! side), `wi` is the sampled direction toward the next vertex or the light; both point away
//! from the surface, are unit length and are given in the local frame where +z is the shading
//! normal. Reflection-only models see `wo.z > 0` (the material flips the frame for the back of
//! a two-sided surface); models that transmit ([`Bsdf::handles_both_sides`]) also get
//! `wo.z < 0`, meaning `wo` is on the inside. `eval` returns f(wo, wi) **without** the cosine;
//! pdfs are per unit solid angle. A delta lobe's `BsdfSample::pdf` is the probability of having
//! chosen it, and its `f` is the lobe's weight divided by |cos θi|, so that the integrator's
//! `f·|cos θi|/pdf` is the same expression for every lobe; `eval` and `pdf` are 0 for it.

mod coated;
mod conductor;
pub mod conductor_presets;
mod dielectric;
mod diffuse;
mod diffuse_transmission;
pub mod fresnel;
mod gltf_layers;
mod hair;
mod layer_interface;
mod material;
mod measured;
pub mod microfacet;
mod mix;
mod normalmap;
pub mod plastic;
mod polarized_plastic;
pub mod principled;
mod principled_thin;
mod rough_conductor;
pub mod rough_plastic;
#[cfg(test)]
mod testutil;
mod thin_film;

pub use coated::{Coated, CoatedBase, CoatedDesc};
pub use conductor::{Conductor, ConductorDesc, ConductorFresnel};
mod rough_dielectric;
mod thin_dielectric;

pub use dielectric::{lookup_ior, Dielectric, DielectricDesc, DEFAULT_EXT_IOR, DEFAULT_INT_IOR, NAMED_IORS};
pub use diffuse::Diffuse;
pub use diffuse_transmission::DiffuseTransmission;
pub use gltf_layers::prepare_sheen_table;
pub use hair::{Hair, HairAbsorption, HairDesc, HairFibre};
pub use material::{Material, SurfaceBsdf};
pub use measured::{Measured, MeasuredArray, MeasuredData, MeasuredTables};
pub use mix::{Blend, Mask, Sided};
pub use normalmap::{shading_frame, tangent_frame};
pub use plastic::{Plastic, PlasticDesc};
pub use polarized_plastic::{PolarizedPlastic, PolarizedPlasticDesc};
pub use principled::{GltfAnisotropy, Principled, PrincipledDesc};
pub use principled_thin::{PrincipledThin, PrincipledThinDesc};
pub use rough_conductor::{RoughConductor, RoughConductorDesc};
pub use rough_dielectric::{RoughDielectric, RoughDielectricDesc};
pub use rough_plastic::{RoughPlastic, RoughPlasticDesc};
pub use thin_dielectric::{ThinDielectric, ThinDielectricDesc};

use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use std::ops::BitOr;

/// Which quantity flows along the path: radiance (paths traced from the camera, the only
/// mode lightpath's integrators use) or importance (from the lights). Refraction scales
/// radiance by 1/η² but importance not, which keeps the BSDF adjoint consistent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransportMode {
    /// Camera paths carrying radiance.
    Radiance,
    /// Light paths carrying importance.
    Importance,
}

/// A set of lobe kinds: reflection or transmission, each diffuse, glossy or specular (delta).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BsdfFlags(u8);

impl BsdfFlags {
    /// No lobe.
    pub const NONE: BsdfFlags = BsdfFlags(0);
    /// Scatters into the hemisphere of `wo`.
    pub const REFLECTION: BsdfFlags = BsdfFlags(1);
    /// Scatters through the surface.
    pub const TRANSMISSION: BsdfFlags = BsdfFlags(2);
    /// A smooth, wide lobe.
    pub const DIFFUSE: BsdfFlags = BsdfFlags(4);
    /// A non-delta but peaked lobe.
    pub const GLOSSY: BsdfFlags = BsdfFlags(8);
    /// A Dirac delta lobe.
    pub const SPECULAR: BsdfFlags = BsdfFlags(16);
    /// A pass-through that continues the path unchanged (a mask's null lobe; also SPECULAR
    /// and TRANSMISSION), Mitsuba's `BSDFFlags::Null`.
    pub const NULL: BsdfFlags = BsdfFlags(32);

    /// True when every flag of `other` is set.
    pub fn contains(self, other: BsdfFlags) -> bool {
        self.0 & other.0 == other.0
    }
    /// True for a delta lobe.
    pub fn is_specular(self) -> bool {
        self.contains(BsdfFlags::SPECULAR)
    }
    /// True for a null (pass-through) lobe.
    pub fn is_null(self) -> bool {
        self.contains(BsdfFlags::NULL)
    }
    /// True for a transmission lobe.
    pub fn is_transmission(self) -> bool {
        self.contains(BsdfFlags::TRANSMISSION)
    }
    /// True when some lobe is not a delta (light sampling can help).
    pub fn has_non_specular(self) -> bool {
        self.0 & (BsdfFlags::DIFFUSE.0 | BsdfFlags::GLOSSY.0) != 0
    }
}

impl BitOr for BsdfFlags {
    type Output = BsdfFlags;
    fn bitor(self, o: BsdfFlags) -> BsdfFlags {
        BsdfFlags(self.0 | o.0)
    }
}

/// A sampled direction.
#[derive(Clone, Copy, Debug)]
pub struct BsdfSample {
    /// Sampled direction (local frame when returned by [`Bsdf`], world by [`SurfaceBsdf`]).
    pub wi: Vec3,
    /// f(wo, wi) without the cosine (for a delta lobe: its weight divided by |cos θi|).
    pub f: Rgb,
    /// Solid-angle pdf of `wi` (for a delta lobe: the probability of having chosen it).
    pub pdf: f32,
    /// The kind of lobe that was sampled.
    pub flags: BsdfFlags,
    /// Relative index of refraction η_t/η_i across the surface for transmission, 1 otherwise.
    pub eta: f32,
}

impl BsdfSample {
    /// True when a delta lobe was sampled: no MIS, light sampling could not have found `wi`.
    pub fn is_specular(&self) -> bool {
        self.flags.is_specular()
    }
}

/// The closed set of BSDF models, with their parameters evaluated at a surface point.
#[derive(Clone, Debug)]
pub enum Bsdf {
    /// Lambertian reflection.
    Diffuse(Diffuse),
    /// Diffuse base under a smooth dielectric coating (Mitsuba `plastic`).
    Plastic(Plastic),
    /// Diffuse base under a rough dielectric coating (Mitsuba `roughplastic`).
    RoughPlastic(RoughPlastic),
    /// A rough specular reflection beside a Fresnel-weighted diffuse term (Mitsuba
    /// `pplastic`).
    PolarizedPlastic(PolarizedPlastic),
    /// The Disney principled BSDF (Mitsuba `principled`, with specular transmission).
    Principled(Principled),
    /// The thin-sheet Disney BSDF (Mitsuba `principledthin`).
    PrincipledThin(PrincipledThin),
    /// A smooth metal: a Fresnel-weighted mirror.
    Conductor(Conductor),
    /// A rough metal: Cook–Torrance microfacet reflection.
    RoughConductor(RoughConductor),
    /// A smooth dielectric interface.
    Dielectric(Dielectric),
    /// A rough dielectric interface.
    RoughDielectric(RoughDielectric),
    /// A thin dielectric slab.
    ThinDielectric(ThinDielectric),
    /// Lambertian reflection and transmission (pbrt-v4 `diffusetransmission`).
    DiffuseTransmission(DiffuseTransmission),
    /// A hair fibre (Chiang et al. 2016: pbrt-v4 `hair`, Mitsuba `hair`).
    Hair(Hair),
    /// Measured reflectance (Dupuy & Jakob 2018: pbrt-v4 and Mitsuba `measured`).
    Measured(Measured),
    /// A diffuse or metal base under a dielectric coat, evaluated by random walks (pbrt-v4
    /// `coateddiffuse`, `coatedconductor`).
    Coated(Coated),
    /// A weighted mixture of two materials (Mitsuba `blendbsdf`).
    Blend(Blend),
    /// A material or a pass-through (Mitsuba `mask`).
    Mask(Mask),
}

impl Bsdf {
    /// Re-expresses vectors a model holds in the local coordinates of the unperturbed shading
    /// frame (glTF's coat normal) after a normal or bump map moved the frame: `to_base` maps
    /// those coordinates to the perturbed frame's.
    pub(crate) fn reorient_layers(&mut self, to_base: &dyn Fn(Vec3) -> Vec3) {
        match self {
            Bsdf::Principled(b) => b.reorient_layers(to_base),
            Bsdf::Blend(b) => b.reorient_layers(to_base),
            Bsdf::Mask(b) => b.reorient_layers(to_base),
            _ => {}
        }
    }

    /// f(wo, wi), without the cosine. Zero for delta lobes.
    pub fn eval(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        match self {
            Bsdf::Diffuse(b) => b.eval(wo, wi, mode),
            Bsdf::Plastic(b) => b.eval(wo, wi, mode),
            Bsdf::RoughPlastic(b) => b.eval(wo, wi, mode),
            Bsdf::PolarizedPlastic(b) => b.eval(wo, wi),
            Bsdf::Principled(b) => b.eval(wo, wi, mode),
            Bsdf::PrincipledThin(b) => b.eval(wo, wi, mode),
            Bsdf::Conductor(b) => b.eval(wo, wi, mode),
            Bsdf::RoughConductor(b) => b.eval(wo, wi, mode),
            Bsdf::Dielectric(b) => b.eval(wo, wi, mode),
            Bsdf::RoughDielectric(b) => b.eval(wo, wi, mode),
            Bsdf::ThinDielectric(b) => b.eval(wo, wi, mode),
            Bsdf::DiffuseTransmission(b) => b.eval(wo, wi, mode),
            Bsdf::Hair(b) => b.eval(wo, wi, mode),
            Bsdf::Measured(b) => b.eval(wo, wi),
            Bsdf::Coated(b) => b.eval(wo, wi, mode),
            Bsdf::Blend(b) => b.eval(wo, wi, mode),
            Bsdf::Mask(b) => b.eval(wo, wi, mode),
        }
    }
    /// Samples `wi` given `wo`; `uc` picks a lobe, `u` the direction within it.
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        match self {
            Bsdf::Diffuse(b) => b.sample(wo, uc, u, mode),
            Bsdf::Plastic(b) => b.sample(wo, uc, u, mode),
            Bsdf::RoughPlastic(b) => b.sample(wo, uc, u, mode),
            Bsdf::PolarizedPlastic(b) => b.sample(wo, uc, u),
            Bsdf::Principled(b) => b.sample(wo, uc, u, mode),
            Bsdf::PrincipledThin(b) => b.sample(wo, uc, u, mode),
            Bsdf::Conductor(b) => b.sample(wo, uc, u, mode),
            Bsdf::RoughConductor(b) => b.sample(wo, uc, u, mode),
            Bsdf::Dielectric(b) => b.sample(wo, uc, u, mode),
            Bsdf::RoughDielectric(b) => b.sample(wo, uc, u, mode),
            Bsdf::ThinDielectric(b) => b.sample(wo, uc, u, mode),
            Bsdf::DiffuseTransmission(b) => b.sample(wo, uc, u, mode),
            Bsdf::Hair(b) => b.sample(wo, uc, u, mode),
            Bsdf::Measured(b) => b.sample(wo, u),
            Bsdf::Coated(b) => b.sample(wo, uc, u, mode),
            Bsdf::Blend(b) => b.sample(wo, uc, u, mode),
            Bsdf::Mask(b) => b.sample(wo, uc, u, mode),
        }
    }
    /// Solid-angle pdf with which `sample` returns `wi`. Zero for delta lobes.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> f32 {
        match self {
            Bsdf::Diffuse(b) => b.pdf(wo, wi, mode),
            Bsdf::Plastic(b) => b.pdf(wo, wi, mode),
            Bsdf::RoughPlastic(b) => b.pdf(wo, wi, mode),
            Bsdf::PolarizedPlastic(b) => b.pdf(wo, wi),
            Bsdf::Principled(b) => b.pdf(wo, wi, mode),
            Bsdf::PrincipledThin(b) => b.pdf(wo, wi, mode),
            Bsdf::Conductor(b) => b.pdf(wo, wi, mode),
            Bsdf::RoughConductor(b) => b.pdf(wo, wi, mode),
            Bsdf::Dielectric(b) => b.pdf(wo, wi, mode),
            Bsdf::RoughDielectric(b) => b.pdf(wo, wi, mode),
            Bsdf::ThinDielectric(b) => b.pdf(wo, wi, mode),
            Bsdf::DiffuseTransmission(b) => b.pdf(wo, wi, mode),
            Bsdf::Hair(b) => b.pdf(wo, wi, mode),
            Bsdf::Measured(b) => b.pdf(wo, wi),
            Bsdf::Coated(b) => b.pdf(wo, wi, mode),
            Bsdf::Blend(b) => b.pdf(wo, wi, mode),
            Bsdf::Mask(b) => b.pdf(wo, wi, mode),
        }
    }
    /// The lobes this BSDF has.
    pub fn flags(&self) -> BsdfFlags {
        match self {
            Bsdf::Diffuse(_) => BsdfFlags::REFLECTION | BsdfFlags::DIFFUSE,
            Bsdf::Plastic(b) => b.flags(),
            Bsdf::RoughPlastic(b) => b.flags(),
            Bsdf::PolarizedPlastic(b) => b.flags(),
            Bsdf::Principled(b) => b.flags(),
            Bsdf::PrincipledThin(b) => b.flags(),
            Bsdf::Conductor(_) => BsdfFlags::REFLECTION | BsdfFlags::SPECULAR,
            Bsdf::RoughConductor(_) => BsdfFlags::REFLECTION | BsdfFlags::GLOSSY,
            Bsdf::Dielectric(_) | Bsdf::ThinDielectric(_) => {
                BsdfFlags::REFLECTION | BsdfFlags::TRANSMISSION | BsdfFlags::SPECULAR
            }
            Bsdf::RoughDielectric(_) => BsdfFlags::REFLECTION | BsdfFlags::TRANSMISSION | BsdfFlags::GLOSSY,
            Bsdf::DiffuseTransmission(b) => b.flags(),
            Bsdf::Hair(b) => b.flags(),
            Bsdf::Measured(b) => b.flags(),
            Bsdf::Coated(b) => b.flags(),
            Bsdf::Blend(b) => b.flags(),
            Bsdf::Mask(b) => b.flags(),
        }
    }
    /// The fraction of light a mask lets through unchanged (Mitsuba's null transmission):
    /// 1 − opacity; 0 for every other model, whose null lobes (a mask inside a blend) the
    /// path tracer follows as specular vertices.
    pub fn null_transmission(&self) -> f32 {
        match self {
            Bsdf::Mask(b) => b.null_transmission(),
            _ => 0.0,
        }
    }
    /// False for the single-lobe models, whose `sample` ignores its lobe number `uc`, so that
    /// the path tracer need not draw it (a test holds them to it); true for the rest.
    pub fn uses_lobe_number(&self) -> bool {
        !matches!(self, Bsdf::Diffuse(_) | Bsdf::Conductor(_) | Bsdf::RoughConductor(_) | Bsdf::Measured(_))
    }
    /// True for models that tell the two sides apart themselves (dielectrics: `wo.z < 0` is
    /// inside; blends and masks, whose nested materials keep their own sidedness), which the
    /// material must not flip or blacken from behind.
    pub fn handles_both_sides(&self) -> bool {
        matches!(self, Bsdf::Blend(_) | Bsdf::Mask(_)) || self.flags().is_transmission()
    }
    /// True when `eval` and `pdf` are Monte Carlo estimates and a sample's `f` is not
    /// `eval(wo, wi)` but the sample's weight times its pdf (see `coated`); mixtures
    /// that would combine `eval` and `pdf` of a sampled direction must not for these.
    pub fn is_stochastic(&self) -> bool {
        match self {
            Bsdf::Coated(_) => true,
            Bsdf::Blend(b) => b.is_stochastic(),
            Bsdf::Mask(b) => b.is_stochastic(),
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::microfacet::{Microfacet, MicrofacetKind};
    use super::*;
    use crate::sampler::Pcg32;

    /// The models that say they ignore their lobe number sample bit-identically whatever it
    /// is, so that the path tracer may skip drawing it.
    #[test]
    fn models_without_a_lobe_number_ignore_it() {
        let copper = ConductorFresnel::Complex { eta: Rgb::new(0.2, 0.92, 1.1), k: Rgb::new(3.9, 2.45, 2.14) };
        let models = [
            Bsdf::Diffuse(Diffuse::new(Rgb::new(0.8, 0.5, 0.2))),
            Bsdf::Conductor(Conductor::new(copper, Rgb::splat(1.0))),
            Bsdf::RoughConductor(RoughConductor::new(
                Microfacet::new(MicrofacetKind::Ggx, 0.3, 0.1),
                copper,
                Rgb::splat(1.0),
            )),
        ];
        let mut rng = Pcg32::new(4, 2);
        for bsdf in &models {
            assert!(!bsdf.uses_lobe_number(), "{bsdf:?}");
            for _ in 0..2000 {
                let wo = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32()).normalize();
                let u = Vec2::new(rng.next_f32(), rng.next_f32());
                let reference = format!("{:?}", bsdf.sample(wo, 0.5, u, TransportMode::Radiance));
                for uc in [0.0, rng.next_f32(), 1.0 - f32::EPSILON] {
                    let s = format!("{:?}", bsdf.sample(wo, uc, u, TransportMode::Radiance));
                    assert_eq!(s, reference, "{bsdf:?}: lobe number {uc} changed the sample");
                }
            }
        }
    }
}
