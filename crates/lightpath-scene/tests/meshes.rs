//! OBJ, PLY and Mitsuba serialized files written by the tests.

mod common;
use common::*;
use glam::{Vec2, Vec3};
use lightpath::geometry::TriangleMesh;
use lightpath_scene::{load_mitsuba_str, ErrorKind, LoadError};
use std::path::Path;

fn load_shape(dir: &Path, shape: &str) -> Result<TriangleMesh, LoadError> {
    load_mitsuba_str(&scene(shape), dir, &[]).map(|s| s.desc.shapes[0].mesh.clone())
}

const QUAD_OBJ: &str = "# quad as one polygon, with uv and normals\n\
o thing\nmtllib x.mtl\nusemtl red\ns 1\n\
v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
vn 0 0 2\n\
g group\nf 1/1/1 2/2/1 3/3/1 -1/-1/-1\n";

#[test]
fn obj_polygon_uv_normals_negative_indices() {
    let dir = temp_dir("obj");
    std::fs::write(dir.join("quad.obj"), QUAD_OBJ).unwrap();
    let m = load_shape(&dir, r#"<shape type="obj"><string name="filename" value="quad.obj"/></shape>"#).unwrap();
    assert_eq!(m.triangle_count(), 2, "quad fan-triangulated");
    assert_eq!(m.indices, vec![[0, 1, 2], [0, 2, 3]]);
    assert_eq!(m.positions[3], Vec3::new(0.0, 1.0, 0.0), "-1 is the last vertex");
    let n = m.normals.as_ref().unwrap();
    assert!(n.iter().all(|n| *n == Vec3::Z), "file normals used and normalized");
    // Mitsuba flips v for OBJ by default.
    assert_eq!(m.uvs.as_ref().unwrap()[2], Vec2::new(1.0, 0.0));

    let m = load_shape(
        &dir,
        r#"<shape type="obj"><string name="filename" value="quad.obj"/><boolean name="face_normals" value="true"/>
           <boolean name="flip_tex_coords" value="false"/></shape>"#,
    )
    .unwrap();
    assert!(m.normals.is_none(), "face_normals drops the file's normals");
    assert_eq!(m.uvs.as_ref().unwrap()[2], Vec2::new(1.0, 1.0));
}

#[test]
fn obj_without_normals_gets_smooth_normals_and_transform() {
    let dir = temp_dir("obj2");
    // Two triangles folded 90° along the x axis: shared-edge vertices get the average normal.
    std::fs::write(dir.join("fold.obj"), "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 1 0 -1\nv 0 0 -1\nf 1 2 3\nf 5 4 2 1\n")
        .unwrap();
    let m = load_shape(
        &dir,
        r#"<shape type="obj"><string name="filename" value="fold.obj"/>
           <transform name="to_world"><translate z="5"/></transform></shape>"#,
    )
    .unwrap();
    assert_eq!(m.triangle_count(), 3);
    let n = m.normals.as_ref().unwrap();
    assert!((n[2] - Vec3::Z).length() < 1e-6, "vertex only on the z-facing triangle");
    // The origin has a 45° corner in the +Z triangle and a 90° corner in the −Y quad:
    // angle-weighted normal ∝ 45°·Z + 90°·(−Y) = (0, −2, 1)/√5.
    let expected = Vec3::new(0.0, -2.0, 1.0).normalize();
    assert!((n[0] - expected).length() < 1e-5, "{}", n[0]);
    assert_eq!(m.positions[0], Vec3::new(0.0, 0.0, 5.0));
}

#[test]
fn obj_errors() {
    let dir = temp_dir("objerr");
    std::fs::write(dir.join("nan.obj"), "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n").unwrap();
    let e = load_shape(&dir, r#"<shape type="obj"><string name="filename" value="nan.obj"/></shape>"#).unwrap_err();
    let msg = e.to_string();
    assert_eq!(e.kind, ErrorKind::Invalid);
    assert!(msg.contains(&format!("{}:3:", dir.join("nan.obj").display())), "{msg}");
    assert!(msg.contains("non-finite") && msg.contains("referenced from <string>:3"), "{msg}");

    std::fs::write(dir.join("range.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 4\n").unwrap();
    let e = load_shape(&dir, r#"<shape type="obj"><string name="filename" value="range.obj"/></shape>"#).unwrap_err();
    assert!(e.to_string().contains("range.obj:5:") && e.to_string().contains("out of range"), "{e}");

    std::fs::write(dir.join("bad.obj"), "v 0 0 zero\n").unwrap();
    let e = load_shape(&dir, r#"<shape type="obj"><string name="filename" value="bad.obj"/></shape>"#).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Parse);
    assert!(e.to_string().contains("bad.obj:1:") && e.to_string().contains("\"zero\""), "{e}");

    let e = load_shape(&dir, r#"<shape type="obj"><string name="filename" value="missing.obj"/></shape>"#).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Io);
    assert!(e.to_string().starts_with("<string>:3:") && e.to_string().contains("\"missing.obj\" not found"), "{e}");
}

/// A PLY with a skipped leading element, extra typed properties, uv as s/t, normals, a quad and
/// a triangle (uchar and int list counts are both exercised via two face list types).
fn ply_bytes(format: &str) -> Vec<u8> {
    let header = format!(
        "ply\nformat {format} 1.0\ncomment test\nelement junk 2\nproperty list uchar int stuff\nproperty double d\n\
         element vertex 5\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n\
         property float nx\nproperty float ny\nproperty float nz\nproperty float s\nproperty float t\nproperty short extra\n\
         element face 2\nproperty uchar flags\nproperty list uchar uint vertex_indices\nend_header\n"
    );
    let verts: [[f32; 3]; 5] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [2.0, 0.0, 0.0]];
    let faces: [&[u32]; 2] = [&[0, 1, 2, 3], &[1, 4, 2]];
    let mut out = header.into_bytes();
    if format == "ascii" {
        let mut s = String::new();
        s += "3 1 2 3 0.5\n0 -1.5\n";
        for (i, v) in verts.iter().enumerate() {
            s += &format!("{} {} {} 255 0 0 1 {} 0.5 -7\n", v[0], v[1], v[2], i as f32 * 0.25);
        }
        for f in faces {
            s += &format!("9 {} {}\n", f.len(), f.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" "));
        }
        out.extend(s.into_bytes());
        return out;
    }
    let be = format == "binary_big_endian";
    let f32b = |x: f32| if be { x.to_be_bytes() } else { x.to_le_bytes() };
    let i32b = |x: i32| if be { x.to_be_bytes() } else { x.to_le_bytes() };
    let u32b = |x: u32| if be { x.to_be_bytes() } else { x.to_le_bytes() };
    let f64b = |x: f64| if be { x.to_be_bytes() } else { x.to_le_bytes() };
    let i16b = |x: i16| if be { x.to_be_bytes() } else { x.to_le_bytes() };
    out.push(3);
    for i in 1..=3 {
        out.extend(i32b(i));
    }
    out.extend(f64b(0.5));
    out.push(0);
    out.extend(f64b(-1.5));
    for (i, v) in verts.iter().enumerate() {
        for c in v {
            out.extend(f32b(*c));
        }
        out.push(255);
        for c in [0.0, 0.0, 1.0, i as f32 * 0.25, 0.5] {
            out.extend(f32b(c));
        }
        out.extend(i16b(-7));
    }
    for f in faces {
        out.push(9);
        out.push(f.len() as u8);
        for i in f {
            out.extend(u32b(*i));
        }
    }
    out
}

#[test]
fn ply_all_encodings() {
    let dir = temp_dir("ply");
    for fmt in ["ascii", "binary_little_endian", "binary_big_endian"] {
        std::fs::write(dir.join(format!("{fmt}.ply")), ply_bytes(fmt)).unwrap();
        let m = load_shape(&dir, &format!(r#"<shape type="ply"><string name="filename" value="{fmt}.ply"/></shape>"#))
            .unwrap_or_else(|e| panic!("{fmt}: {e}"));
        assert_eq!(m.positions.len(), 5, "{fmt}");
        assert_eq!(m.positions[4], Vec3::new(2.0, 0.0, 0.0), "{fmt}");
        assert_eq!(m.indices, vec![[0, 1, 2], [0, 2, 3], [1, 4, 2]], "{fmt}");
        assert!(m.normals.as_ref().unwrap().iter().all(|n| *n == Vec3::Z), "{fmt}");
        assert_eq!(m.uvs.as_ref().unwrap()[3], Vec2::new(0.75, 0.5), "{fmt}");
        let m = load_shape(
            &dir,
            &format!(
                r#"<shape type="ply"><string name="filename" value="{fmt}.ply"/><boolean name="face_normals" value="true"/>
                   <boolean name="flip_normals" value="true"/></shape>"#
            ),
        )
        .unwrap();
        assert!(m.normals.is_none());
        assert_eq!(m.indices[0], [0, 2, 1], "flip_normals reverses the winding");
    }
}

#[test]
fn ply_errors() {
    let dir = temp_dir("plyerr");
    let mut bytes = String::from_utf8(ply_bytes("ascii")).unwrap();
    bytes = bytes.replace("1 1 0 255", "1 nan 0 255");
    std::fs::write(dir.join("nan.ply"), bytes).unwrap();
    let e = load_shape(&dir, r#"<shape type="ply"><string name="filename" value="nan.ply"/></shape>"#).unwrap_err();
    assert!(e.to_string().contains("nan.ply:") && e.to_string().contains("non-finite"), "{e}");
    let mut b = ply_bytes("binary_little_endian");
    b.truncate(b.len() - 3);
    std::fs::write(dir.join("short.ply"), b).unwrap();
    let e = load_shape(&dir, r#"<shape type="ply"><string name="filename" value="short.ply"/></shape>"#).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Parse);
    assert!(e.to_string().contains("short.ply") && e.to_string().contains("end of file"), "{e}");
}

/// An ASCII PLY quad and triangle with uchar vertex colours (`red green blue`) and float face
/// colours (`r g b`).
const COLORED_PLY: &str = "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n\
    property uchar red\nproperty uchar green\nproperty uchar blue\n\
    element face 2\nproperty list uchar int vertex_indices\nproperty float r\nproperty float g\nproperty float b\nend_header\n\
    0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n0 1 0 10 20 30\n2 0 0 1 2 3\n\
    4 0 1 2 3 0.25 0.5 0.75\n3 1 4 2 1 0 0.5\n";

/// Vertex and face colours become Mitsuba's `vertex_color` and `face_color`: values as stored
/// (Mitsuba 3.9.1 does not rescale uchar colours), one face colour per triangle of a fan, and
/// both survive `flip_normals`.
#[test]
fn ply_vertex_and_face_colors() {
    use lightpath::color::Rgb;
    let dir = temp_dir("plycolor");
    std::fs::write(dir.join("c.ply"), COLORED_PLY).unwrap();
    for flip in [false, true] {
        let m = load_shape(
            &dir,
            &format!(
                r#"<shape type="ply"><string name="filename" value="c.ply"/><boolean name="flip_normals" value="{flip}"/></shape>"#
            ),
        )
        .unwrap();
        let vc = m.vertex_colors.as_ref().expect("vertex colours");
        assert_eq!(
            vc[..],
            [
                Rgb::new(255.0, 0.0, 0.0),
                Rgb::new(0.0, 255.0, 0.0),
                Rgb::new(0.0, 0.0, 255.0),
                Rgb::new(10.0, 20.0, 30.0),
                Rgb::new(1.0, 2.0, 3.0)
            ]
        );
        let quad = Rgb::new(0.25, 0.5, 0.75);
        assert_eq!(m.face_colors.as_deref(), Some(&[quad, quad, Rgb::new(1.0, 0.0, 0.5)][..]));
    }
    // Without the properties there are no colours.
    std::fs::write(dir.join("plain.ply"), ply_bytes("ascii")).unwrap();
    let m = load_shape(&dir, r#"<shape type="ply"><string name="filename" value="plain.ply"/></shape>"#).unwrap();
    assert!(m.vertex_colors.is_none() && m.face_colors.is_none());
}

/// A serialized file written by an implementation of the format independent of lightpath's
/// (Python's `struct` and `zlib`, following Mitsuba's documentation of `serialized`), which
/// Mitsuba 3.9.1 loads as: shape 0 a single-precision triangle (0,0,0), (2,0,0), (0,2,0);
/// shape 1 a double-precision quad [-1, 1]² with normals +z and uvs (version 4, both named).
const TWO_SHAPES: &[u8] = &[
    0x1c, 0x04, 0x04, 0x00, 0x78, 0x9c, 0x63, 0x10, 0x60, 0x60, 0x28, 0x29, 0xca, 0x64, 0x60, 0x66, 0x80, 0x00, 0x46,
    0x06, 0xac, 0xc0, 0x01, 0x17, 0x1f, 0xa4, 0x9e, 0x09, 0x88, 0x01, 0x69, 0xf8, 0x01, 0xe7, 0x1c, 0x04, 0x04, 0x00,
    0x78, 0x9c, 0x63, 0x56, 0x60, 0x60, 0x28, 0x2c, 0x4d, 0x4c, 0x61, 0x60, 0x61, 0x80, 0x00, 0x26, 0x06, 0x64, 0xf0,
    0x61, 0x3f, 0x2a, 0x0d, 0x17, 0xb7, 0x27, 0x20, 0x6e, 0x8f, 0x26, 0xbe, 0x1f, 0xbb, 0x38, 0x3a, 0xc0, 0x25, 0x4f,
    0x2b, 0x71, 0x9c, 0xee, 0x05, 0xf3, 0x19, 0x19, 0x10, 0xe1, 0x01, 0xa2, 0x99, 0x81, 0x18, 0x00, 0xe2, 0x91, 0x16,
    0xcd, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x22, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x02, 0x00,
    0x00, 0x00,
];

#[test]
fn serialized_shapes() {
    let dir = temp_dir("serialized");
    std::fs::write(dir.join("two.serialized"), TWO_SHAPES).unwrap();
    let shape = |index: u32, extra: &str| {
        load_shape(
            &dir,
            &format!(
                r#"<shape type="serialized"><string name="filename" value="two.serialized"/><integer name="shape_index" value="{index}"/>{extra}</shape>"#
            ),
        )
    };
    let tri = shape(0, "").unwrap();
    assert_eq!(tri.positions, vec![Vec3::ZERO, Vec3::new(2.0, 0.0, 0.0), Vec3::new(0.0, 2.0, 0.0)]);
    assert_eq!(tri.indices, vec![[0, 1, 2]]);
    assert!(tri.normals.as_ref().unwrap().iter().all(|n| *n == Vec3::Z), "smooth normals computed, as Mitsuba does");
    let quad = shape(1, "").unwrap();
    assert_eq!(quad.indices, vec![[0, 1, 2], [0, 2, 3]]);
    assert_eq!(quad.positions[2], Vec3::new(1.0, 1.0, 0.0));
    assert_eq!(quad.uvs.as_ref().unwrap()[3], Vec2::new(0.0, 1.0));
    assert!(shape(1, r#"<boolean name="face_normals" value="true"/>"#).unwrap().normals.is_none());
    let e = shape(2, "").unwrap_err();
    assert!(e.to_string().contains("two.serialized") && e.to_string().contains("holds 2 shapes"), "{e}");
    let e = load_shape(&dir, r#"<shape type="serialized"><string name="filename" value="none.serialized"/></shape>"#)
        .unwrap_err();
    assert_eq!(e.kind, ErrorKind::Io, "{e}");
}
