//! Textures computed at each point: pbrt-v4's procedural textures (`textures.h`,
//! `textures.cpp`), the solid noise patterns `fbm`, `wrinkled`, `windy` and `marble`
//! (functions of the point in the coordinate system of the `Texture` directive, with
//! [`super::noise`]'s noise) and the 2D polka `dots`; and a texture's step at a cutoff.

use super::noise::{self, fbm, octave_weight, turbulence, BOUND};
use super::{Texture, TextureContext, UvTransform};
use crate::color::Rgb;
use crate::math::{Mat4, Vec2, Vec3};

/// A procedural texture.
#[derive(Clone, Debug, PartialEq)]
pub enum Procedural {
    /// A solid pattern of the point taken to texture space by `to_texture` (pbrt's
    /// `textureFromRender`).
    Solid {
        /// World to texture space.
        to_texture: Mat4,
        /// The pattern.
        pattern: Solid,
    },
    /// pbrt's `dots`: `inside` in randomly placed and present dots of radius 0.35 on the unit
    /// grid over (s, t) = `to_st`(uv), `outside` elsewhere.
    Dots {
        /// Surface uv to pbrt's (s, t).
        to_st: UvTransform,
        /// The texture in the dots.
        inside: Texture,
        /// The texture between them.
        outside: Texture,
    },
    /// 1 where the nested texture's scalar value is at least `cutoff`, else 0 (glTF's
    /// `alphaMode` MASK, which compares the interpolated alpha, not each texel, with the
    /// cutoff).
    Threshold {
        /// The thresholded texture (scalar lookup).
        texture: Texture,
        /// Values at or above it give 1.
        cutoff: f32,
    },
}

/// The octaves of a fractal sum of noise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Octaves {
    /// The weight's factor from one octave to the next (pbrt's `roughness`).
    pub omega: f32,
    /// How many octaves.
    pub count: u32,
}

/// The solid patterns, with pbrt's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Solid {
    /// `fbm`: fractional Brownian motion, Σ ωⁱ·noise(1.99ⁱ·p).
    Fbm(Octaves),
    /// `wrinkled`: turbulence, Σ ωⁱ·|noise(1.99ⁱ·p)| (+ pbrt's 0.2·ω^octaves).
    Wrinkled(Octaves),
    /// `windy`: |fbm(p/10, ½, 3)|·fbm(p, ½, 6), waves whose height a slow wind field scales.
    Windy,
    /// `marble`: pbrt's marble colour spline at ½ + ½·sin(q.y + variation·fbm(q)), q = scale·p.
    Marble {
        /// The fbm's octaves.
        octaves: Octaves,
        /// The point's scale.
        scale: f32,
        /// The fbm's weight in the stripes' phase.
        variation: f32,
    },
}

/// pbrt's marble colours: the control points of a cubic Bézier spline in six segments.
const MARBLE: [[f32; 3]; 9] = [
    [0.58, 0.58, 0.6],
    [0.58, 0.58, 0.6],
    [0.58, 0.58, 0.6],
    [0.5, 0.5, 0.5],
    [0.6, 0.59, 0.58],
    [0.58, 0.58, 0.6],
    [0.58, 0.58, 0.6],
    [0.2, 0.2, 0.33],
    [0.58, 0.58, 0.6],
];

impl Solid {
    /// The pattern at the texture-space point `q`.
    pub fn eval(&self, q: Vec3) -> Rgb {
        match *self {
            Solid::Marble { octaves: o, scale, variation } => {
                let q = q * scale;
                let t = 0.5 + 0.5 * (q.y + variation * fbm(q, o.omega, o.count)).sin();
                marble_spline(t)
            }
            _ => Rgb::splat(self.eval_f32(q)),
        }
    }

    /// The scalar value at `q` (a colour's luminance).
    pub fn eval_f32(&self, q: Vec3) -> f32 {
        match *self {
            Solid::Fbm(o) => fbm(q, o.omega, o.count),
            Solid::Wrinkled(o) => turbulence(q, o.omega, o.count),
            Solid::Windy => fbm(0.1 * q, 0.5, 3).abs() * fbm(q, 0.5, 6),
            Solid::Marble { .. } => self.eval(q).luminance(),
        }
    }

    /// The highest frequency the pattern holds, per texture-space unit.
    fn finest_frequency(&self) -> f32 {
        let top = |octaves: u32| 1.99f32.powi(octaves.max(1) as i32 - 1);
        match *self {
            Solid::Fbm(o) | Solid::Wrinkled(o) => top(o.count),
            Solid::Windy => top(6),
            Solid::Marble { octaves, scale, .. } => top(octaves.count) * scale.abs(),
        }
    }

    /// The gradient of the scalar value in texture space, by central differences a twentieth
    /// of the finest octave's period apart (fine enough for its curvature, coarse enough for
    /// f32 rounding).
    fn gradient(&self, q: Vec3) -> Vec3 {
        let h = 0.05 / self.finest_frequency().max(1e-6);
        let d = |e: Vec3| (self.eval_f32(q + e * h) - self.eval_f32(q - e * h)) / (2.0 * h);
        Vec3::new(d(Vec3::X), d(Vec3::Y), d(Vec3::Z))
    }

    /// Bounds of the values (the noise bound times the octaves' weights).
    fn range(&self) -> (f32, f32) {
        match *self {
            Solid::Fbm(o) => {
                let b = BOUND * octave_weight(o.omega, o.count);
                (-b, b)
            }
            Solid::Wrinkled(o) => {
                (0.0, BOUND * octave_weight(o.omega, o.count) + 0.2 * o.omega.abs().powi(o.count as i32))
            }
            Solid::Windy => {
                let b = BOUND * octave_weight(0.5, 3) * BOUND * octave_weight(0.5, 6);
                (-b, b)
            }
            // The spline stays in its control points' hull.
            Solid::Marble { .. } => (0.3, 0.9),
        }
    }

    /// An estimate of the mean: 0 for the signed sums, pbrt's 0.2 per octave for |noise|,
    /// the control points' mean for marble.
    fn average(&self) -> Rgb {
        match *self {
            Solid::Fbm { .. } | Solid::Windy => Rgb::BLACK,
            Solid::Wrinkled(o) => {
                Rgb::splat(0.2 * (octave_weight(o.omega, o.count) + o.omega.abs().powi(o.count as i32)))
            }
            Solid::Marble { .. } => {
                let sum = MARBLE.iter().fold([0.0; 3], |a, c| [a[0] + c[0], a[1] + c[1], a[2] + c[2]]);
                Rgb::from(sum.map(|v| 1.5 * v / MARBLE.len() as f32))
            }
        }
    }
}

/// pbrt's marble spline at t ∈ [0, 1], times its 1.5.
fn marble_spline(t: f32) -> Rgb {
    let segments = MARBLE.len() - 3;
    let first = ((t * segments as f32).floor().max(0.0) as usize).min(segments - 1);
    let t = t * segments as f32 - first as f32;
    let c = |i: usize| Rgb::from(MARBLE[first + i]);
    // de Casteljau's construction of the cubic through the segment's four points.
    let lerp = |a: Rgb, b: Rgb| a * (1.0 - t) + b * t;
    let (s0, s1, s2) = (lerp(c(0), c(1)), lerp(c(1), c(2)), lerp(c(2), c(3)));
    let (s0, s1) = (lerp(s0, s1), lerp(s1, s2));
    lerp(s0, s1) * 1.5
}

/// pbrt's `InsidePolkaDot`: whether `st` lies in the dot of its unit cell, which is there
/// where a noise value is positive, shifted by up to 0.15 along s and t by two more.
pub fn inside_polka_dot(st: Vec2) -> bool {
    let cell = (st + Vec2::splat(0.5)).floor();
    let noise2 = |s: f32, t: f32| noise::noise(Vec3::new(s, t, 0.5));
    if noise2(cell.x + 0.5, cell.y + 0.5) <= 0.0 {
        return false;
    }
    const RADIUS: f32 = 0.35;
    let shift = 0.5 - RADIUS;
    let center = cell + shift * Vec2::new(noise2(cell.x + 1.5, cell.y + 2.8), noise2(cell.x + 4.5, cell.y + 9.8));
    (st - center).length_squared() < RADIUS * RADIUS
}

/// The texture that dots over (s, t) = `to_st`(uv) show at `ctx`.
fn dots_side<'a>(to_st: &UvTransform, inside: &'a Texture, outside: &'a Texture, ctx: &TextureContext) -> &'a Texture {
    if inside_polka_dot(to_st.apply(ctx.uv)) {
        inside
    } else {
        outside
    }
}

// Out of line: inlined, these patterns lengthened `Texture::eval`'s prologue for every texture
// (+17% of its instructions on the Cornell box, whose textures are constants).
impl Procedural {
    /// The colour at `ctx`.
    #[inline(never)]
    pub fn eval(&self, ctx: &TextureContext) -> Rgb {
        match self {
            Procedural::Solid { to_texture, pattern } => pattern.eval(to_texture.transform_point3(ctx.p)),
            Procedural::Dots { to_st, inside, outside } => dots_side(to_st, inside, outside, ctx).eval(ctx),
            Procedural::Threshold { .. } => Rgb::splat(self.eval_f32(ctx)),
        }
    }

    /// The scalar value at `ctx`.
    #[inline(never)]
    pub fn eval_f32(&self, ctx: &TextureContext) -> f32 {
        match self {
            Procedural::Solid { to_texture, pattern } => pattern.eval_f32(to_texture.transform_point3(ctx.p)),
            Procedural::Dots { to_st, inside, outside } => dots_side(to_st, inside, outside, ctx).eval_f32(ctx),
            Procedural::Threshold { texture, cutoff } => {
                if texture.eval_f32(ctx) >= *cutoff {
                    1.0
                } else {
                    0.0
                }
            }
        }
    }

    /// The gradient along the surface's (u, v): a solid's texture-space gradient dotted with
    /// ∂p/∂u and ∂p/∂v taken to texture space; the gradient of the dots' side showing (their
    /// edges are steps, as a threshold is).
    pub fn eval_f32_grad(&self, ctx: &TextureContext) -> Vec2 {
        match self {
            Procedural::Solid { to_texture, pattern } => {
                let g = pattern.gradient(to_texture.transform_point3(ctx.p));
                let along = |dp: Vec3| g.dot(to_texture.transform_vector3(dp));
                Vec2::new(along(ctx.dpdu), along(ctx.dpdv))
            }
            Procedural::Dots { to_st, inside, outside } => dots_side(to_st, inside, outside, ctx).eval_f32_grad(ctx),
            Procedural::Threshold { .. } => Vec2::ZERO,
        }
    }

    /// The value where it is the same everywhere.
    pub fn constant(&self) -> Option<Rgb> {
        match self {
            Procedural::Solid { .. } => None,
            Procedural::Dots { inside, outside, .. } => inside.constant().filter(|&c| outside.constant() == Some(c)),
            // A constant thresholded is the same step everywhere.
            Procedural::Threshold { texture, .. } => {
                texture.constant().map(|_| Rgb::splat(self.eval_f32(&TextureContext::default())))
            }
        }
    }

    /// Bounds of the channel values.
    pub fn range(&self) -> (f32, f32) {
        match self {
            Procedural::Solid { pattern, .. } => pattern.range(),
            Procedural::Dots { inside, outside, .. } => {
                (inside.min_value().min(outside.min_value()), inside.max_value().max(outside.max_value()))
            }
            Procedural::Threshold { .. } => (0.0, 1.0),
        }
    }

    /// An estimate of the mean (for light power): dots cover about half the cells with
    /// π·0.35² of each; a threshold's share above the cutoff is taken to be half, as a mesh
    /// attribute's middle value is.
    pub fn average(&self) -> Rgb {
        match self {
            Procedural::Solid { pattern, .. } => pattern.average(),
            Procedural::Dots { inside, outside, .. } => {
                let share = 0.5 * std::f32::consts::PI * 0.35 * 0.35;
                inside.average() * share + outside.average() * (1.0 - share)
            }
            Procedural::Threshold { .. } => Rgb::splat(0.5),
        }
    }

    /// True when a nested texture reads mesh attributes.
    pub fn uses_mesh_attributes(&self) -> bool {
        match self {
            Procedural::Solid { .. } => false,
            Procedural::Dots { inside, outside, .. } => inside.uses_mesh_attributes() || outside.uses_mesh_attributes(),
            Procedural::Threshold { texture, .. } => texture.uses_mesh_attributes(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The spline passes through its segments' end points and stays in [0.3, 0.9].
    #[test]
    fn marble_spline_ends_at_its_control_points() {
        let at = |t: f32| marble_spline(t);
        assert_eq!(at(0.0), Rgb::from(MARBLE[0]) * 1.5);
        // Segment 1 starts at point 1 (t = 1/6).
        let p1 = at(1.0 / 6.0);
        assert!((p1.r - 0.58 * 1.5).abs() < 1e-5, "{p1:?}");
        assert!((at(1.0).b - 0.6 * 1.5).abs() < 1e-5);
        for i in 0..=600 {
            let c = at(i as f32 / 600.0);
            assert!([c.r, c.g, c.b].iter().all(|v| (0.3..=0.9 + 1e-6).contains(v)), "{c:?}");
        }
    }

    /// Dots: none outside the radius around the shifted centre; about half the cells have one
    /// (the sign of a noise value), each π·0.35² of its cell.
    #[test]
    fn dots_cover_their_share() {
        let n = 400;
        let mut inside = 0;
        for i in 0..n {
            for j in 0..n {
                let st = Vec2::new(i as f32 + 0.5, j as f32 + 0.5) * (40.0 / n as f32) - Vec2::splat(20.0);
                if inside_polka_dot(st) {
                    inside += 1;
                    let cell = (st + Vec2::splat(0.5)).floor();
                    assert!((st - cell).length() < 0.35 + 0.15 * 2f32.sqrt() + 1e-4, "{st}");
                }
            }
        }
        let share = inside as f32 / (n * n) as f32;
        let dot = std::f32::consts::PI * 0.35 * 0.35;
        assert!((0.3 * dot..0.7 * dot).contains(&share), "share {share} of dots of area {dot}");
    }

    /// A solid's uv gradient is its texture-space gradient along ∂p/∂u and ∂p/∂v: checked
    /// against differences of the values along them, through a scaling texture transform.
    #[test]
    fn solid_gradient_follows_the_surface() {
        let t = Procedural::Solid {
            to_texture: Mat4::from_scale(Vec3::splat(3.0)),
            pattern: Solid::Fbm(Octaves { omega: 0.5, count: 4 }),
        };
        let ctx = TextureContext {
            p: Vec3::new(0.31, 0.47, 0.05),
            dpdu: Vec3::new(0.2, 0.0, 0.1),
            dpdv: Vec3::new(0.0, 0.3, 0.0),
            ..Default::default()
        };
        let g = t.eval_f32_grad(&ctx);
        let h = 1e-3;
        let diff = |dp: Vec3| {
            let at = |p: Vec3| t.eval_f32(&TextureContext { p, ..ctx });
            (at(ctx.p + dp * h) - at(ctx.p - dp * h)) / (2.0 * h)
        };
        let expect = Vec2::new(diff(ctx.dpdu), diff(ctx.dpdv));
        assert!((g - expect).abs().max_element() < 0.02 * expect.abs().max_element().max(0.1), "{g} vs {expect}");
        assert!(expect.abs().max_element() > 0.05, "a gradient to compare");
    }
}
