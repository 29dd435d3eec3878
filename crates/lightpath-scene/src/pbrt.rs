//! pbrt-v4 scene files (`.pbrt`), a subset, with file:line:column in every error.
//!
//! Read: `Include`/`Import` (files whose names end in `.gz` decompressed, as pbrt-v4 reads
//! them; `plymesh` files too); `Translate`, `Rotate`, `Scale`, `LookAt`, `Transform`,
//! `ConcatTransform`, `Identity`, `CoordinateSystem`/`CoordSysTransform`, `ReverseOrientation`;
//! `ActiveTransform` and `TransformTimes` (start and end transforms: a shape or object
//! instance whose two differ moves from the one to the other, a moving shape made an object
//! of its own, `InstanceMotion`; a camera whose two differ moves, `CameraMotion`; a moving
//! area light, curve or shape inside an object definition is refused; a light or medium takes
//! its start transform with a warning, as in pbrt); the camera's `shutteropen`/`shutterclose`;
//! `AttributeBegin`/`AttributeEnd` (and pbrt-v3's `TransformBegin`/`TransformEnd`, read as
//! attribute blocks with a warning, as pbrt-v4 reads them); `Attribute` (defaults for the
//! parameters of shapes, lights, materials, media or textures); `Option` (`seed`; the others
//! are checked, and warned about where they would change the image); `ColorSpace "srgb"` (other
//! colour spaces are refused); `ObjectBegin`/`ObjectEnd`/`ObjectInstance` (flattened into
//! world-space copies, see below); `Camera "perspective"` (`fov` along the shorter image
//! axis, `lensradius`, `focaldistance`, and `shutteropen`/`shutterclose` for the exposure
//! time), `"orthographic"` (its `screenwindow`, by default the shorter side 2 units; a
//! window centred on the axis only, no lens), `"spherical"` (`mapping` `equalarea` or
//! `equirectangular`) and `"realistic"` (`lensfile`, `aperturediameter`, `focusdistance`:
//! the lens system traced as pbrt-v4 traces it, see lightpath's `camera::realistic`, with
//! `aperture` a built-in diaphragm, `gaussian`, `square`, `pentagon` or `star`, or an image
//! file); `Film` (`xresolution`,
//! `yresolution`, `diagonal` for a realistic camera, `iso`: the image is scaled by pbrt-v4's
//! imaging ratio, exposure time × ISO / 100; `whitebalance` adapts the CIE 1931 sensor's XYZ
//! from the CIE daylight illuminant of that temperature to D65 by pbrt's Bradford von Kries
//! scaling; another `sensor` than `cie1931` is not modelled, with a warning; `cropwindow` or `pixelbounds`: the image is
//! that window of the film); `Sampler`
//! (`independent`, `stratified`, `paddedsobol`, `zsobol` and their parameters; `sobol`,
//! `halton`, `pmj02bn` by the nearest lightpath sampler with a warning; see `sampler` below;
//! without one, pbrt's default zsobol at 16 spp); `Integrator` (`maxdepth`; pbrt counts bounces, so Mitsuba's depth is one
//! more; integrators other than `path`/`volpath` render with the volumetric path tracer and a
//! warning);
//! `PixelFilter` (`box`, `gaussian`, `mitchell`, `sinc`, `triangle` with pbrt-v4's parameters and
//! defaults, unclipped at the image border as in pbrt; pbrt-v4's Gaussian when none is given); `Material` and
//! `MakeNamedMaterial`/`NamedMaterial` of types `diffuse`, `conductor`, `dielectric`,
//! `thindielectric`, `coateddiffuse`, `coatedconductor`, `diffusetransmission`, `mix` and `interface`, with
//! `normalmap` and `displacement` (bump mapping; the `materials` module lists their parameters
//! and mappings); `Texture` of classes `constant`, `scale`, `mix`, `directionmix`, `bilerp`,
//! `checkerboard`, `imagemap`, `dots` and the noise classes `fbm`, `wrinkled`, `windy` and
//! `marble` (the `textures` module).
//! Participating media (`media` module): `MakeNamedMedium` of type `homogeneous`, `uniformgrid` or `rgbgrid`, placed by
//! `MediumInterface` (on shapes, and around the camera by the outside medium current at
//! `Camera`); the default `volpath` renders them, `Integrator "path"` ignores them as pbrt's
//! does.
//! Spectral parameters (`rgb`, `blackbody`, inline, named and file `spectrum`s) are converted
//! to linear sRGB at load time by their use: reflectance, unbounded (indices of refraction) or
//! light (the `spectra` module). Parameters nothing reads are reported as warnings with their
//! location (pbrt-v4 makes them errors).
//!
//! Shapes (`shapes` module for the tessellated ones): `trianglemesh` (`P`, `indices`, `N`,
//! `uv`; `S` and `faceIndices` are ignored with a warning), `plymesh` (`filename`;
//! `displacement` is ignored with a warning), `bilinearmesh` (`P`, `indices`, `N`, `uv`,
//! tessellated), `sphere` (`radius`, `zmin`, `zmax`, `phimax`; whole spheres keep the analytic
//! uv and normals, cut ones are tessellated), `disk` (`height`, `radius`, `innerradius`,
//! `phimax`) and `cylinder` (`radius`, `zmin`, `zmax`, `phimax`), tessellated with pbrt's uv.
//! Every shape takes `float alpha` (below 1: Mitsuba's `mask` around the material, which is
//! pbrt's stochastic alpha test; an area light's emission is scaled by α, what that test lets
//! through on average), and `texture alpha` a float texture as the mask's opacity. `loopsubdiv` (`P`,
//! `indices`, `levels`) is subdivided onto Loop's limit surface with its normals, as pbrt-v4
//! does (`loop_subdiv` module). `curve` makes round curves (see `shapes`' `curve`); `alpha`
//! does not apply to them.
//!
//! Lights (`lights` module): `AreaLightSource "diffuse"` (`L` or an image `filename` read at
//! the surface's uv, `scale`, `twosided`: both faces emit, `power`); `LightSource` `point`
//! (`I`, `from`, `power`), `spot` (`I`, `from`, `to`, `coneangle`, `conedeltaangle` with
//! pbrt's smoothstep falloff, `power`), `distant` (`L`, `from`, `to`, `illuminance`) and
//! `infinite` (`L`, or `filename` holding pbrt's square equal-area octahedral map, `illuminance`;
//! `portal` is ignored with a warning) and `projection` (`filename`, `fov`, `power`: the
//! image as intensity, on lightpath's projector) and `goniometric` (`I`, `filename`: a square
//! equal-area diagram, `power`), all with `scale`.
//!
//! Instancing: shapes between `ObjectBegin` and `ObjectEnd` are stored, with the transform
//! current at each, as a shape group; an `ObjectInstance` places the group, its own transform
//! applied on top (pbrt's `renderFromInstance`), so the object's geometry is stored once
//! however many instances place it (a two-level BVH); an instance whose transform is not
//! invertible is skipped with a warning. Instances are resolved
//! at the end of the file, so an object may be used before its definition. Area lights in an
//! object definition are ignored with a warning, as pbrt-v4 does.
//!
//! Orientation: pbrt's camera space is left-handed (+x to the image's right), Mitsuba's +X is
//! the image's left, so the camera-to-world matrix gets a mirrored x axis and the image comes
//! out as pbrt renders it. A triangle's front face (where an area light emits) is, as in pbrt,
//! the side of its vertex normals when it has them, flipped by `ReverseOrientation` and by
//! transforms that swap handedness; analytic shapes (spheres, disks, cylinders) face outward
//! (+z for disks), `ReverseOrientation` turning them inward. Texture coordinates are pbrt's
//! with v flipped (`shapes::pbrt_uv`), the convention of lightpath's image lookups.

use crate::error::{ErrorKind, LoadError, Location, Result};
use glam::{DMat4, DVec3, Mat4, Vec3};
use lightpath::camera::realistic::{parse_lens_file, Aperture, LensSystem};
use lightpath::geometry::Placement;
use lightpath::medium::Medium;
use lightpath::sampler::{strata_grid, MAX_SPP};
use lightpath::scene::{
    BsdfDesc, CameraDesc, CameraMotion, CropWindow, FilmDesc, FilterDesc, FilterProfile, FovAxis, InstanceDesc,
    InstanceMotion, IntegratorDesc, LightDesc, LightSampler, Projection, SamplerDesc, SamplerKind, SceneDesc,
    ShapeDesc, ShapeGroupDesc, SphereMapping,
};
use lightpath::texture::Texture;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

mod lights;
mod loop_subdiv;
mod materials;
mod media;
mod shapes;
mod spectra;
mod textures;

use materials::PbrtMaterial;

/// The shapes the loader reads.
const SUPPORTED_SHAPES: &str = "trianglemesh, plymesh, bilinearmesh, loopsubdiv, sphere, disk, cylinder, curve";

/// A token and where it starts.
#[derive(Clone, Debug)]
struct Token {
    text: String,
    /// A quoted string (quotes removed).
    quoted: bool,
    loc: Location,
}

fn tokenize(text: &str, file: &Path) -> Result<Vec<Token>> {
    let mut tokens = Vec::new();
    let (mut line, mut col) = (1u32, 1u32);
    let mut chars = text.chars().peekable();
    while let Some(&c) = chars.peek() {
        let loc = Location::new(file, line, col);
        let bump = |c: char, line: &mut u32, col: &mut u32| {
            if c == '\n' {
                *line += 1;
                *col = 1;
            } else {
                *col += 1;
            }
        };
        if c.is_whitespace() {
            chars.next();
            bump(c, &mut line, &mut col);
        } else if c == '#' {
            while let Some(&c) = chars.peek() {
                if c == '\n' {
                    break;
                }
                chars.next();
                bump(c, &mut line, &mut col);
            }
        } else if c == '[' || c == ']' {
            chars.next();
            bump(c, &mut line, &mut col);
            tokens.push(Token { text: c.to_string(), quoted: false, loc });
        } else if c == '"' {
            chars.next();
            bump(c, &mut line, &mut col);
            let mut s = String::new();
            loop {
                match chars.next() {
                    Some('"') => {
                        bump('"', &mut line, &mut col);
                        break;
                    }
                    Some('\n') | None => return Err(LoadError::parse(loc, "unterminated string")),
                    Some(c) => {
                        bump(c, &mut line, &mut col);
                        s.push(c);
                    }
                }
            }
            tokens.push(Token { text: s, quoted: true, loc });
        } else {
            let mut s = String::new();
            while let Some(&c) = chars.peek() {
                if c.is_whitespace() || c == '"' || c == '[' || c == ']' || c == '#' {
                    break;
                }
                chars.next();
                bump(c, &mut line, &mut col);
                s.push(c);
            }
            tokens.push(Token { text: s, quoted: false, loc });
        }
    }
    Ok(tokens)
}

/// A parameter value list.
#[derive(Clone, Debug)]
enum Values {
    Numbers(Vec<f64>),
    Strings(Vec<String>),
    Bools(Vec<bool>),
}

#[derive(Clone, Debug)]
struct Param {
    ty: String,
    name: String,
    values: Values,
    loc: Location,
    used: std::cell::Cell<bool>,
}

/// A directive's parameter list, with lookups that mark what was used.
struct Params {
    list: Vec<Param>,
}

impl Params {
    fn find(&self, name: &str) -> Option<&Param> {
        let p = self.list.iter().find(|p| p.name == name)?;
        p.used.set(true);
        Some(p)
    }
    fn numbers(&self, name: &str) -> Result<Option<(&[f64], &Location)>> {
        match self.find(name) {
            None => Ok(None),
            Some(Param { values: Values::Numbers(v), loc, .. }) => Ok(Some((v, loc))),
            Some(p) => Err(LoadError::invalid(&p.loc, format!("parameter \"{name}\" must be numeric"))),
        }
    }
    fn float(&self, name: &str, default: f64) -> Result<f64> {
        Ok(match self.numbers(name)? {
            None => default,
            Some((v, _)) if v.len() == 1 => v[0],
            Some((_, loc)) => return Err(LoadError::invalid(loc, format!("parameter \"{name}\" needs one value"))),
        })
    }
    fn string(&self, name: &str) -> Result<Option<String>> {
        match self.find(name) {
            None => Ok(None),
            Some(Param { values: Values::Strings(v), .. }) if v.len() == 1 => Ok(Some(v[0].clone())),
            Some(p) => Err(LoadError::invalid(&p.loc, format!("parameter \"{name}\" must be one string"))),
        }
    }
    fn bool(&self, name: &str, default: bool) -> Result<bool> {
        match self.find(name) {
            None => Ok(default),
            Some(Param { values: Values::Bools(v), .. }) if v.len() == 1 => Ok(v[0]),
            Some(p) => Err(LoadError::invalid(&p.loc, format!("parameter \"{name}\" must be one bool"))),
        }
    }
    /// Warnings for parameters nothing read.
    fn unused(&self, directive: &str, warnings: &mut Vec<String>) {
        for p in self.list.iter().filter(|p| !p.used.get()) {
            warnings.push(format!(
                "{}: {directive}: parameter \"{} {}\" is not supported and is ignored",
                p.loc, p.ty, p.name
            ));
        }
    }
}

#[derive(Clone)]
struct GraphicsState {
    /// The current transformation matrix at the shutter's opening (pbrt's start transform).
    ctm: DMat4,
    /// The current transformation matrix at its closing (pbrt's end transform): it differs
    /// from `ctm` only after transforms given under `ActiveTransform StartTime` or `EndTime`,
    /// which make what follows move (motion blur).
    ctm_end: DMat4,
    /// Which of the two transforms the transform directives change (`ActiveTransform`).
    active: ActiveTransform,
    /// `Attribute` defaults for the parameters of the directives of each target.
    attributes: Attributes,
    reverse_orientation: bool,
    material: PbrtMaterial,
    area_light: Option<lights::AreaEmission>,
    /// `MediumInterface`: the named media inside and outside the shapes that follow
    /// (`None`: vacuum).
    inside: Option<String>,
    outside: Option<String>,
}

/// The transforms that transform directives change: pbrt's `ActiveTransform All`,
/// `StartTime` or `EndTime`.
#[derive(Clone, Copy, PartialEq, Eq)]
enum ActiveTransform {
    All,
    Start,
    End,
}

/// Parameters given by `Attribute "target" …`: defaults for the directives of that target,
/// which their own parameters override; later `Attribute`s override earlier ones.
#[derive(Clone, Default)]
struct Attributes {
    shape: Vec<Param>,
    light: Vec<Param>,
    material: Vec<Param>,
    medium: Vec<Param>,
    texture: Vec<Param>,
}

/// The directives an `Attribute` target gives defaults to.
#[derive(Clone, Copy)]
enum AttributeTarget {
    /// `Shape`.
    Shape,
    /// `LightSource` and `AreaLightSource`.
    Light,
    /// `Material` and `MakeNamedMaterial`.
    Material,
    /// `MakeNamedMedium`.
    Medium,
    /// `Texture`.
    Texture,
}

/// What an `AttributeBegin` or `ObjectBegin` opened (pbrt pairs each with its own end).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Block {
    Attribute,
    Object,
}

/// An `ObjectBegin` … `ObjectEnd` definition: its shapes with the transform current at each
/// (pbrt's object space is world space as it was when the shape was given).
struct ObjectDefinition {
    shapes: Vec<ShapeDesc>,
}

/// An `ObjectInstance`: the object's name, the instance's transform, where it was given.
struct InstanceUse {
    name: String,
    /// The shapes of a moving shape's own group, which no name refers to (`name` is then
    /// only for messages).
    own: Option<Vec<ShapeDesc>>,
    to_world: DMat4,
    /// The end transform of an instance that moves.
    end: Option<DMat4>,
    loc: Location,
}

struct Parser {
    tokens: Vec<Token>,
    pos: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.pos)
    }
    fn next(&mut self) -> Option<Token> {
        let t = self.tokens.get(self.pos).cloned();
        self.pos += 1;
        t
    }
    fn quoted(&mut self, after: &Token) -> Result<Token> {
        match self.next() {
            Some(t) if t.quoted => Ok(t),
            Some(t) => {
                Err(LoadError::parse(t.loc, format!("expected a quoted string after {}, found {}", after.text, t.text)))
            }
            None => Err(LoadError::parse(after.loc.clone(), format!("{} needs a quoted argument", after.text))),
        }
    }
    /// `n` bare numbers, or a bracketed list of them.
    fn numbers(&mut self, after: &Token, n: usize) -> Result<Vec<f64>> {
        let bracketed = self.peek().is_some_and(|t| t.text == "[" && !t.quoted);
        if bracketed {
            self.next();
        }
        let mut v = Vec::new();
        while v.len() < n {
            let t = self
                .next()
                .ok_or_else(|| LoadError::parse(after.loc.clone(), format!("{} needs {n} numbers", after.text)))?;
            v.push(
                t.text
                    .parse::<f64>()
                    .map_err(|_| LoadError::parse(t.loc.clone(), format!("expected a number, found \"{}\"", t.text)))?,
            );
        }
        if bracketed {
            match self.next() {
                Some(t) if t.text == "]" => {}
                Some(t) => return Err(LoadError::parse(t.loc, format!("expected ] after {n} numbers"))),
                None => return Err(LoadError::parse(after.loc.clone(), "missing ]")),
            }
        }
        Ok(v)
    }
    fn params(&mut self) -> Result<Params> {
        let mut list = Vec::new();
        while let Some(t) = self.peek().filter(|t| t.quoted).cloned() {
            self.next();
            let mut parts = t.text.split_whitespace();
            let (Some(ty), Some(name), None) = (parts.next(), parts.next(), parts.next()) else {
                return Err(LoadError::parse(t.loc, format!("expected \"type name\", found \"{}\"", t.text)));
            };
            let mut raw = Vec::new();
            match self.next() {
                Some(v) if v.text == "[" && !v.quoted => loop {
                    match self.next() {
                        Some(v) if v.text == "]" && !v.quoted => break,
                        Some(v) => raw.push(v),
                        None => return Err(LoadError::parse(t.loc.clone(), "missing ] in parameter list")),
                    }
                },
                Some(v) => raw.push(v),
                None => return Err(LoadError::parse(t.loc.clone(), format!("parameter \"{}\" has no value", t.text))),
            }
            // A spectrum is numbers, or the name of a named spectrum or of a file.
            let strings =
                ty == "string" || ty == "texture" || (ty == "spectrum" && raw.first().is_some_and(|v| v.quoted));
            let values = match ty {
                _ if strings => Values::Strings(raw.into_iter().map(|v| v.text).collect()),
                "bool" => Values::Bools(
                    raw.iter()
                        .map(|v| match v.text.as_str() {
                            "true" => Ok(true),
                            "false" => Ok(false),
                            other => Err(LoadError::parse(
                                v.loc.clone(),
                                format!("expected true or false, found \"{other}\""),
                            )),
                        })
                        .collect::<Result<_>>()?,
                ),
                _ => Values::Numbers(
                    raw.iter()
                        .map(|v| {
                            v.text.parse::<f64>().map_err(|_| {
                                LoadError::parse(v.loc.clone(), format!("expected a number, found \"{}\"", v.text))
                            })
                        })
                        .collect::<Result<_>>()?,
                ),
            };
            list.push(Param { ty: ty.into(), name: name.into(), values, loc: t.loc, used: Default::default() });
        }
        Ok(Params { list })
    }
}

/// Loads a pbrt-v4 scene file.
pub fn load_pbrt(path: &Path) -> Result<crate::LoadedScene> {
    let mut loader = Loader { transform_times: [0.0, 1.0], shutter: [0.0, 1.0], ..Loader::default() };
    loader.file(path, &Location::file(path))?;
    loader.finish()
}

#[derive(Default)]
struct Loader {
    warnings: Vec<String>,
    stack: Vec<(Block, Location, GraphicsState)>,
    state: Option<GraphicsState>,
    named_materials: HashMap<String, PbrtMaterial>,
    /// Measured BSDF files read so far, each once however many materials name it.
    measured: HashMap<std::path::PathBuf, Arc<lightpath::bsdf::MeasuredData>>,
    float_textures: HashMap<String, Texture>,
    spectrum_textures: HashMap<String, Texture>,
    /// `CoordinateSystem`s: the start and end transforms.
    coordinate_systems: HashMap<String, (DMat4, DMat4)>,
    /// `WorldBegin` was read.
    world_begun: bool,
    /// The deprecation warning for `TransformBegin` was given.
    warned_transform_begin: bool,
    /// `TransformTimes`: when the start and end transforms hold (pbrt's default 0 and 1).
    transform_times: [f32; 2],
    /// The camera's `shutteropen` and `shutterclose` (pbrt's default 0 and 1).
    shutter: [f32; 2],
    /// `Option "seed"`: the seed of a sampler that names none (pbrt-v4's `Options->seed`).
    option_seed: Option<i64>,
    /// The `Sampler` directive gave a `seed`.
    sampler_seed_given: bool,
    camera: Option<PbrtCamera>,
    /// The camera's exposure time, shutterclose − shutteropen (pbrt's default 1).
    exposure_time: Option<f32>,
    /// The film's resolution, and its window's first pixel and size where it has one.
    film: Option<(u32, u32, Option<([u32; 2], [u32; 2])>)>,
    /// The film's diagonal in mm (pbrt's `diagonal`, for a `realistic` camera).
    film_diagonal: Option<f32>,
    /// The film's `iso` (pbrt's default 100).
    iso: Option<f32>,
    /// The film's `whitebalance`, as a map on linear sRGB.
    white_balance: Option<glam::Mat3>,
    /// The `PixelFilter`, pbrt-v4's Gaussian when none is given.
    filter: Option<FilterDesc>,
    sampler: Option<SamplerDesc>,
    max_depth: Option<u32>,
    /// The integrator's `lightsampler` (pbrt-v4's default `bvh` when absent).
    light_sampler: Option<LightSampler>,
    /// The `Integrator` named, with where (pbrt's default is `volpath`).
    integrator: Option<Token>,
    /// `MakeNamedMedium`s.
    named_media: HashMap<String, Medium>,
    /// The outside medium current at `Camera`: the camera's, resolved at the end.
    camera_medium: Option<(String, Location)>,
    shapes: Vec<ShapeDesc>,
    lights: Vec<LightDesc>,
    /// Round curves (`Shape "curve"`), in world space.
    curves: Vec<lightpath::scene::CurvesDesc>,
    /// The warning that flat and ribbon curves render as tubes was given.
    warned_flat_curves: bool,
    objects: HashMap<String, ObjectDefinition>,
    /// The object being defined, between `ObjectBegin` and `ObjectEnd`.
    open_object: Option<(String, ObjectDefinition)>,
    /// Instances are resolved at the end, as pbrt does: an object may be used before it is
    /// defined.
    instances: Vec<InstanceUse>,
    /// Whole spheres that do not emit, placed at the end (`spheres::place`).
    spheres: Vec<crate::spheres::Sphere>,
}

/// pbrt-v4's default `PixelFilter`: `gaussian` with its default radius and σ.
const PBRT_DEFAULT_FILTER: FilterDesc = FilterDesc::Separable {
    x: FilterProfile::Gaussian { stddev: 0.5, radius: 1.5 },
    y: FilterProfile::Gaussian { stddev: 0.5, radius: 1.5 },
    clip_to_image: false,
};

/// A `PixelFilter` with pbrt-v4's parameters and defaults (`filters.cpp`): pbrt keeps each
/// sample in its pixel and traces camera rays beyond the border, so the filter is not clipped.
fn pixel_filter(ty: &Token, params: &Params) -> Result<FilterDesc> {
    let default_radius = match ty.text.as_str() {
        "box" => 0.5,
        "gaussian" => 1.5,
        "mitchell" | "triangle" => 2.0,
        "sinc" => 4.0,
        other => {
            return Err(LoadError::unsupported(
                &ty.loc,
                format!("unsupported PixelFilter \"{other}\" (supported: box, gaussian, mitchell, sinc, triangle)"),
            ))
        }
    };
    let radius = |axis: &str| -> Result<f32> {
        let name = format!("{axis}radius");
        let r = params.float(&name, default_radius)?;
        let max = lightpath::film::MAX_RADIUS as f64;
        if !(r > 0.0 && r <= max) {
            let loc = params.find(&name).map_or(&ty.loc, |p| &p.loc);
            return Err(LoadError::invalid(loc, format!("{name} must be positive and at most {max}, found {r}")));
        }
        Ok(r as f32)
    };
    let (rx, ry) = (radius("x")?, radius("y")?);
    let profile = |radius: f32| -> Result<FilterProfile> {
        Ok(match ty.text.as_str() {
            "box" => FilterProfile::Box { radius },
            "triangle" => FilterProfile::Tent { radius },
            "gaussian" => {
                let sigma = params.float("sigma", 0.5)?;
                if !(sigma > 0.0 && sigma.is_finite()) {
                    return Err(LoadError::invalid(&ty.loc, format!("gaussian sigma must be positive, found {sigma}")));
                }
                FilterProfile::Gaussian { stddev: sigma as f32, radius }
            }
            "mitchell" => FilterProfile::Mitchell {
                b: params.float("B", 1.0 / 3.0)? as f32,
                c: params.float("C", 1.0 / 3.0)? as f32,
                radius,
            },
            _ => {
                let tau = params.float("tau", 3.0)?;
                if !(tau > 0.0 && tau.is_finite()) {
                    return Err(LoadError::invalid(&ty.loc, format!("sinc tau must be positive, found {tau}")));
                }
                FilterProfile::Lanczos { radius, tau: tau as f32 }
            }
        })
    };
    if ty.text == "box" && rx == 0.5 && ry == 0.5 {
        return Ok(FilterDesc::Box);
    }
    Ok(FilterDesc::Separable { x: profile(rx)?, y: profile(ry)?, clip_to_image: false })
}

/// The `Camera` directive: camera to world (pbrt's camera space), projection, field of view
/// (perspective), lens radius and focus distance, and an orthographic screen window's half
/// extents where one is given.
struct PbrtCamera {
    to_world: DMat4,
    /// Camera to world at the end time and the transform times, for a moving camera.
    motion: Option<(DMat4, [f32; 2])>,
    projection: Projection,
    fov: f32,
    lens: f32,
    focus: f32,
    screen: Option<[f64; 2]>,
    /// A `realistic` camera's lens, focused once the film's diagonal is known.
    realistic: Option<RealisticLens>,
}

/// A `realistic` camera's parameters: its lens file's interfaces (mm), the aperture diameter
/// (mm) and the focus distance, with where they come from.
struct RealisticLens {
    rows: Vec<[f32; 4]>,
    aperture_diameter: f32,
    focus_distance: f32,
    /// The stop's shape (`aperture`), where it is not round.
    aperture: Option<Arc<Aperture>>,
    file: PathBuf,
    loc: Location,
}

/// pbrt-v4's film window: `pixelbounds` [x0 x1 y0 y1] (pixels), or `cropwindow` [x0 x1 y0 y1]
/// (fractions of the film, whose pixels are ⌈res·x0⌉ to ⌈res·x1⌉, as pbrt rounds them); the
/// window's first pixel and size, `None` for the whole film.
fn film_window(params: &Params, width: u32, height: u32, at: &Location) -> Result<Option<([u32; 2], [u32; 2])>> {
    let read = |name: &str| -> Result<Option<[f64; 4]>> {
        match params.numbers(name)? {
            None => Ok(None),
            Some((v, _)) if v.len() == 4 => Ok(Some([v[0], v[1], v[2], v[3]])),
            Some((_, loc)) => Err(LoadError::invalid(loc, format!("Film \"{name}\" needs four values"))),
        }
    };
    let (bounds, which) = match (read("pixelbounds")?, read("cropwindow")?) {
        (Some(_), Some(_)) => {
            return Err(LoadError::invalid(at, "Film: both \"pixelbounds\" and \"cropwindow\" are given"))
        }
        (Some(b), None) => (b, "pixelbounds"),
        (None, Some(c)) => {
            if c.iter().any(|v| !(0.0..=1.0).contains(v)) {
                return Err(LoadError::invalid(at, format!("Film \"cropwindow\" {c:?} must lie in [0, 1]")));
            }
            let (w, h) = (width as f64, height as f64);
            ([(w * c[0]).ceil(), (w * c[1]).ceil(), (h * c[2]).ceil(), (h * c[3]).ceil()], "cropwindow")
        }
        (None, None) => return Ok(None),
    };
    let [x0, x1, y0, y1] = bounds;
    let inside = bounds.iter().all(|v| v.fract() == 0.0) && 0.0 <= x0 && x0 < x1 && x1 <= width as f64;
    if !(inside && 0.0 <= y0 && y0 < y1 && y1 <= height as f64) {
        return Err(LoadError::invalid(
            at,
            format!("Film \"{which}\" gives the pixels [{x0}, {x1}) × [{y0}, {y1}), not a window of the {width}×{height} film"),
        ));
    }
    let window = ([x0 as u32, y0 as u32], [(x1 - x0) as u32, (y1 - y0) as u32]);
    Ok((window != ([0, 0], [width, height])).then_some(window))
}

/// pbrt-v4's samplers: `independent` (`pixelsamples`, default 4), `stratified` (`xsamples` ×
/// `ysamples`, default 4 × 4, and `jitter`), `paddedsobol` and `zsobol` (`pixelsamples`, default
/// 16); `sobol` by the padded per-pixel Sobol' sampler and `halton` and `pmj02bn` by zsobol, with
/// a warning; `seed` for every one. Only pbrt's default `randomization`, `fastowen`, is
/// implemented; others are warned about.
fn sampler(ty: &Token, params: &Params, warnings: &mut Vec<String>) -> Result<SamplerDesc> {
    let integer = |name: &str, default: f64, min: f64, max: f64| -> Result<f64> {
        let v = params.float(name, default)?;
        if v.fract() != 0.0 || !(min..=max).contains(&v) {
            let loc = params.find(name).map_or(&ty.loc, |p| &p.loc);
            return Err(LoadError::invalid(loc, format!("\"{name}\" must be an integer between {min} and {max}")));
        }
        Ok(v)
    };
    let max = MAX_SPP as f64;
    let count = |name: &str, default: f64| integer(name, default, 1.0, max).map(|v| v as u32);
    let mut warn = |what: String| warnings.push(format!("{}: Sampler \"{}\": {what}", ty.loc, ty.text));
    let (kind, spp) = match ty.text.as_str() {
        "independent" => (SamplerKind::Independent, count("pixelsamples", 4.0)?),
        "stratified" => {
            let (x, y) = (count("xsamples", 4.0)?, count("ysamples", 4.0)?);
            let jitter = params.bool("jitter", true)?;
            let spp = x as u64 * y as u64;
            if spp > MAX_SPP as u64 {
                return Err(LoadError::invalid(&ty.loc, format!("xsamples × ysamples must be at most {MAX_SPP}")));
            }
            let (nx, ny) = strata_grid(spp as u32);
            if (x, y) != (nx, ny) {
                warn(format!("its {x} × {y} strata are rendered as {nx} × {ny}, the squarest grid of {spp}"));
            }
            (SamplerKind::Stratified { jitter }, spp as u32)
        }
        name @ ("sobol" | "paddedsobol" | "zsobol" | "halton" | "pmj02bn") => {
            let spp = count("pixelsamples", 16.0)?;
            if let Some(r) = params.string("randomization")?.filter(|r| r != "fastowen") {
                if !["none", "permutedigits", "owen"].contains(&r.as_str()) {
                    let loc = &params.find("randomization").unwrap().loc;
                    return Err(LoadError::invalid(loc, format!("unknown randomization \"{r}\"")));
                }
                warn(format!("randomization \"{r}\" is not implemented; samples are fast-Owen scrambled"));
            }
            let kind = match name {
                "sobol" => {
                    warn(
                        "pbrt's one image-wide Sobol' sequence is rendered by the per-pixel (padded) Sobol' sampler"
                            .into(),
                    );
                    SamplerKind::Sobol
                }
                "paddedsobol" => SamplerKind::Sobol,
                "zsobol" => SamplerKind::ZSobol,
                _ => {
                    warn("rendered by the zsobol sampler".into());
                    SamplerKind::ZSobol
                }
            };
            (kind, spp)
        }
        other => {
            return Err(LoadError::unsupported(
                &ty.loc,
                format!(
                    "unsupported Sampler \"{other}\" (supported: independent, stratified, sobol, paddedsobol, \
                     zsobol, halton, pmj02bn)"
                ),
            ))
        }
    };
    let seed = integer("seed", 0.0, i32::MIN as f64, i32::MAX as f64)? as i64;
    Ok(SamplerDesc { kind, spp, seed: seed as u64 })
}

/// The contents of the file at `path` (named at `from`), decompressed when its name ends in
/// `.gz`, as pbrt-v4 reads scene files and PLY meshes. The decompressed size is capped at
/// 2³² bytes, so a corrupt or hostile archive is an error rather than exhausted memory.
pub(crate) fn read_file(path: &Path, from: &Location) -> Result<Vec<u8>> {
    use std::io::Read;
    let io = |e: std::io::Error| LoadError::io(Some(from.clone()), path, &e);
    let bytes = std::fs::read(path).map_err(io)?;
    if path.extension().is_none_or(|e| !e.eq_ignore_ascii_case("gz")) {
        return Ok(bytes);
    }
    const LIMIT: u64 = 1 << 32;
    let mut out = Vec::new();
    flate2::read::MultiGzDecoder::new(bytes.as_slice()).take(LIMIT + 1).read_to_end(&mut out).map_err(|e| {
        LoadError::new(
            ErrorKind::Parse,
            Some(from.clone()),
            format!("cannot decompress \"{}\" (gzip): {e}", path.display()),
        )
    })?;
    if out.len() as u64 > LIMIT {
        return Err(LoadError::new(
            ErrorKind::Invalid,
            Some(from.clone()),
            format!("\"{}\" decompresses to more than {LIMIT} bytes", path.display()),
        ));
    }
    Ok(out)
}

fn default_state() -> GraphicsState {
    GraphicsState {
        ctm: DMat4::IDENTITY,
        ctm_end: DMat4::IDENTITY,
        active: ActiveTransform::All,
        attributes: Attributes::default(),
        reverse_orientation: false,
        material: PbrtMaterial::surface(BsdfDesc::Diffuse { reflectance: Texture::value(0.5) }),
        area_light: None,
        inside: None,
        outside: None,
    }
}

impl Loader {
    fn file(&mut self, path: &Path, from: &Location) -> Result<()> {
        let bytes = read_file(path, from)?;
        let text = String::from_utf8(bytes).map_err(|_| {
            LoadError::new(ErrorKind::Parse, Some(from.clone()), format!("\"{}\" is not UTF-8 text", path.display()))
        })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let mut p = Parser { tokens: tokenize(&text, path)?, pos: 0 };
        if self.state.is_none() {
            self.state = Some(default_state());
        }
        while let Some(t) = p.next() {
            if t.quoted {
                return Err(LoadError::parse(t.loc, format!("expected a directive, found \"{}\"", t.text)));
            }
            self.directive(&t, &mut p, &dir)?;
        }
        Ok(())
    }

    /// A `realistic` camera's parameters (pbrt-v4's defaults: a 1 mm aperture, focused at 10
    /// m) and its lens file (relative to the scene's folder), read now so that a missing or
    /// malformed file is named with the line that gives it. Aperture shapes other than the
    /// stop's circle are not modelled (a warning; pbrt scales them to the circle's
    /// brightness).
    fn realistic_lens(&mut self, params: &Params, dir: &Path, at: &Location) -> Result<RealisticLens> {
        let Some(name) = params.string("lensfile")? else {
            return Err(LoadError::invalid(at, "a realistic Camera needs a \"lensfile\""));
        };
        let loc = params.find("lensfile").expect("read above").loc.clone();
        let file = dir.join(&name);
        let text = std::fs::read_to_string(&file).map_err(|e| {
            LoadError::new(ErrorKind::Io, Some(loc.clone()), format!("lens file {}: {e}", file.display()))
        })?;
        let rows = parse_lens_file(&text)
            .map_err(|e| LoadError::invalid(&loc, format!("lens file {}: {e}", file.display())))?;
        // A built-in diaphragm's name, or an image file (its R, G and B averaged, as pbrt does).
        let aperture = match params.string("aperture")? {
            None => None,
            Some(name) if name.is_empty() => None,
            Some(name) => {
                let at_param = params.find("aperture").expect("read above").loc.clone();
                let shape = match Aperture::builtin(&name) {
                    Some(a) => a,
                    None => {
                        let path = dir.join(&name);
                        let img = crate::bitmap::load_rgb(&path, &at_param)?;
                        let mono: Vec<f32> = img.data.iter().map(|p| (p[0] + p[1] + p[2]) / 3.0).collect();
                        Aperture::from_image(img.width as usize, img.height as usize, &mono).map_err(|e| {
                            LoadError::invalid(&at_param, format!("aperture image {}: {e}", path.display()))
                        })?
                    }
                };
                Some(Arc::new(shape))
            }
        };
        let aperture_diameter = params.float("aperturediameter", 1.0)? as f32;
        let focus_distance = params.float("focusdistance", 10.0)? as f32;
        Ok(RealisticLens { rows, aperture_diameter, focus_distance, aperture, file, loc })
    }

    fn st(&mut self) -> &mut GraphicsState {
        self.state.as_mut().expect("set when the first file is read")
    }

    /// The current transformation matrix (at the shutter's opening, where it moves: pbrt
    /// too places textures by that one).
    fn ctm(&self) -> DMat4 {
        self.state.as_ref().expect("set when the first file is read").ctm
    }

    /// True when the start and end transforms differ: what is given now moves.
    fn ctm_moves(&self) -> bool {
        let st = self.state.as_ref().expect("set when the first file is read");
        st.ctm != st.ctm_end
    }

    /// The transform of a light or medium given at `loc`: pbrt renders these at their start
    /// transform when they move, with a warning, and so does lightpath.
    fn start_ctm(&mut self, what: &str, loc: &Location) -> DMat4 {
        if self.ctm_moves() {
            self.warnings.push(format!(
                "{loc}: {what} has an animated transform, which is not supported for it (as in pbrt); \
                 its start transform is used"
            ));
        }
        self.ctm()
    }

    /// Sets the active transforms (`ActiveTransform`) to `f` of themselves.
    fn transform(&mut self, f: impl Fn(DMat4) -> DMat4) {
        let st = self.st();
        if st.active != ActiveTransform::End {
            st.ctm = f(st.ctm);
        }
        if st.active != ActiveTransform::Start {
            st.ctm_end = f(st.ctm_end);
        }
    }

    fn directive(&mut self, t: &Token, p: &mut Parser, dir: &Path) -> Result<()> {
        let resolve = |name: &str| -> PathBuf { dir.join(name) };
        match t.text.as_str() {
            "Include" | "Import" => {
                let name = p.quoted(t)?;
                self.file(&resolve(&name.text), &name.loc)?;
            }
            "WorldBegin" => {
                self.world_begun = true;
                let st = self.st();
                (st.ctm, st.ctm_end, st.active) = (DMat4::IDENTITY, DMat4::IDENTITY, ActiveTransform::All);
                self.coordinate_systems.insert("world".into(), (DMat4::IDENTITY, DMat4::IDENTITY));
            }
            "AttributeBegin" => self.begin(Block::Attribute, t),
            "AttributeEnd" => self.end(Block::Attribute, t)?,
            // pbrt-v4 reads pbrt-v3's transform blocks as attribute blocks, which save the
            // whole graphics state, with a deprecation warning.
            "TransformBegin" => {
                if !self.warned_transform_begin {
                    self.warned_transform_begin = true;
                    self.warnings.push(format!(
                        "{}: TransformBegin/End are deprecated and read as AttributeBegin/End (as in pbrt-v4)",
                        t.loc
                    ));
                }
                self.begin(Block::Attribute, t);
            }
            "TransformEnd" => self.end(Block::Attribute, t)?,
            "ActiveTransform" => {
                let which = p.next().filter(|w| !w.quoted);
                let active = match which.as_ref().map(|w| w.text.as_str()) {
                    Some("All") => ActiveTransform::All,
                    Some("StartTime") => ActiveTransform::Start,
                    Some("EndTime") => ActiveTransform::End,
                    _ => {
                        let loc = which.map_or(t.loc.clone(), |w| w.loc);
                        return Err(LoadError::parse(loc, "ActiveTransform needs All, StartTime or EndTime"));
                    }
                };
                self.st().active = active;
            }
            "TransformTimes" => {
                // The times the start and end transforms hold at.
                let v = p.numbers(t, 2)?;
                if self.world_begun {
                    return Err(LoadError::invalid(&t.loc, "TransformTimes must come before WorldBegin"));
                }
                if !(v[0].is_finite() && v[1].is_finite() && v[0] <= v[1]) {
                    return Err(LoadError::invalid(
                        &t.loc,
                        format!("TransformTimes {} {}: the start must not follow the end", v[0], v[1]),
                    ));
                }
                self.transform_times = [v[0] as f32, v[1] as f32];
            }
            "ObjectBegin" => {
                let name = p.quoted(t)?;
                self.outside_objects(t)?;
                if self.objects.contains_key(&name.text) {
                    return Err(LoadError::invalid(&name.loc, format!("object \"{}\" is already defined", name.text)));
                }
                // pbrt: ObjectBegin also begins an attribute block.
                self.begin(Block::Object, t);
                self.open_object = Some((name.text, ObjectDefinition { shapes: Vec::new() }));
            }
            "ObjectEnd" => {
                self.end(Block::Object, t)?;
                let (name, def) = self.open_object.take().expect("an open Object block has a definition");
                self.objects.insert(name, def);
            }
            "ObjectInstance" => {
                let name = p.quoted(t)?;
                self.outside_objects(t)?;
                let st = self.st();
                let (to_world, end) = (st.ctm, (st.ctm != st.ctm_end).then_some(st.ctm_end));
                self.instances.push(InstanceUse { name: name.text, own: None, to_world, end, loc: name.loc });
            }
            "Identity" => self.transform(|_| DMat4::IDENTITY),
            "Translate" => {
                let v = p.numbers(t, 3)?;
                self.apply(DMat4::from_translation(DVec3::new(v[0], v[1], v[2])));
            }
            "Scale" => {
                let v = p.numbers(t, 3)?;
                self.apply(DMat4::from_scale(DVec3::new(v[0], v[1], v[2])));
            }
            "Rotate" => {
                let v = p.numbers(t, 4)?;
                let axis = DVec3::new(v[1], v[2], v[3]);
                if axis.length_squared() == 0.0 {
                    return Err(LoadError::invalid(&t.loc, "Rotate about a zero axis"));
                }
                self.apply(DMat4::from_axis_angle(axis.normalize(), v[0].to_radians()));
            }
            "LookAt" => {
                let v = p.numbers(t, 9)?;
                let (eye, look, up) =
                    (DVec3::new(v[0], v[1], v[2]), DVec3::new(v[3], v[4], v[5]), DVec3::new(v[6], v[7], v[8]));
                let dir = (look - eye).normalize();
                let right = up.normalize().cross(dir);
                if !right.is_finite() || right.length_squared() < 1e-20 {
                    return Err(LoadError::invalid(&t.loc, "LookAt: the up vector is parallel to the view direction"));
                }
                let right = right.normalize();
                let new_up = dir.cross(right);
                // pbrt's LookAt: the camera-from-world matrix of a left-handed frame.
                let world_from_camera =
                    DMat4::from_cols(right.extend(0.0), new_up.extend(0.0), dir.extend(0.0), eye.extend(1.0));
                self.apply(world_from_camera.inverse());
            }
            "Transform" | "ConcatTransform" => {
                let v = p.numbers(t, 16)?;
                let m = DMat4::from_cols_array(&v.try_into().expect("16 numbers"));
                if t.text == "Transform" {
                    self.transform(|_| m);
                } else {
                    self.apply(m);
                }
            }
            "CoordinateSystem" => {
                let name = p.quoted(t)?;
                let st = self.st();
                let both = (st.ctm, st.ctm_end);
                self.coordinate_systems.insert(name.text, both);
            }
            "CoordSysTransform" => {
                // Both transforms, whichever are active (as pbrt does).
                let name = p.quoted(t)?;
                let (start, end) = *self.coordinate_systems.get(&name.text).ok_or_else(|| {
                    LoadError::invalid(&name.loc, format!("no coordinate system named \"{}\"", name.text))
                })?;
                let st = self.st();
                (st.ctm, st.ctm_end) = (start, end);
            }
            "Attribute" => {
                let target = p.quoted(t)?;
                let params = p.params()?;
                let attributes = &mut self.st().attributes;
                let list = match target.text.as_str() {
                    "shape" => &mut attributes.shape,
                    "light" => &mut attributes.light,
                    "material" => &mut attributes.material,
                    "medium" => &mut attributes.medium,
                    "texture" => &mut attributes.texture,
                    other => {
                        return Err(LoadError::invalid(
                            &target.loc,
                            format!("unknown Attribute target \"{other}\" (shape, light, material, medium or texture)"),
                        ))
                    }
                };
                list.extend(params.list);
            }
            "Option" => {
                let name = p.quoted(t)?;
                let value = p.next().ok_or_else(|| LoadError::parse(name.loc.clone(), "Option needs a value"))?;
                self.option(&name, &value)?;
            }
            "ColorSpace" => {
                // lightpath renders in linear sRGB (Rec. 709 primaries, D65), pbrt's default
                // colour space; RGB values given in another would need converting.
                let name = p.quoted(t)?;
                if name.text != "srgb" {
                    return Err(LoadError::unsupported(
                        &name.loc,
                        format!("ColorSpace \"{}\" (lightpath renders RGB values in \"srgb\" only)", name.text),
                    ));
                }
            }
            "ReverseOrientation" => {
                let st = self.st();
                st.reverse_orientation = !st.reverse_orientation;
            }
            "Camera" => {
                let ty = p.quoted(t)?;
                let params = p.params()?;
                let realistic = match ty.text.as_str() {
                    "realistic" => Some(self.realistic_lens(&params, dir, &ty.loc)?),
                    _ => None,
                };
                let projection = match ty.text.as_str() {
                    // A lens system's projection is made once the film's size is known.
                    "perspective" | "realistic" => Projection::Perspective,
                    "orthographic" => Projection::Orthographic,
                    "spherical" => Projection::Spherical(match params.string("mapping")?.as_deref() {
                        None | Some("equalarea") => SphereMapping::EqualArea,
                        Some("equirectangular") => SphereMapping::Equirectangular,
                        Some(other) => {
                            return Err(LoadError::invalid(
                                &params.find("mapping").expect("read above").loc,
                                format!(
                                "spherical Camera \"mapping\" \"{other}\" (pbrt's are equalarea and equirectangular)"
                            ),
                            ))
                        }
                    }),
                    other => {
                        return Err(LoadError::unsupported(
                            &ty.loc,
                            format!("Camera \"{other}\" (supported: perspective, orthographic, spherical, realistic)"),
                        ))
                    }
                };
                let fov = match (&projection, &realistic) {
                    (Projection::Perspective, None) => params.float("fov", 90.0)? as f32,
                    _ => 90.0,
                };
                let lens = params.float("lensradius", 0.0)? as f32;
                let focus = params.float("focaldistance", 1e6)? as f32;
                if projection == Projection::Orthographic && lens > 0.0 {
                    return Err(LoadError::unsupported(
                        &ty.loc,
                        "an orthographic Camera with a lens (\"lensradius\" > 0)",
                    ));
                }
                let screen = match (&projection, params.numbers("screenwindow")?) {
                    (Projection::Orthographic, Some((w, loc))) => {
                        let symmetric = w.len() == 4 && w[0] == -w[1] && w[2] == -w[3] && w[1] > 0.0 && w[3] > 0.0;
                        if !symmetric {
                            return Err(LoadError::unsupported(
                                loc,
                                format!(
                                    "Camera \"screenwindow\" {w:?}: only windows centred on the view axis, [−x x −y y]"
                                ),
                            ));
                        }
                        Some([w[1], w[3]])
                    }
                    _ => None,
                };
                let (open, close) = (params.float("shutteropen", 0.0)?, params.float("shutterclose", 1.0)?);
                let exposure = close - open;
                if !(exposure > 0.0 && exposure.is_finite()) {
                    return Err(LoadError::invalid(
                        &ty.loc,
                        format!("the shutter is open for {exposure} (shutterclose − shutteropen): nothing is recorded"),
                    ));
                }
                self.exposure_time = Some(exposure as f32);
                self.shutter = [open as f32, close as f32];
                params.unused("Camera", &mut self.warnings);
                self.camera_medium = self.st().outside.clone().map(|m| (m, t.loc.clone()));
                // A camera whose start and end transforms differ moves (pbrt's animated
                // world-from-camera transform, over the transform times current here).
                let (start, end) = (self.ctm().inverse(), self.st().ctm_end.inverse());
                let motion = self.ctm_moves().then_some((end, self.transform_times));
                self.camera =
                    Some(PbrtCamera { to_world: start, motion, projection, fov, lens, focus, screen, realistic });
                self.coordinate_systems.insert("camera".into(), (start, end));
            }
            "Film" => {
                let _ty = p.quoted(t)?;
                let params = p.params()?;
                let x = params.float("xresolution", 1280.0)?;
                let y = params.float("yresolution", 720.0)?;
                if !(x >= 1.0 && y >= 1.0 && x <= 65536.0 && y <= 65536.0) {
                    return Err(LoadError::invalid(&t.loc, format!("Film resolution {x}×{y} is out of range")));
                }
                let _ = params.string("filename")?;
                let iso = params.float("iso", 100.0)?;
                if !(iso > 0.0 && iso.is_finite()) {
                    return Err(LoadError::invalid(&t.loc, format!("Film \"iso\" {iso} must be positive")));
                }
                self.iso = Some(iso as f32);
                // pbrt-v4's default sensor, the CIE 1931 observer, without white balancing, is
                // what an RGB renderer records; the others are camera responses.
                let sensor = params.string("sensor")?.unwrap_or_else(|| "cie1931".into());
                let white_balance = params.float("whitebalance", 0.0)?;
                if sensor != "cie1931" {
                    self.warnings.push(format!(
                        "{}: Film \"sensor\" \"{sensor}\" is not modelled: lightpath records linear sRGB under the CIE 1931 observer{}",
                        t.loc,
                        if white_balance != 0.0 { ", and its white balance is that observer's" } else { "" }
                    ));
                }
                if !(white_balance >= 0.0 && white_balance.is_finite()) {
                    return Err(LoadError::invalid(
                        &t.loc,
                        format!("Film \"whitebalance\" {white_balance} must be ≥ 0"),
                    ));
                }
                // pbrt-v4 balances the CIE 1931 sensor only when asked (0: not at all).
                self.white_balance = (white_balance != 0.0).then(|| crate::spectrum::white_balance_srgb(white_balance));
                let diagonal = params.float("diagonal", 35.0)?;
                if !(diagonal > 0.0 && diagonal.is_finite()) {
                    return Err(LoadError::invalid(
                        &t.loc,
                        format!("Film \"diagonal\" {diagonal} mm must be positive"),
                    ));
                }
                self.film_diagonal = Some(diagonal as f32);
                let crop = film_window(&params, x as u32, y as u32, &t.loc)?;
                params.unused("Film", &mut self.warnings);
                self.film = Some((x as u32, y as u32, crop));
            }
            "Sampler" => {
                let ty = p.quoted(t)?;
                let params = p.params()?;
                self.sampler = Some(sampler(&ty, &params, &mut self.warnings)?);
                self.sampler_seed_given = params.find("seed").is_some();
                params.unused("Sampler", &mut self.warnings);
            }
            "Integrator" => {
                let ty = p.quoted(t)?;
                let params = p.params()?;
                if !matches!(ty.text.as_str(), "path" | "volpath") {
                    self.warnings.push(format!(
                        "{}: Integrator \"{}\" is rendered with the volumetric path tracer",
                        ty.loc, ty.text
                    ));
                }
                self.integrator = Some(ty);
                let depth = params.float("maxdepth", 5.0)?;
                if depth.is_nan() || depth < 0.0 {
                    return Err(LoadError::invalid(&t.loc, "maxdepth must be ≥ 0"));
                }
                self.max_depth = Some(depth as u32 + 1);
                if let Some(rule) = params.string("lightsampler")? {
                    self.light_sampler = Some(match rule.as_str() {
                        "bvh" => LightSampler::Bvh,
                        "power" => LightSampler::Power,
                        "uniform" => LightSampler::Uniform,
                        // pbrt-v4's exhaustive sampler weighs every light by the same bound
                        // the BVH's leaves use; the tree approximates that distribution.
                        "exhaustive" => {
                            self.warnings
                                .push(format!("{}: lightsampler \"exhaustive\" is rendered with \"bvh\"", t.loc));
                            LightSampler::Bvh
                        }
                        other => return Err(LoadError::invalid(&t.loc, format!("unknown light sampler \"{other}\""))),
                    });
                }
                for ignored in ["radius", "regularize"] {
                    let _ = params.find(ignored);
                }
                params.unused("Integrator", &mut self.warnings);
            }
            "PixelFilter" => {
                let ty = p.quoted(t)?;
                let params = p.params()?;
                self.filter = Some(pixel_filter(&ty, &params)?);
                params.unused("PixelFilter", &mut self.warnings);
            }
            "WorldEnd" => {}
            "Material" => {
                let ty = p.quoted(t)?;
                let params = self.with_attributes(p.params()?, AttributeTarget::Material);
                let m = self.material(&ty, &params, dir)?;
                self.st().material = m;
            }
            "MakeNamedMaterial" => {
                let name = p.quoted(t)?;
                let params = self.with_attributes(p.params()?, AttributeTarget::Material);
                let ty = params.string("type")?.unwrap_or_else(|| "diffuse".into());
                let m = self.material(&Token { text: ty, quoted: true, loc: name.loc.clone() }, &params, dir)?;
                self.named_materials.insert(name.text, m);
            }
            "NamedMaterial" => {
                let name = p.quoted(t)?;
                let m = self
                    .named_materials
                    .get(&name.text)
                    .cloned()
                    .ok_or_else(|| LoadError::invalid(&name.loc, format!("no material named \"{}\"", name.text)))?;
                self.st().material = m;
            }
            "Texture" => {
                let name = p.quoted(t)?;
                let ty = p.quoted(&name)?;
                let class = p.quoted(&ty)?;
                let params = self.with_attributes(p.params()?, AttributeTarget::Texture);
                self.texture(&name, &ty, &class, &params, dir)?;
                params.unused("Texture", &mut self.warnings);
            }
            "AreaLightSource" => {
                let ty = p.quoted(t)?;
                let params = self.with_attributes(p.params()?, AttributeTarget::Light);
                let l = self.area_light_source(&ty, &params, dir)?;
                params.unused("AreaLightSource", &mut self.warnings);
                self.st().area_light = Some(l);
            }
            "LightSource" => {
                let ty = p.quoted(t)?;
                let params = self.with_attributes(p.params()?, AttributeTarget::Light);
                let light = self.light(&ty, &params, dir)?;
                params.unused("LightSource", &mut self.warnings);
                self.lights.push(light);
            }
            "MakeNamedMedium" => {
                let name = p.quoted(t)?;
                let params = self.with_attributes(p.params()?, AttributeTarget::Medium);
                let m = self.medium(&name, &params, dir)?;
                params.unused("MakeNamedMedium", &mut self.warnings);
                self.named_media.insert(name.text, m);
            }
            "MediumInterface" => {
                // One name for both sides, or inside then outside; "" is vacuum.
                let inside = p.quoted(t)?;
                let outside = match p.peek() {
                    Some(n) if n.quoted => p.quoted(t)?,
                    _ => inside.clone(),
                };
                let named = |n: Token| (!n.text.is_empty()).then_some(n.text);
                let st = self.st();
                (st.inside, st.outside) = (named(inside), named(outside));
            }
            "Shape" => {
                let ty = p.quoted(t)?;
                let params = self.with_attributes(p.params()?, AttributeTarget::Shape);
                self.shape(&ty, &params, dir)?;
                params.unused("Shape", &mut self.warnings);
            }
            other => {
                return Err(LoadError::unsupported(&t.loc, format!("directive {other} is not supported")));
            }
        }
        Ok(())
    }

    /// pbrt refuses object definitions and instances inside an object definition.
    fn outside_objects(&self, t: &Token) -> Result<()> {
        match &self.open_object {
            Some((open, _)) => {
                Err(LoadError::invalid(&t.loc, format!("{} inside the definition of object \"{open}\"", t.text)))
            }
            None => Ok(()),
        }
    }

    /// `AttributeBegin` or `ObjectBegin`: saves the graphics state.
    fn begin(&mut self, block: Block, t: &Token) {
        let s = self.st().clone();
        self.stack.push((block, t.loc.clone(), s));
    }

    /// `AttributeEnd` or `ObjectEnd`: restores the state its begin saved; the blocks must
    /// nest (pbrt's "Mismatched nesting" error).
    fn end(&mut self, block: Block, t: &Token) -> Result<()> {
        let name = |b: Block| if b == Block::Attribute { "AttributeBegin" } else { "ObjectBegin" };
        match self.stack.pop() {
            Some((b, _, s)) if b == block => {
                self.state = Some(s);
                Ok(())
            }
            Some((b, loc, _)) => {
                Err(LoadError::parse(t.loc.clone(), format!("{} closes the {} at {loc}", t.text, name(b))))
            }
            None => Err(LoadError::parse(t.loc.clone(), format!("{} without {}", t.text, name(block)))),
        }
    }

    /// `params` of a directive of `target`, with the current `Attribute` defaults after its
    /// own (a lookup takes the first match), the latest first. Defaults a directive does not
    /// read draw no warning (pbrt's `mayBeUnused`).
    fn with_attributes(&self, mut params: Params, target: AttributeTarget) -> Params {
        let a = &self.state.as_ref().expect("set when the first file is read").attributes;
        let defaults = match target {
            AttributeTarget::Shape => &a.shape,
            AttributeTarget::Light => &a.light,
            AttributeTarget::Material => &a.material,
            AttributeTarget::Medium => &a.medium,
            AttributeTarget::Texture => &a.texture,
        };
        params.list.extend(defaults.iter().rev().map(|d| Param { used: std::cell::Cell::new(true), ..d.clone() }));
        params
    }

    /// `Option "name" value`: pbrt-v4's rendering options. `seed` seeds a sampler that names
    /// none; the others change nothing lightpath renders or are not implemented, and say so.
    fn option(&mut self, name: &Token, value: &Token) -> Result<()> {
        // pbrt compares names without case, '_' or '-'; a "type name" form is also read.
        let bare = name.text.split_whitespace().last().unwrap_or_default();
        let key: String = bare.chars().filter(|c| !matches!(c, '_' | '-')).collect::<String>().to_lowercase();
        let boolean = || match value.text.as_str() {
            "true" if !value.quoted => Ok(true),
            "false" if !value.quoted => Ok(false),
            other => Err(LoadError::invalid(
                &value.loc,
                format!("Option \"{}\": expected true or false, found \"{other}\"", name.text),
            )),
        };
        match key.as_str() {
            "seed" => {
                let seed = value.text.parse::<f64>().ok().filter(|s| s.fract() == 0.0 && s.abs() <= i32::MAX as f64);
                let seed = seed.ok_or_else(|| {
                    LoadError::invalid(
                        &value.loc,
                        format!("Option \"seed\": expected an integer, found \"{}\"", value.text),
                    )
                })?;
                self.option_seed = Some(seed as i64);
            }
            "disablepixeljitter" | "disablewavelengthjitter" | "forcediffuse" => {
                if boolean()? {
                    self.warnings
                        .push(format!("{}: Option \"{}\" is not implemented and is ignored", name.loc, name.text));
                }
            }
            // lightpath looks textures up at full resolution (no ray differentials), which is
            // what the first asks of pbrt; the other two change how pbrt runs, not the image.
            "disabletexturefiltering" | "pixelstats" | "wavefront" => {
                boolean()?;
            }
            "displacementedgescale" | "msereferenceimage" | "msereferenceout" => {
                self.warnings.push(format!("{}: Option \"{}\" is not implemented and is ignored", name.loc, name.text))
            }
            _ => return Err(LoadError::invalid(&name.loc, format!("unknown Option \"{}\"", name.text))),
        }
        Ok(())
    }

    fn apply(&mut self, m: DMat4) {
        self.transform(|ctm| ctm * m);
    }

    /// Turns each defined object that some `ObjectInstance` uses into a shape group (numbered in
    /// order of first use) and each `ObjectInstance` into an instance of it: the instance's
    /// transform is applied on top of each shape's definition-time transform (pbrt's
    /// `renderFromInstance`).
    fn place_instances(&mut self) -> Result<(Vec<ShapeGroupDesc>, Vec<InstanceDesc>)> {
        let mut group_of: HashMap<String, u32> = HashMap::new();
        let mut groups = Vec::new();
        let mut instances = Vec::new();
        for mut use_ in std::mem::take(&mut self.instances) {
            let group = match (use_.own.take(), group_of.get(&use_.name)) {
                (Some(shapes), _) => {
                    groups.push(ShapeGroupDesc { name: use_.name.clone(), shapes });
                    groups.len() as u32 - 1
                }
                (None, Some(&g)) => g,
                (None, None) => {
                    let def = self.objects.remove(&use_.name).ok_or_else(|| {
                        LoadError::invalid(&use_.loc, format!("object \"{}\" is not defined (ObjectBegin)", use_.name))
                    })?;
                    groups.push(ShapeGroupDesc { name: format!("object \"{}\"", use_.name), shapes: def.shapes });
                    group_of.insert(use_.name, groups.len() as u32 - 1);
                    groups.len() as u32 - 1
                }
            };
            let to_world = use_.to_world.as_mat4();
            if !Placement::is_invertible(&to_world) {
                // A flattened copy would be degenerate, and so invisible.
                self.warnings.push(format!("{}: the instance's transform is not invertible; it is skipped", use_.loc));
                continue;
            }
            let motion = match use_.end {
                None => None,
                Some(end) => {
                    let end = end.as_mat4();
                    let [t0, t1] = self.transform_times;
                    if !Placement::is_invertible(&end) {
                        self.warnings.push(format!(
                            "{}: the instance's end transform is not invertible; it is skipped",
                            use_.loc
                        ));
                        continue;
                    }
                    if !(t0 < t1) {
                        return Err(LoadError::invalid(
                            &use_.loc,
                            format!("it moves, but TransformTimes {t0} {t1} give its motion no duration"),
                        ));
                    }
                    Some(InstanceMotion { end, times: [t0, t1] })
                }
            };
            instances.push(InstanceDesc { name: use_.loc.to_string(), group, to_world, surface: None, motion });
        }
        Ok((groups, instances))
    }

    fn finish(mut self) -> Result<crate::LoadedScene> {
        if let Some((block, loc, _)) = self.stack.last() {
            let what = if *block == Block::Attribute { "AttributeBegin" } else { "ObjectBegin" };
            return Err(LoadError::parse(loc.clone(), format!("{what} is never closed")));
        }
        let (mut groups, mut instances) = self.place_instances()?;
        crate::spheres::place(std::mem::take(&mut self.spheres), &mut self.shapes, &mut groups, &mut instances);
        let (full_width, full_height, crop) = self.film.unwrap_or((1280, 720, None));
        let PbrtCamera { to_world: cam_to_world, motion, mut projection, fov, lens, focus, screen, realistic } =
            self.camera.take().unwrap_or(PbrtCamera {
                to_world: DMat4::IDENTITY,
                motion: None,
                projection: Projection::Perspective,
                fov: 90.0,
                lens: 0.0,
                focus: 1e6,
                screen: None,
                realistic: None,
            });
        // pbrt's camera space has +x to the image's right; Mitsuba's has it to the left.
        let mut local = Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
        if projection == Projection::Orthographic {
            // pbrt's screen window spans [−aspect, aspect] × [−1, 1] (the shorter side 2 units)
            // unless given; lightpath's orthographic view [−1, 1] × [−1/aspect, 1/aspect]
            // scaled by the camera's transform.
            let aspect = full_width as f64 / full_height as f64;
            let [hx, hy] = screen.unwrap_or([aspect.max(1.0), (1.0 / aspect).max(1.0)]);
            local *= Mat4::from_scale(Vec3::new(hx as f32, (hy * aspect) as f32, 1.0));
        }
        if projection == Projection::Spherical(SphereMapping::EqualArea) && full_width != full_height {
            self.warnings.push(format!(
                "a spherical Camera with the equal-area mapping on a {full_width}×{full_height} film: the square \
                 map is stretched to it (as in pbrt)"
            ));
        }
        if let Some(r) = realistic {
            let diagonal = self.film_diagonal.unwrap_or(35.0) / 1000.0;
            let (lens, warnings) =
                LensSystem::new(&r.rows, r.aperture_diameter, r.focus_distance, diagonal, r.aperture).map_err(|e| {
                    LoadError::invalid(&r.loc, format!("realistic Camera, lens file {}: {e}", r.file.display()))
                })?;
            self.warnings.extend(warnings.into_iter().map(|w| format!("{}: {w}", r.loc)));
            projection = Projection::Realistic(Arc::new(lens));
        }
        let to_world = cam_to_world.as_mat4() * local;
        // The motion interpolates pbrt's own transforms; the change of camera space follows.
        let motion =
            motion.map(|(end, times)| CameraMotion { start: cam_to_world.as_mat4(), end: end.as_mat4(), times, local });
        let camera = CameraDesc {
            projection,
            to_world,
            fov_degrees: fov,
            fov_axis: FovAxis::Smaller,
            near_clip: 1e-4,
            far_clip: 1e7,
            aperture_radius: lens,
            focus_distance: focus,
            principal_point_offset: glam::Vec2::ZERO,
            shutter: self.shutter,
            motion,
            medium: match self.camera_medium.take() {
                Some((name, loc)) => Some(self.named_medium(&name, &loc)?),
                None => None,
            },
        };
        if self.lights.is_empty() && self.shapes.iter().all(|s| s.emission.is_none()) {
            self.warnings.push("the scene has no lights; it renders black".into());
        }
        // pbrt's integrators pass interfaces and alpha-cut surfaces without a bounce, and its
        // `volpath`, the default, traces shadow rays through them.
        let integrator = IntegratorDesc {
            max_depth: Some(self.max_depth.unwrap_or(6)),
            volumetric: true,
            light_sampler: self.light_sampler.unwrap_or(LightSampler::Bvh),
            ..Default::default()
        };
        let mut desc = SceneDesc {
            camera,
            film: FilmDesc {
                width: crop.map_or(full_width, |c| c.1[0]),
                height: crop.map_or(full_height, |c| c.1[1]),
                filter: self.filter.unwrap_or(PBRT_DEFAULT_FILTER),
                // pbrt-v4's imaging ratio (`PixelSensor::Create`).
                imaging_ratio: self.exposure_time.unwrap_or(1.0) * self.iso.unwrap_or(100.0) / 100.0,
                white_balance: self.white_balance,
                crop: crop.map(|([x, y], _)| CropWindow { full_width, full_height, x, y }),
            },
            integrator,
            // pbrt-v4's default sampler.
            sampler: {
                let mut s = self.sampler.unwrap_or(SamplerDesc { kind: SamplerKind::ZSobol, spp: 16, seed: 0 });
                if let (Some(seed), false) = (self.option_seed, self.sampler_seed_given) {
                    s.seed = seed as u64;
                }
                s
            },
            shapes: self.shapes,
            groups,
            instances,
            lights: self.lights,
            curves: self.curves,
        };
        // pbrt's path integrator ignores media.
        if let Some(ty) = self.integrator.as_ref().filter(|t| t.text == "path") {
            if desc.remove_media() {
                self.warnings.push(format!(
                    "{}: Integrator \"path\" ignores the scene's media, as pbrt's does; use \"volpath\" to render them",
                    ty.loc
                ));
            }
        }
        Ok(crate::LoadedScene { desc, warnings: self.warnings })
    }
}
