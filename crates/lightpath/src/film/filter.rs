//! Pixel reconstruction filters, applied by filter importance sampling: each sample is placed
//! at an offset drawn in proportion to |f| and stays in its own pixel, which keeps pixels
//! independent (lock-free parallel rendering, exact per-pixel variance). The sample weight
//! `f/(pdf·∫f)` makes the pixel mean an unbiased estimate of the filtered image `∫f·L / ∫f`,
//! negative lobes included (they give negative weights), although |f| is sampled from a
//! tabulated approximation: only the integrals must be exact, and they are computed by
//! quadrature that is exact on each polynomial piece.
//!
//! Where the filter reaches past the image border the two conventions differ. pbrt-v4 traces
//! the camera rays there and keeps the whole filter. Mitsuba 3 only places samples inside the
//! image and divides by the weights that landed, so a pixel within a radius of the border is
//! filtered by the part of the filter inside the image, renormalised; with `clip_to_image` the
//! sampler draws from exactly that part.

use crate::math::{UVec2, Vec2};
use crate::sampling::ONE_MINUS_EPSILON;
use crate::scene::{FilterDesc, FilterProfile};

/// Table cells per pixel of offset. Cell edges fall on every half pixel, where clipping cuts.
const CELLS_PER_PIXEL: usize = 32;
/// Simpson panels per piece of a cell (each piece is a polynomial for all but the Gaussian and
/// the sinc, whose quadrature error at this step is ~1e-11).
const PANELS: usize = 16;
/// Largest radius accepted, in pixels.
pub const MAX_RADIUS: f32 = 16.0;

impl FilterProfile {
    /// The profile's value at offset `x` (pixels): 0 beyond the radius.
    pub fn eval(&self, x: f64) -> f64 {
        let a = x.abs();
        if a > self.radius() as f64 {
            return 0.0;
        }
        match *self {
            FilterProfile::Box { .. } => 1.0,
            FilterProfile::Tent { radius } => 1.0 - a / radius as f64,
            FilterProfile::Gaussian { stddev, radius } => {
                (gaussian(a, stddev) - gaussian(radius as f64, stddev)).max(0.0)
            }
            FilterProfile::Mitchell { b, c, radius } => {
                // Mitchell & Netravali 1988, eq. 8, on 2|x|/r ∈ [0, 2].
                let (b, c, t) = (b as f64, c as f64, 2.0 * a / radius as f64);
                let v = if t < 1.0 {
                    (12.0 - 9.0 * b - 6.0 * c) * t.powi(3) + (-18.0 + 12.0 * b + 6.0 * c) * t * t + (6.0 - 2.0 * b)
                } else {
                    (-b - 6.0 * c) * t.powi(3)
                        + (6.0 * b + 30.0 * c) * t * t
                        + (-12.0 * b - 48.0 * c) * t
                        + (8.0 * b + 24.0 * c)
                };
                v / 6.0
            }
            FilterProfile::Lanczos { tau, .. } => sinc(a) * sinc(a / tau as f64),
        }
    }

    /// Half-width of the support in pixels.
    pub fn radius(&self) -> f32 {
        match *self {
            FilterProfile::Box { radius }
            | FilterProfile::Tent { radius }
            | FilterProfile::Gaussian { radius, .. }
            | FilterProfile::Mitchell { radius, .. }
            | FilterProfile::Lanczos { radius, .. } => radius,
        }
    }

    /// Offsets where the profile's formula changes (its pieces are smooth in between).
    fn breakpoints(&self) -> Vec<f64> {
        let r = self.radius() as f64;
        let mut points = vec![-r, 0.0, r];
        if let FilterProfile::Mitchell { .. } = self {
            points.extend([-r / 2.0, r / 2.0]);
        }
        points
    }

    /// Why the profile cannot be used, if it cannot (loaders call it to report the scene
    /// file's location; [`Filter::new`] calls it again).
    pub fn check(&self) -> Result<(), String> {
        match *self {
            FilterProfile::Gaussian { stddev, .. } if !(stddev.is_finite() && stddev > 0.0) => {
                return Err(format!("Gaussian standard deviation {stddev} must be positive"));
            }
            FilterProfile::Mitchell { b, c, .. } if !(b.is_finite() && c.is_finite()) => {
                return Err(format!("Mitchell parameters B = {b}, C = {c} must be finite"));
            }
            FilterProfile::Lanczos { tau, .. } if !(tau.is_finite() && tau > 0.0) => {
                return Err(format!("Lanczos τ {tau} must be positive"));
            }
            _ => {}
        }
        let r = self.radius();
        if !(r > 0.0 && r <= MAX_RADIUS) {
            return Err(format!("filter radius {r} must be positive and at most {MAX_RADIUS} pixels"));
        }
        Ok(())
    }
}

/// exp(−x²/2σ²), the Gaussian profile before its value at the radius is subtracted.
fn gaussian(x: f64, stddev: f32) -> f64 {
    (-x * x / (2.0 * stddev as f64 * stddev as f64)).exp()
}

/// sin(πx)/(πx).
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-6 {
        return 1.0 - (std::f64::consts::PI * x).powi(2) / 6.0;
    }
    let px = std::f64::consts::PI * x;
    px.sin() / px
}

/// ∫ f over `[x0, x1]`, split at the profile's breakpoints, by composite Simpson per piece.
fn integral(f: &FilterProfile, breaks: &[f64], x0: f64, x1: f64, abs: bool) -> f64 {
    let mut cuts: Vec<f64> = breaks.iter().copied().filter(|&b| b > x0 && b < x1).collect();
    cuts.insert(0, x0);
    cuts.push(x1);
    cuts.sort_by(f64::total_cmp);
    let g = |x: f64| if abs { f.eval(x).abs() } else { f.eval(x) };
    cuts.windows(2)
        .map(|w| {
            let h = (w[1] - w[0]) / PANELS as f64;
            // Midpoints of each panel's ends keep values at a discontinuity (the box's edge)
            // out of the sum: each piece is evaluated only inside.
            let inside = |x: f64| g(x.clamp(w[0] + h * 1e-9, w[1] - h * 1e-9));
            let mut s = inside(w[0]) + inside(w[1]);
            for i in 1..PANELS {
                s += if i % 2 == 1 { 4.0 } else { 2.0 } * g(w[0] + i as f64 * h);
            }
            s * h / 3.0
        })
        .sum()
}

/// Offset in pixels of edge `k` of a table of `2·half_cells` cells centred on 0.
fn cell_edge(half_cells: usize, k: usize) -> f64 {
    (k as f64 - half_cells as f64) / CELLS_PER_PIXEL as f64
}

/// One axis of a separable filter: |f| tabulated per cell for sampling, and the exact
/// integrals of |f| and f from the table's left end to each cell edge.
#[derive(Clone, Debug)]
pub struct AxisFilter {
    profile: FilterProfile,
    /// The table spans [-half_cells, half_cells) cells: a half-integer number of pixels at
    /// least the radius, so that half-pixel clipping bounds are cell edges.
    half_cells: usize,
    /// `abs_prefix[k]` = ∫|f| over the first k cells (`2·half_cells + 1` values).
    abs_prefix: Vec<f64>,
    /// `prefix[k]` = ∫f over the first k cells.
    prefix: Vec<f64>,
    /// Film size along this axis, for clipping; `None` when the filter is not clipped.
    clip: Option<u32>,
    /// The Gaussian's value at its radius, subtracted at every evaluation (0 for the others):
    /// computed once, not with every sample.
    floor: f64,
}

impl AxisFilter {
    fn new(profile: FilterProfile, clip: Option<u32>) -> Result<AxisFilter, String> {
        profile.check()?;
        let half_pixels = (profile.radius() as f64 - 0.5).max(0.0).ceil() as usize;
        let half_cells = half_pixels * CELLS_PER_PIXEL + CELLS_PER_PIXEL / 2;
        let breaks = profile.breakpoints();
        let (mut abs_prefix, mut prefix) = (vec![0.0], vec![0.0]);
        for k in 0..2 * half_cells {
            let (x0, x1) = (cell_edge(half_cells, k), cell_edge(half_cells, k + 1));
            abs_prefix.push(abs_prefix[k] + integral(&profile, &breaks, x0, x1, true));
            prefix.push(prefix[k] + integral(&profile, &breaks, x0, x1, false));
        }
        let floor = match profile {
            FilterProfile::Gaussian { stddev, radius } => gaussian(radius as f64, stddev),
            _ => 0.0,
        };
        let axis = AxisFilter { profile, half_cells, abs_prefix, prefix, clip, floor };
        // Every domain a pixel can be given must integrate to more than zero.
        let integrates = |i: u32| {
            let (lo, hi) = axis.domain(i);
            axis.prefix[hi] - axis.prefix[lo] > 0.0
        };
        if let Some(i) = (0..clip.unwrap_or(1)).find(|&i| !integrates(i)) {
            return Err(format!("{profile:?} does not integrate to a positive value over pixel {i}'s part of it"));
        }
        Ok(axis)
    }

    /// [`FilterProfile::eval`] with the Gaussian's floor precomputed.
    fn value(&self, x: f64) -> f64 {
        match self.profile {
            FilterProfile::Gaussian { stddev, radius } if x.abs() <= radius as f64 => {
                (gaussian(x, stddev) - self.floor).max(0.0)
            }
            FilterProfile::Gaussian { .. } => 0.0,
            _ => self.profile.eval(x),
        }
    }

    /// The cell range pixel `i` samples from: the whole table, or under clipping the part
    /// whose offsets stay inside the image.
    fn domain(&self, i: u32) -> (usize, usize) {
        let n = 2 * self.half_cells;
        match self.clip {
            None => (0, n),
            Some(size) => {
                let c = CELLS_PER_PIXEL;
                // The image spans offsets [-(i + ½), size - i - ½] from pixel i's centre.
                let lo = self.half_cells.saturating_sub(i as usize * c + c / 2);
                let hi = (self.half_cells + (size - 1 - i) as usize * c + c / 2).min(n);
                (lo, hi)
            }
        }
    }

    /// Offset along this axis for pixel `i` and its weight `f(x) / (pdf(x) · ∫f)` over the
    /// pixel's domain.
    fn sample(&self, u: f32, i: u32) -> (f32, f32) {
        let (lo, hi) = self.domain(i);
        let (a0, a1) = (self.abs_prefix[lo], self.abs_prefix[hi]);
        // u < 1 keeps the target below the domain's total, so the last cell whose prefix is at
        // most the target has a larger next prefix: positive mass.
        let target = a0 + (u as f64).clamp(0.0, ONE_MINUS_EPSILON as f64) * (a1 - a0);
        let k = lo + self.abs_prefix[lo + 1..hi].partition_point(|&p| p <= target);
        let mass = self.abs_prefix[k + 1] - self.abs_prefix[k];
        debug_assert!(mass > 0.0, "cell {k} of zero mass sampled");
        let t = ((target - self.abs_prefix[k]) / mass).clamp(0.0, 1.0);
        // Uniform over the part of the cell inside the support (the cells at ±r reach past
        // it), so that no sample lands where the filter is zero.
        let r = self.profile.radius() as f64;
        let (x0, x1) = (cell_edge(self.half_cells, k).max(-r), cell_edge(self.half_cells, k + 1).min(r));
        let x = x0 + t * (x1 - x0);
        let pdf = mass / (x1 - x0) / (a1 - a0);
        let integral = self.prefix[hi] - self.prefix[lo];
        (x as f32, (self.value(x) / (pdf * integral)) as f32)
    }
}

/// A pixel filter, sampled per pixel.
#[derive(Clone, Debug)]
pub enum Filter {
    /// The one-pixel box: offsets uniform in [-½, ½)², weight 1.
    Box,
    /// A separable filter f(x)·f(y).
    Separable {
        /// Along x.
        x: AxisFilter,
        /// Along y.
        y: AxisFilter,
    },
}

impl Filter {
    /// The filter `desc` names for a film of `size` pixels, or why it cannot be used.
    pub fn new(desc: FilterDesc, size: UVec2) -> Result<Filter, String> {
        match desc {
            FilterDesc::Box => Ok(Filter::Box),
            FilterDesc::Separable { x, y, clip_to_image } => {
                let clip = |n: u32| clip_to_image.then_some(n);
                Ok(Filter::Separable { x: AxisFilter::new(x, clip(size.x))?, y: AxisFilter::new(y, clip(size.y))? })
            }
        }
    }

    /// A film offset from the centre of `pixel` and the sample's weight.
    pub fn sample(&self, u: Vec2, pixel: UVec2) -> (Vec2, f32) {
        match self {
            Filter::Box => (u - Vec2::splat(0.5), 1.0),
            Filter::Separable { x, y } => {
                let (ox, wx) = x.sample(u.x, pixel.x);
                let (oy, wy) = y.sample(u.y, pixel.y);
                (Vec2::new(ox, oy), wx * wy)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;

    fn profiles() -> Vec<FilterProfile> {
        vec![
            FilterProfile::Box { radius: 1.3 },
            FilterProfile::Tent { radius: 1.0 },
            FilterProfile::Gaussian { stddev: 0.5, radius: 2.0 },
            FilterProfile::Gaussian { stddev: 0.5, radius: 1.5 },
            FilterProfile::Mitchell { b: 1.0 / 3.0, c: 1.0 / 3.0, radius: 2.0 },
            FilterProfile::Mitchell { b: 0.0, c: 0.5, radius: 2.0 },
            FilterProfile::Lanczos { radius: 3.0, tau: 3.0 },
            FilterProfile::Lanczos { radius: 4.0, tau: 3.0 },
        ]
    }

    /// ∫ f·g over `[a, b]` by a fine midpoint rule, independent of the table.
    fn quadrature(f: &FilterProfile, a: f64, b: f64, g: impl Fn(f64) -> f64) -> f64 {
        let n = 400_000;
        let h = (b - a) / n as f64;
        (0..n).map(|i| a + (i as f64 + 0.5) * h).map(|x| f.eval(x) * g(x)).sum::<f64>() * h
    }

    /// For `pixel` of a film `size` wide: E[w] = 1 and E[w·x²] = ∫x²f / ∫f over the offsets
    /// that stay in the image (all of them without clipping), within 4 standard errors of the
    /// estimate (200k samples, fixed seed); every offset lies in that domain.
    fn check_moments(f: FilterProfile, clip: bool, size: u32, pixel: u32, seed: u64) {
        let axis = AxisFilter::new(f, clip.then_some(size)).unwrap();
        let r = f.radius() as f64;
        let (a, b) =
            if clip { ((-r).max(-(pixel as f64 + 0.5)), r.min(size as f64 - pixel as f64 - 0.5)) } else { (-r, r) };
        let mut rng = Pcg32::new(seed, 1);
        let n = 200_000;
        let (mut s, mut s2, mut m, mut m2) = (0f64, 0f64, 0f64, 0f64);
        for _ in 0..n {
            let (x, w) = axis.sample(rng.next_f32(), pixel);
            assert!(x as f64 >= a - 1e-6 && x as f64 <= b + 1e-6, "{f:?}: offset {x} outside [{a}, {b}]");
            let (w, wx2) = (w as f64, (w * x * x) as f64);
            s += w;
            s2 += w * w;
            m += wx2;
            m2 += wx2 * wx2;
        }
        let nf = n as f64;
        let se = |s: f64, s2: f64| ((s2 / nf - (s / nf).powi(2)) / nf).sqrt();
        let (mean_w, se_w) = (s / nf, se(s, s2));
        assert!((mean_w - 1.0).abs() < 4.0 * se_w + 1e-6, "{f:?} pixel {pixel}: E[w] = {mean_w} ± {se_w}");
        let expected = quadrature(&f, a, b, |x| x * x) / quadrature(&f, a, b, |_| 1.0);
        let (mean_m, se_m) = (m / nf, se(m, m2));
        assert!(
            (mean_m - expected).abs() < 4.0 * se_m + 1e-6,
            "{f:?} pixel {pixel}: E[w x²] = {mean_m} ± {se_m}, exact {expected}"
        );
    }

    #[test]
    fn weights_are_unbiased_for_every_profile() {
        for (i, f) in profiles().into_iter().enumerate() {
            check_moments(f, false, 64, 10, i as u64);
        }
    }

    /// Next to the border a clipped filter keeps to the image and renormalises over it.
    #[test]
    fn clipped_weights_are_unbiased_at_the_border() {
        for (i, f) in profiles().into_iter().enumerate() {
            for (pixel, size) in [(0, 16), (1, 16), (15, 16), (0, 1), (2, 3)] {
                check_moments(f, true, size, pixel, 100 + i as u64);
            }
        }
    }

    /// The density `sample` draws from along one axis for pixel `i`: the table's, uniform over
    /// each cell's part inside the support (written here from the table, apart from `sample`).
    fn table_pdf(axis: &AxisFilter, x: f64, i: u32) -> f64 {
        let (lo, hi) = axis.domain(i);
        let r = axis.profile.radius() as f64;
        let k = ((x * CELLS_PER_PIXEL as f64).floor() as i64 + axis.half_cells as i64) as usize;
        if x.abs() >= r || k < lo || k >= hi {
            return 0.0;
        }
        let width = cell_edge(axis.half_cells, k + 1).min(r) - cell_edge(axis.half_cells, k).max(-r);
        (axis.abs_prefix[k + 1] - axis.abs_prefix[k]) / width / (axis.abs_prefix[hi] - axis.abs_prefix[lo])
    }

    /// Chi-square tests of the sampled 2D offsets, for every profile at pixel (0, 8) of a
    /// clipped 16×16 film (x cut at the left border, y whole). First against the exact density
    /// |f(x)|·|f(y)| normalised over the pixel's domain, in quarter-pixel bins: unions of whole
    /// table cells, whose probabilities the table gets exactly. Then x alone against the
    /// table's own density in bins of half a cell, where the placement inside a cell shows.
    #[test]
    fn offsets_follow_the_filter_chi2() {
        use crate::testing::Chi2Test;
        let family = 2 * profiles().len();
        for (i, f) in profiles().into_iter().enumerate() {
            let filter =
                Filter::new(FilterDesc::Separable { x: f, y: f, clip_to_image: true }, UVec2::new(16, 16)).unwrap();
            let Filter::Separable { x: axis, .. } = &filter else { unreachable!() };
            let big_r = axis.half_cells as f64 / CELLS_PER_PIXEL as f64;
            let (r, x_min) = (f.radius() as f64, -0.5);
            let norm = |a: f64, b: f64| {
                let n = 400_000;
                let h = (b - a) / n as f64;
                (0..n).map(|k| f.eval(a + (k as f64 + 0.5) * h).abs()).sum::<f64>() * h
            };
            let (nx, ny) = (norm(x_min, r), norm(-r, r));
            let bins = |a: f64, b: f64| ((b - a) * 4.0).round() as usize;
            Chi2Test::planar(
                format!("filter_offsets_{i}"),
                Vec2::new(x_min as f32, -big_r as f32),
                Vec2::splat(big_r as f32),
            )
            .resolution(bins(x_min, big_r), bins(-big_r, big_r))
            .test_count(family)
            .run(
                |u| Some(filter.sample(u, UVec2::new(0, 8)).0),
                |p: Vec2| (f.eval(p.x as f64).abs() * f.eval(p.y as f64).abs() / (nx * ny)) as f32,
            )
            .assert_passed();
            // y by a one-pixel box profile (uniform), so that only x's steps need resolving.
            let flat = FilterProfile::Box { radius: 0.5 };
            let desc = FilterDesc::Separable { x: f, y: flat, clip_to_image: true };
            let filter = Filter::new(desc, UVec2::new(16, 16)).unwrap();
            let Filter::Separable { x: ax, .. } = &filter else { unreachable!() };
            Chi2Test::planar(format!("filter_cells_{i}"), Vec2::new(x_min as f32, -0.5), Vec2::new(big_r as f32, 0.5))
                .resolution(bins(x_min, big_r) * 16, 3)
                .test_count(family)
                .run(|u| Some(filter.sample(u, UVec2::new(0, 8)).0), |p: Vec2| table_pdf(ax, p.x as f64, 0) as f32)
                .assert_passed();
        }
    }

    /// The tabulated integrals are those of the profile: a gross table error (a cell's mass
    /// taken for its signed integral) would break E[w] = 1 for the negative lobes.
    #[test]
    fn table_integrals_match_quadrature() {
        for f in profiles() {
            let axis = AxisFilter::new(f, None).unwrap();
            let r = f.radius() as f64;
            let n = axis.prefix.len() - 1;
            let exact = quadrature(&f, -r, r, |_| 1.0);
            assert!((axis.prefix[n] - exact).abs() < 1e-6 * exact.abs(), "{f:?}: {} vs {exact}", axis.prefix[n]);
            let exact_abs = {
                let h = 2.0 * r / 400_000.0;
                (0..400_000).map(|i| f.eval(-r + (i as f64 + 0.5) * h).abs()).sum::<f64>() * h
            };
            assert!((axis.abs_prefix[n] - exact_abs).abs() < 1e-6 * exact_abs, "{f:?}");
        }
    }

    /// Values from the definitions: Mitchell–Netravali at 0 and 1 (eq. 8), the windowed sinc,
    /// the tent, and the Gaussian less its value at the radius.
    #[test]
    fn profiles_follow_their_definitions() {
        let m = FilterProfile::Mitchell { b: 1.0 / 3.0, c: 1.0 / 3.0, radius: 2.0 };
        assert!((m.eval(0.0) - 8.0 / 9.0).abs() < 1e-7);
        assert!((m.eval(1.0) - 1.0 / 18.0).abs() < 1e-7);
        let cr = FilterProfile::Mitchell { b: 0.0, c: 0.5, radius: 2.0 };
        assert!((cr.eval(1.5) + 0.0625).abs() < 1e-7 && cr.eval(0.0) == 1.0);
        let l = FilterProfile::Lanczos { radius: 3.0, tau: 3.0 };
        let s = |x: f64| (std::f64::consts::PI * x).sin() / (std::f64::consts::PI * x);
        assert!((l.eval(2.5) - s(2.5) * s(2.5 / 3.0)).abs() < 1e-12 && l.eval(3.01) == 0.0);
        assert_eq!(FilterProfile::Tent { radius: 2.0 }.eval(0.5), 0.75);
        let g = FilterProfile::Gaussian { stddev: 0.5, radius: 2.0 };
        assert!((g.eval(1.0) - ((-2.0f64).exp() - (-8.0f64).exp())).abs() < 1e-12);
    }

    /// The sampler's evaluation is the profile's, to the last bit.
    #[test]
    fn sampling_evaluates_the_profile() {
        for f in profiles() {
            let axis = AxisFilter::new(f, None).unwrap();
            for k in -400..=400 {
                let x = k as f64 * 0.01;
                assert_eq!(axis.value(x), f.eval(x), "{f:?} at {x}");
            }
        }
    }

    #[test]
    fn bad_profiles_are_refused() {
        let sep = |f: FilterProfile, clip_to_image: bool| FilterDesc::Separable { x: f, y: f, clip_to_image };
        for f in [
            FilterProfile::Gaussian { stddev: 0.0, radius: 2.0 },
            FilterProfile::Box { radius: 0.0 },
            FilterProfile::Tent { radius: f32::NAN },
            FilterProfile::Tent { radius: 100.0 },
        ] {
            assert!(Filter::new(sep(f, true), UVec2::new(8, 8)).is_err(), "{f:?}");
        }
        // B = 4 is negative at the centre: the whole cubic integrates to 1, and so does every
        // clipped domain of an 8-pixel film, but a one-pixel film clips it to [-½, ½], where it
        // integrates to less than zero.
        let m = FilterProfile::Mitchell { b: 4.0, c: 0.0, radius: 2.0 };
        assert!(Filter::new(sep(m, false), UVec2::new(1, 1)).is_ok());
        assert!(Filter::new(sep(m, true), UVec2::new(8, 8)).is_ok());
        assert!(Filter::new(sep(m, true), UVec2::new(1, 1)).is_err());
    }

    #[test]
    fn box_offsets_stay_in_pixel() {
        let (o, w) = Filter::Box.sample(Vec2::new(0.0, 0.999_999), UVec2::ZERO);
        assert_eq!(w, 1.0);
        assert!(o.x >= -0.5 && o.y < 0.5);
    }
}
