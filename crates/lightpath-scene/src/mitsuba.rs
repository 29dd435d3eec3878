//! Turns the element tree of a Mitsuba 3 XML scene into a [`SceneDesc`].

use crate::error::{ErrorKind, LoadError, Location, Result};
use crate::mesh::curves::ControlPoints;
use crate::mesh::{self, primitives};
use crate::props::{parse_float, parse_floats, parse_xyz, Prop, Props, Value};
use crate::spectrum::{parse_spd, Spectrum};
use crate::spheres;
use crate::xml::{resolve_path, Elem, Tree};
use glam::{DMat4, DVec3, DVec4, Vec3};
use lightpath::bsdf::conductor_presets::{conductor_preset, conductor_preset_names};
use lightpath::bsdf::microfacet::{Masking, MicrofacetKind};
use lightpath::bsdf::principled::eta_from_specular;
use lightpath::bsdf::{
    lookup_ior, DielectricDesc, RoughDielectricDesc, ThinDielectricDesc, DEFAULT_EXT_IOR, DEFAULT_INT_IOR, NAMED_IORS,
};
use lightpath::bsdf::{ConductorDesc, HairAbsorption, HairDesc, HairFibre, RoughConductorDesc};
use lightpath::bsdf::{PlasticDesc, PolarizedPlasticDesc, PrincipledDesc, PrincipledThinDesc, RoughPlasticDesc};
use lightpath::camera::meter::{DistantTarget, MeterSurface};
use lightpath::color::Rgb;
use lightpath::geometry::curve::CurveSegment;
use lightpath::geometry::TriangleMesh;
use lightpath::light::{ProjectedImage, SpotFalloff};
use lightpath::medium::grid::{Density, GridBorder, GridDensity, GridFilter, VolumeGrid};
use lightpath::medium::{BlendPhase, Medium, MediumBoundary, Phase, TabulatedPhase};
use lightpath::sampler::MAX_SPP;
use lightpath::scene::{
    BsdfDesc, CameraDesc, CropWindow, CurvesDesc, Estimate, FilmDesc, FilterDesc, FilterProfile, FovAxis, InstanceDesc,
    InstanceSurface, IntegratorDesc, LightDesc, LightSampler, MaterialDesc, Parameterization, Projection, SamplerDesc,
    SamplerKind, SceneDesc, ShapeDesc, ShapeGroupDesc, Strategy,
};
use lightpath::texture::{
    BitmapTexture, Checkerboard, FilterType, MeshAttribute, Scaled, Texture, UvTransform, WrapMode,
};
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

const PROPERTY_TAGS: &[&str] =
    &["integer", "float", "boolean", "string", "rgb", "spectrum", "point", "vector", "transform"];
const OBJECT_TAGS: &[&str] = &[
    "bsdf",
    "emitter",
    "shape",
    "sensor",
    "film",
    "sampler",
    "rfilter",
    "integrator",
    "texture",
    "medium",
    "phase",
    "volume",
    "ref",
];

/// Checks that a plugin's nested objects are only textures (or references to them) for the
/// parameters in `textured`; a texture for any other parameter is unsupported.
fn nested_textures_only(p: &Plugin, textured: &[&str]) -> Result<()> {
    for o in &p.objects {
        let named = o.attr_value("name");
        if (o.tag == "texture" || o.tag == "ref") && named.is_some_and(|n| textured.contains(&n)) {
            continue;
        }
        if o.tag == "texture" {
            return Err(texture_unsupported(o));
        }
        return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner())));
    }
    Ok(())
}

/// The BSDF plugins the loader reads, for error messages.
const BSDF_TYPES: &[&str] = &[
    "diffuse",
    "measured",
    "twosided",
    "conductor",
    "roughconductor",
    "dielectric",
    "roughdielectric",
    "thindielectric",
    "plastic",
    "roughplastic",
    "pplastic",
    "principled",
    "principledthin",
    "hair",
    "blendbsdf",
    "mask",
    "null",
    "normalmap",
    "bumpmap",
];

/// The parameters [`Loader::microfacet`] reads.
const MICROFACET_PARAMS: &[&str] = &["distribution", "alpha", "alpha_u", "alpha_v", "sample_visible"];

/// A shape as declared: its mesh in object space, placed by `to_world` (then flipped if
/// `flip`), with its surface.
struct ShapeParts {
    mesh: TriangleMesh,
    to_world: DMat4,
    flip: bool,
    /// Mitsuba's `sphere`, with its analytic parameterisation.
    sphere: bool,
    name: String,
    material: MaterialDesc,
    emission: Option<Texture>,
    media: MediumBoundary,
    /// A curve shape's curves (control points in object space, radii), its mesh empty.
    curves: Option<(Vec<ControlPoints>, CurveBasis)>,
}

/// How a Mitsuba curve file's control points make segments.
#[derive(Clone, Copy, PartialEq)]
enum CurveBasis {
    /// `bsplinecurve`: uniform cubic B-spline spans of four points.
    BSpline,
    /// `linearcurve`: straight pieces between consecutive points.
    Linear,
}

/// A shape's parts made a world-space mesh.
fn finish_mesh(parts: ShapeParts, e: &Elem) -> Result<ShapeDesc> {
    let ShapeParts { mesh, to_world, flip, sphere, name, material, emission, media, .. } = parts;
    let mesh = world_mesh(mesh, to_world, flip, sphere, &name, e)?;
    // Spheres keep Mitsuba's analytic uv, tangents and normals (see `Parameterization`).
    let parameterization =
        if sphere { Parameterization::Sphere { to_world: to_world.as_mat4() } } else { Parameterization::Mesh };
    Ok(ShapeDesc { parameterization, name, mesh, material, emission, two_sided_emission: false, media })
}

/// The sensor types Mitsuba's loader reads (`irradiancemeter` only nested in a shape).
const SENSOR_TYPES: &[&str] =
    &["perspective", "thinlens", "orthographic", "radiancemeter", "distant", "irradiancemeter", "batch"];

/// A camera of `projection` placed by `to_world` in `medium`, with no field of view, lens,
/// clip distances or shutter of its own (the measuring and batch sensors).
fn fixed_camera(projection: Projection, to_world: DMat4, medium: Option<Medium>) -> CameraDesc {
    CameraDesc {
        projection,
        to_world: to_world.as_mat4(),
        fov_degrees: 90.0,
        fov_axis: FovAxis::X,
        near_clip: 1e-2,
        far_clip: 1e4,
        aperture_radius: 0.0,
        focus_distance: 1.0,
        principal_point_offset: glam::Vec2::ZERO,
        medium,
        shutter: [0.0, 0.0],
        motion: None,
    }
}

/// What a `<sensor>` holds besides its parameters.
struct SensorObjects<'a> {
    film: FilmDesc,
    sampler: SamplerDesc,
    medium: Option<Medium>,
    /// A `distant` sensor's `<shape name="target">`.
    target: Option<&'a Elem>,
    /// A `batch` sensor's sub-sensors.
    sensors: Vec<&'a Elem>,
}

/// A shape's object-space mesh (the unit sphere's made here) placed in world space.
fn world_mesh(
    mut mesh: TriangleMesh,
    to_world: DMat4,
    flip: bool,
    sphere: bool,
    name: &str,
    e: &Elem,
) -> Result<TriangleMesh> {
    if sphere {
        mesh = primitives::sphere();
    }
    if to_world != DMat4::IDENTITY {
        mesh.transform(&to_world.as_mat4());
    }
    if flip {
        mesh.flip_normals();
    }
    if mesh.positions.iter().any(|v| !v.is_finite()) {
        return Err(LoadError::invalid(&e.loc, format!("{name}: transformed vertices are not finite")));
    }
    Ok(mesh)
}

/// The world-space surface of shape `e`'s parts, for a meter to sample.
fn meter_surface(parts: &ShapeParts, e: &Elem) -> Result<MeterSurface> {
    let mesh = world_mesh(parts.mesh.clone(), parts.to_world, parts.flip, parts.sphere, &parts.name, e)?;
    MeterSurface::new(&mesh).map_err(|m| LoadError::invalid(&e.loc, format!("{}: {m}", parts.name)))
}

/// A BSDF as declared: a plain one-sided model, or a `twosided` material.
#[derive(Clone, Debug)]
enum Bsdf {
    One(BsdfDesc),
    Two(MaterialDesc),
}

#[derive(Clone, Debug)]
enum Emitter {
    /// The radiance of an `area` emitter, a colour or a texture.
    Area(Texture),
    Constant(Rgb),
    /// A `directionalarea` emitter: a surface that emits along its normal alone, which no
    /// ray from the camera or a surface meets (Mitsuba renders it only by light tracing).
    DirectionalArea,
    /// Any other emitter not attached to a shape (envmap, point, spot, directional).
    Other(LightDesc),
}

#[derive(Clone, Debug)]
enum Named {
    Bsdf(Bsdf),
    Emitter(Emitter),
    /// A `shapegroup`: shapes that `instance`s place with their own transforms (index in
    /// `Loader::groups`).
    ShapeGroup(u32),
    Texture(Texture),
    Medium(Medium),
}

/// A Mitsuba volume's value.
enum Volume {
    /// `constvolume`.
    Constant(Rgb),
    /// `gridvolume`.
    Grid(VolumeGrid),
}

/// `file.xml:line` of a location, for naming instances and groups.
fn short_location(loc: &Location) -> String {
    let file = loc.file.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    format!("{file}:{}", loc.line)
}

/// A plugin element split into parameters and nested objects.
struct Plugin<'a> {
    elem: &'a Elem,
    ty: String,
    props: Props,
    objects: Vec<&'a Elem>,
}

impl Plugin<'_> {
    fn owner(&self) -> String {
        format!("{} \"{}\"", self.elem.tag, self.ty)
    }
}

pub struct Loader {
    main_dir: PathBuf,
    paths: Vec<PathBuf>,
    warnings: Vec<String>,
    named: HashMap<String, (Named, Location)>,
    /// The `shapegroup`s, in their object space.
    groups: Vec<ShapeGroupDesc>,
    /// The `instance`s.
    instances: Vec<InstanceDesc>,
    /// The top-level spheres that do not emit.
    spheres: Vec<spheres::Sphere>,
    /// Round curves, in world space.
    curves: Vec<CurvesDesc>,
    /// Where the first `directionalarea` emitter is, and where a `ptracer` integrator is: the
    /// pair would need light tracing.
    directional_area: Option<Location>,
    ptracer: Option<Location>,
    /// The irradiance meters of the shapes read so far, in the order they came.
    meters: Vec<(CameraDesc, FilmDesc, SamplerDesc)>,
}

fn unsupported_type(e: &Elem, ty: &str, supported: &[&str]) -> LoadError {
    let t = e.attr("type").unwrap();
    LoadError::unsupported(&t.loc, format!("unsupported {} type \"{ty}\" (supported: {})", e.tag, supported.join(", ")))
}

/// An index of refraction given as a float or a material name (case-insensitive).
fn ior_value(p: &Plugin, name: &str, default: &str) -> Result<f64> {
    let (value, loc) = match p.props.get(name) {
        None => (default.to_string(), None),
        Some(prop) => match &prop.value {
            Value::Float(v) => return Ok(*v),
            Value::Integer(v) => return Ok(*v as f64),
            Value::String(s) => (s.to_lowercase(), Some(&prop.value_loc)),
            _ => {
                return Err(LoadError::invalid(
                    &prop.loc,
                    format!("parameter \"{name}\" of {} must be a float or a material name", p.owner()),
                ))
            }
        },
    };
    lookup_ior(&value).map(f64::from).ok_or_else(|| {
        let names: Vec<&str> = NAMED_IORS.iter().map(|(n, _)| *n).collect();
        LoadError::invalid(
            loc.unwrap_or(&p.elem.loc),
            format!("unknown index of refraction \"{value}\" for {} (known: {})", p.owner(), names.join(", ")),
        )
    })
}

/// int_ior/ext_ior (defaults polypropylene over air); `distinct`: the two must differ.
fn ior_ratio(p: &Plugin, distinct: bool) -> Result<f32> {
    let int_ior = ior_value(p, "int_ior", "polypropylene")?;
    let ext_ior = ior_value(p, "ext_ior", "air")?;
    if !(int_ior > 0.0 && ext_ior > 0.0 && int_ior.is_finite() && ext_ior.is_finite())
        || (distinct && int_ior == ext_ior)
    {
        return Err(LoadError::invalid(
            &p.elem.loc,
            format!(
                "{}: indices of refraction int_ior {int_ior} and ext_ior {ext_ior} must be positive{}",
                p.owner(),
                if distinct { " and differ" } else { "" }
            ),
        ));
    }
    Ok((int_ior / ext_ior) as f32)
}

/// Mitsuba's field of view of a perspective sensor or a projector: `fov` along `fov_axis`
/// (default x), or a `focal_length` in 35 mm film equivalents (default 50 mm) as a diagonal
/// field of view; degrees, in (0, 180).
fn field_of_view(p: &Plugin) -> Result<(f64, FovAxis)> {
    let loc_of = |n: &str| p.props.get(n).map(|x| x.value_loc.clone()).unwrap_or_else(|| p.elem.loc.clone());
    if p.props.has("fov") && p.props.has("focal_length") {
        return Err(LoadError::invalid(&loc_of("focal_length"), "give either fov or focal_length, not both"));
    }
    let (fov, axis) = if let Some(fov) = p.props.float("fov")? {
        let axis = match p.props.string("fov_axis")? {
            None => FovAxis::X,
            Some((s, prop)) => match s.to_ascii_lowercase().as_str() {
                "x" => FovAxis::X,
                "y" => FovAxis::Y,
                "diagonal" => FovAxis::Diagonal,
                "smaller" => FovAxis::Smaller,
                "larger" => FovAxis::Larger,
                _ => {
                    return Err(LoadError::invalid(
                        &prop.value_loc,
                        format!("invalid fov_axis \"{s}\" (expected x, y, diagonal, smaller or larger)"),
                    ))
                }
            },
        };
        (fov, axis)
    } else {
        if let Some(pr) = p.props.get("fov_axis") {
            return Err(LoadError::invalid(&pr.loc, "fov_axis is only meaningful together with fov"));
        }
        // Mitsuba's default: a 50 mm lens on 36×24 mm film, as a diagonal field of view.
        let f = match p.props.string("focal_length")? {
            None => 50.0,
            Some((s, prop)) => {
                let t = s.trim().strip_suffix("mm").unwrap_or(s.trim());
                let v = parse_float(t, &prop.value_loc, "focal_length")?;
                if v <= 0.0 {
                    return Err(LoadError::invalid(&prop.value_loc, "focal_length must be positive"));
                }
                v
            }
        };
        (2.0 * ((36.0f64 * 36.0 + 24.0 * 24.0).sqrt() / (2.0 * f)).atan().to_degrees(), FovAxis::Diagonal)
    };
    if !(fov > 0.0 && fov < 180.0) {
        return Err(LoadError::invalid(&loc_of("fov"), format!("fov must be in (0, 180) degrees, found {fov}")));
    }
    Ok((fov, axis))
}

/// The texture plugins the loader reads.
/// Parameters of Mitsuba's differentiable integrators that only steer their gradients.
const AD_PARAMETERS: &[&str] = &["sppc", "sppp", "sppi", "guiding", "guiding_proj", "guiding_rounds", "project_seed"];

const TEXTURE_TYPES: &[&str] = &["bitmap", "checkerboard", "mesh_attribute", "rawconstant"];

fn texture_unsupported(e: &Elem) -> LoadError {
    let ty = e.attr_value("type").unwrap_or("?");
    let name = e.attr_value("name").map(|n| format!(" for \"{n}\"")).unwrap_or_default();
    LoadError::unsupported(
        &e.loc,
        format!("unsupported <texture type=\"{ty}\">{name}: this parameter takes no texture (give an rgb, spectrum or float)"),
    )
}

/// The material with its sides' hair BSDFs ([`HairFibre::Bitangent`]) running across ∂p/∂u.
fn hair_across_u(m: MaterialDesc) -> MaterialDesc {
    let across = |b: BsdfDesc| match b {
        BsdfDesc::Hair(h) => BsdfDesc::Hair(HairDesc { fibre: HairFibre::Bitangent, ..h }),
        other => other,
    };
    MaterialDesc { front: across(m.front), back: m.back.map(across) }
}

/// Whether a BSDF has a transmission lobe in Mitsuba's sense (its flags contain
/// `Transmission`, which `twosided` refuses): dielectrics, `principledthin` (its diffuse
/// transmission lobe is always declared), `principled` with `spec_trans`, masks (their null
/// lobe), and blends and maps of such BSDFs.
fn transmits(b: &BsdfDesc) -> bool {
    match b {
        BsdfDesc::Dielectric(_)
        | BsdfDesc::RoughDielectric(_)
        | BsdfDesc::ThinDielectric(_)
        | BsdfDesc::PrincipledThin(_)
        | BsdfDesc::DiffuseTransmission { .. }
        | BsdfDesc::Mask { .. } => true,
        BsdfDesc::Principled(d) => d.spec_trans != Texture::value(0.0),
        BsdfDesc::Blend { bsdfs, .. } => {
            bsdfs.iter().any(|m| std::iter::once(&m.front).chain(m.back.as_ref()).any(transmits))
        }
        BsdfDesc::NormalMap { bsdf, .. } | BsdfDesc::BumpMap { bsdf, .. } => transmits(bsdf),
        BsdfDesc::Diffuse { .. }
        | BsdfDesc::Plastic(_)
        | BsdfDesc::RoughPlastic(_)
        | BsdfDesc::PolarizedPlastic(_)
        | BsdfDesc::Conductor(_)
        | BsdfDesc::RoughConductor(_)
        | BsdfDesc::Hair(_)
        | BsdfDesc::Measured(_)
        | BsdfDesc::Coated(_) => false,
    }
}

fn to_rgb(c: [f64; 3]) -> Rgb {
    Rgb::new(c[0] as f32, c[1] as f32, c[2] as f32)
}

/// Mitsuba's `coordinate_system(n)`: the tangents (s, t) of the frame `Frame3f(n)` around the
/// unit vector `n` (Duff et al. 2017, "Building an Orthonormal Basis, Revisited"), with Dr.Jit's
/// sign (+1 at z = ±0).
fn coordinate_system(n: DVec3) -> (DVec3, DVec3) {
    let sign = if n.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x), DVec3::new(b, sign + n.y * n.y * a, -n.y))
}

/// Rodrigues' matrix c·I + s·[a]ₓ + (1 − c)·a·aᵀ for the axis `a` as given: a rotation by
/// `angle` when `a` has unit length. Mitsuba 3 does not normalise `<rotate>`'s axis (Dr.Jit's
/// `rotate`), so a file's `x="1" y="1"` also stretches and shears there, and does so here.
fn rodrigues(a: DVec3, angle: f64) -> DMat4 {
    let (s, c) = angle.sin_cos();
    let k = 1.0 - c;
    DMat4::from_cols(
        DVec4::new(a.x * a.x * k + c, a.x * a.y * k + a.z * s, a.x * a.z * k - a.y * s, 0.0),
        DVec4::new(a.x * a.y * k - a.z * s, a.y * a.y * k + c, a.y * a.z * k + a.x * s, 0.0),
        DVec4::new(a.x * a.z * k + a.y * s, a.y * a.z * k - a.x * s, a.z * a.z * k + c, 0.0),
        DVec4::W,
    )
}

/// Parses one `<transform>` element: its operations compose by left multiplication, each new
/// one applied after the previous ones.
pub fn parse_transform(e: &Elem) -> Result<DMat4> {
    let mut m = DMat4::IDENTITY;
    for op in &e.children {
        let what = format!("<{}>", op.tag);
        let t = match op.tag.as_str() {
            "translate" => {
                op.check_attrs(&["value", "x", "y", "z"])?;
                DMat4::from_translation(parse_xyz(op, 0.0, false)?)
            }
            "scale" => {
                op.check_attrs(&["value", "x", "y", "z"])?;
                DMat4::from_scale(parse_xyz(op, 1.0, true)?)
            }
            "rotate" => {
                // The axis is `value="x, y, z"` (Mitsuba 3), `axis="x, y, z"`, or x/y/z attributes.
                op.check_attrs(&["value", "axis", "x", "y", "z", "angle"])?;
                let axis = match op.attr("axis") {
                    Some(a) if op.attr("value").is_none() && ["x", "y", "z"].iter().all(|n| op.attr(n).is_none()) => {
                        let v = parse_floats(a, &[3], "<rotate> axis")?;
                        DVec3::new(v[0], v[1], v[2])
                    }
                    Some(a) => {
                        return Err(LoadError::invalid(&a.loc, "<rotate>: give the axis once (axis, value or x/y/z)"))
                    }
                    None => parse_xyz(op, 0.0, false)?,
                };
                let a = op.require("angle")?;
                let angle = parse_float(&a.value, &a.loc, "<rotate> angle")?;
                if axis == DVec3::ZERO || !axis.is_finite() {
                    return Err(LoadError::invalid(&op.loc, "<rotate> needs a non-zero axis"));
                }
                rodrigues(axis, angle.to_radians())
            }
            "matrix" => {
                op.check_attrs(&["value"])?;
                let v = parse_floats(op.require("value")?, &[16, 9], &what)?;
                if v.len() == 16 {
                    DMat4::from_cols_slice(&v).transpose()
                } else {
                    let r = |i: usize, j: usize| v[i * 3 + j];
                    DMat4::from_cols_array(&[
                        r(0, 0),
                        r(1, 0),
                        r(2, 0),
                        0.0,
                        r(0, 1),
                        r(1, 1),
                        r(2, 1),
                        0.0,
                        r(0, 2),
                        r(1, 2),
                        r(2, 2),
                        0.0,
                        0.0,
                        0.0,
                        0.0,
                        1.0,
                    ])
                }
            }
            "lookat" => {
                op.check_attrs(&["origin", "target", "up"])?;
                let p = |n: &str| -> Result<Vec3> {
                    let v = parse_floats(op.require(n)?, &[3], &format!("<lookat> {n}"))?;
                    Ok(Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32))
                };
                let (o, t) = (p("origin")?, p("target")?);
                let up = match op.attr("up") {
                    Some(_) => p("up")?,
                    None => (t - o).normalize_or_zero().any_orthonormal_vector(),
                };
                let Some(l) = lightpath::math::look_at(o, t, up) else {
                    return Err(LoadError::invalid(
                        &op.loc,
                        "<lookat>: origin equals target, or up is parallel to the view direction",
                    ));
                };
                l.as_dmat4()
            }
            other => {
                return Err(LoadError::invalid(
                    &op.loc,
                    format!(
                        "unknown transform operation <{other}> (supported: translate, rotate, scale, matrix, lookat)"
                    ),
                ))
            }
        };
        if !op.children.is_empty() {
            return Err(LoadError::invalid(&op.loc, format!("{what} cannot have children")));
        }
        m = t * m;
    }
    Ok(m)
}

/// A `<spectrum type="…">` plugin, as Mitsuba 3's RGB variants read it: `uniform` (`value`)
/// and `d65` (`scale`) are grey, `srgb` (`color`) is its colour; `regular` (`values` evenly
/// from `wavelength_min` to `wavelength_max`), `irregular` (`wavelengths`, `values`) and
/// `blackbody` (`temperature` in kelvin: Planck's law in W·m⁻²·sr⁻¹·nm⁻¹, as Mitsuba's
/// plugin evaluates it) are sampled spectra, converted as inline lists are. Mitsuba's RGB
/// variants refuse the last three; its spectral variants give what their conversion gives.
fn spectrum_plugin(e: &Elem, base_dirs: &[PathBuf], paths: &[PathBuf], what: &str) -> Result<Spectrum> {
    e.check_attrs(&["type", "name"])?;
    let ty = e.require("type")?.value.clone();
    let mut props = std::collections::HashMap::new();
    for c in &e.children {
        let (name, value, loc) = parse_property(c, base_dirs, paths)?;
        props.insert(name, (value, loc));
    }
    let mut take = |n: &str| props.remove(n);
    let number = |v: Option<(Value, Location)>, n: &str, default: Option<f64>| -> Result<f64> {
        match v {
            Some((Value::Float(x), _)) => Ok(x),
            Some((Value::Integer(x), _)) => Ok(x as f64),
            Some((_, loc)) => Err(LoadError::invalid(&loc, format!("{what}: \"{n}\" must be a number"))),
            None => default.ok_or_else(|| LoadError::invalid(&e.loc, format!("{what}: {ty} needs \"{n}\""))),
        }
    };
    let list = |v: Option<(Value, Location)>, n: &str| -> Result<(Vec<f64>, Location)> {
        match v {
            Some((Value::String(text), loc)) => {
                let values = crate::props::split_numbers(&text)
                    .into_iter()
                    .map(|t| parse_float(t, &loc, what))
                    .collect::<Result<Vec<f64>>>()?;
                Ok((values, loc))
            }
            Some((_, loc)) => Err(LoadError::invalid(&loc, format!("{what}: \"{n}\" must be a string of numbers"))),
            None => Err(LoadError::invalid(&e.loc, format!("{what}: {ty} needs \"{n}\""))),
        }
    };
    let spectrum = match ty.as_str() {
        "uniform" => Spectrum::Rgb([number(take("value"), "value", Some(1.0))?; 3]),
        "d65" => Spectrum::Rgb([number(take("scale"), "scale", Some(1.0))?; 3]),
        "srgb" => match take("color") {
            Some((Value::Rgb(c), _)) => Spectrum::Rgb(c),
            Some((_, loc)) => return Err(LoadError::invalid(&loc, format!("{what}: \"color\" must be an <rgb>"))),
            None => return Err(LoadError::invalid(&e.loc, format!("{what}: srgb needs \"color\""))),
        },
        "blackbody" => {
            let t = number(take("temperature"), "temperature", None)?;
            if !(t > 0.0 && t.is_finite()) {
                return Err(LoadError::invalid(&e.loc, format!("{what}: temperature {t} K must be positive")));
            }
            // Mitsuba's plugin covers the visible range, 360–830 nm; per nm, not per metre.
            let wavelengths: Vec<f64> = (360..=830).map(f64::from).collect();
            let values = wavelengths.iter().map(|&w| crate::spectrum::blackbody(w, t) * 1e-9).collect();
            Spectrum::sampled(wavelengths, values, &e.loc)?
        }
        "regular" => {
            let (lo, hi) = (
                number(take("wavelength_min"), "wavelength_min", None)?,
                number(take("wavelength_max"), "wavelength_max", None)?,
            );
            let (values, loc) = list(take("values"), "values")?;
            let n = values.len();
            if n < 2 || lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
                return Err(LoadError::invalid(
                    &loc,
                    format!("{what}: regular needs two or more values over an increasing range"),
                ));
            }
            let wavelengths = (0..n).map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64).collect();
            Spectrum::sampled(wavelengths, values, &loc)?
        }
        "irregular" => {
            let (wavelengths, loc) = list(take("wavelengths"), "wavelengths")?;
            let (values, _) = list(take("values"), "values")?;
            if wavelengths.len() != values.len() {
                return Err(LoadError::invalid(
                    &loc,
                    format!("{what}: {} wavelengths for {} values", wavelengths.len(), values.len()),
                ));
            }
            Spectrum::sampled(wavelengths, values, &loc)?
        }
        other => {
            return Err(LoadError::unsupported(
                &e.loc,
                format!(
                    "{what}: spectrum type \"{other}\" (supported: uniform, d65, srgb, blackbody, regular, irregular)"
                ),
            ))
        }
    };
    if let Some((n, (_, loc))) = props.into_iter().next() {
        return Err(LoadError::invalid(&loc, format!("{what}: {ty} has no parameter \"{n}\"")));
    }
    Ok(spectrum)
}

fn parse_property(e: &Elem, base_dirs: &[PathBuf], paths: &[PathBuf]) -> Result<(String, Value, Location)> {
    let name = e.require("name")?.value.clone();
    let value_attr = || e.require("value");
    let vloc = e.attr("value").map(|a| a.loc.clone()).unwrap_or_else(|| e.loc.clone());
    let what = format!("<{} name=\"{name}\">", e.tag);
    if e.tag == "spectrum" && e.attr("type").is_some() {
        return Ok((name, Value::Spectrum(spectrum_plugin(e, base_dirs, paths, &what)?), vloc));
    }
    if e.tag != "transform" && !e.children.is_empty() {
        return Err(LoadError::invalid(&e.loc, format!("{what} cannot have children")));
    }
    let v = match e.tag.as_str() {
        "integer" => {
            e.check_attrs(&["name", "value"])?;
            let a = value_attr()?;
            let t = a.value.trim();
            Value::Integer(
                t.parse::<i64>().map_err(|_| LoadError::invalid(&a.loc, format!("{what}: invalid integer \"{t}\"")))?,
            )
        }
        "float" => {
            e.check_attrs(&["name", "value"])?;
            let a = value_attr()?;
            Value::Float(parse_float(&a.value, &a.loc, &what)?)
        }
        "boolean" => {
            e.check_attrs(&["name", "value"])?;
            let a = value_attr()?;
            Value::Boolean(match a.value.trim().to_ascii_lowercase().as_str() {
                "true" => true,
                "false" => false,
                _ => {
                    return Err(LoadError::invalid(
                        &a.loc,
                        format!("{what}: invalid boolean \"{}\" (expected true or false)", a.value),
                    ))
                }
            })
        }
        "string" => {
            e.check_attrs(&["name", "value"])?;
            Value::String(value_attr()?.value.clone())
        }
        "rgb" => {
            e.check_attrs(&["name", "value"])?;
            let v = parse_floats(value_attr()?, &[1, 3], &what)?;
            Value::Rgb(if v.len() == 1 { [v[0]; 3] } else { [v[0], v[1], v[2]] })
        }
        "spectrum" => {
            e.check_attrs(&["name", "value", "filename"])?;
            match (e.attr("value"), e.attr("filename")) {
                (Some(a), None) => {
                    let toks = crate::props::split_numbers(&a.value);
                    if toks.len() == 1 && !toks[0].contains(':') {
                        Value::Spectrum(Spectrum::Uniform(parse_float(toks[0], &a.loc, &what)?))
                    } else {
                        let (mut wl, mut vals) = (Vec::new(), Vec::new());
                        for t in toks {
                            let Some((w, v)) = t.split_once(':') else {
                                return Err(LoadError::invalid(
                                    &a.loc,
                                    format!("{what}: expected wavelength:value pairs, found \"{t}\""),
                                ));
                            };
                            wl.push(parse_float(w, &a.loc, &what)?);
                            vals.push(parse_float(v, &a.loc, &what)?);
                        }
                        Value::Spectrum(Spectrum::sampled(wl, vals, &a.loc)?)
                    }
                }
                (None, Some(f)) => {
                    let path = resolve_path(&f.value, base_dirs, paths).ok_or_else(|| {
                        LoadError::new(
                            ErrorKind::Io,
                            Some(f.loc.clone()),
                            format!("spectrum file \"{}\" not found", f.value),
                        )
                    })?;
                    let text = std::fs::read_to_string(&path)
                        .map_err(|err| LoadError::io(Some(f.loc.clone()), &path, &err))?;
                    let (wl, vals) = parse_spd(&text, &path)?;
                    Value::Spectrum(Spectrum::sampled(wl, vals, &Location::file(&path))?)
                }
                _ => {
                    return Err(LoadError::invalid(
                        &e.loc,
                        format!("{what} needs exactly one of \"value\" and \"filename\""),
                    ))
                }
            }
        }
        "point" | "vector" => {
            e.check_attrs(&["name", "value", "x", "y", "z"])?;
            let v = parse_xyz(e, 0.0, false)?;
            if e.tag == "point" {
                Value::Point(v)
            } else {
                Value::Vector(v)
            }
        }
        "transform" => {
            e.check_attrs(&["name"])?;
            Value::Transform(parse_transform(e)?)
        }
        _ => unreachable!(),
    };
    Ok((name, v, vloc))
}

impl Loader {
    pub fn new(main_dir: PathBuf, paths: Vec<PathBuf>) -> Loader {
        Loader {
            main_dir,
            paths,
            warnings: Vec::new(),
            named: HashMap::new(),
            groups: Vec::new(),
            instances: Vec::new(),
            spheres: Vec::new(),
            meters: Vec::new(),
            directional_area: None,
            ptracer: None,
            curves: Vec::new(),
        }
    }

    fn dirs(&self, e: &Elem) -> Vec<PathBuf> {
        let mut d = vec![e.dir.clone()];
        if e.dir != self.main_dir {
            d.push(self.main_dir.clone());
        }
        d
    }

    fn plugin<'a>(&self, e: &'a Elem) -> Result<Plugin<'a>> {
        e.check_attrs(&["type", "id", "name"])?;
        let ty = e.require("type")?.value.clone();
        let mut props = Props::new(format!("{} \"{ty}\"", e.tag));
        let mut objects = Vec::new();
        let dirs = self.dirs(e);
        for c in &e.children {
            if PROPERTY_TAGS.contains(&c.tag.as_str()) {
                let (name, v, vloc) = parse_property(c, &dirs, &self.paths)?;
                props.insert(name, v, c.loc.clone(), vloc)?;
            } else if OBJECT_TAGS.contains(&c.tag.as_str()) {
                objects.push(c);
            } else {
                return Err(LoadError::invalid(
                    &c.loc,
                    format!("unknown element <{}> inside <{} type=\"{ty}\">", c.tag, e.tag),
                ));
            }
        }
        Ok(Plugin { elem: e, ty, props, objects })
    }

    fn register(&mut self, e: &Elem, v: Named) -> Result<()> {
        if let Some(id) = e.attr("id") {
            if let Some((_, first)) = self.named.get(&id.value) {
                return Err(LoadError::invalid(
                    &id.loc,
                    format!("duplicate id \"{}\" (first defined at {first})", id.value),
                ));
            }
            self.named.insert(id.value.clone(), (v, e.loc.clone()));
        }
        Ok(())
    }

    fn resolve_ref(&self, e: &Elem) -> Result<Named> {
        e.check_attrs(&["id", "name"])?;
        let id = e.require("id")?;
        match self.named.get(&id.value) {
            Some((n, _)) => Ok(n.clone()),
            None => Err(LoadError::invalid(&id.loc, format!("<ref> to unknown id \"{}\"", id.value))),
        }
    }

    /// A colour parameter that may be a texture: a nested `<texture name=…>` or a `<ref
    /// name=… id=…>` to one, else an rgb, spectrum or float (a constant texture) with Mitsuba's
    /// conversion rules. Values must be non-negative; a reflectance texture above 1 (an HDR
    /// image, which Mitsuba renders as given) gets a warning here, and the scene's checks
    /// decide whether the model takes it (the diffuse one does); constant reflectances must lie
    /// in [0, 1], as in Mitsuba.
    fn color(&mut self, p: &Plugin, name: &str, emitter: bool, default: f64) -> Result<Texture> {
        if let Some(t) = self.named_texture(p, name, "non-negative", |v| v >= 0.0)? {
            if !emitter && t.max_value() > 1.0 {
                self.warnings.push(format!(
                    "{}: texture \"{name}\" of {} reaches {}, above 1: the surface reflects more light than it receives",
                    p.elem.loc,
                    p.owner(),
                    t.max_value()
                ));
            }
            return Ok(t);
        }
        self.color_value(p, name, emitter, default).map(Texture::Constant)
    }

    /// The texture (or `<ref>` to one) nested for parameter `name`, if any, whose values must
    /// be `valid` (described as `range` in errors); the parameter may not also be given as a
    /// value.
    fn named_texture(
        &mut self,
        p: &Plugin,
        name: &str,
        range: &str,
        valid: impl Fn(f64) -> bool,
    ) -> Result<Option<Texture>> {
        let Some(o) =
            p.objects.iter().find(|o| (o.tag == "texture" || o.tag == "ref") && o.attr_value("name") == Some(name))
        else {
            return Ok(None);
        };
        if p.props.has(name) {
            return Err(LoadError::invalid(&o.loc, format!("parameter \"{name}\" of {} is given twice", p.owner())));
        }
        let t = self.texture(o)?;
        let (min, max) = (t.min_value() as f64, t.max_value() as f64);
        if !(valid(min) && valid(max)) {
            return Err(LoadError::invalid(
                &o.loc,
                format!("texture \"{name}\" of {} must be {range}, its values span [{min}, {max}]", p.owner()),
            ));
        }
        Ok(Some(t))
    }

    /// A scalar parameter given as a float or a texture (looked up as a scalar, Mitsuba's
    /// `eval_1`), whose values must be `valid` (described as `range` in errors).
    fn scalar(
        &mut self,
        p: &Plugin,
        name: &str,
        default: f32,
        range: &str,
        valid: impl Fn(f64) -> bool,
    ) -> Result<Texture> {
        if let Some(t) = self.named_texture(p, name, range, &valid)? {
            return Ok(t);
        }
        match p.props.float(name)? {
            None => Ok(Texture::value(default)),
            Some(v) if valid(v) => Ok(Texture::value(v as f32)),
            Some(v) => Err(LoadError::invalid(
                &p.props.get(name).unwrap().value_loc,
                format!("parameter \"{name}\" of {} must be {range}, found {v}", p.owner()),
            )),
        }
    }

    /// The RGB triple of a colour property: a float or integer is grey, an rgb is taken as is,
    /// a spectrum is converted by `spectrum` (whose warnings are kept).
    fn prop_rgb(
        &mut self,
        p: &Plugin,
        name: &str,
        prop: &Prop,
        spectrum: impl Fn(&Spectrum) -> ([f64; 3], Option<String>),
    ) -> Result<[f64; 3]> {
        Ok(match &prop.value {
            Value::Float(v) => [*v; 3],
            Value::Integer(v) => [*v as f64; 3],
            Value::Rgb(c) => *c,
            Value::Spectrum(s) => {
                let (c, warn) = spectrum(s);
                if let Some(w) = warn {
                    self.warnings.push(format!("{}: {w}", prop.loc));
                }
                c
            }
            other => {
                return Err(LoadError::invalid(
                    &prop.loc,
                    format!(
                        "parameter \"{name}\" of {} must be an rgb, spectrum or float, found <{}>",
                        p.owner(),
                        other.kind()
                    ),
                ))
            }
        })
    }

    /// A colour parameter that cannot be textured (emitted radiance).
    fn color_value(&mut self, p: &Plugin, name: &str, emitter: bool, default: f64) -> Result<Rgb> {
        if let Some(t) = p.objects.iter().find(|o| o.tag == "texture" && o.attr_value("name") == Some(name)) {
            return Err(texture_unsupported(t));
        }
        let Some(prop) = p.props.get(name) else {
            return Ok(Rgb::splat(default as f32));
        };
        let rgb = self.prop_rgb(p, name, prop, |s| s.to_rgb(emitter))?;
        let bad = if emitter { rgb.iter().any(|c| *c < 0.0) } else { rgb.iter().any(|c| !(0.0..=1.0).contains(c)) };
        if bad {
            let range = if emitter { "non-negative" } else { "in [0, 1]" };
            return Err(LoadError::invalid(
                &prop.value_loc,
                format!(
                    "parameter \"{name}\" of {} must be {range}, found ({}, {}, {})",
                    p.owner(),
                    rgb[0],
                    rgb[1],
                    rgb[2]
                ),
            ));
        }
        Ok(to_rgb(rgb))
    }

    /// A conductor's complex index (η, k), Mitsuba's rules: `eta`/`k` (defaults 0 and 1, an
    /// ideal mirror) when `eta` is given or `material` is `none` (the default), else the named
    /// `material`'s tabulated index; naming both `eta` and a material is an error.
    fn conductor_ior(&mut self, p: &Plugin) -> Result<(Texture, Texture)> {
        let material = p.props.string("material")?;
        let name = material.map_or("none", |(m, _)| m);
        let nested = |n: &str| p.objects.iter().any(|o| o.attr_value("name") == Some(n));
        if let Some((m, prop)) = material.filter(|(m, _)| *m != "none") {
            if p.props.has("eta") || nested("eta") || nested("k") {
                return Err(LoadError::invalid(
                    &prop.loc,
                    format!("{} names material \"{m}\" and also gives \"eta\": give one or the other", p.owner()),
                ));
            }
        }
        if p.props.has("eta") || name == "none" {
            let eta = self.ior_texture(p, "eta", 0.0)?;
            let k = self.ior_texture(p, "k", 1.0)?;
            return Ok((eta, k));
        }
        let (m, prop) = material.unwrap();
        match conductor_preset(m) {
            Some((eta, k)) => Ok((Texture::Constant(Rgb::from(eta)), Texture::Constant(Rgb::from(k)))),
            None => Err(LoadError::invalid(
                &prop.value_loc,
                format!(
                    "unknown conductor material \"{m}\" for {} (valid: {})",
                    p.owner(),
                    conductor_preset_names().collect::<Vec<_>>().join(", ")
                ),
            )),
        }
    }

    /// A conductor's `eta` or `k`: an rgb, spectrum or float, or a colour texture.
    fn ior_texture(&mut self, p: &Plugin, name: &str, default: f64) -> Result<Texture> {
        if let Some(t) = self.named_texture(p, name, "non-negative", |v| v >= 0.0)? {
            return Ok(t);
        }
        self.ior_color(p, name, default).map(Texture::Constant)
    }

    /// An index of refraction: a number, or one of Mitsuba's named media (case-insensitive).
    fn ior(&self, p: &Plugin, name: &str, default: f32) -> Result<f32> {
        let Some(prop) = p.props.get(name) else {
            return Ok(default);
        };
        match &prop.value {
            Value::Float(v) => Ok(*v as f32),
            Value::Integer(v) => Ok(*v as f32),
            Value::String(s) => lookup_ior(s).ok_or_else(|| {
                let names: Vec<&str> = NAMED_IORS.iter().map(|(n, _)| *n).collect();
                LoadError::invalid(
                    &prop.value_loc,
                    format!(
                        "unknown medium \"{s}\" for \"{name}\" of {} (valid: {}; or give a number)",
                        p.owner(),
                        names.join(", ")
                    ),
                )
            }),
            other => Err(LoadError::invalid(
                &prop.loc,
                format!(
                    "parameter \"{name}\" of {} must be a float or a medium name, found <{}>",
                    p.owner(),
                    other.kind()
                ),
            )),
        }
    }

    /// Mitsuba's `hair` (Chiang et al. 2016, lightpath's `bsdf::hair`): `sigma_a` (a colour
    /// or texture, per unit fibre radius) × `scale` (1), or else the pigment concentrations
    /// `eumelanin` (1.3) and `pheomelanin` (0.2), not both; `longitudinal_roughness` and
    /// `azimuthal_roughness` in [0, 1] (0.3 each; below 0.01, where Mitsuba's model divides by
    /// zero, 0.01 with a warning), `scale_tilt` in degrees (2), `int_ior` (amber, 1.55) over
    /// `ext_ior` (air).
    fn hair(&mut self, p: &Plugin) -> Result<BsdfDesc> {
        nested_textures_only(p, &["sigma_a"])?;
        let roughness = |l: &mut Self, name: &str| -> Result<Texture> {
            let Some(v) = p.props.float(name)? else { return Ok(Texture::value(0.3)) };
            let loc = &p.props.get(name).expect("given").value_loc;
            if !(0.0..=1.0).contains(&v) {
                return Err(LoadError::invalid(
                    loc,
                    format!("\"{name}\" of {} must be in [0, 1], found {v}", p.owner()),
                ));
            }
            if v < 0.01 {
                l.warnings.push(format!("{loc}: \"{name}\" {v} of {} is taken as 0.01 (the model's floor)", p.owner()));
            }
            Ok(Texture::value(v as f32))
        };
        let beta_m = roughness(self, "longitudinal_roughness")?;
        let beta_n = roughness(self, "azimuthal_roughness")?;
        let alpha = p.props.float_or("scale_tilt", 2.0)?;
        let int_ior = self.ior(p, "int_ior", lookup_ior("amber").expect("a named index"))?;
        let ext_ior = self.ior(p, "ext_ior", DEFAULT_EXT_IOR)?;
        if !(int_ior > 0.0 && ext_ior > 0.0 && int_ior.is_finite() && ext_ior.is_finite()) || int_ior == ext_ior {
            return Err(LoadError::invalid(
                &p.elem.loc,
                format!("{}: the indices of refraction ({int_ior}, {ext_ior}) must be positive and differ", p.owner()),
            ));
        }
        let given_sigma_a = p.props.has("sigma_a") || p.objects.iter().any(|o| o.attr_value("name") == Some("sigma_a"));
        let scale = p.props.float_or("scale", 1.0)?;
        let absorption = if given_sigma_a {
            if p.props.has("eumelanin") || p.props.has("pheomelanin") {
                return Err(LoadError::invalid(
                    &p.elem.loc,
                    format!("{}: give \"sigma_a\" or the pigment concentrations, not both", p.owner()),
                ));
            }
            let sigma_a = self.ior_texture(p, "sigma_a", 0.0)?;
            let scaled = Texture::Scaled(Arc::new(Scaled { tex: sigma_a, scale: Texture::value(scale as f32) }));
            HairAbsorption::Coefficient(scaled.constant().map_or(scaled, Texture::Constant))
        } else {
            if p.props.has("scale") {
                self.warnings.push(format!(
                    "{}: \"scale\" of {} scales only \"sigma_a\", as in Mitsuba",
                    p.elem.loc,
                    p.owner()
                ));
            }
            HairAbsorption::Melanin {
                eumelanin: Texture::value(p.props.float_or("eumelanin", 1.3)? as f32),
                pheomelanin: Texture::value(p.props.float_or("pheomelanin", 0.2)? as f32),
            }
        };
        p.props.finish(&[
            "longitudinal_roughness",
            "azimuthal_roughness",
            "scale_tilt",
            "int_ior",
            "ext_ior",
            "sigma_a",
            "scale",
            "eumelanin",
            "pheomelanin",
        ])?;
        Ok(BsdfDesc::Hair(HairDesc {
            fibre: HairFibre::Tangent,
            absorption,
            eta: Texture::value(int_ior / ext_ior),
            beta_m,
            beta_n,
            alpha: Texture::value(alpha as f32),
        }))
    }

    /// An unbounded, non-negative colour parameter (`eta`, `k`): a float or uniform spectrum is
    /// grey, an rgb is taken as is, a sampled spectrum is converted by
    /// [`Spectrum::to_rgb_unbounded`].
    fn ior_color(&mut self, p: &Plugin, name: &str, default: f64) -> Result<Rgb> {
        let Some(prop) = p.props.get(name) else {
            return Ok(Rgb::splat(default as f32));
        };
        let rgb = self.prop_rgb(p, name, prop, Spectrum::to_rgb_unbounded)?;
        if rgb.iter().any(|c| !(c.is_finite() && *c >= 0.0)) {
            return Err(LoadError::invalid(
                &prop.value_loc,
                format!(
                    "parameter \"{name}\" of {} must be non-negative, found ({}, {}, {})",
                    p.owner(),
                    rgb[0],
                    rgb[1],
                    rgb[2]
                ),
            ));
        }
        Ok(to_rgb(rgb))
    }

    /// Mitsuba's microfacet parameters ([`MICROFACET_PARAMS`]): `distribution` (beckmann |
    /// ggx, default beckmann) and either `alpha` or both `alpha_u` and `alpha_v` (default
    /// 0.1), each a float or a texture (looked up as a scalar). `sample_visible` is accepted
    /// and changes nothing: it changes only Mitsuba's noise, and lightpath samples GGX's
    /// visible normals and Beckmann's D(m)·cos θm (see lightpath's `bsdf::microfacet`).
    fn microfacet(&mut self, p: &Plugin) -> Result<(MicrofacetKind, Texture, Texture)> {
        let kind = match p.props.string("distribution")? {
            None => MicrofacetKind::Beckmann,
            Some((s, prop)) => match s.to_ascii_lowercase().as_str() {
                "beckmann" => MicrofacetKind::Beckmann,
                "ggx" => MicrofacetKind::Ggx,
                _ => {
                    return Err(LoadError::invalid(
                        &prop.value_loc,
                        format!("unknown distribution \"{s}\" for {} (valid: beckmann, ggx)", p.owner()),
                    ))
                }
            },
        };
        p.props.bool_or("sample_visible", true)?;
        let given = |n: &str| p.props.has(n) || p.objects.iter().any(|o| o.attr_value("name") == Some(n));
        let (has_alpha, has_u, has_v) = (given("alpha"), given("alpha_u"), given("alpha_v"));
        if has_alpha && (has_u || has_v) {
            return Err(LoadError::invalid(
                &p.elem.loc,
                format!("{}: give either alpha or alpha_u/alpha_v, not both", p.owner()),
            ));
        }
        if has_u != has_v {
            return Err(LoadError::invalid(&p.elem.loc, format!("{} needs both alpha_u and alpha_v", p.owner())));
        }
        let mut alpha = |n: &str| self.scalar(p, n, 0.1, "finite and ≥ 0", |v| v >= 0.0 && v.is_finite());
        if has_u {
            Ok((kind, alpha("alpha_u")?, alpha("alpha_v")?))
        } else {
            let a = alpha("alpha")?;
            Ok((kind, a.clone(), a))
        }
    }

    fn bsdf(&mut self, e: &Elem) -> Result<Bsdf> {
        if e.tag == "ref" {
            return match self.resolve_ref(e)? {
                Named::Bsdf(b) => Ok(b),
                _ => Err(LoadError::invalid(&e.loc, "this <ref> does not name a bsdf")),
            };
        }
        let p = self.plugin(e)?;
        if p.ty == "normalmap" || p.ty == "bumpmap" {
            return self.perturbed_bsdf(e, p);
        }
        let b = match p.ty.as_str() {
            "diffuse" => {
                nested_textures_only(&p, &["reflectance"])?;
                let reflectance = self.color(&p, "reflectance", false, 0.5)?;
                p.props.finish(&["reflectance"])?;
                Bsdf::One(BsdfDesc::Diffuse { reflectance })
            }
            "conductor" | "roughconductor" => {
                let rough = p.ty == "roughconductor";
                let mut textured = vec!["specular_reflectance", "eta", "k"];
                if rough {
                    textured.extend(["alpha", "alpha_u", "alpha_v"]);
                }
                nested_textures_only(&p, &textured)?;
                let (eta, k) = self.conductor_ior(&p)?;
                let specular_reflectance = self.color(&p, "specular_reflectance", false, 1.0)?;
                if rough {
                    let (distribution, alpha_u, alpha_v) = self.microfacet(&p)?;
                    p.props.finish(&[MICROFACET_PARAMS, &["material", "eta", "k", "specular_reflectance"]].concat())?;
                    Bsdf::One(BsdfDesc::RoughConductor(RoughConductorDesc {
                        distribution,
                        alpha_u,
                        alpha_v,
                        eta,
                        k,
                        specular_reflectance,
                        masking: Masking::Separable,
                    }))
                } else {
                    p.props.finish(&["material", "eta", "k", "specular_reflectance"])?;
                    Bsdf::One(BsdfDesc::Conductor(ConductorDesc { eta, k, specular_reflectance }))
                }
            }
            "dielectric" | "thindielectric" | "roughdielectric" => {
                let mut textured = vec!["specular_reflectance", "specular_transmittance"];
                if p.ty == "roughdielectric" {
                    textured.extend(["alpha", "alpha_u", "alpha_v"]);
                }
                nested_textures_only(&p, &textured)?;
                let int_ior = self.ior(&p, "int_ior", DEFAULT_INT_IOR)?;
                let ext_ior = self.ior(&p, "ext_ior", DEFAULT_EXT_IOR)?;
                let rough = p.ty == "roughdielectric";
                if !(int_ior > 0.0 && ext_ior > 0.0) || (rough && int_ior == ext_ior) {
                    let need = if rough { "positive and differ" } else { "positive" };
                    return Err(LoadError::invalid(
                        &e.loc,
                        format!(
                            "{}: the interior and exterior indices of refraction ({int_ior}, {ext_ior}) must be {need}",
                            p.owner()
                        ),
                    ));
                }
                let specular_reflectance = self.color(&p, "specular_reflectance", false, 1.0)?;
                let specular_transmittance = self.color(&p, "specular_transmittance", false, 1.0)?;
                let common = ["int_ior", "ext_ior", "specular_reflectance", "specular_transmittance"];
                match p.ty.as_str() {
                    "dielectric" => {
                        p.props.finish(&common)?;
                        Bsdf::One(BsdfDesc::Dielectric(DielectricDesc {
                            int_ior,
                            ext_ior,
                            specular_reflectance,
                            specular_transmittance,
                            dispersion: None,
                        }))
                    }
                    "thindielectric" => {
                        p.props.finish(&common)?;
                        Bsdf::One(BsdfDesc::ThinDielectric(ThinDielectricDesc {
                            int_ior,
                            ext_ior,
                            specular_reflectance,
                            specular_transmittance,
                            dispersion: None,
                        }))
                    }
                    _ => {
                        let (distribution, alpha_u, alpha_v) = self.microfacet(&p)?;
                        p.props.finish(&[&common[..], MICROFACET_PARAMS].concat())?;
                        Bsdf::One(BsdfDesc::RoughDielectric(RoughDielectricDesc {
                            distribution,
                            alpha_u,
                            alpha_v,
                            int_ior,
                            ext_ior,
                            specular_reflectance,
                            specular_transmittance,
                            masking: Masking::Separable,
                            dispersion: None,
                        }))
                    }
                }
            }
            "hair" => Bsdf::One(self.hair(&p)?),
            // One-sided, as Mitsuba's: black from behind unless wrapped in `twosided`.
            "measured" => {
                nested_textures_only(&p, &[])?;
                let Some((name, prop)) = p.props.string("filename")? else {
                    return Err(LoadError::invalid(&e.loc, format!("{} needs a \"filename\" parameter", p.owner())));
                };
                let path = resolve_path(name, &self.dirs(e), &self.paths)
                    .ok_or_else(|| crate::measured::missing_file(&prop.value_loc, name))?;
                let data = crate::measured::load_measured(&path, &prop.value_loc)?;
                p.props.finish(&["filename"])?;
                Bsdf::One(BsdfDesc::Measured(std::sync::Arc::new(data)))
            }
            "blendbsdf" => {
                let bsdfs = self.nested_materials(&p, "weight")?;
                let Ok(bsdfs) = <[MaterialDesc; 2]>::try_from(bsdfs) else {
                    return Err(LoadError::invalid(&e.loc, format!("{} needs exactly two nested BSDFs", p.owner())));
                };
                if !p.props.has("weight") && !p.objects.iter().any(|o| o.attr_value("name") == Some("weight")) {
                    return Err(LoadError::invalid(&e.loc, format!("{} needs a weight", p.owner())));
                }
                let weight = self.scalar(&p, "weight", 0.5, "in [0, 1]", |v| (0.0..=1.0).contains(&v))?;
                p.props.finish(&["weight"])?;
                Bsdf::One(BsdfDesc::Blend { weight, bsdfs: Box::new(bsdfs) })
            }
            // Mitsuba's null BSDF passes light on unchanged (an index-matched boundary); its
            // path integrator treats it as a mask of opacity 0 treats its null lobe.
            "null" => {
                p.props.finish(&[])?;
                let nothing = BsdfDesc::Diffuse { reflectance: Texture::value(0.0) };
                Bsdf::One(BsdfDesc::Mask {
                    opacity: Texture::value(0.0),
                    material: Box::new(MaterialDesc::one_sided(nothing)),
                })
            }
            "mask" => {
                let mut nested = self.nested_materials(&p, "opacity")?;
                if nested.len() != 1 {
                    return Err(LoadError::invalid(&e.loc, format!("{} needs exactly one nested BSDF", p.owner())));
                }
                let opacity = self.scalar(&p, "opacity", 0.5, "in [0, 1]", |v| (0.0..=1.0).contains(&v))?;
                p.props.finish(&["opacity"])?;
                Bsdf::One(BsdfDesc::Mask { opacity, material: Box::new(nested.remove(0)) })
            }
            "twosided" => {
                let mut sides = Vec::new();
                for o in &p.objects {
                    match o.tag.as_str() {
                        "bsdf" | "ref" => match self.bsdf(o)? {
                            Bsdf::One(b) if transmits(&b) => {
                                return Err(LoadError::invalid(
                                    &o.loc,
                                    "a twosided BSDF cannot nest a BSDF that transmits light (as in Mitsuba; \
                                         a mask nests the twosided BSDF instead)",
                                ))
                            }
                            Bsdf::One(b) => sides.push(b),
                            Bsdf::Two(_) => {
                                return Err(LoadError::invalid(
                                    &o.loc,
                                    "a twosided BSDF cannot nest another twosided BSDF",
                                ))
                            }
                        },
                        "texture" => return Err(texture_unsupported(o)),
                        _ => {
                            return Err(LoadError::invalid(
                                &o.loc,
                                format!("unexpected <{}> inside {}", o.tag, p.owner()),
                            ))
                        }
                    }
                }
                p.props.finish(&[])?;
                match sides.len() {
                    1 => Bsdf::Two(MaterialDesc::two_sided(sides.pop().unwrap())),
                    2 => {
                        let back = sides.pop().unwrap();
                        Bsdf::Two(MaterialDesc { front: sides.pop().unwrap(), back: Some(back) })
                    }
                    n => {
                        return Err(LoadError::invalid(
                            &e.loc,
                            format!("twosided needs one or two nested BSDFs, found {n}"),
                        ))
                    }
                }
            }
            "plastic" => {
                nested_textures_only(&p, &["diffuse_reflectance", "specular_reflectance"])?;
                let desc = PlasticDesc {
                    diffuse_reflectance: (self.color(&p, "diffuse_reflectance", false, 0.5)?),
                    specular_reflectance: (self.color(&p, "specular_reflectance", false, 1.0)?),
                    eta: ior_ratio(&p, false)?,
                    nonlinear: p.props.bool_or("nonlinear", false)?,
                };
                p.props.finish(&["diffuse_reflectance", "specular_reflectance", "int_ior", "ext_ior", "nonlinear"])?;
                Bsdf::One(BsdfDesc::Plastic(desc))
            }
            "roughplastic" => {
                nested_textures_only(&p, &["diffuse_reflectance", "specular_reflectance"])?;
                let diffuse = self.color(&p, "diffuse_reflectance", false, 0.5)?;
                let specular = self.color(&p, "specular_reflectance", false, 1.0)?;
                let eta = ior_ratio(&p, true)?;
                let nonlinear = p.props.bool_or("nonlinear", false)?;
                let kind = match p.props.string("distribution")? {
                    None => MicrofacetKind::Beckmann,
                    Some((d, prop)) => match d.to_lowercase().as_str() {
                        "beckmann" => MicrofacetKind::Beckmann,
                        "ggx" => MicrofacetKind::Ggx,
                        _ => {
                            return Err(LoadError::invalid(
                                &prop.value_loc,
                                format!("distribution \"{d}\" of {} must be \"beckmann\" or \"ggx\"", p.owner()),
                            ))
                        }
                    },
                };
                let alpha =
                    match (p.props.float("alpha")?, p.props.float("alpha_u")?, p.props.float("alpha_v")?) {
                        (Some(a), None, None) => a,
                        (None, None, None) => 0.1,
                        (None, Some(u), Some(v)) if u == v => u,
                        (None, Some(_), Some(_)) => return Err(LoadError::unsupported(
                            &e.loc,
                            "roughplastic does not support anisotropic roughness (alpha_u ≠ alpha_v), as in Mitsuba",
                        )),
                        _ => {
                            return Err(LoadError::invalid(
                                &e.loc,
                                format!("{}: give either alpha or both alpha_u and alpha_v", p.owner()),
                            ))
                        }
                    };
                if !(alpha.is_finite() && alpha >= 0.0) {
                    return Err(LoadError::invalid(&e.loc, format!("{}: alpha {alpha} must be ≥ 0", p.owner())));
                }
                // Changes only which normals are sampled, not the image's expectation.
                p.props.bool_or("sample_visible", true)?;
                p.props.finish(&[
                    "diffuse_reflectance",
                    "specular_reflectance",
                    "int_ior",
                    "ext_ior",
                    "nonlinear",
                    "distribution",
                    "alpha",
                    "alpha_u",
                    "alpha_v",
                    "sample_visible",
                ])?;
                Bsdf::One(BsdfDesc::RoughPlastic(RoughPlasticDesc::new(
                    diffuse,
                    specular,
                    kind,
                    alpha as f32,
                    eta,
                    nonlinear,
                )))
            }
            "pplastic" => {
                nested_textures_only(&p, &["diffuse_reflectance", "specular_reflectance"])?;
                let diffuse_reflectance = self.color(&p, "diffuse_reflectance", false, 0.5)?;
                let specular_reflectance = self.color(&p, "specular_reflectance", false, 1.0)?;
                let eta = ior_ratio(&p, true)?;
                let (distribution, alpha_u, alpha_v) = self.microfacet(&p)?;
                let own = ["diffuse_reflectance", "specular_reflectance", "int_ior", "ext_ior"];
                p.props.finish(&[&own, MICROFACET_PARAMS].concat())?;
                Bsdf::One(BsdfDesc::PolarizedPlastic(PolarizedPlasticDesc {
                    diffuse_reflectance,
                    specular_reflectance,
                    distribution,
                    alpha_u,
                    alpha_v,
                    eta,
                }))
            }
            "principled" => {
                const TEXTURED: &[&str] = &[
                    "base_color",
                    "roughness",
                    "anisotropic",
                    "metallic",
                    "spec_trans",
                    "spec_tint",
                    "sheen",
                    "sheen_tint",
                    "flatness",
                    "clearcoat",
                    "clearcoat_gloss",
                ];
                nested_textures_only(&p, TEXTURED)?;
                let d = PrincipledDesc::mitsuba_default();
                let mut unit = |name: &str, default: f32| {
                    self.scalar(&p, name, default, "in [0, 1]", |v| (0.0..=1.0).contains(&v))
                };
                let spec_trans = unit("spec_trans", 0.0)?;
                let desc = PrincipledDesc {
                    roughness: unit("roughness", 0.5)?,
                    anisotropic: unit("anisotropic", 0.0)?,
                    metallic: unit("metallic", 0.0)?,
                    spec_tint: unit("spec_tint", 0.0)?,
                    sheen: unit("sheen", 0.0)?,
                    sheen_tint: unit("sheen_tint", 0.0)?,
                    flatness: unit("flatness", 0.0)?,
                    clearcoat: unit("clearcoat", 0.0)?,
                    clearcoat_gloss: unit("clearcoat_gloss", 0.0)?,
                    base_color: self.color(&p, "base_color", false, 0.5)?,
                    // Mitsuba nudges an index of 1 (specular 0), implausible for transmission.
                    eta: match (p.props.float("eta")?, p.props.float("specular")?, spec_trans != d.spec_trans) {
                        (Some(_), Some(_), _) => {
                            return Err(LoadError::invalid(
                                &e.loc,
                                format!("{}: give either eta or specular, not both", p.owner()),
                            ))
                        }
                        (Some(1.0), None, true) => 1.001,
                        (Some(eta), None, _) => eta as f32,
                        (None, Some(0.0), true) => eta_from_specular(1e-3),
                        (None, Some(s), _) => eta_from_specular(s as f32),
                        (None, None, _) => d.eta,
                    },
                    spec_trans,
                    diffuse_reflectance_sampling_rate: p.props.float_or("diffuse_reflectance_sampling_rate", 1.0)?
                        as f32,
                    main_specular_sampling_rate: p.props.float_or("main_specular_sampling_rate", 1.0)? as f32,
                    clearcoat_sampling_rate: p.props.float_or("clearcoat_sampling_rate", 1.0)? as f32,
                    ..d
                };
                let mut accepted = TEXTURED.to_vec();
                accepted.extend([
                    "eta",
                    "specular",
                    "diffuse_reflectance_sampling_rate",
                    "main_specular_sampling_rate",
                    "clearcoat_sampling_rate",
                ]);
                p.props.finish(&accepted)?;
                Bsdf::One(BsdfDesc::Principled(desc))
            }
            "principledthin" => {
                const TEXTURED: &[&str] = &[
                    "base_color",
                    "roughness",
                    "anisotropic",
                    "spec_trans",
                    "diff_trans",
                    "spec_tint",
                    "sheen",
                    "sheen_tint",
                    "flatness",
                    "eta",
                ];
                const RATES: [&str; 4] = [
                    "specular_reflectance_sampling_rate",
                    "specular_transmittance_sampling_rate",
                    "diffuse_reflectance_sampling_rate",
                    "diffuse_transmittance_sampling_rate",
                ];
                nested_textures_only(&p, TEXTURED)?;
                let mut unit = |name: &str, default: f32| {
                    self.scalar(&p, name, default, "in [0, 1]", |v| (0.0..=1.0).contains(&v))
                };
                let mut desc = PrincipledThinDesc {
                    roughness: unit("roughness", 0.5)?,
                    anisotropic: unit("anisotropic", 0.0)?,
                    spec_trans: unit("spec_trans", 0.0)?,
                    spec_tint: unit("spec_tint", 0.0)?,
                    sheen: unit("sheen", 0.0)?,
                    sheen_tint: unit("sheen_tint", 0.0)?,
                    flatness: unit("flatness", 0.0)?,
                    diff_trans: self.scalar(&p, "diff_trans", 0.0, "in [0, 2]", |v| (0.0..=2.0).contains(&v))?,
                    eta: self.scalar(&p, "eta", 1.5, "positive and finite", |v| v > 0.0 && v.is_finite())?,
                    base_color: self.color(&p, "base_color", false, 0.5)?,
                    ..PrincipledThinDesc::default()
                };
                for (rate, name) in desc.sampling_rates.iter_mut().zip(RATES) {
                    *rate = p.props.float_or(name, 1.0)? as f32;
                }
                let mut accepted = TEXTURED.to_vec();
                accepted.extend(RATES);
                p.props.finish(&accepted)?;
                Bsdf::One(BsdfDesc::PrincipledThin(desc))
            }
            other => return Err(unsupported_type(e, other, BSDF_TYPES)),
        };
        self.register(e, Named::Bsdf(b.clone()))?;
        Ok(b)
    }

    /// A `<texture>` element or a `<ref>` to one.
    fn texture(&mut self, e: &Elem) -> Result<Texture> {
        if e.tag == "ref" {
            return match self.resolve_ref(e)? {
                Named::Texture(t) => Ok(t),
                _ => Err(LoadError::invalid(&e.loc, "this <ref> does not name a texture")),
            };
        }
        let p = self.plugin(e)?;
        let t = match p.ty.as_str() {
            "bitmap" => {
                if let Some(o) = p.objects.first() {
                    return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner())));
                }
                let Some((name, prop)) = p.props.string("filename")? else {
                    return Err(LoadError::invalid(&e.loc, format!("{} needs a \"filename\" parameter", p.owner())));
                };
                let dirs = self.dirs(e);
                let path = resolve_path(name, &dirs, &self.paths).ok_or_else(|| {
                    LoadError::new(
                        ErrorKind::Io,
                        Some(prop.value_loc.clone()),
                        format!("image file \"{name}\" not found"),
                    )
                })?;
                let raw = p.props.bool_or("raw", false)?;
                let filter = match p.props.string("filter_type")? {
                    None | Some(("bilinear", _)) => FilterType::Bilinear,
                    Some(("nearest", _)) => FilterType::Nearest,
                    Some((other, prop)) => {
                        return Err(LoadError::invalid(
                            &prop.value_loc,
                            format!("invalid filter_type \"{other}\" (expected nearest or bilinear)"),
                        ))
                    }
                };
                let wrap = match p.props.string("wrap_mode")? {
                    None | Some(("repeat", _)) => WrapMode::Repeat,
                    Some(("mirror", _)) => WrapMode::Mirror,
                    Some(("clamp", _)) => WrapMode::Clamp,
                    Some((other, prop)) => {
                        return Err(LoadError::invalid(
                            &prop.value_loc,
                            format!("invalid wrap_mode \"{other}\" (expected repeat, mirror or clamp)"),
                        ))
                    }
                };
                // Storage precision and GPU acceleration: no effect on lightpath's lookups.
                p.props.string("format")?;
                p.props.bool_or("accel", true)?;
                let to_uv = self.to_uv(&p)?;
                let img = crate::bitmap::load(&path, raw, &prop.value_loc)?;
                let b = BitmapTexture::new(img.width, img.height, img.channels, img.data, filter, wrap, to_uv)
                    .map_err(|err| {
                        LoadError::invalid(&prop.value_loc, format!("image \"{}\": {err}", path.display()))
                    })?;
                p.props.finish(&["filename", "raw", "filter_type", "wrap_mode", "to_uv", "format", "accel"])?;
                Texture::Bitmap(Arc::new(b))
            }
            "checkerboard" => {
                for o in &p.objects {
                    let named = o.attr_value("name");
                    if !((o.tag == "texture" || o.tag == "ref") && (named == Some("color0") || named == Some("color1")))
                    {
                        return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner())));
                    }
                }
                // Mitsuba does not restrict the colours' range; the BSDF using the texture does.
                let color0 = self.color(&p, "color0", true, 0.4)?;
                let color1 = self.color(&p, "color1", true, 0.2)?;
                let to_uv = self.to_uv(&p)?;
                p.props.finish(&["color0", "color1", "to_uv"])?;
                Texture::Checkerboard(Arc::new(Checkerboard { color0, color1, to_uv }))
            }
            "mesh_attribute" => {
                if let Some(o) = p.objects.first() {
                    return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner())));
                }
                let Some((name, prop)) = p.props.string("name")? else {
                    return Err(LoadError::invalid(&e.loc, format!("{} needs a \"name\" parameter", p.owner())));
                };
                // Mitsuba's rule for the name; of the attributes it reads from PLY files,
                // lightpath keeps the colours.
                let attribute = match name {
                    "vertex_color" => MeshAttribute::VertexColor,
                    "face_color" => MeshAttribute::FaceColor,
                    n if n.starts_with("vertex_") || n.starts_with("face_") => {
                        return Err(LoadError::unsupported(
                            &prop.value_loc,
                            format!("mesh attribute \"{n}\" is not supported (supported: vertex_color, face_color)"),
                        ))
                    }
                    n => {
                        return Err(LoadError::invalid(
                            &prop.value_loc,
                            format!("mesh attribute name \"{n}\" must start with \"vertex_\" or \"face_\""),
                        ))
                    }
                };
                let scale = p.props.float_or("scale", 1.0)? as f32;
                p.props.finish(&["name", "scale"])?;
                Texture::MeshAttribute { attribute, scale }
            }
            "rawconstant" => {
                if let Some(o) = p.objects.first() {
                    return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner())));
                }
                // Mitsuba's `value`: a float or a 3D vector, used as given (no colour conversion).
                let value = match p.props.get("value").map(|v| &v.value) {
                    None => {
                        return Err(LoadError::invalid(&e.loc, format!("{} needs a \"value\" parameter", p.owner())))
                    }
                    Some(Value::Vector(_) | Value::Point(_)) => p.props.point("value")?.expect("present").as_vec3(),
                    Some(_) => Vec3::splat(p.props.float("value")?.expect("present") as f32),
                };
                p.props.finish(&["value"])?;
                Texture::Constant(Rgb::new(value.x, value.y, value.z))
            }
            other => return Err(unsupported_type(e, other, TEXTURE_TYPES)),
        };
        self.register(e, Named::Texture(t.clone()))?;
        Ok(t)
    }

    /// A texture's `to_uv`: Mitsuba reads it as a 3×3 matrix, keeping the 2D linear part and
    /// the x/y translation of a 4×4 `<transform>` (checked against Mitsuba 3.9.1: `<scale x="2"
    /// y="3"/><translate x="0.25" y="0.5"/>` gives u′ = 2u + 0.25, v′ = 3v + 0.5).
    fn to_uv(&self, p: &Plugin) -> Result<UvTransform> {
        Ok(match p.props.transform("to_uv")? {
            None => UvTransform::IDENTITY,
            Some(m) => {
                let e = |r: usize, c: usize| m.col(c)[r] as f32;
                UvTransform { rows: [[e(0, 0), e(0, 1), e(0, 3)], [e(1, 0), e(1, 1), e(1, 3)]] }
            }
        })
    }

    /// Mitsuba's `normalmap` (a `normalmap` texture) and `bumpmap` (one texture and a `scale`)
    /// around one nested BSDF.
    /// The nested BSDFs of a `blendbsdf` or `mask`, each as a material (one-sided or
    /// `twosided`); other nested objects must be the texture named `texture_name`.
    fn nested_materials(&mut self, p: &Plugin, texture_name: &str) -> Result<Vec<MaterialDesc>> {
        let mut materials = Vec::new();
        for o in &p.objects {
            let named_texture = o.attr_value("name") == Some(texture_name);
            match o.tag.as_str() {
                "texture" if named_texture => continue,
                "texture" => return Err(texture_unsupported(o)),
                "ref" if named_texture => continue,
                "bsdf" | "ref" => {}
                _ => return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner()))),
            }
            let m = match self.bsdf(o)? {
                Bsdf::One(b) => MaterialDesc::one_sided(b),
                Bsdf::Two(m) => m,
            };
            if m.front.is_perturbed() || m.back.as_ref().is_some_and(BsdfDesc::is_perturbed) {
                return Err(LoadError::unsupported(
                    &o.loc,
                    format!("normal and bump maps inside {} are not supported", p.owner()),
                ));
            }
            materials.push(m);
        }
        Ok(materials)
    }

    fn perturbed_bsdf(&mut self, e: &Elem, p: Plugin) -> Result<Bsdf> {
        let mut nested = None;
        let mut texture = None;
        for o in &p.objects {
            let is_bsdf = match o.tag.as_str() {
                "bsdf" => true,
                "texture" => false,
                "ref" => matches!(self.resolve_ref(o)?, Named::Bsdf(_)),
                _ => return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner()))),
            };
            if is_bsdf {
                if nested.is_some() {
                    return Err(LoadError::invalid(&o.loc, format!("{} takes exactly one nested bsdf", p.owner())));
                }
                nested = Some(self.bsdf(o)?);
            } else {
                if p.ty == "normalmap" && o.attr_value("name") != Some("normalmap") {
                    return Err(LoadError::invalid(&o.loc, "the texture of a normalmap must be named \"normalmap\""));
                }
                if texture.is_some() {
                    return Err(LoadError::invalid(&o.loc, format!("{} takes exactly one texture", p.owner())));
                }
                texture = Some(self.texture(o)?);
            }
        }
        let Some(nested) = nested else {
            return Err(LoadError::invalid(&e.loc, format!("{} needs a nested bsdf", p.owner())));
        };
        let Some(texture) = texture else {
            let what = if p.ty == "normalmap" { "a <texture name=\"normalmap\">" } else { "a <texture>" };
            return Err(LoadError::invalid(&e.loc, format!("{} needs {what}", p.owner())));
        };
        let wrap: Box<dyn Fn(BsdfDesc) -> BsdfDesc> = if p.ty == "normalmap" {
            p.props.finish(&[])?;
            Box::new(move |b| BsdfDesc::NormalMap { normalmap: texture.clone(), bsdf: Box::new(b) })
        } else {
            let scale = p.props.float_or("scale", 1.0)? as f32;
            p.props.finish(&["scale"])?;
            Box::new(move |b| BsdfDesc::BumpMap { texture: texture.clone(), scale, bsdf: Box::new(b) })
        };
        let b = match nested {
            Bsdf::One(BsdfDesc::Blend { .. } | BsdfDesc::Mask { .. }) => {
                return Err(LoadError::unsupported(
                    &e.loc,
                    format!("{} of a blendbsdf or mask is not supported", p.owner()),
                ))
            }
            Bsdf::One(b) => Bsdf::One(wrap(b)),
            Bsdf::Two(m) => Bsdf::Two(MaterialDesc { front: wrap(m.front), back: m.back.map(&wrap) }),
        };
        self.register(e, Named::Bsdf(b.clone()))?;
        Ok(b)
    }

    fn emitter(&mut self, e: &Elem) -> Result<Emitter> {
        if e.tag == "ref" {
            return match self.resolve_ref(e)? {
                Named::Emitter(x) => Ok(x),
                _ => Err(LoadError::invalid(&e.loc, "this <ref> does not name an emitter")),
            };
        }
        let p = self.plugin(e)?;
        let x = match p.ty.as_str() {
            "area" | "constant" => {
                // Mitsuba's area radiance may be a texture (read at the surface's uv); a constant
                // environment's may not.
                let area = p.ty == "area";
                let is_radiance_texture = |o: &&Elem| {
                    area && matches!(o.tag.as_str(), "texture" | "ref") && o.attr_value("name") == Some("radiance")
                };
                if let Some(o) = p.objects.iter().find(|o| !is_radiance_texture(o)) {
                    if o.tag == "texture" {
                        return Err(texture_unsupported(o));
                    }
                    return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner())));
                }
                let x = if area {
                    Emitter::Area(self.color(&p, "radiance", true, 1.0)?)
                } else {
                    Emitter::Constant(self.color_value(&p, "radiance", true, 1.0)?)
                };
                p.props.finish(&["radiance"])?;
                x
            }
            "directionalarea" => {
                // Read as Mitsuba reads it, so that a bad value is still an error.
                if let Some(o) = p.objects.iter().find(|o| o.attr_value("name") != Some("radiance")) {
                    return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner())));
                }
                self.color(&p, "radiance", true, 1.0)?;
                p.props.finish(&["radiance"])?;
                self.warnings.push(format!(
                    "{}: a directionalarea emitter sends light along its surface's normal only, which no ray from \
                     the camera or a surface meets: it adds nothing to the image, as in Mitsuba's path tracers",
                    e.loc
                ));
                self.directional_area.get_or_insert_with(|| e.loc.clone());
                Emitter::DirectionalArea
            }
            "envmap" | "point" | "spot" | "projector" | "directional" => Emitter::Other(self.light(&p)?),
            other => {
                return Err(unsupported_type(
                    e,
                    other,
                    &["area", "constant", "envmap", "point", "spot", "projector", "directional", "directionalarea"],
                ))
            }
        };
        self.register(e, Named::Emitter(x.clone()))?;
        Ok(x)
    }

    /// The emitters that are not attached to shapes and not `constant`, with Mitsuba 3's
    /// parameter names and defaults.
    fn light(&mut self, p: &Plugin) -> Result<LightDesc> {
        // A spot's projected `texture` and a projector's `irradiance` are the only objects an
        // emitter here may hold.
        let textured = match p.ty.as_str() {
            "spot" => Some("texture"),
            "projector" => Some("irradiance"),
            _ => None,
        };
        let allowed = |o: &&Elem| {
            textured.is_some() && matches!(o.tag.as_str(), "texture" | "ref") && o.attr_value("name") == textured
        };
        if let Some(o) = p.objects.iter().find(|o| !allowed(o)) {
            if o.tag == "texture" {
                return Err(texture_unsupported(o));
            }
            return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner())));
        }
        let loc_of = |n: &str| p.props.get(n).map(|x| x.loc.clone()).unwrap_or_else(|| p.elem.loc.clone());
        let both = |a: &str, b: &str| -> Result<()> {
            if p.props.has(a) && p.props.has(b) {
                return Err(LoadError::invalid(
                    &loc_of(b),
                    format!("{}: give only one of \"{a}\" and \"{b}\"", p.owner()),
                ));
            }
            Ok(())
        };
        let to_world = p.props.transform("to_world")?;
        let light = match p.ty.as_str() {
            "envmap" => {
                let Some((name, prop)) = p.props.string("filename")? else {
                    return Err(LoadError::invalid(
                        &p.elem.loc,
                        format!("{} needs a \"filename\" parameter", p.owner()),
                    ));
                };
                let dirs = self.dirs(p.elem);
                let path = resolve_path(name, &dirs, &self.paths).ok_or_else(|| {
                    LoadError::new(
                        ErrorKind::Io,
                        Some(prop.value_loc.clone()),
                        format!("environment map \"{name}\" not found"),
                    )
                })?;
                if let Err(err) = std::fs::metadata(&path) {
                    return Err(LoadError::io(Some(prop.value_loc.clone()), &path, &err));
                }
                let image = crate::bitmap::load_environment(&path, &prop.value_loc)?;
                let scale = p.props.float_or("scale", 1.0)?;
                if scale < 0.0 {
                    return Err(LoadError::invalid(&loc_of("scale"), format!("scale must be ≥ 0, found {scale}")));
                }
                // Only changes how the map is sampled, not what it renders: accepted and ignored.
                p.props.bool_or("mis_compensation", false)?;
                let m = to_world.unwrap_or(DMat4::IDENTITY);
                let cols = [m.x_axis.truncate(), m.y_axis.truncate(), m.z_axis.truncate()];
                let rigid = cols.iter().all(|c| (c.length() - 1.0).abs() < 1e-3)
                    && cols[0].dot(cols[1]).abs() < 1e-3
                    && cols[0].dot(cols[2]).abs() < 1e-3
                    && cols[1].dot(cols[2]).abs() < 1e-3;
                if !rigid {
                    return Err(LoadError::unsupported(
                        &loc_of("to_world"),
                        "an envmap's to_world must be a rotation (no scale or shear)",
                    ));
                }
                p.props.finish(&["filename", "scale", "to_world", "mis_compensation"])?;
                LightDesc::Envmap { image: std::sync::Arc::new(image), scale: scale as f32, to_world: m.as_mat4() }
            }
            "point" => {
                both("position", "to_world")?;
                let intensity = self.color_value(p, "intensity", true, 1.0)?;
                let position = match (p.props.point("position")?, to_world) {
                    (Some(v), _) => v,
                    (None, Some(m)) => m.w_axis.truncate(),
                    (None, None) => DVec3::ZERO,
                };
                p.props.finish(&["intensity", "position", "to_world"])?;
                LightDesc::Point { position: position.as_vec3(), intensity }
            }
            "spot" => {
                let intensity = self.color_value(p, "intensity", true, 1.0)?;
                let cutoff = p.props.float_or("cutoff_angle", 20.0)?;
                let beam = p.props.float_or("beam_width", cutoff * 0.75)?;
                if !(cutoff > 0.0 && cutoff <= 180.0) {
                    return Err(LoadError::invalid(
                        &loc_of("cutoff_angle"),
                        format!("cutoff_angle must be in (0, 180] degrees, found {cutoff}"),
                    ));
                }
                if beam < 0.0 {
                    return Err(LoadError::invalid(
                        &loc_of("beam_width"),
                        format!("beam_width must be ≥ 0, found {beam}"),
                    ));
                }
                if beam > cutoff {
                    self.warnings.push(format!(
                        "{}: beam_width {beam}° exceeds cutoff_angle {cutoff}°: the spot has a hard edge at the cutoff (as in Mitsuba)",
                        loc_of("beam_width")
                    ));
                }
                let texture = match p.objects.first() {
                    Some(o) => {
                        let t = self.texture(o)?;
                        // Mitsuba refuses a texture that does not vary (use the intensity).
                        if t.constant().is_some() {
                            return Err(LoadError::invalid(
                                &o.loc,
                                format!("the texture of {} must be spatially varying (e.g. a bitmap)", p.owner()),
                            ));
                        }
                        if t.min_value() < 0.0 {
                            return Err(LoadError::invalid(
                                &o.loc,
                                format!("the texture of {} must be non-negative", p.owner()),
                            ));
                        }
                        Some(t)
                    }
                    None => None,
                };
                p.props.finish(&["intensity", "cutoff_angle", "beam_width", "to_world"])?;
                LightDesc::Spot {
                    to_world: to_world.unwrap_or(DMat4::IDENTITY).as_mat4(),
                    intensity,
                    cutoff_angle: cutoff as f32,
                    beam_width: beam as f32,
                    falloff: SpotFalloff::Linear,
                    texture,
                }
            }
            "projector" => {
                let irradiance = self.color(p, "irradiance", true, 1.0)?;
                // Mitsuba takes the image's aspect from the texture's resolution (1 × 1 for
                // anything but a bitmap).
                let (w, h) = match &irradiance {
                    Texture::Bitmap(b) => (b.width() as f32, b.height() as f32),
                    _ => (1.0, 1.0),
                };
                let (fov, axis) = field_of_view(p)?;
                let scale = p.props.float_or("scale", 1.0)?;
                if scale < 0.0 || scale.is_nan() {
                    return Err(LoadError::invalid(&loc_of("scale"), format!("scale must be ≥ 0, found {scale}")));
                }
                p.props.finish(&["irradiance", "scale", "to_world", "fov", "fov_axis", "focal_length"])?;
                LightDesc::Projector {
                    to_world: to_world.unwrap_or(DMat4::IDENTITY).as_mat4(),
                    image: irradiance,
                    holds: ProjectedImage::Irradiance,
                    scale: scale as f32,
                    tan_half_fov: lightpath::camera::tan_half_fov(fov as f32, axis, w, h),
                }
            }
            "directional" => {
                both("direction", "to_world")?;
                let irradiance = self.color_value(p, "irradiance", true, 1.0)?;
                let direction = match (p.props.point("direction")?, to_world) {
                    (Some(v), _) => v,
                    (None, Some(m)) => m.transform_vector3(DVec3::Z),
                    (None, None) => DVec3::Z,
                };
                if !(direction.is_finite() && direction.length() > 0.0) {
                    return Err(LoadError::invalid(&loc_of("direction"), "the direction must be non-zero"));
                }
                p.props.finish(&["irradiance", "direction", "to_world"])?;
                LightDesc::Directional { direction: direction.normalize().as_vec3(), irradiance }
            }
            _ => unreachable!("dispatched by emitter()"),
        };
        Ok(light)
    }

    /// The contents of a shape's `filename`, its path and the parameter's location.
    fn read_shape_file(&self, p: &Plugin) -> Result<(Vec<u8>, PathBuf, String, Location)> {
        let Some((name, prop)) = p.props.string("filename")? else {
            return Err(LoadError::invalid(&p.elem.loc, format!("{} needs a \"filename\" parameter", p.owner())));
        };
        let dirs = self.dirs(p.elem);
        let path = resolve_path(name, &dirs, &self.paths).ok_or_else(|| {
            let searched: Vec<String> = dirs.iter().chain(&self.paths).map(|d| d.display().to_string()).collect();
            LoadError::new(
                ErrorKind::Io,
                Some(prop.value_loc.clone()),
                format!("{} file \"{name}\" not found (searched: {})", p.ty, searched.join(", ")),
            )
        })?;
        let data = std::fs::read(&path).map_err(|err| LoadError::io(Some(prop.value_loc.clone()), &path, &err))?;
        Ok((data, path, name.to_string(), prop.loc.clone()))
    }

    /// A `bsplinecurve`'s or `linearcurve`'s curves and the file's name.
    fn load_curve_file(&self, p: &Plugin, basis: CurveBasis) -> Result<(Vec<ControlPoints>, String)> {
        let (data, path, name, loc) = self.read_shape_file(p)?;
        let text = String::from_utf8(data)
            .map_err(|_| LoadError::parse(Location::file(&path), "the curve file is not valid UTF-8"))?;
        let min_points = if basis == CurveBasis::BSpline { 4 } else { 2 };
        let curves = mesh::curves::parse_curves(&text, &path, min_points)
            .map_err(|err| err.context(format!("referenced from {loc}")))?;
        Ok((curves, name))
    }

    fn load_mesh_file(&self, p: &Plugin, fmt: &str) -> Result<(TriangleMesh, String)> {
        let (data, path, name, loc) = self.read_shape_file(p)?;
        let referenced = format!("referenced from {loc}");
        let mesh = if fmt == "obj" {
            let flip_tc = p.props.bool_or("flip_tex_coords", true)?;
            let text = String::from_utf8(data)
                .map_err(|_| LoadError::parse(Location::file(&path), "OBJ file is not valid UTF-8"))?;
            mesh::obj::parse_obj(&text, &path, flip_tc)
        } else if fmt == "serialized" {
            let index = p.props.uint("shape_index", 0)?;
            mesh::serialized::parse_serialized(&data, index, &path)
        } else {
            mesh::ply::parse_ply(&data, &path)
        }
        .map_err(|err| err.context(&referenced))?;
        Ok((mesh, name))
    }

    /// A shape's parts as declared: its mesh in object space and what places and covers it.
    fn shape(&mut self, e: &Elem) -> Result<ShapeParts> {
        let p = self.plugin(e)?;
        let mut curves = None;
        let (mesh, accepted, label): (TriangleMesh, &[&str], String) = match p.ty.as_str() {
            "bsplinecurve" | "linearcurve" => {
                let basis = if p.ty == "bsplinecurve" { CurveBasis::BSpline } else { CurveBasis::Linear };
                let (c, file) = self.load_curve_file(&p, basis)?;
                curves = Some((c, basis));
                (TriangleMesh::default(), &["filename", "to_world"], format!(" {file}"))
            }
            "obj" | "ply" | "serialized" => {
                let (mut m, file) = self.load_mesh_file(&p, &p.ty)?;
                for n in m.normals.iter_mut().flatten() {
                    *n = n.normalize_or_zero();
                }
                if p.props.bool_or("face_normals", false)? {
                    m.normals = None;
                } else if m.normals.is_none() {
                    mesh::recompute_vertex_normals(&mut m);
                }
                let acc: &[&str] = match p.ty.as_str() {
                    "obj" => &["filename", "face_normals", "flip_normals", "flip_tex_coords", "to_world"],
                    "serialized" => &["filename", "shape_index", "face_normals", "flip_normals", "to_world"],
                    _ => &["filename", "face_normals", "flip_normals", "to_world"],
                };
                (m, acc, format!(" {file}"))
            }
            "rectangle" => (primitives::rectangle(), &["flip_normals", "to_world"], String::new()),
            "cube" => (primitives::cube(), &["flip_normals", "to_world"], String::new()),
            "disk" => (primitives::disk(), &["flip_normals", "to_world"], String::new()),
            // The unit sphere's mesh is made where it is needed (`finish_mesh`).
            "sphere" => (TriangleMesh::default(), &["center", "radius", "flip_normals", "to_world"], String::new()),
            "cylinder" => (primitives::cylinder(), &["p0", "p1", "radius", "flip_normals", "to_world"], String::new()),
            other => {
                return Err(unsupported_type(
                    e,
                    other,
                    &[
                        "obj",
                        "ply",
                        "serialized",
                        "rectangle",
                        "cube",
                        "sphere",
                        "disk",
                        "cylinder",
                        "bsplinecurve",
                        "linearcurve",
                        "shapegroup",
                        "instance",
                        "merge",
                    ],
                ))
            }
        };
        let mut to_world = p.props.transform("to_world")?.unwrap_or(DMat4::IDENTITY);
        if p.ty == "sphere" {
            let center = p.props.point("center")?.unwrap_or(DVec3::ZERO);
            let radius = p.props.float_or("radius", 1.0)?;
            if radius <= 0.0 {
                let l = &p.props.get("radius").unwrap().value_loc;
                return Err(LoadError::invalid(l, format!("sphere radius must be positive, found {radius}")));
            }
            to_world = to_world * DMat4::from_translation(center) * DMat4::from_scale(DVec3::splat(radius));
        }
        if p.ty == "cylinder" {
            // The unit cylinder (radius 1, z from 0 to 1) placed from p0 to p1.
            let p0 = p.props.point("p0")?.unwrap_or(DVec3::ZERO);
            let p1 = p.props.point("p1")?.unwrap_or(DVec3::Z);
            let radius = p.props.float_or("radius", 1.0)?;
            let axis = p1 - p0;
            if radius <= 0.0 || axis.length() == 0.0 {
                return Err(LoadError::invalid(&e.loc, "cylinder: radius must be positive and p0 ≠ p1"));
            }
            let (dir, len) = (axis / axis.length(), axis.length());
            // Mitsuba's frame around the axis (`Frame3f(d)`, Duff et al. 2017), which decides
            // where φ = 0, the texture's u = 0, lies.
            let (u, v) = coordinate_system(dir);
            let frame = DMat4::from_cols(u.extend(0.0), v.extend(0.0), dir.extend(0.0), p0.extend(1.0));
            to_world = to_world * frame * DMat4::from_scale(DVec3::new(radius, radius, len));
        }
        let flip = p.props.bool_or("flip_normals", false)?;
        let det = to_world.determinant();
        if !det.is_finite() || det.abs() < 1e-300 || !to_world.to_cols_array().iter().all(|x| x.is_finite()) {
            return Err(LoadError::invalid(&e.loc, format!("{}: to_world is not invertible", p.owner())));
        }

        let mut material = None;
        let mut emission = None;
        let (mut interior, mut exterior) = (None, None);
        /// What a nested object of a shape fills.
        enum Slot {
            Bsdf,
            Emitter,
            Medium,
        }
        let mut meter = None;
        let mut dark_emitter = false;
        for o in &p.objects {
            let slot = match o.tag.as_str() {
                "bsdf" => Slot::Bsdf,
                "emitter" => Slot::Emitter,
                "medium" => Slot::Medium,
                "sensor" if meter.is_none() => {
                    meter = Some(*o);
                    continue;
                }
                "sensor" => return Err(LoadError::invalid(&o.loc, "a shape can hold only one sensor")),
                "ref" => match self.resolve_ref(o)? {
                    Named::Bsdf(_) => Slot::Bsdf,
                    Named::Medium(_) => Slot::Medium,
                    _ => Slot::Emitter,
                },
                "texture" => return Err(texture_unsupported(o)),
                other => {
                    return Err(LoadError::unsupported(
                        &o.loc,
                        format!("<{other}> inside a shape is not supported (only bsdf, area emitter, medium and irradiancemeter)"),
                    ))
                }
            };
            match slot {
                Slot::Medium => {
                    let m = self.medium(o)?;
                    let side = match o.attr_value("name") {
                        Some("interior") => &mut interior,
                        Some("exterior") => &mut exterior,
                        _ => {
                            return Err(LoadError::invalid(
                                &o.loc,
                                "a shape's medium must be named \"interior\" or \"exterior\"",
                            ))
                        }
                    };
                    if side.replace(m).is_some() {
                        return Err(LoadError::invalid(
                            &o.loc,
                            "a shape can have only one interior and one exterior medium",
                        ));
                    }
                }
                Slot::Bsdf => {
                    let b = self.bsdf(o)?;
                    if material.is_some() {
                        return Err(LoadError::invalid(&o.loc, "a shape can have only one BSDF"));
                    }
                    material = Some(match b {
                        Bsdf::One(b) => MaterialDesc::one_sided(b),
                        Bsdf::Two(m) => m,
                    });
                }
                Slot::Emitter => {
                    let x = self.emitter(o)?;
                    if emission.is_some() || dark_emitter {
                        return Err(LoadError::invalid(&o.loc, "a shape can have only one emitter"));
                    }
                    match x {
                        Emitter::Area(r) => emission = Some(r),
                        Emitter::DirectionalArea => dark_emitter = true,
                        _ => {
                            return Err(LoadError::invalid(
                                &o.loc,
                                "only an \"area\" or \"directionalarea\" emitter can be attached to a shape",
                            ))
                        }
                    }
                }
            }
        }
        p.props.finish(accepted)?;
        // Mitsuba's default BSDF: one-sided diffuse with reflectance 0.5, except on emitters,
        // which Mitsuba makes black (diffuse with reflectance 0) so that lights do not reflect.
        let material = material.unwrap_or_else(|| {
            let reflectance = if emission.is_some() || dark_emitter { 0.0 } else { 0.5 };
            MaterialDesc::one_sided(BsdfDesc::Diffuse { reflectance: Texture::value(reflectance) })
        });
        let file = e.loc.file.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
        let name = format!("{file}:{} {}{label}", e.loc.line, p.ty);
        let media = if interior.is_some() || exterior.is_some() {
            MediumBoundary::Interface { inside: interior, outside: exterior }
        } else {
            MediumBoundary::None
        };
        // Mitsuba's hair runs along its frame's second axis: along its B-splines, across ∂p/∂u
        // elsewhere.
        let material = if curves.is_none() { hair_across_u(material) } else { material };
        let parts =
            ShapeParts { mesh, to_world, flip, sphere: p.ty == "sphere", name, material, emission, media, curves };
        if let Some(o) = meter {
            let sensor = self.plugin(o)?;
            if sensor.ty != "irradiancemeter" {
                return Err(LoadError::invalid(
                    &o.loc,
                    format!("a shape can hold an \"irradiancemeter\" sensor only, not \"{}\"", sensor.ty),
                ));
            }
            let measured = self.meter(&sensor, Some(meter_surface(&parts, e)?))?;
            self.meters.push(measured);
        }
        Ok(parts)
    }

    /// A shape as a world-space mesh.
    fn mesh_shape(&mut self, e: &Elem) -> Result<ShapeDesc> {
        let parts = self.shape(e)?;
        finish_mesh(parts, e)
    }

    /// A `bsplinecurve` or `linearcurve` (Mitsuba 3's round curves, Embree's): its control
    /// points placed by `to_world`, its radii as given (Mitsuba does not transform them); u
    /// runs from 0 to 1 along each curve. Curves neither emit nor bound media here.
    fn curve_shape(&mut self, e: &Elem) -> Result<()> {
        let parts = self.shape(e)?;
        if parts.emission.is_some() || parts.media != MediumBoundary::None {
            return Err(LoadError::unsupported(&e.loc, "curves that emit or bound media are not supported"));
        }
        let (curves, basis) = parts.curves.expect("a curve shape");
        let (mut segments, mut joined) = (Vec::new(), Vec::new());
        for c in curves {
            let placed: Vec<(Vec3, f32)> =
                c.iter().map(|&(p, r)| (parts.to_world.transform_point3(p).as_vec3(), r)).collect();
            let spans = if basis == CurveBasis::BSpline { placed.len() - 3 } else { placed.len() - 1 };
            for j in 0..spans {
                let u = [j as f32 / spans as f32, (j + 1) as f32 / spans as f32];
                segments.push(match basis {
                    // Embree's B-splines end open (Mitsuba 3.9.1: no hit beyond a curve's last
                    // point, and none along its axis from there).
                    CurveBasis::BSpline => {
                        let w: [(Vec3, f32); 4] = std::array::from_fn(|k| placed[j + k]);
                        CurveSegment {
                            caps: [j > 0, j + 1 < spans],
                            ..CurveSegment::bspline(w.map(|q| q.0), w.map(|q| q.1), u)
                        }
                    }
                    // Its linear curves end in the spheres of their last points.
                    CurveBasis::Linear => {
                        let ((a, ra), (b, rb)) = (placed[j], placed[j + 1]);
                        CurveSegment::linear(a, b, ra, rb, u)
                    }
                });
                joined.push(j > 0);
            }
        }
        self.curves.push(CurvesDesc { name: parts.name, segments, joined, material: parts.material });
        Ok(())
    }

    /// A sphere at the top level: one that emits is a world-space mesh; the others are placed
    /// together at the end (`spheres::place`).
    fn world_sphere(&mut self, e: &Elem, shapes: &mut Vec<ShapeDesc>) -> Result<()> {
        let parts = self.shape(e)?;
        if parts.emission.is_some() {
            shapes.push(finish_mesh(parts, e)?);
            return Ok(());
        }
        let ShapeParts { to_world, flip, name, material, media, .. } = parts;
        self.spheres.push(spheres::Sphere { name, to_world, flip, surface: InstanceSurface { material, media } });
        Ok(())
    }

    /// A medium (Mitsuba's `homogeneous` or `heterogeneous`) or a `<ref>` to one. σ_t =
    /// `sigma_t`·`scale`, σ_s = `albedo`·σ_t, σ_a = σ_t − σ_s, where a heterogeneous medium's
    /// `sigma_t` and `albedo` may be `gridvolume`s and its extent is its `sigma_t` grid's; the
    /// phase function is `isotropic` (the default), `hg` or `rayleigh`.
    fn medium(&mut self, e: &Elem) -> Result<Medium> {
        if e.tag == "ref" {
            return match self.resolve_ref(e)? {
                Named::Medium(m) => Ok(m),
                _ => Err(LoadError::invalid(&e.loc, "this <ref> does not name a medium")),
            };
        }
        let p = self.plugin(e)?;
        let heterogeneous = match p.ty.as_str() {
            "homogeneous" => false,
            "heterogeneous" => true,
            other => return Err(unsupported_type(e, other, &["homogeneous", "heterogeneous"])),
        };
        let mut phase = Phase::default();
        let (mut albedo, mut sigma_t) = (None, None);
        for o in &p.objects {
            match (o.tag.as_str(), o.attr_value("name")) {
                ("phase", _) => phase = self.phase(o)?,
                ("volume", Some("albedo")) => albedo = Some((self.volume(o)?, &o.loc)),
                ("volume", Some("sigma_t")) => sigma_t = Some((self.volume(o)?, &o.loc)),
                _ => return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner()))),
            }
        }
        if !heterogeneous {
            if let Some((Volume::Grid(_), loc)) = albedo.as_ref().or(sigma_t.as_ref()) {
                return Err(LoadError::invalid(
                    loc,
                    "a homogeneous medium takes constant values: a gridvolume needs a heterogeneous medium",
                ));
            }
        }
        let albedo = match albedo {
            Some((v, _)) => v,
            None => Volume::Constant(self.color_value(&p, "albedo", false, 0.75)?),
        };
        let sigma_t = match sigma_t {
            Some((v, _)) => v,
            None => Volume::Constant(self.ior_color(&p, "sigma_t", 1.0)?),
        };
        let scale = p.props.float_or("scale", 1.0)?;
        if !(scale.is_finite() && scale >= 0.0) {
            let loc = &p.props.get("scale").expect("given").value_loc;
            return Err(LoadError::invalid(loc, format!("scale must be non-negative and finite, found {scale}")));
        }
        if !p.props.bool_or("sample_emitters", true)? {
            self.warnings.push(format!(
                "{}: sample_emitters = false is ignored: lightpath samples emitters from every medium (same expectation)",
                e.loc
            ));
        }
        let mut accepted = vec!["albedo", "sigma_t", "scale", "sample_emitters"];
        if heterogeneous {
            // Spectral extinction is always on in RGB; the majorant's resolution only changes
            // how tracking is sampled, not what it estimates (lightpath's majorant is global).
            p.props.bool_or("has_spectral_extinction", true)?;
            p.props.float_or("majorant_resolution_factor", 0.0)?;
            p.props.float_or("majorant_factor", 1.0)?;
            accepted.extend(["has_spectral_extinction", "majorant_resolution_factor", "majorant_factor"]);
        }
        p.props.finish(&accepted)?;
        let scale = scale as f32;
        let density = match (sigma_t, albedo) {
            (Volume::Constant(sigma_t), Volume::Constant(albedo)) => {
                let (sigma_t, sigma_s) = (sigma_t * scale, sigma_t * scale * albedo);
                Medium::homogeneous((sigma_t - sigma_s).map(|c| c.max(0.0)), sigma_s, phase)
            }
            (Volume::Grid(extinction), Volume::Constant(albedo)) => Medium {
                density: Some(Arc::new(self.density(e, Density::Scaled(extinction))?)),
                ..Medium::homogeneous((Rgb::WHITE - albedo).map(|c| c.max(0.0)) * scale, albedo * scale, phase)
            },
            (Volume::Grid(extinction), Volume::Grid(albedo)) => Medium {
                density: Some(Arc::new(self.density(e, Density::Albedo { extinction, albedo })?)),
                ..Medium::homogeneous(Rgb::splat(scale), Rgb::splat(scale), phase)
            },
            (Volume::Constant(_), Volume::Grid(_)) => return Err(LoadError::unsupported(
                &e.loc,
                "a heterogeneous medium with a constant sigma_t and an albedo grid (its extent is its sigma_t grid's)",
            )),
        };
        self.register(e, Named::Medium(density.clone()))?;
        Ok(density)
    }

    /// The density of the medium `e`, its grids checked.
    fn density(&self, e: &Elem, density: Density) -> Result<GridDensity> {
        GridDensity::new(density).map_err(|m| LoadError::invalid(&e.loc, format!("heterogeneous medium: {m}")))
    }

    /// A phase function: `isotropic`, `hg` (`g`, default 0.8), `rayleigh`, `tabphase` (`values`,
    /// a string of numbers over the scattering cosine from −1 to 1) or `blendphase` (two nested
    /// phase functions in document order, as Mitsuba 3.9 takes them, and a constant `weight`,
    /// default 0.5, clamped to [0, 1] as Mitsuba does).
    fn phase(&mut self, e: &Elem) -> Result<Phase> {
        let p = self.plugin(e)?;
        if p.ty == "blendphase" {
            let mut nested = Vec::new();
            for o in &p.objects {
                match o.tag.as_str() {
                    "phase" => nested.push(self.phase(o)?),
                    "volume" | "texture" if o.attr_value("name") == Some("weight") => {
                        return Err(LoadError::unsupported(
                            &o.loc,
                            format!("a spatially varying weight in {} (give a float)", p.owner()),
                        ))
                    }
                    _ => {
                        return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner())))
                    }
                }
            }
            let Ok([first, second]) = <[Phase; 2]>::try_from(nested) else {
                return Err(LoadError::invalid(
                    &e.loc,
                    format!("{} needs exactly two nested phase functions", p.owner()),
                ));
            };
            let weight = p.props.float_or("weight", 0.5)?;
            if !weight.is_finite() {
                let loc = &p.props.get("weight").expect("given").value_loc;
                return Err(LoadError::invalid(loc, format!("weight must be finite, found {weight}")));
            }
            p.props.finish(&["weight"])?;
            let weight = weight.clamp(0.0, 1.0) as f32;
            return Ok(Phase::Blend(Arc::new(BlendPhase { weight, first, second })));
        }
        if let Some(o) = p.objects.first() {
            return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner())));
        }
        let phase = match p.ty.as_str() {
            "tabphase" => {
                let Some((text, prop)) = p.props.string("values")? else {
                    return Err(LoadError::invalid(&e.loc, format!("{} needs \"values\"", p.owner())));
                };
                let values = text
                    .split([' ', ','])
                    .filter(|v| !v.is_empty())
                    .map(|v| {
                        v.parse::<f32>().map_err(|_| {
                            LoadError::invalid(&prop.value_loc, format!("could not parse \"{v}\" as a number"))
                        })
                    })
                    .collect::<Result<Vec<f32>>>()?;
                let table = TabulatedPhase::new(&values).map_err(|m| LoadError::invalid(&prop.value_loc, m))?;
                Phase::Tabulated(Arc::new(table))
            }
            "isotropic" => Phase::HenyeyGreenstein { g: 0.0 },
            "rayleigh" => Phase::Rayleigh,
            "hg" => {
                let g = p.props.float_or("g", 0.8)?;
                if !(g > -1.0 && g < 1.0) {
                    let loc = &p.props.get("g").expect("given").value_loc;
                    return Err(LoadError::invalid(loc, format!("g must lie in (−1, 1), found {g}")));
                }
                Phase::HenyeyGreenstein { g: g as f32 }
            }
            other => {
                return Err(unsupported_type(e, other, &["isotropic", "hg", "rayleigh", "tabphase", "blendphase"]))
            }
        };
        p.props.finish(&["g", "values"])?;
        Ok(phase)
    }

    /// A volume: Mitsuba's `constvolume` (one colour everywhere: `value`, default 0.75) or
    /// `gridvolume` (a `.vol` file's grid over the unit cube that `to_world` places, or over
    /// the file's own box in that space with `use_grid_bbox`; `filter_type` `trilinear` or
    /// `nearest`; `wrap_mode` `clamp`, `repeat` or `mirror`; three-channel values used as stored, as in Mitsuba's
    /// RGB variants). A grid's `max_value` (a bound for Mitsuba's majorant) is accepted and the
    /// true maximum used.
    fn volume(&mut self, e: &Elem) -> Result<Volume> {
        let p = self.plugin(e)?;
        if let Some(o) = p.objects.first() {
            return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner())));
        }
        match p.ty.as_str() {
            "constvolume" => {
                let v = self.color_value(&p, "value", false, 0.75)?;
                p.props.finish(&["value"])?;
                Ok(Volume::Constant(v))
            }
            "gridvolume" => {
                let Some((name, prop)) = p.props.string("filename")? else {
                    return Err(LoadError::invalid(&e.loc, format!("{} needs a \"filename\" parameter", p.owner())));
                };
                let filter = match p.props.string("filter_type")? {
                    None | Some(("trilinear", _)) => GridFilter::Trilinear,
                    Some(("nearest", _)) => GridFilter::Nearest,
                    Some((other, prop)) => {
                        return Err(LoadError::invalid(
                            &prop.value_loc,
                            format!("invalid filter_type \"{other}\" (expected trilinear or nearest)"),
                        ))
                    }
                };
                // Mirroring reflects an edge sample onto itself within the cube: clamping.
                let border = match p.props.string("wrap_mode")? {
                    None | Some(("clamp" | "mirror", _)) => GridBorder::Clamp,
                    Some(("repeat", _)) => GridBorder::Repeat,
                    Some((other, prop)) => {
                        return Err(LoadError::invalid(
                            &prop.value_loc,
                            format!("invalid wrap_mode \"{other}\" (expected clamp, repeat or mirror)"),
                        ))
                    }
                };
                // RGB values are used as stored either way; acceleration and the majorant's
                // bound change nothing lightpath computes.
                p.props.bool_or("raw", false)?;
                p.props.bool_or("accel", true)?;
                p.props.float_or("max_value", 0.0)?;
                let use_grid_bbox = p.props.bool_or("use_grid_bbox", false)?;
                let mut to_world = p.props.transform("to_world")?.unwrap_or(DMat4::IDENTITY);
                p.props.finish(&[
                    "filename",
                    "filter_type",
                    "wrap_mode",
                    "raw",
                    "accel",
                    "max_value",
                    "use_grid_bbox",
                    "to_world",
                ])?;
                let dirs = self.dirs(e);
                let path = resolve_path(name, &dirs, &self.paths).ok_or_else(|| {
                    LoadError::new(
                        ErrorKind::Io,
                        Some(prop.value_loc.clone()),
                        format!("volume file \"{name}\" not found"),
                    )
                })?;
                let file = crate::volume::read_vol(&path, &prop.value_loc)?;
                if use_grid_bbox {
                    let (lo, hi) = (file.bbox.0.as_dvec3(), file.bbox.1.as_dvec3());
                    to_world = to_world * DMat4::from_translation(lo) * DMat4::from_scale(hi - lo);
                }
                let grid = VolumeGrid::new(file.res, file.channels, file.data, to_world.as_mat4(), filter, border)
                    .map_err(|m| {
                        LoadError::invalid(&prop.value_loc, format!("grid volume \"{}\": {m}", path.display()))
                    })?;
                Ok(Volume::Grid(grid))
            }
            other => Err(unsupported_type(e, other, &["constvolume", "gridvolume"])),
        }
    }

    /// Mitsuba's `shapegroup`: shapes that are not rendered themselves but placed by
    /// `instance`s. The group's meshes are stored once, in its object space, however many
    /// instances place it (a two-level BVH); emitters are not allowed in groups, as in Mitsuba.
    fn shapegroup(&mut self, e: &Elem) -> Result<()> {
        let p = self.plugin(e)?;
        p.props.finish(&[])?;
        if e.attr("id").is_none() {
            return Err(LoadError::invalid(&e.loc, "a shapegroup needs an id for instances to refer to"));
        }
        let mut members = Vec::new();
        for o in &p.objects {
            if o.tag != "shape"
                || matches!(o.attr_value("type"), Some("shapegroup" | "instance" | "bsplinecurve" | "linearcurve"))
            {
                return Err(LoadError::invalid(
                    &o.loc,
                    format!("a shapegroup can only hold plain shapes, not <{}>", o.tag),
                ));
            }
            let s = self.mesh_shape(o)?;
            if s.emission.is_some() {
                return Err(LoadError::unsupported(
                    &o.loc,
                    "emitters inside a shapegroup are not supported (as in Mitsuba)",
                ));
            }
            members.push(s);
        }
        self.groups.push(ShapeGroupDesc { name: format!("{} shapegroup", short_location(&e.loc)), shapes: members });
        self.register(e, Named::ShapeGroup(self.groups.len() as u32 - 1))
    }

    /// Mitsuba's `merge` (3.6): its child shapes, which Mitsuba merges into fewer meshes for
    /// speed without changing the image, so each is loaded as a shape of its own.
    fn merge(&mut self, e: &Elem, shapes: &mut Vec<ShapeDesc>) -> Result<()> {
        let p = self.plugin(e)?;
        p.props.finish(&[])?;
        for o in &p.objects {
            match (o.tag.as_str(), o.attr_value("type")) {
                ("shape", Some("sphere")) => self.world_sphere(o, shapes)?,
                ("shape", Some("bsplinecurve" | "linearcurve")) => self.curve_shape(o)?,
                ("shape", Some(t)) if !matches!(t, "shapegroup" | "instance" | "merge") => {
                    shapes.push(self.mesh_shape(o)?)
                }
                _ => {
                    return Err(LoadError::invalid(
                        &o.loc,
                        format!("a merge can only hold plain shapes, not <{}>", o.tag),
                    ))
                }
            }
        }
        Ok(())
    }

    /// Mitsuba's `instance`: a referenced shapegroup under the instance's `to_world`.
    fn instance(&mut self, e: &Elem) -> Result<()> {
        let p = self.plugin(e)?;
        let to_world = p.props.transform("to_world")?.unwrap_or(DMat4::IDENTITY);
        p.props.finish(&["to_world"])?;
        let det = to_world.determinant();
        if !det.is_finite() || det.abs() < 1e-300 {
            return Err(LoadError::invalid(&e.loc, "instance: to_world is not invertible"));
        }
        let [group] = p.objects.as_slice() else {
            return Err(LoadError::invalid(&e.loc, "an instance needs exactly one <ref> to a shapegroup"));
        };
        let group = match (group.tag.as_str(), self.resolve_ref(group)) {
            ("ref", Ok(Named::ShapeGroup(g))) => g,
            ("ref", Err(err)) => return Err(err),
            _ => return Err(LoadError::invalid(&group.loc, "an instance needs a <ref> to a shapegroup")),
        };
        let name = short_location(&e.loc);
        self.instances.push(InstanceDesc { name, group, to_world: to_world.as_mat4(), surface: None, motion: None });
        Ok(())
    }

    fn integrator(&mut self, e: &Elem) -> Result<IntegratorDesc> {
        let p = self.plugin(e)?;
        match p.ty.as_str() {
            // Volumetric path tracing is path tracing with media, and with masks as index-
            // matched boundaries; the same parameters and defaults. `volpathmis`'s spectral MIS
            // is what lightpath's free flights do anyway.
            "path" | "volpath" | "volpathmis" => self.path_family(&p, e, -1, Strategy::Mis, &[]),
            // The differentiable integrators of `mitsuba.ad` render their primal image with the
            // estimator of the path tracer they differentiate, and default to 6 segments. Their
            // other parameters only steer gradients. `prb_basic` has no emitter sampling.
            "prb" | "prb_projective" | "prbvolpath" => self.path_family(&p, e, 6, Strategy::Mis, AD_PARAMETERS),
            "prb_basic" => self.path_family(&p, e, 6, Strategy::BsdfOnly, AD_PARAMETERS),
            // The distance to the first surface; the path tracer's parameters are accepted and
            // play no part.
            "depth" => {
                let d = self.path_family(&p, e, -1, Strategy::Mis, &[])?;
                Ok(IntegratorDesc { estimate: Estimate::Depth, ..d })
            }
            "direct_projective" => {
                // Fixed at direct lighting whatever max_depth and rr_depth say.
                let d = self.path_family(&p, e, 6, Strategy::Mis, AD_PARAMETERS)?;
                Ok(IntegratorDesc { max_depth: Some(2), rr_depth: u32::MAX, ..d })
            }
            "aov" => {
                // The image channels are the nested integrator's; the AOV layers it adds are not
                // rendered.
                let aovs = p.props.string("aovs")?.map_or("", |(s, _)| s).to_string();
                p.props.finish(&["aovs"])?;
                self.warnings
                    .push(format!("{}: integrator \"aov\" renders its image without the AOVs \"{aovs}\"", e.loc));
                self.nested_integrator(&p, e)
            }
            "moment" => {
                p.props.finish(&[])?;
                self.nested_integrator(&p, e)
            }
            "direct" => {
                // One-bounce lighting with emitter and BSDF samples combined by MIS: the same
                // expectation as the path tracer cut at two segments. The sample counts only
                // change the variance; lightpath takes one of each per camera sample.
                for n in ["emitter_samples", "bsdf_samples", "shading_samples"] {
                    if let Some(v) = p.props.int(n)? {
                        if v < 0 {
                            let loc = p.props.get(n).map(|x| x.value_loc.clone()).unwrap_or_else(|| e.loc.clone());
                            return Err(LoadError::invalid(&loc, format!("{n} must be ≥ 0, found {v}")));
                        }
                    }
                }
                let hide = p.props.bool_or("hide_emitters", false)?;
                p.props.finish(&["emitter_samples", "bsdf_samples", "shading_samples", "hide_emitters"])?;
                Ok(IntegratorDesc {
                    max_depth: Some(2),
                    rr_depth: u32::MAX,
                    strategy: Strategy::Mis,
                    hide_emitters: hide,
                    ..Default::default()
                })
            }
            "ptracer" => {
                // Light tracing estimates the same image as path tracing; render it that way.
                let max_depth = p.props.int("max_depth")?.unwrap_or(-1);
                let rr_depth = p.props.int("rr_depth")?.unwrap_or(5).max(1);
                let hide = p.props.bool_or("hide_emitters", false)?;
                let _ = p.props.int("samples_per_pass")?;
                p.props.finish(&["max_depth", "rr_depth", "hide_emitters", "samples_per_pass"])?;
                self.warnings.push(format!(
                    "{}: integrator \"ptracer\" is rendered with the path tracer (same expectation)",
                    e.loc
                ));
                self.ptracer = Some(e.loc.clone());
                Ok(IntegratorDesc {
                    max_depth: u32::try_from(max_depth).ok(),
                    rr_depth: rr_depth.min(u32::MAX as i64) as u32,
                    strategy: Strategy::Mis,
                    hide_emitters: hide,
                    ..Default::default()
                })
            }
            other => Err(unsupported_type(
                e,
                other,
                &[
                    "path",
                    "volpath",
                    "volpathmis",
                    "direct",
                    "ptracer",
                    "moment",
                    "aov",
                    "prb",
                    "prb_basic",
                    "prb_projective",
                    "prbvolpath",
                    "direct_projective",
                    "depth",
                ],
            )),
        }
    }

    /// A path tracer with Mitsuba's parameters: `max_depth` (default `default_depth`, -1
    /// unbounded), `rr_depth` (default 5) and `hide_emitters`; `samples_per_pass`,
    /// `block_size` and `timeout` (every sampling integrator's) change how the work is split
    /// or cut short, not the estimate. The volumetric ones keep the scene's media.
    fn path_family(
        &mut self,
        p: &Plugin<'_>,
        e: &Elem,
        default_depth: i64,
        strategy: Strategy,
        ignored: &[&str],
    ) -> Result<IntegratorDesc> {
        if let Some(o) = p.objects.first() {
            return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner())));
        }
        let max_depth = p.props.int("max_depth")?.unwrap_or(default_depth);
        let rr_depth = p.props.int("rr_depth")?.unwrap_or(5);
        let hide = p.props.bool_or("hide_emitters", false)?;
        let _ = p.props.int("samples_per_pass")?;
        let _ = p.props.int("block_size")?;
        if let Some(t) = p.props.float("timeout")? {
            self.warnings.push(format!(
                "{}: integrator timeout of {t} s is not applied (lightpath's --time sets a budget)",
                e.loc
            ));
        }
        for n in ignored {
            let _ = p.props.get(n);
        }
        let mut known = vec!["max_depth", "rr_depth", "hide_emitters", "samples_per_pass", "block_size", "timeout"];
        known.extend_from_slice(ignored);
        p.props.finish(&known)?;
        let loc_of = |n: &str| p.props.get(n).map(|x| x.value_loc.clone()).unwrap_or_else(|| e.loc.clone());
        if max_depth < -1 || max_depth > u32::MAX as i64 {
            return Err(LoadError::invalid(
                &loc_of("max_depth"),
                format!("max_depth must be -1 (unbounded) or ≥ 0, found {max_depth}"),
            ));
        }
        if rr_depth <= 0 || rr_depth > u32::MAX as i64 {
            return Err(LoadError::invalid(&loc_of("rr_depth"), format!("rr_depth must be > 0, found {rr_depth}")));
        }
        Ok(IntegratorDesc {
            max_depth: u32::try_from(max_depth).ok(),
            rr_depth: rr_depth as u32,
            strategy,
            hide_emitters: hide,
            volumetric: p.ty.starts_with("vol") || p.ty == "prbvolpath",
            ..Default::default()
        })
    }

    /// The one integrator nested in `moment` or `aov`, which renders the image.
    fn nested_integrator(&mut self, p: &Plugin<'_>, e: &Elem) -> Result<IntegratorDesc> {
        let inner: Vec<&&Elem> = p.objects.iter().filter(|o| o.tag == "integrator").collect();
        if let Some(o) = p.objects.iter().find(|o| o.tag != "integrator") {
            return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner())));
        }
        if inner.len() != 1 {
            return Err(LoadError::invalid(
                &e.loc,
                format!("{} needs exactly one nested integrator, found {}", p.ty, inner.len()),
            ));
        }
        self.integrator(inner[0])
    }

    fn rfilter(&mut self, e: &Elem) -> Result<FilterDesc> {
        let p = self.plugin(e)?;
        if let Some(o) = p.objects.first() {
            return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner())));
        }
        let profile = match p.ty.as_str() {
            "box" => {
                p.props.finish(&[])?;
                return Ok(FilterDesc::Box);
            }
            "tent" => {
                let radius = p.props.float_or("radius", 1.0)?;
                p.props.finish(&["radius"])?;
                FilterProfile::Tent { radius: radius as f32 }
            }
            "gaussian" => {
                let stddev = p.props.float_or("stddev", 0.5)?;
                p.props.finish(&["stddev"])?;
                FilterProfile::Gaussian { stddev: stddev as f32, radius: 4.0 * stddev as f32 }
            }
            "mitchell" => {
                let (b, c) = (p.props.float_or("B", 1.0 / 3.0)?, p.props.float_or("C", 1.0 / 3.0)?);
                p.props.finish(&["B", "C"])?;
                FilterProfile::Mitchell { b: b as f32, c: c as f32, radius: 2.0 }
            }
            "catmullrom" => {
                p.props.finish(&[])?;
                FilterProfile::Mitchell { b: 0.0, c: 0.5, radius: 2.0 }
            }
            "lanczos" => {
                let lobes = p.props.int("lobes")?.unwrap_or(3);
                p.props.finish(&["lobes"])?;
                FilterProfile::Lanczos { radius: lobes as f32, tau: lobes as f32 }
            }
            other => {
                return Err(unsupported_type(
                    e,
                    other,
                    &["box", "tent", "gaussian", "mitchell", "catmullrom", "lanczos"],
                ))
            }
        };
        // The profile's own rules (positive radius and σ, at most `film::MAX_RADIUS`), located.
        profile.check().map_err(|m| LoadError::invalid(&e.loc, format!("{}: {m}", p.owner())))?;
        // Mitsuba's film places samples inside the image only and normalises by the weights
        // that landed there: the filter is clipped at the border.
        Ok(FilterDesc::Separable { x: profile, y: profile, clip_to_image: true })
    }

    fn film(&mut self, e: &Elem) -> Result<FilmDesc> {
        let p = self.plugin(e)?;
        if p.ty != "hdrfilm" {
            return Err(unsupported_type(e, &p.ty, &["hdrfilm"]));
        }
        let width = p.props.uint("width", 768)?;
        let height = p.props.uint("height", 576)?;
        let loc_of = |n: &str| p.props.get(n).map(|x| x.value_loc.clone()).unwrap_or_else(|| e.loc.clone());
        if width == 0 || height == 0 {
            return Err(LoadError::invalid(&e.loc, format!("film size must be positive, found {width}×{height}")));
        }
        // A crop window renders the part of the film it covers, as Mitsuba does.
        let (cx, cy) = (p.props.uint("crop_offset_x", 0)?, p.props.uint("crop_offset_y", 0)?);
        let (cw, ch) = (p.props.uint("crop_width", width)?, p.props.uint("crop_height", height)?);
        for (name, offset, size, full) in [("crop_width", cx, cw, width), ("crop_height", cy, ch, height)] {
            if size == 0 || offset as u64 + size as u64 > full as u64 {
                return Err(LoadError::invalid(
                    &loc_of(name),
                    format!(
                        "crop window of {cw}×{ch} pixels from ({cx}, {cy}) does not fit in the {width}×{height} film"
                    ),
                ));
            }
        }
        let crop = (cx != 0 || cy != 0 || cw != width || ch != height).then_some(CropWindow {
            full_width: width,
            full_height: height,
            x: cx,
            y: cy,
        });
        // Mitsuba then also samples the band of one filter radius around the image, so border
        // pixels get the whole filter, as in pbrt.
        let sample_border = p.props.bool_or("sample_border", false)?;
        // Output encoding only: does not change the estimate.
        for n in ["file_format", "pixel_format", "component_format"] {
            p.props.string(n)?;
        }
        let mut filter = None;
        for o in &p.objects {
            if o.tag != "rfilter" {
                return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner())));
            }
            if filter.is_some() {
                return Err(LoadError::invalid(&o.loc, "a film can have only one rfilter"));
            }
            filter = Some(self.rfilter(o)?);
        }
        p.props.finish(&[
            "width",
            "height",
            "crop_offset_x",
            "crop_offset_y",
            "crop_width",
            "crop_height",
            "sample_border",
            "file_format",
            "pixel_format",
            "component_format",
        ])?;
        // Mitsuba's default reconstruction filter is a Gaussian with σ = 0.5.
        let filter = match filter.unwrap_or(FilterDesc::MITSUBA_DEFAULT) {
            FilterDesc::Separable { x, y, .. } => FilterDesc::Separable { x, y, clip_to_image: !sample_border },
            FilterDesc::Box => FilterDesc::Box,
        };
        Ok(FilmDesc { width: cw, height: ch, filter, imaging_ratio: 1.0, white_balance: None, crop })
    }

    /// Mitsuba's samplers. `independent`; `stratified`, its sample count rounded up to a
    /// square as Mitsuba does; `ldsampler` (a per-pixel (0, 2)-sequence padded by permutation)
    /// as lightpath's `sobol`, the same construction with Owen instead of random-digit
    /// scrambling, its count rounded up to a square power of two as Mitsuba does; `multijitter`
    /// and `orthogonal` by the stratified sampler, with a warning. lightpath's own `sobol` and
    /// `zsobol` are read too.
    fn sampler(&mut self, e: &Elem) -> Result<SamplerDesc> {
        const TYPES: &[&str] =
            &["independent", "stratified", "multijitter", "orthogonal", "ldsampler", "sobol", "zsobol"];
        let p = self.plugin(e)?;
        if !TYPES.contains(&p.ty.as_str()) {
            return Err(unsupported_type(e, &p.ty, TYPES));
        }
        if let Some(o) = p.objects.first() {
            return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner())));
        }
        let spp = p.props.uint("sample_count", 4)?;
        let seed = p.props.int("seed")?.unwrap_or(0);
        let jittered = matches!(p.ty.as_str(), "stratified" | "multijitter" | "orthogonal");
        let jitter = if jittered { p.props.bool_or("jitter", true)? } else { true };
        if p.ty == "orthogonal" {
            p.props.int("strength")?; // the orthogonal array's: the stratified sampler has none
        }
        let accepted: &[&str] = match p.ty.as_str() {
            "orthogonal" => &["sample_count", "seed", "jitter", "strength"],
            _ if jittered => &["sample_count", "seed", "jitter"],
            _ => &["sample_count", "seed"],
        };
        p.props.finish(accepted)?;
        let count_loc = || p.props.get("sample_count").map_or(e.loc.clone(), |c| c.value_loc.clone());
        if spp == 0 || spp > MAX_SPP {
            return Err(LoadError::invalid(&count_loc(), format!("sample_count must be between 1 and {MAX_SPP}")));
        }
        if seed < 0 {
            return Err(LoadError::invalid(&p.props.get("seed").unwrap().value_loc, "seed must be non-negative"));
        }
        let square = |side: u64| side * side;
        let (kind, rendered_spp) = match p.ty.as_str() {
            "independent" => (SamplerKind::Independent, spp as u64),
            "stratified" => {
                let side = spp.isqrt() as u64;
                (SamplerKind::Stratified { jitter }, square(if square(side) < spp as u64 { side + 1 } else { side }))
            }
            "ldsampler" => {
                let mut side = 2u64;
                while square(side) < spp as u64 {
                    side = (side + 1).next_power_of_two();
                }
                (SamplerKind::Sobol, square(side))
            }
            "sobol" => (SamplerKind::Sobol, spp as u64),
            "zsobol" => (SamplerKind::ZSobol, spp as u64),
            other => {
                self.warnings.push(format!(
                    "{}: sampler \"{other}\" is rendered by the stratified sampler (one jittered sample per \
                     stratum, without {other}'s stratified 1D projections)",
                    e.loc
                ));
                (SamplerKind::Stratified { jitter }, spp as u64)
            }
        };
        if rendered_spp != spp as u64 {
            if rendered_spp > MAX_SPP as u64 {
                return Err(LoadError::invalid(&count_loc(), format!("sample_count must be at most {MAX_SPP}")));
            }
            self.warnings.push(format!(
                "{}: {} sample_count {spp} is rounded up to {rendered_spp}, as Mitsuba does",
                count_loc(),
                p.ty
            ));
        }
        Ok(SamplerDesc { kind, spp: rendered_spp as u32, seed: seed as u64 })
    }

    fn sensor(&mut self, e: &Elem) -> Result<(CameraDesc, FilmDesc, SamplerDesc)> {
        let p = self.plugin(e)?;
        let (thin, ortho) = match p.ty.as_str() {
            "perspective" => (false, false),
            "thinlens" => (true, false),
            "orthographic" => (false, true),
            "radiancemeter" | "distant" => return self.meter(&p, None),
            "batch" => return self.batch(&p),
            "irradiancemeter" => {
                return Err(LoadError::invalid(
                    &e.loc,
                    "an irradiancemeter must be nested in a shape, whose surface it measures",
                ))
            }
            other => return Err(unsupported_type(e, other, SENSOR_TYPES)),
        };
        let SensorObjects { film, sampler, medium, .. } = self.sensor_objects(&p)?;
        let loc_of = |n: &str| p.props.get(n).map(|x| x.value_loc.clone()).unwrap_or_else(|| e.loc.clone());

        if ortho && (p.props.has("fov") || p.props.has("focal_length") || p.props.has("fov_axis")) {
            let n = ["fov", "focal_length", "fov_axis"].into_iter().find(|n| p.props.has(n)).unwrap_or("fov");
            return Err(LoadError::invalid(
                &loc_of(n),
                format!("an orthographic sensor has no {n}: its to_world scale sets the view's extent"),
            ));
        }
        let (fov, axis) = field_of_view(&p)?;
        let near = p.props.float_or("near_clip", 1e-2)?;
        let far = p.props.float_or("far_clip", 1e4)?;
        if near <= 0.0 {
            return Err(LoadError::invalid(&loc_of("near_clip"), "near_clip must be greater than zero"));
        }
        if near >= far {
            return Err(LoadError::invalid(&loc_of("far_clip"), "near_clip must be smaller than far_clip"));
        }
        let focus = p.props.float_or("focus_distance", far)?;
        let aperture = if thin {
            match p.props.float("aperture_radius")? {
                Some(a) if a >= 0.0 => a,
                Some(a) => {
                    return Err(LoadError::invalid(
                        &loc_of("aperture_radius"),
                        format!("aperture_radius must be ≥ 0, found {a}"),
                    ))
                }
                None => return Err(LoadError::invalid(&e.loc, "thinlens needs an \"aperture_radius\" parameter")),
            }
        } else {
            0.0
        };
        if thin && focus <= 0.0 {
            return Err(LoadError::invalid(&loc_of("focus_distance"), "focus_distance must be positive"));
        }
        // Only Mitsuba's perspective sensor has a principal point.
        let mut principal = [0.0f32; 2];
        for (k, n) in ["principal_point_offset_x", "principal_point_offset_y"].into_iter().enumerate() {
            let v = p.props.float_or(n, 0.0)?;
            if v != 0.0 && p.ty != "perspective" {
                return Err(LoadError::invalid(&loc_of(n), format!("{n}: a {} sensor has no principal point", p.ty)));
            }
            if !v.is_finite() {
                return Err(LoadError::invalid(&loc_of(n), format!("{n} must be finite, found {v}")));
            }
            principal[k] = v as f32;
        }
        // Shutter times only matter for motion blur, which lightpath has none of.
        p.props.float("shutter_open")?;
        p.props.float("shutter_close")?;
        let to_world = p.props.transform("to_world")?.unwrap_or(DMat4::IDENTITY);
        let cols = [to_world.x_axis.truncate(), to_world.y_axis.truncate(), to_world.z_axis.truncate()];
        // An orthographic sensor's to_world scale is its extent; a perspective one must be rigid
        // (its clip distances and lens are measured in camera space).
        if !ortho && cols.iter().any(|c| (c.length() - 1.0).abs() > 1e-3) || !to_world.w_axis.is_finite() {
            return Err(LoadError::invalid(
                &loc_of("to_world"),
                "the camera's to_world must be a rigid transform (no scale)",
            ));
        }
        if ortho && to_world.determinant().abs() < 1e-12 {
            return Err(LoadError::invalid(&loc_of("to_world"), "the camera's to_world is singular"));
        }
        let mut accepted = vec![
            "near_clip",
            "far_clip",
            "focus_distance",
            "to_world",
            "principal_point_offset_x",
            "principal_point_offset_y",
            "shutter_open",
            "shutter_close",
        ];
        if thin {
            accepted.push("aperture_radius");
        }
        if !ortho {
            accepted.extend(["fov", "fov_axis", "focal_length"]);
        }
        p.props.finish(&accepted)?;
        let camera = CameraDesc {
            projection: if ortho { Projection::Orthographic } else { Projection::Perspective },
            to_world: to_world.as_mat4(),
            fov_degrees: fov as f32,
            fov_axis: axis,
            near_clip: near as f32,
            far_clip: far as f32,
            aperture_radius: aperture as f32,
            focus_distance: focus as f32,
            principal_point_offset: glam::Vec2::from(principal),
            medium,
            shutter: [0.0, 0.0],
            motion: None,
        };
        Ok((camera, film, sampler))
    }

    /// A sensor's nested film and sampler (Mitsuba's defaults where it has none), the medium
    /// it is in, and a `distant` sensor's target shape.
    fn sensor_objects<'a>(&mut self, p: &Plugin<'a>) -> Result<SensorObjects<'a>> {
        let (mut film, mut sampler, mut medium, mut target) = (None, None, None, None);
        let mut sensors = Vec::new();
        for &o in &p.objects {
            match o.tag.as_str() {
                "film" if film.is_none() => film = Some(self.film(o)?),
                "sampler" if sampler.is_none() => sampler = Some(self.sampler(o)?),
                "film" | "sampler" => {
                    return Err(LoadError::invalid(&o.loc, format!("a sensor can have only one <{}>", o.tag)))
                }
                "medium" | "ref" if medium.is_none() => medium = Some(self.medium(o)?),
                "medium" | "ref" => return Err(LoadError::invalid(&o.loc, "a sensor can be in only one medium")),
                "shape" if p.ty == "distant" && o.attr_value("name") == Some("target") && target.is_none() => {
                    target = Some(o)
                }
                "sensor" if p.ty == "batch" => sensors.push(o),
                "shape" if p.ty == "batch" => {
                    return Err(LoadError::unsupported(&o.loc, "a batch of a shape's sensor (an irradiancemeter)"))
                }
                _ => return Err(LoadError::invalid(&o.loc, format!("unexpected <{}> inside {}", o.tag, p.owner()))),
            }
        }
        let film = film.unwrap_or(FilmDesc::new(768, 576, FilterDesc::MITSUBA_DEFAULT));
        let sampler = sampler.unwrap_or(SamplerDesc { kind: SamplerKind::Independent, spp: 4, seed: 0 });
        Ok(SensorObjects { film, sampler, medium, target, sensors })
    }

    /// Mitsuba's measuring sensors: a `radiancemeter` or `distant` sensor, or (with the surface
    /// of the shape it is nested in) an `irradiancemeter`. Each measures one value, on a film
    /// of one pixel.
    fn meter(&mut self, p: &Plugin, surface: Option<MeterSurface>) -> Result<(CameraDesc, FilmDesc, SamplerDesc)> {
        let e = p.elem;
        let SensorObjects { mut film, sampler, medium, target, .. } = self.sensor_objects(p)?;
        if (film.width, film.height) != (1, 1) || film.crop.is_some() {
            return Err(LoadError::invalid(
                &e.loc,
                format!(
                    "{} measures one value: its film must be 1×1 pixels, found {}×{}",
                    p.owner(),
                    film.width,
                    film.height
                ),
            ));
        }
        let loc_of = |n: &str| p.props.get(n).map(|x| x.value_loc.clone()).unwrap_or_else(|| e.loc.clone());
        let direction = |n: &str| -> Result<Option<DVec3>> {
            match p.props.point(n)? {
                Some(d) if d.length() > 0.0 && d.is_finite() => Ok(Some(d.normalize())),
                Some(d) => {
                    Err(LoadError::invalid(&loc_of(n), format!("{n} must be a finite non-zero vector, found {d}")))
                }
                None => Ok(None),
            }
        };
        let to_world = p.props.transform("to_world")?;
        // Mitsuba's `look_at(origin, origin + direction, up)` with `up` a tangent of the unit
        // `direction`: columns left = up × direction, up' = direction × left, direction, origin.
        let look_along = |o: DVec3, d: DVec3| {
            let left = coordinate_system(d).0.cross(d);
            DMat4::from_cols(left.extend(0.0), d.cross(left).extend(0.0), d.extend(0.0), o.extend(1.0))
        };
        let (projection, to_world) = match p.ty.as_str() {
            "radiancemeter" => {
                // `to_world` wins over `origin` and `direction`, which must come together.
                let (origin, dir) = (p.props.point("origin")?, direction("direction")?);
                let placed = match (to_world, origin, dir) {
                    (Some(m), ..) => m,
                    (None, Some(o), Some(d)) => look_along(o, d),
                    (None, None, None) => DMat4::IDENTITY,
                    (None, ..) => {
                        return Err(LoadError::invalid(
                            &e.loc,
                            "a radiancemeter needs both origin and direction, or to_world",
                        ))
                    }
                };
                (Projection::Radiancemeter, placed)
            }
            "distant" => {
                let placed = match (to_world, direction("direction")?) {
                    (Some(_), Some(_)) => {
                        return Err(LoadError::invalid(
                            &loc_of("direction"),
                            "a distant sensor takes direction or to_world, not both",
                        ))
                    }
                    (Some(m), None) => m,
                    (None, Some(d)) => look_along(DVec3::ZERO, d),
                    (None, None) => DMat4::IDENTITY,
                };
                let target = match (target, p.props.get("target")) {
                    (Some(_), Some(prop)) => {
                        return Err(LoadError::invalid(
                            &prop.loc,
                            "a distant sensor has one target: a point or a shape",
                        ))
                    }
                    (Some(shape), None) => DistantTarget::Surface(Arc::new(meter_surface(&self.shape(shape)?, shape)?)),
                    (None, Some(_)) => DistantTarget::Point(p.props.point("target")?.expect("present").as_vec3()),
                    (None, None) => DistantTarget::Scene,
                };
                (Projection::Distant(target), placed)
            }
            _ => {
                if to_world.is_some() {
                    return Err(LoadError::invalid(
                        &loc_of("to_world"),
                        "an irradiancemeter has no to_world: it measures over the shape it is nested in",
                    ));
                }
                if film.filter != FilterDesc::Box {
                    self.warnings.push(format!(
                        "{}: the irradiancemeter averages over its surface with a box filter; Mitsuba weights its \
                         samples by the film's filter (and warns about it), which weights parts of the surface",
                        e.loc
                    ));
                }
                // The film position picks the point on the surface, uniformly only under a box.
                film.filter = FilterDesc::Box;
                let surface = surface.expect("an irradiancemeter comes with its shape's surface");
                (Projection::Irradiancemeter(Arc::new(surface)), DMat4::IDENTITY)
            }
        };
        if !to_world.is_finite() || to_world.determinant().abs() < 1e-12 {
            return Err(LoadError::invalid(&loc_of("to_world"), format!("{}: to_world is singular", p.owner())));
        }
        // Measurements are in world space and know no shutter, clip distances or fields of view.
        p.props.float("shutter_open")?;
        p.props.float("shutter_close")?;
        p.props.finish(&["to_world", "origin", "direction", "target", "shutter_open", "shutter_close"])?;
        Ok((fixed_camera(projection, to_world, medium), film, sampler))
    }

    /// Mitsuba's `batch`: its sub-sensors side by side on its film, each on a slice of the
    /// film's width, with the batch's film, sampler, shutter and medium (the sub-sensors' own
    /// are ignored, as in Mitsuba).
    fn batch(&mut self, p: &Plugin) -> Result<(CameraDesc, FilmDesc, SamplerDesc)> {
        let e = p.elem;
        let SensorObjects { film, sampler, medium, sensors, .. } = self.sensor_objects(p)?;
        if sensors.is_empty() {
            return Err(LoadError::invalid(&e.loc, "a batch sensor needs at least one nested <sensor>"));
        }
        if film.width % sensors.len() as u32 != 0 {
            return Err(LoadError::invalid(
                &e.loc,
                format!(
                    "a batch of {} sensors needs a film width they divide evenly, found {}",
                    sensors.len(),
                    film.width
                ),
            ));
        }
        let mut cameras = Vec::with_capacity(sensors.len());
        for o in sensors {
            let (camera, ..) = self.sensor(o)?;
            if camera.medium.is_some() {
                self.warnings.push(format!("{}: a batch's sub-sensor's medium is ignored (the batch's counts)", o.loc));
            }
            if matches!(camera.projection, Projection::Batch(_)) {
                return Err(LoadError::invalid(&o.loc, "a batch cannot hold another batch"));
            }
            cameras.push(CameraDesc { medium: None, ..camera });
        }
        p.props.float("shutter_open")?;
        p.props.float("shutter_close")?;
        p.props.finish(&["shutter_open", "shutter_close"])?;
        Ok((fixed_camera(Projection::Batch(cameras.into()), DMat4::IDENTITY, medium), film, sampler))
    }

    pub fn load(mut self, tree: &Tree) -> Result<(SceneDesc, Vec<String>)> {
        let mut integrator = None;
        let mut sensor = None;
        let mut shapes = Vec::new();
        let mut lights = Vec::new();
        for e in &tree.root.children {
            match e.tag.as_str() {
                "integrator" => {
                    let i = self.integrator(e)?;
                    if integrator.is_some() {
                        return Err(LoadError::invalid(&e.loc, "the scene has more than one <integrator>"));
                    }
                    integrator = Some(i);
                }
                "sensor" => {
                    let s = self.sensor(e)?;
                    if sensor.is_some() {
                        self.warnings
                            .push(format!("{}: extra <sensor> ignored (the first one is used, as in Mitsuba)", e.loc));
                    } else {
                        sensor = Some(s);
                    }
                }
                "bsdf" => {
                    self.bsdf(e)?;
                }
                "emitter" => {
                    let ty = e.attr_value("type").unwrap_or("");
                    if matches!(ty, "area" | "directionalarea") && e.attr("id").is_none() {
                        return Err(LoadError::invalid(
                            &e.loc,
                            "an area emitter must be nested in a <shape> (or given an id and referenced from one)",
                        ));
                    }
                    match self.emitter(e)? {
                        Emitter::Constant(radiance) => lights.push(LightDesc::Constant { radiance }),
                        Emitter::Other(light) => lights.push(light),
                        Emitter::Area(_) | Emitter::DirectionalArea => {}
                    }
                }
                "shape" => {
                    match e.attr_value("type") {
                        Some("shapegroup") => self.shapegroup(e)?,
                        Some("instance") => self.instance(e)?,
                        Some("sphere") => self.world_sphere(e, &mut shapes)?,
                        Some("merge") => self.merge(e, &mut shapes)?,
                        Some("bsplinecurve" | "linearcurve") => self.curve_shape(e)?,
                        _ => shapes.push(self.mesh_shape(e)?),
                    }
                    // A shape's irradiance meter takes its place among the sensors, in the
                    // order of the file, as Mitsuba lists them.
                    if !self.meters.is_empty() && matches!(e.attr_value("type"), Some("shapegroup")) {
                        return Err(LoadError::unsupported(
                            &e.loc,
                            "an irradiancemeter on a shape inside a shapegroup",
                        ));
                    }
                    for m in std::mem::take(&mut self.meters) {
                        if sensor.is_some() {
                            self.warnings.push(format!(
                                "{}: extra sensor ignored (the first one is used, as in Mitsuba)",
                                e.loc
                            ));
                        } else {
                            sensor = Some(m);
                        }
                    }
                }
                "texture" => {
                    if e.attr("id").is_none() {
                        self.warnings.push(format!("{}: a top-level <texture> without an id is unused", e.loc));
                    }
                    self.texture(e)?;
                }
                "medium" => {
                    if e.attr("id").is_none() {
                        self.warnings.push(format!("{}: a top-level <medium> without an id is unused", e.loc));
                    }
                    self.medium(e)?;
                }
                "phase" | "volume" => {
                    return Err(LoadError::unsupported(
                        &e.loc,
                        format!("a top-level <{}> is not supported (nest it in its <medium>)", e.tag),
                    ))
                }
                other if PROPERTY_TAGS.contains(&other) || OBJECT_TAGS.contains(&other) => {
                    return Err(LoadError::invalid(
                        &e.loc,
                        format!("<{other}> is not allowed at the top level of <scene>"),
                    ))
                }
                other => return Err(LoadError::invalid(&e.loc, format!("unknown element <{other}>"))),
            }
        }
        if let (Some(light), Some(tracer)) = (&self.directional_area, &self.ptracer) {
            return Err(LoadError::unsupported(
                light,
                format!(
                    "a directionalarea emitter under the ptracer integrator ({tracer}): Mitsuba's light tracer \
                     renders its light, and lightpath renders ptracer with a path tracer, which cannot"
                ),
            ));
        }
        let Some((camera, film, sampler)) = sensor else {
            return Err(LoadError::invalid(
                &tree.root.loc,
                "the scene has no <sensor> (lightpath needs an explicit camera)",
            ));
        };
        // Mitsuba picks emitters in proportion to their `sampling_weight`, 1 unless given.
        let integrator = IntegratorDesc { light_sampler: LightSampler::Uniform, ..integrator.unwrap_or_default() };
        let (mut groups, mut instances) = (std::mem::take(&mut self.groups), std::mem::take(&mut self.instances));
        spheres::place(std::mem::take(&mut self.spheres), &mut shapes, &mut groups, &mut instances);
        let curves = std::mem::take(&mut self.curves);
        let mut desc = SceneDesc { camera, film, integrator, sampler, shapes, groups, instances, lights, curves };
        // Mitsuba's other integrators ignore media altogether.
        if !desc.integrator.volumetric && desc.remove_media() {
            self.warnings.push(format!(
                "{}: the scene's media are ignored, as Mitsuba's integrator does; use \"volpath\" to render them",
                tree.root.loc
            ));
        }
        Ok((desc, self.warnings))
    }
}
