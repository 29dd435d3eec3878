//! `EXT_meshopt_compression` and its ratified form `KHR_meshopt_compression`: buffer views
//! whose bytes are stored compressed by meshoptimizer's vertex or index codec (gltfpack's
//! `-c`, Blender's and glTF-Transform's meshopt export), decoded with the `meshoptimizer-rs`
//! crate (a Rust port of meshoptimizer). The KHR form adds version 1 of the vertex codec and
//! the `COLOR` filter (YCoCg colours); the EXT form is held to version 0 and its own filters.
//!
//! By the extension's specification, such a view lies in a *fallback* buffer, which holds
//! nothing a client that decodes needs (it is usually a bare byte length); the extension
//! names where the compressed bytes are, the element count and stride, the codec's mode
//! (`ATTRIBUTES`, `TRIANGLES` or `INDICES`) and a filter applied after decoding
//! (`OCTAHEDRAL` normals, `QUATERNION` rotations, `EXPONENTIAL` floats). Decoding writes
//! each view's bytes where the view says they are, so accessors read them as usual.

use meshoptimizer_rs::codec::{
    decode_buffer_view, decode_filter_color, decode_filter_exp, decode_filter_oct, decode_filter_quat,
    decode_index_buffer, decode_index_sequence, decode_vertex_buffer, Filter, Mode,
};
use meshoptimizer_rs::{Limits, Workspace};

/// The two names of the extension: the EXT form first.
const EXTENSIONS: [&str; 2] = ["EXT_meshopt_compression", "KHR_meshopt_compression"];

/// The largest fallback buffer that is allocated (bytes): a byte length beyond it is an error.
const MOST_FALLBACK_BYTES: usize = 1 << 32;

/// Whether `buffer` is a fallback buffer, whose bytes the decoded views provide.
fn is_fallback(buffer: &gltf::Buffer) -> bool {
    EXTENSIONS.iter().any(|name| {
        buffer.extension_value(name).and_then(|e| e.get("fallback")).and_then(|f| f.as_bool()) == Some(true)
    })
}

/// The file's buffers, as `gltf::import_buffers` reads them (with its errors, such as a
/// missing file) but for fallback buffers, which start as zeros of their byte length (their
/// `uri`, where there is one, is not read); `Ok(Err(why))` for a fallback buffer too large
/// to allocate.
pub(super) fn import_buffers(
    doc: &gltf::Document,
    base: &std::path::Path,
    mut blob: Option<Vec<u8>>,
) -> gltf::Result<Result<Vec<gltf::buffer::Data>, String>> {
    let mut buffers = Vec::new();
    for b in doc.buffers() {
        if is_fallback(&b) {
            if b.length() > MOST_FALLBACK_BYTES {
                return Ok(Err(format!("meshopt fallback buffer {} claims {} bytes", b.index(), b.length())));
            }
            // A fallback buffer without a uri in a .glb is not the binary chunk.
            buffers.push(gltf::buffer::Data(vec![0; b.length()]));
            continue;
        }
        let data = gltf::buffer::Data::from_source_and_blob(b.source(), Some(base), &mut blob)?;
        if data.len() < b.length() {
            return Err(gltf::Error::BufferLength { buffer: b.index(), expected: b.length(), actual: data.len() });
        }
        buffers.push(data);
    }
    Ok(Ok(buffers))
}

/// Decodes every compressed view into its place in `buffers`; the error names the view.
pub(super) fn decode_views(doc: &gltf::Document, buffers: &mut [gltf::buffer::Data]) -> Result<(), String> {
    let mut workspace = Workspace::new(Limits::default());
    for view in doc.views() {
        let Some((name, ext)) = EXTENSIONS.iter().find_map(|&n| view.extension_value(n).map(|e| (n, e))) else {
            continue;
        };
        let bad = |e: String| format!("bufferView {}: {name}: {e}", view.index());
        let number = |key: &str| ext.get(key).and_then(|v| v.as_u64()).map(|v| v as usize);
        let text = |key: &str| ext.get(key).and_then(|v| v.as_str());
        let (Some(source_buffer), Some(length), Some(stride), Some(count)) =
            (number("buffer"), number("byteLength"), number("byteStride"), number("count"))
        else {
            return Err(bad("needs buffer, byteLength, byteStride and count".into()));
        };
        let offset = number("byteOffset").unwrap_or(0);
        let source = buffers
            .get(source_buffer)
            .and_then(|b| b.0.get(offset..offset.checked_add(length)?))
            .ok_or_else(|| bad(format!("its {length} bytes at {offset} lie beyond buffer {source_buffer}")))?;
        let (mode, filter) = (text("mode").unwrap_or(""), text("filter").unwrap_or("NONE"));
        let decoded = if name == EXTENSIONS[0] {
            let mode = Mode::parse(mode).map_err(|_| bad(format!("mode \"{mode}\"")))?;
            let filter = Filter::parse(filter).map_err(|_| bad(format!("filter \"{filter}\"")))?;
            decode_buffer_view(mode, filter, count, stride, source, &mut workspace)
        } else {
            decode_khr(mode, filter, count, stride, source, &mut workspace).map_err(bad)?
        }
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

/// A `KHR_meshopt_compression` view's bytes: the codec of `mode` (either vertex codec
/// version), then the filter; the outer error is a name the extension does not define.
fn decode_khr(
    mode: &str,
    filter: &str,
    count: usize,
    stride: usize,
    source: &[u8],
    ws: &mut Workspace,
) -> Result<Result<Vec<u8>, meshoptimizer_rs::Error>, String> {
    type Codec = fn(usize, usize, &[u8], &mut Workspace) -> Result<Vec<u8>, meshoptimizer_rs::Error>;
    let decode: Codec = match mode {
        "ATTRIBUTES" => decode_vertex_buffer,
        "TRIANGLES" => decode_index_buffer,
        "INDICES" => decode_index_sequence,
        _ => return Err(format!("mode \"{mode}\"")),
    };
    let apply: fn(&mut [u8], usize, usize, &mut Workspace) -> Result<(), meshoptimizer_rs::Error> = match filter {
        "NONE" => |_, _, _, _| Ok(()),
        "OCTAHEDRAL" => decode_filter_oct,
        "QUATERNION" => decode_filter_quat,
        "EXPONENTIAL" => decode_filter_exp,
        "COLOR" => decode_filter_color,
        _ => return Err(format!("filter \"{filter}\"")),
    };
    Ok(decode(count, stride, source, ws).and_then(|mut bytes| apply(&mut bytes, count, stride, ws).map(|()| bytes)))
}
