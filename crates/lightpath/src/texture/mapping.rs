//! Textures looked up at coordinates computed from the surface point instead of its uv:
//! pbrt-v4's `spherical`, `cylindrical` and `planar` texture mappings (`textures.h`), and the
//! unit cubes its 3D checkerboard alternates over.
//!
//! The point is taken to the texture's space by `to_texture` (pbrt's `textureFromRender`, the
//! inverse of the transform at the `Texture` directive), mapped to pbrt's (s, t), and the
//! nested texture is looked up at uv = (s, 1 − t), lightpath's orientation of pbrt's
//! coordinates (its loader stores pbrt uvs with v flipped), so a nested texture built for the
//! identity uv mapping sees pbrt's (s, t).

use super::{Texture, TextureContext};
use crate::color::Rgb;
use crate::math::{Mat4, Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, PI};

/// How a point in texture space becomes (s, t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PointMapping {
    /// s = θ/π from +z, t = φ/2π about +z from +x (φ in [0, 2π)).
    Spherical,
    /// s = (π + atan2(y, x))/2π, t = z.
    Cylindrical,
    /// s = ⌊x⌋ + ⌊y⌋ + ⌊z⌋ + ½, t = ½: a 2D checkerboard over (s, t) alternates between
    /// neighbouring unit cubes, as pbrt-v4's 3D checkerboard does.
    Cubes,
    /// s = ds + p·vs, t = dt + p·vt.
    Planar {
        /// The direction s grows along.
        vs: Vec3,
        /// The direction t grows along.
        vt: Vec3,
        /// The offset of s.
        ds: f32,
        /// The offset of t.
        dt: f32,
    },
}

impl PointMapping {
    /// (s, t) of the texture-space point `p`.
    pub fn st(&self, p: Vec3) -> Vec2 {
        match *self {
            PointMapping::Spherical => {
                let d = p.normalize_or_zero();
                let theta = d.z.clamp(-1.0, 1.0).acos();
                let phi = d.y.atan2(d.x);
                let phi = if phi < 0.0 { phi + 2.0 * PI } else { phi };
                Vec2::new(theta * FRAC_1_PI, phi * (0.5 * FRAC_1_PI))
            }
            PointMapping::Cylindrical => Vec2::new((PI + p.y.atan2(p.x)) * (0.5 * FRAC_1_PI), p.z),
            PointMapping::Cubes => {
                let q = p.floor();
                Vec2::new(q.x + q.y + q.z + 0.5, 0.5)
            }
            PointMapping::Planar { vs, vt, ds, dt } => Vec2::new(ds + p.dot(vs), dt + p.dot(vt)),
        }
    }

    /// Which of s and t wrap around (by 1) as the point goes round the axis.
    fn periodic(&self) -> [bool; 2] {
        match self {
            PointMapping::Spherical => [false, true],
            PointMapping::Cylindrical => [true, false],
            PointMapping::Cubes | PointMapping::Planar { .. } => [false, false],
        }
    }
}

/// A texture looked up through a [`PointMapping`] of the surface point.
#[derive(Clone, Debug, PartialEq)]
pub struct Mapped {
    /// World to texture space.
    pub to_texture: Mat4,
    /// The point's mapping to (s, t).
    pub mapping: PointMapping,
    /// The texture looked up at uv = (s, 1 − t).
    pub texture: Texture,
}

impl Mapped {
    fn uv(&self, p: Vec3) -> Vec2 {
        let st = self.mapping.st(self.to_texture.transform_point3(p));
        Vec2::new(st.x, 1.0 - st.y)
    }

    fn at(&self, ctx: &TextureContext) -> TextureContext {
        TextureContext { uv: self.uv(ctx.p), ..*ctx }
    }

    /// The colour at `ctx`.
    pub fn eval(&self, ctx: &TextureContext) -> Rgb {
        self.texture.eval(&self.at(ctx))
    }

    /// The scalar value at `ctx`.
    pub fn eval_f32(&self, ctx: &TextureContext) -> f32 {
        self.texture.eval_f32(&self.at(ctx))
    }

    /// The gradient along the surface's (u, v): the nested texture's gradient in its
    /// coordinates times their derivatives along ∂p/∂u and ∂p/∂v (central differences, a
    /// wrapping coordinate's jump at its seam taken out).
    pub fn eval_f32_grad(&self, ctx: &TextureContext) -> Vec2 {
        let inner = self.at(ctx);
        let g = self.texture.eval_f32_grad(&inner);
        let periodic = self.mapping.periodic();
        let h = 1e-3;
        let derivative = |dp: Vec3| {
            let mut d = self.uv(ctx.p + dp * h) - self.uv(ctx.p - dp * h);
            for (k, wraps) in periodic.into_iter().enumerate() {
                if wraps {
                    d[k] -= d[k].round();
                }
            }
            d / (2.0 * h)
        };
        let (du, dv) = (derivative(ctx.dpdu), derivative(ctx.dpdv));
        Vec2::new(g.dot(du), g.dot(dv))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    fn close(a: Vec2, b: Vec2) -> bool {
        (a - b).abs().max_element() < 1e-6
    }

    /// `Cubes` numbers the unit cubes so that a 2D checkerboard over (s, t) alternates
    /// between neighbouring cubes.
    #[test]
    fn cubes_alternate_in_parity() {
        let parity = |x: f32, y: f32, z: f32| {
            let st = PointMapping::Cubes.st(Vec3::new(x, y, z));
            (st.x.floor() as i64 + st.y.floor() as i64).rem_euclid(2)
        };
        assert_eq!(parity(0.2, 0.2, 0.2), 0);
        assert_eq!(parity(1.2, 0.2, 0.2), 1);
        assert_eq!(parity(1.2, 1.2, 0.2), 0);
        assert_eq!(parity(-0.2, 0.2, 0.2), 1, "⌊−0.2⌋ = −1: odd");
        assert_eq!(parity(-0.2, -0.2, 5.7), 1);
    }

    /// pbrt-v4's formulas at points whose angles are known.
    #[test]
    fn mappings_follow_pbrt() {
        let s = PointMapping::Spherical;
        assert!(close(s.st(Vec3::new(0.0, 0.0, 2.0)), Vec2::new(0.0, 0.0)));
        assert!(close(s.st(Vec3::new(3.0, 0.0, 0.0)), Vec2::new(0.5, 0.0)));
        assert!(close(s.st(Vec3::new(0.0, 1.0, 0.0)), Vec2::new(0.5, 0.25)));
        assert!(close(s.st(Vec3::new(0.0, -1.0, -1.0)), Vec2::new(0.75, 0.75)));
        let c = PointMapping::Cylindrical;
        assert!(close(c.st(Vec3::new(1.0, 0.0, 0.3)), Vec2::new(0.5, 0.3)));
        assert!(close(c.st(Vec3::new(0.0, -2.0, -1.0)), Vec2::new(0.25, -1.0)));
        let p = PointMapping::Planar { vs: Vec3::new(1.0, 0.0, 1.0), vt: Vec3::Y, ds: 0.5, dt: -1.0 };
        assert!(close(p.st(Vec3::new(1.0, 2.0, 3.0)), Vec2::new(4.5, 1.0)));
    }

    /// The nested texture sees uv = (s, 1 − t) of the point taken to texture space, and the
    /// gradient along the surface's (u, v) is the finite difference of the lookups.
    #[test]
    fn mapped_lookups_and_their_gradient() {
        // A nested texture that shows its uv: bilinear over the unit square, corners 0, 1, 0, 1
        // in u, plus 2 along v.
        let corners = [Rgb::splat(0.0), Rgb::splat(1.0), Rgb::splat(2.0), Rgb::splat(3.0)];
        let show_uv = Texture::Bilerp(Arc::new(super::super::Bilerp { corners, to_st: Default::default() }));
        let to_texture = Mat4::from_translation(Vec3::new(-1.0, 0.0, 0.0)); // texture space at x = 1
        let planar = PointMapping::Planar { vs: Vec3::X, vt: Vec3::Z, ds: 0.25, dt: 0.0 };
        let m = Texture::Mapped(Arc::new(Mapped { to_texture, mapping: planar, texture: show_uv }));
        let ctx = |p: Vec3| TextureContext { p, dpdu: Vec3::new(0.5, 0.0, 0.0), dpdv: Vec3::Z, ..Default::default() };
        // p = (1.2, 0, 0.1): (s, t) = (0.25 + 0.2, 0.1), looked up at (0.45, 0.9): 0.45 + 2·0.9.
        assert!((m.eval_f32(&ctx(Vec3::new(1.2, 0.0, 0.1))) - (0.45 + 1.8)).abs() < 1e-5);
        let p = Vec3::new(1.3, 0.0, 0.2);
        let g = m.eval_f32_grad(&ctx(p));
        // Along u the point moves 0.5 in x (s by 0.5); along v it moves 1 in z (t by 1, the
        // lookup's v by −1, the value by −2).
        // Central differences over ±10⁻³ of f32 lookups near 2: rounding of ~2·2⁻²³·2.3 per
        // lookup over 2·10⁻³ gives errors up to ~5·10⁻⁴ (the formula's own error is nil: the
        // lookups are linear here).
        assert!((g - Vec2::new(0.5, -2.0)).abs().max_element() < 1e-3, "{g}");
        // A spherical mapping's t wraps at φ = 0: the gradient there is not the seam's jump.
        let sphere = Texture::Mapped(Arc::new(Mapped {
            to_texture: Mat4::IDENTITY,
            mapping: PointMapping::Spherical,
            texture: Texture::Bilerp(Arc::new(super::super::Bilerp { corners, to_st: Default::default() })),
        }));
        let at_seam = TextureContext { p: Vec3::X, dpdu: Vec3::Y, dpdv: Vec3::Z, ..Default::default() };
        let g = sphere.eval_f32_grad(&at_seam);
        // Along +y at the equator φ grows at 1/(2π) per unit: t does, the lookup's v falls.
        assert!((g.x - (-2.0 / (2.0 * PI))).abs() < 1e-3, "{g}");
    }
}
