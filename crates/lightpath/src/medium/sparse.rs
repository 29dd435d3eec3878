//! Sparse voxel grids: values on the integer points of an index space, stored only where a
//! grid holds something other than its background (OpenVDB's and NanoVDB's trees, whose
//! readers hand their leaves and constant tiles to [`SparseGrid::new`]; K. Museth 2013,
//! "VDB: High-Resolution Sparse Volumes with Dynamic Topology", ACM TOG 32(3)).
//!
//! The grid keeps NanoVDB's two lowest levels: an 8³ brick of values per leaf, and per 128³
//! region a table of its 16³ bricks, each a leaf or a constant. Regions sit in a dense array
//! over the bounds of what is stored, each a table or a constant (the upper levels' tiles), so
//! that a lookup is two indexed loads and never a search. Between the integer points values
//! are interpolated trilinearly, as NanoVDB's first-order `SampleFromVoxels` reads them.

use crate::math::{Mat4, Vec3};

/// Bricks are 8³ values (NanoVDB's leaves), regions 16³ bricks (its lower nodes).
const BRICK_LOG2: i32 = 3;
const REGION_LOG2: i32 = 7;
const BRICKS_PER_REGION: usize = 1 << (3 * (REGION_LOG2 - BRICK_LOG2));
/// Tags an entry of a region or brick table as an index into the constants.
const CONSTANT: u32 = 1 << 31;

/// A leaf of a sparse grid: the 8³ values from `origin` (a multiple of 8 on each axis), value
/// (x, y, z) at `((x·8) + y)·8 + z` (NanoVDB's order).
#[derive(Clone, Debug)]
pub struct Leaf {
    /// The leaf's lowest voxel.
    pub origin: [i32; 3],
    /// Its values.
    pub values: Box<[f32; 512]>,
}

/// A region of constant value: the cube of side 2^`log2_size` (8 or more) from `origin`, a
/// multiple of its side on each axis.
#[derive(Clone, Copy, Debug)]
pub struct Tile {
    /// The cube's lowest voxel.
    pub origin: [i32; 3],
    /// log2 of its side.
    pub log2_size: u32,
    /// Its value.
    pub value: f32,
}

/// A sparse grid of non-negative values placed in the world by an affine map.
#[derive(Clone, Debug)]
pub struct SparseGrid {
    /// World to index space (where values sit at integer points).
    world_to_index: Mat4,
    /// The first region along each axis and how many there are.
    region_origin: [i32; 3],
    regions_res: [usize; 3],
    /// Per region: a region-table index, or `CONSTANT | k`.
    regions: Vec<u32>,
    /// 16³ entries per table: a leaf index, or `CONSTANT | k`.
    tables: Vec<u32>,
    leaves: Vec<[f32; 512]>,
    leaf_max: Vec<f32>,
    constants: Vec<f32>,
    background: f32,
}

impl SparseGrid {
    /// A grid of `leaves` and constant `tiles` (leaves take precedence over a tile covering
    /// them, as a tree's children do over its tiles), `background` elsewhere, with
    /// `index_to_world` placing it. Errors name what is wrong.
    pub fn new(index_to_world: Mat4, background: f32, leaves: Vec<Leaf>, tiles: &[Tile]) -> Result<SparseGrid, String> {
        let world_to_index = index_to_world.inverse();
        if !world_to_index.is_finite() || index_to_world.determinant() == 0.0 {
            return Err(format!("the grid's index-to-world map is not invertible: {index_to_world:?}"));
        }
        let bad = |v: f32| !(v.is_finite() && v >= 0.0);
        if bad(background) {
            return Err(format!("the background value {background} is not finite and ≥ 0"));
        }
        // Bounds, in regions, of everything stored.
        let (mut lo, mut hi) = ([i32::MAX; 3], [i32::MIN; 3]);
        let mut cover = |origin: [i32; 3], log2: u32| {
            for a in 0..3 {
                let last = origin[a] as i64 + (1i64 << log2) - 1;
                lo[a] = lo[a].min(origin[a] >> REGION_LOG2);
                hi[a] = hi[a].max((last >> REGION_LOG2) as i32);
            }
        };
        for leaf in &leaves {
            if leaf.origin.iter().any(|&o| o & 7 != 0) {
                return Err(format!("a leaf's origin {:?} is not a multiple of 8", leaf.origin));
            }
            if let Some(v) = leaf.values.iter().find(|v| bad(**v)) {
                return Err(format!("the leaf at {:?} holds {v}, not finite and ≥ 0", leaf.origin));
            }
            cover(leaf.origin, BRICK_LOG2 as u32);
        }
        for t in tiles {
            if !(BRICK_LOG2 as u32..=24).contains(&t.log2_size)
                || t.origin.iter().any(|&o| o & ((1 << t.log2_size) - 1) != 0)
            {
                return Err(format!("a tile of side 2^{} at {:?} is not aligned to its side", t.log2_size, t.origin));
            }
            if bad(t.value) {
                return Err(format!("the tile at {:?} holds {}, not finite and ≥ 0", t.origin, t.value));
            }
            if t.value != background {
                cover(t.origin, t.log2_size);
            }
        }
        let empty = lo[0] > hi[0];
        let regions_res = if empty { [0; 3] } else { [0, 1, 2].map(|a| (hi[a] - lo[a] + 1) as usize) };
        let count = regions_res.iter().try_fold(1usize, |n, &r| n.checked_mul(r)).filter(|&n| n <= 1 << 27);
        let Some(count) = count else {
            return Err(format!("the grid spans {regions_res:?} regions of 128³ voxels, too many to index"));
        };
        let mut grid = SparseGrid {
            world_to_index,
            region_origin: if empty { [0; 3] } else { lo },
            regions_res,
            regions: vec![CONSTANT; count],
            tables: Vec::new(),
            leaves: Vec::with_capacity(leaves.len()),
            leaf_max: Vec::with_capacity(leaves.len()),
            constants: vec![background],
            background,
        };
        // Tiles first, largest first, so that smaller ones and leaves land inside them.
        let mut tiles: Vec<Tile> = tiles.iter().copied().filter(|t| t.value != background).collect();
        tiles.sort_by_key(|t| std::cmp::Reverse(t.log2_size));
        for t in tiles {
            let k = CONSTANT | grid.constants.len() as u32;
            grid.constants.push(t.value);
            // A tile of a region or more sets whole regions; a smaller one, bricks.
            let whole_regions = t.log2_size as i32 >= REGION_LOG2;
            let step = if whole_regions { REGION_LOG2 } else { BRICK_LOG2 };
            for corner in sub_cubes(t.origin, t.log2_size as i32, step) {
                if whole_regions {
                    let r = grid.region_index(corner).expect("covered");
                    grid.regions[r] = k;
                } else {
                    let slot = grid.brick_slot(corner);
                    grid.tables[slot] = k;
                }
            }
        }
        for leaf in leaves {
            let slot = grid.brick_slot(leaf.origin);
            grid.tables[slot] = grid.leaves.len() as u32;
            grid.leaf_max.push(leaf.values.iter().fold(0.0, |m: f32, &v| m.max(v)));
            grid.leaves.push(*leaf.values);
        }
        Ok(grid)
    }

    /// The index of the region holding voxel `ijk`, if it is within the stored bounds.
    fn region_index(&self, ijk: [i32; 3]) -> Option<usize> {
        let mut index = 0;
        for a in (0..3).rev() {
            let r = (ijk[a] >> REGION_LOG2) as i64 - self.region_origin[a] as i64;
            if !(0..self.regions_res[a] as i64).contains(&r) {
                return None;
            }
            index = index * self.regions_res[a] + r as usize;
        }
        Some(index)
    }

    /// Where in the brick tables voxel `ijk` (inside the stored bounds) has its brick: the
    /// region gets a table, filled with the region's constant, if it has none yet.
    fn brick_slot(&mut self, ijk: [i32; 3]) -> usize {
        let r = self.region_index(ijk).expect("inside the bounds");
        if self.regions[r] & CONSTANT != 0 {
            let fill = self.regions[r];
            self.regions[r] = (self.tables.len() / BRICKS_PER_REGION) as u32;
            self.tables.extend(std::iter::repeat_n(fill, BRICKS_PER_REGION));
        }
        self.regions[r] as usize * BRICKS_PER_REGION + brick_in_region(ijk)
    }

    /// The brick holding integer point `ijk`: its leaf's values, or the constant it holds.
    #[inline]
    fn brick(&self, ijk: [i32; 3]) -> Result<&[f32; 512], f32> {
        let Some(r) = self.region_index(ijk) else {
            return Err(self.background);
        };
        let entry = self.regions[r];
        if entry & CONSTANT != 0 {
            return Err(self.constants[(entry & !CONSTANT) as usize]);
        }
        let brick = self.tables[entry as usize * BRICKS_PER_REGION + brick_in_region(ijk)];
        if brick & CONSTANT != 0 {
            return Err(self.constants[(brick & !CONSTANT) as usize]);
        }
        Ok(&self.leaves[brick as usize])
    }

    /// The value at integer point `ijk`.
    #[inline]
    pub fn value(&self, ijk: [i32; 3]) -> f32 {
        match self.brick(ijk) {
            Ok(leaf) => leaf[leaf_index(ijk)],
            Err(constant) => constant,
        }
    }

    /// The trilinearly interpolated value at world point `p`.
    pub fn eval(&self, p: Vec3) -> f32 {
        let q = self.world_to_index.transform_point3(p);
        let i = q.floor();
        let f = q - i;
        if !i.is_finite() || i.abs().max_element() > 1e9 {
            return self.background;
        }
        let [x, y, z] = i.to_array().map(|c| c as i32);
        let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
        let blend = |v: &dyn Fn(i32, i32, i32) -> f32| {
            let x0 = lerp(lerp(v(0, 0, 0), v(0, 0, 1), f.z), lerp(v(0, 1, 0), v(0, 1, 1), f.z), f.y);
            let x1 = lerp(lerp(v(1, 0, 0), v(1, 0, 1), f.z), lerp(v(1, 1, 0), v(1, 1, 1), f.z), f.y);
            lerp(x0, x1, f.x)
        };
        // Most points have all eight neighbours in one brick (unless on its far faces): one
        // lookup of the brick, then reads within it.
        if (x & 7) != 7 && (y & 7) != 7 && (z & 7) != 7 {
            return match self.brick([x, y, z]) {
                Err(constant) => constant,
                Ok(leaf) => {
                    let base = leaf_index([x, y, z]);
                    blend(&|dx, dy, dz| leaf[base + ((dx << 6) | (dy << 3) | dz) as usize])
                }
            };
        }
        blend(&|dx, dy, dz| self.value([x + dx, y + dy, z + dz]))
    }

    /// The largest value the interpolation can return at world points whose index-space
    /// coordinates lie in the box `lo`–`hi`: the largest over the bricks and constants that
    /// the voxels ⌊lo⌋ through ⌊hi⌋ + 1 touch.
    pub fn max_over_index_box(&self, lo: Vec3, hi: Vec3) -> f32 {
        let clamp = |v: f32| v.clamp(-1e9, 1e9).floor() as i64;
        let (lo, hi) = ([0, 1, 2].map(|a| clamp(lo[a])), [0, 1, 2].map(|a| clamp(hi[a]) + 1));
        // Regions overlapped, and whether the box reaches beyond the stored ones.
        let mut beyond = self.regions.is_empty();
        let mut range = [(0i64, -1i64); 3];
        for a in 0..3 {
            let (r0, r1) = (
                (lo[a] >> REGION_LOG2) - self.region_origin[a] as i64,
                (hi[a] >> REGION_LOG2) - self.region_origin[a] as i64,
            );
            let last = self.regions_res[a] as i64 - 1;
            beyond |= r0 < 0 || r1 > last;
            range[a] = (r0.max(0), r1.min(last));
        }
        let mut m: f32 = if beyond { self.background } else { 0.0 };
        for rz in range[2].0..=range[2].1 {
            for ry in range[1].0..=range[1].1 {
                for rx in range[0].0..=range[0].1 {
                    let r = ((rz as usize * self.regions_res[1]) + ry as usize) * self.regions_res[0] + rx as usize;
                    let entry = self.regions[r];
                    if entry & CONSTANT != 0 {
                        m = m.max(self.constants[(entry & !CONSTANT) as usize]);
                        continue;
                    }
                    // The bricks of this region that the box overlaps.
                    let region = [rx, ry, rz];
                    let b = |a: usize, v: i64| {
                        let region_start = (region[a] + self.region_origin[a] as i64) << REGION_LOG2;
                        ((v - region_start) >> BRICK_LOG2).clamp(0, 15) as usize
                    };
                    for bz in b(2, lo[2])..=b(2, hi[2]) {
                        for by in b(1, lo[1])..=b(1, hi[1]) {
                            for bx in b(0, lo[0])..=b(0, hi[0]) {
                                let brick = self.tables[entry as usize * BRICKS_PER_REGION + (bx << 8 | by << 4 | bz)];
                                m = m.max(if brick & CONSTANT != 0 {
                                    self.constants[(brick & !CONSTANT) as usize]
                                } else {
                                    self.leaf_max[brick as usize]
                                });
                            }
                        }
                    }
                }
            }
        }
        m
    }

    /// World to index space.
    pub fn world_to_index(&self) -> Mat4 {
        self.world_to_index
    }

    /// The largest value stored.
    pub fn max(&self) -> f32 {
        self.leaf_max.iter().chain(&self.constants).fold(0.0, |m: f32, &v| m.max(v))
    }

    /// The leaves held, for reports.
    pub fn leaf_count(&self) -> usize {
        self.leaves.len()
    }
}

/// The lowest corners of the cubes of side 2^`step_log2` that tile the cube of side
/// 2^`log2_size` from `origin`.
fn sub_cubes(origin: [i32; 3], log2_size: i32, step_log2: i32) -> impl Iterator<Item = [i32; 3]> {
    let n = 1i32 << (log2_size - step_log2);
    (0..n * n * n).map(move |i| {
        let local = [i % n, i / n % n, i / (n * n)];
        [0, 1, 2].map(|a| origin[a] + (local[a] << step_log2))
    })
}

/// Voxel `ijk`'s place in its brick, x slowest (NanoVDB's order).
#[inline]
fn leaf_index(ijk: [i32; 3]) -> usize {
    let [x, y, z] = ijk.map(|c| (c & 7) as usize);
    (x << 6) | (y << 3) | z
}

/// Brick `ijk`'s place among its region's 16³, x slowest (NanoVDB's order).
#[inline]
fn brick_in_region(ijk: [i32; 3]) -> usize {
    let [x, y, z] = ijk.map(|c| ((c >> BRICK_LOG2) & 15) as usize);
    (x << 8) | (y << 4) | z
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leaf(origin: [i32; 3], f: impl Fn([i32; 3]) -> f32) -> Leaf {
        let mut values = Box::new([0f32; 512]);
        for (n, v) in values.iter_mut().enumerate() {
            let local = [(n >> 6) as i32, ((n >> 3) & 7) as i32, (n & 7) as i32];
            *v = f([0, 1, 2].map(|a| origin[a] + local[a]));
        }
        Leaf { origin, values }
    }

    /// Values come back from leaves, small and large tiles and the background, leaves inside
    /// a tile winning; interpolation blends the integer points; the bound covers them.
    #[test]
    fn lookups_see_leaves_tiles_and_background() {
        let f = |p: [i32; 3]| (p[0] + 2 * p[1] + 3 * p[2]).rem_euclid(17) as f32 * 0.1;
        let tiles = [
            Tile { origin: [128, 0, -128], log2_size: 7, value: 0.25 },
            Tile { origin: [40, 0, 0], log2_size: 3, value: 2.0 },
            Tile { origin: [-4096, -4096, -4096], log2_size: 12, value: 0.0 }, // background: dropped
        ];
        let leaves = vec![leaf([-8, -8, -8], f), leaf([0, 0, 0], f), leaf([136, 8, -64], f)];
        let g = SparseGrid::new(Mat4::IDENTITY, 0.0, leaves, &tiles).unwrap();
        assert_eq!(g.value([-5, -3, -1]), f([-5, -3, -1]));
        assert_eq!(g.value([7, 7, 7]), f([7, 7, 7]));
        assert_eq!(g.value([140, 9, -60]), f([140, 9, -60]), "a leaf inside the large tile");
        assert_eq!(g.value([200, 100, -1]), 0.25);
        assert_eq!(g.value([44, 3, 7]), 2.0);
        assert_eq!(g.value([48, 3, 7]), 0.0);
        assert_eq!(g.value([-9, 0, 0]), 0.0);
        assert_eq!(g.value([100_000, 0, 0]), 0.0, "beyond every region");
        let p = Vec3::new(1.25, 2.5, 3.75);
        let want = {
            let mut s = 0.0;
            for c in 0..8 {
                let d = [c & 1, (c >> 1) & 1, (c >> 2) & 1];
                let w: f32 = (0..3).map(|a| if d[a] == 1 { p[a].fract() } else { 1.0 - p[a].fract() }).product();
                s += w * f([1 + d[0], 2 + d[1], 3 + d[2]]);
            }
            s
        };
        assert!((g.eval(p) - want).abs() < 1e-6);
        assert_eq!(g.max_over_index_box(Vec3::splat(50.0), Vec3::splat(60.0)), 0.0);
        assert_eq!(g.max_over_index_box(Vec3::new(47.5, 1.0, 1.0), Vec3::new(47.5, 1.0, 1.0)), 2.0);
        assert_eq!(
            g.max_over_index_box(Vec3::new(39.2, 1.0, 1.0), Vec3::new(39.2, 1.0, 1.0)),
            2.0,
            "the filter's reach"
        );
        assert!(g.max_over_index_box(Vec3::splat(-20.0), Vec3::splat(20.0)) >= 1.6);
        assert_eq!(g.max(), 2.0);
    }

    /// Interpolated values never exceed the bound over any box holding the point.
    #[test]
    fn bound_holds_the_interpolated_values() {
        let f = |p: [i32; 3]| ((p[0] * 7 + p[1] * 13 + p[2] * 5).rem_euclid(23)) as f32;
        let leaves = vec![leaf([0, 0, 0], f), leaf([8, 0, 0], |_| 30.0), leaf([120, 0, 0], f), leaf([128, 0, 0], f)];
        let to_world = Mat4::from_scale(Vec3::splat(0.1)) * Mat4::from_rotation_z(0.3);
        let g =
            SparseGrid::new(to_world, 0.0, leaves, &[Tile { origin: [0, 8, 0], log2_size: 3, value: 40.0 }]).unwrap();
        let mut s = 1u32;
        let mut u = || {
            s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (s >> 8) as f32 / (1u32 << 24) as f32
        };
        for _ in 0..2000 {
            let q = Vec3::new(u() * 140.0 - 2.0, u() * 20.0 - 2.0, u() * 10.0 - 1.0);
            let w = to_world.transform_point3(q);
            let v = g.eval(w);
            let back = g.world_to_index().transform_point3(w);
            let bound = g.max_over_index_box(back - Vec3::splat(0.3), back + Vec3::splat(0.2));
            assert!(v <= bound * (1.0 + 1e-5) + 1e-5, "{v} > {bound} at {q}");
        }
    }

    #[test]
    fn bad_grids_are_errors() {
        let ok = |o| leaf(o, |_| 1.0);
        assert!(SparseGrid::new(Mat4::IDENTITY, 0.0, vec![ok([1, 0, 0])], &[]).unwrap_err().contains("multiple of 8"));
        assert!(SparseGrid::new(Mat4::IDENTITY, 0.0, vec![leaf([0; 3], |_| f32::NAN)], &[])
            .unwrap_err()
            .contains("NaN"));
        assert!(SparseGrid::new(Mat4::ZERO, 0.0, vec![ok([0; 3])], &[]).unwrap_err().contains("invertible"));
        assert!(SparseGrid::new(Mat4::IDENTITY, -1.0, vec![], &[]).unwrap_err().contains("background"));
        let far = Tile { origin: [-(1 << 23), 0, 0], log2_size: 3, value: 1.0 };
        let near = Tile { origin: [(1 << 23) - 8, (1 << 23) - 8, (1 << 23) - 8], log2_size: 3, value: 1.0 };
        let near2 = Tile { origin: [0, -(1 << 23), -(1 << 23)], log2_size: 3, value: 1.0 };
        assert!(SparseGrid::new(Mat4::IDENTITY, 0.0, vec![], &[far, near, near2]).unwrap_err().contains("too many"));
        let empty = SparseGrid::new(Mat4::IDENTITY, 0.0, vec![], &[]).unwrap();
        assert_eq!(empty.eval(Vec3::ZERO), 0.0);
        assert_eq!(empty.max_over_index_box(Vec3::ZERO, Vec3::ONE), 0.0);
    }
}
