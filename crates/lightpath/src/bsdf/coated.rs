//! pbrt-v4's `coateddiffuse` and `coatedconductor`: a Lambertian or a metal base under a
//! smooth or rough dielectric coat, with an optional homogeneous scattering medium of thickness
//! `thickness` between them, evaluated by pbrt-v4's stochastic layered BSDF
//! (`LayeredBxDF<DielectricBxDF, DiffuseBxDF | ConductorBxDF, true>`, pbrt-v4 §14.3, after Guo
//! et al. 2018, "Position-Free Monte Carlo Simulation for Arbitrary Layered BSDFs").
//!
//! The metal base is pbrt-v4's `ConductorBxDF`: the complex Fresnel term of η + ik divided by
//! the coat's index (the metal sits in the coat's medium, as pbrt's `CoatedConductorMaterial`
//! has it), GGX with pbrt's height-correlated masking, or a mirror where max(αx, αy) < 10⁻³.
//!
//! Nothing is precomputed: [`eval`](Coated::eval) estimates f(wo, wi) with `samples`
//! random walks between the interfaces, connecting each walk vertex to `wi` through the coat
//! (next-event estimation, MIS-weighted against continuing the walk); [`pdf`](Coated::pdf)
//! estimates the density of the single- and triple-scattering events and mixes it with a
//! uniform density (10 %, so it is positive wherever f may be); [`sample`](Coated::sample)
//! follows one random walk and returns its throughput. The walks are driven by a PCG32 seeded
//! from a hash of the directions (of `wo` and `wi` for `eval` and `pdf`, of `wo` and the sample's
//! random numbers for `sample`), exactly where pbrt seeds its `RNG`, so `eval` and `pdf` are
//! deterministic functions of their arguments, as MIS needs. Within a walk the medium has
//! σt = 1 per unit thickness, scatters with probability `albedo` and the Henyey–Greenstein phase
//! function of asymmetry `g`, and walks end after `max_depth` events or by Russian roulette once
//! the throughput falls below 0.25 after the fourth event.
//!
//! This is pbrt's algorithm specialised to its two coated instances: the BSDF is two-sided
//! (a `wo` below the surface is mirrored, with `wi`, to above), so light always enters and
//! leaves through the coat, and the branches of the general layered BSDF that transmit through
//! the base are left out since neither base transmits (pbrt's walks there end at their first
//! step, giving f = 0, and its pdf keeps only the uniform part). Connections to a mirror base,
//! and MIS weights against one, are skipped as pbrt skips them for specular interfaces.
//!
//! **One deviation from pbrt-v4.** Where a walk vertex connects to `wi` through a rough coat,
//! two strategies find the same inner direction v: sampling the coat's transmission from `wi`
//! (density `pdf_coat(wi → −v)`), or continuing the walk (the base's or the phase function's
//! density of v). pbrt weights the second strategy's contribution with `pdf_coat(−v → wi)`, the
//! density of the reverse transmission, so the two power-heuristic weights do not sum to one
//! and its f estimate is biased (by 7 % in a cone of `sample_weights_agree_with_eval`'s first
//! case, where `eval` and `sample` then disagree by 7σ). lightpath uses `pdf_coat(wi → −v)`
//! in both weights, which makes `eval` unbiased and consistent with `sample`.
//!
//! **A path pbrt's estimate leaves out.** Between a smooth coat and a mirror base, light
//! scattered by the medium toward the base, reflected by the mirror and leaving through the
//! coat is found by no strategy of pbrt's `f`: the walk only reflects at the coat, and the
//! connections to `wi` from the base and after it are skipped as specular; nor is light that
//! reflects inside the coat on its way out and returns by the mirror. pbrt's `f`, and the
//! next-event estimation that uses it, then misses that light (a furnace of such a coat over a
//! lossless metal renders 0.7 instead of 1). lightpath connects each scattering event to the
//! coat's presampled transmission by all these specular chains at once, their geometric
//! series in closed form, with weight 1 since no other strategy finds them; its walks
//! (`sample`) were already complete.
//!
//! **Sample records.** pbrt marks a layered sample's pdf as only *proportional* to the true
//! density, and its path tracer then takes the MIS density from `PDF(wo, wi)`. lightpath's
//! integrator always uses `BsdfSample::pdf`, so [`sample`](Coated::sample) returns the
//! walk's weight folded into `f`: `f = (walk f / walk pdf) · pdf(wo, wi)` and `pdf = pdf(wo,
//! wi)`, which gives the integrator the same throughput `f·|cos θ|/pdf` and the same MIS
//! density pbrt uses. `f` of a sample is therefore not `eval(wo, wi)` (which is another
//! estimate), and [`Bsdf::is_stochastic`](super::Bsdf::is_stochastic) tells callers such as
//! `blendbsdf` not to assume it is. Delta samples (the smooth coat's mirror reflection) are
//! returned as the coat produces them.

use super::dielectric::inside_index;
use super::layer_interface::{LayerInterface, Lobes};
use super::microfacet::{Masking, Microfacet};
use super::{BsdfFlags, BsdfSample, Conductor, ConductorFresnel, RoughConductor, TransportMode};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::sampler::{mix_bits, Pcg32};
use crate::sampling::{
    cosine_hemisphere_pdf, henyey_greenstein, power_heuristic, sample_cosine_hemisphere, sample_exponential,
    sample_henyey_greenstein, uniform_sphere_pdf,
};
use crate::spectrum::Dispersion;
use crate::texture::{Texture, TextureContext};
use std::f32::consts::FRAC_1_PI;
use std::sync::Arc;

/// Roughness below which pbrt-v4 treats a microfacet interface as perfectly smooth.
const SMOOTH_ALPHA: f32 = 1e-3;

/// The base under the coat, as a scene describes it.
#[derive(Clone, Debug, PartialEq)]
pub enum CoatedBase {
    /// pbrt's `coateddiffuse`: a Lambertian of albedo `reflectance` (clamped to [0, 1] per
    /// channel).
    Diffuse {
        /// The albedo.
        reflectance: Texture,
    },
    /// pbrt's `coatedconductor`: a metal of complex index η + ik relative to the outside (the
    /// coat's index divides it when evaluated), GGX α along the tangent and the bitangent.
    Conductor {
        /// Real part of the index (a colour texture).
        eta: Texture,
        /// Extinction coefficient (a colour texture).
        k: Texture,
        /// GGX α along the tangent (scalar lookup).
        alpha_u: Texture,
        /// GGX α along the bitangent (scalar lookup).
        alpha_v: Texture,
    },
}

/// Parameters of pbrt-v4's `coateddiffuse` and `coatedconductor` materials, roughness already
/// mapped to GGX α.
#[derive(Clone, Debug, PartialEq)]
pub struct CoatedDesc {
    /// What lies under the coat.
    pub base: CoatedBase,
    /// GGX α of the coat along the tangent (scalar lookup).
    pub alpha_u: Texture,
    /// GGX α of the coat along the bitangent (scalar lookup).
    pub alpha_v: Texture,
    /// Thickness of the medium between coat and base, in units of its mean free path
    /// (scalar lookup; pbrt's default 0.01).
    pub thickness: Texture,
    /// Index of refraction of the coat (relative to the outside; 0 is read as 1, as pbrt does).
    pub eta: f32,
    /// The coat's index by wavelength, for paths that have fixed one ([`crate::spectrum`]);
    /// `eta` for the others.
    pub dispersion: Option<Arc<Dispersion>>,
    /// Single-scattering albedo of the medium (clamped to [0, 1]; 0: absorbing only).
    pub albedo: Texture,
    /// Henyey–Greenstein asymmetry of the medium (scalar lookup, clamped to [−1, 1]).
    pub g: Texture,
    /// Longest random walk, in scattering events (pbrt's `maxdepth`, default 10).
    pub max_depth: u32,
    /// Random walks per `eval`/`pdf` estimate (pbrt's `nsamples`, default 1).
    pub samples: u32,
}

impl CoatedDesc {
    /// The BSDF with its textures evaluated at `ctx`.
    pub fn evaluate(&self, ctx: &TextureContext) -> Coated {
        let clamp01 = |c: Rgb| c.map(|v| v.clamp(0.0, 1.0));
        let eta = match inside_index(self.eta, &self.dispersion, ctx) {
            0.0 => 1.0,
            eta => eta,
        };
        let base = match &self.base {
            CoatedBase::Diffuse { reflectance } => Base::Diffuse(clamp01(reflectance.eval(ctx))),
            CoatedBase::Conductor { eta: metal_eta, k, alpha_u, alpha_v } => {
                let fresnel = ConductorFresnel::Complex { eta: metal_eta.eval(ctx) / eta, k: k.eval(ctx) / eta };
                let (ax, ay) = (alpha_u.eval_f32(ctx), alpha_v.eval_f32(ctx));
                if ax.max(ay) < SMOOTH_ALPHA {
                    Base::Mirror(Conductor::new(fresnel, Rgb::WHITE))
                } else {
                    Base::Metal(
                        RoughConductor::new(Microfacet::ggx(ax, ay), fresnel, Rgb::WHITE)
                            .with_masking(Masking::HeightCorrelated),
                    )
                }
            }
        };
        Coated {
            coat: LayerInterface::new(eta, self.alpha_u.eval_f32(ctx), self.alpha_v.eval_f32(ctx)),
            base,
            thickness: self.thickness.eval_f32(ctx).max(f32::MIN_POSITIVE),
            albedo: clamp01(self.albedo.eval(ctx)),
            g: self.g.eval_f32(ctx).clamp(-1.0, 1.0),
            max_depth: self.max_depth,
            samples: self.samples.max(1),
        }
    }
}

/// The base of a coated BSDF at one point. Directions are in the layer's frame, pointing up
/// from the base (the walk reaches it travelling down).
#[derive(Clone, Debug)]
enum Base {
    /// Lambertian of this albedo.
    Diffuse(Rgb),
    /// A smooth metal.
    Mirror(Conductor),
    /// A rough metal.
    Metal(RoughConductor),
}

impl Base {
    fn is_specular(&self) -> bool {
        matches!(self, Base::Mirror(_))
    }

    fn f(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        match self {
            Base::Diffuse(rho) if wo.z * wi.z > 0.0 => *rho * FRAC_1_PI,
            Base::Diffuse(_) | Base::Mirror(_) => Rgb::BLACK,
            Base::Metal(m) => m.eval(wo, wi, mode),
        }
    }

    fn pdf(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> f32 {
        match self {
            Base::Diffuse(_) if wo.z * wi.z > 0.0 => cosine_hemisphere_pdf(wi.z.abs()),
            Base::Diffuse(_) | Base::Mirror(_) => 0.0,
            Base::Metal(m) => m.pdf(wo, wi, mode),
        }
    }

    /// A reflection off the base (the Lambertian's cosine-weighted, on `wo`'s side).
    fn sample(&self, wo: Vec3, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        match self {
            Base::Diffuse(rho) => {
                let w = sample_cosine_hemisphere(u);
                let wi = if wo.z < 0.0 { Vec3::new(w.x, w.y, -w.z) } else { w };
                Some(BsdfSample {
                    wi,
                    f: *rho * FRAC_1_PI,
                    pdf: cosine_hemisphere_pdf(w.z),
                    flags: BsdfFlags::REFLECTION | BsdfFlags::DIFFUSE,
                    eta: 1.0,
                })
            }
            // Neither metal reads a lobe number.
            Base::Mirror(m) => m.sample(wo, 0.0, u, mode),
            Base::Metal(m) => m.sample(wo, 0.0, u, mode),
        }
    }
}

/// A coated BSDF at one point (see the module docs).
#[derive(Clone, Debug)]
pub struct Coated {
    coat: LayerInterface,
    base: Base,
    thickness: f32,
    albedo: Rgb,
    g: f32,
    max_depth: u32,
    samples: u32,
}

/// A seed from the bits of some floats, for the walks' random numbers.
fn seed(values: &[f32]) -> u64 {
    values.iter().fold(0x9e37_79b9_7f4a_7c15u64, |h, v| mix_bits(h ^ v.to_bits() as u64))
}

/// The walks' uniform random numbers in [0, 1).
struct Walk(Pcg32);

impl Walk {
    fn new(a: &[f32], b: &[f32]) -> Walk {
        Walk(Pcg32::new(seed(a), seed(b)))
    }
    fn next(&mut self) -> f32 {
        self.0.next_f32()
    }
    fn next_2d(&mut self) -> Vec2 {
        let x = self.next();
        Vec2::new(x, self.next())
    }
}

fn reverse(mode: TransportMode) -> TransportMode {
    match mode {
        TransportMode::Radiance => TransportMode::Importance,
        TransportMode::Importance => TransportMode::Radiance,
    }
}

/// True when the sample exists and can carry light (pbrt's `!bs || !bs->f || bs->pdf == 0 ||
/// bs->wi.z == 0` test, inverted).
fn usable(s: &Option<BsdfSample>) -> bool {
    s.as_ref().is_some_and(|s| !s.f.is_black() && s.pdf > 0.0 && s.wi.z != 0.0)
}

impl Coated {
    /// Transmittance of the medium over a vertical distance `dz` along `w` (σt = 1).
    fn tr(dz: f32, w: Vec3) -> f32 {
        if dz.abs() <= f32::MIN_POSITIVE {
            1.0
        } else {
            (-(dz / w.z).abs()).exp()
        }
    }

    fn scatters(&self) -> bool {
        !self.albedo.is_black()
    }

    /// pbrt's two-sidedness: a `wo` below the surface is mirrored above, with `wi`.
    fn upper(wo: Vec3, wi: Vec3) -> (Vec3, Vec3) {
        if wo.z < 0.0 {
            (-wo, -wi)
        } else {
            (wo, wi)
        }
    }

    /// pbrt's flags of a layered BSDF: reflection; a delta lobe when the coat is smooth; a
    /// diffuse one for a Lambertian base or a scattering medium, else a glossy one unless both
    /// interfaces are smooth.
    pub fn flags(&self) -> BsdfFlags {
        let specular = if self.coat.is_specular() { BsdfFlags::SPECULAR } else { BsdfFlags::NONE };
        let spread = if matches!(self.base, Base::Diffuse(_)) || self.scatters() {
            BsdfFlags::DIFFUSE
        } else if !(self.coat.is_specular() && self.base.is_specular()) {
            BsdfFlags::GLOSSY
        } else {
            BsdfFlags::NONE
        };
        BsdfFlags::REFLECTION | specular | spread
    }

    /// A stochastic estimate of f(wo, wi) without the cosine (pbrt-v4's `LayeredBxDF::f`).
    pub fn eval(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        let (wo, wi) = Self::upper(wo, wi);
        // The base transmits nothing, so light leaves on the side it entered.
        if wi.z <= 0.0 {
            return Rgb::BLACK;
        }
        let n = self.samples as f32;
        let (top, exit_z) = (&self.coat, self.thickness);
        // Reflection at the coat itself.
        let mut f = Rgb::splat(n * top.eval(wo, wi, mode));
        let mut rng = Walk::new(&wo.to_array(), &wi.to_array());
        for _ in 0..self.samples {
            // Enter through the coat, and sample the virtual light's path in from wi.
            let wos = top.sample(wo, rng.next(), rng.next_2d(), mode, Lobes::Transmission);
            if !usable(&wos) {
                continue;
            }
            let wis = top.sample(wi, rng.next(), rng.next_2d(), reverse(mode), Lobes::Transmission);
            if !usable(&wis) {
                continue;
            }
            let (wos, wis) = (wos.unwrap(), wis.unwrap());
            let mut beta = wos.f * (wos.wi.z.abs() / wos.pdf);
            let mut z = self.thickness;
            let mut w = wos.wi;
            for depth in 0..self.max_depth {
                // Russian roulette on a small throughput.
                if depth > 3 && beta.max_component() < 0.25 {
                    let q = (1.0 - beta.max_component()).max(0.0);
                    if rng.next() < q {
                        break;
                    }
                    beta /= 1.0 - q;
                }
                if !self.scatters() {
                    // Cross to the other interface through the absorbing medium.
                    z = if z == self.thickness { 0.0 } else { self.thickness };
                    beta *= Self::tr(self.thickness, w);
                } else {
                    let zp = {
                        let dz = sample_exponential(rng.next(), 1.0 / w.z.abs());
                        if w.z > 0.0 {
                            z + dz
                        } else {
                            z - dz
                        }
                    };
                    if zp == z {
                        continue;
                    }
                    if 0.0 < zp && zp < self.thickness {
                        // A scattering event in the medium: connect to wi through the coat
                        // (between a smooth coat and a mirror, by every specular chain; see
                        // the module docs)...
                        if let Some(chains) = self.specular_chains(w, zp, &wis, mode) {
                            f += beta * self.albedo * chains;
                        } else {
                            let phase = henyey_greenstein((-w).dot(-wis.wi), self.g);
                            let wt = if top.is_specular() { 1.0 } else { power_heuristic(wis.pdf, phase) };
                            f += beta * self.albedo * (phase * wt * Self::tr(zp - exit_z, wis.wi) / wis.pdf) * wis.f;
                        }
                        // ...and continue in a direction drawn from the phase function.
                        let wp = sample_henyey_greenstein(-w, self.g, rng.next_2d());
                        let pdf_p = henyey_greenstein((-w).dot(wp), self.g);
                        if pdf_p == 0.0 || wp.z == 0.0 {
                            continue;
                        }
                        beta *= self.albedo;
                        w = wp;
                        z = zp;
                        // Leaving toward the coat: the continued direction may exit there.
                        if ((z < exit_z && w.z > 0.0) || (z > exit_z && w.z < 0.0)) && !top.is_specular() {
                            let f_exit = top.eval(-w, wi, mode);
                            if f_exit > 0.0 {
                                // The density with which the wis strategy finds −w (see the module docs).
                                let wt = power_heuristic(pdf_p, top.pdf(wi, -w, Lobes::Transmission));
                                f += beta * (Self::tr(zp - exit_z, wp) * f_exit * wt);
                            }
                        }
                        continue;
                    }
                    z = zp.clamp(0.0, self.thickness);
                }
                if z == exit_z {
                    // Internal reflection at the coat.
                    let bs = top.sample(-w, rng.next(), rng.next_2d(), mode, Lobes::Reflection);
                    if !usable(&bs) {
                        break;
                    }
                    let bs = bs.unwrap();
                    beta *= bs.f * (bs.wi.z.abs() / bs.pdf);
                    w = bs.wi;
                } else {
                    // At the base: connect to wi along the presampled path through the coat...
                    let base = &self.base;
                    if !base.is_specular() {
                        let wt =
                            if top.is_specular() { 1.0 } else { power_heuristic(wis.pdf, base.pdf(-w, -wis.wi, mode)) };
                        f += beta
                            * base.f(-w, -wis.wi, mode)
                            * (wis.wi.z.abs() * wt * Self::tr(self.thickness, wis.wi) / wis.pdf)
                            * wis.f;
                    }
                    // ...then reflect off it...
                    let bs = base.sample(-w, rng.next_2d(), mode);
                    if !usable(&bs) {
                        break;
                    }
                    let bs = bs.unwrap();
                    beta *= bs.f * (bs.wi.z.abs() / bs.pdf);
                    w = bs.wi;
                    // ...and connect to wi through the coat in the reflected direction.
                    if !top.is_specular() {
                        let f_exit = top.eval(-w, wi, mode);
                        if f_exit > 0.0 {
                            // As above: the density of the wis strategy, not of the reverse; a
                            // mirror's direction is found by no other strategy.
                            let wt = if base.is_specular() {
                                1.0
                            } else {
                                power_heuristic(bs.pdf, top.pdf(wi, -w, Lobes::Transmission))
                            };
                            f += beta * (Self::tr(self.thickness, bs.wi) * f_exit * wt);
                        }
                    }
                }
            }
        }
        f / n
    }

    /// Between a smooth coat and a mirror base, what a scattering event at height `z`
    /// (reached along `w`) sends out through the coat's presampled transmission `wis`: the
    /// light leaves along u = −`wis.wi` after any number of specular round trips (mirror
    /// reflectance F, internal coat reflectance R, transmittance T of the whole medium each
    /// way), starting up along u or down along u mirrored, so
    /// `(p(u)·T_up + p(u′)·T_down·F·T) / (1 − R·F·T²)` times the transmission; `None` for
    /// other layers, where no specular chain is missed.
    fn specular_chains(&self, w: Vec3, z: f32, wis: &BsdfSample, mode: TransportMode) -> Option<Rgb> {
        if !(self.coat.is_specular() && self.base.is_specular()) {
            return None;
        }
        let weight = |s: BsdfSample| s.f * (s.wi.z.abs() / s.pdf);
        let up = -wis.wi;
        let down = Vec3::new(up.x, up.y, -up.z);
        // The mirror seen from above (directions leave the base), and the coat from below.
        let mirror = weight(self.base.sample(-down, Vec2::ZERO, mode)?);
        let coat = self.coat.sample(wis.wi, 0.0, Vec2::ZERO, mode, Lobes::Reflection).map_or(Rgb::BLACK, weight);
        let t = Self::tr(self.thickness, wis.wi);
        let start_up = henyey_greenstein((-w).dot(up), self.g) * Self::tr(z - self.thickness, wis.wi);
        let start_down = henyey_greenstein((-w).dot(down), self.g) * Self::tr(z, down) * t;
        let round_trips = (coat * mirror * (t * t)).map(|x| 1.0 / (1.0 - x));
        Some((Rgb::splat(start_up) + mirror * start_down) * round_trips * wis.f * (1.0 / wis.pdf))
    }

    /// A stochastic estimate of the sampling density, mixed 9:1 with the uniform density
    /// (pbrt-v4's `LayeredBxDF::PDF`).
    pub fn pdf(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> f32 {
        let (wo, wi) = Self::upper(wo, wi);
        let mut sum = 0.0;
        if wi.z > 0.0 {
            let top = &self.coat;
            sum += self.samples as f32 * top.pdf(wo, wi, Lobes::Reflection);
            let mut rng = Walk::new(&wi.to_array(), &wo.to_array());
            for _ in 0..self.samples {
                // Transmission in, one reflection off the base, transmission out (TRT).
                let wos = top.sample(wo, rng.next(), rng.next_2d(), mode, Lobes::Transmission);
                let wis = top.sample(wi, rng.next(), rng.next_2d(), reverse(mode), Lobes::Transmission);
                let ok = |s: &Option<BsdfSample>| s.as_ref().is_some_and(|s| !s.f.is_black() && s.pdf > 0.0);
                if !(ok(&wos) && ok(&wis)) {
                    continue;
                }
                let (wos, wis) = (wos.unwrap(), wis.unwrap());
                let base = &self.base;
                if top.is_specular() {
                    sum += base.pdf(-wos.wi, -wis.wi, mode);
                    continue;
                }
                let rs = base.sample(-wos.wi, rng.next_2d(), mode);
                if !ok(&rs) {
                    continue;
                }
                let rs = rs.unwrap();
                let t_pdf = top.pdf(-rs.wi, wi, Lobes::All);
                if base.is_specular() {
                    sum += t_pdf;
                    continue;
                }
                // Both interfaces are non-specular: MIS between the two ways of closing the path.
                let r_pdf = base.pdf(-wos.wi, -wis.wi, mode);
                sum += power_heuristic(wis.pdf, r_pdf) * r_pdf;
                sum += power_heuristic(rs.pdf, t_pdf) * t_pdf;
            }
        }
        0.1 * uniform_sphere_pdf() + 0.9 * sum / self.samples as f32
    }

    /// One random walk through the layers (pbrt-v4's `LayeredBxDF::Sample_f`), returned as
    /// described in the module docs.
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        let s = self.walk(wo, uc, u, mode)?;
        if s.is_specular() {
            return Some(s);
        }
        let weight = s.f / s.pdf;
        let pdf = self.pdf(wo, s.wi, mode);
        (weight.is_finite() && pdf > 0.0).then(|| BsdfSample { f: weight * pdf, pdf, ..s })
    }

    /// pbrt's walk: the sample with the walk's own f and (proportional) pdf.
    fn walk(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        let flip = wo.z < 0.0;
        let wo = if flip { -wo } else { wo };
        let flip_wi = |w: Vec3| if flip { -w } else { w };
        // Scatter at the coat first; a reflection there is the whole sample.
        let bs = self.coat.sample(wo, uc, u, mode, Lobes::All);
        if !usable(&bs) {
            return None;
        }
        let bs = bs.unwrap();
        if bs.flags.contains(BsdfFlags::REFLECTION) {
            return Some(BsdfSample { wi: flip_wi(bs.wi), ..bs });
        }
        let mut w = bs.wi;
        let mut specular_path = bs.is_specular();
        let mut rng = Walk::new(&wo.to_array(), &[uc, u.x, u.y]);
        let mut f = bs.f * bs.wi.z.abs();
        let mut pdf = bs.pdf;
        let mut z = self.thickness;
        for depth in 0..self.max_depth {
            // Russian roulette on a small throughput.
            let rr_beta = f.max_component() / pdf;
            if depth > 3 && rr_beta < 0.25 {
                let q = (1.0 - rr_beta).max(0.0);
                if rng.next() < q {
                    return None;
                }
                pdf *= 1.0 - q;
            }
            if w.z == 0.0 {
                return None;
            }
            if self.scatters() {
                let dz = sample_exponential(rng.next(), 1.0 / w.z.abs());
                let zp = if w.z > 0.0 { z + dz } else { z - dz };
                if zp == z {
                    return None;
                }
                if 0.0 < zp && zp < self.thickness {
                    // Scatter in the medium.
                    let wp = sample_henyey_greenstein(-w, self.g, rng.next_2d());
                    let pdf_p = henyey_greenstein((-w).dot(wp), self.g);
                    if pdf_p == 0.0 || wp.z == 0.0 {
                        return None;
                    }
                    // The phase function is sampled exactly: p/pdf = 1.
                    f *= self.albedo * pdf_p;
                    pdf *= pdf_p;
                    specular_path = false;
                    w = wp;
                    z = zp;
                    continue;
                }
                z = zp.clamp(0.0, self.thickness);
            } else {
                z = if z == self.thickness { 0.0 } else { self.thickness };
                f *= Self::tr(self.thickness, w);
            }
            // Scatter at the interface reached: the base, or the coat from inside.
            let (uc, u) = (rng.next(), rng.next_2d());
            let bs =
                if z == 0.0 { self.base.sample(-w, u, mode) } else { self.coat.sample(-w, uc, u, mode, Lobes::All) };
            if !usable(&bs) {
                return None;
            }
            let bs = bs.unwrap();
            f *= bs.f;
            pdf *= bs.pdf;
            specular_path &= bs.is_specular();
            w = bs.wi;
            if bs.flags.contains(BsdfFlags::TRANSMISSION) {
                // Out through the coat, on the side of wo (the base does not transmit).
                let lobe = if specular_path { BsdfFlags::SPECULAR } else { BsdfFlags::GLOSSY };
                return Some(BsdfSample { wi: flip_wi(w), f, pdf, flags: BsdfFlags::REFLECTION | lobe, eta: 1.0 });
            }
            f *= bs.wi.z.abs();
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::fresnel::fresnel_dielectric;
    use crate::bsdf::{Blend, Sided};
    use crate::sampling::sample_uniform_sphere;
    use crate::scene::{BsdfDesc, MaterialDesc};
    use crate::testing::Chi2Test;

    const R: TransportMode = TransportMode::Radiance;

    /// A Lambertian base of albedo `rho`.
    fn lambert(rho: Rgb) -> CoatedBase {
        CoatedBase::Diffuse { reflectance: Texture::Constant(rho) }
    }

    /// A metal of index η + ik (relative to the outside) and GGX roughness `alpha`.
    fn metal(eta: Rgb, k: Rgb, alpha: f32) -> CoatedBase {
        let (eta, k, alpha) = (Texture::Constant(eta), Texture::Constant(k), Texture::value(alpha));
        CoatedBase::Conductor { eta, k, alpha_u: alpha.clone(), alpha_v: alpha }
    }

    /// Copper's index in linear sRGB (Mitsuba's `Cu` preset).
    fn copper(alpha: f32) -> CoatedBase {
        let (eta, k) = crate::bsdf::conductor_presets::conductor_preset("Cu").unwrap();
        metal(Rgb::from(eta), Rgb::from(k), alpha)
    }

    /// A coated BSDF over `base` with constant parameters.
    #[allow(clippy::too_many_arguments)]
    fn coated_on(
        base: CoatedBase,
        alpha: f32,
        eta: f32,
        thickness: f32,
        albedo: Rgb,
        g: f32,
        max_depth: u32,
        samples: u32,
    ) -> Coated {
        CoatedDesc {
            base,
            alpha_u: Texture::value(alpha),
            alpha_v: Texture::value(alpha),
            thickness: Texture::value(thickness),
            eta,
            dispersion: None,
            albedo: Texture::Constant(albedo),
            g: Texture::value(g),
            max_depth,
            samples,
        }
        .evaluate(&TextureContext::default())
    }

    fn dir(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3::new(x, y, z).normalize()
    }

    /// Mean and standard error of a sample.
    fn mean_and_error(values: &[f64]) -> (f64, f64) {
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
        (mean, (var / n).sqrt())
    }

    /// `k` independent single-walk estimates of channel `c` of f(wo, wi): the walks are seeded by
    /// the directions, so each estimate perturbs `wo` by ~10⁻⁶ rad (far below any variation of f).
    fn estimates(b: &Coated, wo: Vec3, wi: Vec3, k: usize, c: usize) -> Vec<f64> {
        let mut rng = Pcg32::new(0xfeed, 3);
        (0..k)
            .map(|_| {
                let jitter = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() - 0.5) * 2e-6;
                b.eval((wo + jitter).normalize(), wi, R)[c] as f64
            })
            .collect()
    }

    /// The cosine-weighted hemispherical average F̄ of the Fresnel reflectance of an interface
    /// of index η seen from inside, by the midpoint rule (independently of `plastic`'s fit).
    fn internal_fresnel_average(eta: f32) -> f32 {
        let n = 100_000;
        let sum: f64 = (0..n)
            .map(|i| {
                let mu = (i as f64 + 0.5) / n as f64;
                fresnel_dielectric(-mu as f32, eta).0 as f64 * 2.0 * mu
            })
            .sum();
        (sum / n as f64) as f32
    }

    /// The diffuse part of a smooth coat of index η over a Lambertian base of albedo ρ with
    /// nothing between them, summed over all internal bounces in closed form:
    /// `ρ / (1 − ρ F̄) · (1 − F(θo)) (1 − F(θi)) / (π η²)`, F̄ from
    /// [`internal_fresnel_average`].
    fn smooth_closed_form(rho: f32, eta: f32, f_bar: f32, wo: Vec3, wi: Vec3) -> f32 {
        let t = |w: Vec3| 1.0 - fresnel_dielectric(w.z, eta).0;
        rho / (1.0 - rho * f_bar) * t(wo) * t(wi) * FRAC_1_PI / (eta * eta)
    }

    /// With a smooth coat and nothing between coat and base, the walk's estimate converges to
    /// the closed form of the internal bounces. Tolerance: 4 standard errors of the mean of 4000
    /// independent single-walk estimates, plus the series truncated at 200 events.
    #[test]
    fn smooth_coat_matches_the_closed_form() {
        for (rho, eta) in [(0.8f32, 1.5f32), (0.3, 1.33), (1.0, 1.8)] {
            let b = coated_on(lambert(Rgb::splat(rho)), 0.0, eta, 0.0, Rgb::BLACK, 0.0, 200, 1);
            for (wo, wi) in [(dir(0.0, 0.0, 1.0), dir(0.5, 0.1, 0.7)), (dir(0.8, 0.0, 0.3), dir(-0.2, 0.4, 0.6))] {
                let (mean, err) = mean_and_error(&estimates(&b, wo, wi, 4000, 0));
                let expect = smooth_closed_form(rho, eta, internal_fresnel_average(eta), wo, wi) as f64;
                assert!(
                    (mean - expect).abs() < 4.0 * err + 1e-4 * expect,
                    "ρ {rho} η {eta}: {mean} ± {err} vs {expect}"
                );
            }
        }
    }

    /// The sampled non-delta directions of a white, lossless smooth coat follow the closed-form
    /// f·cos θi: every step of the walk is sampled in proportion to its throughput, so each
    /// sample weighs 1 and the sample density is f·cos θi itself (which integrates to 1 − F(θo),
    /// the mirror reflection taking the rest).
    #[test]
    fn smooth_coat_walk_samples_the_closed_form() {
        let b = coated_on(lambert(Rgb::WHITE), 0.0, 1.5, 0.0, Rgb::BLACK, 0.0, 200, 1);
        let f_bar = internal_fresnel_average(1.5);
        for (k, wo) in [dir(0.1, 0.2, 0.95), dir(0.8, -0.1, 0.35)].into_iter().enumerate() {
            Chi2Test::spherical(format!("coated_diffuse_smooth_{k}"))
                .test_count(2)
                .run_with_rng(
                    |rng| {
                        let s = b.walk(wo, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()), R)?;
                        (!s.is_specular()).then_some(s.wi)
                    },
                    |wi: Vec3| if wi.z > 0.0 { smooth_closed_form(1.0, 1.5, f_bar, wo, wi) * wi.z } else { 0.0 },
                )
                .assert_passed();
        }
    }

    /// White furnace at the BSDF level: the albedo (mean sample weight f·cos/pdf, 10⁵ samples)
    /// is 1 for lossless layers (white base, clear or white-scattering medium, smooth coat),
    /// where every walk weighs exactly 1 and only walks cut at `max_depth` are lost, and at most
    /// 1 + 4σ for lossy ones (rough coats lose the microfacets' multiple scattering, coloured
    /// bases and absorbing media absorb).
    #[test]
    fn furnace_albedo_at_most_one_and_lossless_keeps_it() {
        // A metal of index 0 + i reflects totally at every angle.
        let lossless_metal = || metal(Rgb::splat(0.0), Rgb::splat(1.0), 0.0);
        let lossless = [
            coated_on(lambert(Rgb::WHITE), 0.0, 1.5, 0.0, Rgb::BLACK, 0.0, 100, 1),
            coated_on(lambert(Rgb::WHITE), 0.0, 1.33, 1.0, Rgb::WHITE, 0.4, 400, 1),
            coated_on(lossless_metal(), 0.0, 1.5, 0.0, Rgb::BLACK, 0.0, 100, 1),
            coated_on(lossless_metal(), 0.0, 1.33, 1.0, Rgb::WHITE, 0.4, 400, 1),
        ];
        let lossy = [
            coated_on(lambert(Rgb::WHITE), 0.3, 1.5, 0.0, Rgb::BLACK, 0.0, 100, 1),
            coated_on(lambert(Rgb::new(0.8, 0.5, 0.2)), 0.2, 1.5, 0.01, Rgb::BLACK, 0.0, 10, 1),
            coated_on(lambert(Rgb::new(0.9, 0.7, 0.4)), 0.5, 1.5, 0.5, Rgb::new(0.8, 0.6, 0.9), -0.3, 10, 1),
            coated_on(metal(Rgb::splat(0.0), Rgb::splat(1.0), 0.3), 0.2, 1.5, 0.0, Rgb::BLACK, 0.0, 100, 1),
            coated_on(copper(0.2), 0.4, 1.5, 0.3, Rgb::splat(0.7), 0.2, 10, 1),
        ];
        let n = 100_000;
        let albedo = |b: &Coated, wo: Vec3| -> [(f64, f64); 3] {
            let mut rng = Pcg32::new(0xa1be, 11);
            let mut w = [Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n)];
            for _ in 0..n {
                let s = b.sample(wo, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()), R);
                let weight = s.map_or(Rgb::BLACK, |s| s.f * (s.wi.z.abs() / s.pdf));
                assert!(weight.is_finite());
                for c in 0..3 {
                    w[c].push(weight[c] as f64);
                }
            }
            w.map(|v| mean_and_error(&v))
        };
        for wo in [dir(0.0, 0.0, 1.0), dir(0.6, 0.3, 0.5), dir(0.9, 0.0, 0.08)] {
            for b in &lossless {
                for (mean, err) in albedo(b, wo) {
                    assert!(err < 1e-3 && mean > 0.995 && mean < 1.0 + 1e-5, "lossless albedo {mean} ± {err} at {wo}");
                }
            }
            for b in &lossy {
                for (mean, err) in albedo(b, wo) {
                    assert!(mean < 1.0 + 4.0 * err && mean > 0.0, "albedo {mean} ± {err} at {wo}");
                }
            }
        }
    }

    /// `sample` and `eval` describe the same BSDF where no closed form exists (rough coat,
    /// scattering medium, coloured base): for each of four cones of wi, the sample-weighted
    /// frequency E[w·1(wi ∈ cone)] and the eval integral ∫_cone f cos θi dω (estimated with
    /// cosine-distributed wi) agree within 4 combined standard errors.
    #[test]
    fn sample_weights_agree_with_eval() {
        let cases = [
            coated_on(lambert(Rgb::new(0.7, 0.4, 0.2)), 0.3, 1.5, 0.0, Rgb::BLACK, 0.0, 10, 1),
            coated_on(lambert(Rgb::new(0.6, 0.6, 0.3)), 0.15, 1.33, 0.4, Rgb::new(0.9, 0.5, 0.7), 0.5, 10, 1),
            coated_on(lambert(Rgb::splat(0.5)), 0.0, 1.5, 0.3, Rgb::splat(0.8), -0.4, 10, 1),
            // Metal bases: rough under rough, rough under smooth, a mirror under a rough coat,
            // and rough under rough with a scattering medium.
            coated_on(copper(0.3), 0.2, 1.5, 0.01, Rgb::BLACK, 0.0, 10, 1),
            coated_on(copper(0.25), 0.0, 1.5, 0.01, Rgb::BLACK, 0.0, 10, 1),
            coated_on(copper(0.0), 0.3, 1.5, 0.01, Rgb::BLACK, 0.0, 10, 1),
            coated_on(copper(0.4), 0.15, 1.33, 0.4, Rgb::splat(0.8), 0.3, 10, 1),
            // Both interfaces smooth around a scattering medium (the paths pbrt's f misses).
            // Walks long enough that neither estimator's cut matters: `eval` sums the specular
            // chains after a scattering event in closed form, where `sample` spends events on
            // them, so at 10 events the two would estimate differently truncated BSDFs.
            coated_on(copper(0.0), 0.0, 1.5, 0.5, Rgb::splat(0.9), 0.3, 200, 1),
        ];
        let cone = |w: Vec3| -> Option<usize> { (w.z > 0.0).then(|| ((1.0 - w.z) * 4.0).min(3.0) as usize) };
        let n = 60_000;
        for (k, b) in cases.iter().enumerate() {
            let wo = dir(0.4, 0.1, 0.7);
            let mut rng = Pcg32::new(0xc0de + k as u64, 5);
            let mut by_sample = vec![vec![0.0f64; n]; 4];
            let mut by_eval = vec![vec![0.0f64; n]; 4];
            for i in 0..n {
                if let Some(s) = b.sample(wo, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()), R) {
                    if let (Some(c), false) = (cone(s.wi), s.is_specular()) {
                        by_sample[c][i] = (s.f[0] * s.wi.z / s.pdf) as f64;
                    }
                }
                let wi = sample_cosine_hemisphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                if let Some(c) = cone(wi) {
                    // f cos / (cos/π)
                    by_eval[c][i] = (b.eval(wo, wi, R)[0] * std::f32::consts::PI) as f64;
                }
            }
            for c in 0..4 {
                let (a, ea) = mean_and_error(&by_sample[c]);
                let (e, ee) = mean_and_error(&by_eval[c]);
                assert!(
                    (a - e).abs() < 4.0 * (ea * ea + ee * ee).sqrt(),
                    "case {k} cone {c}: sample {a} ± {ea}, eval {e} ± {ee}"
                );
            }
        }
    }

    /// Smooth coat over a smooth metal: every sample is the mirror direction, and its mean
    /// weight is the sum over internal bounces in closed form,
    /// `R + (1 − R)² F_m T² / (1 − R F_m T²)`, with R the coat's Fresnel reflectance at θo
    /// (the same seen from inside at the refracted θt), F_m the metal's at θt for its index
    /// divided by the coat's, and T = exp(−thickness / cos θt) the medium's transmittance per
    /// crossing. Tolerance 4 standard errors of 20000 weights.
    #[test]
    fn smooth_layers_over_a_mirror_match_the_closed_form() {
        use crate::bsdf::fresnel::fresnel_conductor;
        let (cu_eta, cu_k) = crate::bsdf::conductor_presets::conductor_preset("Cu").unwrap();
        let (cu_eta, cu_k) = (Rgb::from(cu_eta), Rgb::from(cu_k));
        for (eta, thickness) in [(1.5f32, 0.0f32), (1.33, 0.2), (1.8, 0.05)] {
            let b = coated_on(copper(0.0), 0.0, eta, thickness, Rgb::BLACK, 0.0, 100, 1);
            assert!(b.flags().is_specular() && !b.flags().contains(BsdfFlags::GLOSSY));
            for wo in [dir(0.0, 0.0, 1.0), dir(0.5, 0.2, 0.6), dir(0.9, 0.0, 0.15)] {
                let r = fresnel_dielectric(wo.z, eta).0;
                let cos_t = (1.0 - (1.0 - wo.z * wo.z) / (eta * eta)).sqrt();
                let f_m = fresnel_conductor(cos_t, cu_eta * (1.0 / eta), cu_k * (1.0 / eta));
                let t2 = (-2.0 * thickness / cos_t).exp();
                let mut rng = Pcg32::new(0x3a11, 2);
                let n = 20_000;
                let mut w = [Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n)];
                for _ in 0..n {
                    let s = b.sample(wo, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()), R);
                    let weight = s.map_or(Rgb::BLACK, |s| {
                        assert!(s.is_specular() && (s.wi - Vec3::new(-wo.x, -wo.y, wo.z)).length() < 1e-5, "{s:?}");
                        s.f * (s.wi.z / s.pdf)
                    });
                    for c in 0..3 {
                        w[c].push(weight[c] as f64);
                    }
                }
                for c in 0..3 {
                    let (mean, err) = mean_and_error(&w[c]);
                    let fm = f_m[c] * t2;
                    let expect = (r + (1.0 - r) * (1.0 - r) * fm / (1.0 - r * fm)) as f64;
                    assert!(
                        (mean - expect).abs() < 4.0 * err + 1e-5,
                        "η {eta} τ {thickness} {wo} channel {c}: {mean} ± {err} vs {expect}"
                    );
                }
            }
        }
    }

    /// Energy between a smooth coat and a lossless mirror (index 0 + i) around a white
    /// scattering medium, where all that enters leaves: the coat's mirror reflection R(θo), the
    /// unscattered round trips `(1 − R)² T² / (1 − R T²)` (T = e^(−τ/cos θt) per crossing) and
    /// the scattered light, ∫ f cos θi dωi by `eval`, sum to 1. Estimated with 200000
    /// cosine-distributed wi; tolerance 4 standard errors plus the walks cut at 1000 events.
    /// It fails without the specular chains of `specular_chains`, or with their first term alone.
    #[test]
    fn eval_conserves_energy_between_a_smooth_coat_and_a_mirror() {
        let (eta, tau) = (1.5f32, 0.5f32);
        let b = coated_on(metal(Rgb::splat(0.0), Rgb::splat(1.0), 0.0), 0.0, eta, tau, Rgb::WHITE, 0.3, 1000, 1);
        let mut rng = Pcg32::new(0xe4e, 9);
        for wo in [dir(0.0, 0.0, 1.0), dir(0.8, 0.1, 0.35)] {
            let r = fresnel_dielectric(wo.z, eta).0 as f64;
            let cos_t = (1.0 - (1.0 - wo.z * wo.z) / (eta * eta)).sqrt();
            let t2 = (-2.0 * tau / cos_t).exp() as f64;
            let unscattered = (1.0 - r) * (1.0 - r) * t2 / (1.0 - r * t2);
            let scattered: Vec<f64> = (0..200_000)
                .map(|_| {
                    let wi = sample_cosine_hemisphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                    (b.eval(wo, wi, R)[0] * std::f32::consts::PI) as f64
                })
                .collect();
            let (mean, err) = mean_and_error(&scattered);
            let total = r + unscattered + mean;
            assert!((total - 1.0).abs() < 4.0 * err + 1e-3, "{wo}: {r} + {unscattered} + {mean} ± {err} = {total}");
        }
    }

    /// f is reciprocal in expectation: the means of independent estimates of f(a, b) and f(b, a)
    /// agree within 4 combined standard errors.
    #[test]
    fn reciprocal_in_expectation() {
        let b = coated_on(lambert(Rgb::new(0.7, 0.5, 0.3)), 0.25, 1.5, 0.3, Rgb::splat(0.7), 0.3, 10, 1);
        for (x, y) in [(dir(0.1, 0.0, 0.9), dir(-0.6, 0.3, 0.4)), (dir(0.8, 0.1, 0.2), dir(0.2, 0.5, 0.7))] {
            let (fa, ea) = mean_and_error(&estimates(&b, x, y, 4000, 1));
            let (fb, eb) = mean_and_error(&estimates(&b, y, x, 4000, 1));
            assert!((fa - fb).abs() < 4.0 * (ea * ea + eb * eb).sqrt(), "{fa} ± {ea} vs {fb} ± {eb}");
        }
    }

    /// eval and pdf are deterministic, two-sided and positive where they must be; nothing leaves
    /// below the surface; delta samples exist only for a smooth coat.
    #[test]
    fn deterministic_two_sided_and_reflection_only() {
        let rough = coated_on(lambert(Rgb::splat(0.6)), 0.3, 1.5, 0.1, Rgb::splat(0.5), 0.0, 10, 2);
        let (wo, wi) = (dir(0.3, 0.2, 0.8), dir(-0.4, 0.1, 0.6));
        assert_eq!(rough.eval(wo, wi, R), rough.eval(wo, wi, R));
        assert_eq!(rough.eval(wo, wi, R), rough.eval(-wo, -wi, R));
        assert_eq!(rough.pdf(wo, wi, R), rough.pdf(-wo, -wi, R));
        assert!(rough.eval(wo, -wi, R).is_black());
        assert!(rough.pdf(wo, wi, R) > 0.1 * uniform_sphere_pdf());
        let smooth = coated_on(lambert(Rgb::splat(0.6)), 0.0, 1.5, 0.1, Rgb::BLACK, 0.0, 10, 1);
        assert!(smooth.flags().is_specular() && !rough.flags().is_specular());
        let mut rng = Pcg32::new(5, 5);
        let (mut delta, mut total) = (0, 0);
        for _ in 0..20_000 {
            let wo = sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            for b in [&rough, &smooth] {
                if let Some(s) = b.sample(wo, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()), R) {
                    total += 1;
                    assert!(s.wi.z * wo.z > 0.0 && s.pdf > 0.0 && s.f.is_finite(), "{s:?} for {wo}");
                    if s.is_specular() {
                        delta += 1;
                        assert!(std::ptr::eq(b, &smooth));
                    } else {
                        assert!((b.pdf(wo, s.wi, R) - s.pdf).abs() <= 1e-6 * s.pdf, "the MIS density is pdf()");
                    }
                }
            }
        }
        assert!(delta > 0 && total > 20_000, "{delta} delta of {total}");
    }

    /// A blend with a stochastic BSDF samples with the one-sample estimator: its albedo is the
    /// blend of the two albedos (white lossless coat 1, diffuse 0.5 → 0.7·1 + 0.3·0.5 with
    /// weight 0.3), where mixing the estimated eval and pdf of a sampled direction would not be.
    /// Tolerance 4σ of the 10⁵-sample mean (weights in [0, 1]).
    #[test]
    fn blend_with_a_coat_is_unbiased() {
        let coat = BsdfDesc::Coated(CoatedDesc {
            base: CoatedBase::Diffuse { reflectance: Texture::value(1.0) },
            alpha_u: Texture::value(0.0),
            alpha_v: Texture::value(0.0),
            thickness: Texture::value(0.0),
            eta: 1.5,
            dispersion: None,
            albedo: Texture::value(0.0),
            g: Texture::value(0.0),
            max_depth: 100,
            samples: 1,
        });
        let ctx = TextureContext::default();
        let sides = [
            Sided::new(&MaterialDesc::one_sided(coat), &ctx),
            Sided::new(&MaterialDesc::one_sided(BsdfDesc::Diffuse { reflectance: Texture::value(0.5) }), &ctx),
        ];
        let blend = Blend::new(0.3, sides);
        assert!(blend.is_stochastic());
        let wo = dir(0.3, 0.1, 0.8);
        let mut rng = Pcg32::new(77, 1);
        let n = 100_000;
        let w: Vec<f64> = (0..n)
            .map(|_| {
                blend
                    .sample(wo, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()), R)
                    .map_or(0.0, |s| (s.f[0] * s.wi.z / s.pdf) as f64)
            })
            .collect();
        let (mean, err) = mean_and_error(&w);
        assert!((mean - 0.85).abs() < 4.0 * err + 1e-3, "{mean} ± {err}");
    }
}
