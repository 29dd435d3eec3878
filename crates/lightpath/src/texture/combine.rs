//! Textures made of other textures or values: pbrt-v4's `scale` (a texture times a scalar
//! texture), `mix` (a linear interpolation of two textures by a scalar texture),
//! `directionmix` (the same by the surface's alignment with a direction) and `bilerp` (four
//! values interpolated over the texture square), and the channel-wise product of two colour
//! textures (glTF's base colour times `COLOR_0`).
//!
//! Semantics (pbrt-v4 `textures.h`, `ScaledTexture` and `MixTexture`): a colour lookup is
//! `tex(p) · scale(p)` and `(1 − amount(p)) · tex1(p) + amount(p) · tex2(p)`, where `scale` and
//! `amount` are scalar lookups; a scalar lookup applies the same formula to the scalar lookups
//! of `tex`, `tex1` and `tex2`. `amount` is not clamped, as in pbrt.

use super::{Texture, TextureContext, UvTransform};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};

/// `tex · scale` (pbrt-v4's `scale` texture).
#[derive(Clone, Debug, PartialEq)]
pub struct Scaled {
    /// The scaled texture.
    pub tex: Texture,
    /// The factor (scalar lookup).
    pub scale: Texture,
}

/// `a · b` channel by channel (glTF's base colour factor and texture times the vertex colour).
#[derive(Clone, Debug, PartialEq)]
pub struct Product {
    /// The first factor.
    pub a: Texture,
    /// The second factor.
    pub b: Texture,
}

/// `(1 − amount) · tex1 + amount · tex2` (pbrt-v4's `mix` texture).
#[derive(Clone, Debug, PartialEq)]
pub struct Mixed {
    /// The texture at `amount = 0`.
    pub tex1: Texture,
    /// The texture at `amount = 1`.
    pub tex2: Texture,
    /// The interpolation weight (scalar lookup).
    pub amount: Texture,
}

/// `a · tex1 + (1 − a) · tex2` with `a = |n · dir|`, `n` the geometric normal (pbrt-v4's
/// `directionmix`: `tex1` where the surface faces along `dir`, `tex2` where it is edge-on).
#[derive(Clone, Debug, PartialEq)]
pub struct DirectionMix {
    /// The texture facing `dir`.
    pub tex1: Texture,
    /// The texture at right angles to it.
    pub tex2: Texture,
    /// The unit direction, in world space.
    pub dir: Vec3,
}

/// pbrt-v4's `bilerp`: four values at the corners of the (s, t) unit square, interpolated
/// bilinearly, `(s, t) = to_st(uv)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Bilerp {
    /// The values at (s, t) = (0, 0), (1, 0), (0, 1), (1, 1) (pbrt's `v00`, `v10`, `v01`, `v11`).
    pub corners: [Rgb; 4],
    /// Texture coordinates to (s, t).
    pub to_st: UvTransform,
}

/// The smallest and largest of `f` over the corners of a box of arguments: the range of a
/// function that is linear in each argument separately (products and interpolations).
fn corner_range(corners: impl Iterator<Item = f32>) -> (f32, f32) {
    corners.fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)))
}

fn range(t: &Texture) -> [f32; 2] {
    [t.min_value(), t.max_value()]
}

impl Scaled {
    /// The colour at `ctx`.
    pub fn eval(&self, ctx: &TextureContext) -> Rgb {
        self.tex.eval(ctx) * self.scale.eval_f32(ctx)
    }
    /// The scalar value at `ctx`.
    pub fn eval_f32(&self, ctx: &TextureContext) -> f32 {
        self.tex.eval_f32(ctx) * self.scale.eval_f32(ctx)
    }
    /// The gradient of [`eval_f32`](Self::eval_f32) along (u, v) (the product rule).
    pub fn eval_f32_grad(&self, ctx: &TextureContext) -> Vec2 {
        self.tex.eval_f32_grad(ctx) * self.scale.eval_f32(ctx) + self.scale.eval_f32_grad(ctx) * self.tex.eval_f32(ctx)
    }
    /// The range of channel values: the product of the two ranges.
    pub fn range(&self) -> (f32, f32) {
        let (t, s) = (range(&self.tex), range(&self.scale));
        corner_range(t.into_iter().flat_map(|a| s.map(|b| a * b)))
    }
    /// The product of the means (exact when either factor is constant; an estimate otherwise,
    /// used only for light power).
    pub fn average(&self) -> Rgb {
        self.tex.average() * self.scale.average().luminance()
    }
}

impl Product {
    /// The colour at `ctx`.
    pub fn eval(&self, ctx: &TextureContext) -> Rgb {
        self.a.eval(ctx) * self.b.eval(ctx)
    }
    /// The scalar value at `ctx`: the product of the scalar lookups (the luminance of the
    /// colour product when either factor is grey).
    pub fn eval_f32(&self, ctx: &TextureContext) -> f32 {
        self.a.eval_f32(ctx) * self.b.eval_f32(ctx)
    }
    /// The gradient of [`eval_f32`](Self::eval_f32) along (u, v) (the product rule).
    pub fn eval_f32_grad(&self, ctx: &TextureContext) -> Vec2 {
        self.a.eval_f32_grad(ctx) * self.b.eval_f32(ctx) + self.b.eval_f32_grad(ctx) * self.a.eval_f32(ctx)
    }
    /// The range of channel values: the product of the two ranges.
    pub fn range(&self) -> (f32, f32) {
        let (a, b) = (range(&self.a), range(&self.b));
        corner_range(a.into_iter().flat_map(|x| b.map(|y| x * y)))
    }
    /// The product of the means (exact when either factor is constant; an estimate otherwise,
    /// used only for light power).
    pub fn average(&self) -> Rgb {
        self.a.average() * self.b.average()
    }
}

impl Mixed {
    /// The colour at `ctx`; a texture whose weight is 0 is not evaluated, as in pbrt.
    pub fn eval(&self, ctx: &TextureContext) -> Rgb {
        let a = self.amount.eval_f32(ctx);
        let t1 = if a != 1.0 { self.tex1.eval(ctx) * (1.0 - a) } else { Rgb::BLACK };
        let t2 = if a != 0.0 { self.tex2.eval(ctx) * a } else { Rgb::BLACK };
        t1 + t2
    }
    /// The scalar value at `ctx`.
    pub fn eval_f32(&self, ctx: &TextureContext) -> f32 {
        let a = self.amount.eval_f32(ctx);
        let t1 = if a != 1.0 { self.tex1.eval_f32(ctx) * (1.0 - a) } else { 0.0 };
        let t2 = if a != 0.0 { self.tex2.eval_f32(ctx) * a } else { 0.0 };
        t1 + t2
    }
    /// The gradient of [`eval_f32`](Self::eval_f32) along (u, v).
    pub fn eval_f32_grad(&self, ctx: &TextureContext) -> Vec2 {
        let a = self.amount.eval_f32(ctx);
        let (t1, t2) = (self.tex1.eval_f32(ctx), self.tex2.eval_f32(ctx));
        self.tex1.eval_f32_grad(ctx) * (1.0 - a)
            + self.tex2.eval_f32_grad(ctx) * a
            + self.amount.eval_f32_grad(ctx) * (t2 - t1)
    }
    /// The range of channel values over the corners of the three ranges.
    pub fn range(&self) -> (f32, f32) {
        let (t1, t2, a) = (range(&self.tex1), range(&self.tex2), range(&self.amount));
        corner_range(t1.into_iter().flat_map(|x| t2.into_iter().flat_map(move |y| a.map(|w| (1.0 - w) * x + w * y))))
    }
    /// The interpolation of the means by the mean weight (exact for a constant weight; an
    /// estimate otherwise, used only for light power).
    pub fn average(&self) -> Rgb {
        let a = self.amount.average().luminance();
        self.tex1.average() * (1.0 - a) + self.tex2.average() * a
    }
}

impl DirectionMix {
    fn weight(&self, ctx: &TextureContext) -> f32 {
        ctx.n_geometric.dot(self.dir).abs()
    }
    /// The colour at `ctx`; a texture whose weight is 0 is not evaluated, as in pbrt.
    pub fn eval(&self, ctx: &TextureContext) -> Rgb {
        let a = self.weight(ctx);
        let t1 = if a != 0.0 { self.tex1.eval(ctx) * a } else { Rgb::BLACK };
        let t2 = if a != 1.0 { self.tex2.eval(ctx) * (1.0 - a) } else { Rgb::BLACK };
        t1 + t2
    }
    /// The scalar value at `ctx`.
    pub fn eval_f32(&self, ctx: &TextureContext) -> f32 {
        let a = self.weight(ctx);
        let t1 = if a != 0.0 { self.tex1.eval_f32(ctx) * a } else { 0.0 };
        let t2 = if a != 1.0 { self.tex2.eval_f32(ctx) * (1.0 - a) } else { 0.0 };
        t1 + t2
    }
    /// The gradient along (u, v), the weight held fixed (it follows the normal, not uv).
    pub fn eval_f32_grad(&self, ctx: &TextureContext) -> Vec2 {
        let a = self.weight(ctx);
        self.tex1.eval_f32_grad(ctx) * a + self.tex2.eval_f32_grad(ctx) * (1.0 - a)
    }
    /// Between the two textures' ranges.
    pub fn range(&self) -> (f32, f32) {
        corner_range(range(&self.tex1).into_iter().chain(range(&self.tex2)))
    }
    /// The mean of the two means (an estimate, used only for light power).
    pub fn average(&self) -> Rgb {
        (self.tex1.average() + self.tex2.average()) * 0.5
    }
}

impl Bilerp {
    /// The colour at `ctx`.
    pub fn eval(&self, ctx: &TextureContext) -> Rgb {
        let st = self.to_st.apply(ctx.uv);
        let [v00, v10, v01, v11] = self.corners;
        (v00 * (1.0 - st.x) + v10 * st.x) * (1.0 - st.y) + (v01 * (1.0 - st.x) + v11 * st.x) * st.y
    }
    /// The scalar value at `ctx` (grey corners' value, or the colour's luminance).
    pub fn eval_f32(&self, ctx: &TextureContext) -> f32 {
        Texture::Constant(self.eval(ctx)).eval_f32(ctx)
    }
    /// The gradient along (u, v): the (s, t) derivatives carried through `to_st`.
    pub fn eval_f32_grad(&self, ctx: &TextureContext) -> Vec2 {
        let st = self.to_st.apply(ctx.uv);
        let [v00, v10, v01, v11] = self.corners.map(|c| Texture::Constant(c).eval_f32(ctx));
        let d_s = (v10 - v00) * (1.0 - st.y) + (v11 - v01) * st.y;
        let d_t = (v01 - v00) * (1.0 - st.x) + (v11 - v10) * st.x;
        let [a, b] = self.to_st.rows;
        Vec2::new(d_s * a[0] + d_t * b[0], d_s * a[1] + d_t * b[1])
    }
    /// The corners' range (inside the square; beyond it the interpolation extrapolates).
    pub fn range(&self) -> (f32, f32) {
        corner_range(self.corners.iter().flat_map(|c| [c.r, c.g, c.b]))
    }
    /// The mean over the square.
    pub fn average(&self) -> Rgb {
        self.corners.iter().fold(Rgb::BLACK, |a, &c| a + c) * 0.25
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::{two_colours as checker, UvTransform};
    use std::sync::Arc;

    fn at(u: f32) -> TextureContext {
        TextureContext::at_uv(Vec2::new(u, 0.25))
    }

    /// pbrt-v4's bilerp: the corner values at the corners of the (s, t) square and their
    /// bilinear blend inside, through the uv map; the gradient is the finite difference's.
    #[test]
    fn bilerp_interpolates_the_corners() {
        let corners = [Rgb::splat(0.0), Rgb::splat(1.0), Rgb::splat(2.0), Rgb::new(4.0, 5.0, 6.0)];
        // (s, t) = (2u, 1 − v): a map like the pbrt loader's flip of v.
        let to_st = UvTransform { rows: [[2.0, 0.0, 0.0], [0.0, -1.0, 1.0]] };
        let b = Texture::Bilerp(Arc::new(Bilerp { corners, to_st }));
        let at = |u: f32, v: f32| TextureContext::at_uv(Vec2::new(u, v));
        assert_eq!(b.eval(&at(0.0, 1.0)), corners[0]);
        assert_eq!(b.eval(&at(0.5, 1.0)), corners[1]);
        assert_eq!(b.eval(&at(0.0, 0.0)), corners[2]);
        assert_eq!(b.eval(&at(0.5, 0.0)), corners[3]);
        assert_eq!(b.eval(&at(0.25, 0.5)), (corners[0] + corners[1] + corners[2] + corners[3]) * 0.25);
        assert_eq!((b.min_value(), b.max_value()), (0.0, 6.0));
        let (u, v, h) = (0.15, 0.35, 1e-3);
        let g = b.eval_f32_grad(&at(u, v));
        let fd = Vec2::new(
            (b.eval_f32(&at(u + h, v)) - b.eval_f32(&at(u - h, v))) / (2.0 * h),
            (b.eval_f32(&at(u, v + h)) - b.eval_f32(&at(u, v - h))) / (2.0 * h),
        );
        assert!((g - fd).abs().max_element() < 1e-2, "{g} vs {fd}");
    }

    /// pbrt-v4's directionmix: tex1 where the normal is along `dir` (either way), tex2 where
    /// it is at right angles, |cos| between.
    #[test]
    fn directionmix_follows_the_normal() {
        let (t1, t2) = (Texture::Constant(Rgb::new(1.0, 0.0, 0.0)), Texture::Constant(Rgb::new(0.0, 0.0, 1.0)));
        let m = Texture::DirectionMix(Arc::new(DirectionMix { tex1: t1, tex2: t2, dir: Vec3::Y }));
        let facing = |n: Vec3| TextureContext { n_geometric: n.normalize(), ..TextureContext::default() };
        assert_eq!(m.eval(&facing(Vec3::Y)), Rgb::new(1.0, 0.0, 0.0));
        assert_eq!(m.eval(&facing(-Vec3::Y)), Rgb::new(1.0, 0.0, 0.0));
        assert_eq!(m.eval(&facing(Vec3::X)), Rgb::new(0.0, 0.0, 1.0));
        let c = m.eval(&facing(Vec3::new(1.0, 3f32.sqrt(), 0.0))); // 60° from the x axis: cos 30°
        assert!((c.r - 0.75f32.sqrt()).abs() < 1e-6 && (c.b - (1.0 - 0.75f32.sqrt())).abs() < 1e-6, "{c:?}");
        assert_eq!(m.constant(), None);
    }

    #[test]
    fn scale_multiplies_per_point() {
        let tex = checker(Rgb::new(0.1, 0.2, 0.3), Rgb::new(1.0, 2.0, 3.0));
        let scale = checker(Rgb::splat(2.0), Rgb::splat(4.0));
        let s = Texture::Scaled(Arc::new(Scaled { tex, scale }));
        // Colour lookups of the texture, scalar lookups of the factor (which, as in Mitsuba,
        // show the other square of a checkerboard).
        assert_eq!(s.eval(&at(0.25)), Rgb::new(0.1, 0.2, 0.3) * 4.0);
        assert_eq!(s.eval(&at(0.75)), Rgb::new(1.0, 2.0, 3.0) * 2.0);
        assert_eq!((s.min_value(), s.max_value()), (0.2, 12.0));
        assert_eq!(s.constant(), None);
        let c = Texture::Scaled(Arc::new(Scaled { tex: Texture::value(0.5), scale: Texture::value(3.0) }));
        assert_eq!(c.constant(), Some(Rgb::splat(1.5)));
        assert_eq!(c.eval_f32(&at(0.1)), 1.5);
    }

    #[test]
    fn product_multiplies_channels() {
        let a = checker(Rgb::new(0.5, 1.0, 2.0), Rgb::new(1.0, 1.0, 1.0));
        let p = Texture::Product(Arc::new(Product { a, b: Texture::Constant(Rgb::new(1.0, 0.5, 0.25)) }));
        assert_eq!(p.eval(&at(0.25)), Rgb::new(0.5, 0.5, 0.5));
        assert_eq!(p.eval(&at(0.75)), Rgb::new(1.0, 0.5, 0.25));
        // The range is bounded from the factors' ranges, [0.5, 2] × [0.25, 1].
        assert_eq!((p.min_value(), p.max_value()), (0.125, 2.0));
        assert_eq!(p.constant(), None);
        let c = Texture::Product(Arc::new(Product {
            a: Texture::value(0.5),
            b: Texture::Constant(Rgb::new(1.0, 2.0, 4.0)),
        }));
        assert_eq!(c.constant(), Some(Rgb::new(0.5, 1.0, 2.0)));
        assert_eq!(c.average(), Rgb::new(0.5, 1.0, 2.0));
        assert_eq!(c.eval_f32(&at(0.5)), 0.5 * Rgb::new(1.0, 2.0, 4.0).luminance());
    }

    #[test]
    fn mix_interpolates_and_skips_zero_weights() {
        let m = Mixed {
            tex1: Texture::Constant(Rgb::new(1.0, 0.0, 0.0)),
            tex2: Texture::Constant(Rgb::new(0.0, 0.0, 1.0)),
            amount: checker(Rgb::splat(0.25), Rgb::splat(1.0)),
        };
        // Scalar lookups of the checkerboard weight: 1 at u = 0.25, 0.25 at u = 0.75.
        assert_eq!(m.eval(&at(0.25)), Rgb::new(0.0, 0.0, 1.0));
        assert_eq!(m.eval(&at(0.75)), Rgb::new(0.75, 0.0, 0.25));
        assert_eq!(m.range(), (0.0, 1.0));
        // Weights outside [0, 1] extrapolate, and the range accounts for it.
        let e = Mixed { tex1: Texture::value(0.0), tex2: Texture::value(1.0), amount: Texture::value(2.0) };
        assert_eq!(e.eval_f32(&at(0.3)), 2.0);
        assert_eq!(e.range(), (2.0, 2.0));
    }

    #[test]
    fn gradients_follow_the_product_rule() {
        use crate::texture::{BitmapTexture, FilterType, WrapMode};
        let ramp = |vals: Vec<f32>| {
            Texture::Bitmap(Arc::new(
                BitmapTexture::new(4, 1, 1, vals, FilterType::Bilinear, WrapMode::Clamp, UvTransform::IDENTITY)
                    .unwrap(),
            ))
        };
        let (a, b) = (ramp(vec![0.0, 1.0, 2.0, 3.0]), ramp(vec![3.0, 1.0, 2.0, 0.5]));
        let textures = [
            Texture::Scaled(Arc::new(Scaled { tex: a.clone(), scale: b.clone() })),
            Texture::Mixed(Arc::new(Mixed { tex1: a.clone(), tex2: b.clone(), amount: a.clone() })),
        ];
        let h = 1e-3;
        for t in &textures {
            for u in [0.3f32, 0.45, 0.6] {
                let g = t.eval_f32_grad(&at(u)).x;
                let fd = (t.eval_f32(&at(u + h)) - t.eval_f32(&at(u - h))) / (2.0 * h);
                assert!((g - fd).abs() < 1e-2 * fd.abs().max(1.0), "{t:?} at {u}: {g} vs {fd}");
            }
        }
    }
}
