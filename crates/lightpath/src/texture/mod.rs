//! Textures: spatially varying BSDF and emitter parameters, evaluated at a surface point.
//!
//! Mitsuba 3 semantics throughout: a texture is looked up at the surface's `(u, v)` after an
//! optional affine `to_uv` transform; bitmaps are bilinearly interpolated between texel
//! centres by default; a colour texture asked for a scalar returns its luminance. pbrt-v4's
//! `scale` and `mix` textures combine others ([`Scaled`], [`Mixed`]), its spherical,
//! cylindrical and planar mappings look textures up at coordinates of the point ([`Mapped`]),
//! and its noise and dots textures are computed at each point ([`Procedural`], on
//! [`noise`]).

mod bitmap;
mod checkerboard;
mod combine;
mod mapping;
pub mod noise;
mod procedural;

pub use bitmap::{srgb_to_linear, BitmapError, BitmapTexture, FilterType, WrapMode, MAX_TEXELS};
#[cfg(test)]
pub(crate) use checkerboard::two_colours;
pub use checkerboard::Checkerboard;
pub use combine::{Bilerp, DirectionMix, Mixed, Product, Scaled};
pub use mapping::{Mapped, PointMapping};
pub use procedural::{inside_polka_dot, Octaves, Procedural, Solid};

use crate::color::Rgb;
use crate::math::{Vec2, Vec3, Vec4};
use std::sync::Arc;

/// Which of a surface's texture-coordinate sets a lookup reads (glTF's `texCoord`; Mitsuba
/// meshes have only the first).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum UvSet {
    /// The mesh's `uvs` (or the barycentric fallback).
    #[default]
    First,
    /// The mesh's `uvs1` (glTF's `TEXCOORD_1`).
    Second,
}

/// Where a texture is evaluated, with the local surface geometry that normal and bump maps
/// need to build their perturbed frames.
#[derive(Clone, Copy, Debug, Default)]
pub struct TextureContext {
    /// The surface point, in world space (for textures mapped from it, [`Mapped`]).
    pub p: Vec3,
    /// Surface texture coordinates (the mesh's, or the barycentrics (b1, b2) without them, as
    /// in Mitsuba).
    pub uv: Vec2,
    /// The second texture-coordinate set, where the mesh has one (zero otherwise).
    pub uv1: Vec2,
    /// The mesh's interpolated vertex tangent (xyz, handedness w = ±1), where it has
    /// tangents: the shading frame's first axis, instead of ∂p/∂u.
    pub tangent: Option<Vec4>,
    /// ∂p/∂u, the surface position's derivative along u (world space, not normalised; for a
    /// mesh without usable texture coordinates, the edge p1 − p0 as in Mitsuba).
    pub dpdu: Vec3,
    /// ∂p/∂v (world space, not normalised; without texture coordinates, the edge p2 − p0).
    pub dpdv: Vec3,
    /// Unit geometric normal (front side), which orients bump-mapped normals.
    pub n_geometric: Vec3,
    /// The mesh's vertex colour interpolated at the point, if it has vertex colours.
    pub vertex_color: Option<Rgb>,
    /// The mesh's vertex alpha interpolated at the point, if it has vertex alphas.
    pub vertex_alpha: Option<f32>,
    /// The colour of the mesh face containing the point, if it has face colours.
    pub face_color: Option<Rgb>,
    /// The path's wavelength in nm, once a surface whose index varies with it has fixed one
    /// ([`crate::spectrum`]); such surfaces read their index there.
    pub wavelength: Option<f32>,
}

impl TextureContext {
    /// A context at `uv` with no surface geometry (for textures that only need `uv`).
    pub fn at_uv(uv: Vec2) -> TextureContext {
        TextureContext { uv, ..Default::default() }
    }
    /// The texture coordinates of `set`.
    pub fn uv_of(&self, set: UvSet) -> Vec2 {
        match set {
            UvSet::First => self.uv,
            UvSet::Second => self.uv1,
        }
    }
}

/// A 2D affine map of texture coordinates, `uv' = M·uv + t` (Mitsuba's `to_uv`, a 3×3
/// homogeneous matrix whose last row is (0, 0, 1)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    /// Rows of the 2×3 matrix `[M | t]`.
    pub rows: [[f32; 3]; 2],
}

impl Default for UvTransform {
    fn default() -> Self {
        UvTransform::IDENTITY
    }
}

impl UvTransform {
    /// The identity.
    pub const IDENTITY: UvTransform = UvTransform { rows: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] };
    /// Scales u and v by `s` and then offsets them by `t`.
    pub fn scale_offset(s: Vec2, t: Vec2) -> UvTransform {
        UvTransform { rows: [[s.x, 0.0, t.x], [0.0, s.y, t.y]] }
    }
    /// The transformed coordinates.
    pub fn apply(&self, uv: Vec2) -> Vec2 {
        let [a, b] = self.rows;
        Vec2::new(a[0] * uv.x + a[1] * uv.y + a[2], b[0] * uv.x + b[1] * uv.y + b[2])
    }
    /// True for the identity map.
    pub fn is_identity(&self) -> bool {
        *self == UvTransform::IDENTITY
    }
}

/// The mesh attributes a [`Texture::MeshAttribute`] can read (Mitsuba's attribute names).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshAttribute {
    /// `vertex_color`: per-vertex colours, interpolated with the barycentrics.
    VertexColor,
    /// `face_color`: one colour per face.
    FaceColor,
    /// glTF's `COLOR_0` alpha, per vertex, interpolated (grey); 1 where the mesh lacks it.
    VertexAlpha,
}

impl MeshAttribute {
    /// The attribute's value at `ctx`, black where the mesh lacks it.
    fn eval(self, ctx: &TextureContext) -> Rgb {
        let v = match self {
            MeshAttribute::VertexColor => ctx.vertex_color,
            MeshAttribute::FaceColor => ctx.face_color,
            MeshAttribute::VertexAlpha => return Rgb::splat(ctx.vertex_alpha.unwrap_or(1.0)),
        };
        v.unwrap_or(Rgb::BLACK)
    }
}

/// The closed set of texture kinds.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    /// The same value everywhere.
    Constant(Rgb),
    /// An image (Mitsuba `bitmap`).
    Bitmap(Arc<BitmapTexture>),
    /// Two alternating textures on a grid of squares (Mitsuba `checkerboard`).
    Checkerboard(Arc<Checkerboard>),
    /// A mesh attribute at the point, times `scale` (Mitsuba `mesh_attribute`).
    MeshAttribute {
        /// Which attribute.
        attribute: MeshAttribute,
        /// Factor on its value.
        scale: f32,
    },
    /// A texture times a scalar texture (pbrt-v4 `scale`).
    Scaled(Arc<Scaled>),
    /// Two textures interpolated by a scalar texture (pbrt-v4 `mix`).
    Mixed(Arc<Mixed>),
    /// Two colour textures multiplied channel by channel.
    Product(Arc<Product>),
    /// Two textures interpolated by the surface's alignment with a direction (pbrt-v4
    /// `directionmix`).
    DirectionMix(Arc<DirectionMix>),
    /// Four values interpolated bilinearly over the texture square (pbrt-v4 `bilerp`).
    Bilerp(Arc<Bilerp>),
    /// A texture looked up at coordinates mapped from the surface point (pbrt-v4's
    /// `spherical`, `cylindrical` and `planar` mappings).
    Mapped(Arc<Mapped>),
    /// Textures computed at each point: pbrt-v4's noise patterns and polka dots, and the
    /// step of a texture at a cutoff (glTF's alpha MASK).
    Procedural(Arc<Procedural>),
}

impl Texture {
    /// A constant grey value (a scalar parameter given as a number).
    pub fn value(v: f32) -> Texture {
        Texture::Constant(Rgb::splat(v))
    }
    /// The colour at `ctx`.
    pub fn eval(&self, ctx: &TextureContext) -> Rgb {
        match self {
            Texture::Constant(c) => *c,
            Texture::Bitmap(b) => b.eval(ctx.uv_of(b.uv_set())),
            Texture::Checkerboard(c) => c.eval(ctx),
            Texture::MeshAttribute { attribute, scale } => attribute.eval(ctx) * *scale,
            Texture::Scaled(s) => s.eval(ctx),
            Texture::Mixed(m) => m.eval(ctx),
            Texture::Product(p) => p.eval(ctx),
            Texture::DirectionMix(m) => m.eval(ctx),
            Texture::Bilerp(b) => b.eval(ctx),
            Texture::Mapped(m) => m.eval(ctx),
            Texture::Procedural(p) => p.eval(ctx),
        }
    }
    /// The scalar value at `ctx`: a grey texture's value, a colour's luminance (Mitsuba's
    /// `eval_1`).
    pub fn eval_f32(&self, ctx: &TextureContext) -> f32 {
        match self {
            Texture::Constant(c) => {
                if c.r == c.g && c.g == c.b {
                    c.r
                } else {
                    c.luminance()
                }
            }
            Texture::Bitmap(b) => b.eval_f32(ctx.uv_of(b.uv_set())),
            Texture::Checkerboard(c) => c.eval_f32(ctx),
            // A grey attribute (a vertex alpha) is its value, exactly, as for constants.
            Texture::MeshAttribute { .. } => {
                let c = self.eval(ctx);
                if c.r == c.g && c.g == c.b {
                    c.r
                } else {
                    c.luminance()
                }
            }
            Texture::Scaled(s) => s.eval_f32(ctx),
            Texture::Mixed(m) => m.eval_f32(ctx),
            Texture::Product(p) => p.eval_f32(ctx),
            Texture::DirectionMix(m) => m.eval_f32(ctx),
            Texture::Bilerp(b) => b.eval_f32(ctx),
            Texture::Mapped(m) => m.eval_f32(ctx),
            Texture::Procedural(p) => p.eval_f32(ctx),
        }
    }
    /// The gradient (∂/∂u, ∂/∂v) of [`eval_f32`](Self::eval_f32) at `ctx` (Mitsuba's
    /// `eval_1_grad`, what `bumpmap` differentiates): zero for constants and for the piecewise
    /// constant checkerboard and nearest-neighbour bitmaps.
    pub fn eval_f32_grad(&self, ctx: &TextureContext) -> Vec2 {
        match self {
            // Mesh attributes vary per triangle, not along uv.
            Texture::Constant(_) | Texture::Checkerboard(_) | Texture::MeshAttribute { .. } => Vec2::ZERO,
            Texture::Bitmap(b) => b.eval_f32_grad(ctx.uv_of(b.uv_set())),
            Texture::Scaled(s) => s.eval_f32_grad(ctx),
            Texture::Mixed(m) => m.eval_f32_grad(ctx),
            Texture::Product(p) => p.eval_f32_grad(ctx),
            Texture::DirectionMix(m) => m.eval_f32_grad(ctx),
            Texture::Bilerp(b) => b.eval_f32_grad(ctx),
            Texture::Mapped(m) => m.eval_f32_grad(ctx),
            Texture::Procedural(p) => p.eval_f32_grad(ctx),
        }
    }
    /// The value when the texture is constant.
    pub fn constant(&self) -> Option<Rgb> {
        match self {
            Texture::Constant(c) => Some(*c),
            Texture::Bitmap(_) | Texture::MeshAttribute { .. } => None,
            Texture::Checkerboard(c) => match (c.color0.constant(), c.color1.constant()) {
                (Some(a), Some(b)) if a == b => Some(a),
                _ => None,
            },
            Texture::Scaled(s) => Some(s.tex.constant()? * s.scale.constant_f32()?),
            Texture::Mixed(m) => {
                let a = m.amount.constant_f32()?;
                Some(m.tex1.constant()? * (1.0 - a) + m.tex2.constant()? * a)
            }
            Texture::Product(p) => Some(p.a.constant()? * p.b.constant()?),
            Texture::DirectionMix(m) => match (m.tex1.constant(), m.tex2.constant()) {
                (Some(a), Some(b)) if a == b => Some(a),
                _ => None,
            },
            Texture::Bilerp(b) => b.corners.iter().all(|&c| c == b.corners[0]).then_some(b.corners[0]),
            Texture::Mapped(m) => m.texture.constant(),
            Texture::Procedural(p) => p.constant(),
        }
    }
    /// The scalar value when the texture is constant.
    fn constant_f32(&self) -> Option<f32> {
        self.constant().map(|c| Texture::Constant(c).eval_f32(&TextureContext::default()))
    }
    /// The largest channel value the texture can take (for validation and light power). A
    /// mesh attribute's values are not known before it meets a mesh: it is taken to span
    /// `[0, scale]`, colours in [0, 1] as Mitsuba expects them.
    pub fn max_value(&self) -> f32 {
        match self {
            Texture::Constant(c) => c.max_component(),
            Texture::MeshAttribute { scale, .. } => scale.max(0.0),
            Texture::Bitmap(b) => b.max_value(),
            Texture::Checkerboard(c) => c.color0.max_value().max(c.color1.max_value()),
            Texture::Scaled(s) => s.range().1,
            Texture::Mixed(m) => m.range().1,
            Texture::Product(p) => p.range().1,
            Texture::DirectionMix(m) => m.range().1,
            Texture::Bilerp(b) => b.range().1,
            Texture::Mapped(m) => m.texture.max_value(),
            Texture::Procedural(p) => p.range().1,
        }
    }
    /// The smallest channel value the texture can take (for validation).
    pub fn min_value(&self) -> f32 {
        match self {
            Texture::Constant(c) => c.r.min(c.g).min(c.b),
            Texture::MeshAttribute { scale, .. } => scale.min(0.0),
            Texture::Bitmap(b) => b.min_value(),
            Texture::Checkerboard(c) => c.color0.min_value().min(c.color1.min_value()),
            Texture::Scaled(s) => s.range().0,
            Texture::Mixed(m) => m.range().0,
            Texture::Product(p) => p.range().0,
            Texture::DirectionMix(m) => m.range().0,
            Texture::Bilerp(b) => b.range().0,
            Texture::Mapped(m) => m.texture.min_value(),
            Texture::Procedural(p) => p.range().0,
        }
    }
    /// The mean value over the texture's domain (for light power estimates; a mesh
    /// attribute's is taken to be the middle of its assumed range).
    pub fn average(&self) -> Rgb {
        match self {
            Texture::Constant(c) => *c,
            Texture::MeshAttribute { scale, .. } => Rgb::splat(0.5 * scale),
            Texture::Bitmap(b) => b.average(),
            Texture::Checkerboard(c) => (c.color0.average() + c.color1.average()) * 0.5,
            Texture::Scaled(s) => s.average(),
            Texture::Mixed(m) => m.average(),
            Texture::Product(p) => p.average(),
            Texture::DirectionMix(m) => m.average(),
            Texture::Bilerp(b) => b.average(),
            // Over the mapped coordinates' square, as a uv lookup's.
            Texture::Mapped(m) => m.texture.average(),
            Texture::Procedural(p) => p.average(),
        }
    }
    /// True when the texture reads mesh attributes, itself or nested.
    pub fn uses_mesh_attributes(&self) -> bool {
        match self {
            Texture::MeshAttribute { .. } => true,
            Texture::Checkerboard(c) => c.color0.uses_mesh_attributes() || c.color1.uses_mesh_attributes(),
            Texture::Scaled(s) => s.tex.uses_mesh_attributes() || s.scale.uses_mesh_attributes(),
            Texture::Mixed(m) => [&m.tex1, &m.tex2, &m.amount].iter().any(|t| t.uses_mesh_attributes()),
            Texture::Product(p) => p.a.uses_mesh_attributes() || p.b.uses_mesh_attributes(),
            Texture::DirectionMix(m) => m.tex1.uses_mesh_attributes() || m.tex2.uses_mesh_attributes(),
            Texture::Mapped(m) => m.texture.uses_mesh_attributes(),
            Texture::Procedural(p) => p.uses_mesh_attributes(),
            Texture::Constant(_) | Texture::Bitmap(_) | Texture::Bilerp(_) => false,
        }
    }
}
