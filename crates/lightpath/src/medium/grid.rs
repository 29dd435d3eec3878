//! Heterogeneous media: coefficients that vary in space, given by voxel grids (Mitsuba's
//! `heterogeneous` medium with `gridvolume`s, pbrt-v4's `uniformgrid` and `rgbgrid`), by
//! sparse grids (pbrt-v4's `nanovdb`, [`super::sparse`]), or by pbrt-v4's procedural `cloud`
//! field over a box ([`super::cloud`]). A sparse temperature grid may make the medium emit
//! blackbody light ([`Temperature`]).
//!
//! A path crosses one by delta tracking against a majorant σ̄ ≥ σ_t (Woodcock et al. 1965),
//! constant over each cell of a coarse grid over the medium (up to 16³ cells, walked by a 3D
//! DDA, as pbrt-v4's `MajorantGrid`), so that empty and thin regions cost few tentative
//! collisions: these are sampled from σ̄·e^(−σ̄t), and at each the path
//! absorbs, scatters or passes on (a null collision, σ_n = σ̄ − σ_t). The event is picked with
//! probabilities proportional to the path throughput times σ_a, σ_s and σ_n, each by its
//! largest channel, and the throughput multiplied by σ_event/(σ̄·P_event): Kutz et al. 2017,
//! "Spectral and Decomposition Tracking for Rendering Heterogeneous Volumes", §4 (spectral
//! tracking), unbiased in every channel of a chromatic medium and with bounded weights.
//! Shadow rays estimate transmittance by ratio tracking (Novák et al. 2014): the product of
//! σ_n/σ̄ over the tentative collisions. Both need an unbounded number of random numbers per
//! segment; they come from the path's own generator, seeded by its pixel and sample, so that
//! images do not depend on the thread count.

use super::cloud::Cloud;
use super::sparse::SparseGrid;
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
    /// The edge samples' values (Mitsuba's `clamp` wrap mode; also its `mirror` one, which
    /// within the cube reflects an edge sample onto itself).
    Clamp,
    /// The samples of the opposite face, as if the grid tiled space (Mitsuba's `repeat`).
    Repeat,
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

    /// A bound, per channel, on the values [`VolumeGrid::eval`] returns at local points in the
    /// box `lo`–`hi` of the unit cube: the largest sample whose filter reaches into the box,
    /// with a sample's margin for rounding.
    fn max_over(&self, lo: Vec3, hi: Vec3) -> Rgb {
        let range = |a: usize| {
            let n = self.res[a] as f32;
            let (l, h) = match self.filter {
                GridFilter::Trilinear => {
                    ((lo[a] * n - 0.5).floor() as isize - 1, (hi[a] * n - 0.5).floor() as isize + 2)
                }
                GridFilter::Nearest => ((lo[a] * n).floor() as isize - 1, (hi[a] * n).floor() as isize + 1),
            };
            let last = self.res[a] as isize - 1;
            if self.border == GridBorder::Repeat && (l < 0 || h > last) {
                return (0, last as usize); // the samples across the cube come in too
            }
            (l.clamp(0, last) as usize, h.clamp(0, last) as usize)
        };
        let ([x0, x1], [y0, y1], [z0, z1]) = (range(0).into(), range(1).into(), range(2).into());
        let mut m = [0f32; 3];
        for z in z0..=z1 {
            for y in y0..=y1 {
                let row = (z * self.res[1] + y) * self.res[0];
                for v in
                    self.data[(row + x0) * self.channels..(row + x1 + 1) * self.channels].chunks_exact(self.channels)
                {
                    for (m, v) in m.iter_mut().zip(v.iter().cycle()) {
                        *m = m.max(*v);
                    }
                }
            }
        }
        Rgb::from(m)
    }

    /// Sample `i`, by the border rule where it lies outside the grid.
    fn sample(&self, i: [isize; 3]) -> Rgb {
        let mut index = 0;
        for a in (0..3).rev() {
            let r = self.res[a] as isize;
            let k = match self.border {
                GridBorder::Clamp => i[a].clamp(0, r - 1),
                GridBorder::Repeat => i[a].rem_euclid(r),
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
    /// pbrt's `cloud`: σ_a(x) = σ_a·d(x), σ_s(x) = σ_s·d(x) with d the procedural field, inside
    /// a box.
    Cloud {
        /// 1 over the medium's box (a single sample), which it bounds.
        bounds: VolumeGrid,
        /// The density field, at most 1.
        cloud: Cloud,
    },
    /// pbrt's `nanovdb`: σ_a(x) = σ_a·d(x), σ_s(x) = σ_s·d(x) with d a sparse grid, inside a
    /// box (pbrt's: that of the grid's active voxels).
    Sparse {
        /// 1 over the medium's box (a single sample), which it bounds.
        bounds: VolumeGrid,
        /// The density.
        grid: SparseGrid,
    },
}

/// Blackbody emission by a temperature grid (pbrt-v4's `nanovdb` medium): where the grid's
/// value T gives a temperature (T − offset)·scale above 100 K, the medium emits
/// σ_a·`Lescale`·B, B the blackbody spectrum at that temperature normalised to a peak of 1
/// (pbrt's `BlackbodySpectrum`), as RGB from a table over temperatures.
#[derive(Clone, Debug)]
pub struct Temperature {
    /// The temperature grid.
    pub grid: SparseGrid,
    /// pbrt's `temperatureoffset`.
    pub offset: f32,
    /// pbrt's `temperaturescale`.
    pub scale: f32,
    /// The radiance (times `Lescale`) at temperatures `first + i·step` kelvin, linearly
    /// interpolated between and held beyond the last.
    pub table: Vec<Rgb>,
    /// The table's first temperature, in kelvin.
    pub first: f32,
    /// The temperature step between its entries, in kelvin.
    pub step: f32,
}

impl Temperature {
    /// The emitted radiance per unit absorption at world point `p`.
    #[inline(never)]
    fn radiance(&self, p: Vec3) -> Rgb {
        let t = (self.grid.eval(p) - self.offset) * self.scale;
        if !(t > 100.0) || self.table.is_empty() {
            return Rgb::BLACK;
        }
        let x = ((t - self.first) / self.step).max(0.0);
        let i = (x as usize).min(self.table.len() - 1);
        let j = (i + 1).min(self.table.len() - 1);
        let f = (x - i as f32).min(1.0);
        self.table[i] * (1.0 - f) + self.table[j] * f
    }
}

impl Density {
    /// pbrt's `cloud` medium: `cloud` inside the box that `box_to_world` places the unit cube
    /// as.
    pub fn cloud(cloud: Cloud, box_to_world: Mat4) -> Result<Density, String> {
        Ok(Density::Cloud { bounds: unit_box(box_to_world)?, cloud })
    }

    /// pbrt's `nanovdb` medium: `grid` inside the box that `box_to_world` places the unit
    /// cube as.
    pub fn sparse(grid: SparseGrid, box_to_world: Mat4) -> Result<Density, String> {
        Ok(Density::Sparse { bounds: unit_box(box_to_world)?, grid })
    }
}

/// 1 over the box that `to_world` places the unit cube as, 0 outside it.
fn unit_box(to_world: Mat4) -> Result<VolumeGrid, String> {
    VolumeGrid::new([1; 3], 1, vec![1.0], to_world, GridFilter::Nearest, GridBorder::Clamp)
}

/// A heterogeneous medium's grids. Two media are the same only if they share these (compared
/// by address: grids are large, and a scene names each once).
#[derive(Debug)]
pub struct GridDensity {
    density: Density,
    majorants: Majorants,
    temperature: Option<Temperature>,
    /// Every cell's grey majorant for the coefficients it was first walked with (a medium's
    /// own), so that a walk reads one number per cell crossed instead of recomputing it.
    grey: std::sync::OnceLock<GreyMajorants>,
}

/// [`GridDensity::cell_majorant`] of every cell for one pair of unit-density coefficients.
#[derive(Debug)]
struct GreyMajorants {
    sigma_a: Rgb,
    sigma_s: Rgb,
    cells: Box<[f32]>,
}

impl PartialEq for GridDensity {
    fn eq(&self, other: &GridDensity) -> bool {
        std::ptr::eq(self, other)
    }
}

/// Cells of largest grid values over the bounding grid's unit cube, from which each cell's
/// majorant follows for the medium's coefficients ([`GridDensity::cell_majorant`]).
#[derive(Clone, Debug)]
struct Majorants {
    res: [usize; 3],
    /// Per cell, the bound of the bounding grid (the density, extinction or absorption grid).
    first: Vec<Rgb>,
    /// Per cell, the bound of the scattering grid (pbrt's `rgbgrid` only).
    second: Vec<Rgb>,
}

/// Majorant cells along each axis at most (pbrt-v4's resolution; 64 for its sparse grids,
/// which are typically larger and emptier).
const MAJORANT_CELLS: usize = 16;
const SPARSE_MAJORANT_CELLS: usize = 64;

impl Majorants {
    fn new(density: &Density) -> Majorants {
        let (first, second) = match density {
            Density::Scaled(g) | Density::Albedo { extinction: g, .. } | Density::Cloud { bounds: g, .. } => (g, None),
            Density::Coefficients { absorption, scattering } => (absorption, Some(scattering)),
            Density::Sparse { bounds, grid } => return Majorants::sparse(bounds, grid),
        };
        // As fine as the finer grid on the cube (an rgbgrid's missing coefficient is a single
        // sample of 1), up to the cap.
        let finest = match second {
            Some(g) if g.to_local == first.to_local => [0, 1, 2].map(|a| first.res[a].max(g.res[a])),
            _ => first.res,
        };
        let res = finest.map(|n| n.min(MAJORANT_CELLS));
        let cells = |g: &VolumeGrid| -> Vec<Rgb> {
            if g.to_local != first.to_local {
                return vec![g.max; res.iter().product()]; // not on the same cube: its maximum
            }
            let mut v = Vec::with_capacity(res.iter().product());
            for z in 0..res[2] {
                for y in 0..res[1] {
                    for x in 0..res[0] {
                        let corner = |i: [usize; 3]| Vec3::from([0, 1, 2].map(|a| i[a] as f32 / res[a] as f32));
                        v.push(g.max_over(corner([x, y, z]), corner([x + 1, y + 1, z + 1])));
                    }
                }
            }
            v
        };
        Majorants { res, first: cells(first), second: second.map(cells).unwrap_or_default() }
    }

    /// Cells over the box of a sparse grid: as many along each axis as the box spans voxels,
    /// up to the cap, each bounding the values the voxels it reaches (by its corners mapped
    /// to index space, and the filter's one voxel beyond) hold.
    fn sparse(bounds: &VolumeGrid, grid: &SparseGrid) -> Majorants {
        let box_to_index = grid.world_to_index() * bounds.to_local.inverse();
        let res = [0, 1, 2].map(|a| {
            let edge = box_to_index.transform_vector3(Vec3::from([0, 1, 2].map(|b| f32::from(a == b))));
            (edge.length().ceil() as usize).clamp(1, SPARSE_MAJORANT_CELLS)
        });
        let mut first = Vec::with_capacity(res.iter().product());
        for z in 0..res[2] {
            for y in 0..res[1] {
                for x in 0..res[0] {
                    let (mut lo, mut hi) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
                    for c in 0..8 {
                        let i = [x, y, z];
                        let corner = Vec3::from([0, 1, 2].map(|a| (i[a] + (c >> a & 1)) as f32 / res[a] as f32));
                        let q = box_to_index.transform_point3(corner);
                        (lo, hi) = (lo.min(q), hi.max(q));
                    }
                    // A little slack for the rounding of the maps.
                    let slack = Vec3::splat(1e-3) + (hi - lo) * 1e-5;
                    first.push(Rgb::splat(grid.max_over_index_box(lo - slack, hi + slack)));
                }
            }
        }
        Majorants { res, first, second: Vec::new() }
    }
}

/// The majorant cells a ray crosses, in order (Amanatides and Woo 1987): each as the ray
/// parameters it spans and its index.
struct CellWalk {
    res: [i32; 3],
    cell: [i32; 3],
    step: [i32; 3],
    /// The parameter at which the ray crosses into the next cell along each axis.
    next: [f32; 3],
    /// The parameter span of one cell along each axis.
    delta: [f32; 3],
    t: f32,
    end: f32,
}

impl CellWalk {
    /// The walk along `ray` (local origin `o`, direction `d`) over (`t0`, `t1`), inside the cube.
    fn new(res: [usize; 3], o: Vec3, d: Vec3, t0: f32, t1: f32) -> CellWalk {
        let p = o + d * t0;
        let res = res.map(|r| r as i32);
        let cell = [0, 1, 2].map(|a| ((p[a] * res[a] as f32).floor() as i32).clamp(0, res[a] - 1));
        let mut walk = CellWalk { res, cell, step: [0; 3], next: [f32::INFINITY; 3], delta: [0.0; 3], t: t0, end: t1 };
        for a in 0..3 {
            if d[a] != 0.0 {
                let n = res[a] as f32;
                walk.step[a] = if d[a] > 0.0 { 1 } else { -1 };
                let boundary = (cell[a] + i32::from(d[a] > 0.0)) as f32 / n;
                walk.next[a] = t0 + (boundary - p[a]) / d[a];
                walk.delta[a] = 1.0 / (n * d[a].abs());
            }
        }
        walk
    }
}

impl Iterator for CellWalk {
    /// (from, to, cell index).
    type Item = (f32, f32, usize);

    fn next(&mut self) -> Option<(f32, f32, usize)> {
        if self.t >= self.end || (0..3).any(|a| !(0..self.res[a]).contains(&self.cell[a])) {
            return None;
        }
        let a = if self.next[0] <= self.next[1] && self.next[0] <= self.next[2] {
            0
        } else if self.next[1] <= self.next[2] {
            1
        } else {
            2
        };
        let to = self.next[a].min(self.end).max(self.t);
        let [x, y, z] = self.cell.map(|c| c as usize);
        let (nx, ny) = (self.res[0] as usize, self.res[1] as usize);
        let item = (self.t, to, (z * ny + y) * nx + x);
        self.t = to;
        self.cell[a] += self.step[a];
        self.next[a] += self.delta[a];
        Some(item)
    }
}

/// A tracked flight ([`GridDensity::track`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tracked {
    /// Where it ended.
    pub event: TrackedEvent,
    /// The factor on the path throughput (black if absorbed).
    pub weight: Rgb,
    /// Emitted radiance gathered on the way, to be multiplied by the throughput before it.
    pub emitted: Rgb,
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
        let majorants = Majorants::new(&density);
        Ok(GridDensity { density, majorants, temperature: None, grey: std::sync::OnceLock::new() })
    }

    /// The medium also emitting by `temperature`.
    pub fn with_temperature(self, temperature: Temperature) -> GridDensity {
        GridDensity { temperature: Some(temperature), ..self }
    }

    /// The radiance per unit absorption its temperature grid emits at world point `p` (black
    /// without one).
    pub fn temperature_radiance(&self, p: Vec3) -> Rgb {
        self.temperature.as_ref().map_or(Rgb::BLACK, |heat| heat.radiance(p))
    }

    /// The grids' kind and the bounding grid's resolution, for reports.
    pub fn describe(&self) -> String {
        let kind = match &self.density {
            Density::Scaled(_) => "density",
            Density::Albedo { .. } => "extinction and albedo",
            Density::Coefficients { .. } => "absorption and scattering",
            Density::Cloud { .. } => return "procedural cloud (pbrt's)".into(),
            Density::Sparse { grid, .. } => {
                let heat = if self.temperature.is_some() { " with a temperature grid" } else { "" };
                return format!("sparse density grid of {} leaves{heat}", grid.leaf_count());
            }
        };
        let [x, y, z] = self.bounds().res;
        format!("{kind} grid {x}×{y}×{z}")
    }

    /// The grid whose cube bounds the medium.
    fn bounds(&self) -> &VolumeGrid {
        match &self.density {
            Density::Scaled(g) => g,
            Density::Albedo { extinction, .. } => extinction,
            Density::Coefficients { absorption, .. } => absorption,
            Density::Cloud { bounds, .. } | Density::Sparse { bounds, .. } => bounds,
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
            Density::Cloud { bounds, cloud } => {
                let d = bounds.eval(p).r * cloud.density(p);
                (sigma_a * d, sigma_s * d)
            }
            Density::Sparse { bounds, grid } => {
                let d = bounds.eval(p).r * grid.eval(p);
                (sigma_a * d, sigma_s * d)
            }
        }
    }

    /// A bound σ̄ on σ_t over the medium, the same for every channel: the largest cell's.
    pub fn majorant(&self, sigma_a: Rgb, sigma_s: Rgb) -> f32 {
        (0..self.majorants.first.len()).map(|i| self.cell_majorant(i, sigma_a, sigma_s)).fold(0.0, f32::max)
    }

    /// The majorant of cell `i` of the majorant grid, the same for every channel.
    fn cell_majorant(&self, i: usize, sigma_a: Rgb, sigma_s: Rgb) -> f32 {
        let m = &self.majorants;
        let bound = match &self.density {
            Density::Scaled(_) | Density::Cloud { .. } | Density::Sparse { .. } => (sigma_a + sigma_s) * m.first[i],
            Density::Albedo { .. } => {
                Rgb::new(sigma_a.r.max(sigma_s.r), sigma_a.g.max(sigma_s.g), sigma_a.b.max(sigma_s.b)) * m.first[i]
            }
            Density::Coefficients { .. } => sigma_a * m.first[i] + sigma_s * m.second[i],
        };
        bound.max_component()
    }

    /// Walks the tentative collisions along `ray` over (0, `t_end`), sampled cell by cell
    /// against each cell's majorant, and calls `at(rng, t, σ̄, σ_a, σ_s)` at each until it
    /// returns false; true if the walk reached the end. The first distance (an optical depth
    /// against the majorants) comes from `u`, the others from `rng`.
    #[allow(clippy::too_many_arguments)]
    fn walk(
        &self,
        sigma_a: Rgb,
        sigma_s: Rgb,
        ray: &Ray,
        t_end: f32,
        u: f32,
        rng: &mut Pcg32,
        mut at: impl FnMut(&mut Pcg32, f32, f32, Rgb, Rgb) -> bool,
    ) -> bool {
        let grid = self.bounds();
        let Some((t0, t1)) = grid.clip(ray, t_end) else {
            return true;
        };
        let (o, d) = (grid.to_local.transform_point3(ray.o), grid.to_local.transform_vector3(ray.d));
        let length = ray.d.length();
        // The cells' majorants for these coefficients, tabulated on the first walk (the same
        // numbers `cell_majorant` gives; other coefficients than the first compute them).
        let grey = self.grey.get_or_init(|| GreyMajorants {
            sigma_a,
            sigma_s,
            cells: (0..self.majorants.first.len()).map(|i| self.cell_majorant(i, sigma_a, sigma_s)).collect(),
        });
        let grey = (grey.sigma_a == sigma_a && grey.sigma_s == sigma_s).then_some(grey);
        let mut depth = -(1.0 - u).ln();
        for (mut t, to, cell) in CellWalk::new(self.majorants.res, o, d, t0, t1) {
            let majorant = match grey {
                Some(g) => g.cells[cell],
                None => self.cell_majorant(cell, sigma_a, sigma_s),
            };
            // Collisions per unit ray parameter.
            let rate = majorant * length;
            loop {
                if rate.is_nan() || rate <= 0.0 || depth >= rate * (to - t) {
                    depth = (depth - rate * (to - t)).max(0.0); // on into the next cell
                    break;
                }
                t += depth / rate;
                let (sa, ss) = self.coefficients(sigma_a, sigma_s, ray.at(t));
                if !at(rng, t, majorant, sa, ss) {
                    return false;
                }
                depth = -(1.0 - rng.next_f32()).ln();
            }
        }
        true
    }

    /// Delta tracking along `ray` over (0, `t_end`) (see the module's description), for a path
    /// of throughput `beta` in a medium emitting `emission` per unit absorption: where it
    /// ends, the factor on its throughput, and the emitted radiance it gathered on the way
    /// (before the throughput: at each tentative collision the weight so far times σ_a·Le/σ̄,
    /// as pbrt-v4 adds it). The first distance comes from `u`, everything after it from `rng`.
    #[allow(clippy::too_many_arguments)]
    pub fn track(
        &self,
        sigma_a: Rgb,
        sigma_s: Rgb,
        emission: Rgb,
        ray: &Ray,
        t_end: f32,
        beta: Rgb,
        u: f32,
        rng: &mut Pcg32,
    ) -> Tracked {
        let mut weight = Rgb::WHITE;
        let mut event = TrackedEvent::Passed;
        let mut emitted = Rgb::BLACK;
        let emits = !emission.is_black() || self.temperature.is_some();
        self.walk(sigma_a, sigma_s, ray, t_end, u, rng, |rng, t, majorant, sa, ss| {
            if emits {
                let le = emission + self.temperature_radiance(ray.at(t));
                emitted += weight * sa * le * (1.0 / majorant);
            }
            let sn = (Rgb::splat(majorant) - sa - ss).map(|x| x.max(0.0));
            let history = beta * weight;
            let (pa, ps, pn) =
                ((history * sa).max_component(), (history * ss).max_component(), (history * sn).max_component());
            let total = pa + ps + pn;
            if total.is_nan() || total <= 0.0 {
                event = TrackedEvent::Absorbed; // the throughput is black already
                return false;
            }
            let x = rng.next_f32() * total;
            if pn > 0.0 && (x < pn || ps + pa == 0.0) {
                weight *= sn * (total / (pn * majorant));
                true
            } else if ps > 0.0 && (x < pn + ps || pa == 0.0) {
                weight *= ss * (total / (ps * majorant));
                event = TrackedEvent::Scattered(t);
                false
            } else {
                event = TrackedEvent::Absorbed;
                false
            }
        });
        if event == TrackedEvent::Absorbed {
            weight = Rgb::BLACK;
        }
        Tracked { event, weight, emitted }
    }

    /// The transmittance along `ray` over (0, `t_end`) by ratio tracking: unbiased, with
    /// Russian roulette (pbrt-v4's) once it has fallen below 0.05 in every channel.
    pub fn transmittance(&self, sigma_a: Rgb, sigma_s: Rgb, ray: &Ray, t_end: f32, rng: &mut Pcg32) -> Rgb {
        let mut tr = Rgb::WHITE;
        let u = rng.next_f32();
        self.walk(sigma_a, sigma_s, ray, t_end, u, rng, |rng, _, majorant, sa, ss| {
            tr *= (Rgb::splat(majorant) - sa - ss).map(|x| x.max(0.0)) * (1.0 / majorant);
            if tr.max_component() < 0.05 {
                if tr.is_black() || rng.next_f32() < 0.75 {
                    tr = Rgb::BLACK;
                    return false;
                }
                tr /= 0.25;
            }
            true
        });
        tr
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
        // Repeat blends the outer half cells with the opposite face's sample.
        let repeat = row(v, GridBorder::Repeat, GridFilter::Trilinear);
        assert!((at(&repeat, 2.0) - 1.5).abs() < 1e-6 && (at(&repeat, 4.0) - 1.5).abs() < 1e-6);
        assert!((at(&repeat, 3.0) - at(&clamp, 3.0)).abs() < 1e-6);
        let nearest = row(v, GridBorder::Clamp, GridFilter::Nearest);
        assert_eq!([2.1, 2.6, 3.4, 3.6, 4.0].map(|x| at(&nearest, x)), [1.0, 3.0, 0.0, 2.0, 2.0]);
        for p in [Vec3::new(1.9, 0.5, 0.5), Vec3::new(3.0, 1.1, 0.5), Vec3::new(3.0, 0.5, -0.1)] {
            assert_eq!(clamp.eval(p), Rgb::BLACK, "{p}");
        }
        assert_eq!(clamp.max, Rgb::splat(3.0));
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
        assert_eq!(rgb.max, Rgb::new(5.0, 6.0, 7.0));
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

    /// A medium, its unit coefficients, a ray, and where the ray enters and leaves it.
    struct Case {
        name: &'static str,
        density: GridDensity,
        sigma_a: Rgb,
        sigma_s: Rgb,
        ray: Ray,
        t_in: f32,
        t_out: f32,
    }

    /// A grid of `n`³ samples over the unit cube, rotated, scaled by 1.5 and moved: a blob of
    /// density up to 3 (zero over most of the cube), per channel shifted by `c`.
    fn blob(n: usize, channels: usize, filter: GridFilter, border: GridBorder) -> VolumeGrid {
        let data = (0..n * n * n * channels)
            .map(|i| {
                let (c, v) = ((i % channels) as f32, i / channels);
                let q = Vec3::new((v % n) as f32, (v / n % n) as f32, (v / (n * n)) as f32) / n as f32;
                let r = (q - Vec3::new(0.55 - 0.05 * c, 0.5, 0.45)).length();
                3.0 * (1.0 - r / 0.35).max(0.0).powi(2)
            })
            .collect();
        VolumeGrid::new([n; 3], channels, data, blob_to_world(), filter, border).unwrap()
    }

    /// The blobs' placement: rotated, scaled by 1.5 and moved.
    fn blob_to_world() -> Mat4 {
        Mat4::from_translation(Vec3::new(1.0, 0.0, 0.0))
            * Mat4::from_rotation_y(0.5)
            * Mat4::from_scale(Vec3::splat(1.5))
    }

    /// The media the tracking tests use: the 4×1×1 row along a ray of length 2 per parameter
    /// (entering at t = 1, leaving at 2: four majorant cells along it), and grids crossed
    /// obliquely through their majorant cells: two blobs, as pbrt's separate coefficient grids
    /// (chromatic scattering) and as Mitsuba's extinction (nearest, clamped) with an albedo
    /// grid, a grid with Mitsuba's `repeat` wrap mode, its faces' values blended, and pbrt's
    /// procedural cloud (majorant σ_t: its density is at most 1).
    fn cases() -> Vec<Case> {
        let case = |name, density: Density, sigma_a, sigma_s, ray: Ray| {
            let density = GridDensity::new(density).unwrap();
            let (t_in, t_out) = density.bounds().clip(&ray, f32::INFINITY).unwrap();
            Case { name, density, sigma_a, sigma_s, ray, t_in, t_out }
        };
        let oblique = Ray::new(Vec3::new(-0.5, 0.4, -0.3), Vec3::new(2.0, 0.32, 0.56));
        let albedo = VolumeGrid::new(
            [2, 2, 2],
            3,
            (0..24).map(|i| 0.2 + 0.1 * (i % 7) as f32).collect(),
            Mat4::from_translation(Vec3::new(0.5, 0.0, 0.0)) * Mat4::from_scale(Vec3::splat(2.0)),
            GridFilter::Trilinear,
            GridBorder::Clamp,
        )
        .unwrap();
        vec![
            case(
                "row",
                Density::Scaled(row([0.2, 1.5, 0.0, 0.8], GridBorder::Zero, GridFilter::Trilinear)),
                Rgb::new(0.3, 0.1, 0.0),
                Rgb::new(0.5, 1.2, 2.0),
                Ray::new(Vec3::new(0.0, 0.5, 0.5), Vec3::new(2.0, 0.0, 0.0)),
            ),
            case(
                "coefficient blobs",
                Density::Coefficients {
                    absorption: blob(20, 1, GridFilter::Trilinear, GridBorder::Zero),
                    scattering: blob(20, 3, GridFilter::Trilinear, GridBorder::Zero),
                },
                Rgb::new(0.2, 0.1, 0.3),
                Rgb::new(0.9, 0.5, 1.4),
                oblique,
            ),
            case(
                "extinction blob, albedo grid",
                Density::Albedo { extinction: blob(20, 1, GridFilter::Nearest, GridBorder::Clamp), albedo },
                Rgb::splat(1.5),
                Rgb::splat(1.5),
                oblique,
            ),
            case(
                "repeating grid",
                Density::Scaled(
                    VolumeGrid::new(
                        [6, 5, 4],
                        3,
                        // Dense at the last x samples: the cells at x = 0 must bound them too.
                        (0..360).map(|i| if (i / 3) % 6 == 5 { 3.0 } else { 0.3 + 0.1 * (i % 5) as f32 }).collect(),
                        blob_to_world(),
                        GridFilter::Trilinear,
                        GridBorder::Repeat,
                    )
                    .unwrap(),
                ),
                Rgb::new(0.1, 0.4, 0.2),
                Rgb::new(0.5, 0.3, 0.7),
                oblique,
            ),
            case(
                "pbrt cloud",
                Density::cloud(Cloud::new(blob_to_world(), 2.0, 1.0, 5.0).unwrap(), blob_to_world()).unwrap(),
                Rgb::new(0.2, 0.1, 0.05),
                Rgb::new(1.0, 1.5, 2.5),
                oblique,
            ),
        ]
    }

    impl Case {
        /// Optical depth per channel along the ray from 0 to `t` by the midpoint rule over
        /// 10⁶ steps to the exit, in f64 (piecewise-linear and piecewise-constant densities:
        /// errors below 10⁻⁴), and σ_s per unit parameter at `t`.
        fn depth(&self) -> impl Fn(f64) -> ([f64; 3], [f64; 3]) + '_ {
            let n = 1_000_000;
            let (len, h) = (self.ray.d.length() as f64, self.t_out as f64 / n as f64);
            let mut cumulative = vec![[0f64; 3]; n + 1];
            for i in 0..n {
                let (a, b) =
                    self.density.coefficients(self.sigma_a, self.sigma_s, self.ray.at(((i as f64 + 0.5) * h) as f32));
                let st = (a + b).to_array();
                cumulative[i + 1] = [0, 1, 2].map(|c| cumulative[i][c] + st[c] as f64 * len * h);
            }
            move |t: f64| {
                let i = ((t / h) as usize).min(n);
                let (a, b) = self.density.coefficients(self.sigma_a, self.sigma_s, self.ray.at(t as f32));
                let frac = t / h - i as f64;
                let st = (a + b).to_array();
                let depth = [0, 1, 2].map(|c| cumulative[i][c] + st[c] as f64 * len * h * frac);
                (depth, b.to_array().map(|x| x as f64 * len))
            }
        }
    }

    /// Mean and standard error of sums and sums of squares over n runs.
    fn mean_se(sum: f64, sq: f64, n: usize) -> (f64, f64) {
        let mean = sum / n as f64;
        (mean, ((sq / n as f64 - mean * mean).max(0.0) / n as f64).sqrt())
    }

    /// The majorant cells bound σ_t: at 100 000 random points of each case's cube, σ_t in
    /// every channel is at most the majorant of the cell the point lies in. Cells follow the
    /// finer grid of a pair on one cube (a missing rgbgrid coefficient is one sample).
    #[test]
    fn majorant_cells_bound_the_extinction() {
        let ones =
            VolumeGrid::new([1; 3], 1, vec![1.0], blob_to_world(), GridFilter::Nearest, GridBorder::Clamp).unwrap();
        let pair = GridDensity::new(Density::Coefficients {
            absorption: ones,
            scattering: blob(20, 3, GridFilter::Trilinear, GridBorder::Zero),
        })
        .unwrap();
        assert_eq!(pair.majorants.res, [16; 3]);
        let mut rng = Pcg32::new(3, 1);
        for c in cases() {
            let grid = c.density.bounds();
            let to_world = grid.to_local.inverse();
            let res = c.density.majorants.res;
            for _ in 0..100_000 {
                let q = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
                let (a, s) = c.density.coefficients(c.sigma_a, c.sigma_s, to_world.transform_point3(q));
                let [x, y, z] = [0, 1, 2].map(|i| ((q[i] * res[i] as f32) as usize).min(res[i] - 1));
                let majorant = c.density.cell_majorant((z * res[1] + y) * res[0] + x, c.sigma_a, c.sigma_s);
                assert!((a + s).max_component() <= majorant * (1.0 + 1e-5), "{}: {q} {:?} > {majorant}", c.name, a + s);
            }
        }
    }

    /// The cells a ray walks tile its span in order, each holding the midpoint of its piece.
    #[test]
    fn cell_walks_tile_the_ray() {
        for c in cases() {
            let grid = c.density.bounds();
            let (o, d) = (grid.to_local.transform_point3(c.ray.o), grid.to_local.transform_vector3(c.ray.d));
            let res = c.density.majorants.res;
            let mut t = c.t_in;
            for (from, to, cell) in CellWalk::new(res, o, d, c.t_in, c.t_out) {
                assert!((from - t).abs() < 1e-6 && to >= from, "{}: {from}..{to} after {t}", c.name);
                let q = o + d * (0.5 * (from + to));
                let [x, y, z] = [0, 1, 2].map(|i| ((q[i] * res[i] as f32) as usize).min(res[i] - 1));
                assert!(
                    to - from < 1e-6 || cell == (z * res[1] + y) * res[0] + x,
                    "{}: {q} not in cell {cell}",
                    c.name
                );
                t = to;
            }
            assert!((t - c.t_out).abs() < 1e-5, "{}: the walk ended at {t}, not {}", c.name, c.t_out);
        }
    }

    /// Ratio tracking is unbiased in every channel: its mean over 200 000 runs lies within
    /// 4 standard errors of exp(−τ), τ by quadrature, for a segment ending inside the medium
    /// and one passing through it.
    #[test]
    fn ratio_tracking_estimates_the_transmittance() {
        let mut rng = Pcg32::new(7, 3);
        for c in cases() {
            let depth = c.depth();
            for t_end in [c.t_in + 0.6 * (c.t_out - c.t_in), f32::INFINITY] {
                let want = depth(t_end.min(c.t_out) as f64).0.map(|x| (-x).exp());
                let n = 200_000;
                let (mut sum, mut sq) = ([0f64; 3], [0f64; 3]);
                for _ in 0..n {
                    let tr = c.density.transmittance(c.sigma_a, c.sigma_s, &c.ray, t_end, &mut rng).to_array();
                    for k in 0..3 {
                        sum[k] += tr[k] as f64;
                        sq[k] += (tr[k] as f64).powi(2);
                    }
                }
                for k in 0..3 {
                    let (mean, se) = mean_se(sum[k], sq[k], n);
                    assert!(
                        (mean - want[k]).abs() < 4.0 * se + 1e-4,
                        "{} t_end {t_end} channel {k}: {mean} ± {se} vs {}",
                        c.name,
                        want[k]
                    );
                }
            }
        }
    }

    /// Spectral tracking is unbiased in every channel, with history weights that differ by
    /// channel: over 400 000 flights the pass weights average T(end) and the scatter weights
    /// times h(t) = e^(−t) average ∫ T(t)·σ_s(t)·h(t) dt (quadrature), within 4 standard
    /// errors; absorptions carry no weight.
    #[test]
    fn spectral_tracking_is_unbiased_per_channel() {
        let mut rng = Pcg32::new(11, 5);
        for c in cases() {
            let depth = c.depth();
            let t_end = c.t_in + 0.8 * (c.t_out - c.t_in);
            let want_pass = depth(t_end as f64).0.map(|x| (-x).exp());
            let mut want_scatter = [0f64; 3];
            let (steps, a, b) = (20_000, c.t_in as f64, t_end as f64);
            for i in 0..steps {
                let t = a + (b - a) * (i as f64 + 0.5) / steps as f64;
                let (tau, s) = depth(t);
                for k in 0..3 {
                    want_scatter[k] += (-tau[k]).exp() * s[k] * (-t).exp() * (b - a) / steps as f64;
                }
            }
            let n = 400_000;
            let (mut pass, mut scatter) = ([[0f64; 2]; 3], [[0f64; 2]; 3]);
            for _ in 0..n {
                let u = rng.next_f32();
                let Tracked { event, weight: w, .. } = c.density.track(
                    c.sigma_a,
                    c.sigma_s,
                    Rgb::BLACK,
                    &c.ray,
                    t_end,
                    Rgb::new(1.0, 0.5, 0.1),
                    u,
                    &mut rng,
                );
                let (acc, h) = match event {
                    TrackedEvent::Passed => (&mut pass, 1.0),
                    TrackedEvent::Scattered(t) => {
                        assert!((c.t_in..t_end).contains(&t), "{}: {t}", c.name);
                        (&mut scatter, (-t as f64).exp())
                    }
                    TrackedEvent::Absorbed => {
                        assert_eq!(w, Rgb::BLACK);
                        continue;
                    }
                };
                for (k, w) in w.to_array().into_iter().enumerate() {
                    acc[k][0] += w as f64 * h;
                    acc[k][1] += (w as f64 * h).powi(2);
                }
            }
            for (what, acc, want) in [("pass", pass, want_pass), ("scatter", scatter, want_scatter)] {
                for k in 0..3 {
                    let (mean, se) = mean_se(acc[k][0], acc[k][1], n);
                    assert!(
                        (mean - want[k]).abs() < 4.0 * se + 1e-4,
                        "{} {what} channel {k}: {mean} ± {se} vs {}",
                        c.name,
                        want[k]
                    );
                }
            }
        }
    }
}
