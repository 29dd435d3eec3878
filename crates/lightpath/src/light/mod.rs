//! Emitters: area lights on triangle meshes, the constant and image-based environments
//! (latitude–longitude and equal-area octahedral), and point, spot, projector and directional
//! lights.
//!
//! `sample_li` returns a direction `wi` from the shading point toward the light with its
//! solid-angle pdf, *not* including the probability of having selected this light (the
//! integrator multiplies that in, for both MIS weights alike). Light selection
//! ([`LightSelection`]) is uniform, in proportion to emitted power (alias tables), or for each
//! shading point from the light BVH ([`LightBvh`]), down to single triangles of area lights.

mod area;
mod bvh;
mod constant;
mod directional;
mod env_distribution;
mod envmap;
mod equal_area_envmap;
mod point;
mod projector;
mod selection;
mod spot;

pub use area::{AreaLight, SurfaceUv};
pub use bvh::{LightBounds, LightBvh, LightQuery, Unit};
pub use constant::ConstantLight;
pub use directional::DirectionalLight;
pub use envmap::{EnvImage, EnvmapLight};
pub use equal_area_envmap::{EqualAreaEnvmapLight, Portal};
pub use point::{Goniometric, PointLight};
pub use projector::{ProjectedImage, ProjectorLight};
pub use selection::{LightChoice, LightSelection};
pub use spot::{SpotFalloff, SpotLight};

use crate::color::Rgb;
use crate::math::{Vec2, Vec3};

/// Which directions a light's sampling must cover.
///
/// With MIS, light sampling need not reach directions that BSDF sampling covers well: an
/// environment map sampled in proportion to its radiance minus the mean (zero wherever it is
/// below the mean) spends its samples on the bright regions, and the BSDF samples that find
/// the rest get their full weight. This is the MIS compensation of Karlík, Šik, Vévoda,
/// Skřivan and Křivánek 2019 ("MIS Compensation: Optimizing Sampling Techniques in Multiple
/// Importance Sampling", SIGGRAPH Asia), as pbrt-v4's image infinite light uses it. It stays
/// unbiased only if the BSDF sample of the same vertex can reach every direction and its
/// emission is weighted with the same compensated pdf; a light sample that is the only
/// estimator must cover everything.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coverage {
    /// Every direction the light emits in.
    Complete,
    /// Only where the light outshines its mean, for light samples paired by MIS with BSDF
    /// samples (lights without a compensated distribution sample completely).
    MisCompensated,
}

/// Where a shadow ray for a light sample has to reach.
#[derive(Clone, Copy, Debug)]
pub enum ShadowTarget {
    /// A point on a surface, already offset off it toward the shading point.
    Point(Vec3),
    /// Infinitely far along `wi` (environment lights).
    Infinity,
}

/// A sampled light direction.
#[derive(Clone, Copy, Debug)]
pub struct LightSample {
    /// Radiance arriving along `-wi` if unoccluded.
    pub radiance: Rgb,
    /// Unit direction from the shading point toward the light.
    pub wi: Vec3,
    /// Solid-angle pdf of `wi`, excluding light selection (for a delta light: 1, the
    /// probability of its only direction).
    pub pdf: f32,
    /// What the shadow ray must reach.
    pub target: ShadowTarget,
    /// True for delta lights (points, spots, directional): no BSDF sample can find them, so
    /// the light sample takes its full weight.
    pub delta: bool,
}

/// The closed set of emitters.
#[derive(Clone, Debug)]
pub enum Light {
    /// Uniform emission from the front faces of a mesh, or both sides (Mitsuba `area`, pbrt-v4
    /// `diffuse`).
    Area(AreaLight),
    /// Uniform radiance from every direction at infinity (Mitsuba `constant`).
    Constant(ConstantLight),
    /// Radiance at infinity from a latitude–longitude image (Mitsuba `envmap`).
    Envmap(EnvmapLight),
    /// Radiance at infinity from an equal-area octahedral image (pbrt-v4 `infinite`).
    EqualAreaEnvmap(EqualAreaEnvmapLight),
    /// An isotropic point (Mitsuba `point`).
    Point(PointLight),
    /// A point emitting into a cone with Mitsuba's or pbrt's falloff (`spot`).
    Spot(SpotLight),
    /// A pinhole projecting an irradiance image (Mitsuba `projector`).
    Projector(ProjectorLight),
    /// Parallel light from one direction at infinity (Mitsuba `directional`).
    Directional(DirectionalLight),
}

impl Light {
    /// Samples a direction toward the light as seen from `p`, over the directions `coverage`
    /// asks for.
    pub fn sample_li(&self, p: Vec3, u: Vec2, coverage: Coverage) -> Option<LightSample> {
        match self {
            Light::Area(l) => l.sample_li(p, u),
            Light::Constant(l) => Some(l.sample_li(u)),
            Light::Envmap(l) => l.sample_li(u, coverage),
            Light::EqualAreaEnvmap(l) => l.sample_li(p, u, coverage),
            Light::Point(l) => l.sample_li(p),
            Light::Spot(l) => l.sample_li(p),
            Light::Projector(l) => l.sample_li(p),
            Light::Directional(l) => Some(l.sample_li()),
        }
    }
    /// Emitted power (watts, RGB-averaged), the weight for light selection.
    pub fn power(&self) -> f32 {
        match self {
            Light::Area(l) => l.power(),
            Light::Constant(l) => l.power(),
            Light::Envmap(l) => l.power(),
            Light::EqualAreaEnvmap(l) => l.power(),
            Light::Point(l) => l.power(),
            Light::Spot(l) => l.power(),
            Light::Projector(l) => l.power(),
            Light::Directional(l) => l.power(),
        }
    }
    /// True for lights at infinity that escaping rays see (environments).
    pub fn is_environment(&self) -> bool {
        match self {
            Light::Area(_) | Light::Point(_) | Light::Spot(_) | Light::Projector(_) | Light::Directional(_) => false,
            Light::Constant(_) | Light::Envmap(_) | Light::EqualAreaEnvmap(_) => true,
        }
    }
    /// Radiance an escaping ray from `o` in direction `dir` receives from an environment
    /// light (the origin matters only behind a portal).
    pub fn le(&self, o: Vec3, dir: Vec3) -> Rgb {
        match self {
            Light::Area(_) | Light::Point(_) | Light::Spot(_) | Light::Projector(_) | Light::Directional(_) => {
                Rgb::BLACK
            }
            Light::Constant(l) => l.le(),
            Light::Envmap(l) => l.le(dir),
            Light::EqualAreaEnvmap(l) => l.le(o, dir),
        }
    }
    /// [`le`](Self::le) and [`pdf_le`](Self::pdf_le) together, for an escaping ray: the image
    /// environments find the direction's texel once for both.
    pub fn le_and_pdf(&self, o: Vec3, dir: Vec3, coverage: Coverage) -> (Rgb, f32) {
        match self {
            Light::Area(_) | Light::Point(_) | Light::Spot(_) | Light::Projector(_) | Light::Directional(_) => {
                (Rgb::BLACK, 0.0)
            }
            Light::Constant(l) => (l.le(), l.pdf_li()),
            Light::Envmap(l) => l.le_and_pdf(dir, coverage),
            Light::EqualAreaEnvmap(l) => l.le_and_pdf(o, dir, coverage),
        }
    }
    /// Solid-angle pdf of `sample_li` from `o` with `coverage` returning direction `dir` for
    /// an environment light (`o` matters only behind a portal).
    pub fn pdf_le(&self, o: Vec3, dir: Vec3, coverage: Coverage) -> f32 {
        match self {
            Light::Area(_) | Light::Point(_) | Light::Spot(_) | Light::Projector(_) | Light::Directional(_) => 0.0,
            Light::Constant(l) => l.pdf_li(),
            Light::Envmap(l) => l.pdf_le(dir, coverage),
            Light::EqualAreaEnvmap(l) => l.pdf_le(o, dir, coverage),
        }
    }
}
