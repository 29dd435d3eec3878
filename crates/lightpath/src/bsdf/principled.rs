//! Mitsuba 3's `principled`: the Disney BSDF (Burley 2012, "Physically Based Shading at
//! Disney"; Burley 2015, "Extending the Disney BRDF to a BSDF with Integrated Subsurface
//! Scattering") in Mitsuba's parameterisation, with its specular transmission lobe.
//!
//! With `brdf = (1 − metallic)(1 − spec_trans)`, `bsdf = (1 − metallic)·spec_trans`, base
//! colour C, θo/θi the angles of `wo`/`wi`, h the (generalised) half vector and θd the angle
//! between h and `wi`, f (without the cosine) is, for `wo` in front (+z), the sum of:
//!
//! - **main specular**: `F_p · D · G / (4 cos θo cos θi)` with anisotropic GGX
//!   (α = max(0.001, r²/a), max(0.001, r²·a) along local x/y, a = √(1 − 0.9·anisotropic)) and
//!   separable Smith G; `F_p = metallic·Schlick(C) +
//!   (1−metallic)·k·[(1−spec_tint)·F_c + spec_tint·Schlick(C/lum(C)·R0(η))]` with
//!   R0(η) = ((η−1)/(η+1))² and the dielectric Fresnel
//!   `F_c = F_dielectric(wo·h, η) + (min(R0·c, 1) − R0)(1 − (1 − wo·h)⁵)`, where k is
//!   `spec_weight` and c `spec_color` (both 1 in Mitsuba, where F_c is the exact Fresnel
//!   term; lightpath's extension for glTF's `KHR_materials_specular`, whose dielectric
//!   reflectance is k·Schlick(min(R0·c, 1)): F_c moves the exact term by the difference the
//!   colour makes to Schlick's, and k scales the dielectric reflection);
//! - **specular transmission** (when bsdf > 0): `√C · bsdf ·` the rough dielectric BTDF of
//!   Walter et al. 2007 (eq. 21) with the same GGX and F_dielectric, including the 1/η² of
//!   radiance transport;
//! - **clearcoat** (when clearcoat > 0): `0.25·clearcoat · Schlick(0.04) · D_GTR1(h) · G`, GTR1
//!   of α = lerp(0.1, 0.001, clearcoat_gloss) and Smith-GGX G of α = 0.25. Mitsuba's value for
//!   this lobe carries no 1/(4 cos θo cos θi) factor, unlike Burley's; kept as Mitsuba has it;
//! - **diffuse**: `brdf · C/π · lerp(f_d + f_retro, f_ss, flatness)` with Schlick weights
//!   Fo, Fi = (1 − cos)⁵, `f_d = (1 − Fo/2)(1 − Fi/2)`, `R_r = 2·roughness·cos²θd`,
//!   `f_retro = R_r (Fo + Fi + Fo Fi (R_r − 1))` and the Hanrahan–Krueger-like
//!   `f_ss = 1.25 (F_ss (1/(cos θo + cos θi) − 0.5) + 0.5)`, `F_ss = (1 + (R_r/2 − 1) Fo)(1 + (R_r/2 − 1) Fi)`;
//! - **sheen** (when brdf > 0): `sheen · (1−metallic) · (1 − cos θd)⁵ · lerp(1, C/lum(C), sheen_tint)`.
//!
//! **Diffuse transmission** (lightpath's extension for glTF's
//! `KHR_materials_diffuse_transmission`; off by default and then free): a share t of the
//! diffuse lobe is sent through the surface instead, `brdf · t · C_t / π` for `wi` behind a
//! `wo` in front (Lambertian, of colour C_t), the diffuse reflection keeping 1 − t of its
//! weight; sampled as the diffuse lobe's cosine-weighted hemisphere, mirrored below for the
//! share t of its probability. It does not scatter from behind (thin surfaces get it from
//! their back side's own BSDF).
//!
//! **Iridescence** (lightpath's extension for glTF's `KHR_materials_iridescence`; off by
//! default and then free): a thin film of thickness d (nm) and index η_f on the surface
//! replaces each Fresnel factor of the main specular reflection in front, F with
//! normal-incidence reflectance F0 (the dielectric's min(R0·c, 1), the metal's C, the tinted
//! C/lum(C)·R0), by `lerp(F, F_film(wo·h, d, η_f, F0), w)` for the iridescence weight w
//! (see `thin_film`). The lobe probabilities, the transmission lobe, reflection from behind
//! and the clearcoat are unchanged: the film is seen from outside (index 1, the principled
//! clearcoat being added on top rather than layered).
//!
//! From behind (`wo.z < 0`, inside) only the microfacet lobes remain: reflection with
//! `bsdf · F_dielectric` and the tinted transmission, with η inverted; a surface with
//! bsdf = 0 is black from behind.
//!
//! Schlick(R0) at cosine c is `R0 + (1 − R0)(1 − c)⁵` when η > 1, and uses the refracted cosine
//! when η < 1 (Mitsuba's `calc_schlick`).
//!
//! Sampling (Mitsuba's): the GGX visible normal m is drawn first, and the lobe is picked with
//! probabilities ∝ `brdf·diffuse_reflectance_sampling_rate`, `0.25·clearcoat·clearcoat_sampling_rate`,
//! `main_specular_sampling_rate·bsdf·(1 − F(wo·m))` (transmission) and
//! `main_specular_sampling_rate·(1 − bsdf·(1 − F(wo·m)))` (reflection), normalised; from
//! behind, reflection F and transmission 1 − F. Then reflection or refraction about m, GTR1
//! normals ∝ D·cos θ, or a cosine-weighted hemisphere; the pdf is the mixture. Reflection
//! lobes are reciprocal; transmission obeys the η²-scaled relation. The model is not
//! energy-bounded in general: the diffuse, retro-reflection and sheen terms are not coupled to
//! the specular energy.

use super::dielectric::inside_index;
use super::fresnel::fresnel_dielectric;
use super::gltf_layers::{Coat, GltfLayers, Sheen};
use super::microfacet::{Microfacet, TurnedMicrofacet};
use super::thin_film::ThinFilm;
use super::{BsdfFlags, BsdfSample, TransportMode};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::sampling::{cosine_hemisphere_pdf, sample_cosine_hemisphere};
use crate::spectrum::Dispersion;
use crate::texture::{Texture, TextureContext};
use std::f32::consts::{FRAC_1_PI, PI};
use std::sync::Arc;

/// Parameters of a `principled` surface (Mitsuba names and defaults).
#[derive(Clone, Debug, PartialEq)]
pub struct PrincipledDesc {
    /// Base colour (default 0.5).
    pub base_color: Texture,
    /// Roughness of the main specular lobe (default 0.5).
    pub roughness: Texture,
    /// Degree of anisotropy (default 0).
    pub anisotropic: Texture,
    /// Metallic blend (default 0).
    pub metallic: Texture,
    /// Blend of the diffuse (BRDF) part towards the specular transmission lobe (default 0).
    pub spec_trans: Texture,
    /// Tint of the dielectric reflection towards the base colour (default 0).
    pub spec_tint: Texture,
    /// Weight of the dielectric reflection (default 1; not a Mitsuba parameter: glTF's
    /// `KHR_materials_specular` `specular`).
    pub spec_weight: Texture,
    /// Colour of the dielectric reflection's normal-incidence reflectance, relative to
    /// R0(η) (default white; not a Mitsuba parameter: glTF's `specularColor`).
    pub spec_color: Texture,
    /// Sheen weight (default 0).
    pub sheen: Texture,
    /// Tint of the sheen towards the base colour (default 0).
    pub sheen_tint: Texture,
    /// Blend from the diffuse to the fake-subsurface response (default 0).
    pub flatness: Texture,
    /// Clearcoat weight (default 0).
    pub clearcoat: Texture,
    /// Clearcoat glossiness (default 0).
    pub clearcoat_gloss: Texture,
    /// Weight of the thin-film Fresnel in the main specular reflection (default 0: no film;
    /// not a Mitsuba parameter: glTF's `KHR_materials_iridescence`).
    pub iridescence: Texture,
    /// Index of refraction of the thin film (default 1.3).
    pub iridescence_eta: f32,
    /// Thickness of the thin film in nanometres (default 400); a film of thickness 0 is off.
    pub iridescence_thickness: Texture,
    /// Relative index of refraction of the dielectric specular lobe (default from
    /// specular = 0.5: η = 2/(1 − √(0.08·specular)) − 1 ≈ 1.5).
    pub eta: f32,
    /// η by wavelength, for paths that have fixed one ([`crate::spectrum`]; not a Mitsuba
    /// parameter: glTF's `KHR_materials_dispersion`); `eta` for the others.
    pub dispersion: Option<Arc<Dispersion>>,
    /// Colour of glTF's Charlie sheen layer (default black: no layer; not a Mitsuba parameter:
    /// `KHR_materials_sheen`, see `gltf_layers`).
    pub gltf_sheen_color: Texture,
    /// glTF's sheen roughness (default 0).
    pub gltf_sheen_roughness: Texture,
    /// Weight of glTF's clearcoat layer (default 0: no layer; not a Mitsuba parameter:
    /// `KHR_materials_clearcoat`, see `gltf_layers`).
    pub gltf_coat: Texture,
    /// glTF's clearcoat roughness (default 0).
    pub gltf_coat_roughness: Texture,
    /// The coat's own tangent-space normal map, encoded as Mitsuba's `normalmap` (RGB =
    /// (n + 1)/2); without one the coat follows the base's normal.
    pub gltf_coat_normal: Option<Texture>,
    /// glTF's anisotropic roughness (default none; not a Mitsuba parameter:
    /// `KHR_materials_anisotropy`), which replaces `anisotropic`'s.
    pub gltf_anisotropy: Option<GltfAnisotropy>,
    /// The share of the diffuse lobe that glTF's `KHR_materials_diffuse_transmission`
    /// transmits, Lambertian, to the other side (default 0; not a Mitsuba parameter).
    pub gltf_diffuse_transmission: Texture,
    /// The colour of that transmission (default white).
    pub gltf_diffuse_transmission_color: Texture,
    /// Weight of the diffuse lobe in sampling (default 1).
    pub diffuse_reflectance_sampling_rate: f32,
    /// Weight of the main specular lobe in sampling (default 1).
    pub main_specular_sampling_rate: f32,
    /// Weight of the clearcoat lobe in sampling (default 1).
    pub clearcoat_sampling_rate: f32,
}

impl PrincipledDesc {
    /// Mitsuba's defaults.
    pub fn mitsuba_default() -> PrincipledDesc {
        PrincipledDesc {
            base_color: Texture::value(0.5),
            roughness: Texture::value(0.5),
            anisotropic: Texture::value(0.0),
            metallic: Texture::value(0.0),
            spec_trans: Texture::value(0.0),
            spec_tint: Texture::value(0.0),
            spec_weight: Texture::value(1.0),
            spec_color: Texture::value(1.0),
            sheen: Texture::value(0.0),
            sheen_tint: Texture::value(0.0),
            flatness: Texture::value(0.0),
            clearcoat: Texture::value(0.0),
            clearcoat_gloss: Texture::value(0.0),
            iridescence: Texture::value(0.0),
            iridescence_eta: 1.3,
            iridescence_thickness: Texture::value(400.0),
            eta: eta_from_specular(0.5),
            dispersion: None,
            gltf_sheen_color: Texture::value(0.0),
            gltf_sheen_roughness: Texture::value(0.0),
            gltf_coat: Texture::value(0.0),
            gltf_coat_roughness: Texture::value(0.0),
            gltf_coat_normal: None,
            gltf_anisotropy: None,
            gltf_diffuse_transmission: Texture::value(0.0),
            gltf_diffuse_transmission_color: Texture::value(1.0),
            diffuse_reflectance_sampling_rate: 1.0,
            main_specular_sampling_rate: 1.0,
            clearcoat_sampling_rate: 1.0,
        }
    }

    /// The BSDF at `ctx`.
    pub fn evaluate(&self, ctx: &TextureContext) -> Principled {
        let roughness = self.roughness.eval_f32(ctx);
        let spec = match &self.gltf_anisotropy {
            Some(a) => a.lobe(roughness, ctx),
            None => TurnedMicrofacet::aligned(disney_ggx(roughness, self.anisotropic.eval_f32(ctx))),
        };
        Principled {
            base_color: self.base_color.eval(ctx),
            roughness,
            metallic: self.metallic.eval_f32(ctx),
            spec_trans: self.spec_trans.eval_f32(ctx),
            transmits: self.spec_trans.constant() != Some(Rgb::BLACK) || self.has_diffuse_transmission(),
            diffuse_transmission: self.diffuse_transmission(ctx),
            spec_tint: self.spec_tint.eval_f32(ctx),
            spec_weight: self.spec_weight.eval_f32(ctx),
            spec_color: self.spec_color.eval(ctx),
            sheen: self.sheen.eval_f32(ctx),
            sheen_tint: self.sheen_tint.eval_f32(ctx),
            flatness: self.flatness.eval_f32(ctx),
            clearcoat: self.clearcoat.eval_f32(ctx),
            clearcoat_alpha: lerp(0.1, 0.001, self.clearcoat_gloss.eval_f32(ctx)),
            iridescence: self.iridescence(ctx),
            layers: self.layers(ctx),
            eta: inside_index(self.eta, &self.dispersion, ctx),
            spec,
            rates: [
                self.diffuse_reflectance_sampling_rate,
                self.main_specular_sampling_rate,
                self.clearcoat_sampling_rate,
            ],
        }
    }

    /// Whether glTF's diffuse transmission is on (its share is not the constant 0).
    pub fn has_diffuse_transmission(&self) -> bool {
        self.gltf_diffuse_transmission.constant() != Some(Rgb::BLACK)
    }

    /// glTF's diffuse transmission at `ctx`: its share (clamped to [0, 1]) and colour.
    fn diffuse_transmission(&self, ctx: &TextureContext) -> Option<(f32, Rgb)> {
        self.has_diffuse_transmission().then(|| {
            let share = self.gltf_diffuse_transmission.eval_f32(ctx).clamp(0.0, 1.0);
            (share, self.gltf_diffuse_transmission_color.eval(ctx).map(|c| c.max(0.0)))
        })
    }

    /// Whether glTF's sheen layer is on (its colour is not the constant 0).
    pub fn has_gltf_sheen(&self) -> bool {
        self.gltf_sheen_color.constant() != Some(Rgb::BLACK)
    }

    /// glTF's sheen and clearcoat layers at `ctx`, `None` without either (textures that are
    /// the constant 0 are not evaluated).
    fn layers(&self, ctx: &TextureContext) -> Option<GltfLayers> {
        let off = |t: &Texture| t.constant() == Some(Rgb::BLACK);
        let sheen = self
            .has_gltf_sheen()
            .then(|| Sheen::new(self.gltf_sheen_color.eval(ctx), self.gltf_sheen_roughness.eval_f32(ctx)));
        let coat = (!off(&self.gltf_coat)).then(|| {
            // In tangent space, which is the unperturbed frame's local space on either side.
            let normal = self.gltf_coat_normal.as_ref().and_then(|t| {
                let c = t.eval(ctx);
                let v = Vec3::new(2.0 * c.r - 1.0, 2.0 * c.g - 1.0, 2.0 * c.b - 1.0);
                let l = v.length();
                (l > 0.0 && l.is_finite()).then(|| v / l)
            });
            Coat::new(self.gltf_coat.eval_f32(ctx), self.gltf_coat_roughness.eval_f32(ctx), normal)
        });
        (sheen.is_some() || coat.is_some()).then_some(GltfLayers { sheen, coat })
    }

    /// The film at `ctx`, `None` where its weight or thickness is 0 (without evaluating the
    /// thickness when the weight is the constant 0).
    fn iridescence(&self, ctx: &TextureContext) -> Option<Iridescence> {
        if self.iridescence.constant() == Some(Rgb::BLACK) {
            return None;
        }
        let weight = self.iridescence.eval_f32(ctx);
        let thickness = self.iridescence_thickness.eval_f32(ctx);
        (weight > 0.0 && thickness > 0.0)
            .then_some(Iridescence { weight, film: ThinFilm { thickness, eta: self.iridescence_eta } })
    }
}

/// glTF's `KHR_materials_anisotropy`: with α = roughness² and strength s, GGX of
/// α_t = lerp(α, 1, s²) along the anisotropy direction t and α_b = α along n × t (both at
/// least 0.001, the principled floor), the extension's formulas. It turns the main specular
/// lobe, reflection and transmission alike.
#[derive(Clone, Debug, PartialEq)]
pub struct GltfAnisotropy {
    /// Strength s, clamped to [0, 1] (`anisotropyStrength` × the texture's blue channel).
    pub strength: Texture,
    /// The direction t in tangent space (red and green: x along the tangent, y along the
    /// bitangent; any length), `anisotropyRotation` already applied.
    pub direction: Texture,
}

impl GltfAnisotropy {
    /// The main specular distribution at `ctx` for principled roughness `roughness`.
    fn lobe(&self, roughness: f32, ctx: &TextureContext) -> TurnedMicrofacet {
        let s = self.strength.eval_f32(ctx).clamp(0.0, 1.0);
        let alpha = roughness * roughness;
        let along = lerp(alpha, 1.0, s * s).clamp(0.001, 1.0);
        let across = alpha.clamp(0.001, 1.0);
        let t = self.direction.eval(ctx);
        TurnedMicrofacet::turned(Microfacet::ggx(along, across), Vec2::new(t.r, t.g))
    }
}

/// A thin film at one point, and the weight of its Fresnel.
#[derive(Clone, Copy, Debug)]
struct Iridescence {
    weight: f32,
    film: ThinFilm,
}

impl Iridescence {
    /// lerp(F, F_film(cos, F0), w) per channel.
    fn apply(self, f: Rgb, f0: Rgb, cos: f32) -> Rgb {
        f + (self.film.reflectance(cos, f0) - f) * self.weight
    }
}

/// Mitsuba's mapping of the `specular` parameter to η: 2/(1 − √(0.08·specular)) − 1.
pub fn eta_from_specular(specular: f32) -> f32 {
    2.0 / (1.0 - (0.08 * specular).sqrt()) - 1.0
}

/// Mitsuba's `calc_dist_params`: GGX of α = max(0.001, r²/a), max(0.001, r²·a) along local
/// x/y, with aspect a = √(1 − 0.9·anisotropic).
pub(super) fn disney_ggx(roughness: f32, anisotropic: f32) -> Microfacet {
    let r2 = roughness * roughness;
    let aspect = (1.0 - 0.9 * anisotropic).sqrt();
    Microfacet::ggx((r2 / aspect).max(0.001), (r2 * aspect).max(0.001))
}

/// Burley's diffuse with retro-reflection, blended towards the Hanrahan–Krueger-like fake
/// subsurface by `flatness`, times π (cosines of `wo` and `wi`, and cos θd = wi·h, all ≥ 0).
pub(super) fn disney_diffuse(cos_o: f32, cos_i: f32, cos_d: f32, roughness: f32, flatness: f32) -> f32 {
    let (fo, fi) = (schlick_weight(cos_o), schlick_weight(cos_i));
    let f_diff = (1.0 - 0.5 * fo) * (1.0 - 0.5 * fi);
    let rr = 2.0 * roughness * cos_d * cos_d;
    let f_retro = rr * (fo + fi + fo * fi * (rr - 1.0));
    let fss90 = 0.5 * rr;
    let fss = lerp(1.0, fss90, fo) * lerp(1.0, fss90, fi);
    let f_ss = 1.25 * (fss * (1.0 / (cos_o + cos_i) - 0.5) + 0.5);
    lerp(f_diff + f_retro, f_ss, flatness)
}

/// C/lum(C), or white for a black base (the tint of the sheen and of tinted reflections).
pub(super) fn tint(base_color: Rgb) -> Rgb {
    let lum = base_color.luminance();
    if lum > 0.0 {
        base_color * (1.0 / lum)
    } else {
        Rgb::splat(1.0)
    }
}

/// The sheen colour lerp(1, C/lum(C), sheen_tint) times the Schlick weight of cos θd.
pub(super) fn sheen(base_color: Rgb, sheen_tint: f32, cos_d: f32) -> Rgb {
    (Rgb::splat(1.0 - sheen_tint) + tint(base_color) * sheen_tint) * schlick_weight(cos_d)
}

pub(super) fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a + (b - a) * t
}

/// (1 − c)⁵ for c clamped to [0, 1].
fn schlick_weight(c: f32) -> f32 {
    let m = (1.0 - c).clamp(0.0, 1.0);
    m * m * m * m * m
}

/// Schlick's Fresnel for reflectance `r0` at microfacet cosine `cos_i` (≥ 0, outside) of an
/// interface of index `eta`: the incident cosine when η > 1, the refracted one when η < 1.
pub(super) fn schlick(r0: f32, cos_i: f32, eta: f32) -> f32 {
    let w = if eta > 1.0 {
        schlick_weight(cos_i.abs())
    } else {
        let cos_t_sq = 1.0 - (1.0 - cos_i * cos_i) / (eta * eta);
        schlick_weight(cos_t_sq.max(0.0).sqrt())
    };
    r0 + (1.0 - r0) * w
}

/// Smith masking of GGX of roughness α, isotropic (for the clearcoat).
fn smith_ggx1(v: Vec3, h: Vec3, alpha: f32) -> f32 {
    if v.dot(h) * v.z <= 0.0 {
        return 0.0;
    }
    if v.z == 1.0 {
        return 1.0;
    }
    let c2 = v.z * v.z;
    let tan2 = (1.0 - c2) / c2;
    2.0 / (1.0 + (1.0 + alpha * alpha * tan2).sqrt())
}

/// Burley's GTR1 ("generalised Trowbridge–Reitz", γ = 1) normal distribution.
#[derive(Clone, Copy, Debug)]
struct Gtr1 {
    alpha: f32,
}

impl Gtr1 {
    fn d(&self, m: Vec3) -> f32 {
        let a2 = self.alpha * self.alpha;
        let r = (a2 - 1.0) / (PI * a2.ln() * (1.0 + (a2 - 1.0) * m.z * m.z));
        if r * m.z > 1e-20 {
            r
        } else {
            0.0
        }
    }
    /// D(m)·cos θm.
    fn pdf(&self, m: Vec3) -> f32 {
        if m.z < 0.0 {
            0.0
        } else {
            m.z * self.d(m)
        }
    }
    fn sample(&self, u: Vec2) -> Vec3 {
        let (sin_phi, cos_phi) = (2.0 * PI * u.x).sin_cos();
        let a2 = self.alpha * self.alpha;
        let cos2 = (1.0 - a2.powf(1.0 - u.y)) / (1.0 - a2);
        let sin_t = (1.0 - cos2).max(0.0).sqrt();
        Vec3::new(cos_phi * sin_t, sin_phi * sin_t, cos2.max(0.0).sqrt())
    }
}

/// A principled surface at one point.
#[derive(Clone, Debug)]
pub struct Principled {
    base_color: Rgb,
    roughness: f32,
    metallic: f32,
    spec_trans: f32,
    /// Whether the description has a transmission lobe at all (Mitsuba's `m_has_spec_trans`,
    /// or glTF's diffuse transmission): it makes the BSDF see both sides.
    transmits: bool,
    /// glTF's diffuse transmission: the share of the diffuse lobe sent through, and its
    /// colour.
    diffuse_transmission: Option<(f32, Rgb)>,
    spec_tint: f32,
    spec_weight: f32,
    spec_color: Rgb,
    sheen: f32,
    sheen_tint: f32,
    flatness: f32,
    clearcoat: f32,
    clearcoat_alpha: f32,
    iridescence: Option<Iridescence>,
    /// glTF's sheen and clearcoat over all of the above.
    layers: Option<GltfLayers>,
    eta: f32,
    spec: TurnedMicrofacet,
    /// Sampling rates: diffuse, main specular, clearcoat.
    rates: [f32; 3],
}

/// 2 (w·m) m − w.
pub(super) fn reflect(w: Vec3, m: Vec3) -> Vec3 {
    2.0 * w.dot(m) * m - w
}

/// `w` turned into the upper hemisphere, from where microfacet normals are sampled.
pub(super) fn upper(w: Vec3) -> Vec3 {
    if w.z < 0.0 {
        -w
    } else {
        w
    }
}

/// The generalised half vector of a pair of directions, turned to the upper hemisphere.
struct HalfVector {
    m: Vec3,
    reflect: bool,
    /// η on the side of `wi` over η on the side of `wo` (Mitsuba's `eta_path`; 1 for reflection).
    eta: f32,
    /// Whether both directions see the microfacet from their own side of the macro-surface
    /// (Mitsuba's `mac_mic_compatibility`); the microfacet lobes are zero otherwise.
    compatible: bool,
}

impl HalfVector {
    /// `None` for directions in the tangent plane and degenerate pairs.
    fn new(wo: Vec3, wi: Vec3, eta: f32) -> Option<HalfVector> {
        if wo.z == 0.0 || wi.z == 0.0 {
            return None;
        }
        let reflect = wo.z * wi.z > 0.0;
        let eta = match (reflect, wo.z > 0.0) {
            (true, _) => 1.0,
            (false, true) => eta,
            (false, false) => 1.0 / eta,
        };
        let h = wo + eta * wi;
        let len_sq = h.length_squared();
        if len_sq == 0.0 || !len_sq.is_finite() {
            return None;
        }
        let m = upper(h / len_sq.sqrt());
        let side = wo.z.signum();
        let wi_side = if reflect { side } else { -side };
        let compatible = wo.dot(m) * side > 0.0 && wi.dot(m) * wi_side > 0.0;
        Some(HalfVector { m, reflect, eta, compatible })
    }

    /// dωm/dωi: 1/(4 |wi·m|) for reflection, η² |wi·m| / (wo·m + η wi·m)² for refraction.
    fn jacobian(&self, wo: Vec3, wi: Vec3) -> f32 {
        let cos_im = wi.dot(self.m);
        if self.reflect {
            1.0 / (4.0 * cos_im.abs())
        } else {
            let denom = wo.dot(self.m) + self.eta * cos_im;
            self.eta * self.eta * cos_im.abs() / (denom * denom)
        }
    }
}

impl Principled {
    /// Weight of the diffuse, retro-reflection and sheen lobes: (1 − metallic)(1 − spec_trans).
    fn brdf_weight(&self) -> f32 {
        (1.0 - self.metallic) * (1.0 - self.spec_trans)
    }

    /// Weight of the transmission lobe: (1 − metallic)·spec_trans.
    fn bsdf_weight(&self) -> f32 {
        (1.0 - self.metallic) * self.spec_trans
    }

    /// Whether `wo` is on a side that scatters: the front always, the back only through the
    /// transmission lobe's weight (Mitsuba does not sample from inside when it is 0, and all
    /// of its lobes evaluate to 0 there).
    fn scatters_from(&self, wo: Vec3) -> bool {
        wo.z > 0.0 || (wo.z < 0.0 && self.bsdf_weight() > 0.0)
    }

    /// Normalised lobe probabilities (diffuse, clearcoat, transmission, main reflection) for
    /// `wo` on the front or not, F the dielectric Fresnel at the microfacet. Mitsuba's split:
    /// in front, the main specular's rate divides into reflection 1 − w_t(1 − F) and
    /// transmission w_t(1 − F), so the total (and the other lobes' shares) do not depend on
    /// F; from behind only reflection (F) and transmission (1 − F) remain.
    fn lobe_probabilities(&self, front: bool, f: f32) -> [f32; 4] {
        let w_t = self.bsdf_weight();
        let p = if front {
            let s = self.rates[1];
            [
                self.brdf_weight() * self.rates[0],
                0.25 * self.clearcoat * self.rates[2],
                s * w_t * (1.0 - f),
                s * (1.0 - w_t * (1.0 - f)),
            ]
        } else {
            [0.0, 0.0, 1.0 - f, f]
        };
        let total: f32 = p.iter().sum();
        if total > 0.0 {
            p.map(|x| x / total)
        } else {
            [0.0; 4]
        }
    }

    /// Mitsuba's `principled_fresnel` in front: the dielectric, metallic and tinted parts of
    /// the main specular's Fresnel factor, at microfacet cosine `cos_oh` > 0, each with the
    /// thin film where there is one.
    fn front_fresnel(&self, cos_oh: f32, f_diel: f32) -> Rgb {
        let m = self.metallic;
        let r0 = ((self.eta - 1.0) / (self.eta + 1.0)).powi(2);
        let k = (1.0 - m) * self.spec_weight;
        let colored_f0 = self.spec_color.map(|c| (r0 * c).min(1.0));
        // The coloured reflectance's Schlick curve minus the uncoloured one's:
        // (R0′ − R0)(1 − (1 − cos)⁵), zero for Mitsuba's white.
        let colored = colored_f0.map(|f0| f_diel + (f0 - r0) * (1.0 - schlick_weight(cos_oh)));
        let metal = self.base_color.map(|c| schlick(c, cos_oh, self.eta));
        let tinted_f0 = tint(self.base_color) * r0;
        let tinted = tinted_f0.map(|t| schlick(t, cos_oh, self.eta));
        let parts = [
            (k * (1.0 - self.spec_tint), colored, colored_f0),
            (m, metal, self.base_color),
            (k * self.spec_tint, tinted, tinted_f0),
        ];
        let mut value = Rgb::BLACK;
        for (weight, f, f0) in parts {
            // Skipped at weight 0: the film's Fresnel is not free.
            if weight != 0.0 {
                let f = self.iridescence.map_or(f, |film| film.apply(f, f0, cos_oh));
                value += f * weight;
            }
        }
        value
    }

    /// Re-expresses glTF's coat normal after a normal or bump map moved the base's frame;
    /// `to_base` maps the unperturbed frame's local coordinates to the base's.
    pub(super) fn reorient_layers(&mut self, to_base: &dyn Fn(Vec3) -> Vec3) {
        if let Some(coat) = self.layers.as_mut().and_then(|l| l.coat.as_mut()) {
            coat.reorient(to_base);
        }
    }

    /// All lobes, without the cosine, under glTF's layers where there are any.
    pub fn eval(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        let base = self.eval_base(wo, wi, mode);
        self.layers.map_or(base, |l| l.eval(wo, wi, base))
    }

    /// Picks a lobe by `uc` and samples it; f and pdf are those of the whole mixture.
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        let Some(layers) = self.layers else {
            return self.sample_base(wo, uc, u, mode);
        };
        let (wi, flags, eta) = layers.sample(wo, uc, u, |uc, u| self.sample_base(wo, uc, u, mode))?;
        self.finish_sample(wo, wi, flags, eta, mode)
    }

    /// The mixture pdf of the lobes.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> f32 {
        let base = self.pdf_base(wo, wi, mode);
        self.layers.map_or(base, |l| l.pdf(wo, wi, base))
    }

    /// The sample of direction `wi` from a lobe of kind `flags`: f and pdf of the mixture, or
    /// `None` when `wi` is not on the lobe's side or has no density.
    fn finish_sample(&self, wo: Vec3, wi: Vec3, flags: BsdfFlags, eta: f32, mode: TransportMode) -> Option<BsdfSample> {
        if wi.z == 0.0 || (wi.z * wo.z < 0.0) != flags.is_transmission() {
            return None;
        }
        let pdf = self.pdf(wo, wi, mode);
        (pdf > 0.0 && pdf.is_finite()).then(|| BsdfSample { wi, f: self.eval(wo, wi, mode), pdf, flags, eta })
    }

    /// The share of the diffuse lobe that glTF's diffuse transmission sends through.
    fn through_share(&self) -> f32 {
        self.diffuse_transmission.map_or(0.0, |(share, _)| share)
    }

    /// glTF's Lambertian diffuse transmission (`wo` in front, `wi` behind; 0 otherwise):
    /// its colour times the diffuse weight and share, over π.
    fn diffuse_through(&self, wo: Vec3, wi: Vec3) -> Rgb {
        match self.diffuse_transmission {
            Some((share, color)) if wo.z > 0.0 && wi.z < 0.0 => color * (self.brdf_weight() * share * FRAC_1_PI),
            _ => Rgb::BLACK,
        }
    }

    /// The principled lobes alone, without the cosine.
    fn eval_base(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        if !self.scatters_from(wo) {
            return Rgb::BLACK;
        }
        let through = self.diffuse_through(wo, wi);
        let Some(h) = HalfVector::new(wo, wi, self.eta) else {
            return through;
        };
        let front = wo.z > 0.0;
        let (cos_oh, cos_ih) = (wo.dot(h.m), wi.dot(h.m));
        let cos_o_cos_i = (wo.z * wi.z).abs();
        let f_diel = fresnel_dielectric(cos_oh, self.eta).0;
        let mut value = through;
        // Main specular reflection (behind: dielectric only, weighted by the transmission
        // lobe's weight) and transmission (Walter et al. 2007 eq. 21, tinted by √C).
        if h.compatible {
            let dg = self.spec.d(h.m) * self.spec.g(wo, wi, h.m);
            let w_t = self.bsdf_weight();
            if h.reflect && f_diel > 0.0 {
                let f = if front { self.front_fresnel(cos_oh, f_diel) } else { Rgb::splat(w_t * f_diel) };
                value += f * (dg / (4.0 * cos_o_cos_i));
            } else if !h.reflect && w_t > 0.0 && f_diel < 1.0 {
                let scale = match mode {
                    TransportMode::Radiance => 1.0 / (h.eta * h.eta),
                    TransportMode::Importance => 1.0,
                };
                let denom = cos_oh + h.eta * cos_ih;
                let t = (1.0 - f_diel) * dg * h.eta * h.eta * (cos_oh * cos_ih).abs() / (cos_o_cos_i * denom * denom);
                value += self.base_color.map(f32::sqrt) * (w_t * scale * t);
            }
        }
        if !(front && h.reflect) {
            return value;
        }
        // Clearcoat.
        if self.clearcoat > 0.0 && h.compatible {
            let f = schlick(0.04, cos_oh, self.eta);
            let d = Gtr1 { alpha: self.clearcoat_alpha }.d(h.m);
            let g = smith_ggx1(wo, h.m, 0.25) * smith_ggx1(wi, h.m, 0.25);
            value += Rgb::splat(0.25 * self.clearcoat * f * d * g);
        }
        // Diffuse, retro-reflection, fake subsurface and sheen.
        let brdf = self.brdf_weight();
        if brdf > 0.0 {
            let lobe = disney_diffuse(wo.z, wi.z, cos_ih, self.roughness, self.flatness);
            value += self.base_color * (brdf * (1.0 - self.through_share()) * FRAC_1_PI * lobe);
            // Weighted by 1 − metallic only, not by spec_trans, as in Mitsuba (which adds it
            // where the diffuse lobe is active).
            if self.sheen > 0.0 {
                value += sheen(self.base_color, self.sheen_tint, cos_ih) * (self.sheen * (1.0 - self.metallic));
            }
        }
        value
    }

    /// Picks a principled lobe by `uc` and samples it; f and pdf are those of the principled
    /// mixture (without glTF's layers).
    fn sample_base(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        if !self.scatters_from(wo) {
            return None;
        }
        // The main specular microfacet, drawn first: its Fresnel sets the lobe probabilities.
        let m = self.spec.sample(upper(wo), u);
        let cos_om = wo.dot(m);
        let (f_diel, cos_t, eta_it, eta_ti) = fresnel_dielectric(cos_om, self.eta);
        let [p_d, p_c, p_t, _] = self.lobe_probabilities(wo.z > 0.0, f_diel);
        let (wi, flags, eta) = if uc < p_d {
            // The diffuse lobe's reflection, or its share sent through (glTF's).
            let w = sample_cosine_hemisphere(u);
            if uc < p_d * (1.0 - self.through_share()) {
                (w, BsdfFlags::REFLECTION | BsdfFlags::DIFFUSE, 1.0)
            } else {
                (Vec3::new(w.x, w.y, -w.z), BsdfFlags::TRANSMISSION | BsdfFlags::DIFFUSE, 1.0)
            }
        } else if uc < p_d + p_c {
            let m = Gtr1 { alpha: self.clearcoat_alpha }.sample(u);
            (reflect(wo, m), BsdfFlags::REFLECTION | BsdfFlags::GLOSSY, 1.0)
        } else if uc < p_d + p_c + p_t {
            // Refraction through m (Walter eq. 40), cos_t carrying the far side's sign.
            let wi = ((eta_ti * cos_om + cos_t) * m - eta_ti * wo).normalize();
            (wi, BsdfFlags::TRANSMISSION | BsdfFlags::GLOSSY, eta_it)
        } else {
            (reflect(wo, m), BsdfFlags::REFLECTION | BsdfFlags::GLOSSY, 1.0)
        };
        if wi.z == 0.0 || (wi.z * wo.z < 0.0) != flags.is_transmission() {
            return None;
        }
        let pdf = self.pdf_base(wo, wi, mode);
        (pdf > 0.0 && pdf.is_finite()).then(|| BsdfSample { wi, f: self.eval_base(wo, wi, mode), pdf, flags, eta })
    }

    /// The mixture pdf of the principled lobes.
    fn pdf_base(&self, wo: Vec3, wi: Vec3, _mode: TransportMode) -> f32 {
        if !self.scatters_from(wo) {
            return 0.0;
        }
        let share = self.through_share();
        let through = |p_d: f32| {
            if share > 0.0 && wo.z > 0.0 && wi.z < 0.0 {
                p_d * share * cosine_hemisphere_pdf(-wi.z)
            } else {
                0.0
            }
        };
        let Some(h) = HalfVector::new(wo, wi, self.eta) else {
            // In front the diffuse lobe's probability does not depend on the Fresnel term.
            return through(self.lobe_probabilities(true, 0.0)[0]);
        };
        let f_diel = fresnel_dielectric(wo.dot(h.m), self.eta).0;
        let [p_d, p_c, p_t, p_r] = self.lobe_probabilities(wo.z > 0.0, f_diel);
        let mut pdf = through(p_d);
        if h.reflect && p_d > 0.0 {
            pdf += p_d * (1.0 - share) * cosine_hemisphere_pdf(wi.z);
        }
        if h.compatible {
            let spec = self.spec.pdf(upper(wo), h.m);
            let p_m = if h.reflect {
                let clearcoat = if p_c > 0.0 { p_c * Gtr1 { alpha: self.clearcoat_alpha }.pdf(h.m) } else { 0.0 };
                p_r * spec + clearcoat
            } else {
                p_t * spec
            };
            pdf += p_m * h.jacobian(wo, wi);
        }
        pdf
    }

    /// Diffuse and glossy reflection lobes, and glossy transmission where the description
    /// has a transmission lobe.
    pub fn flags(&self) -> BsdfFlags {
        let reflection = BsdfFlags::REFLECTION | BsdfFlags::DIFFUSE | BsdfFlags::GLOSSY;
        if self.transmits {
            reflection | BsdfFlags::TRANSMISSION
        } else {
            reflection
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::microfacet::MicrofacetKind;
    use crate::bsdf::testutil::{
        albedo, assert_sample_matches_pdf, check_consistency, check_consistency_both_sides, check_reciprocity,
        grazing_wos,
    };
    use crate::bsdf::RoughDielectric;
    use crate::sampler::Pcg32;
    use crate::sampling::sample_uniform_sphere;

    const R: TransportMode = TransportMode::Radiance;
    const I: TransportMode = TransportMode::Importance;
    /// χ² tests in this module (Šidák family): 14 of front-side models, 16 with two-sided
    /// transmission, 8 with glTF's layers.
    const FAMILY: usize = 38;

    fn dir(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3::new(x, y, z).normalize()
    }

    fn configs() -> Vec<(&'static str, PrincipledDesc)> {
        let d = PrincipledDesc::mitsuba_default;
        vec![
            ("default", d()),
            (
                "metal",
                PrincipledDesc {
                    metallic: Texture::value(1.0),
                    roughness: Texture::value(0.3),
                    base_color: Texture::Constant(Rgb::new(0.9, 0.6, 0.3)),
                    ..d()
                },
            ),
            (
                "clearcoat",
                PrincipledDesc {
                    clearcoat: Texture::value(1.0),
                    clearcoat_gloss: Texture::value(0.7),
                    roughness: Texture::value(0.6),
                    ..d()
                },
            ),
            (
                "sheen",
                PrincipledDesc {
                    sheen: Texture::value(1.0),
                    sheen_tint: Texture::value(0.5),
                    flatness: Texture::value(0.5),
                    spec_tint: Texture::value(0.5),
                    base_color: Texture::Constant(Rgb::new(0.8, 0.2, 0.1)),
                    ..d()
                },
            ),
            (
                "aniso",
                PrincipledDesc {
                    anisotropic: Texture::value(0.8),
                    roughness: Texture::value(0.4),
                    metallic: Texture::value(0.5),
                    ..d()
                },
            ),
            (
                "gltf_aniso",
                PrincipledDesc {
                    gltf_anisotropy: Some(gltf_anisotropy(0.7, 35f32.to_radians())),
                    roughness: Texture::value(0.3),
                    metallic: Texture::value(1.0),
                    base_color: Texture::Constant(Rgb::new(0.9, 0.6, 0.3)),
                    ..d()
                },
            ),
            ("gltf_diffuse_through", diffuse_through()),
        ]
    }

    /// glTF's diffuse transmission of share 0.6 and its own colour over a rough plastic-like
    /// base (it transmits from the front only, so it is here, not among the two-sided
    /// transmitting models).
    fn diffuse_through() -> PrincipledDesc {
        PrincipledDesc {
            gltf_diffuse_transmission: Texture::value(0.6),
            gltf_diffuse_transmission_color: Texture::Constant(Rgb::new(0.3, 0.8, 0.5)),
            base_color: Texture::Constant(Rgb::new(0.8, 0.5, 0.3)),
            roughness: Texture::value(0.5),
            ..PrincipledDesc::mitsuba_default()
        }
    }

    /// glTF's anisotropy of strength `s` along the tangent-space direction at angle `phi`.
    fn gltf_anisotropy(s: f32, phi: f32) -> GltfAnisotropy {
        GltfAnisotropy {
            strength: Texture::value(s),
            direction: Texture::Constant(Rgb::new(phi.cos(), phi.sin(), 0.0)),
        }
    }

    #[test]
    fn sampling_chi2() {
        let wos = grazing_wos();
        assert_eq!(chi2_all(configs(), &[wos[1], wos[3]], 0), 14);
    }

    /// χ² tests of every configuration at each of `wos`, numbered from `first` in the module's
    /// family; returns the next number.
    fn chi2_all(configs: Vec<(&str, PrincipledDesc)>, wos: &[Vec3], first: usize) -> usize {
        let mut i = first;
        for (name, d) in configs {
            let b = d.evaluate(&TextureContext::default());
            for &wo in wos {
                assert_sample_matches_pdf(
                    &format!("principled_{name}_{i}"),
                    FAMILY,
                    wo,
                    |wo, uc, u| b.sample(wo, uc, u, R),
                    |wo, wi| b.pdf(wo, wi, R),
                );
                i += 1;
            }
        }
        i
    }

    /// Configurations with a specular transmission lobe: clear glass, a mixture of every lobe,
    /// and η < 1 (denser outside).
    fn transmission_configs() -> Vec<(&'static str, PrincipledDesc)> {
        let d = PrincipledDesc::mitsuba_default;
        vec![
            (
                "glass",
                PrincipledDesc {
                    spec_trans: Texture::value(1.0),
                    roughness: Texture::value(0.4),
                    base_color: Texture::value(1.0),
                    eta: 1.5,
                    ..d()
                },
            ),
            ("mixed", everything()),
            (
                "denser_outside",
                PrincipledDesc {
                    spec_trans: Texture::value(0.5),
                    roughness: Texture::value(0.5),
                    base_color: Texture::Constant(Rgb::new(0.9, 0.7, 0.6)),
                    eta: 0.8,
                    ..d()
                },
            ),
            (
                "gltf_aniso_glass",
                PrincipledDesc {
                    spec_trans: Texture::value(1.0),
                    roughness: Texture::value(0.5),
                    base_color: Texture::value(1.0),
                    gltf_anisotropy: Some(gltf_anisotropy(0.6, 110f32.to_radians())),
                    ..d()
                },
            ),
        ]
    }

    /// Every parameter away from its default.
    fn everything() -> PrincipledDesc {
        PrincipledDesc {
            base_color: Texture::Constant(Rgb::new(0.8, 0.5, 0.3)),
            spec_trans: Texture::value(0.6),
            roughness: Texture::value(0.4),
            eta: 1.45,
            metallic: Texture::value(0.2),
            clearcoat: Texture::value(0.5),
            clearcoat_gloss: Texture::value(0.3),
            sheen: Texture::value(0.4),
            sheen_tint: Texture::value(0.5),
            spec_tint: Texture::value(0.3),
            anisotropic: Texture::value(0.5),
            flatness: Texture::value(0.3),
            ..PrincipledDesc::mitsuba_default()
        }
    }

    /// Reflection and transmission over the whole sphere, from above (near the normal and
    /// grazing) and from below (oblique and grazing).
    #[test]
    fn transmission_sampling_chi2() {
        let wos = grazing_wos();
        let flip = |w: Vec3| Vec3::new(w.x, w.y, -w.z);
        assert_eq!(chi2_all(transmission_configs(), &[wos[1], wos[3], flip(wos[1]), flip(wos[3])], 14), 30);
    }

    /// glTF's sheen and clearcoat layers over the principled base: coloured sheen over a
    /// coloured base, a rough coat over a metal, both over a transmitting base, and a coat
    /// with a normal of its own.
    fn layered_configs() -> Vec<(&'static str, PrincipledDesc)> {
        let d = PrincipledDesc::mitsuba_default;
        vec![
            (
                "sheen",
                PrincipledDesc {
                    gltf_sheen_color: Texture::Constant(Rgb::new(0.9, 0.6, 0.3)),
                    gltf_sheen_roughness: Texture::value(0.4),
                    base_color: Texture::Constant(Rgb::new(0.2, 0.3, 0.7)),
                    ..d()
                },
            ),
            (
                "coat",
                PrincipledDesc {
                    gltf_coat: Texture::value(1.0),
                    gltf_coat_roughness: Texture::value(0.7),
                    metallic: Texture::value(1.0),
                    roughness: Texture::value(0.2),
                    base_color: Texture::Constant(Rgb::new(0.9, 0.6, 0.3)),
                    ..d()
                },
            ),
            (
                "both",
                PrincipledDesc {
                    gltf_sheen_color: Texture::value(1.0),
                    gltf_sheen_roughness: Texture::value(0.8),
                    gltf_coat: Texture::value(0.6),
                    // α = 0.09: a smoother coat seen at grazing puts its mirror lobe in one
                    // or two cells of the χ² grid, where the grid's pdf quadrature fails.
                    gltf_coat_roughness: Texture::value(0.3),
                    spec_trans: Texture::value(0.5),
                    eta: 1.5,
                    ..d()
                },
            ),
            (
                "tilted_coat",
                PrincipledDesc {
                    gltf_coat: Texture::value(1.0),
                    gltf_coat_roughness: Texture::value(0.4),
                    gltf_coat_normal: Some(encoded(tilted_normal())),
                    ..d()
                },
            ),
        ]
    }

    /// A coat normal 25° off the base's.
    fn tilted_normal() -> Vec3 {
        dir(0.35, -0.25, 0.9)
    }

    /// A unit normal as a normal map's constant texel, (n + 1)/2.
    fn encoded(n: Vec3) -> Texture {
        Texture::Constant(Rgb::new((n.x + 1.0) * 0.5, (n.y + 1.0) * 0.5, (n.z + 1.0) * 0.5))
    }

    /// Over a black base (no specular weight: every principled lobe is 0), f is the coat
    /// alone: c·F(wo·n_c)·D·G/(4 (wo·n_c)(wi·n_c)) about the coat's normal n_c; at the mirror
    /// direction about n_c the half vector is n_c and D = 1/(π α²).
    #[test]
    fn gltf_coat_follows_its_normal() {
        let n = tilted_normal();
        let d = PrincipledDesc {
            base_color: Texture::value(0.0),
            spec_weight: Texture::value(0.0),
            gltf_coat: Texture::value(0.7),
            gltf_coat_roughness: Texture::value(0.4),
            gltf_coat_normal: Some(encoded(n)),
            ..PrincipledDesc::mitsuba_default()
        };
        let b = d.evaluate(&TextureContext::default());
        let wo = dir(-0.2, 0.4, 0.8);
        let wi = reflect(wo, n);
        let alpha = 0.16f32;
        let ggx = Microfacet::ggx(alpha, alpha);
        let frame = crate::math::Frame::from_z(n);
        let (o, i) = (frame.to_local(wo), frame.to_local(wi));
        let fresnel = 0.04 + 0.96 * (1.0 - o.z).powi(5);
        let expect = 0.7 * fresnel / (PI * alpha * alpha) * ggx.g(o, i, Vec3::Z) / (4.0 * o.z * i.z);
        let f = b.eval(wo, wi, R);
        assert!((f.g - expect).abs() < 1e-4 * expect, "{f:?} vs {expect}");
        // About the base's normal the coat is far from its peak.
        assert!(b.eval(wo, reflect(wo, Vec3::Z), R).g < 0.05 * expect);
    }

    /// Without a normal map of its own the coat keeps the unperturbed normal under a
    /// normal-mapped base (the extension's rule): through `Material::at`, the coat's peak over
    /// a black base stays at the mirror direction about the surface normal, not about the
    /// base's perturbed one; with its own map it is about that map's normal in the tangent
    /// frame.
    #[test]
    fn gltf_coat_ignores_the_base_normal_map() {
        use crate::bsdf::Material;
        use crate::scene::{BsdfDesc, MaterialDesc};
        let ctx = TextureContext { dpdu: Vec3::X, dpdv: Vec3::Y, n_geometric: Vec3::Z, ..TextureContext::default() };
        let coat = |normal: Option<Vec3>| PrincipledDesc {
            base_color: Texture::value(0.0),
            spec_weight: Texture::value(0.0),
            gltf_coat: Texture::value(1.0),
            gltf_coat_roughness: Texture::value(0.2),
            gltf_coat_normal: normal.map(encoded),
            ..PrincipledDesc::mitsuba_default()
        };
        let perturbed = dir(0.3, 0.0, 0.95);
        let mapped = |p: PrincipledDesc| {
            Material::new(&MaterialDesc::one_sided(BsdfDesc::NormalMap {
                normalmap: encoded(perturbed),
                bsdf: Box::new(BsdfDesc::Principled(p)),
            }))
        };
        let wo = dir(-0.3, 0.2, 0.9);
        for (normal, peak) in [(None, Vec3::Z), (Some(tilted_normal()), tilted_normal())] {
            let surface = mapped(coat(normal)).at(Vec3::Z, wo, &ctx).expect("front side");
            assert!((surface.normal() - perturbed).length() < 1e-4, "the base is mapped");
            let at_peak = surface.eval(wo, reflect(wo, peak), R).g;
            let at_base = surface.eval(wo, reflect(wo, perturbed), R).g;
            assert!(at_peak > 20.0 * at_base && at_peak > 1.0, "{normal:?}: {at_peak} vs {at_base}");
        }
    }

    #[test]
    fn gltf_layers_sampling_chi2() {
        let wos = grazing_wos();
        assert_eq!(chi2_all(layered_configs(), &[wos[1], wos[3]], 30), FAMILY);
    }

    /// Sampling agrees with eval and pdf on both sides; the sheen layer alone keeps
    /// reflection reciprocal (its albedo scaling is symmetric; the coat's Fresnel, a function
    /// of the view as glTF defines it, is not).
    #[test]
    fn gltf_layers_consistency_and_reciprocity() {
        for (name, d) in layered_configs() {
            let b = d.evaluate(&TextureContext::default());
            check_consistency_both_sides(
                |wo, uc, u| b.sample(wo, uc, u, R),
                |wo, wi| b.eval(wo, wi, R),
                |wo, wi| b.pdf(wo, wi, R),
            );
            if name == "sheen" {
                check_reciprocity(|wo, wi| b.eval(wo, wi, R));
            }
        }
    }

    /// Over an energy-bounded base (a white metal), white sheen and a full coat keep the
    /// albedo at most 1 (+1% for the estimate): the sheen's albedo scaling and the coat's
    /// 1 − c·F take from the base what the layers reflect.
    #[test]
    fn gltf_layers_energy() {
        for (sheen_r, coat_r) in [(0.3, 0.2), (1.0, 0.8)] {
            let d = PrincipledDesc {
                metallic: Texture::value(1.0),
                roughness: Texture::value(0.3),
                base_color: Texture::value(1.0),
                gltf_sheen_color: Texture::value(1.0),
                gltf_sheen_roughness: Texture::value(sheen_r),
                gltf_coat: Texture::value(1.0),
                gltf_coat_roughness: Texture::value(coat_r),
                ..PrincipledDesc::mitsuba_default()
            };
            let b = d.evaluate(&TextureContext::default());
            for wo in grazing_wos() {
                let a = albedo(wo, |wo, uc, u| b.sample(wo, uc, u, R));
                assert!(a.max_component() <= 1.01, "sheen {sheen_r} coat {coat_r}: albedo {a:?} at {wo}");
            }
        }
    }

    #[test]
    fn transmission_consistency() {
        for (_, d) in transmission_configs() {
            let b = d.evaluate(&TextureContext::default());
            assert!(b.flags().is_transmission());
            for mode in [R, I] {
                check_consistency_both_sides(
                    |wo, uc, u| b.sample(wo, uc, u, mode),
                    |wo, wi| b.eval(wo, wi, mode),
                    |wo, wi| b.pdf(wo, wi, mode),
                );
            }
        }
    }

    /// Reflection (either side) is reciprocal; refraction obeys f_rad(wo, wi)/η_o² =
    /// f_rad(wi, wo)/η_i² (η_o the index on wo's side), and importance is the adjoint of
    /// radiance: f_imp(wo, wi) = f_rad(wi, wo).
    #[test]
    fn transmission_reciprocity() {
        let mut rng = Pcg32::new(41, 9);
        let mut checked = [0usize; 2];
        for (_, d) in transmission_configs() {
            let b = d.evaluate(&TextureContext::default());
            for _ in 0..20_000 {
                let wo = sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                let wi = sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                let (f, fr) = (b.eval(wo, wi, R), b.eval(wi, wo, R));
                let close = |a: f32, c: f32| (a - c).abs() <= 1e-3 * a.abs().max(c.abs()).max(1e-12);
                if wo.z * wi.z > 0.0 {
                    checked[0] += 1;
                    assert!(close(f.g, fr.g), "reflection {f:?} vs {fr:?} at {wo} {wi}");
                    continue;
                }
                let (eta_o, eta_i) = if wo.z > 0.0 { (1.0, d.eta) } else { (d.eta, 1.0) };
                // 1 − F is ill-conditioned near the critical angle; compare well-conditioned pairs.
                let m = (eta_o * wo + eta_i * wi).normalize();
                if wo.dot(m).abs().min(wi.dot(m).abs()) < 0.05 {
                    continue;
                }
                checked[1] += 1;
                assert!(close(f.g / (eta_o * eta_o), fr.g / (eta_i * eta_i)), "refraction {f:?} vs {fr:?}");
                assert!(close(b.eval(wo, wi, I).g, fr.g), "adjoint at {wo} {wi}");
            }
        }
        assert!(checked[0] > 1000 && checked[1] > 1000, "{checked:?}");
    }

    /// Clear glass (spec_trans = 1, metallic = 0, white) is exactly a GGX rough dielectric of
    /// α = roughness²: same f and pdf on both sides, which checks the transmission lobe, its
    /// 1/η² and the lobe probabilities against an independently tested model.
    #[test]
    fn clear_glass_is_a_rough_dielectric() {
        let (_, d) = &transmission_configs()[0];
        let b = d.evaluate(&TextureContext::default());
        let glass = RoughDielectric::new(
            Microfacet::new(MicrofacetKind::Ggx, 0.16, 0.16),
            1.5,
            Rgb::splat(1.0),
            Rgb::splat(1.0),
        );
        let mut rng = Pcg32::new(43, 1);
        for _ in 0..20_000 {
            let wo = sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            let wi = sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            for mode in [R, I] {
                let (a, c) = (b.eval(wo, wi, mode).r, glass.eval(wo, wi, mode).r);
                assert!((a - c).abs() <= 1e-4 * a.max(c).max(1e-12), "f {a} vs {c} at {wo} {wi}");
                let (p, q) = (b.pdf(wo, wi, mode), glass.pdf(wo, wi, mode));
                assert!((p - q).abs() <= 1e-4 * p.max(q).max(1e-12), "pdf {p} vs {q} at {wo} {wi}");
            }
        }
    }

    /// The albedo of clear glass in importance mode (no 1/η²) is at most 1 from either side.
    #[test]
    fn glass_energy() {
        let (_, d) = &transmission_configs()[0];
        let b = d.evaluate(&TextureContext::default());
        for wo in grazing_wos() {
            for wo in [wo, -wo] {
                let a = albedo(wo, |wo, uc, u| b.sample(wo, uc, u, I));
                assert!(a.max_component() <= 1.01, "albedo {a:?} at {wo}");
            }
        }
    }

    /// f (divided by |cos θi|) and pdf of Mitsuba 3.9.1's `principled` (scalar_rgb), from
    /// `bsdf.eval`/`bsdf.pdf` with `si.wi` = wo and the direction argument = wi in the local
    /// frame (Mitsuba names the two the other way round), for the configurations of
    /// `transmission_configs` and wo/wi from above and below.
    #[test]
    fn matches_mitsuba() {
        let pairs = [
            (dir(0.3, 0.1, 0.8), dir(-0.2, 0.3, 0.9)),
            (dir(0.3, 0.1, 0.8), dir(-0.2, -0.1, -0.9)),
            (dir(0.3, 0.1, -0.8), dir(-0.2, 0.1, -0.9)),
            (dir(0.3, 0.1, -0.8), dir(-0.3, 0.0, 0.9)),
            (dir(0.95, 0.1, 0.05), dir(-0.6, -0.1, -0.75)),
            (dir(0.95, 0.1, 0.05), dir(-0.9, -0.1, 0.3)),
        ];
        #[rustfmt::skip]
        let expected: [[([f32; 3], f32); 6]; 3] = [
            [   // glass
                ([0.0150233; 3], 0.0139602),
                ([22.3598; 3], 48.8445),
                ([0.0482908; 3], 0.0468845),
                ([0.805417; 3], 0.339835),
                ([0.00213464; 3], 0.00374594),
                ([10.9336; 3], 3.62845),
            ],
            [   // mixed
                ([0.111027, 0.0724677, 0.0467612], 0.146265),
                ([8.3457, 6.59786, 5.11068], 13.184),
                ([0.0134039; 3], 0.0271175),
                ([0.283057, 0.223776, 0.173336], 0.297875),
                ([0.0; 3], 0.0),
                ([16.7139, 15.2054, 14.1998], 6.12859),
            ],
            [   // denser_outside
                ([0.148746, 0.116915, 0.100999], 0.23659),
                ([0.363557, 0.320627, 0.296843], 0.158837),
                ([0.00534739; 3], 0.0103892),
                ([1.66573, 1.46904, 1.36006], 5.21443),
                ([0.0; 3], 0.0),
                ([14.5788, 14.5597, 14.5502], 3.45597),
            ],
        ];
        let close = |a: f32, b: f32| (a - b).abs() <= 2e-4 * b.abs() + 1e-7;
        for ((name, d), expected) in transmission_configs().into_iter().zip(expected) {
            let b = d.evaluate(&TextureContext::default());
            for ((wo, wi), (f, p)) in pairs.into_iter().zip(expected) {
                let (ours, pdf) = (b.eval(wo, wi, R), b.pdf(wo, wi, R));
                assert!(
                    (0..3).all(|c| close(ours[c], f[c])) && close(pdf, p),
                    "{name} {wo} {wi}: {ours:?} {pdf} vs {f:?} {p}"
                );
            }
        }
        // Importance transport (no 1/η²), through the mixed configuration's two refractions.
        let b = everything().evaluate(&TextureContext::default());
        for ((wo, wi), f) in [(pairs[1], [17.5468, 13.8720, 10.7452]), (pairs[3], [0.134629, 0.106433, 0.0824430])] {
            let ours = b.eval(wo, wi, I);
            assert!((0..3).all(|c| close(ours[c], f[c])), "{ours:?} vs {f:?}");
        }
    }

    /// glTF's anisotropy on a white metal (F = 1): f = D·G/(4 cos θo cos θi) of GGX with
    /// α_t = lerp(r², 1, s²) along the direction t = (cos φ, sin φ) and α_b = r² along n × t,
    /// written out here in coordinates along t and n × t; strength 0 is the isotropic lobe.
    #[test]
    fn gltf_anisotropy_follows_the_extension() {
        let (r, s, phi) = (0.4f32, 0.8f32, 0.6f32);
        let metal = |a: Option<GltfAnisotropy>| PrincipledDesc {
            metallic: Texture::value(1.0),
            base_color: Texture::value(1.0),
            roughness: Texture::value(r),
            gltf_anisotropy: a,
            ..PrincipledDesc::mitsuba_default()
        };
        let b = metal(Some(gltf_anisotropy(s, phi))).evaluate(&TextureContext::default());
        let (at, ab) = (r * r + (1.0 - r * r) * s * s, r * r);
        let (t, bt) = (Vec3::new(phi.cos(), phi.sin(), 0.0), Vec3::new(-phi.sin(), phi.cos(), 0.0));
        let lobe = |v: Vec3| Vec3::new(v.dot(t), v.dot(bt), v.z);
        let d = |m: Vec3| {
            let m = lobe(m);
            let e = (m.x / at).powi(2) + (m.y / ab).powi(2) + m.z * m.z;
            1.0 / (PI * at * ab * e * e)
        };
        let g1 = |w: Vec3| {
            let w = lobe(w);
            let a2_tan2 = ((w.x * at).powi(2) + (w.y * ab).powi(2)) / (w.z * w.z);
            2.0 / (1.0 + (1.0 + a2_tan2).sqrt())
        };
        let mut rng = Pcg32::new(47, 2);
        for _ in 0..2000 {
            let wo = sample_cosine_hemisphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            let wi = sample_cosine_hemisphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            let m = (wo + wi).normalize();
            let expect = d(m) * g1(wo) * g1(wi) / (4.0 * wo.z * wi.z);
            let f = b.eval(wo, wi, R);
            assert!((f.g - expect).abs() <= 2e-4 * expect.max(1e-3), "{f:?} vs {expect} at {wo} {wi}");
        }
        // The peak runs along t: reflections spread further along t than across it.
        let wo = dir(0.0, 0.0, 1.0);
        let tilt = |v: Vec3| (Vec3::Z * 0.9 + v * 0.44).normalize();
        assert!(b.eval(wo, tilt(t), R).g > 2.0 * b.eval(wo, tilt(bt), R).g);
        // Strength 0: the isotropic lobe of α = r², the principled one without the extension.
        let iso = metal(Some(gltf_anisotropy(0.0, phi))).evaluate(&TextureContext::default());
        let plain = metal(None).evaluate(&TextureContext::default());
        let (wo, wi) = (dir(0.3, -0.2, 0.9), dir(-0.5, 0.1, 0.7));
        let (a, c) = (iso.eval(wo, wi, R).g, plain.eval(wo, wi, R).g);
        assert!((a - c).abs() <= 1e-5 * c, "{a} vs {c}");
    }

    /// Diffuse transmission alone (no specular weight, white transmission colour C): f is
    /// C/π behind and 0 in front, so the albedo is C exactly; estimated from 10⁵ samples
    /// within 4σ. With a share 0.6 the reflected diffuse part keeps 0.4 of its weight.
    #[test]
    fn gltf_diffuse_transmission_sends_its_share_through() {
        let color = Rgb::new(0.8, 0.5, 0.2);
        let d = PrincipledDesc {
            spec_weight: Texture::value(0.0),
            base_color: Texture::value(1.0),
            gltf_diffuse_transmission: Texture::value(1.0),
            gltf_diffuse_transmission_color: Texture::Constant(color),
            ..PrincipledDesc::mitsuba_default()
        };
        let b = d.evaluate(&TextureContext::default());
        assert!(b.flags().is_transmission());
        let wo = dir(0.3, -0.2, 0.8);
        let (wi_back, wi_front) = (dir(-0.4, 0.1, -0.7), dir(-0.4, 0.1, 0.7));
        let f = b.eval(wo, wi_back, R);
        assert!((0..3).all(|c| (f[c] - color[c] * FRAC_1_PI).abs() < 1e-6), "{f:?}");
        assert!(b.eval(wo, wi_front, R).is_black() && b.eval(-wo, -wi_back, R).is_black());
        let mut rng = Pcg32::new(53, 7);
        let n = 100_000;
        let mut w = [Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n)];
        for _ in 0..n {
            let s = b.sample(wo, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()), R);
            let weight = s.map_or(Rgb::BLACK, |s| s.f * (s.wi.z.abs() / s.pdf));
            for c in 0..3 {
                w[c].push(weight[c] as f64);
            }
        }
        for c in 0..3 {
            let mean = w[c].iter().sum::<f64>() / n as f64;
            let var = w[c].iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
            let err = (var / n as f64).sqrt();
            assert!((mean - color[c] as f64).abs() < 4.0 * err, "channel {c}: {mean} ± {err} vs {}", color[c]);
        }
        // Reflection keeps 1 − share of the diffuse lobe.
        let plain = PrincipledDesc { gltf_diffuse_transmission: Texture::value(0.0), ..diffuse_through() };
        let (a, c) = (
            diffuse_through().evaluate(&TextureContext::default()).eval(wo, wi_front, R),
            plain.evaluate(&TextureContext::default()).eval(wo, wi_front, R),
        );
        let spec_only = PrincipledDesc { base_color: Texture::value(0.0), ..plain.clone() };
        let s = spec_only.evaluate(&TextureContext::default()).eval(wo, wi_front, R);
        for ch in 0..3 {
            let expect = s[ch] + 0.4 * (c[ch] - s[ch]);
            assert!((a[ch] - expect).abs() < 1e-5 * expect.max(1.0), "{a:?} vs {expect}");
        }
    }

    #[test]
    fn consistency_and_reciprocity() {
        for (_, d) in configs() {
            let b = d.evaluate(&TextureContext::default());
            check_consistency(
                |wo, uc, u| b.sample(wo, uc, u, R),
                |wo, wi| b.eval(wo, wi, R),
                |wo, wi| b.pdf(wo, wi, R),
            );
            check_reciprocity(|wo, wi| b.eval(wo, wi, R));
        }
        // lightpath's glTF extension of the model (`spec_weight`, `spec_color`) with every
        // lobe on: sampling and evaluation still agree, reflection stays reciprocal.
        let d = PrincipledDesc {
            spec_weight: Texture::value(0.6),
            spec_color: Texture::Constant(Rgb::new(1.5, 0.7, 0.2)),
            ..everything()
        };
        let b = d.evaluate(&TextureContext::default());
        check_consistency(|wo, uc, u| b.sample(wo, uc, u, R), |wo, wi| b.eval(wo, wi, R), |wo, wi| b.pdf(wo, wi, R));
        check_reciprocity(|wo, wi| b.eval(wo, wi, R));
        // And with the thin film (`KHR_materials_iridescence`) on every Fresnel part: the film
        // depends on wo·h = wi·h only, so reflection stays reciprocal.
        let d = PrincipledDesc {
            iridescence: Texture::value(0.8),
            iridescence_eta: 1.8,
            iridescence_thickness: Texture::value(350.0),
            ..d
        };
        let b = d.evaluate(&TextureContext::default());
        check_consistency(|wo, uc, u| b.sample(wo, uc, u, R), |wo, wi| b.eval(wo, wi, R), |wo, wi| b.pdf(wo, wi, R));
        check_reciprocity(|wo, wi| b.eval(wo, wi, R));
    }

    /// The film replaces the Fresnel factor of the main reflection, mixed by its weight: with
    /// a black base (dielectric reflection only) at mirrored `wo`, `wi` (h = +z), f is
    /// lerp(F(wo.z), F_film(wo.z, F0 = R0), w)·D·G/(4 cos²) per channel; weight 0 or thickness
    /// 0 leaves the BSDF exactly as without the film; the pdf never changes.
    #[test]
    fn iridescence_mixes_the_film_fresnel() {
        let (wo, wi) = (dir(0.6, 0.0, 0.8), dir(-0.6, 0.0, 0.8));
        let black =
            || PrincipledDesc { base_color: Texture::value(0.0), eta: 1.5, ..PrincipledDesc::mitsuba_default() };
        let ctx = TextureContext::default();
        let plain = black().evaluate(&ctx);
        let f_plain = plain.eval(wo, wi, R);
        let f_diel = fresnel_dielectric(wo.z, 1.5).0;
        let film = ThinFilm { thickness: 300.0, eta: 1.8 };
        let with = |weight: f32, thickness: f32| PrincipledDesc {
            iridescence: Texture::value(weight),
            iridescence_eta: film.eta,
            iridescence_thickness: Texture::value(thickness),
            ..black()
        };
        let f_film = film.reflectance(wo.z, Rgb::splat(0.04));
        let f = with(0.5, film.thickness).evaluate(&ctx).eval(wo, wi, R);
        for c in 0..3 {
            let expect = f_plain[c] / f_diel * (f_diel + 0.5 * (f_film[c] - f_diel));
            assert!((f[c] - expect).abs() < 1e-5 * expect, "{f:?} vs {expect}");
        }
        // The film colours the reflection (the base Fresnel alone is grey).
        assert!((f.r - f.g).abs() > 0.1 * f.g, "{f:?}");
        assert_eq!(with(0.0, 300.0).evaluate(&ctx).eval(wo, wi, R), f_plain);
        assert_eq!(with(1.0, 0.0).evaluate(&ctx).eval(wo, wi, R), f_plain);
        assert_eq!(with(1.0, 300.0).evaluate(&ctx).pdf(wo, wi, R), plain.pdf(wo, wi, R));
        // A metal's film sits on its base colour as F0.
        let metal = |weight: f32| PrincipledDesc {
            metallic: Texture::value(1.0),
            base_color: Texture::Constant(Rgb::new(0.9, 0.6, 0.3)),
            ..with(weight, film.thickness)
        };
        let (f0, f1) = (metal(0.0).evaluate(&ctx).eval(wo, wi, R), metal(1.0).evaluate(&ctx).eval(wo, wi, R));
        let f_film = film.reflectance(wo.z, Rgb::new(0.9, 0.6, 0.3));
        let schlick_c = |c: f32| c + (1.0 - c) * (1.0 - wo.z).powi(5);
        for (c, base) in [0.9f32, 0.6, 0.3].into_iter().enumerate() {
            let expect = f0[c] / schlick_c(base) * f_film[c];
            assert!((f1[c] - expect).abs() < 1e-5 * expect.max(1e-6), "{f1:?} vs {expect}");
        }
    }

    /// Energy only where the model is bounded: a pure metal (metallic = 1: GGX with Schlick
    /// Fresnel ≤ 1, single scattering). Diffuse + retro + sheen are not coupled to the
    /// specular and can exceed 1.
    #[test]
    fn metal_energy() {
        for r in [0.1, 0.5, 1.0] {
            let d = PrincipledDesc {
                metallic: Texture::value(1.0),
                roughness: Texture::value(r),
                base_color: Texture::value(1.0),
                ..PrincipledDesc::mitsuba_default()
            };
            let b = d.evaluate(&TextureContext::default());
            for wo in grazing_wos() {
                let a = albedo(wo, |wo, uc, u| b.sample(wo, uc, u, R));
                assert!(a.max_component() <= 1.01, "roughness {r}: albedo {a:?} at {wo}");
            }
        }
    }

    #[test]
    fn specular_parameter_maps_to_eta() {
        assert!((eta_from_specular(0.5) - 1.5).abs() < 1e-6);
        let d = PrincipledDesc::mitsuba_default().evaluate(&TextureContext::default());
        assert!(d.eval(-Vec3::Z, Vec3::Z, R).is_black() && d.pdf(Vec3::Z, -Vec3::Z, R) == 0.0);
    }

    /// `spec_weight` scales the dielectric reflection and `spec_color` moves its normal-incidence
    /// reflectance from R0 to R0·c along Schlick's curve: with a black base (no diffuse or
    /// sheen) and mirrored `wo`, `wi` (h = +z, wo·h = wo.z), f is exactly
    /// k·[F(wo.z) + (R0·c − R0)(1 − (1 − wo.z)⁵)]·D·G/(4 cos²), per channel.
    #[test]
    fn specular_weight_and_colour_follow_khr_materials_specular() {
        let (wo, wi) = (dir(0.6, 0.0, 0.8), dir(-0.6, 0.0, 0.8));
        let black =
            || PrincipledDesc { base_color: Texture::value(0.0), eta: 1.5, ..PrincipledDesc::mitsuba_default() };
        let plain = black().evaluate(&TextureContext::default()).eval(wo, wi, R);
        assert!(plain.r > 0.0 && plain.r == plain.g && plain.g == plain.b);
        let color = Rgb::new(2.0, 1.0, 0.25);
        let d = PrincipledDesc { spec_weight: Texture::value(0.5), spec_color: Texture::Constant(color), ..black() };
        let f = d.evaluate(&TextureContext::default()).eval(wo, wi, R);
        let f_diel = fresnel_dielectric(wo.z, 1.5).0;
        let r0 = 0.04f32;
        let w = 1.0 - (1.0 - wo.z).powi(5);
        for (got, c) in [(f.r, color.r), (f.g, color.g), (f.b, color.b)] {
            let expect = plain.r / f_diel * 0.5 * (f_diel + (r0 * c - r0) * w);
            assert!((got - expect).abs() < 1e-5 * expect, "{got} vs {expect}");
        }
        // The reflectance saturates at 1.
        let d = PrincipledDesc { spec_color: Texture::value(100.0), ..black() };
        let f = d.evaluate(&TextureContext::default()).eval(wo, wi, R).r;
        let expect = plain.r / f_diel * (f_diel + (1.0 - r0) * w);
        assert!((f - expect).abs() < 1e-5 * expect, "{f} vs {expect}");
    }

    /// GTR1 is normalised: ∫ D cos θ dω = 1.
    #[test]
    fn gtr1_normalised() {
        for alpha in [0.1f32, 0.03] {
            let g = Gtr1 { alpha };
            let n = 200_000;
            let s: f64 = (0..n)
                .map(|i| {
                    let c = (i as f64 + 0.5) / n as f64;
                    g.pdf(Vec3::new((1.0 - c * c).sqrt() as f32, 0.0, c as f32)) as f64 * 2.0 * std::f64::consts::PI
                        / n as f64
                })
                .sum();
            assert!((s - 1.0).abs() < 2e-3, "alpha {alpha}: {s}");
        }
    }
}
