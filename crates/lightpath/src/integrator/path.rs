//! The path tracer: an iterative estimator of the rendering equation
//! `L_o = L_e + ∫ f_r L_i cos θ dω` with next-event estimation and BSDF sampling combined
//! by the power heuristic (Veach 1997, §9.2), and Russian roulette.
//!
//! Depth follows Mitsuba: a path of `depth` segments; `max_depth` 1 sees only emitters,
//! 2 adds direct lighting. The vertex reached by the camera ray has index 0.
//!
//! Segments inside a shape's absorbing interior ([`crate::medium`]) are attenuated by
//! Beer–Lambert transmittance, continuation and shadow rays alike; the path keeps the stack of
//! interiors it entered (through the back of their shapes' surfaces) and has not left, and
//! travels through the innermost. The camera is taken to be outside every interior.

use super::samples::{BounceDecisions, BounceSamples};
use crate::bsdf::{SurfaceBsdf, TransportMode};
use crate::color::Rgb;
use crate::geometry::{SurfaceHit, SHADOW_EPSILON};
use crate::light::{Coverage, ShadowTarget};
use crate::math::{Ray, Vec3};
use crate::medium::MediumStack;
use crate::sampler::SampleStream;
use crate::sampling::power_heuristic;
use crate::scene::{IntegratorDesc, SampleClamp, Scene, Strategy};

/// Camera paths carry radiance.
const MODE: TransportMode = TransportMode::Radiance;

/// Survival probability bounds for Russian roulette: q = clamp(max(β·η²), 0.05, 0.95).
const RR_MIN: f32 = 0.05;
const RR_MAX: f32 = 0.95;

/// Counters a render sums over its paths.
#[derive(Clone, Copy, Debug, Default)]
pub struct PathStats {
    /// Rays traced, camera, continuation and shadow rays alike.
    pub rays: u64,
}

/// What the next vertex needs to know about the previous one, for the MIS weight of emission
/// that a BSDF-sampled ray finds.
#[derive(Clone, Copy, Debug)]
struct PrevVertex {
    /// Where the ray left from.
    p: Vec3,
    /// Solid-angle pdf with which the BSDF sampled the ray.
    bsdf_pdf: f32,
    /// Camera rays and delta lobes: light sampling could not have found this direction.
    specular: bool,
}

/// The path tracer with its parameters.
#[derive(Clone, Copy, Debug)]
pub struct PathIntegrator {
    /// Longest path in segments (`u32::MAX`: unbounded).
    max_depth: u32,
    /// First path depth at which Russian roulette applies.
    rr_depth: u32,
    strategy: Strategy,
    hide_emitters: bool,
    clamp: SampleClamp,
}

impl PathIntegrator {
    /// The integrator a description asks for.
    pub fn new(desc: &IntegratorDesc) -> PathIntegrator {
        PathIntegrator {
            max_depth: desc.max_depth.unwrap_or(u32::MAX),
            rr_depth: desc.rr_depth,
            strategy: desc.strategy,
            hide_emitters: desc.hide_emitters,
            clamp: desc.clamp,
        }
    }

    /// Radiance arriving along the camera ray `ray` (valid within `(0, t_max)`).
    pub fn li(
        &self,
        scene: &Scene,
        mut ray: Ray,
        mut t_max: f32,
        sampler: &mut SampleStream,
        stats: &mut PathStats,
    ) -> Rgb {
        let mut radiance = Rgb::BLACK;
        if self.max_depth == 0 {
            return radiance; // Mitsuba: a depth of 0 renders nothing, not even emitters
        }
        // β: the path throughput, Π f·cos/pdf over the vertices so far (divided by roulette).
        let mut throughput = Rgb::WHITE;
        // The product of η² over the refractions so far: radiance is scaled by 1/η² through
        // each interface, which must not make roulette kill paths inside glass (pbrt-v4's
        // etaScale, Mitsuba's eta²).
        let mut eta_scale = 1.0f32;
        let mut prev = PrevVertex { p: ray.o, bsdf_pdf: 0.0, specular: true };
        let mut depth = 0u32;
        // The absorbing interiors the current ray is inside; it travels through the innermost.
        let mut media = MediumStack::default();
        // Mitsuba's `valid_ray`: its path tracer discards the radiance of a path that has
        // neither a visible environment, nor hit an emitter, nor scattered at a vertex by a
        // lobe other than a mask's null pass-through (so a camera path that only passes
        // through masks and escapes keeps none of the light it gathered on the way).
        let mut counted = !self.hide_emitters && scene.environment().is_some();
        loop {
            // ---- 1. Trace the ray to its closest hit, attenuated by the interior it crosses ----
            stats.rays += 1;
            let found = scene.intersect(&ray, t_max);
            if let Some(m) = media.current() {
                let distance = found.map_or(f32::INFINITY, |hit| hit.t * ray.d.length());
                throughput *= m.transmittance(distance);
            }
            let Some(hit) = &found else {
                // ---- 2. Escaped: environment radiance, MIS-weighted ----
                if let Some((id, env)) = scene.environment() {
                    if !(self.hide_emitters && depth == 0) {
                        let (le, pdf) = env.le_and_pdf(ray.d, self.coverage());
                        let w = self.emission_weight(&prev, || scene.light_pmf(id) * pdf);
                        radiance += self.clamp.apply(throughput * le * w, depth);
                    }
                }
                break;
            };
            let wo = -ray.d;

            // ---- 3. Emission at the hit, MIS-weighted against light sampling ----
            if let Some((id, light)) = scene.area_light(hit).filter(|_| !(self.hide_emitters && depth == 0)) {
                counted = true;
                let le = light.l(&scene.texture_context(hit), hit.n_geometric, wo);
                if !le.is_black() {
                    let w = self
                        .emission_weight(&prev, || scene.light_pmf(id) * light.pdf_li(prev.p, hit.p, hit.n_geometric));
                    radiance += self.clamp.apply(throughput * le * w, depth);
                }
            }

            // A path of depth + 1 segments ends here if no further segment is allowed.
            if depth + 1 >= self.max_depth {
                break;
            }
            // Borrowed, not moved out of the Option: the BSDF stays where `at` built it.
            let surface = scene.material(hit).at(hit.n_shading, wo, &scene.texture_context(hit));
            let Some(bsdf) = &surface else {
                counted = true; // Mitsuba samples the (black) BSDF there: not a null lobe
                break; // the back of a one-sided surface: black
            };
            let next_event = self.strategy != Strategy::BsdfOnly && bsdf.flags().has_non_specular();
            let u = BounceSamples::draw(
                sampler,
                BounceDecisions {
                    light_pick: next_event && scene.lights().len() > 1,
                    light_uv: next_event,
                    roulette: depth + 1 >= self.rr_depth,
                    bsdf_lobe: bsdf.uses_lobe_number(),
                },
            );

            // ---- 4. Next-event estimation: sample a light, trace a shadow ray ----
            if next_event {
                let direct = throughput * self.sample_direct(scene, hit, bsdf, wo, &u, media, stats);
                radiance += self.clamp.apply(direct, depth + 1);
            }

            // The BSDF sample of step 6, drawn before roulette (its random numbers are already
            // drawn) because whether it is a null lobe decides `counted` even for paths that
            // roulette ends here, as in Mitsuba, which samples before roulette.
            let sample = bsdf.sample(wo, u.bsdf_lobe, u.bsdf_uv, MODE);
            counted |= !sample.is_some_and(|bs| bs.flags.is_null());

            // ---- 5. Russian roulette: survive with q = clamp(max β·η², 0.05, 0.95), divide by q ----
            if depth + 1 >= self.rr_depth {
                let q = (throughput.max_component() * eta_scale).clamp(RR_MIN, RR_MAX);
                if u.roulette >= q {
                    break;
                }
                throughput /= q;
            }

            // ---- 6. Follow the BSDF sample: β *= f·|cos θ|/pdf ----
            let Some(bs) = sample else {
                break;
            };
            let cos = bs.wi.dot(bsdf.normal()).abs();
            throughput *= bs.f * (cos / bs.pdf);
            if throughput.is_black() {
                break;
            }
            if bs.flags.is_transmission() {
                eta_scale *= bs.eta * bs.eta;
            }
            prev = PrevVertex { p: hit.p, bsdf_pdf: bs.pdf, specular: bs.is_specular() };
            media = scene.medium_after(hit, bs.wi, media);
            ray = hit.spawn_ray(bs.wi);
            t_max = f32::INFINITY;
            depth += 1;
        }
        if counted {
            radiance
        } else {
            Rgb::BLACK
        }
    }

    /// What light sampling must cover: with MIS, a vertex's light sample is always paired
    /// with its BSDF sample (traced even at the last depth, whose emission counts), so the
    /// environment's compensated distribution serves both weights; alone, it must cover all.
    fn coverage(&self) -> Coverage {
        match self.strategy {
            Strategy::Mis => Coverage::MisCompensated,
            Strategy::LightOnly | Strategy::BsdfOnly => Coverage::Complete,
        }
    }

    /// MIS weight of emission found by BSDF sampling; `light_pdf` is the selection pmf times
    /// the light's solid-angle pdf, the same product the light-sampling weight uses.
    fn emission_weight(&self, prev: &PrevVertex, light_pdf: impl FnOnce() -> f32) -> f32 {
        if prev.specular {
            return 1.0;
        }
        match self.strategy {
            Strategy::BsdfOnly => 1.0,
            Strategy::LightOnly => 0.0,
            Strategy::Mis => power_heuristic(prev.bsdf_pdf, light_pdf()),
        }
    }

    /// One light sample at `hit`: pick a light by power, sample a direction toward it, and
    /// return its unoccluded, MIS-weighted contribution f·L·|cos|·w / (pmf·pdf), attenuated by
    /// the interior the shadow ray crosses (`media` being the path's).
    #[allow(clippy::too_many_arguments)]
    fn sample_direct(
        &self,
        scene: &Scene,
        hit: &SurfaceHit,
        bsdf: &SurfaceBsdf,
        wo: Vec3,
        u: &BounceSamples,
        media: MediumStack,
        stats: &mut PathStats,
    ) -> Rgb {
        let Some((_, light, pmf)) = scene.sample_light(u.light_pick) else {
            return Rgb::BLACK;
        };
        let Some(ls) = light.sample_li(hit.p, u.light_uv, self.coverage()) else {
            return Rgb::BLACK;
        };
        let f = bsdf.eval(wo, ls.wi, MODE) * ls.wi.dot(bsdf.normal()).abs();
        if f.is_black() || ls.pdf <= 0.0 {
            return Rgb::BLACK;
        }
        stats.rays += 1;
        let visible = match ls.target {
            ShadowTarget::Point(q) => scene.unoccluded(&hit.spawn_ray_to(q), 1.0 - SHADOW_EPSILON),
            ShadowTarget::Infinity => scene.unoccluded(&hit.spawn_ray(ls.wi), f32::INFINITY),
        };
        if !visible {
            return Rgb::BLACK;
        }
        let transmittance = scene.medium_after(hit, ls.wi, media).current().map_or(Rgb::WHITE, |m| {
            m.transmittance(match ls.target {
                ShadowTarget::Point(q) => (q - hit.p).length(),
                ShadowTarget::Infinity => f32::INFINITY,
            })
        });
        let light_pdf = pmf * ls.pdf;
        // Delta lights cannot be hit by BSDF samples: the light sample is the only estimator.
        let w = match self.strategy {
            Strategy::Mis if !ls.delta => power_heuristic(light_pdf, bsdf.pdf(wo, ls.wi, MODE)),
            _ => 1.0,
        };
        f * ls.radiance * transmittance * (w / light_pdf)
    }
}
