//! Heterogeneous media: coefficients that vary in space, given by voxel grids (Mitsuba's
//! `heterogeneous` medium with `gridvolume`s, pbrt-v4's `uniformgrid` and `rgbgrid`).
//!
//! A path crosses one by delta tracking against a constant majorant σ̄ ≥ max σ_t (Woodcock
//! et al. 1965): tentative collisions are sampled from σ̄·e^(−σ̄t), and at each the path
//! absorbs, scatters or passes on (a null collision, σ_n = σ̄ − σ_t). The event is picked with
//! probabilities proportional to the path throughput times σ_a, σ_s and σ_n, each by its
//! largest channel, and the throughput multiplied by σ_event/(σ̄·P_event): Kutz et al. 2017,
//! "Spectral and Decomposition Tracking for Rendering Heterogeneous Volumes", §4 (spectral
//! tracking), unbiased in every channel of a chromatic medium and with bounded weights.
//! Shadow rays estimate transmittance by ratio tracking (Novák et al. 2014): the product of
//! σ_n/σ̄ over the tentative collisions. Both need an unbounded number of random numbers per
//! segment; they come from the path's own generator, seeded by its pixel and sample, so that
//! images do not depend on the thread count.

use crate::color::Rgb;
use crate::math::{Mat4, Ray, Vec3};
use crate::sampler::Pcg32;

/// How a grid is read between its samples, which sit at the centres of its cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GridFilter {
    /// Trilinear interpolation of the eight nearest samples.
    Trilinear,
    /// The sample of the cell the point is in.
    Nearest,
}

/// What a grid holds beyond its outermost samples' centres (still within its unit cube).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GridBorder {
    /// The edge samples' values (Mitsuba's `clamp` wrap mode).
    Clamp,
    /// Zero: values fade to it over the last half cell (pbrt-v4's `SampledGrid`).
    Zero,
}

/// A grid of non-negative values, one or three channels per sample, filling the unit cube
/// of its local space (its samples at the centres of `res` cells along each axis), placed in
/// the world by a transform; zero outside the cube.
#[derive(Clone, Debug)]
pub struct VolumeGrid {
    /// World to the grid's local space, where it fills [0, 1]³.
    to_local: Mat4,
    res: [usize; 3],
    channels: usize,
    /// Sample (x, y, z), channel c at `((z·ny + y)·nx + x)·channels + c`.
    data: Vec<f32>,
    filter: GridFilter,
    border: GridBorder,
    /// The largest value per channel (also a bound on every interpolated value).
    max: Rgb,
}

impl VolumeGrid {
    /// A grid of `res` samples with `channels` (1 or 3) values each, laid out x fastest,
    /// then y, then z, its unit cube placed by `to_world`. Errors name what is wrong.
    pub fn new(
        res: [usize; 3],
        channels: usize,
        data: Vec<f32>,
        to_world: Mat4,
        filter: GridFilter,
        border: GridBorder,
    ) -> Result<VolumeGrid, String> {
        if channels != 1 && channels != 3 {
            return Err(format!("a grid has 1 or 3 channels, not {channels}"));
        }
        let count = res.iter().try_fold(channels, |n, &r| if r == 0 { None } else { n.checked_mul(r) });
        if count != Some(data.len()) {
            return Err(format!(
                "a grid of {}×{}×{} samples with {channels} channels needs {} values, not {}",
                res[0],
                res[1],
                res[2],
                count.map_or("more than usize::MAX".into(), |n| n.to_string()),
                data.len()
            ));
        }
        if let Some(i) = data.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
            return Err(format!("value {i} of the grid is {}, not finite and ≥ 0", data[i]));
        }
        let to_local = to_world.inverse();
        if !to_local.is_finite() || to_world.determinant() == 0.0 {
            return Err(format!("the grid's transform is not invertible: {to_world:?}"));
        }
        let mut max = [0f32; 3];
        for (i, v) in data.iter().enumerate() {
            let c = i % channels;
            max[c] = max[c].max(*v);
        }
        let max = if channels == 1 { Rgb::splat(max[0]) } else { Rgb::from(max) };
        Ok(VolumeGrid { to_local, res, channels, data, filter, border, max })
    }

    /// The largest value per channel.
    pub fn max(&self) -> Rgb {
        self.max
    }

    /// Samples along each axis.
    pub fn resolution(&self) -> [usize; 3] {
        self.res
    }

    /// The parameters (t0, t1), t0 < t1, over which `ray` is inside the grid's unit cube and
    /// within (0, `t_end`); `None` if it never is.
    pub fn clip(&self, ray: &Ray, t_end: f32) -> Option<(f32, f32)> {
        let o = self.to_local.transform_point3(ray.o);
        let d = self.to_local.transform_vector3(ray.d);
        let (mut t0, mut t1) = (0f32, t_end);
        for a in 0..3 {
            let inv = 1.0 / d[a];
            let (near, far) = ((0.0 - o[a]) * inv, (1.0 - o[a]) * inv);
            // f32::max/min drop a NaN (a ray along a face), leaving the other bound.
            t0 = t0.max(near.min(far));
            t1 = t1.min(near.max(far));
        }
        (t0 < t1).then_some((t0, t1))
    }

    /// The value at world point `p` (zero outside the unit cube).
    pub fn eval(&self, p: Vec3) -> Rgb {
        let q = self.to_local.transform_point3(p);
        if !(q.cmpge(Vec3::ZERO).all() && q.cmple(Vec3::ONE).all()) {
            return Rgb::BLACK;
        }
        let n = self.res.map(|r| r as f32);
        match self.filter {
            GridFilter::Nearest => {
                let i = [0, 1, 2].map(|a| ((q[a] * n[a]) as isize).min(self.res[a] as isize - 1));
                self.sample(i)
            }
            GridFilter::Trilinear => {
                // Cell-centred samples: sample i sits at (i + ½)/n.
                let s = [0, 1, 2].map(|a| q[a] * n[a] - 0.5);
                let i = s.map(|x| x.floor());
                let f = [0, 1, 2].map(|a| s[a] - i[a]);
                let i = i.map(|x| x as isize);
                let mut v = Rgb::BLACK;
                for corner in 0..8 {
                    let bit = |a: usize| (corner >> a) & 1;
                    let w: f32 = (0..3).map(|a| if bit(a) == 1 { f[a] } else { 1.0 - f[a] }).product();
                    if w > 0.0 {
                        v += self.sample([0, 1, 2].map(|a| i[a] + bit(a) as isize)) * w;
                    }
                }
                v
            }
        }
    }

    /// Sample `i`, by the border rule where it lies outside the grid.
    fn sample(&self, i: [isize; 3]) -> Rgb {
        let mut index = 0;
        for a in (0..3).rev() {
            let r = self.res[a] as isize;
            let k = match self.border {
                GridBorder::Clamp => i[a].clamp(0, r - 1),
                GridBorder::Zero if (0..r).contains(&i[a]) => i[a],
                GridBorder::Zero => return Rgb::BLACK,
            };
            index = index * r as usize + k as usize;
        }
        let v = &self.data[index * self.channels..];
        if self.channels == 1 {
            Rgb::splat(v[0])
        } else {
            Rgb::new(v[0], v[1], v[2])
        }
    }
}

/// How grids give a heterogeneous medium's coefficients, relative to the medium's σ_a and
/// σ_s (its coefficients "at unit density").
#[derive(Clone, Debug)]
pub enum Density {
    /// σ_a(x) = σ_a·d(x), σ_s(x) = σ_s·d(x) (pbrt's `uniformgrid`, Mitsuba's `heterogeneous`
    /// with a constant albedo).
    Scaled(VolumeGrid),
    /// Mitsuba's `heterogeneous` with a grid albedo α: σ_a(x) = σ_a·(1 − α(x))·t(x),
    /// σ_s(x) = σ_s·α(x)·t(x), t being the extinction grid (values of α in [0, 1]).
    Albedo {
        /// The extinction grid; its cube bounds the medium.
        extinction: VolumeGrid,
        /// The single-scattering albedo.
        albedo: VolumeGrid,
    },
    /// pbrt's `rgbgrid`: σ_a(x) = σ_a·a(x), σ_s(x) = σ_s·s(x), both grids on one cube.
    Coefficients {
        /// The absorption grid; its cube bounds the medium.
        absorption: VolumeGrid,
        /// The scattering grid.
        scattering: VolumeGrid,
    },
}

/// A heterogeneous medium's grids. Two media are the same only if they share these (compared
/// by address: grids are large, and a scene names each once).
#[derive(Debug)]
pub struct GridDensity {
    density: Density,
}

impl PartialEq for GridDensity {
    fn eq(&self, other: &GridDensity) -> bool {
        std::ptr::eq(self, other)
    }
}

/// Where a tracked flight ends ([`GridDensity::track`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrackedEvent {
    /// It scattered at this ray parameter.
    Scattered(f32),
    /// It was absorbed: the path ends.
    Absorbed,
    /// It reached the end of the segment.
    Passed,
}

impl GridDensity {
    /// The medium's density (an albedo grid's values must lie in [0, 1]).
    pub fn new(density: Density) -> Result<GridDensity, String> {
        if let Density::Albedo { albedo, .. } = &density {
            if albedo.max.max_component() > 1.0 {
                return Err(format!("albedo values must lie in [0, 1]; the grid has {}", albedo.max.max_component()));
            }
        }
        Ok(GridDensity { density })
    }

    /// The grids' kind and the bounding grid's resolution, for reports.
    pub fn describe(&self) -> String {
        let (kind, grid) = match &self.density {
            Density::Scaled(g) => ("density", g),
            Density::Albedo { extinction, .. } => ("extinction and albedo", extinction),
            Density::Coefficients { absorption, .. } => ("absorption and scattering", absorption),
        };
        let [x, y, z] = grid.res;
        format!("{kind} grid {x}×{y}×{z}")
    }

    /// The grid whose cube bounds the medium.
    fn bounds(&self) -> &VolumeGrid {
        match &self.density {
            Density::Scaled(g) => g,
            Density::Albedo { extinction, .. } => extinction,
            Density::Coefficients { absorption, .. } => absorption,
        }
    }

    /// (σ_a, σ_s) at world point `p`, for the unit-density coefficients `sigma_a`, `sigma_s`.
    pub fn coefficients(&self, sigma_a: Rgb, sigma_s: Rgb, p: Vec3) -> (Rgb, Rgb) {
        match &self.density {
            Density::Scaled(g) => {
                let d = g.eval(p);
                (sigma_a * d, sigma_s * d)
            }
            Density::Albedo { extinction, albedo } => {
                let t = extinction.eval(p);
                if t.is_black() {
                    return (Rgb::BLACK, Rgb::BLACK);
                }
                let a = albedo.eval(p);
                (sigma_a * (Rgb::WHITE - a) * t, sigma_s * a * t)
            }
            Density::Coefficients { absorption, scattering } => {
                (sigma_a * absorption.eval(p), sigma_s * scattering.eval(p))
            }
        }
    }

    /// A bound σ̄ on σ_t over the medium, the same for every channel.
    pub fn majorant(&self, sigma_a: Rgb, sigma_s: Rgb) -> f32 {
        let bound = match &self.density {
            Density::Scaled(g) => (sigma_a + sigma_s) * g.max,
            Density::Albedo { extinction, .. } => {
                let m = Rgb::new(sigma_a.r.max(sigma_s.r), sigma_a.g.max(sigma_s.g), sigma_a.b.max(sigma_s.b));
                m * extinction.max
            }
            Density::Coefficients { absorption, scattering } => sigma_a * absorption.max + sigma_s * scattering.max,
        };
        bound.max_component()
    }

    /// Delta tracking along `ray` over (0, `t_end`) (see the module's description), for a path
    /// of throughput `beta`: where it ends and the factor on its throughput. The first
    /// distance comes from `u`, everything after it from `rng`.
    #[allow(clippy::too_many_arguments)]
    pub fn track(
        &self,
        sigma_a: Rgb,
        sigma_s: Rgb,
        ray: &Ray,
        t_end: f32,
        beta: Rgb,
        mut u: f32,
        rng: &mut Pcg32,
    ) -> (TrackedEvent, Rgb) {
        let majorant = self.majorant(sigma_a, sigma_s);
        let mut weight = Rgb::WHITE;
        let Some((mut t, t1)) = self.bounds().clip(ray, t_end).filter(|_| majorant > 0.0) else {
            return (TrackedEvent::Passed, weight);
        };
        // Distances in ray parameters: σ̄ per unit length times the ray's length per parameter.
        let rate = majorant * ray.d.length();
        loop {
            t -= (1.0 - u).ln() / rate;
            if t >= t1 {
                return (TrackedEvent::Passed, weight);
            }
            let (sa, ss) = self.coefficients(sigma_a, sigma_s, ray.at(t));
            let sn = (Rgb::splat(majorant) - sa - ss).map(|x| x.max(0.0));
            let history = beta * weight;
            let (pa, ps, pn) =
                ((history * sa).max_component(), (history * ss).max_component(), (history * sn).max_component());
            let total = pa + ps + pn;
            if total.is_nan() || total <= 0.0 {
                return (TrackedEvent::Absorbed, Rgb::BLACK); // the throughput is black already
            }
            let x = rng.next_f32() * total;
            if pn > 0.0 && (x < pn || ps + pa == 0.0) {
                weight *= sn * (total / (pn * majorant));
                u = rng.next_f32();
            } else if ps > 0.0 && (x < pn + ps || pa == 0.0) {
                weight *= ss * (total / (ps * majorant));
                return (TrackedEvent::Scattered(t), weight);
            } else {
                return (TrackedEvent::Absorbed, Rgb::BLACK);
            }
        }
    }

    /// The transmittance along `ray` over (0, `t_end`) by ratio tracking: unbiased, with
    /// Russian roulette (pbrt-v4's) once it has fallen below 0.05 in every channel.
    pub fn transmittance(&self, sigma_a: Rgb, sigma_s: Rgb, ray: &Ray, t_end: f32, rng: &mut Pcg32) -> Rgb {
        let majorant = self.majorant(sigma_a, sigma_s);
        let mut tr = Rgb::WHITE;
        let Some((mut t, t1)) = self.bounds().clip(ray, t_end).filter(|_| majorant > 0.0) else {
            return tr;
        };
        let rate = majorant * ray.d.length();
        loop {
            t -= (1.0 - rng.next_f32()).ln() / rate;
            if t >= t1 {
                return tr;
            }
            let (sa, ss) = self.coefficients(sigma_a, sigma_s, ray.at(t));
            tr *= (Rgb::splat(majorant) - sa - ss).map(|x| x.max(0.0)) * (1.0 / majorant);
            if tr.is_black() {
                return tr;
            }
            if tr.max_component() < 0.05 {
                if rng.next_f32() < 0.75 {
                    return Rgb::BLACK;
                }
                tr /= 0.25;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 4×1×1 grid along x over the box [0, 1]³ moved to x ∈ [2, 4] (scaled by 2 in x).
    fn row(values: [f32; 4], border: GridBorder, filter: GridFilter) -> VolumeGrid {
        let to_world = Mat4::from_translation(Vec3::new(2.0, 0.0, 0.0)) * Mat4::from_scale(Vec3::new(2.0, 1.0, 1.0));
        VolumeGrid::new([4, 1, 1], 1, values.to_vec(), to_world, filter, border).unwrap()
    }

    fn at(g: &VolumeGrid, x: f32) -> f32 {
        g.eval(Vec3::new(x, 0.5, 0.5)).r
    }

    /// Samples sit at cell centres: trilinear lookups return them there and blend linearly
    /// between; beyond the outer centres the clamped grid holds the edge values, the zero-
    /// bordered one fades to half at the face; nearest takes the cell's; outside it is 0.
    #[test]
    fn lookups_follow_the_filter_and_border() {
        let v = [1.0, 3.0, 0.0, 2.0];
        let clamp = row(v, GridBorder::Clamp, GridFilter::Trilinear);
        let zero = row(v, GridBorder::Zero, GridFilter::Trilinear);
        // Cell i's centre at world x = 2 + 2·(i + ½)/4.
        for (i, &want) in v.iter().enumerate() {
            let x = 2.0 + (i as f32 + 0.5) / 2.0;
            assert!((at(&clamp, x) - want).abs() < 1e-6 && (at(&zero, x) - want).abs() < 1e-6, "sample {i}");
        }
        assert!((at(&clamp, 2.5) - 2.0).abs() < 1e-6, "halfway between samples 0 and 1");
        assert!((at(&clamp, 2.125) - 1.0).abs() < 1e-6 && (at(&clamp, 3.99) - 2.0).abs() < 1e-6);
        assert!((at(&zero, 2.0) - 0.5).abs() < 1e-6 && (at(&zero, 4.0) - 1.0).abs() < 1e-6);
        // Off the y centre the zero border fades too: a quarter of the way from the face.
        assert!((zero.eval(Vec3::new(2.25, 0.25, 0.5)).r - 0.75).abs() < 1e-6);
        assert!((clamp.eval(Vec3::new(2.25, 0.25, 0.5)).r - 1.0).abs() < 1e-6);
        let nearest = row(v, GridBorder::Clamp, GridFilter::Nearest);
        assert_eq!([2.1, 2.6, 3.4, 3.6, 4.0].map(|x| at(&nearest, x)), [1.0, 3.0, 0.0, 2.0, 2.0]);
        for p in [Vec3::new(1.9, 0.5, 0.5), Vec3::new(3.0, 1.1, 0.5), Vec3::new(3.0, 0.5, -0.1)] {
            assert_eq!(clamp.eval(p), Rgb::BLACK, "{p}");
        }
        assert_eq!(clamp.max(), Rgb::splat(3.0));
        // Three channels, interleaved.
        let rgb = VolumeGrid::new(
            [1, 1, 2],
            3,
            vec![1.0, 2.0, 3.0, 5.0, 6.0, 7.0],
            Mat4::IDENTITY,
            GridFilter::Trilinear,
            GridBorder::Clamp,
        )
        .unwrap();
        assert_eq!(rgb.eval(Vec3::new(0.5, 0.5, 0.5)), Rgb::new(3.0, 4.0, 5.0));
        assert_eq!(rgb.max(), Rgb::new(5.0, 6.0, 7.0));
    }

    #[test]
    fn bad_grids_are_errors() {
        let new =
            |res, ch, data: Vec<f32>, m| VolumeGrid::new(res, ch, data, m, GridFilter::Trilinear, GridBorder::Zero);
        assert!(new([2, 1, 1], 1, vec![1.0], Mat4::IDENTITY).unwrap_err().contains("needs 2 values"));
        assert!(new([1, 1, 1], 2, vec![1.0; 2], Mat4::IDENTITY).unwrap_err().contains("1 or 3 channels"));
        assert!(new([1, 1, 1], 1, vec![f32::NAN], Mat4::IDENTITY).unwrap_err().contains("NaN"));
        assert!(new([1, 1, 1], 1, vec![-1.0], Mat4::IDENTITY).unwrap_err().contains("≥ 0"));
        assert!(new([1, 1, 1], 1, vec![1.0], Mat4::ZERO).unwrap_err().contains("not invertible"));
        let albedo = new([1, 1, 1], 1, vec![1.5], Mat4::IDENTITY).unwrap();
        let extinction = new([1, 1, 1], 1, vec![1.0], Mat4::IDENTITY).unwrap();
        assert!(GridDensity::new(Density::Albedo { extinction, albedo }).unwrap_err().contains("[0, 1]"));
    }

    /// The ray's parameter range inside the grid's (placed) cube.
    #[test]
    fn rays_are_clipped_to_the_cube() {
        let g = row([1.0; 4], GridBorder::Zero, GridFilter::Trilinear);
        let ray = Ray::new(Vec3::new(0.0, 0.5, 0.5), Vec3::new(4.0, 0.0, 0.0));
        assert_eq!(g.clip(&ray, f32::INFINITY), Some((0.5, 1.0)));
        assert_eq!(g.clip(&ray, 0.75), Some((0.5, 0.75)));
        assert_eq!(g.clip(&ray, 0.25), None);
        assert_eq!(g.clip(&Ray::new(Vec3::new(3.0, 0.5, 0.5), Vec3::X), f32::INFINITY), Some((0.0, 1.0)));
        assert_eq!(g.clip(&Ray::new(Vec3::new(0.0, 2.0, 0.5), Vec3::X), f32::INFINITY), None);
    }

    /// A chromatic medium over the grid of `row` along a ray of length 2 per parameter that
    /// enters at t = 1 and leaves at t = 2.
    fn setup() -> (GridDensity, Rgb, Rgb, Ray) {
        let density =
            GridDensity::new(Density::Scaled(row([0.2, 1.5, 0.0, 0.8], GridBorder::Zero, GridFilter::Trilinear)))
                .unwrap();
        let ray = Ray::new(Vec3::new(0.0, 0.5, 0.5), Vec3::new(2.0, 0.0, 0.0));
        (density, Rgb::new(0.3, 0.1, 0.0), Rgb::new(0.5, 1.2, 2.0), ray)
    }

    /// (σ_t, σ_s) per unit parameter at parameter `t`, and the optical depth from 0 to `t`
    /// by the midpoint rule in f64 (the density is piecewise linear: exact to ~1e-9).
    fn exact<'a>(
        d: &'a GridDensity,
        sa: Rgb,
        ss: Rgb,
        ray: &'a Ray,
    ) -> impl Fn(f64) -> ([f64; 3], [f64; 3], [f64; 3]) + 'a {
        move |t: f64| {
            let coeff = |s: f64| {
                let (a, b) = d.coefficients(sa, ss, ray.at(s as f32));
                let len = ray.d.length() as f64;
                ((a + b).to_array().map(|x| x as f64 * len), b.to_array().map(|x| x as f64 * len))
            };
            let n = 4000;
            let mut depth = [0f64; 3];
            for i in 0..n {
                let s = t * (i as f64 + 0.5) / n as f64;
                let (st, _) = coeff(s);
                for c in 0..3 {
                    depth[c] += st[c] * t / n as f64;
                }
            }
            let (st, ssv) = coeff(t);
            (st, ssv, depth)
        }
    }

    /// Ratio tracking is unbiased in every channel: its mean over 200 000 runs lies within
    /// 4 standard errors of exp(−τ), τ by quadrature, for a segment ending inside the grid
    /// and one passing through it.
    #[test]
    fn ratio_tracking_estimates_the_transmittance() {
        let (d, sa, ss, ray) = setup();
        let f = exact(&d, sa, ss, &ray);
        let mut rng = Pcg32::new(7, 3);
        for t_end in [1.6f32, f32::INFINITY] {
            let want = f(t_end.min(3.0) as f64).2.map(|x| (-x).exp());
            let n = 200_000;
            let (mut sum, mut sq) = ([0f64; 3], [0f64; 3]);
            for _ in 0..n {
                let tr = d.transmittance(sa, ss, &ray, t_end, &mut rng).to_array();
                for c in 0..3 {
                    sum[c] += tr[c] as f64;
                    sq[c] += (tr[c] as f64).powi(2);
                }
            }
            for c in 0..3 {
                let mean = sum[c] / n as f64;
                let se = ((sq[c] / n as f64 - mean * mean).max(0.0) / n as f64).sqrt();
                assert!(
                    (mean - want[c]).abs() < 4.0 * se + 1e-5,
                    "t_end {t_end} channel {c}: {mean} ± {se} vs {}",
                    want[c]
                );
            }
        }
    }

    /// Spectral tracking is unbiased in every channel, with history weights that differ by
    /// channel: over 400 000 flights the pass weights average T(end) and the scatter weights
    /// times h(t) = e^(−t) average ∫ T(t)·σ_s(t)·h(t) dt (quadrature), within 4 standard
    /// errors; absorptions carry no weight.
    #[test]
    fn spectral_tracking_is_unbiased_per_channel() {
        let (d, sa, ss, ray) = setup();
        let f = exact(&d, sa, ss, &ray);
        let t_end = 1.8f32;
        let (want_pass, want_scatter) = {
            let pass = f(t_end as f64).2.map(|x| (-x).exp());
            let (n, (a, b)) = (2000, (1.0f64, t_end as f64));
            let mut scatter = [0f64; 3];
            for i in 0..n {
                let t = a + (b - a) * (i as f64 + 0.5) / n as f64;
                let (_, s, depth) = f(t);
                for c in 0..3 {
                    scatter[c] += (-depth[c]).exp() * s[c] * (-t).exp() * (b - a) / n as f64;
                }
            }
            (pass, scatter)
        };
        let mut rng = Pcg32::new(11, 5);
        let n = 400_000;
        let (mut pass, mut scatter) = ([[0f64; 2]; 3], [[0f64; 2]; 3]);
        for _ in 0..n {
            let u = rng.next_f32();
            let (event, w) = d.track(sa, ss, &ray, t_end, Rgb::new(1.0, 0.5, 0.1), u, &mut rng);
            let (acc, h) = match event {
                TrackedEvent::Passed => (&mut pass, 1.0),
                TrackedEvent::Scattered(t) => {
                    assert!((1.0..t_end).contains(&t), "{t}");
                    (&mut scatter, (-t as f64).exp())
                }
                TrackedEvent::Absorbed => {
                    assert_eq!(w, Rgb::BLACK);
                    continue;
                }
            };
            for (c, w) in w.to_array().into_iter().enumerate() {
                acc[c][0] += w as f64 * h;
                acc[c][1] += (w as f64 * h).powi(2);
            }
        }
        for (name, acc, want) in [("pass", pass, want_pass), ("scatter", scatter, want_scatter)] {
            for c in 0..3 {
                let mean = acc[c][0] / n as f64;
                let se = ((acc[c][1] / n as f64 - mean * mean).max(0.0) / n as f64).sqrt();
                assert!((mean - want[c]).abs() < 4.0 * se + 1e-5, "{name} channel {c}: {mean} ± {se} vs {}", want[c]);
            }
        }
    }
}
