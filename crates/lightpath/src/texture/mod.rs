//! Textures: spatially varying BSDF and emitter parameters, evaluated at a surface point.

use crate::color::Rgb;
use crate::math::Vec2;

/// Where a texture is evaluated.
#[derive(Clone, Copy, Debug, Default)]
pub struct TextureContext {
    /// Surface texture coordinates (the mesh's, or the barycentrics (b1, b2) without them, as
    /// in Mitsuba).
    pub uv: Vec2,
}

/// The closed set of texture kinds.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    /// The same value everywhere.
    Constant(Rgb),
}

impl Texture {
    /// A constant grey value (a scalar parameter given as a number).
    pub fn value(v: f32) -> Texture {
        Texture::Constant(Rgb::splat(v))
    }
    /// The colour at `ctx`.
    pub fn eval(&self, _ctx: &TextureContext) -> Rgb {
        match self {
            Texture::Constant(c) => *c,
        }
    }
    /// The scalar value at `ctx`: a grey texture's value, a colour's luminance (Mitsuba's
    /// `eval_1`).
    pub fn eval_f32(&self, ctx: &TextureContext) -> f32 {
        let c = self.eval(ctx);
        if c.r == c.g && c.g == c.b {
            c.r
        } else {
            c.luminance()
        }
    }
    /// The value when the texture is constant.
    pub fn constant(&self) -> Option<Rgb> {
        match self {
            Texture::Constant(c) => Some(*c),
        }
    }
    /// The largest channel value the texture can take (for validation and light power).
    pub fn max_value(&self) -> f32 {
        match self {
            Texture::Constant(c) => c.max_component(),
        }
    }
    /// The smallest channel value the texture can take (for validation).
    pub fn min_value(&self) -> f32 {
        match self {
            Texture::Constant(c) => c.r.min(c.g).min(c.b),
        }
    }
    /// The mean value over the texture's domain (for light power estimates).
    pub fn average(&self) -> Rgb {
        match self {
            Texture::Constant(c) => *c,
        }
    }
}
