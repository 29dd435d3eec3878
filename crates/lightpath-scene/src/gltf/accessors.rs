//! Vertex attributes as float vectors, whatever their component type: 32-bit floats, or the
//! 8- and 16-bit integers that `KHR_mesh_quantization` allows (positions, normals, tangents
//! and texture coordinates stored in fewer bytes, with the node transform or
//! `KHR_texture_transform` undoing the scale). Normalised integers are decoded by the glTF
//! specification's rules (§3.11): c/255 and c/65535 unsigned, max(c/127, −1) and
//! max(c/32767, −1) signed; the others keep their integer values.

use gltf::accessor::{DataType, Dimensions, Item, Iter};

/// An error unless `accessor`'s elements fit in its buffer view's stride (the `gltf` crate
/// would panic reading a stride shorter than an element).
pub(super) fn check_stride(accessor: &gltf::Accessor) -> Result<(), String> {
    match accessor.view().and_then(|v| v.stride()) {
        Some(stride) if stride < accessor.size() => Err(format!(
            "accessor {}: its {}-byte elements do not fit its view's {stride}-byte stride",
            accessor.index(),
            accessor.size()
        )),
        _ => Ok(()),
    }
}

/// The elements of `accessor` (sparse ones included) as `N` floats each, or why they cannot
/// be read: a dimension other than `N` components, an unsigned 32-bit type, or data beyond
/// its buffer.
pub(super) fn read<const N: usize>(
    accessor: &gltf::Accessor,
    buffers: &[gltf::buffer::Data],
) -> Result<Vec<[f32; N]>, String> {
    let dims = accessor.dimensions();
    if dims.multiplicity() != N || !matches!(dims, Dimensions::Vec2 | Dimensions::Vec3 | Dimensions::Vec4) {
        return Err(format!("accessor {} holds {dims:?} elements, not {N}-vectors", accessor.index()));
    }
    check_stride(accessor)?;
    if accessor.view().is_none() && accessor.sparse().is_none() {
        return Ok(vec![[0.0; N]; zeros(accessor)?]);
    }
    let to_f32 = normalisation(accessor.data_type(), accessor.normalized());
    let mut out = Vec::with_capacity(accessor.count() * N);
    match accessor.data_type() {
        DataType::F32 => by_dims::<f32>(accessor, buffers, |v| v, &mut out),
        DataType::I8 => by_dims::<i8>(accessor, buffers, |v| to_f32(v as f32), &mut out),
        DataType::U8 => by_dims::<u8>(accessor, buffers, |v| to_f32(v as f32), &mut out),
        DataType::I16 => by_dims::<i16>(accessor, buffers, |v| to_f32(v as f32), &mut out),
        DataType::U16 => by_dims::<u16>(accessor, buffers, |v| to_f32(v as f32), &mut out),
        DataType::U32 => {
            return Err(format!(
                "accessor {} has unsigned 32-bit components, which vertex attributes may not",
                accessor.index()
            ))
        }
    }
    .ok_or_else(|| format!("accessor {}: its data lies beyond its buffer", accessor.index()))?;
    Ok(out.chunks_exact(N).map(|c| c.try_into().expect("N components")).collect())
}

/// The element count of an accessor without data, whose elements are zeros (glTF 2.0
/// §5.1.1), or an error where that count is beyond any real mesh (it would only fill memory).
pub(super) fn zeros(accessor: &gltf::Accessor) -> Result<usize, String> {
    const MOST: usize = 1 << 28;
    match accessor.count() {
        n if n <= MOST => Ok(n),
        n => Err(format!(
            "accessor {} has no data and {n} elements (at most {MOST} are read as zeros)",
            accessor.index()
        )),
    }
}

/// How a component of type `data_type` maps to a float: by glTF's rules for normalised
/// integers (§3.11), or unchanged.
pub(super) fn normalisation(data_type: DataType, normalized: bool) -> fn(f32) -> f32 {
    match (data_type, normalized) {
        (DataType::I8, true) => |v| (v / 127.0).max(-1.0),
        (DataType::U8, true) => |v| v / 255.0,
        (DataType::I16, true) => |v| (v / 32767.0).max(-1.0),
        (DataType::U16, true) => |v| v / 65535.0,
        _ => |v| v,
    }
}

/// The components of every element, of type `T`, mapped to floats and appended to `out`.
fn by_dims<T: Item + Copy>(
    accessor: &gltf::Accessor,
    buffers: &[gltf::buffer::Data],
    to_f32: impl Fn(T) -> f32,
    out: &mut Vec<f32>,
) -> Option<()> {
    match accessor.dimensions() {
        Dimensions::Vec2 => decode::<[T; 2], T>(accessor, buffers, to_f32, out),
        Dimensions::Vec3 => decode::<[T; 3], T>(accessor, buffers, to_f32, out),
        _ => decode::<[T; 4], T>(accessor, buffers, to_f32, out),
    }
}

/// The elements read as `A` (an array of `T`), component by component.
fn decode<A, T>(
    accessor: &gltf::Accessor,
    buffers: &[gltf::buffer::Data],
    to_f32: impl Fn(T) -> f32,
    out: &mut Vec<f32>,
) -> Option<()>
where
    A: Item + IntoIterator<Item = T>,
{
    let iter = Iter::<A>::new(accessor.clone(), |b: gltf::Buffer| buffers.get(b.index()).map(|d| &d.0[..]))?;
    out.extend(iter.flat_map(|v| v.into_iter().map(&to_f32)));
    Some(())
}
