//! The path tracer: an iterative estimator of the rendering equation
//! `L_o = L_e + ∫ f_r L_i cos θ dω` with next-event estimation and BSDF sampling combined
//! by the power heuristic (Veach 1997, §9.2), and Russian roulette.
//!
//! Depth follows Mitsuba: a path of `depth` segments; `max_depth` 1 sees only emitters,
//! 2 adds direct lighting. The vertex reached by the camera ray has index 0.
//!
//! Inside participating media ([`crate::medium`]) it solves the radiative transfer equation
//! as Mitsuba's `volpath` does: along each segment through a scattering medium a free-flight
//! distance is sampled; the path either scatters there (a vertex like a surface's, the phase
//! function in place of f·cos θ, next-event estimation and phase sampling combined by the
//! same heuristic) or reaches the surface, weighted by transmittance over probability.
//! Purely absorbing homogeneous media attenuate by their Beer–Lambert transmittance;
//! heterogeneous ones are crossed by delta tracking and their transmittance on shadow rays
//! estimated by ratio tracking ([`crate::medium::grid`]), with the pixel sample's own
//! generator ([`TrackingRng`]). The path keeps the
//! media it is in ([`MediumStack`]); the camera's own medium is where it starts.
//!
//! The volumetric integrator (Mitsuba `volpath`, pbrt `volpath`) also treats masks as index-
//! matched boundaries: passing through one adds no depth and no vertex, and shadow rays pass
//! through masks, weighted by their transmission, and through the media behind them.

use super::samples::{draw_1d, BounceDecisions, BounceSamples};
use crate::bsdf::{SurfaceBsdf, TransportMode};
use crate::color::Rgb;
use crate::geometry::{SurfaceHit, SHADOW_EPSILON};
use crate::light::{Coverage, LightQuery, ShadowTarget};
use crate::math::{Ray, Vec2, Vec3};
use crate::medium::grid::{Tracked, TrackedEvent};
use crate::medium::{MediumStack, Phase, SpectralMis};
use crate::sampler::SampleStream;
use crate::sampler::TrackingRng;
use crate::sampling::power_heuristic;
use crate::scene::{Estimate, IntegratorDesc, SampleClamp, Scene, Strategy};
use crate::spectrum::sample_wavelength;

/// Camera paths carry radiance.
const MODE: TransportMode = TransportMode::Radiance;

/// Survival probability bounds for Russian roulette: q = clamp(max(β·η²), 0.05, 0.95).
const RR_MIN: f32 = 0.05;
const RR_MAX: f32 = 0.95;

/// Index-matched boundaries a path or shadow ray passes in a row before it is given up as
/// caught by rounding (it would otherwise never end).
const MAX_PASSES: u32 = 256;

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
    /// Where the ray left from, and the normal there, as light selection saw them.
    at: LightQuery,
    /// Solid-angle pdf with which the BSDF (or phase function) sampled the ray.
    bsdf_pdf: f32,
    /// Camera rays and delta lobes: light sampling could not have found this direction.
    specular: bool,
}

/// Where a path scatters: at a surface, by its BSDF, or inside a medium, by its phase function.
#[derive(Clone, Copy, Debug)]
enum Vertex<'a> {
    Surface {
        hit: &'a SurfaceHit,
        bsdf: &'a SurfaceBsdf,
    },
    /// A scattering in a medium at `p`, at the path's `time`.
    Medium {
        p: Vec3,
        phase: &'a Phase,
        time: f32,
    },
}

/// A direction a vertex sampled.
#[derive(Clone, Copy, Debug)]
struct Scattered {
    wi: Vec3,
    /// f·|cos θ|/pdf (1 for phase functions sampled exactly).
    weight: Rgb,
    pdf: f32,
    specular: bool,
    /// η², for refractions (1 otherwise).
    eta2: f32,
    /// A mask's pass-through lobe.
    null: bool,
}

impl Vertex<'_> {
    fn p(&self) -> Vec3 {
        match self {
            Vertex::Surface { hit, .. } => hit.p,
            Vertex::Medium { p, .. } => *p,
        }
    }

    /// The point and normal light selection weighs lights for: the shading normal at a
    /// surface, none in a medium.
    fn light_query(&self) -> LightQuery {
        match self {
            Vertex::Surface { hit, bsdf } => LightQuery { p: hit.p, n: bsdf.normal() },
            Vertex::Medium { p, .. } => LightQuery { p: *p, n: Vec3::ZERO },
        }
    }

    /// The factor on light arriving from `wi` and leaving toward `wo` — f·|cos θ| at a
    /// surface, the phase function in a medium — and the pdf with which `sample` finds `wi`.
    fn eval(&self, wo: Vec3, wi: Vec3) -> (Rgb, f32) {
        match self {
            Vertex::Surface { bsdf, .. } => {
                (bsdf.eval(wo, wi, MODE) * wi.dot(bsdf.normal()).abs(), bsdf.pdf(wo, wi, MODE))
            }
            Vertex::Medium { phase, .. } => {
                let p = phase.eval(wo, wi);
                (Rgb::splat(p), p)
            }
        }
    }

    fn sample(&self, wo: Vec3, u: &BounceSamples) -> Option<Scattered> {
        match self {
            Vertex::Surface { bsdf, .. } => {
                let bs = bsdf.sample(wo, u.bsdf_lobe, u.bsdf_uv, MODE)?;
                Some(Scattered {
                    wi: bs.wi,
                    weight: bs.f * (bs.wi.dot(bsdf.normal()).abs() / bs.pdf),
                    pdf: bs.pdf,
                    specular: bs.is_specular(),
                    eta2: if bs.flags.is_transmission() { bs.eta * bs.eta } else { 1.0 },
                    null: bs.flags.is_null(),
                })
            }
            Vertex::Medium { phase, .. } => {
                let wi = phase.sample(wo, u.bsdf_lobe, u.bsdf_uv);
                let pdf = phase.eval(wo, wi);
                (pdf > 0.0).then_some(Scattered {
                    wi,
                    weight: Rgb::WHITE,
                    pdf,
                    specular: false,
                    eta2: 1.0,
                    null: false,
                })
            }
        }
    }

    /// A ray leaving the vertex in direction `w` (off the surface, for a surface).
    fn ray(&self, w: Vec3) -> Ray {
        match self {
            Vertex::Surface { hit, .. } => hit.spawn_ray(w),
            Vertex::Medium { p, time, .. } => Ray::new(*p, w).at_time(*time),
        }
    }

    /// A shadow ray to `target` in direction `w`, with its parameter range.
    fn shadow_ray(&self, target: ShadowTarget, w: Vec3) -> (Ray, f32) {
        match (self, target) {
            (Vertex::Surface { hit, .. }, ShadowTarget::Point(q)) => (hit.spawn_ray_to(q), 1.0 - SHADOW_EPSILON),
            (Vertex::Medium { p, time, .. }, ShadowTarget::Point(q)) => {
                (Ray::new(*p, q - *p).at_time(*time), 1.0 - SHADOW_EPSILON)
            }
            (_, ShadowTarget::Infinity) => (self.ray(w), f32::INFINITY),
        }
    }

    /// The media a ray leaving in direction `w` is in, `media` being the path's.
    fn media_toward(&self, scene: &Scene, w: Vec3, media: MediumStack) -> MediumStack {
        match self {
            Vertex::Surface { hit, .. } => scene.medium_after(hit, w, media),
            Vertex::Medium { .. } => media,
        }
    }
}

/// The distance to the first surface along a camera ray (unit direction), 0 where there is
/// none. Kept out of line, away from the path loop.
#[inline(never)]
fn first_hit_distance(scene: &Scene, ray: &Ray, t_max: f32) -> Rgb {
    scene.intersect(ray, t_max).map_or(Rgb::BLACK, |hit| Rgb::splat(hit.t))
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
    /// Masks are index-matched boundaries (see the module's description).
    volumetric: bool,
    /// Radiance, or only the distance to the first hit.
    estimate: Estimate,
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
            volumetric: desc.volumetric,
            estimate: desc.estimate,
        }
    }

    /// What the integrator measures along the camera ray `ray`: the radiance ([`Self::li`]), or
    /// for [`Estimate::Depth`] the distance to its first surface.
    #[inline(always)]
    pub fn camera_sample(
        &self,
        scene: &Scene,
        ray: Ray,
        t_max: f32,
        sampler: &mut SampleStream,
        stats: &mut PathStats,
    ) -> Rgb {
        match self.estimate {
            Estimate::Radiance => self.li(scene, ray, t_max, sampler, stats),
            Estimate::Depth => {
                stats.rays += 1;
                first_hit_distance(scene, &ray, t_max)
            }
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
        let mut prev = PrevVertex { at: LightQuery { p: ray.o, n: Vec3::ZERO }, bsdf_pdf: 0.0, specular: true };
        let mut depth = 0u32;
        // The media the current ray is in; it travels through the innermost.
        let mut media = scene.camera_media();
        // Mitsuba's `valid_ray`: its path tracer discards the radiance of a path that has
        // neither a visible environment, nor hit an emitter, nor scattered at a vertex by a
        // lobe other than a mask's null pass-through (so a camera path that only passes
        // through masks and escapes keeps none of the light it gathered on the way). Its
        // volumetric path tracer keeps that light, as physics does.
        let mut counted = self.volumetric || (!self.hide_emitters && scene.environment().is_some());
        // Which channel free flights sample by, and the path's density under each choice.
        let mut spectral_mis = SpectralMis::default();
        // The path's own numbers for tracking through heterogeneous media.
        let mut rng = sampler.tracking_rng();
        // The path's wavelength, once a dispersive surface has fixed one (`crate::spectrum`).
        let mut wavelength = None;
        // Index-matched boundaries passed since the last vertex.
        let mut passes = 0u32;
        // Whether the volumetric integrator must look at the BSDF of the last vertex allowed,
        // in case it is a mask that lets the path through.
        let masks = self.volumetric && scene.has_masks();
        loop {
            // ---- 1. Trace the ray to its closest hit ----
            stats.rays += 1;
            let found = scene.intersect(&ray, t_max);

            // ---- 2. Cross the medium the ray is in: scatter inside it, or reach the hit ----
            let medium = media.current().map(|id| scene.medium(id));
            let flight_u = draw_1d(sampler, medium.is_some_and(|m| m.scatters() || m.density.is_some()));
            let mut scattered_at = None;
            if let Some(m) = medium {
                let t_end = found.map_or(f32::INFINITY, |hit| hit.t);
                // What the medium emits along the segment is added before the flight's weight:
                // exactly in a homogeneous medium, gathered by tracking in a heterogeneous one.
                match &m.density {
                    None => {
                        let (length, end) = (ray.d.length(), t_end * ray.d.length());
                        if !m.emission.is_black() {
                            radiance += self.clamp.apply(throughput * m.emitted(end), depth);
                        }
                        if !m.scatters() {
                            throughput *= m.transmittance(end);
                        } else {
                            let (channel, u) = spectral_mis.channel(flight_u);
                            let flight = m.free_flight(channel, u, end);
                            throughput *= spectral_mis.weight(flight.f, flight.pdf);
                            scattered_at = flight.scattered_at.map(|d| ray.o + ray.d * (d / length));
                        }
                    }
                    // Heterogeneous: tracking's weights are the same whichever channel the
                    // path's homogeneous flights sample by, so they leave spectral MIS as it is.
                    Some(grid) => {
                        let Tracked { event, weight, emitted } =
                            grid.track(m.sigma_a, m.sigma_s, m.emission, &ray, t_end, throughput, flight_u, rng.get());
                        if !emitted.is_black() {
                            radiance += self.clamp.apply(throughput * emitted, depth);
                        }
                        throughput *= weight;
                        match event {
                            TrackedEvent::Scattered(t) => scattered_at = Some(ray.at(t)),
                            TrackedEvent::Absorbed => break,
                            TrackedEvent::Passed => {}
                        }
                    }
                }
            }

            // The surface the ray reached, if it did not scatter in a medium first.
            let reached = if scattered_at.is_none() { found.as_ref() } else { None };
            if scattered_at.is_none() && found.is_none() {
                // ---- 3. Escaped: environment radiance, MIS-weighted ----
                if let Some((id, env)) = scene.environment() {
                    if !(self.hide_emitters && depth == 0) {
                        let (le, pdf) = env.le_and_pdf(ray.o, ray.d, self.coverage());
                        let w = self.emission_weight(&prev, || scene.light_pmf(&prev.at, id) * pdf);
                        radiance += self.clamp.apply(throughput * le * w, depth);
                    }
                }
                break;
            }
            let wo = if scattered_at.is_some() { -ray.d.normalize() } else { -ray.d };
            if let Some(hit) = reached {
                // Mitsuba 3's `hide_emitters`: camera rays do not see emitting shapes at all
                // (neither their emission nor their surface); they pass through them.
                if self.hide_emitters && depth == 0 && scene.area_light(hit).is_some() && passes < MAX_PASSES {
                    passes += 1;
                    media = scene.medium_after(hit, ray.d, media);
                    t_max -= hit.t;
                    ray = hit.spawn_ray(ray.d);
                    continue;
                }
                // ---- 4. Emission at the hit, MIS-weighted against light sampling ----
                if let Some((id, light)) = scene.area_light(hit) {
                    counted = true;
                    let le = light.l(&scene.texture_context(hit), hit.n_geometric, wo);
                    if !le.is_black() {
                        let w = self.emission_weight(&prev, || scene.area_light_pdf(&prev.at, id, light, hit));
                        radiance += self.clamp.apply(throughput * le * w, depth);
                    }
                }
                // A path of depth + 1 segments ends here if no further segment is allowed
                // (unless a mask lets it through).
                if depth + 1 >= self.max_depth && !masks {
                    break;
                }
            }
            // A surface whose index varies with wavelength fixes the path's, drawn in proportion
            // to what each channel still carries, each channel weighted by its band's share.
            if reached.is_some_and(|hit| wavelength.is_none() && scene.disperses(hit)) {
                let u = Vec2::new(rng.get().next_f32(), rng.get().next_f32());
                let Some(drawn) = sample_wavelength(throughput, u) else {
                    break;
                };
                throughput *= drawn.weight;
                wavelength = Some(drawn.lambda);
            }
            // Borrowed, not moved out of the Option: the BSDF stays where `at` built it.
            let surface = reached.and_then(|hit| {
                let mut ctx = scene.texture_context(hit);
                ctx.wavelength = wavelength;
                scene.material(hit).at(hit.n_shading, wo, &ctx)
            });
            let vertex = match (scattered_at, reached, &surface) {
                (Some(p), ..) => {
                    counted = true; // Mitsuba's medium interactions make a path valid
                    Vertex::Medium { p, phase: &medium.expect("scattered in a medium").phase, time: ray.time }
                }
                (None, Some(hit), Some(bsdf)) => Vertex::Surface { hit, bsdf },
                _ => {
                    counted = true; // Mitsuba samples the (black) BSDF there: not a null lobe
                    break; // the back of a one-sided surface: black
                }
            };
            let last = depth + 1 >= self.max_depth;
            let (next_event, lobe_number) = match vertex {
                Vertex::Surface { bsdf, .. } => {
                    if last && !(masks && bsdf.null_transmission() > 0.0) {
                        break;
                    }
                    (bsdf.flags().has_non_specular(), bsdf.uses_lobe_number())
                }
                Vertex::Medium { .. } if last => break,
                Vertex::Medium { phase, .. } => (true, phase.uses_lobe_number()),
            };
            let next_event = next_event && !last && self.strategy != Strategy::BsdfOnly;
            let u = BounceSamples::draw(
                sampler,
                BounceDecisions {
                    light_pick: next_event && scene.light_choice_varies(),
                    light_uv: next_event,
                    roulette: depth + 1 >= self.rr_depth,
                    bsdf_lobe: lobe_number,
                },
            );

            // ---- 5. Next-event estimation: sample a light, trace a shadow ray ----
            if next_event {
                let direct = throughput * self.sample_direct(scene, &vertex, wo, &u, media, &mut rng, stats);
                radiance += self.clamp.apply(direct, depth + 1);
            }

            // The sample of step 7, drawn before roulette (its random numbers are already
            // drawn) because whether it is a null lobe decides `counted` even for paths that
            // roulette ends here, as in Mitsuba, which samples before roulette.
            let sample = vertex.sample(wo, &u);
            counted |= !sample.is_some_and(|s| s.null);

            // ---- 6. Index-matched boundary: pass a mask's null lobe without a vertex ----
            if let (Some(s), Vertex::Surface { hit, .. }) = (&sample, &vertex) {
                if s.null && masks && passes < MAX_PASSES {
                    passes += 1;
                    throughput *= s.weight;
                    media = scene.medium_after(hit, s.wi, media);
                    ray = hit.spawn_ray(s.wi);
                    t_max = f32::INFINITY;
                    continue;
                }
            }
            if last {
                break;
            }
            passes = 0;

            // ---- 7. Russian roulette: survive with q = clamp(max β·η², 0.05, 0.95), divide by q ----
            if depth + 1 >= self.rr_depth {
                let q = (throughput.max_component() * eta_scale).clamp(RR_MIN, RR_MAX);
                if u.roulette >= q {
                    break;
                }
                throughput /= q;
            }

            // ---- 8. Follow the sample: β *= f·|cos θ|/pdf (or p/pdf in a medium) ----
            let Some(s) = sample else {
                break;
            };
            throughput *= s.weight;
            if throughput.is_black() {
                break;
            }
            eta_scale *= s.eta2;
            prev = PrevVertex { at: vertex.light_query(), bsdf_pdf: s.pdf, specular: s.specular };
            media = vertex.media_toward(scene, s.wi, media);
            ray = vertex.ray(s.wi);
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

    /// One light sample at `vertex`: pick a light by power, sample a direction toward it, and
    /// return its unoccluded, MIS-weighted contribution f·L·|cos|·w / (pmf·pdf), attenuated by
    /// the media the shadow ray crosses (`media` being the path's; heterogeneous ones tracked
    /// with `rng`).
    #[allow(clippy::too_many_arguments)]
    fn sample_direct(
        &self,
        scene: &Scene,
        vertex: &Vertex,
        wo: Vec3,
        u: &BounceSamples,
        media: MediumStack,
        rng: &mut TrackingRng,
        stats: &mut PathStats,
    ) -> Rgb {
        let Some(choice) = scene.sample_light(&vertex.light_query(), u.light_pick) else {
            return Rgb::BLACK;
        };
        let Some(ls) = choice.sample_li(vertex.p(), u.light_uv, self.coverage()) else {
            return Rgb::BLACK;
        };
        let (f, scatter_pdf) = vertex.eval(wo, ls.wi);
        if f.is_black() || ls.pdf <= 0.0 {
            return Rgb::BLACK;
        }
        let (ray, t_max) = vertex.shadow_ray(ls.target, ls.wi);
        let transmittance =
            self.transmittance(scene, ray, t_max, || vertex.media_toward(scene, ls.wi, media), rng, stats);
        if transmittance.is_black() {
            return Rgb::BLACK;
        }
        let light_pdf = choice.pmf * ls.pdf;
        // Delta lights cannot be hit by BSDF samples: the light sample is the only estimator.
        let w = match self.strategy {
            Strategy::Mis if !ls.delta => power_heuristic(light_pdf, scatter_pdf),
            _ => 1.0,
        };
        f * ls.radiance * transmittance * (w / light_pdf)
    }

    /// The fraction of light that gets through along the shadow ray `ray` over `(0, t_max)`,
    /// starting in the media `start` gives (asked only if needed): the transmittance of the
    /// media it crosses (Beer–Lambert's, exact, for homogeneous media, where Mitsuba estimates
    /// it by tracking; ratio tracking with `rng` in heterogeneous ones), times, for the
    /// volumetric integrator, the transmission of each mask on the way; 0 if anything else
    /// blocks it.
    fn transmittance(
        &self,
        scene: &Scene,
        mut ray: Ray,
        t_max: f32,
        start: impl FnOnce() -> MediumStack,
        rng: &mut TrackingRng,
        stats: &mut PathStats,
    ) -> Rgb {
        let mut attenuation = |media: &MediumStack, ray: &Ray, t: f32| {
            media.current().map_or(Rgb::WHITE, |id| scene.medium(id).transmittance_along(ray, t, rng))
        };
        if !(self.volumetric && scene.has_masks()) {
            stats.rays += 1;
            return if scene.unoccluded(&ray, t_max) { attenuation(&start(), &ray, t_max) } else { Rgb::BLACK };
        }
        let mut media = start();
        let target = ray.o + ray.d; // the end point, for rays to points (t_max just below 1)
        let mut tr = Rgb::WHITE;
        for _ in 0..MAX_PASSES {
            stats.rays += 1;
            let Some(hit) = scene.intersect(&ray, t_max) else {
                return tr * attenuation(&media, &ray, t_max);
            };
            tr *= attenuation(&media, &ray, hit.t);
            let pass = scene
                .material(&hit)
                .at(hit.n_shading, -ray.d.normalize(), &scene.texture_context(&hit))
                .map_or(0.0, |bsdf| bsdf.null_transmission());
            tr *= pass;
            if tr.is_black() {
                return Rgb::BLACK;
            }
            media = scene.medium_after(&hit, ray.d, media);
            ray = if t_max.is_finite() { hit.spawn_ray_to(target) } else { hit.spawn_ray(ray.d) };
        }
        Rgb::BLACK
    }
}
