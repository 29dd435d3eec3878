//! A scene description: plain data that loaders (Mitsuba XML, the embedded Cornell box, …)
//! produce and [`Scene::new`](super::Scene::new) validates and turns into a renderable scene.

use crate::bsdf::{DielectricDesc, RoughDielectricDesc, ThinDielectricDesc};
use crate::color::Rgb;
use crate::geometry::TriangleMesh;
use crate::light::{EnvImage, SpotFalloff};
use crate::math::Vec3;
use crate::texture::Texture;
use glam::Mat4;
use std::sync::Arc;

/// Everything needed to render one image.
#[derive(Clone, Debug)]
pub struct SceneDesc {
    /// The camera.
    pub camera: CameraDesc,
    /// Image size and pixel filter.
    pub film: FilmDesc,
    /// Path-tracing parameters.
    pub integrator: IntegratorDesc,
    /// Samples per pixel and seed.
    pub sampler: SamplerDesc,
    /// Triangle meshes with their materials and optional area emission, in world space.
    pub shapes: Vec<ShapeDesc>,
    /// Groups of shapes in their own object space, placed by `instances` (Mitsuba
    /// `shapegroup`, pbrt `ObjectBegin`); a group no instance names is not rendered.
    pub groups: Vec<ShapeGroupDesc>,
    /// Placements of groups (Mitsuba `instance`, pbrt `ObjectInstance`). Each group's
    /// geometry is stored once, however many instances place it.
    pub instances: Vec<InstanceDesc>,
    /// Emitters that are not attached to a shape (environments, point-like lights).
    pub lights: Vec<LightDesc>,
    /// Round curves (hair, fur, wires), in world space.
    pub curves: Vec<CurvesDesc>,
}

/// Round curves with one material: tubes swept by a sphere along cubic centre lines (see
/// [`crate::geometry::curve`]). They do not emit or bound media.
#[derive(Clone, Debug)]
pub struct CurvesDesc {
    /// Where they came from (e.g. `scene.xml:12`), for messages.
    pub name: String,
    /// The segments, in world space.
    pub segments: Vec<crate::geometry::curve::CurveSegment>,
    /// Per segment: whether it continues the one before it (both of one curve).
    pub joined: Vec<bool>,
    /// Surface material.
    pub material: MaterialDesc,
}

/// An emitter not attached to a shape.
#[derive(Clone, Debug, PartialEq)]
pub enum LightDesc {
    /// Uniform radiance from every direction at infinity (Mitsuba `constant`).
    Constant {
        /// The radiance.
        radiance: Rgb,
    },
    /// Radiance at infinity from a latitude–longitude image (Mitsuba `envmap`).
    Envmap {
        /// Linear-RGB radiance, rows from the top (+Y) down.
        image: Arc<EnvImage>,
        /// Factor on the image's values.
        scale: f32,
        /// Emitter-to-world transform (a rotation; Mitsuba's `to_world`).
        to_world: Mat4,
    },
    /// Radiance at infinity from a square image in the equal-area octahedral mapping
    /// (pbrt-v4's `infinite` light with a `filename`).
    EqualAreaEnvmap {
        /// Linear-RGB radiance, rows from the top, as many as columns.
        image: Arc<EnvImage>,
        /// Factor on the image's values.
        scale: f32,
        /// Light-to-world transform (a rotation): the map's +z is its image centre.
        to_world: Mat4,
        /// pbrt-v4's `portal`: four world-space corners of the rectangle through which alone
        /// the map is seen ([`crate::light::Portal`]).
        portal: Option<[Vec3; 4]>,
    },
    /// A point light whose intensity a goniometric diagram shapes (pbrt-v4 `goniometric`).
    Goniometric {
        /// World position.
        position: Vec3,
        /// Radiant intensity in W/sr, times the diagram's value in each direction.
        intensity: Rgb,
        /// The diagram, in the light's frame.
        diagram: std::sync::Arc<crate::light::Goniometric>,
    },
    /// An isotropic point light (Mitsuba `point`).
    Point {
        /// World position.
        position: Vec3,
        /// Radiant intensity in W/sr.
        intensity: Rgb,
    },
    /// A spot light pointing along its local +Z axis (Mitsuba and pbrt-v4 `spot`).
    Spot {
        /// Emitter-to-world transform: position and orientation.
        to_world: Mat4,
        /// Radiant intensity at the centre of the beam, W/sr.
        intensity: Rgb,
        /// Angle from the axis beyond which nothing is emitted, degrees (Mitsuba default 20).
        cutoff_angle: f32,
        /// Angle of the fully lit central beam, degrees (Mitsuba default ¾ of the cutoff).
        beam_width: f32,
        /// The curve between beam and cutoff (Mitsuba's linear ramp, pbrt's smoothstep).
        falloff: SpotFalloff,
        /// A texture projected by the spot (Mitsuba's `texture`), multiplying the intensity.
        texture: Option<Texture>,
    },
    /// A pinhole projecting an image along its local +Z (Mitsuba `projector`, pbrt-v4
    /// `projection`).
    Projector {
        /// Emitter-to-world transform: position and orientation.
        to_world: Mat4,
        /// The image, looked up at its uv on the image plane at local z = 1.
        image: Texture,
        /// Whether it holds irradiance on that plane (Mitsuba) or intensity (pbrt).
        holds: crate::light::ProjectedImage,
        /// Factor on the irradiance.
        scale: f32,
        /// Tangents of the half fields of view along local x and y.
        tan_half_fov: glam::Vec2,
    },
    /// Parallel light from infinity (Mitsuba `directional`).
    Directional {
        /// World direction the light travels in.
        direction: Vec3,
        /// Irradiance on a surface facing the light, W/m².
        irradiance: Rgb,
    },
}

/// Which image axis `fov` spans (Mitsuba's `fov_axis`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FovAxis {
    /// Horizontal.
    X,
    /// Vertical.
    Y,
    /// The image diagonal.
    Diagonal,
    /// The shorter image side.
    Smaller,
    /// The longer image side.
    Larger,
}

/// How camera space maps to the film.
#[derive(Clone, Debug, PartialEq)]
pub enum Projection {
    /// Rays through a centre of projection (Mitsuba `perspective`, `thinlens`).
    Perspective,
    /// Parallel rays along +Z from the camera-space square x ∈ [-1, 1] (over the width),
    /// y ∈ [-1/aspect, 1/aspect] (Mitsuba `orthographic`; `to_world`'s scale sets the extent).
    Orthographic,
    /// Rays in every direction from the camera's origin, the film a map of the sphere (pbrt's
    /// `spherical` camera): film point (u, v) ∈ [0, 1]² looks along the direction pbrt gives
    /// it in its camera space (+y up, the image's top; +z at the centre of an equirectangular
    /// image), mirrored into lightpath's, whose +x is pbrt's −x.
    Spherical(SphereMapping),
    /// Rays from the film traced through a lens system (pbrt's `realistic` camera; see
    /// [`crate::camera::realistic`]), each weighted by the irradiance it carries to the film.
    Realistic(std::sync::Arc<crate::camera::realistic::LensSystem>),
    /// Mitsuba's `radiancemeter`: the radiance arriving along one ray, from the camera's
    /// origin along its +Z (see [`crate::camera::meter`]).
    Radiancemeter,
    /// Mitsuba's `distant`: the radiance leaving the scene against the camera's +Z, averaged
    /// over the points the target gives, by rays along +Z from outside the scene.
    Distant(crate::camera::meter::DistantTarget),
    /// Mitsuba's `irradiancemeter`: the irradiance averaged over a surface, by rays leaving it.
    Irradiancemeter(std::sync::Arc<crate::camera::meter::MeterSurface>),
    /// Mitsuba's `batch`: several cameras side by side, each rendering its slice of the film
    /// (the film's width split evenly among them, in order). The sub-cameras' own media and
    /// shutters play no part, as in Mitsuba.
    Batch(std::sync::Arc<[CameraDesc]>),
}

/// How a spherical camera's film maps the sphere of directions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SphereMapping {
    /// Clarberg's equal-area square (pbrt's default, the layout of its environment maps).
    EqualArea,
    /// Latitude and longitude: θ = π·v from +y, φ = 2π·u.
    Equirectangular,
}

/// A camera: perspective (pinhole when `aperture_radius` is 0, thin lens otherwise) or
/// orthographic.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraDesc {
    /// Perspective or orthographic.
    pub projection: Projection,
    /// Camera-to-world transform in Mitsuba's camera space (+Z forward, +Y up, +X image left).
    pub to_world: Mat4,
    /// Full field of view in degrees along `fov_axis`.
    pub fov_degrees: f32,
    /// The axis `fov_degrees` spans.
    pub fov_axis: FovAxis,
    /// Distance of the near clipping plane along the view axis.
    pub near_clip: f32,
    /// Distance of the far clipping plane along the view axis.
    pub far_clip: f32,
    /// Lens radius in world units (0: pinhole).
    pub aperture_radius: f32,
    /// Distance of the plane in focus along the view axis.
    pub focus_distance: f32,
    /// Mitsuba's `principal_point_offset_x`/`_y` (perspective only): the principal point's
    /// offset from the image centre, as a fraction of the film's width and height (a lens
    /// shift: positive x moves the content left, positive y up).
    pub principal_point_offset: glam::Vec2,
    /// The medium the camera is in (`None`: vacuum).
    pub medium: Option<crate::medium::Medium>,
    /// The times the shutter opens and closes (pbrt's `shutteropen`, `shutterclose`): camera
    /// rays are spread over them where something in the scene moves.
    pub shutter: [f32; 2],
    /// How the camera moves during the shutter interval, if it does (pbrt's animated camera
    /// transform); `to_world` is then where it is at the motion's start.
    pub motion: Option<CameraMotion>,
}

/// A camera's motion: camera space to world is `start` at `times[0]` and `end` at
/// `times[1]`, interpolated as [`crate::math::AnimatedTransform`] does, after `local`, a fixed
/// change of camera space (the loader's mirroring of pbrt's camera space into Mitsuba's,
/// which must not be interpolated with the motion).
#[derive(Clone, Debug, PartialEq)]
pub struct CameraMotion {
    /// The motion's transform at its start time; must be invertible.
    pub start: Mat4,
    /// The motion's transform at its end time; must be invertible.
    pub end: Mat4,
    /// The start and end times (finite, increasing).
    pub times: [f32; 2],
    /// Applied first, at every time.
    pub local: Mat4,
}

/// Pixel reconstruction filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FilterDesc {
    /// One pixel wide box (radius 0.5).
    Box,
    /// A separable filter `f(x)·f(y)`, one profile per axis.
    Separable {
        /// Profile along x.
        x: FilterProfile,
        /// Profile along y.
        y: FilterProfile,
        /// Mitsuba's film: samples only inside the image, so a pixel near the border is
        /// filtered by the part of the filter inside it, renormalised. pbrt's (false): camera
        /// rays also leave from beyond the border, and every pixel has the whole filter.
        clip_to_image: bool,
    },
}

/// One axis of a separable pixel filter, offsets in pixels; zero beyond `radius`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FilterProfile {
    /// 1 (pbrt `box` with a radius other than ½).
    Box {
        /// Half-width.
        radius: f32,
    },
    /// `1 − |x|/r` (Mitsuba `tent`, pbrt `triangle`).
    Tent {
        /// Half-width `r`.
        radius: f32,
    },
    /// `exp(−x²/2σ²) − exp(−r²/2σ²)`, clamped at 0 (Mitsuba: `r = 4σ`; pbrt: `r = 1.5`).
    Gaussian {
        /// σ.
        stddev: f32,
        /// Half-width `r`.
        radius: f32,
    },
    /// The Mitchell–Netravali cubic (1988) of `2|x|/r` (Mitsuba `mitchell`, `catmullrom`
    /// with B = 0, C = ½; pbrt `mitchell`).
    Mitchell {
        /// B.
        b: f32,
        /// C.
        c: f32,
        /// Half-width `r`.
        radius: f32,
    },
    /// The windowed sinc `sinc(x)·sinc(x/τ)` (Mitsuba `lanczos`: r = τ = lobes; pbrt `sinc`).
    Lanczos {
        /// Half-width `r`.
        radius: f32,
        /// τ.
        tau: f32,
    },
}

impl FilterDesc {
    /// Mitsuba's default reconstruction filter: a Gaussian of σ = 0.5 to 4σ.
    pub const MITSUBA_DEFAULT: FilterDesc = FilterDesc::Separable {
        x: FilterProfile::Gaussian { stddev: 0.5, radius: 2.0 },
        y: FilterProfile::Gaussian { stddev: 0.5, radius: 2.0 },
        clip_to_image: true,
    };
}

/// The image.
#[derive(Clone, Copy, Debug)]
pub struct FilmDesc {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Pixel filter.
    pub filter: FilterDesc,
    /// The factor the sensor applies to the radiance it records: pbrt-v4's imaging ratio,
    /// exposure time × ISO / 100 (1 in pbrt's defaults and for every other format).
    pub imaging_ratio: f32,
    /// A linear map on each sample's linear sRGB after the imaging ratio (pbrt-v4's white
    /// balance of its CIE 1931 sensor); `None`: the samples as rendered.
    pub white_balance: Option<glam::Mat3>,
    /// Where the image lies in a larger film (Mitsuba's crop window); `None`: the image is
    /// the whole film.
    pub crop: Option<CropWindow>,
}

impl FilmDesc {
    /// A `width × height` film with `filter` that records samples as rendered: imaging
    /// ratio 1, no white balance, no crop window.
    pub fn new(width: u32, height: u32, filter: FilterDesc) -> FilmDesc {
        FilmDesc { width, height, filter, imaging_ratio: 1.0, white_balance: None, crop: None }
    }
}

/// A window of a larger film (Mitsuba's `crop_offset_x`/`_y`, `crop_width`/`_height`): the
/// camera projects onto the whole film of `full_width × full_height` pixels, and the image is
/// the film's `width × height` pixels from (`x`, `y`). Pixel filters are clipped at the
/// window's edges, as Mitsuba's film clips them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CropWindow {
    /// Width of the whole film in pixels.
    pub full_width: u32,
    /// Height of the whole film in pixels.
    pub full_height: u32,
    /// Column of the window's first pixel.
    pub x: u32,
    /// Row of the window's first pixel.
    pub y: u32,
}

/// Which estimators the path integrator combines (the last two exist for tests).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Strategy {
    /// Next-event estimation and BSDF sampling combined by the power heuristic.
    Mis,
    /// Light sampling only: emission found by BSDF-sampled rays counts only after specular
    /// bounces and for camera rays.
    LightOnly,
    /// BSDF sampling only: no shadow rays, emission counted at full weight on every hit.
    BsdfOnly,
}

/// Path-tracer parameters with Mitsuba's depth semantics.
#[derive(Clone, Copy, Debug)]
pub struct IntegratorDesc {
    /// Longest path in segments (1: only directly visible emitters; 2: direct lighting);
    /// `None` is unbounded (Mitsuba's `max_depth = -1`).
    pub max_depth: Option<u32>,
    /// Path depth from which Russian roulette applies (Mitsuba's `rr_depth`, default 5).
    pub rr_depth: u32,
    /// Estimator combination.
    pub strategy: Strategy,
    /// Mitsuba's `hide_emitters`: camera rays pass through emitting shapes and see no
    /// environment; emitters seen after a bounce stay visible.
    pub hide_emitters: bool,
    /// How next-event estimation picks a light.
    pub light_sampler: LightSampler,
    /// Caps on single contributions: biased, off by default.
    pub clamp: SampleClamp,
    /// Mitsuba's and pbrt's `volpath`: masks are index-matched boundaries that add no path
    /// depth and let shadow rays through (see [`crate::integrator`]). Media are rendered
    /// either way; loaders drop them for integrators that ignore them.
    pub volumetric: bool,
    /// What each camera sample measures.
    pub estimate: Estimate,
}

/// What an integrator measures along each camera ray.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Estimate {
    /// The radiance arriving along it (the rendering equation).
    #[default]
    Radiance,
    /// Mitsuba's `depth` integrator: the distance to the first surface, from the ray's start on
    /// the near plane (0 where it meets none), in every channel.
    Depth,
}

/// Firefly control by clamping (biased, so off unless asked for): each contribution a path
/// adds, throughput × emitted radiance × MIS weight, is scaled down, hue kept, so that its
/// largest channel is at most the cap. Direct light is what reaches the camera after at most
/// one scattering (emitters seen directly, and light at the first hit); indirect is the rest.
/// Blender Cycles' `clamp_direct` and `clamp_indirect` draw the same line.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SampleClamp {
    /// Cap on direct contributions.
    pub direct: Option<f32>,
    /// Cap on indirect contributions.
    pub indirect: Option<f32>,
}

impl SampleClamp {
    /// `contribution` capped as light that scattered `scatterings` times.
    pub fn apply(&self, contribution: Rgb, scatterings: u32) -> Rgb {
        let cap = if scatterings <= 1 { self.direct } else { self.indirect };
        match cap {
            Some(cap) if contribution.max_component() > cap => contribution * (cap / contribution.max_component()),
            _ => contribution,
        }
    }
}

impl Default for IntegratorDesc {
    fn default() -> Self {
        IntegratorDesc {
            max_depth: None,
            rr_depth: 5,
            strategy: Strategy::Mis,
            hide_emitters: false,
            light_sampler: LightSampler::Power,
            clamp: SampleClamp::default(),
            volumetric: false,
            estimate: Estimate::Radiance,
        }
    }
}

/// The distribution from which next-event estimation picks a light (pbrt-v4's
/// `lightsampler` names). All are unbiased; they differ in variance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightSampler {
    /// In proportion to each light's emitted power, the environment included: lightpath's
    /// default, which spends few samples on dim lights.
    Power,
    /// Every light equally likely: Mitsuba 3's rule (its emitters' `sampling_weight` defaults
    /// to 1), so a Mitsuba scene renders with the per-sample variance of Mitsuba's own
    /// estimator, which its reference tests assume.
    Uniform,
    /// For each shading point from a BVH over the lights, area lights triangle by triangle,
    /// in proportion to a bound on the light each could send there (pbrt-v4's default,
    /// [`crate::light::LightBvh`]): near, bright, facing lights first.
    Bvh,
}

/// The sampler, samples per pixel and the seed every random number derives from.
#[derive(Clone, Copy, Debug)]
pub struct SamplerDesc {
    /// Where the random numbers come from.
    pub kind: SamplerKind,
    /// Samples per pixel.
    pub spp: u32,
    /// Seed.
    pub seed: u64,
}

/// lightpath's own choice where a format names none: its default sampler, 64 spp, seed 0.
impl Default for SamplerDesc {
    fn default() -> Self {
        SamplerDesc { kind: SamplerKind::default(), spp: 64, seed: 0 }
    }
}

/// The samplers (see [`crate::sampler`]). All are unbiased; they differ in how evenly a pixel's
/// samples cover each dimension, hence in variance.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SamplerKind {
    /// Independent uniform numbers (PCG32): Mitsuba's and pbrt's `independent`.
    Independent,
    /// One sample per stratum in every 1D and 2D draw.
    Stratified {
        /// Jitter inside the stratum; without it, strata centres (deterministic and biased).
        jitter: bool,
    },
    /// Owen-scrambled Sobol' points per pixel, padded by random permutation.
    Sobol,
    /// Owen-scrambled Sobol' points shared across the image in Morton order, with blue-noise
    /// error: the default of formats that do not name a sampler.
    #[default]
    ZSobol,
}

impl SamplerKind {
    /// The sampler's name, as `--sampler` and pbrt spell it.
    pub fn name(self) -> &'static str {
        match self {
            SamplerKind::Independent => "independent",
            SamplerKind::Stratified { .. } => "stratified",
            SamplerKind::Sobol => "sobol",
            SamplerKind::ZSobol => "zsobol",
        }
    }
}

/// A BSDF model and its (possibly textured) parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum BsdfDesc {
    /// Lambertian reflection with the given albedo.
    Diffuse {
        /// Albedo in [0, 1] per channel.
        reflectance: Texture,
    },
    /// Mitsuba `plastic`: diffuse base under a smooth dielectric coating.
    Plastic(crate::bsdf::PlasticDesc),
    /// Mitsuba `roughplastic`: diffuse base under a rough dielectric coating.
    RoughPlastic(crate::bsdf::RoughPlasticDesc),
    /// Mitsuba `pplastic` (without polarisation): rough reflection beside a diffuse term.
    PolarizedPlastic(crate::bsdf::PolarizedPlasticDesc),
    /// Mitsuba `principled` (the Disney BSDF with specular transmission).
    Principled(crate::bsdf::PrincipledDesc),
    /// Mitsuba `principledthin` (the thin-sheet Disney BSDF).
    PrincipledThin(crate::bsdf::PrincipledThinDesc),
    /// Mitsuba's `conductor`: a smooth metal.
    Conductor(crate::bsdf::ConductorDesc),
    /// Mitsuba's `roughconductor`: a microfacet metal.
    RoughConductor(crate::bsdf::RoughConductorDesc),
    /// A smooth dielectric interface (Mitsuba `dielectric`).
    Dielectric(DielectricDesc),
    /// A rough dielectric interface (Mitsuba `roughdielectric`).
    RoughDielectric(RoughDielectricDesc),
    /// A thin dielectric slab (Mitsuba `thindielectric`).
    ThinDielectric(ThinDielectricDesc),
    /// pbrt-v4's `diffusetransmission`: Lambertian reflection and transmission, each colour
    /// clamped to [0, 1] when evaluated.
    DiffuseTransmission {
        /// Reflectance R (f = R/π on the side of `wo`).
        reflectance: Texture,
        /// Transmittance T (f = T/π across).
        transmittance: Texture,
    },
    /// A hair fibre (pbrt-v4 `hair`, Mitsuba `hair`), for curves: the fibre runs along ∂p/∂u.
    Hair(crate::bsdf::HairDesc),
    /// Measured reflectance from an RGL `.bsdf` file (pbrt-v4 and Mitsuba `measured`).
    Measured(std::sync::Arc<crate::bsdf::MeasuredData>),
    /// pbrt-v4's `coateddiffuse` and `coatedconductor`: a Lambertian or metal base under a
    /// dielectric coat (stochastic).
    Coated(crate::bsdf::CoatedDesc),
    /// Mitsuba's `blendbsdf`: `(1 − weight)·f₀ + weight·f₁`.
    Blend {
        /// The blend weight in [0, 1] (scalar lookup).
        weight: Texture,
        /// The two blended materials (each one-sided or `twosided`).
        bsdfs: Box<[MaterialDesc; 2]>,
    },
    /// Mitsuba's `mask`: the nested material with probability `opacity`, else a pass-through
    /// (null) interaction that continues the path unchanged.
    Mask {
        /// The opacity in [0, 1] (scalar lookup).
        opacity: Texture,
        /// The masked material (one-sided or `twosided`).
        material: Box<MaterialDesc>,
    },
    /// Mitsuba's `normalmap`: the nested BSDF in a shading frame whose normal is read from an
    /// RGB texture, `n = normalize(2·rgb − 1)` in the unperturbed (s, t, n) frame.
    NormalMap {
        /// The tangent-space normals, encoded in [0, 1] (a `raw` bitmap).
        normalmap: Texture,
        /// The perturbed BSDF.
        bsdf: Box<BsdfDesc>,
    },
    /// Mitsuba's `bumpmap`: the nested BSDF with the normal of the surface displaced along
    /// its normal by `scale · texture` (scalar lookup).
    BumpMap {
        /// The height field.
        texture: Texture,
        /// Height multiplier.
        scale: f32,
        /// The perturbed BSDF.
        bsdf: Box<BsdfDesc>,
    },
}

/// What a surface does on each side. Mitsuba semantics: a reflective BSDF is one-sided (black
/// from behind) unless wrapped in `twosided`, which gives the back a BSDF of its own.
#[derive(Clone, Debug, PartialEq)]
pub struct MaterialDesc {
    /// BSDF seen from the side the geometric normal points to.
    pub front: BsdfDesc,
    /// BSDF seen from behind, with the normal flipped; `None`: black from behind.
    pub back: Option<BsdfDesc>,
}

impl MaterialDesc {
    /// A one-sided material.
    pub fn one_sided(bsdf: BsdfDesc) -> MaterialDesc {
        MaterialDesc { front: bsdf, back: None }
    }
    /// True when a side disperses light ([`BsdfDesc::disperses`]).
    pub fn disperses(&self) -> bool {
        self.front.disperses() || self.back.as_ref().is_some_and(BsdfDesc::disperses)
    }
    /// The same BSDF on both sides (Mitsuba `twosided` with one nested BSDF).
    pub fn two_sided(bsdf: BsdfDesc) -> MaterialDesc {
        MaterialDesc { front: bsdf.clone(), back: Some(bsdf) }
    }
    /// A BSDF that acts on either side of the surface, as pbrt's materials and OBJ's do:
    /// reflection models mirrored onto the back ([`two_sided`](Self::two_sided)); refracting
    /// dielectrics as they are, since they tell light that enters from light that leaves by
    /// the side it arrives on (mirrored, leaving light would refract as if entering again),
    /// and hair, which is only met from outside.
    pub fn either_side(bsdf: BsdfDesc) -> MaterialDesc {
        match bsdf.unperturbed() {
            BsdfDesc::Dielectric(_) | BsdfDesc::RoughDielectric(_) | BsdfDesc::Hair(_) => MaterialDesc::one_sided(bsdf),
            _ => MaterialDesc::two_sided(bsdf),
        }
    }
}

/// How texture coordinates and tangents are defined on a shape.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Parameterization {
    /// From the mesh: interpolated vertex uvs (or Mitsuba's fallback, the barycentrics
    /// (b₁, b₂)), per-triangle tangents.
    #[default]
    Mesh,
    /// Mitsuba's `sphere`: the unit sphere placed by `to_world`, with uv = (φ/2π, θ/π) about
    /// its local z axis, ∂p/∂u and ∂p/∂v of that map, and the exact normal, all evaluated at
    /// the hit point instead of interpolated over the tessellation (which would break the
    /// texture seam and tilt tangents).
    Sphere {
        /// Object (unit sphere) to world.
        to_world: Mat4,
    },
    /// pbrt-v4's triangle meshes: interpolated vertex uvs, or where the mesh has none, each
    /// triangle's corners at pbrt's uv (0, 0), (1, 0), (1, 1) (with v flipped into lightpath's
    /// convention, as the pbrt loader flips mesh uvs: uv = (b₁ + b₂, 1 − b₂); ∂p/∂u and ∂p/∂v
    /// follow from those), where Mitsuba's fallback is uv = (b₁, b₂).
    CornerUv,
}

/// A mesh, its material and optional area emission.
#[derive(Clone, Debug)]
pub struct ShapeDesc {
    /// Where texture coordinates, tangents and shading normals come from.
    pub parameterization: Parameterization,
    /// Where the shape came from (e.g. `scene.xml:12`), for error messages.
    pub name: String,
    /// The geometry, in world space (or in its group's object space for a group's member).
    pub mesh: TriangleMesh,
    /// Surface material.
    pub material: MaterialDesc,
    /// Radiance emitted from the front faces (Mitsuba `area` emitter), if any: a colour or a
    /// texture looked up at the surface's uv.
    pub emission: Option<Texture>,
    /// The emission leaves the back faces too (pbrt-v4's `twosided` diffuse area light; Mitsuba's
    /// area emitters are front-only).
    pub two_sided_emission: bool,
    /// The media the mesh bounds (see [`crate::medium`]).
    pub media: crate::medium::MediumBoundary,
}

/// Shapes that instances place, in the group's object space. Members must not emit: lights
/// are sampled in world space, so loaders place emitters as world-space shapes.
#[derive(Clone, Debug, Default)]
pub struct ShapeGroupDesc {
    /// Where the group came from (e.g. `scene.xml:12`), for messages.
    pub name: String,
    /// The members.
    pub shapes: Vec<ShapeDesc>,
}

/// One placement of a shape group.
#[derive(Clone, Debug)]
pub struct InstanceDesc {
    /// Where the instance came from, for messages.
    pub name: String,
    /// Index of the group in [`SceneDesc::groups`].
    pub group: u32,
    /// Group object space to world; must be invertible.
    pub to_world: Mat4,
    /// The material and media that replace the member's, for a group of one shape: how a
    /// loader places one shared mesh many times in different materials (Mitsuba's spheres),
    /// so that its triangles and BVH are stored once.
    pub surface: Option<InstanceSurface>,
    /// How it moves during the shutter interval, if it does (`to_world` is then where it is
    /// at the motion's start).
    pub motion: Option<InstanceMotion>,
}

/// An instance's motion: from its `to_world` at `times[0]` to `end` at `times[1]`,
/// interpolated as [`crate::math::AnimatedTransform`] does (pbrt-v4's animated transforms).
#[derive(Clone, Debug, PartialEq)]
pub struct InstanceMotion {
    /// Group object space to world at the end time; must be invertible.
    pub end: Mat4,
    /// The start and end times (finite, increasing).
    pub times: [f32; 2],
}

/// What an instance's one shape is made of, in place of its group member's.
#[derive(Clone, Debug)]
pub struct InstanceSurface {
    /// The material.
    pub material: MaterialDesc,
    /// The media the shape bounds.
    pub media: crate::medium::MediumBoundary,
}

impl ShapeDesc {
    /// The shape moved by `m`: its mesh transformed (see [`TriangleMesh::transform`]) and an
    /// analytic sphere's parameterisation with it.
    pub fn transformed(mut self, m: &Mat4) -> ShapeDesc {
        self.mesh.transform(m);
        if let Parameterization::Sphere { to_world } = &mut self.parameterization {
            *to_world = *m * *to_world;
        }
        self
    }
}

impl SceneDesc {
    /// Removes every medium, around the camera and bounded by shapes (for integrators that
    /// ignore media); true if there were any.
    pub fn remove_media(&mut self) -> bool {
        let mut removed = self.camera.medium.take().is_some();
        for s in self.shapes.iter_mut().chain(self.groups.iter_mut().flat_map(|g| g.shapes.iter_mut())) {
            removed |= std::mem::take(&mut s.media) != crate::medium::MediumBoundary::None;
        }
        for s in self.instances.iter_mut().filter_map(|i| i.surface.as_mut()) {
            removed |= std::mem::take(&mut s.media) != crate::medium::MediumBoundary::None;
        }
        removed
    }

    /// The same scene with every instance that does not move replaced by world-space copies
    /// of its group's shapes (named "`instance` instance of `shape`"), and no groups where
    /// nothing moves: what a one-level BVH renders, and the reference the two-level BVH is
    /// tested against. An instance naming no group places nothing here;
    /// [`Scene::new`](super::Scene::new) refuses it.
    pub fn flattened(mut self) -> SceneDesc {
        // Instances that move stay instances (a world-space copy would stand still), and
        // their groups with them.
        let (moving, still): (Vec<_>, Vec<_>) =
            std::mem::take(&mut self.instances).into_iter().partition(|i| i.motion.is_some());
        let groups = if moving.is_empty() { std::mem::take(&mut self.groups) } else { self.groups.clone() };
        self.instances = moving;
        for inst in still {
            let Some(group) = groups.get(inst.group as usize) else { continue };
            for s in &group.shapes {
                let mut s = s.clone().transformed(&inst.to_world);
                s.name = format!("{} instance of {}", inst.name, s.name);
                if let Some(surface) = &inst.surface {
                    (s.material, s.media) = (surface.material.clone(), surface.media.clone());
                }
                self.shapes.push(s);
            }
        }
        self
    }
}
