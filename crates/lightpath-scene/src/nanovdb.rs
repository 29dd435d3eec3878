//! NanoVDB files (`.nvdb`; K. Museth 2021, "NanoVDB: A GPU-Friendly and Portable VDB Data
//! Structure For Real-Time Rendering And Simulation", SIGGRAPH Talks), the grids of pbrt-v4's
//! `nanovdb` medium: float grids of the file format of NanoVDB's major version 32, segments
//! uncompressed or ZIP-compressed (BLOSC ones are refused), read into
//! [`lightpath::medium::sparse::SparseGrid`].
//!
//! A segment is a 16-byte header (magic, version, grid count, codec), a 176-byte record and
//! the name per grid, then the grids' buffers. A buffer starts with the grid's record (672
//! bytes: its index-to-world map at byte 296, world box at 560, value type at 636), then the
//! tree's (node offsets per level), then the root: a table of tiles, each a constant over
//! 4096³ voxels or a signed byte offset to an upper node. Upper nodes (32³ entries of 128³
//! voxels) and lower nodes (16³ entries of 8³) hold, per entry, a value or a byte offset to a
//! child (their child masks say which); leaves hold 8³ values. Layouts and offsets are those of
//! NanoVDB.h (OpenVDB 10's NanoVDB 32.4); every offset read is checked against the buffer, so
//! a corrupt file is an error, never a wrong read.

use crate::error::{ErrorKind, LoadError, Location, Result};
use glam::{DMat4, DVec3, DVec4};
use lightpath::medium::sparse::{Leaf, SparseGrid, Tile};
use std::io::Read;
use std::path::Path;

/// "NanoVDB0", little-endian.
const MAGIC: u64 = 0x3042_4456_6f6e_614e;
const MAJOR_VERSION: u32 = 32;
const GRID_TYPE_FLOAT: u32 = 1;
/// GridClass values pbrt accepts for a medium: unknown and fog volume.
const CLASS_UNKNOWN: u32 = 0;
const CLASS_FOG: u32 = 2;

/// Byte sizes of the records (NanoVDB 32's `MetaData`, `GridData`, `RootData` and its tile,
/// `InternalData` of 32³ and 16³ entries, `LeafData<float>`).
const META: usize = 176;
const GRID: usize = 672;
const ROOT: usize = 64;
const ROOT_TILE: usize = 32;
const UPPER: usize = 270_400;
const LOWER: usize = 33_856;
const LEAF: usize = 2144;

/// A float grid read from a NanoVDB file.
#[derive(Debug)]
pub struct NanoGrid {
    /// The grid, placed in the world.
    pub grid: SparseGrid,
    /// Index to the file's world space.
    pub index_to_world: DMat4,
    /// The world box of the active voxels, as the file records it (NanoVDB's: the map of
    /// the index box from its lowest voxel to one past its highest).
    pub world_box: (DVec3, DVec3),
    /// The file's values are `grid`'s plus this: 0, or the lowest value (background
    /// included) where the file has negative ones, which the sparse grid cannot hold.
    /// Trilinear lookups commute with the shift, so a caller that reads the values through
    /// an offset (pbrt's temperature) takes it into that offset.
    pub lowest: f32,
}

/// The float grids of `names` in the NanoVDB file at `path` (named from `loc`), each placed in
/// the world by `place` after the file's own index-to-world map; `None` for a name the file
/// has no grid of.
pub fn read_grids(path: &Path, names: &[&str], place: DMat4, loc: &Location) -> Result<Vec<Option<NanoGrid>>> {
    let bytes = std::fs::read(path).map_err(|e| LoadError::io(Some(loc.clone()), path, &e))?;
    let fail = |m: String| {
        LoadError::new(ErrorKind::Parse, Some(loc.clone()), format!("NanoVDB file \"{}\": {m}", path.display()))
    };
    let mut found: Vec<Option<NanoGrid>> = names.iter().map(|_| None).collect();
    let mut at = 0usize;
    while at < bytes.len() && found.iter().any(Option::is_none) {
        let header = Bytes(&bytes).slice(at, 16).map_err(&fail)?;
        let magic = header.u64(0).map_err(&fail)?;
        if magic != MAGIC {
            return Err(fail(if magic.swap_bytes() == MAGIC {
                "the file is big-endian".into()
            } else {
                format!("byte {at} does not start a NanoVDB segment (no magic number)")
            }));
        }
        let version = header.u32(8).map_err(&fail)?;
        let major = version >> 21;
        if major != MAJOR_VERSION {
            return Err(fail(format!(
                "NanoVDB version {major}.{}.{}: lightpath reads version {MAJOR_VERSION} files",
                (version >> 10) & 0x7ff,
                version & 0x3ff
            )));
        }
        let (count, codec) = (header.u16(12).map_err(&fail)? as usize, header.u16(14).map_err(&fail)?);
        at += 16;
        let mut metas = Vec::with_capacity(count);
        for _ in 0..count {
            let m = Bytes(&bytes).slice(at, META).map_err(&fail)?;
            let name_size = m.u32(136).map_err(&fail)? as usize;
            let raw = Bytes(&bytes).slice(at + META, name_size).map_err(&fail)?.0;
            let grid_name = String::from_utf8_lossy(raw.split(|&b| b == 0).next().unwrap_or(raw)).into_owned();
            metas.push((grid_name, m.u64(0).map_err(&fail)?, m.u64(8).map_err(&fail)?));
            at += META + name_size;
        }
        for (grid_name, grid_size, file_size) in metas {
            let stored = Bytes(&bytes).slice(at, usize::try_from(file_size).unwrap_or(usize::MAX)).map_err(&fail)?;
            at += stored.0.len();
            let Some(slot) = names.iter().position(|n| *n == grid_name) else { continue };
            if found[slot].is_some() {
                continue; // pbrt reads the first grid of a name
            }
            let in_grid = |m: String| fail(format!("grid \"{grid_name}\": {m}"));
            let buffer = decode(stored.0, codec, grid_size).map_err(in_grid)?;
            found[slot] = Some(grid(&buffer, place).map_err(in_grid)?);
        }
    }
    Ok(found)
}

/// A grid's buffer from its stored bytes.
fn decode(stored: &[u8], codec: u16, grid_size: u64) -> std::result::Result<Vec<u8>, String> {
    let size = usize::try_from(grid_size).map_err(|_| format!("a grid of {grid_size} bytes"))?;
    match codec {
        0 => {
            if stored.len() != size {
                return Err(format!("{} bytes stored for a grid of {size}", stored.len()));
            }
            Ok(stored.to_vec())
        }
        1 => {
            // ZIP: the compressed size (u64), then a zlib stream.
            let compressed = Bytes(stored).u64(0)?;
            let body = Bytes(stored).slice(8, usize::try_from(compressed).unwrap_or(usize::MAX))?;
            let mut out = Vec::with_capacity(size.min(1 << 30));
            flate2::read::ZlibDecoder::new(body.0)
                .take(size as u64 + 1)
                .read_to_end(&mut out)
                .map_err(|e| format!("its ZIP stream is corrupt ({e})"))?;
            if out.len() != size {
                return Err(format!("its ZIP stream holds {} bytes, not the grid's {size}", out.len()));
            }
            Ok(out)
        }
        2 => Err("BLOSC-compressed; lightpath reads uncompressed and ZIP-compressed NanoVDB files \
                  (nanovdb_convert can rewrite it)"
            .into()),
        other => Err(format!("unknown compression codec {other}")),
    }
}

/// The grid in `buffer` (a `GridData` and what follows it), placed by `place` after its map.
fn grid(buffer: &[u8], place: DMat4) -> std::result::Result<NanoGrid, String> {
    let b = Bytes(buffer);
    if b.u64(0)? != MAGIC {
        return Err("its buffer has no magic number".into());
    }
    let ty = b.u32(636)?;
    if ty != GRID_TYPE_FLOAT {
        return Err(format!(
            "its values are of NanoVDB type {ty}, not 32-bit floats (type 1), the only kind pbrt reads"
        ));
    }
    let class = b.u32(632)?;
    if class != CLASS_UNKNOWN && class != CLASS_FOG {
        return Err(format!("it is of grid class {class}, not a fog volume (class 2)"));
    }
    let d = |off: usize| b.f64(off);
    let mut m = [0f64; 12];
    for (i, v) in m.iter_mut().enumerate() {
        // The 3×3 matrix (row-major, world = M·ijk + t) at 296 + 88, the translation at 296 + 232.
        *v = if i < 9 { d(384 + 8 * i)? } else { d(528 + 8 * (i - 9))? };
    }
    let index_to_world = DMat4::from_cols(
        DVec4::new(m[0], m[3], m[6], 0.0),
        DVec4::new(m[1], m[4], m[7], 0.0),
        DVec4::new(m[2], m[5], m[8], 0.0),
        DVec4::new(m[9], m[10], m[11], 1.0),
    );
    if !index_to_world.is_finite() || index_to_world.determinant() == 0.0 {
        return Err(format!("its index-to-world map is not invertible: {index_to_world:?}"));
    }
    let world_box = (DVec3::new(d(560)?, d(568)?, d(576)?), DVec3::new(d(584)?, d(592)?, d(600)?));
    if !(world_box.0.is_finite() && world_box.1.is_finite()) {
        return Err("its world box is not finite".into());
    }
    if world_box.0.cmpge(world_box.1).any() {
        return Err("it has no active voxels (an empty world box)".into());
    }
    // The tree: node offsets from its own record, leaves' count to bound the walk.
    let tree = GRID;
    let root = tree + offset(b.u64(tree + 24)?)?;
    // Nodes per level (leaf, lower, upper), no more than the buffer can hold: a corrupt file
    // whose offsets revisit nodes stops there.
    let mut left = [0usize; 3];
    for (level, size) in [LEAF, LOWER, UPPER].into_iter().enumerate() {
        left[level] = (b.u32(tree + 32 + 4 * level)? as usize).min(buffer.len() / size);
    }
    let table_size = b.u32(root + 24)? as usize;
    let background = b.f32(root + 28)?;
    b.slice(root, ROOT + table_size.saturating_mul(ROOT_TILE))?;
    let mut walk = Walk { b, leaves: Vec::new(), tiles: Vec::new(), background, left };
    for n in 0..table_size {
        let tile = root + ROOT + n * ROOT_TILE;
        let key = b.u64(tile)?;
        // 21 bits per axis of the origin over 4096, x highest (NanoVDB's single root key).
        let axis = |shift: u32| ((((key >> shift) & 0x1f_ffff) << 12) as u32) as i32;
        let origin = [axis(42), axis(21), axis(0)];
        match b.i64(tile + 8)? {
            0 => walk.tile(origin, 12, b.f32(tile + 20)?),
            child => walk.internal(child_at(root, child)?, origin, 2)?,
        }
    }
    // Non-finite values are left for the sparse grid to refuse.
    let values = walk.leaves.iter().flat_map(|l| l.values.iter()).chain(walk.tiles.iter().map(|t| &t.value));
    let lowest = values.fold(background.min(0.0), |m, &v| m.min(v));
    let mut background = background;
    if lowest < 0.0 {
        walk.leaves.iter_mut().flat_map(|l| l.values.iter_mut()).for_each(|v| *v -= lowest);
        walk.tiles.iter_mut().for_each(|t| t.value -= lowest);
        background -= lowest;
    }
    let grid = SparseGrid::new((place * index_to_world).as_mat4(), background, walk.leaves, &walk.tiles)?;
    Ok(NanoGrid { grid, index_to_world, world_box, lowest })
}

/// The leaves and tiles under the root, gathered node by node.
struct Walk<'a> {
    b: Bytes<'a>,
    leaves: Vec<Leaf>,
    /// Tiles of other values than the background.
    tiles: Vec<Tile>,
    background: f32,
    /// Nodes per level (leaf, lower, upper) the tree says it has and the walk has not met.
    left: [usize; 3],
}

impl Walk<'_> {
    fn tile(&mut self, origin: [i32; 3], log2_size: u32, value: f32) {
        if value != self.background {
            self.tiles.push(Tile { origin, log2_size, value });
        }
    }

    /// Counts a node of `level` met, an error past the tree's count.
    fn meet(&mut self, level: usize) -> std::result::Result<(), String> {
        if self.left[level] == 0 {
            return Err(format!("more nodes of level {level} are reachable than the tree has"));
        }
        self.left[level] -= 1;
        Ok(())
    }

    /// The internal node at `node` of `level` (2: upper, 32³ entries of 128³ voxels; 1: lower,
    /// 16³ of 8³): its child mask follows the value mask, its table the statistics.
    fn internal(&mut self, node: usize, origin: [i32; 3], level: usize) -> std::result::Result<(), String> {
        self.meet(level)?;
        let (size, log2_dim, child_log2) = if level == 2 { (UPPER, 5, 7) } else { (LOWER, 4, 3) };
        let b = self.b;
        b.slice(node, size)?;
        let entries = 1usize << (3 * log2_dim);
        let mask_bytes = entries / 8;
        let child_mask = 32 + mask_bytes;
        let table = (child_mask + mask_bytes + 16).next_multiple_of(32);
        let dim_mask = (1usize << log2_dim) - 1;
        for n in 0..entries {
            let word = b.u64(node + child_mask + 8 * (n / 64))?;
            let at = node + table + 8 * n;
            let local = [n >> (2 * log2_dim), (n >> log2_dim) & dim_mask, n & dim_mask];
            let o = [0, 1, 2].map(|a| origin[a].wrapping_add((local[a] << child_log2) as i32));
            if word >> (n % 64) & 1 == 0 {
                self.tile(o, child_log2, b.f32(at)?);
            } else if level == 2 {
                self.internal(child_at(node, b.i64(at)?)?, o, 1)?;
            } else {
                self.leaf(child_at(node, b.i64(at)?)?, o)?;
            }
        }
        Ok(())
    }

    fn leaf(&mut self, node: usize, origin: [i32; 3]) -> std::result::Result<(), String> {
        self.meet(0)?;
        // The values follow the leaf's bounds, flags, mask and statistics (96 bytes).
        let raw = self.b.slice(node, LEAF)?.slice(96, 512 * 4)?;
        let mut values = Box::new([0f32; 512]);
        for (i, v) in values.iter_mut().enumerate() {
            *v = raw.f32(4 * i)?;
        }
        self.leaves.push(Leaf { origin, values });
        Ok(())
    }
}

/// The node at signed byte offset `child` from the node at `from`.
fn child_at(from: usize, child: i64) -> std::result::Result<usize, String> {
    let to = from as i64 + child;
    if child == 0 || to < 0 || to % 32 != 0 {
        return Err(format!("a child offset {child} from byte {from} leads nowhere a node can be"));
    }
    Ok(to as usize)
}

fn offset(v: u64) -> std::result::Result<usize, String> {
    usize::try_from(v).map_err(|_| format!("an offset of {v} bytes"))
}

/// Little-endian reads with bounds checks.
#[derive(Clone, Copy)]
struct Bytes<'a>(&'a [u8]);

impl<'a> Bytes<'a> {
    fn slice(self, at: usize, len: usize) -> std::result::Result<Bytes<'a>, String> {
        at.checked_add(len)
            .and_then(|end| self.0.get(at..end))
            .map(Bytes)
            .ok_or_else(|| format!("truncated: {len} bytes wanted at byte {at} of {}", self.0.len()))
    }
    fn array<const N: usize>(self, at: usize) -> std::result::Result<[u8; N], String> {
        Ok(self.slice(at, N)?.0.try_into().expect("N bytes"))
    }
    fn u16(self, at: usize) -> std::result::Result<u16, String> {
        Ok(u16::from_le_bytes(self.array(at)?))
    }
    fn u32(self, at: usize) -> std::result::Result<u32, String> {
        Ok(u32::from_le_bytes(self.array(at)?))
    }
    fn u64(self, at: usize) -> std::result::Result<u64, String> {
        Ok(u64::from_le_bytes(self.array(at)?))
    }
    fn i64(self, at: usize) -> std::result::Result<i64, String> {
        Ok(i64::from_le_bytes(self.array(at)?))
    }
    fn f32(self, at: usize) -> std::result::Result<f32, String> {
        Ok(f32::from_le_bytes(self.array(at)?))
    }
    fn f64(self, at: usize) -> std::result::Result<f64, String> {
        Ok(f64::from_le_bytes(self.array(at)?))
    }
}
