//! Scenes: the description loaders produce ([`SceneDesc`]), and the validated, renderable
//! [`Scene`] with its BVH, materials and lights.

mod cornell;
mod curves;
mod desc;

pub use cornell::cornell_box;
pub use desc::*;

use crate::accel::{Bvh, BvhHit, TriangleBvh};
use crate::bsdf::{CoatedBase, HairAbsorption, Material};
use crate::camera::Camera;
use crate::color::Rgb;
use crate::film::Filter;
use crate::geometry::triangle::{gamma, triangle_position_error};
use crate::geometry::{sphere_uv, triangle_tangents};
use crate::geometry::{Placement, SurfaceHit, TriangleMesh, NOT_INSTANCED};
use crate::light::{
    AreaLight, ConstantLight, DirectionalLight, EnvImage, EnvmapLight, EqualAreaEnvmapLight, Light, LightChoice,
    LightQuery, LightSelection, PointLight, Portal, ProjectorLight, SpotLight, SurfaceUv,
};
use crate::math::{Aabb, AnimatedTransform, Mat4, Ray, UVec2, Vec2, Vec3};
use crate::medium::{Boundary, Medium, MediumBoundary, MediumId, MediumStack, Phase};
use crate::texture::{Texture, TextureContext};
use curves::Curves;
use rayon::prelude::*;
use std::sync::Arc;

/// Why a scene description cannot be rendered.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// A vertex position or normal is NaN or infinite.
    #[error("{shape}: vertex {vertex} has a non-finite {what} {value:?}")]
    NonFiniteVertex {
        /// The shape's name.
        shape: String,
        /// Vertex index.
        vertex: usize,
        /// "position" or "normal".
        what: &'static str,
        /// The offending value.
        value: [f32; 3],
    },
    /// A triangle refers to a vertex that does not exist, or attribute arrays disagree.
    #[error("{shape}: {message}")]
    InvalidMesh {
        /// The shape's name.
        shape: String,
        /// What is wrong.
        message: String,
    },
    /// A parameter is out of its valid range.
    #[error("{what}: {message}")]
    InvalidParameter {
        /// Which parameter.
        what: String,
        /// What is wrong.
        message: String,
    },
}

/// One shape of the scene: its mesh, material and light (if emissive).
#[derive(Clone, Debug)]
struct Shape {
    /// Shared by the shapes that instances with their own surfaces make of one group member.
    mesh: Arc<TriangleMesh>,
    material: Material,
    light: Option<u32>,
    /// The media it bounds (clear interiors dropped), as indices into `Scene::media`.
    media: MediumBoundary<MediumId>,
    /// World-to-object and object-to-world of an analytic sphere parameterisation.
    sphere: Option<(Mat4, Mat4)>,
    /// pbrt's corner uvs stand in for missing vertex uvs ([`Parameterization::CornerUv`]).
    corner_uv: bool,
}

/// A renderable scene.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The camera.
    pub camera: Camera,
    /// The pixel filter.
    pub filter: Filter,
    /// Image size and filter as described.
    pub film: FilmDesc,
    /// Path-tracing parameters.
    pub integrator: IntegratorDesc,
    /// Sampler, samples per pixel and seed.
    pub sampler: SamplerDesc,
    /// The world-space shapes, then the instanced groups' members.
    shapes: Vec<Shape>,
    /// The world-space shapes' triangles.
    world: Geometry,
    /// Each group's triangles in its object space (empty for a group no instance places).
    groups: Vec<Geometry>,
    instances: Vec<Instance>,
    /// The top level of the two-level BVH: over the instances' world bounds.
    top: Bvh,
    /// The round curves, under a BVH of their own.
    curves: Option<Curves>,
    /// No instances and no curves: rays meet the world's triangles only.
    one_level: bool,
    /// Some instance moves (kept, as every camera sample asks).
    moving: bool,
    lights: Vec<Light>,
    light_selection: Option<LightSelection>,
    environment: Option<u32>,
    bounds: Aabb,
    /// The medium the camera is in.
    camera_medium: Option<MediumId>,
    /// The media shapes bound and the camera is in.
    media: Vec<Medium>,
    /// Some shape is a mask (Mitsuba `mask`, `null`; pbrt and glTF alpha; pbrt `interface`),
    /// which the volumetric path tracer's shadow rays pass through.
    masks: bool,
    /// Some shape's index of refraction varies with wavelength ([`crate::spectrum`]).
    dispersion: bool,
}

/// Triangles under one BVH: the world-space shapes', or one group's in its object space.
#[derive(Clone, Debug, Default)]
struct Geometry {
    /// The triangles, each with the id [`Geometry::id`] gives its shape and triangle within
    /// the shape; a hit returns that and the corners from the BVH's own copies.
    bvh: TriangleBvh,
    /// How many triangles, degenerate ones (which the BVH leaves out) included.
    triangles: usize,
}

impl Geometry {
    /// The geometry of `triangles`, triangle `i` being triangle `owner[i].1` of shape `owner[i].0`.
    fn new(triangles: Vec<[Vec3; 3]>, owner: Vec<(u32, u32)>) -> Geometry {
        let bvh = TriangleBvh::build_with_ids(&triangles, |i| Geometry::id(owner[i]));
        Geometry { bvh, triangles: triangles.len() }
    }

    /// The BVH id of triangle `tri` of shape `shape`: both in one key, which
    /// [`Geometry::owner`] splits again.
    fn id((shape, tri): (u32, u32)) -> u64 {
        u64::from(shape) << 32 | u64::from(tri)
    }

    /// The (shape, triangle) that [`Geometry::id`] made `id` from.
    fn owner(id: u64) -> (u32, u32) {
        ((id >> 32) as u32, id as u32)
    }

    fn memory_bytes(&self) -> usize {
        self.bvh.memory_bytes()
    }
}

/// |M|·v: the linear part of `m`, its entries' magnitudes, applied to `v`.
fn abs_linear(m: &Mat4, v: Vec3) -> Vec3 {
    m.x_axis.truncate().abs() * v.x + m.y_axis.truncate().abs() * v.y + m.z_axis.truncate().abs() * v.z
}

/// A group placed in the world. Rays are moved into the group's object space to traverse its
/// BVH (`t` is unchanged, the direction being transformed without normalising); the hit
/// triangle is then placed in world space and shaded as its flattened copy would be.
#[derive(Clone, Debug)]
struct Instance {
    group: u32,
    /// Where it is (at the shutter's opening, for one that moves).
    placement: Placement,
    /// The shape that stands for the group's one member where the instance has its own
    /// surface (its material and media, the member's mesh).
    shape: Option<u32>,
    /// How it moves, if it does: rays are met with its placement at their time.
    motion: Option<Arc<AnimatedTransform>>,
}

impl Instance {
    fn object_ray(&self, ray: &Ray) -> Ray {
        let to_object = match &self.motion {
            None => self.placement.to_object(),
            Some(m) => m.at(ray.time).inverse(),
        };
        Ray::new(to_object.transform_point3(ray.o), to_object.transform_vector3(ray.d)).at_time(ray.time)
    }

    /// Where it stands at `time`: its placement, or for one that moves the placement then,
    /// made in `slot`.
    fn placement_at<'a>(&'a self, time: f32, slot: &'a mut Option<Placement>) -> &'a Placement {
        match &self.motion {
            None => &self.placement,
            Some(m) => slot.insert(Placement::new(m.at(time))),
        }
    }
}

/// Added to the error bound of a hit point `p` (bound `p_error`) on a triangle with
/// object-space corners `corners` that `placement` puts in world space: the corners'
/// placement is rounded (pbrt's transformed-point bound, γ₃(|M|·|p| + |t|), PBR 4th ed.
/// §6.8.6), and so is a ray origin spawned near `p` when it is moved back into object space
/// (the same bound for M⁻¹, carried into world space by |M|). Offsetting spawned rays by both
/// keeps them off the surface the object-space test sees.
fn placement_error(placement: &Placement, corners: &[Vec3; 3], p: Vec3, p_error: Vec3) -> Vec3 {
    let to_object = placement.to_object();
    let extent = corners[0].abs().max(corners[1].abs()).max(corners[2].abs());
    let returning = gamma(3) * (abs_linear(&to_object, p.abs() + p_error) + to_object.w_axis.truncate().abs());
    placing_error(placement, extent) + abs_linear(placement.to_world(), returning)
}

/// The rounding bound of placing an object-space point of magnitude at most `extent` (per
/// axis) in world space by `placement`: γ₃(|M|·extent + |t|).
fn placing_error(placement: &Placement, extent: Vec3) -> Vec3 {
    let to_world = placement.to_world();
    gamma(3) * (abs_linear(to_world, extent) + to_world.w_axis.truncate().abs())
}

fn check_finite(shape: &str, what: &'static str, vs: &[Vec3]) -> Result<(), SceneError> {
    match vs.iter().position(|v| !v.is_finite()) {
        Some(vertex) => {
            Err(SceneError::NonFiniteVertex { shape: shape.into(), vertex, what, value: vs[vertex].to_array() })
        }
        None => Ok(()),
    }
}

/// Whether a BSDF of `m`, nested ones included, has glTF's sheen layer.
fn uses_gltf_sheen(m: &MaterialDesc) -> bool {
    std::iter::once(&m.front).chain(m.back.as_ref()).any(|b| match b.unperturbed() {
        BsdfDesc::Principled(d) => d.has_gltf_sheen(),
        BsdfDesc::Blend { bsdfs, .. } => bsdfs.iter().any(uses_gltf_sheen),
        BsdfDesc::Mask { material, .. } => uses_gltf_sheen(material),
        _ => false,
    })
}

/// Checks the parameters of a surface's BSDFs, nested ones included.
fn validate_material(name: &str, m: &MaterialDesc) -> Result<(), SceneError> {
    std::iter::once(&m.front).chain(m.back.as_ref()).try_for_each(|b| validate_bsdf(name, b))
}

fn validate_bsdf(name: &str, b: &BsdfDesc) -> Result<(), SceneError> {
    match b.unperturbed() {
        // A constant albedo lies in [0, 1]; an image may exceed 1 (an HDR photograph), which
        // Lambert's model takes as given, as Mitsuba does: the surface then gains energy.
        BsdfDesc::Diffuse { reflectance } => {
            let upper = reflectance.constant().map(|_| 1.0);
            check_texture(&format!("{}: reflectance", name), reflectance, upper)?
        }
        BsdfDesc::Plastic(d) => {
            check_texture(&format!("{}: diffuse_reflectance", name), &d.diffuse_reflectance, Some(1.0))?;
            check_texture(&format!("{}: specular_reflectance", name), &d.specular_reflectance, None)?;
            check_positive(&format!("{}: eta", name), d.eta)?;
        }
        BsdfDesc::RoughPlastic(d) => {
            check_texture(&format!("{}: diffuse_reflectance", name), &d.diffuse_reflectance, Some(1.0))?;
            check_texture(&format!("{}: specular_reflectance", name), &d.specular_reflectance, None)?;
            check_positive(&format!("{}: eta", name), d.eta())?;
            check_positive(&format!("{}: alpha", name), d.distribution().alpha_x)?;
        }
        BsdfDesc::PolarizedPlastic(d) => {
            check_texture(&format!("{}: diffuse_reflectance", name), &d.diffuse_reflectance, Some(1.0))?;
            check_texture(&format!("{}: specular_reflectance", name), &d.specular_reflectance, None)?;
            check_positive(&format!("{}: eta", name), d.eta)?;
            check_texture(&format!("{}: alpha_u", name), &d.alpha_u, None)?;
            check_texture(&format!("{}: alpha_v", name), &d.alpha_v, None)?;
        }
        BsdfDesc::Principled(d) => {
            check_texture(&format!("{}: base_color", name), &d.base_color, Some(1.0))?;
            for (what, t) in [
                ("roughness", &d.roughness),
                ("anisotropic", &d.anisotropic),
                ("metallic", &d.metallic),
                ("spec_trans", &d.spec_trans),
                ("spec_tint", &d.spec_tint),
                ("spec_weight", &d.spec_weight),
                ("sheen", &d.sheen),
                ("sheen_tint", &d.sheen_tint),
                ("flatness", &d.flatness),
                ("clearcoat", &d.clearcoat),
                ("clearcoat_gloss", &d.clearcoat_gloss),
            ] {
                check_texture(&format!("{}: {what}", name), t, Some(1.0))?;
            }
            check_texture(&format!("{name}: spec_color"), &d.spec_color, None)?;
            check_positive(&format!("{}: eta", name), d.eta)?;
            let rates = [d.diffuse_reflectance_sampling_rate, d.main_specular_sampling_rate, d.clearcoat_sampling_rate];
            if rates.iter().any(|r| !(r.is_finite() && *r >= 0.0)) {
                return Err(SceneError::InvalidParameter {
                    what: format!("{}: sampling rates", name),
                    message: format!("{rates:?} must be finite and ≥ 0"),
                });
            }
        }
        BsdfDesc::PrincipledThin(d) => {
            check_texture(&format!("{}: base_color", name), &d.base_color, Some(1.0))?;
            for (what, t, upper) in [
                ("roughness", &d.roughness, 1.0),
                ("anisotropic", &d.anisotropic, 1.0),
                ("spec_trans", &d.spec_trans, 1.0),
                ("diff_trans", &d.diff_trans, 2.0),
                ("spec_tint", &d.spec_tint, 1.0),
                ("sheen", &d.sheen, 1.0),
                ("sheen_tint", &d.sheen_tint, 1.0),
                ("flatness", &d.flatness, 1.0),
            ] {
                check_texture(&format!("{}: {what}", name), t, Some(upper))?;
            }
            for v in [d.eta.min_value(), d.eta.max_value()] {
                check_positive(&format!("{}: eta", name), v)?;
            }
            if d.sampling_rates.iter().any(|r| !(r.is_finite() && *r >= 0.0)) {
                return Err(SceneError::InvalidParameter {
                    what: format!("{}: sampling rates", name),
                    message: format!("{:?} must be finite and ≥ 0", d.sampling_rates),
                });
            }
        }
        BsdfDesc::Conductor(d) => {
            check_texture(&format!("{name}: eta"), &d.eta, None)?;
            check_texture(&format!("{name}: k"), &d.k, None)?;
            check_texture(&format!("{}: specular_reflectance", name), &d.specular_reflectance, None)?;
        }
        BsdfDesc::RoughConductor(d) => {
            check_texture(&format!("{name}: eta"), &d.eta, None)?;
            check_texture(&format!("{name}: k"), &d.k, None)?;
            check_texture(&format!("{}: specular_reflectance", name), &d.specular_reflectance, None)?;
            check_texture(&format!("{}: alpha_u", name), &d.alpha_u, None)?;
            check_texture(&format!("{}: alpha_v", name), &d.alpha_v, None)?;
        }
        BsdfDesc::Dielectric(d) => {
            check_ior(name, d.int_ior, d.ext_ior, false)?;
            check_texture(&format!("{}: specular_reflectance", name), &d.specular_reflectance, Some(1.0))?;
            check_texture(&format!("{}: specular_transmittance", name), &d.specular_transmittance, Some(1.0))?;
        }
        BsdfDesc::RoughDielectric(d) => {
            check_ior(name, d.int_ior, d.ext_ior, true)?;
            check_texture(&format!("{}: alpha_u", name), &d.alpha_u, None)?;
            check_texture(&format!("{}: alpha_v", name), &d.alpha_v, None)?;
            check_texture(&format!("{}: specular_reflectance", name), &d.specular_reflectance, Some(1.0))?;
            check_texture(&format!("{}: specular_transmittance", name), &d.specular_transmittance, Some(1.0))?;
        }
        BsdfDesc::ThinDielectric(d) => {
            check_ior(name, d.int_ior, d.ext_ior, false)?;
            check_texture(&format!("{}: specular_reflectance", name), &d.specular_reflectance, Some(1.0))?;
            check_texture(&format!("{}: specular_transmittance", name), &d.specular_transmittance, Some(1.0))?;
        }
        BsdfDesc::DiffuseTransmission { reflectance, transmittance } => {
            check_texture(&format!("{name}: reflectance"), reflectance, None)?;
            check_texture(&format!("{name}: transmittance"), transmittance, None)?;
        }
        // Its tables were checked when they were built (`MeasuredData::new`).
        BsdfDesc::Measured(_) => {}
        BsdfDesc::Hair(d) => {
            match &d.absorption {
                HairAbsorption::Coefficient(t) => check_finite_texture(&format!("{name}: sigma_a"), t)?,
                HairAbsorption::Reflectance(t) => check_texture(&format!("{name}: reflectance"), t, None)?,
                HairAbsorption::Melanin { eumelanin, pheomelanin } => {
                    check_finite_texture(&format!("{name}: eumelanin"), eumelanin)?;
                    check_finite_texture(&format!("{name}: pheomelanin"), pheomelanin)?;
                }
            }
            for v in [d.eta.min_value(), d.eta.max_value()] {
                check_positive(&format!("{name}: eta"), v)?;
            }
            check_texture(&format!("{name}: longitudinal roughness"), &d.beta_m, None)?;
            check_texture(&format!("{name}: azimuthal roughness"), &d.beta_n, None)?;
            check_finite_texture(&format!("{name}: scale tilt"), &d.alpha)?;
        }
        BsdfDesc::Coated(d) => {
            match &d.base {
                CoatedBase::Diffuse { reflectance } => {
                    check_texture(&format!("{name}: reflectance"), reflectance, None)?
                }
                CoatedBase::Conductor { eta, k, alpha_u, alpha_v } => {
                    for (what, t) in [
                        ("conductor.eta", eta),
                        ("conductor.k", k),
                        ("conductor roughness", alpha_u),
                        ("conductor roughness", alpha_v),
                    ] {
                        check_texture(&format!("{name}: {what}"), t, None)?;
                    }
                }
            }
            for (what, t) in [
                ("albedo", &d.albedo),
                ("roughness", &d.alpha_u),
                ("roughness", &d.alpha_v),
                ("thickness", &d.thickness),
            ] {
                check_texture(&format!("{name}: {what}"), t, None)?;
            }
            check_finite_texture(&format!("{name}: g"), &d.g)?;
            if !(d.eta.is_finite() && d.eta >= 0.0) {
                return Err(SceneError::InvalidParameter {
                    what: format!("{name}: eta"),
                    message: format!("{} must be finite and ≥ 0", d.eta),
                });
            }
            if d.max_depth == 0 || d.samples == 0 {
                return Err(SceneError::InvalidParameter {
                    what: format!("{name}: maxdepth/nsamples"),
                    message: format!("{}/{} must be at least 1", d.max_depth, d.samples),
                });
            }
        }
        BsdfDesc::Blend { weight, bsdfs } => {
            check_texture(&format!("{name}: weight"), weight, Some(1.0))?;
            bsdfs.iter().try_for_each(|m| validate_material(name, m))?;
        }
        BsdfDesc::Mask { opacity, material } => {
            check_texture(&format!("{name}: opacity"), opacity, Some(1.0))?;
            validate_material(name, material)?;
        }
        // `unperturbed` has looked through normal and bump maps.
        BsdfDesc::NormalMap { .. } | BsdfDesc::BumpMap { .. } => unreachable!(),
    }
    Ok(())
}

fn check_rgb(what: &str, c: Rgb, upper: Option<f32>) -> Result<(), SceneError> {
    let ok = c.is_finite() && c.r >= 0.0 && c.g >= 0.0 && c.b >= 0.0 && upper.is_none_or(|u| c.max_component() <= u);
    if ok {
        Ok(())
    } else {
        let range = upper.map_or("≥ 0 and finite".to_string(), |u| format!("in [0, {u}]"));
        Err(SceneError::InvalidParameter { what: what.into(), message: format!("{c:?} must be {range}") })
    }
}

/// The index of `m` in the scene's table of media, added if new.
fn medium_id(media: &mut Vec<Medium>, m: Medium) -> MediumId {
    let i = media.iter().position(|x| *x == m).unwrap_or_else(|| {
        media.push(m);
        media.len() - 1
    });
    i as MediumId
}

/// Coefficients finite and ≥ 0, the phase function's asymmetry in (−1, 1).
fn check_medium(owner: &str, m: &Medium) -> Result<(), SceneError> {
    check_rgb(&format!("{owner}: medium absorption σ_a"), m.sigma_a, None)?;
    check_rgb(&format!("{owner}: medium scattering σ_s"), m.sigma_s, None)?;
    check_rgb(&format!("{owner}: medium emission Le"), m.emission, None)?;
    if let Phase::HenyeyGreenstein { g } = m.phase {
        if !(g > -1.0 && g < 1.0) {
            return Err(SceneError::InvalidParameter {
                what: format!("{owner}: phase function asymmetry g"),
                message: format!("{g} must lie in (−1, 1)"),
            });
        }
    }
    Ok(())
}

fn check_positive(what: &str, v: f32) -> Result<(), SceneError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SceneError::InvalidParameter { what: what.into(), message: format!("{v} must be positive and finite") })
    }
}

fn check_texture(what: &str, t: &Texture, upper: Option<f32>) -> Result<(), SceneError> {
    match t.constant() {
        Some(c) => check_rgb(what, c, upper),
        None if t.min_value() >= 0.0 && upper.is_none_or(|u| t.max_value() <= u) => Ok(()),
        None => Err(SceneError::InvalidParameter {
            what: what.into(),
            message: format!("texture values [{}, {}] out of range", t.min_value(), t.max_value()),
        }),
    }
}

/// Any finite value (a signed parameter such as a phase function's asymmetry).
fn check_finite_texture(what: &str, t: &Texture) -> Result<(), SceneError> {
    if t.min_value().is_finite() && t.max_value().is_finite() {
        Ok(())
    } else {
        Err(SceneError::InvalidParameter {
            what: what.into(),
            message: format!("values [{}, {}] must be finite", t.min_value(), t.max_value()),
        })
    }
}

/// An environment image that emits nothing.
fn is_black_map(image: &EnvImage, scale: f32) -> bool {
    scale == 0.0 || image.pixels().iter().all(|p| p.iter().all(|&c| c == 0.0))
}

/// Emitters evaluate their textures where no mesh is at hand (light samples, directions), so
/// a `mesh_attribute` there would read black: refused.
fn check_no_mesh_attributes(what: &str, t: &Texture) -> Result<(), SceneError> {
    if t.uses_mesh_attributes() {
        return Err(SceneError::InvalidParameter {
            what: what.into(),
            message: "a mesh_attribute texture in an emitter is not supported".into(),
        });
    }
    Ok(())
}

/// Indices of refraction must be positive and finite; a rough interface needs them to differ
/// (the refraction half vector is undefined otherwise), as Mitsuba's `roughdielectric` does.
fn check_ior(shape: &str, int_ior: f32, ext_ior: f32, must_differ: bool) -> Result<(), SceneError> {
    let ok = |v: f32| v.is_finite() && v > 0.0;
    if !ok(int_ior) || !ok(ext_ior) || (must_differ && int_ior == ext_ior) {
        let need = if must_differ { "positive, finite and different" } else { "positive and finite" };
        return Err(SceneError::InvalidParameter {
            what: format!("{shape}: int_ior/ext_ior"),
            message: format!("{int_ior}/{ext_ior}: indices of refraction must be {need}"),
        });
    }
    Ok(())
}

fn validate_mesh(s: &ShapeDesc) -> Result<(), SceneError> {
    let m = &s.mesh;
    check_finite(&s.name, "position", &m.positions)?;
    let invalid = |message: String| SceneError::InvalidMesh { shape: s.name.clone(), message };
    if let Some(ns) = &m.normals {
        if ns.len() != m.positions.len() {
            return Err(invalid(format!("{} normals for {} vertices", ns.len(), m.positions.len())));
        }
        check_finite(&s.name, "normal", ns)?;
    }
    if let Some(uvs) = &m.uvs {
        if uvs.len() != m.positions.len() {
            return Err(invalid(format!("{} texture coordinates for {} vertices", uvs.len(), m.positions.len())));
        }
    }
    if let Some(uvs) = &m.uvs1 {
        if uvs.len() != m.positions.len() {
            return Err(invalid(format!(
                "{} second texture coordinates for {} vertices",
                uvs.len(),
                m.positions.len()
            )));
        }
    }
    if let Some(ts) = &m.tangents {
        if ts.len() != m.positions.len() {
            return Err(invalid(format!("{} tangents for {} vertices", ts.len(), m.positions.len())));
        }
        if let Some(vertex) = ts.iter().position(|t| !t.is_finite()) {
            return Err(SceneError::NonFiniteVertex {
                shape: s.name.clone(),
                vertex,
                what: "tangent",
                value: ts[vertex].truncate().to_array(),
            });
        }
    }
    if let Some(cs) = &m.vertex_colors {
        if cs.len() != m.positions.len() {
            return Err(invalid(format!("{} vertex colours for {} vertices", cs.len(), m.positions.len())));
        }
    }
    if let Some(alphas) = &m.vertex_alphas {
        if alphas.len() != m.positions.len() {
            return Err(invalid(format!("{} vertex alphas for {} vertices", alphas.len(), m.positions.len())));
        }
    }
    if let Some(cs) = &m.face_colors {
        if cs.len() != m.indices.len() {
            return Err(invalid(format!("{} face colours for {} triangles", cs.len(), m.indices.len())));
        }
    }
    let n = m.positions.len() as u32;
    if let Some(t) = m.indices.iter().position(|t| t.iter().any(|&i| i >= n)) {
        return Err(invalid(format!("triangle {t} refers to vertex {:?} of {n}", m.indices[t])));
    }
    Ok(())
}

/// Mitsuba's sphere parameterisation at world point `p`: uv = (φ/2π, θ/π) of the local point,
/// ∂p/∂u = 2π(−y, x, 0), ∂p/∂v = π(z cos φ, z sin φ, −r_xy), and the exact normal, turned to
/// the side of the tessellation's `n_mesh` (which carries `flip_normals`).
fn sphere_parameterization(p: Vec3, to_object: &Mat4, to_world: &Mat4, n_mesh: Vec3) -> (Vec2, Vec3, Vec3, Vec3) {
    use std::f32::consts::PI;
    let local = to_object.transform_point3(p);
    let r = local.length().max(f32::MIN_POSITIVE);
    let uv = sphere_uv(local);
    let r_xy = (local.x * local.x + local.y * local.y).sqrt();
    let (cos_phi, sin_phi) = if r_xy > 0.0 { (local.x / r_xy, local.y / r_xy) } else { (1.0, 0.0) };
    let dpdu = to_world.transform_vector3(Vec3::new(-local.y, local.x, 0.0) * (2.0 * PI));
    let dpdv = to_world.transform_vector3(Vec3::new(local.z * cos_phi, local.z * sin_phi, -r_xy) * PI);
    // Normals transform by the inverse transpose.
    let n = to_object.transpose().transform_vector3(local / r).normalize_or_zero();
    let n = if n == Vec3::ZERO {
        n_mesh
    } else if n.dot(n_mesh) < 0.0 {
        -n
    } else {
        n
    };
    (uv, dpdu, dpdv, n)
}

/// pbrt-v4's uvs of a triangle's corners where its mesh has none, (0, 0), (1, 0), (1, 1), in
/// lightpath's convention, which flips pbrt's v (pbrt's images read row (1 − v)·height from
/// the top, lightpath's row v·height; the pbrt loader flips mesh uvs alike).
const CORNER_UVS: [Vec2; 3] = [Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(1.0, 0.0)];

/// Where an emitting shape's texture coordinates come from, as `surface_hit` finds them
/// (irrelevant, and not copied, for a constant radiance).
fn area_light_uv(s: &ShapeDesc, constant: bool) -> SurfaceUv {
    match (s.parameterization, &s.mesh.uvs) {
        _ if constant => SurfaceUv::Barycentric,
        (Parameterization::Sphere { to_world }, _) => SurfaceUv::Sphere(to_world.inverse()),
        (Parameterization::Mesh | Parameterization::CornerUv, Some(uvs)) => SurfaceUv::Vertex(
            s.mesh.indices.iter().map(|&[a, b, c]| [uvs[a as usize], uvs[b as usize], uvs[c as usize]]).collect(),
        ),
        (Parameterization::Mesh, None) => SurfaceUv::Barycentric,
        (Parameterization::CornerUv, None) => SurfaceUv::Vertex(vec![CORNER_UVS; s.mesh.indices.len()]),
    }
}

/// Validates a shape and appends it to `shapes`, its area light (if it emits) to `lights`
/// (`None` for a group's member, which must not emit); returns its triangles.
fn add_shape(
    s: ShapeDesc,
    shapes: &mut Vec<Shape>,
    lights: Option<&mut Vec<Light>>,
    media: &mut Vec<Medium>,
) -> Result<Vec<[Vec3; 3]>, SceneError> {
    validate_mesh(&s)?;
    validate_material(&s.name, &s.material)?;
    let tris: Vec<[Vec3; 3]> = (0..s.mesh.triangle_count()).map(|t| s.mesh.triangle(t)).collect();
    let mut light = None;
    if let Some(radiance) = s.emission.clone() {
        let Some(lights) = lights else {
            return Err(SceneError::InvalidParameter {
                what: s.name,
                message: "a shape group's member cannot emit (lights are sampled in world space)".into(),
            });
        };
        check_texture(&format!("{}: radiance", s.name), &radiance, None)?;
        check_no_mesh_attributes(&format!("{}: radiance", s.name), &radiance)?;
        if radiance.max_value() > 0.0 {
            let uv = area_light_uv(&s, radiance.constant().is_some());
            if let Some(l) = AreaLight::new(tris.clone(), radiance, uv, s.two_sided_emission) {
                light = Some(lights.len() as u32);
                lights.push(Light::Area(l));
            }
        }
    }
    let sphere = match s.parameterization {
        Parameterization::Mesh | Parameterization::CornerUv => None,
        Parameterization::Sphere { to_world } => Some((to_world.inverse(), to_world)),
    };
    let corner_uv = s.parameterization == Parameterization::CornerUv && s.mesh.uvs.is_none();
    let media = bounded_media(&s.name, s.media, media)?;
    shapes.push(Shape {
        material: Material::new(&s.material),
        mesh: Arc::new(s.mesh),
        light,
        media,
        sphere,
        corner_uv,
    });
    Ok(tris)
}

/// Validates the scene's curves, appends a shape for each set to `shapes` and puts their
/// segments under one BVH.
fn add_curves(descs: Vec<CurvesDesc>, shapes: &mut Vec<Shape>) -> Result<Option<Curves>, SceneError> {
    let (mut segments, mut owner, mut joined) = (Vec::new(), Vec::new(), Vec::new());
    for c in descs {
        validate_material(&c.name, &c.material)?;
        Curves::validate(&c.name, &c.segments)?;
        if c.joined.len() != c.segments.len() || c.joined.first() == Some(&true) {
            return Err(SceneError::InvalidParameter {
                what: c.name,
                message: "needs one join flag per segment, the first not joined".into(),
            });
        }
        owner.extend(std::iter::repeat_n(shapes.len() as u32, c.segments.len()));
        segments.extend(c.segments);
        joined.extend(c.joined);
        shapes.push(Shape {
            mesh: Arc::new(TriangleMesh::default()),
            material: Material::new(&c.material),
            light: None,
            media: MediumBoundary::None,
            sphere: None,
            corner_uv: false,
        });
    }
    Ok(Curves::new(segments, owner, joined))
}

/// A shape's media, checked and entered in the scene's table `media` (clear interiors dropped).
fn bounded_media(
    name: &str,
    boundary: MediumBoundary,
    media: &mut Vec<Medium>,
) -> Result<MediumBoundary<MediumId>, SceneError> {
    for m in boundary.media() {
        check_medium(name, m)?;
    }
    Ok(match boundary {
        MediumBoundary::Interior(m) if m.is_clear() => MediumBoundary::None,
        bounded => bounded.map(|m| medium_id(media, m)),
    })
}

/// [`add_shape`] for each of `descs`: their triangles, and the (shape, triangle within the
/// shape) each came from.
fn add_shapes(
    descs: Vec<ShapeDesc>,
    shapes: &mut Vec<Shape>,
    mut lights: Option<&mut Vec<Light>>,
    media: &mut Vec<Medium>,
) -> Result<(Vec<[Vec3; 3]>, Vec<(u32, u32)>), SceneError> {
    let (mut triangles, mut owner) = (Vec::new(), Vec::new());
    for s in descs {
        let tris = add_shape(s, shapes, lights.as_deref_mut(), media)?;
        owner.extend((0..tris.len() as u32).map(|t| (shapes.len() as u32 - 1, t)));
        triangles.extend(tris);
    }
    Ok((triangles, owner))
}

/// The two-level part of the scene: each group that some instance places gets its members
/// appended to `shapes` and a BVH over their object-space triangles; the top-level BVH is
/// over the instances' world bounds.
fn place_instances(
    groups: Vec<ShapeGroupDesc>,
    instances: Vec<InstanceDesc>,
    shapes: &mut Vec<Shape>,
    media: &mut Vec<Medium>,
) -> Result<(Vec<Geometry>, Vec<Instance>, Bvh), SceneError> {
    let mut placed = vec![false; groups.len()];
    let instances = instances
        .into_iter()
        .map(|inst| {
            let invalid = |message: String| SceneError::InvalidParameter { what: inst.name.clone(), message };
            let Some(used) = placed.get_mut(inst.group as usize) else {
                return Err(invalid(format!("names group {}, but the scene has {}", inst.group, groups.len())));
            };
            *used = true;
            if !Placement::is_invertible(&inst.to_world) {
                return Err(invalid(format!("the instance's to_world is not invertible: {:?}", inst.to_world)));
            }
            if inst.surface.is_some() && groups[inst.group as usize].shapes.len() != 1 {
                return Err(invalid("an instance with its own surface must place a group of one shape".into()));
            }
            let motion = match &inst.motion {
                None => None,
                Some(m) => {
                    if !Placement::is_invertible(&m.end) {
                        return Err(invalid(format!("the instance's end transform is not invertible: {:?}", m.end)));
                    }
                    let [t0, t1] = m.times;
                    if !(t0.is_finite() && t1.is_finite() && t0 < t1) {
                        return Err(invalid(format!("the motion's times {t0} and {t1} must be finite and increasing")));
                    }
                    Some(Arc::new(AnimatedTransform::new(inst.to_world, m.end, m.times)))
                }
            };
            let placement = Placement::new(inst.to_world);
            Ok((Instance { group: inst.group, placement, shape: None, motion }, inst))
        })
        .collect::<Result<Vec<_>, _>>()?;
    // Each group's members, and the index of its first member's shape.
    let (first_member, members): (Vec<usize>, Vec<_>) = groups
        .into_iter()
        .zip(&placed)
        .map(|(group, &used)| {
            let first = shapes.len();
            add_shapes(if used { group.shapes } else { Vec::new() }, shapes, None, media).map(|m| (first, m))
        })
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .unzip();
    // Instances with their own surfaces get a shape each, sharing the member's mesh.
    let instances = instances
        .into_iter()
        .map(|(mut instance, desc)| {
            if let Some(surface) = desc.surface {
                let member = &shapes[first_member[instance.group as usize]];
                validate_material(&desc.name, &surface.material)?;
                let bounded = bounded_media(&desc.name, surface.media, media)?;
                let shape = Shape { material: Material::new(&surface.material), media: bounded, ..member.clone() };
                instance.shape = Some(shapes.len() as u32);
                shapes.push(shape);
            }
            Ok(instance)
        })
        .collect::<Result<Vec<_>, SceneError>>()?;
    let geometry: Vec<Geometry> = members.into_par_iter().map(|(tris, owner)| Geometry::new(tris, owner)).collect();
    let bounds: Vec<Aabb> = instances
        .iter()
        .map(|inst| {
            let b = geometry[inst.group as usize].bvh.bounds();
            if b.is_empty() {
                return Aabb::EMPTY;
            }
            if let Some(m) = &inst.motion {
                // Over the whole motion; the bound's own margin covers the placing error.
                return m.bounds(b);
            }
            let world = Aabb::from_points(&b.corners().map(|p| inst.placement.point(p)));
            // Widened by the rounding of placing the corners, so the box holds every point the
            // object-space test can hit.
            let pad = placing_error(&inst.placement, b.min.abs().max(b.max.abs()));
            Aabb::new(world.min - pad, world.max + pad)
        })
        .collect();
    Ok((geometry, instances, Bvh::build_one_per_leaf(&bounds)))
}

impl Scene {
    /// Validates a description and builds the BVH and lights.
    pub fn new(desc: SceneDesc) -> Result<Scene, SceneError> {
        let film = desc.film;
        if film.width == 0 || film.height == 0 || film.width > 1 << 15 || film.height > 1 << 15 {
            return Err(SceneError::InvalidParameter {
                what: "film".into(),
                message: format!("size {}×{} must be between 1 and 32768 per side", film.width, film.height),
            });
        }
        if !(film.imaging_ratio > 0.0 && film.imaging_ratio.is_finite()) {
            return Err(SceneError::InvalidParameter {
                what: "film".into(),
                message: format!("imaging ratio {} must be positive and finite", film.imaging_ratio),
            });
        }
        let (full, offset) = match film.crop {
            None => (UVec2::new(film.width, film.height), UVec2::ZERO),
            Some(c) => {
                let (full, offset) = (UVec2::new(c.full_width, c.full_height), UVec2::new(c.x, c.y));
                let end = offset.as_u64vec2() + UVec2::new(film.width, film.height).as_u64vec2();
                if end.x > full.x as u64 || end.y > full.y as u64 {
                    return Err(SceneError::InvalidParameter {
                        what: "film crop window".into(),
                        message: format!(
                            "{}×{} pixels from ({}, {}) do not fit in the {}×{} film",
                            film.width, film.height, c.x, c.y, full.x, full.y
                        ),
                    });
                }
                (full, offset)
            }
        };
        let camera = Camera::new(&desc.camera, full.x, full.y)
            .map_err(|message| SceneError::InvalidParameter { what: "camera".into(), message })?
            .with_offset(offset.as_vec2());
        let filter = Filter::new(film.filter, UVec2::new(film.width, film.height))
            .map_err(|message| SceneError::InvalidParameter { what: "pixel filter".into(), message })?;
        if !(1..=crate::sampler::MAX_SPP).contains(&desc.sampler.spp) {
            return Err(SceneError::InvalidParameter {
                what: "samples per pixel".into(),
                message: format!("{} must be between 1 and {}", desc.sampler.spp, crate::sampler::MAX_SPP),
            });
        }

        let members = desc.groups.iter().flat_map(|g| &g.shapes);
        let own_surfaces = desc.instances.iter().filter_map(|i| i.surface.as_ref().map(|s| &s.material));
        if desc.shapes.iter().chain(members).map(|s| &s.material).chain(own_surfaces).any(uses_gltf_sheen) {
            crate::bsdf::prepare_sheen_table();
        }
        let mut shapes = Vec::with_capacity(desc.shapes.len());
        let mut lights = Vec::new();
        let mut media = Vec::new();
        let (triangles, owner) = add_shapes(desc.shapes, &mut shapes, Some(&mut lights), &mut media)?;
        let world = Geometry::new(triangles, owner);

        let (groups, instances, top) = place_instances(desc.groups, desc.instances, &mut shapes, &mut media)?;
        let curves = add_curves(desc.curves, &mut shapes)?;
        let bounds = world.bvh.bounds().union(top.bounds()).union(curves.as_ref().map_or(Aabb::EMPTY, Curves::bounds));

        let (scene_centre, scene_radius) = bounds.bounding_sphere();
        let camera = camera.fit_to_scene(scene_centre, scene_radius);
        for l in desc.lights {
            let light = match l {
                LightDesc::Constant { radiance } => {
                    check_rgb("constant emitter radiance", radiance, None)?;
                    if radiance.is_black() {
                        continue;
                    }
                    Light::Constant(ConstantLight::new(radiance, scene_radius))
                }
                LightDesc::Envmap { image, scale, to_world } if !is_black_map(&image, scale) => {
                    let l = EnvmapLight::new(&image, scale, to_world, scene_radius);
                    Light::Envmap(
                        l.map_err(|message| SceneError::InvalidParameter { what: "envmap emitter".into(), message })?,
                    )
                }
                LightDesc::EqualAreaEnvmap { image, scale, to_world, portal } if !is_black_map(&image, scale) => {
                    let invalid =
                        |message| SceneError::InvalidParameter { what: "equal-area environment map".into(), message };
                    let l = EqualAreaEnvmapLight::new(&image, scale, to_world, scene_radius).map_err(invalid)?;
                    Light::EqualAreaEnvmap(match portal {
                        Some(corners) => l.with_portal(Portal::new(corners).map_err(invalid)?),
                        None => l,
                    })
                }
                // A black map emits nothing and is not a light.
                LightDesc::Envmap { .. } | LightDesc::EqualAreaEnvmap { .. } => continue,
                LightDesc::Point { position, intensity } => {
                    check_rgb("point emitter intensity", intensity, None)?;
                    check_finite("point emitter", "position", &[position])?;
                    if intensity.is_black() {
                        continue;
                    }
                    Light::Point(PointLight::new(position, intensity))
                }
                LightDesc::Goniometric { position, intensity, diagram } => {
                    check_rgb("goniometric light intensity", intensity, None)?;
                    check_finite("goniometric light", "position", &[position])?;
                    if intensity.is_black() {
                        continue;
                    }
                    let l = PointLight::goniometric(position, intensity, diagram);
                    Light::Point(l.ok_or_else(|| SceneError::InvalidParameter {
                        what: "goniometric light".into(),
                        message: "its diagram needs finite values ≥ 0, as many as its side squared".into(),
                    })?)
                }
                LightDesc::Spot { to_world, intensity, cutoff_angle, beam_width, falloff, texture } => {
                    check_rgb("spot emitter intensity", intensity, None)?;
                    if let Some(t) = &texture {
                        check_texture("spot emitter texture", t, None)?;
                        check_no_mesh_attributes("spot emitter texture", t)?;
                    }
                    if intensity.is_black() {
                        continue;
                    }
                    let (cutoff, beam) = (cutoff_angle.to_radians(), beam_width.to_radians());
                    let spot = SpotLight::new(to_world, intensity, cutoff, beam, falloff, texture);
                    Light::Spot(spot.ok_or_else(|| SceneError::InvalidParameter {
                        what: "spot emitter".into(),
                        message: format!(
                            "needs an invertible to_world and angles > 0 (cutoff {cutoff_angle}°, beam {beam_width}°)"
                        ),
                    })?)
                }
                LightDesc::Projector { to_world, image, holds, scale, tan_half_fov } => {
                    check_texture("projector emitter image", &image, None)?;
                    check_no_mesh_attributes("projector emitter image", &image)?;
                    check_rgb("projector emitter scale", Rgb::splat(scale), None)?;
                    if scale == 0.0 || image.max_value() == 0.0 {
                        continue;
                    }
                    let l = ProjectorLight::new(to_world, image, holds, scale, tan_half_fov);
                    Light::Projector(l.ok_or_else(|| SceneError::InvalidParameter {
                        what: "projector emitter".into(),
                        message: format!(
                            "needs an invertible to_world and a field of view in (0°, 180°), found tan {tan_half_fov}"
                        ),
                    })?)
                }
                LightDesc::Directional { direction, irradiance } => {
                    check_rgb("directional emitter irradiance", irradiance, None)?;
                    if irradiance.is_black() {
                        continue;
                    }
                    let l = DirectionalLight::new(direction, irradiance, scene_radius);
                    Light::Directional(l.ok_or_else(|| SceneError::InvalidParameter {
                        what: "directional emitter".into(),
                        message: format!("direction {direction} must be finite and non-zero"),
                    })?)
                }
            };
            lights.push(light);
        }
        let mut environments = lights.iter().enumerate().filter(|(_, l)| l.is_environment()).map(|(i, _)| i as u32);
        let environment = environments.next();
        if environments.next().is_some() {
            return Err(SceneError::InvalidParameter {
                what: "emitters".into(),
                message: "a scene can have only one environment emitter (constant or environment map)".into(),
            });
        }
        let light_selection = LightSelection::new(&lights, desc.integrator.light_sampler);
        if let Some(m) = &desc.camera.medium {
            check_medium("camera", m)?;
        }
        let camera_medium = desc.camera.medium.map(|m| medium_id(&mut media, m));
        let masks = shapes.iter().any(|s| s.material.has_mask());
        let dispersion = shapes.iter().any(|s| s.material.disperses());
        let one_level = instances.is_empty() && curves.is_none();
        let moving = instances.iter().any(|i| i.motion.is_some()) || desc.camera.motion.is_some();

        Ok(Scene {
            camera,
            filter,
            film,
            integrator: desc.integrator,
            sampler: desc.sampler,
            shapes,
            world,
            groups,
            instances,
            top,
            one_level,
            moving,
            curves,
            lights,
            light_selection,
            environment,
            bounds,
            camera_medium,
            media,
            masks,
            dispersion,
        })
    }

    /// Number of triangles placed in the scene, each instance's counted.
    pub fn triangle_count(&self) -> usize {
        let instanced: usize = self.instances.iter().map(|i| self.groups[i.group as usize].triangles).sum();
        self.world.triangles + instanced
    }

    /// Number of round curve segments.
    pub fn curve_segment_count(&self) -> usize {
        self.curves.as_ref().map_or(0, Curves::len)
    }

    /// Number of instances of shape groups.
    pub fn instance_count(&self) -> usize {
        self.instances.len()
    }

    /// Bytes of heap memory held by the acceleration structures and their triangle data (both
    /// levels, the instances included).
    pub fn accel_memory_bytes(&self) -> usize {
        self.world.memory_bytes()
            + self.groups.iter().map(Geometry::memory_bytes).sum::<usize>()
            + self.instances.capacity() * std::mem::size_of::<Instance>()
            + self.top.memory_bytes()
            + self.curves.as_ref().map_or(0, Curves::memory_bytes)
    }

    /// Bounds of all geometry.
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// The media a camera ray starts in.
    pub fn camera_media(&self) -> MediumStack {
        MediumStack::only(crate::medium::CAMERA_BOUNDARY, self.camera_medium)
    }

    /// The medium with index `id` (from a [`MediumStack`]).
    pub fn medium(&self, id: MediumId) -> &Medium {
        &self.media[id as usize]
    }

    /// True when the camera or some instance moves during the shutter interval: camera rays
    /// then take a time in it.
    pub fn moves(&self) -> bool {
        self.moving
    }

    /// True when some shape is a mask, partly or wholly letting light through unchanged.
    pub fn has_masks(&self) -> bool {
        self.masks
    }

    /// True when the surface at `hit` has an index of refraction that varies with wavelength,
    /// so that a path must fix its wavelength there ([`crate::spectrum`]).
    pub fn disperses(&self, hit: &SurfaceHit) -> bool {
        self.dispersion && self.material(hit).disperses()
    }

    /// All emitters.
    pub fn lights(&self) -> &[Light] {
        &self.lights
    }

    /// The closest surface along `ray` within `(0, t_max)`.
    // Always inlined into the path loop, as `Material::at` (BENCHMARKS.md).
    #[inline(always)]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<SurfaceHit> {
        let world = self.world.bvh.closest_hit(ray, t_max);
        if self.one_level {
            // Read where the traversal wrote it: moving the hit into a tuple first copied it
            // in 16-byte pieces straddling its field-by-field stores, a stall per ray.
            return world.as_ref().map(|hit| self.surface_hit(NOT_INSTANCED, hit, ray.time));
        }
        self.intersect_beyond_world(ray, t_max, world)
    }

    /// [`intersect`](Self::intersect) for scenes with instances or curves, given the world
    /// triangles' hit (kept out of line: the one-level path is the hot one).
    #[inline(never)]
    fn intersect_beyond_world(&self, ray: &Ray, t_max: f32, world: Option<BvhHit>) -> Option<SurfaceHit> {
        let mut best = world.map(|hit| (NOT_INSTANCED, hit));
        let t_max = best.map_or(t_max, |(_, h)| h.hit.t);
        // The top level accepts every hit the closure reports (each is nearer than the last),
        // so the last one reported is the nearest.
        self.top.closest_hit(ray, t_max, |i, t_max| {
            let inst = &self.instances[i as usize];
            let h = self.groups[inst.group as usize].bvh.closest_hit(&inst.object_ray(ray), t_max)?;
            best = Some((i, h));
            Some(h.hit.t)
        });
        let t_max = best.map_or(t_max, |(_, h)| h.hit.t);
        if let Some(curves) = &self.curves {
            if let Some((i, h)) = curves.closest_hit(ray, t_max) {
                return Some(curves.surface_hit(ray, i, &h));
            }
        }
        let (instance, hit) = best?;
        Some(self.surface_hit(instance, &hit, ray.time))
    }

    /// True when nothing blocks `ray` within `(0, t_max)`.
    pub fn unoccluded(&self, ray: &Ray, t_max: f32) -> bool {
        let blocked = self.world.bvh.any_hit(ray, t_max);
        if self.one_level || blocked {
            return !blocked;
        }
        self.unoccluded_beyond_world(ray, t_max)
    }

    /// [`unoccluded`](Self::unoccluded) for scenes with instances or curves, once the world's
    /// triangles let the ray through (kept out of line, as `intersect_beyond_world` is).
    #[inline(never)]
    fn unoccluded_beyond_world(&self, ray: &Ray, t_max: f32) -> bool {
        !self.top.any_hit(ray, t_max, |i, t_max| {
            let inst = &self.instances[i as usize];
            self.groups[inst.group as usize].bvh.any_hit(&inst.object_ray(ray), t_max)
        }) && !self.curves.as_ref().is_some_and(|c| c.any_hit(ray, t_max))
    }

    /// The instance `instance` (or none) with its placement at `time` (a moving one's made in
    /// `slot`), and the vertex indices of `shape`'s triangle `tri` in the order it is placed in
    /// world space: a mirroring placement reverses the winding, as [`TriangleMesh::transform`]
    /// does for a flattened copy.
    fn placed_triangle<'a>(
        &'a self,
        instance: u32,
        shape: u32,
        tri: u32,
        time: f32,
        slot: &'a mut Option<Placement>,
    ) -> (Option<(&'a Instance, &'a Placement)>, [u32; 3]) {
        // A curve's shape has no triangles (and no vertex attributes to look up).
        let mut indices = self.shapes[shape as usize].mesh.indices.get(tri as usize).copied().unwrap_or_default();
        let placed = self.instances.get(instance as usize).map(|i| (i, i.placement_at(time, slot)));
        if placed.is_some_and(|(_, p)| p.mirrors()) {
            indices.swap(1, 2);
        }
        (placed, indices)
    }

    /// The surface at a hit of the world's geometry or, for an instance, of its group's
    /// (`found` then in object space).
    fn surface_hit(&self, instance: u32, found: &BvhHit, time: f32) -> SurfaceHit {
        let (member, tri) = Geometry::owner(found.id);
        let hit = &found.hit;
        let mut moved = None;
        let (placed, [i0, i1, i2]) = self.placed_triangle(instance, member, tri, time, &mut moved);
        let placement = placed.map(|(_, p)| p);
        let shape = placed.and_then(|(i, _)| i.shape).unwrap_or(member);
        let s = &self.shapes[shape as usize];
        let mesh = &s.mesh;
        let mut corners = found.corners;
        let (mut b1, mut b2) = (hit.b1, hit.b2);
        let mut normals = mesh.normals.as_ref().map(|ns| [ns[i0 as usize], ns[i1 as usize], ns[i2 as usize]]);
        let placed_sphere;
        let mut sphere = s.sphere.as_ref();
        let object_corners = corners;
        if let Some(m) = placement {
            if m.mirrors() {
                corners.swap(1, 2);
                (b1, b2) = (b2, b1);
            }
            corners = corners.map(|p| m.point(p));
            normals = normals.map(|ns| ns.map(|n| m.normal(n)));
            if let Some((_, to_world)) = sphere {
                let to_world = *m.to_world() * *to_world;
                placed_sphere = (to_world.inverse(), to_world);
                sphere = Some(&placed_sphere);
            }
        }
        let [p0, p1, p2] = corners;
        let b0 = 1.0 - b1 - b2;
        let p = b0 * p0 + b1 * p1 + b2 * p2;
        let n_geometric = (p1 - p0).cross(p2 - p0).normalize();
        let n_shading = match normals {
            Some([n0, n1, n2]) => {
                let n = (b0 * n0 + b1 * n1 + b2 * n2).normalize_or_zero();
                if n == Vec3::ZERO {
                    n_geometric
                } else {
                    n
                }
            }
            None => n_geometric,
        };
        // Texture coordinates: the mesh's; without them pbrt's corner uvs, or Mitsuba's
        // fallback, the barycentrics (b1, b2).
        let tri_uvs = match &mesh.uvs {
            Some(uvs) => Some([uvs[i0 as usize], uvs[i1 as usize], uvs[i2 as usize]]),
            None => s.corner_uv.then_some(CORNER_UVS),
        };
        let uv = tri_uvs.map_or(Vec2::new(b1, b2), |[uv0, uv1, uv2]| b0 * uv0 + b1 * uv1 + b2 * uv2);
        let (mut dpdu, mut dpdv) = triangle_tangents(p0, p1, p2, tri_uvs);
        let (mut uv, mut n_shading) = (uv, n_shading);
        if let Some((to_object, to_world)) = sphere {
            (uv, dpdu, dpdv, n_shading) = sphere_parameterization(p, to_object, to_world, n_shading);
        }
        let mut p_error = triangle_position_error(p0, p1, p2, b0, b1, b2);
        if let Some(m) = placement {
            p_error += placement_error(m, &object_corners, p, p_error);
        }
        SurfaceHit {
            p,
            uv,
            dpdu,
            dpdv,
            p_error,
            n_geometric,
            n_shading,
            t: hit.t,
            shape,
            triangle: tri,
            instance,
            barycentrics: Vec2::new(b1, b2),
            time,
        }
    }

    /// The material of the shape that was hit.
    pub fn material(&self, hit: &SurfaceHit) -> &Material {
        &self.shapes[hit.shape as usize].material
    }

    /// Where textures are evaluated for a hit.
    pub fn texture_context(&self, hit: &SurfaceHit) -> TextureContext {
        let mesh = &self.shapes[hit.shape as usize].mesh;
        let tri = hit.triangle as usize;
        let mut moved = None;
        let (placed, indices) = self.placed_triangle(hit.instance, hit.shape, hit.triangle, hit.time, &mut moved);
        let placement = placed.map(|(_, p)| p);
        let [i0, i1, i2] = indices.map(|i| i as usize);
        let b = hit.barycentrics;
        let vertex_color =
            mesh.vertex_colors.as_ref().map(|cs| cs[i0] * (1.0 - b.x - b.y) + cs[i1] * b.x + cs[i2] * b.y);
        let vertex_alpha = mesh.vertex_alphas.as_ref().map(|a| a[i0] * (1.0 - b.x - b.y) + a[i1] * b.x + a[i2] * b.y);
        let uv1 =
            mesh.uvs1.as_ref().map_or(Vec2::ZERO, |uvs| (1.0 - b.x - b.y) * uvs[i0] + b.x * uvs[i1] + b.y * uvs[i2]);
        // The handedness is the interpolated w's sign (MikkTSpace splits vertices where it
        // changes, so it is constant over a triangle in practice).
        let tangent = mesh.tangents.as_ref().map(|ts| {
            let [t0, t1, t2] = [ts[i0], ts[i1], ts[i2]].map(|t| placement.map_or(t, |m| m.tangent(t)));
            (1.0 - b.x - b.y) * t0 + b.x * t1 + b.y * t2
        });
        TextureContext {
            p: hit.p,
            uv: hit.uv,
            uv1,
            tangent,
            dpdu: hit.dpdu,
            dpdv: hit.dpdv,
            n_geometric: hit.n_geometric,
            vertex_color,
            vertex_alpha,
            face_color: mesh.face_colors.as_ref().map(|cs| cs[tri]),
            wavelength: None,
        }
    }

    /// The media a ray leaving `hit` in direction `w` is inside, `current` being the path's
    /// (see [`crate::medium`]): a nesting interior entered when `w` leaves to the shape's back,
    /// left when it leaves to its front; an interface's medium on the side `w` leaves to;
    /// `current` at shapes that bound no medium.
    #[inline]
    pub fn medium_after(&self, hit: &SurfaceHit, w: Vec3, current: MediumStack) -> MediumStack {
        if self.media.is_empty() {
            return current; // no shape bounds a medium
        }
        let boundary = Boundary::from(hit.instance) << 32 | Boundary::from(hit.shape);
        let back = w.dot(hit.n_geometric) < 0.0;
        match self.shapes[hit.shape as usize].media {
            MediumBoundary::None => current,
            MediumBoundary::Interior(interior) if back => current.enter(boundary, interior),
            MediumBoundary::Interior(_) => current.leave(boundary),
            MediumBoundary::Interface { inside, outside } => {
                MediumStack::only(boundary, if back { inside } else { outside })
            }
        }
    }

    /// The area light of the shape that was hit, with its index.
    pub fn area_light(&self, hit: &SurfaceHit) -> Option<(u32, &AreaLight)> {
        let id = self.shapes[hit.shape as usize].light?;
        match &self.lights[id as usize] {
            Light::Area(l) => Some((id, l)),
            _ => None,
        }
    }

    /// The environment light, with its light index.
    pub fn environment(&self) -> Option<(u32, &Light)> {
        let id = self.environment?;
        Some((id, &self.lights[id as usize]))
    }

    /// Picks a light for the shading point of `q` by the integrator's light sampler.
    #[inline]
    pub fn sample_light(&self, q: &LightQuery, u: f32) -> Option<LightChoice<'_>> {
        self.light_selection.as_ref()?.sample(&self.lights, q, u)
    }

    /// True when `sample_light` chooses among several lights or triangles, and so needs its
    /// random number.
    pub fn light_choice_varies(&self) -> bool {
        self.light_selection.as_ref().is_some_and(|s| s.choices() > 1)
    }

    /// Probability that `sample_light` picks light `index`, not an area light, for `q`.
    pub fn light_pmf(&self, q: &LightQuery, index: u32) -> f32 {
        self.light_selection.as_ref().map_or(0.0, |s| s.pmf(q, index))
    }

    /// The density with which light sampling for `q` (selection and the light's own
    /// solid-angle pdf) finds the point `hit` of area light `id`.
    pub fn area_light_pdf(&self, q: &LightQuery, id: u32, light: &AreaLight, hit: &SurfaceHit) -> f32 {
        self.light_selection.as_ref().map_or(0.0, |s| s.area_pdf(q, id, light, hit.triangle, hit.p, hit.n_geometric))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::chi2_discrete;

    fn emitter(name: &str, size: f32, radiance: Rgb) -> ShapeDesc {
        let mut mesh = TriangleMesh {
            positions: vec![Vec3::ZERO, Vec3::new(size, 0.0, 0.0), Vec3::new(0.0, size, 0.0)],
            ..Default::default()
        };
        mesh.indices.push([0, 1, 2]);
        ShapeDesc {
            parameterization: Parameterization::Mesh,
            name: name.into(),
            mesh,
            material: MaterialDesc::one_sided(BsdfDesc::Diffuse { reflectance: Texture::value(0.5) }),
            emission: Some(Texture::Constant(radiance)),
            two_sided_emission: false,
            media: MediumBoundary::None,
        }
    }

    /// Lights are chosen in proportion to power π·A·avg(L), the environment included, or
    /// uniformly.
    #[test]
    fn light_selection_chi2() {
        let mut desc = cornell_box();
        desc.shapes = vec![
            emitter("a", 1.0, Rgb::splat(1.0)),
            emitter("b", 2.0, Rgb::new(3.0, 0.0, 0.0)),
            emitter("c", 0.5, Rgb::splat(10.0)),
            emitter("black", 1.0, Rgb::BLACK),
        ];
        desc.lights = vec![LightDesc::Constant { radiance: Rgb::splat(0.01) }];
        let mut desc_with_sampler = desc.clone();
        let scene = Scene::new(desc).unwrap();
        assert_eq!(scene.lights().len(), 4, "a black emitter is not a light");
        let r = scene.bounds().bounding_sphere().1;
        let pi = std::f64::consts::PI;
        let expected = [pi * 0.5, pi * 2.0 * 1.0, pi * 0.125 * 10.0, pi * pi * (r as f64).powi(2) * 0.01];
        for (l, e) in scene.lights().iter().zip(expected) {
            assert!((l.power() as f64 - e).abs() < 1e-4 * e, "{} vs {e}", l.power());
        }
        let q = LightQuery { p: Vec3::ONE, n: Vec3::Z };
        chi2_discrete("light_selection", &expected, |u| scene.sample_light(&q, u).unwrap().id as usize, 1_000_000, 1)
            .assert_passed();
        for i in 0..4 {
            let p = scene.light_pmf(&q, i) as f64;
            assert!((p - expected[i as usize] / expected.iter().sum::<f64>()).abs() < 1e-6);
        }

        // The same lights, picked uniformly.
        desc_with_sampler.integrator.light_sampler = LightSampler::Uniform;
        let scene = Scene::new(desc_with_sampler).unwrap();
        chi2_discrete(
            "uniform_light_selection",
            &[1.0; 4],
            |u| scene.sample_light(&q, u).unwrap().id as usize,
            1_000_000,
            1,
        )
        .assert_passed();
        assert!((0..4).all(|i| scene.light_pmf(&q, i) == 0.25));
    }

    #[test]
    fn rejects_non_finite_vertices_and_bad_indices() {
        let mut desc = cornell_box();
        desc.shapes[1].mesh.positions[2].y = f32::NAN;
        let e = Scene::new(desc).unwrap_err().to_string();
        assert!(e.contains("red wall") && e.contains("vertex 2"), "{e}");
        let mut desc = cornell_box();
        desc.shapes[0].mesh.indices[0][1] = 1000;
        assert!(Scene::new(desc).unwrap_err().to_string().contains("1000"));
    }
}
