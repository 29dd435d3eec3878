//! Image textures with Mitsuba 3's lookup conventions (`bitmap` plugin, Dr.Jit's `Texture`).
//!
//! - Texel `(x, y)` covers `[x/w, (x+1)/w) × [y/h, (y+1)/h)` in (u, v) and row `y = 0` is the
//!   image's *first* row (the top of a PNG): there is no v flip in the lookup. Loaders that
//!   follow Mitsuba flip v themselves where Mitsuba does (OBJ files).
//! - Nearest lookup reads texel `⌊u·w⌋, ⌊v·h⌋`; bilinear lookup interpolates between texel
//!   centres, `x = u·w − ½`, so a texel's value is returned exactly at its centre.
//! - The wrap mode applies to integer texel indices: `repeat` is `i mod w`, `clamp` clamps to
//!   `[0, w−1]`, `mirror` reflects every other tile (index −1 maps to 0, w to w−1), `black`
//!   reads 0 outside `[0, w−1]` (pbrt-v4's `WrapMode::Black`, texel by texel, so a bilinear
//!   lookup near the border fades toward black).
//! - Values are stored linear; 8-bit colour images are sRGB-decoded by the loader unless
//!   `raw` ([`srgb_to_linear`]).

use super::{UvSet, UvTransform};
use crate::color::Rgb;
use crate::math::Vec2;
use std::fmt;

/// The largest texel count a bitmap may have (2²⁸): beyond it loading is refused instead of
/// risking an out-of-memory abort.
pub const MAX_TEXELS: u64 = 1 << 28;

/// How texels are reconstructed between their centres.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FilterType {
    /// The texel containing the point.
    Nearest,
    /// Bilinear interpolation of the four nearest texel centres (Mitsuba's default).
    #[default]
    Bilinear,
}

/// What lookups outside `[0, 1]²` read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum WrapMode {
    /// Tile the image (Mitsuba's default).
    #[default]
    Repeat,
    /// Tile it, reflecting every other copy.
    Mirror,
    /// Repeat the edge texels.
    Clamp,
    /// Zero outside the image (pbrt-v4's `black`).
    Black,
}

/// Why a bitmap could not be built.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BitmapError(pub String);

impl fmt::Display for BitmapError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BitmapError {}

/// The sRGB electro-optical transfer function (IEC 61966-2-1): an encoded value in [0, 1] to
/// linear intensity. Mitsuba decodes 8-bit colour images with it unless `raw` is set.
pub fn srgb_to_linear(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

/// A linear-valued image with one (grey) or three (RGB) channels per texel.
#[derive(Clone, Debug, PartialEq)]
pub struct BitmapTexture {
    width: u32,
    height: u32,
    channels: usize,
    /// Row-major texels, row 0 first (v ∈ [0, 1/h)), channels interleaved.
    data: Vec<f32>,
    filter: FilterType,
    wrap: WrapMode,
    to_uv: UvTransform,
    uv_set: UvSet,
    min: f32,
    max: f32,
    mean: Rgb,
}

impl BitmapTexture {
    /// A bitmap of `width × height` texels with `channels` (1 or 3) linear values each, stored
    /// row by row starting with the row at v = 0.
    pub fn new(
        width: u32,
        height: u32,
        channels: usize,
        data: Vec<f32>,
        filter: FilterType,
        wrap: WrapMode,
        to_uv: UvTransform,
    ) -> Result<BitmapTexture, BitmapError> {
        if width == 0 || height == 0 {
            return Err(BitmapError(format!("image has no texels ({width}×{height})")));
        }
        let texels = width as u64 * height as u64;
        if texels > MAX_TEXELS {
            return Err(BitmapError(format!(
                "image of {width}×{height} texels is larger than the supported {MAX_TEXELS}"
            )));
        }
        if channels != 1 && channels != 3 {
            return Err(BitmapError(format!("{channels} channels per texel (expected 1 or 3)")));
        }
        if data.len() as u64 != texels * channels as u64 {
            return Err(BitmapError(format!(
                "{} values for {width}×{height} texels of {channels} channel(s)",
                data.len()
            )));
        }
        if let Some(i) = data.iter().position(|v| !v.is_finite()) {
            let t = i / channels;
            return Err(BitmapError(format!(
                "non-finite value at texel ({}, {})",
                t % width as usize,
                t / width as usize
            )));
        }
        let (mut min, mut max) = (f32::INFINITY, f32::NEG_INFINITY);
        let mut sum = [0.0f64; 3];
        for t in data.chunks_exact(channels) {
            for (c, &v) in t.iter().enumerate() {
                min = min.min(v);
                max = max.max(v);
                sum[c] += v as f64;
            }
        }
        let n = texels as f64;
        let mean = if channels == 1 {
            Rgb::splat((sum[0] / n) as f32)
        } else {
            Rgb::new((sum[0] / n) as f32, (sum[1] / n) as f32, (sum[2] / n) as f32)
        };
        Ok(BitmapTexture { width, height, channels, data, filter, wrap, to_uv, uv_set: UvSet::First, min, max, mean })
    }

    /// The bitmap looked up at the texture coordinates of `set` (the first by default).
    pub fn with_uv_set(self, set: UvSet) -> BitmapTexture {
        BitmapTexture { uv_set: set, ..self }
    }
    /// Which texture coordinates lookups read.
    pub fn uv_set(&self) -> UvSet {
        self.uv_set
    }

    /// Width in texels.
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Height in texels.
    pub fn height(&self) -> u32 {
        self.height
    }
    /// Channels per texel (1 or 3).
    pub fn channels(&self) -> usize {
        self.channels
    }
    /// The reconstruction filter.
    pub fn filter(&self) -> FilterType {
        self.filter
    }
    /// The wrap mode.
    pub fn wrap(&self) -> WrapMode {
        self.wrap
    }
    /// The uv transform applied before lookups.
    pub fn to_uv(&self) -> UvTransform {
        self.to_uv
    }
    /// The bitmap with every stored value replaced by `f(value)`, for parameters that loaders
    /// define as a non-linear function of a texture (then applied texel by texel, before
    /// interpolation). Fails when `f` produces a non-finite value.
    pub fn map_values(&self, f: impl Fn(f32) -> f32) -> Result<BitmapTexture, BitmapError> {
        let data = self.data.iter().map(|&v| f(v)).collect();
        Ok(BitmapTexture::new(self.width, self.height, self.channels, data, self.filter, self.wrap, self.to_uv)?
            .with_uv_set(self.uv_set))
    }

    /// The texel index `i` of an axis of `n` texels after wrapping; `None` outside the image
    /// for [`WrapMode::Black`].
    fn wrap_index(&self, i: i64, n: u32) -> Option<usize> {
        let n = n as i64;
        let r = match self.wrap {
            WrapMode::Black if !(0..n).contains(&i) => return None,
            WrapMode::Black => i,
            WrapMode::Clamp => i.clamp(0, n - 1),
            WrapMode::Repeat => i.rem_euclid(n),
            WrapMode::Mirror => {
                let m = i.rem_euclid(n);
                if i.div_euclid(n) & 1 == 0 {
                    m
                } else {
                    n - 1 - m
                }
            }
        };
        Some(r as usize)
    }

    /// The texel at integer position (x, y) after wrapping.
    fn texel(&self, x: i64, y: i64) -> Rgb {
        let (Some(x), Some(y)) = (self.wrap_index(x, self.width), self.wrap_index(y, self.height)) else {
            return Rgb::BLACK;
        };
        let i = (y * self.width as usize + x) * self.channels;
        if self.channels == 1 {
            Rgb::splat(self.data[i])
        } else {
            Rgb::new(self.data[i], self.data[i + 1], self.data[i + 2])
        }
    }

    /// The lower-left texel index and the bilinear weights of (x, y) for a lookup at `p`.
    fn bilinear_cell(&self, p: Vec2) -> (i64, i64, f32, f32) {
        let fx = p.x * self.width as f32 - 0.5;
        let fy = p.y * self.height as f32 - 0.5;
        let (x0, y0) = (fx.floor(), fy.floor());
        (x0 as i64, y0 as i64, fx - x0, fy - y0)
    }

    /// The value at texture coordinates `uv` (before `to_uv`).
    pub fn eval(&self, uv: Vec2) -> Rgb {
        let p = self.to_uv.apply(uv);
        match self.filter {
            FilterType::Nearest => {
                let x = (p.x * self.width as f32).floor() as i64;
                let y = (p.y * self.height as f32).floor() as i64;
                self.texel(x, y)
            }
            FilterType::Bilinear => {
                let (x, y, wx, wy) = self.bilinear_cell(p);
                let row0 = self.texel(x, y) * (1.0 - wx) + self.texel(x + 1, y) * wx;
                let row1 = self.texel(x, y + 1) * (1.0 - wx) + self.texel(x + 1, y + 1) * wx;
                row0 * (1.0 - wy) + row1 * wy
            }
        }
    }

    fn scalar(&self, c: Rgb) -> f32 {
        if self.channels == 1 {
            c.r
        } else {
            c.luminance()
        }
    }

    /// The scalar value at `uv`: the grey value, or the luminance of an RGB image (Mitsuba's
    /// `eval_1`).
    pub fn eval_f32(&self, uv: Vec2) -> f32 {
        self.scalar(self.eval(uv))
    }

    /// The gradient (∂/∂u, ∂/∂v) of [`eval_f32`](Self::eval_f32): the derivative of the
    /// bilinear interpolant, chained through `to_uv`; zero for nearest lookups.
    pub fn eval_f32_grad(&self, uv: Vec2) -> Vec2 {
        if self.filter == FilterType::Nearest {
            return Vec2::ZERO;
        }
        let p = self.to_uv.apply(uv);
        let (x, y, wx, wy) = self.bilinear_cell(p);
        let f = |dx: i64, dy: i64| self.scalar(self.texel(x + dx, y + dy));
        let (f00, f10, f01, f11) = (f(0, 0), f(1, 0), f(0, 1), f(1, 1));
        // Derivatives with respect to the transformed coordinates p = to_uv(uv).
        let dfdpx = ((1.0 - wy) * (f10 - f00) + wy * (f11 - f01)) * self.width as f32;
        let dfdpy = ((1.0 - wx) * (f01 - f00) + wx * (f11 - f10)) * self.height as f32;
        let [a, b] = self.to_uv.rows;
        Vec2::new(a[0] * dfdpx + b[0] * dfdpy, a[1] * dfdpx + b[1] * dfdpy)
    }

    /// The smallest value a lookup can return over all channels (0 at the latest for
    /// [`WrapMode::Black`], whose border is black).
    pub fn min_value(&self) -> f32 {
        if self.wrap == WrapMode::Black {
            self.min.min(0.0)
        } else {
            self.min
        }
    }
    /// The largest stored value over all channels.
    pub fn max_value(&self) -> f32 {
        self.max
    }
    /// The mean texel value per channel.
    pub fn average(&self) -> Rgb {
        self.mean
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 4×2 RGB image whose texel (x, y) is (x, y, 10·y + x).
    fn ramp(filter: FilterType, wrap: WrapMode, to_uv: UvTransform) -> BitmapTexture {
        let mut data = Vec::new();
        for y in 0..2 {
            for x in 0..4 {
                data.extend([x as f32, y as f32, (10 * y + x) as f32]);
            }
        }
        BitmapTexture::new(4, 2, 3, data, filter, wrap, to_uv).unwrap()
    }

    fn centre(x: f32, y: f32) -> Vec2 {
        Vec2::new((x + 0.5) / 4.0, (y + 0.5) / 2.0)
    }

    #[test]
    fn texel_centres_are_exact_and_row_zero_is_v_zero() {
        for filter in [FilterType::Nearest, FilterType::Bilinear] {
            let t = ramp(filter, WrapMode::Repeat, UvTransform::IDENTITY);
            for y in 0..2 {
                for x in 0..4 {
                    let c = t.eval(centre(x as f32, y as f32));
                    assert_eq!(c, Rgb::new(x as f32, y as f32, (10 * y + x) as f32), "{filter:?} ({x}, {y})");
                }
            }
        }
    }

    #[test]
    fn bilinear_midpoints_average_neighbours() {
        let t = ramp(FilterType::Bilinear, WrapMode::Clamp, UvTransform::IDENTITY);
        // Midway between texel centres (1, 0) and (2, 0): u = 2/4.
        let c = t.eval(Vec2::new(0.5, 0.25));
        assert!((c.r - 1.5).abs() < 1e-6 && c.g.abs() < 1e-6 && (c.b - 1.5).abs() < 1e-6, "{c:?}");
        // The centre of the four texels (1..2, 0..1).
        let c = t.eval(Vec2::new(0.5, 0.5));
        assert!((c.r - 1.5).abs() < 1e-6 && (c.g - 0.5).abs() < 1e-6 && (c.b - 6.5).abs() < 1e-5, "{c:?}");
        // Nearest does not interpolate.
        let n = ramp(FilterType::Nearest, WrapMode::Clamp, UvTransform::IDENTITY);
        assert_eq!(n.eval(Vec2::new(0.49, 0.25)).r, 1.0);
        assert_eq!(n.eval(Vec2::new(0.51, 0.25)).r, 2.0);
    }

    #[test]
    fn wrap_modes_outside_the_unit_square() {
        // u = −0.25 is texel −1 (nearest) and u = 1.25 is texel 5 of a 4-wide image.
        let cases = [
            (WrapMode::Repeat, 3.0, 1.0),
            (WrapMode::Mirror, 0.0, 2.0),
            (WrapMode::Clamp, 0.0, 3.0),
            (WrapMode::Black, 0.0, 0.0),
        ];
        for (wrap, at_minus, at_plus) in cases {
            let t = ramp(FilterType::Nearest, wrap, UvTransform::IDENTITY);
            assert_eq!(t.eval(Vec2::new(-0.25 + 0.01, 0.25)).r, at_minus, "{wrap:?} at u = -0.25");
            assert_eq!(t.eval(Vec2::new(1.25 + 0.01, 0.25)).r, at_plus, "{wrap:?} at u = 1.25");
        }
        // Bilinear at u = 0 mixes the first texel with its wrapped left neighbour.
        let b = |w| ramp(FilterType::Bilinear, w, UvTransform::IDENTITY).eval(Vec2::new(0.0, 0.25)).r;
        assert!((b(WrapMode::Repeat) - 1.5).abs() < 1e-6);
        assert!(b(WrapMode::Mirror).abs() < 1e-6);
        assert!(b(WrapMode::Clamp).abs() < 1e-6);
        // Black: at the right edge, u = 1 mixes texel 3 (b = 3) half and half with black.
        let black = ramp(FilterType::Bilinear, WrapMode::Black, UvTransform::IDENTITY);
        assert!((black.eval(Vec2::new(1.0, 0.25)).b - 1.5).abs() < 1e-6);
        assert_eq!(black.eval(Vec2::new(0.5, 7.0)), Rgb::BLACK);
        assert_eq!(black.min_value(), 0.0);
        // v wraps the same way: v = 1.25 is row 2 → row 0 (repeat), row 1 (mirror, clamp).
        let v = |w| ramp(FilterType::Nearest, w, UvTransform::IDENTITY).eval(Vec2::new(0.1, 1.26)).g;
        assert_eq!(v(WrapMode::Repeat), 0.0);
        assert_eq!(v(WrapMode::Mirror), 1.0);
        assert_eq!(v(WrapMode::Clamp), 1.0);
        assert_eq!(v(WrapMode::Black), 0.0);
    }

    #[test]
    fn to_uv_scales_and_offsets_before_lookup() {
        let s = UvTransform::scale_offset(Vec2::new(2.0, 1.0), Vec2::new(0.25, 0.0));
        let t = ramp(FilterType::Nearest, WrapMode::Repeat, s);
        // u = 0.1 → 0.45 → texel 1; u = 0.4 → 1.05 → texel 4 → 0.
        assert_eq!(t.eval(Vec2::new(0.1, 0.25)).r, 1.0);
        assert_eq!(t.eval(Vec2::new(0.4, 0.25)).r, 0.0);
    }

    #[test]
    fn scalar_lookups_use_luminance_and_gradients_match_differences() {
        let t = ramp(FilterType::Bilinear, WrapMode::Clamp, UvTransform::scale_offset(Vec2::new(0.5, 1.0), Vec2::ZERO));
        let uv = Vec2::new(0.9, 0.4);
        assert!((t.eval_f32(uv) - t.eval(uv).luminance()).abs() < 1e-6);
        let g = t.eval_f32_grad(uv);
        let h = 1e-3;
        let du = (t.eval_f32(uv + Vec2::new(h, 0.0)) - t.eval_f32(uv - Vec2::new(h, 0.0))) / (2.0 * h);
        let dv = (t.eval_f32(uv + Vec2::new(0.0, h)) - t.eval_f32(uv - Vec2::new(0.0, h))) / (2.0 * h);
        assert!((g.x - du).abs() < 1e-2 * du.abs().max(1.0), "{g} vs ({du}, {dv})");
        assert!((g.y - dv).abs() < 1e-2 * dv.abs().max(1.0), "{g} vs ({du}, {dv})");
        assert!(g.x > 0.0 && g.y > 0.0);
    }

    #[test]
    fn statistics_and_validation() {
        let t = ramp(FilterType::Bilinear, WrapMode::Repeat, UvTransform::IDENTITY);
        assert_eq!(t.min_value(), 0.0);
        assert_eq!(t.max_value(), 13.0);
        assert_eq!(t.average(), Rgb::new(1.5, 0.5, 6.5));
        let bad = |w, h, c, n| {
            BitmapTexture::new(w, h, c, vec![0.5; n], FilterType::Nearest, WrapMode::Repeat, UvTransform::IDENTITY)
        };
        assert!(bad(2, 2, 3, 11).is_err());
        assert!(bad(2, 2, 2, 8).is_err());
        assert!(bad(0, 2, 1, 0).is_err());
        assert!(bad(1 << 15, 1 << 14, 1, 0).unwrap_err().0.contains("larger"));
        let nan =
            BitmapTexture::new(1, 1, 1, vec![f32::NAN], FilterType::Nearest, WrapMode::Repeat, UvTransform::IDENTITY);
        assert!(nan.is_err());
        // Mapping keeps the layout and lookup rules and transforms every texel.
        let sq = t.clone().with_uv_set(UvSet::Second).map_values(|v| v * v).unwrap();
        assert_eq!(sq.eval(centre(3.0, 1.0)), Rgb::new(9.0, 1.0, 169.0));
        assert_eq!((sq.width(), sq.height(), sq.channels(), sq.filter()), (4, 2, 3, FilterType::Bilinear));
        assert_eq!(sq.uv_set(), UvSet::Second);
        assert!(t.map_values(|v| 1.0 / v).is_err(), "1/0 is not finite");
    }

    #[test]
    fn srgb_decoding_matches_the_standard() {
        assert_eq!(srgb_to_linear(0.0), 0.0);
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-6);
        // 128/255 decodes to 0.21586 (the value Mitsuba 3 returns for an 8-bit 128).
        assert!((srgb_to_linear(128.0 / 255.0) - 0.215861).abs() < 1e-5);
        // The linear segment below the knee.
        assert!((srgb_to_linear(0.04) - 0.04 / 12.92).abs() < 1e-9);
        assert!((srgb_to_linear(0.5) - 0.214041).abs() < 1e-5);
    }
}
