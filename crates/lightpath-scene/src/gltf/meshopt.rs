//! `EXT_meshopt_compression`: buffer views whose bytes are stored compressed by
//! meshoptimizer's vertex or index codec (gltfpack's `-c`, Blender's and glTF-Transform's
//! meshopt export), decoded with the `meshoptimizer-rs` crate (a Rust port of meshoptimizer).
//!
//! By the extension's specification, such a view lies in a *fallback* buffer, which holds
//! nothing a client that decodes needs (it is usually a bare byte length); the extension
//! names where the compressed bytes are, the element count and stride, the codec's mode
//! (`ATTRIBUTES`, `TRIANGLES` or `INDICES`) and a filter applied after decoding
//! (`OCTAHEDRAL` normals, `QUATERNION` rotations, `EXPONENTIAL` floats). Decoding writes
//! each view's bytes where the view says they are, so accessors read them as usual.

use meshoptimizer_rs::codec::{decode_buffer_view, Filter, Mode};
use meshoptimizer_rs::{Limits, Workspace};

const EXTENSION: &str = "EXT_meshopt_compression";

/// The largest fallback buffer that is allocated (bytes): a byte length beyond it is an error.
const MOST_FALLBACK_BYTES: usize = 1 << 32;

/// Whether `buffer` is a fallback buffer, whose bytes the decoded views provide.
fn is_fallback(buffer: &gltf::Buffer) -> bool {
    buffer.extension_value(EXTENSION).and_then(|e| e.get("fallback")).and_then(|f| f.as_bool()) == Some(true)
}

/// The file's buffers, as `gltf::import_buffers` reads them but for fallback buffers, which
/// start as zeros of their byte length (their `uri`, where there is one, is not read).
pub(super) fn import_buffers(
    doc: &gltf::Document,
    base: &std::path::Path,
    mut blob: Option<Vec<u8>>,
) -> Result<Vec<gltf::buffer::Data>, String> {
    doc.buffers()
        .map(|b| {
            if is_fallback(&b) {
                if b.length() > MOST_FALLBACK_BYTES {
                    return Err(format!("{EXTENSION}: fallback buffer {} claims {} bytes", b.index(), b.length()));
                }
                // A fallback buffer without a uri in a .glb is not the binary chunk.
                return Ok(gltf::buffer::Data(vec![0; b.length()]));
            }
            let data = gltf::buffer::Data::from_source_and_blob(b.source(), Some(base), &mut blob)
                .map_err(|e| format!("buffer {}: {e}", b.index()))?;
            if data.len() < b.length() {
                return Err(format!(
                    "buffer {} holds {} bytes, not the {} it declares",
                    b.index(),
                    data.len(),
                    b.length()
                ));
            }
            Ok(data)
        })
        .collect()
}

/// Decodes every compressed view into its place in `buffers`; the error names the view.
pub(super) fn decode_views(doc: &gltf::Document, buffers: &mut [gltf::buffer::Data]) -> Result<(), String> {
    let mut workspace = Workspace::new(Limits::default());
    for view in doc.views() {
        let Some(ext) = view.extension_value(EXTENSION) else { continue };
        let bad = |e: String| format!("bufferView {}: {EXTENSION}: {e}", view.index());
        let number = |key: &str| ext.get(key).and_then(|v| v.as_u64()).map(|v| v as usize);
        let text = |key: &str| ext.get(key).and_then(|v| v.as_str());
        let (Some(source_buffer), Some(length), Some(stride), Some(count)) =
            (number("buffer"), number("byteLength"), number("byteStride"), number("count"))
        else {
            return Err(bad("needs buffer, byteLength, byteStride and count".into()));
        };
        let offset = number("byteOffset").unwrap_or(0);
        let mode = Mode::parse(text("mode").unwrap_or("")).map_err(|_| bad(format!("mode {:?}", text("mode"))))?;
        let filter =
            Filter::parse(text("filter").unwrap_or("NONE")).map_err(|_| bad(format!("filter {:?}", text("filter"))))?;
        let source = buffers
            .get(source_buffer)
            .and_then(|b| b.0.get(offset..offset.checked_add(length)?))
            .ok_or_else(|| bad(format!("its {length} bytes at {offset} lie beyond buffer {source_buffer}")))?;
        let decoded = decode_buffer_view(mode, filter, count, stride, source, &mut workspace)
            .map_err(|e| bad(format!("the data does not decode: {e}")))?;
        let start = view.offset();
        let target = buffers
            .get_mut(view.buffer().index())
            .and_then(|b| b.0.get_mut(start..start.checked_add(decoded.len())?))
            .filter(|_| decoded.len() <= view.length())
            .ok_or_else(|| bad(format!("{count} elements of {stride} bytes do not fit the view")))?;
        target.copy_from_slice(&decoded);
    }
    Ok(())
}
