//! `KHR_draco_mesh_compression`: a primitive whose vertex attributes and indices are stored
//! as one Draco bitstream in a buffer view, decoded with the `draco-core` crate (a pure Rust
//! decoder of Draco 1.5's bitstream).
//!
//! By the extension's specification, the primitive's `attributes` and `indices` still name
//! accessors, whose element type each decoded attribute must have (its component count is
//! checked against it), while the extension's own `attributes` maps each compressed
//! semantic to its Draco attribute id. The decoder returns quantized floats dequantized;
//! integers are normalised where Draco or the accessor says they are.
//! Attributes the extension does not list are read from their accessors as usual. Draco
//! renumbers vertices and faces as it compresses; the decoded faces index the decoded points,
//! which every attribute maps to its values.

use super::accessors;
use draco_core::{DataType as DracoType, DecoderBuffer, Mesh, MeshDecoder, PointIndex};
use gltf::accessor::DataType;

/// A decoded Draco primitive and the glTF semantics its attributes stand for.
pub(super) struct DracoPrimitive {
    mesh: Mesh,
    /// (semantic name, Draco unique attribute id), from the extension object.
    attributes: Vec<(String, u32)>,
}

impl DracoPrimitive {
    /// The decoded primitive of `prim`, `None` where it is not Draco-compressed, or why it
    /// cannot be decoded.
    pub(super) fn of(
        prim: &gltf::Primitive,
        doc: &gltf::Document,
        buffers: &[gltf::buffer::Data],
    ) -> Result<Option<Self>, String> {
        let Some(ext) = prim.extension_value("KHR_draco_mesh_compression") else { return Ok(None) };
        let bad = |e: &str| format!("KHR_draco_mesh_compression: {e}");
        let view_index = ext.get("bufferView").and_then(|v| v.as_u64()).ok_or_else(|| bad("no bufferView"))?;
        let view = doc
            .views()
            .nth(view_index as usize)
            .ok_or_else(|| bad(&format!("bufferView {view_index} does not exist")))?;
        let bytes = super::view_bytes(&view, buffers)
            .ok_or_else(|| bad(&format!("bufferView {view_index} lies beyond its buffer")))?;
        let attributes = ext
            .get("attributes")
            .and_then(|a| a.as_object())
            .ok_or_else(|| bad("no attributes"))?
            .iter()
            .map(|(name, id)| match id.as_u64().and_then(|id| u32::try_from(id).ok()) {
                Some(id) => Ok((name.clone(), id)),
                None => Err(bad(&format!("attribute {name} has no valid Draco id"))),
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut mesh = Mesh::new();
        MeshDecoder::new()
            .decode(&mut DecoderBuffer::new(bytes), &mut mesh)
            .map_err(|e| bad(&format!("the Draco data of bufferView {view_index} does not decode: {e}")))?;
        Ok(Some(Self { mesh, attributes }))
    }

    /// The decoded triangles, as indices of decoded points.
    pub(super) fn triangles(&self) -> Vec<[u32; 3]> {
        self.mesh.faces().iter().map(|f| f.map(|p| p.0)).collect()
    }

    /// The decoded values of `semantic` as `N` floats a point (`None` where the extension does
    /// not compress it), or why they cannot be read: a Draco attribute whose component count
    /// is not `N` or not its accessor's.
    pub(super) fn attribute<const N: usize>(
        &self,
        semantic: &gltf::Semantic,
        accessor: &gltf::Accessor,
    ) -> Option<Result<Vec<[f32; N]>, String>> {
        self.padded::<N>(semantic, accessor, N)
    }

    /// `COLOR_0`'s decoded values, RGB or RGBA, as RGBA (alpha 1 for RGB).
    pub(super) fn colors(&self, accessor: &gltf::Accessor) -> Option<Result<Vec<[f32; 4]>, String>> {
        self.padded::<4>(&gltf::Semantic::Colors(0), accessor, accessor.dimensions().multiplicity().clamp(3, 4))
    }

    /// The decoded values of `semantic`, `components` of them a point, each padded to `N`
    /// with ones.
    fn padded<const N: usize>(
        &self,
        semantic: &gltf::Semantic,
        accessor: &gltf::Accessor,
        components: usize,
    ) -> Option<Result<Vec<[f32; N]>, String>> {
        let name = semantic.to_string();
        let &(_, id) = self.attributes.iter().find(|(n, _)| *n == name)?;
        let bad = |e: String| format!("KHR_draco_mesh_compression: {name}: {e}");
        let Some(attribute) = self.mesh.attribute_by_unique_id(id) else {
            return Some(Err(bad(format!("the Draco data has no attribute {id}"))));
        };
        let stored = attribute.num_components() as usize;
        if stored != components || stored != accessor.dimensions().multiplicity() {
            return Some(Err(bad(format!(
                "Draco attribute {id} has {stored} components, its accessor {} holds {:?} elements",
                accessor.index(),
                accessor.dimensions()
            ))));
        }
        let points = self.mesh.num_points();
        // A point that maps to no value is an error, not the zero `read_f32s` would give it.
        if (0..points).any(|p| attribute.mapped_index(PointIndex(p as u32)).0 as usize >= attribute.size()) {
            return Some(Err(bad("a decoded point has no value".into())));
        }
        // Quantized floats come back dequantized; integers keep their values unless Draco
        // stored them normalised, as glTF's normalised accessors are (KHR_mesh_quantization).
        let integer = match attribute.data_type() {
            DracoType::Int8 => Some(DataType::I8),
            DracoType::Uint8 => Some(DataType::U8),
            DracoType::Int16 => Some(DataType::I16),
            DracoType::Uint16 => Some(DataType::U16),
            _ => None,
        };
        let to_f32 = match integer {
            Some(t) => accessors::normalisation(t, attribute.normalized() || accessor.normalized()),
            None => |v| v,
        };
        let flat = attribute.read_f32s(points, components);
        let values = flat
            .chunks_exact(components)
            .map(|c| {
                let mut v = [1.0; N];
                v.iter_mut().zip(c).for_each(|(o, &c)| *o = to_f32(c));
                v
            })
            .collect();
        Some(Ok(values))
    }
}
