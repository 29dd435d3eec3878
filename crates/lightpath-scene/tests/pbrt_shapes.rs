//! The pbrt-v4 loader's shapes and instancing on hand-written files: object instances and
//! their transforms, the tessellated disks, cylinders, partial spheres and bilinear patches
//! against their analytic areas, orientation and uv, mesh attributes, and the errors.

mod common;

use common::{fail_pbrt as fail, load_pbrt as load};
use glam::{Vec2, Vec3};
use lightpath::geometry::TriangleMesh;
use lightpath::scene::{BsdfDesc, Parameterization, SceneDesc};
use lightpath::texture::Texture;
use lightpath_scene::mesh::primitives::mesh_area;
use lightpath_scene::ErrorKind;
use std::f64::consts::PI;

const TRIANGLE: &str = r#"Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "integer indices" [0 1 2]"#;

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

/// The one shape of a scene.
fn only(d: &SceneDesc) -> &TriangleMesh {
    assert_eq!(d.shapes.len(), 1);
    &d.shapes[0].mesh
}

/// Every triangle's geometric normal points along `dir(centroid)` (front faces).
fn faces_along(m: &TriangleMesh, dir: impl Fn(Vec3) -> Vec3) -> bool {
    (0..m.triangle_count()).all(|t| {
        let [a, b, c] = m.triangle(t);
        (b - a).cross(c - a).dot(dir((a + b + c) / 3.0)) > 0.0
    })
}

#[test]
fn object_instances_compose_transforms() {
    let text = format!(
        r#"WorldBegin
AttributeBegin
  Translate 5 0 0
  ObjectBegin "tri"
    Translate 0 0 1
    {TRIANGLE}
  ObjectEnd
AttributeEnd
{TRIANGLE}
AttributeBegin
  Translate 0 10 0
  ObjectInstance "tri"
AttributeEnd
Rotate 90 0 0 1
ObjectInstance "tri"
ObjectInstance "ball"
ObjectBegin "ball"
  Shape "sphere" "float radius" 2
ObjectEnd
LightSource "point"
"#
    );
    let (d, warnings) = load("instances", &text);
    assert!(warnings.is_empty(), "{warnings:?}");
    // The plain triangle; the objects are groups, in order of first use, stored once.
    assert_eq!(d.shapes.len(), 1);
    assert_eq!(d.groups.iter().map(|g| g.shapes.len()).collect::<Vec<_>>(), [1, 1]);
    assert_eq!(d.instances.iter().map(|i| i.group).collect::<Vec<_>>(), [0, 0, 1]);
    // Flattened: the plain triangle, then one copy per instance, in order.
    let d = d.flattened();
    assert_eq!(d.shapes.len(), 4);
    // The definition's transforms neither leak out of ObjectBegin … ObjectEnd nor apply to the
    // plain triangle: (1, 0, 0) stays put.
    assert!(close(d.shapes[0].mesh.positions[1], Vec3::X));
    // Definition T(5, 0, 0)·T(0, 0, 1) maps (1, 0, 0) to (6, 0, 1); the first instance adds
    // T(0, 10, 0), the second a quarter turn about z.
    assert!(close(d.shapes[1].mesh.positions[1], Vec3::new(6.0, 10.0, 1.0)), "{}", d.shapes[1].mesh.positions[1]);
    assert!(close(d.shapes[2].mesh.positions[1], Vec3::new(0.0, 6.0, 1.0)), "{}", d.shapes[2].mesh.positions[1]);
    assert!(d.shapes[1].name.contains("instance of"), "{}", d.shapes[1].name);
    // An object used before its definition; the instance transform (a quarter turn about z)
    // is composed into the sphere's analytic parameterisation on top of the definition's
    // (the same quarter turn, current at ObjectBegin), with the radius 2.
    let Parameterization::Sphere { to_world } = d.shapes[3].parameterization else { panic!("analytic sphere") };
    assert!(close(to_world.transform_point3(Vec3::X), Vec3::new(-2.0, 0.0, 0.0)), "{to_world}");
    let r = d.shapes[3].mesh.positions.iter().map(|p| p.length()).fold(0.0f32, f32::max);
    assert!((r - 2.0).abs() < 1e-3, "{r}");
}

#[test]
fn instancing_errors_and_area_lights_in_objects() {
    let text = format!(
        "WorldBegin\nObjectBegin \"lamp\"\n  AreaLightSource \"diffuse\" \"rgb L\" [1 1 1]\n  {TRIANGLE}\nObjectEnd\nObjectInstance \"lamp\"\n"
    );
    let (d, warnings) = load("instance-light", &text);
    let d = d.flattened();
    assert_eq!(d.shapes.len(), 1);
    assert!(d.shapes[0].emission.is_none(), "pbrt-v4 ignores area lights in object definitions");
    assert!(warnings.iter().any(|w| w.contains("scene.pbrt:4:9") && w.contains("instancing")), "{warnings:?}");

    let text =
        format!("WorldBegin\nObjectBegin \"tri\"\n  {TRIANGLE}\nObjectEnd\nScale 0 1 1\nObjectInstance \"tri\"\n");
    let (d, warnings) = load("singular-instance", &text);
    assert!(d.instances.is_empty(), "{:?}", d.instances);
    assert!(warnings.iter().any(|w| w.contains("scene.pbrt:6") && w.contains("not invertible")), "{warnings:?}");

    let e = fail("undefined", "WorldBegin\nObjectInstance \"nothing\"\n");
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("scene.pbrt:2:16"), "{e}");
    assert!(e.to_string().contains("nothing"), "{e}");
    let e = fail("nested", "WorldBegin\nObjectBegin \"a\"\nObjectBegin \"b\"\n");
    assert!(e.to_string().contains("scene.pbrt:3:1") && e.to_string().contains("\"a\""), "{e}");
    let e = fail("inside", "WorldBegin\nObjectBegin \"a\"\nObjectInstance \"a\"\n");
    assert!(e.to_string().contains("scene.pbrt:3:1"), "{e}");
    let e = fail("redefined", "WorldBegin\nObjectBegin \"a\"\nObjectEnd\nObjectBegin \"a\"\nObjectEnd\n");
    assert!(e.to_string().contains("scene.pbrt:4:13") && e.to_string().contains("already defined"), "{e}");
    // Blocks must nest: an AttributeEnd cannot close an ObjectBegin, nor the other way round.
    let e = fail("mismatch", "WorldBegin\nObjectBegin \"a\"\nAttributeEnd\n");
    assert!(e.kind == ErrorKind::Parse && e.to_string().contains("scene.pbrt:3:1"), "{e}");
    assert!(e.to_string().contains("ObjectBegin at") && e.to_string().contains("scene.pbrt:2:1"), "{e}");
    let e = fail("mismatch2", "WorldBegin\nAttributeBegin\nObjectEnd\n");
    assert!(e.to_string().contains("scene.pbrt:3:1") && e.to_string().contains("AttributeBegin"), "{e}");
    let e = fail("unclosed", "WorldBegin\nObjectBegin \"a\"\n");
    assert!(e.to_string().contains("scene.pbrt:2:1") && e.to_string().contains("never closed"), "{e}");
    let e = fail("objectend", "WorldBegin\nObjectEnd\n");
    assert!(e.to_string().contains("scene.pbrt:2:1") && e.to_string().contains("without ObjectBegin"), "{e}");
}

/// The uv of every vertex, from its position, for a shape of pbrt's parameterisation.
fn assert_uv(m: &TriangleMesh, uv_of: impl Fn(Vec3) -> Option<Vec2>) {
    let uvs = m.uvs.as_ref().expect("tessellated shapes have uv");
    let mut checked = 0;
    for (p, uv) in m.positions.iter().zip(uvs) {
        if let Some(want) = uv_of(*p) {
            assert!((*uv - want).length() < 2e-3, "at {p}: uv {uv}, want {want}");
            checked += 1;
        }
    }
    assert!(checked > m.positions.len() / 3, "{checked} of {}", m.positions.len());
}

/// φ of a point in [0, 2π).
fn phi(p: Vec3) -> f32 {
    let a = p.y.atan2(p.x);
    if a < 0.0 {
        a + std::f32::consts::TAU
    } else {
        a
    }
}

#[test]
fn disks_have_the_analytic_area_orientation_and_uv() {
    let cases = [
        (r#""float radius" 2"#, 2.0f64, 0.0f64, 360.0f64),
        (r#""float radius" 3 "float innerradius" 1 "float height" 0.5"#, 3.0, 1.0, 360.0),
        (r#""float radius" 1 "float innerradius" 0.25 "float phimax" 90"#, 1.0, 0.25, 90.0),
    ];
    for (params, r, ri, phi_max) in cases {
        let (d, _) = load("disk", &format!("WorldBegin\nShape \"disk\" {params}\n"));
        let m = only(&d);
        let exact = 0.5 * phi_max.to_radians() * (r * r - ri * ri);
        assert!((mesh_area(m) - exact).abs() < 1e-5 * exact, "{params}: {} vs {exact}", mesh_area(m));
        assert!(faces_along(m, |_| Vec3::Z), "pbrt's disk faces +z");
        let h = if params.contains("height") { 0.5 } else { 0.0 };
        assert!(m.positions.iter().all(|p| (p.z - h).abs() < 1e-6));
        // pbrt's uv: u = φ/φmax, v = (r − ρ)/(r − ri), v flipped for lightpath's lookups.
        let (r, ri, phi_max) = (r as f32, ri as f32, phi_max.to_radians() as f32);
        assert_uv(m, |p| {
            let rho = Vec2::new(p.x, p.y).length();
            (rho > 1e-3 && phi(p) < phi_max - 1e-3 && phi(p) > 1e-3)
                .then(|| Vec2::new(phi(p) / phi_max, 1.0 - (r - rho) / (r - ri)))
        });
        assert!(m.positions.iter().all(|p| phi(*p) <= phi_max + 1e-4 || phi(*p) > std::f32::consts::TAU - 0.01));
    }
    // ReverseOrientation turns it to face −z; a mirroring transform mirrors the front with the
    // shape, as for pbrt's triangles and its disk sampling (pbrt-v4's disk intersection flips
    // its normal once more under such transforms, disagreeing with its own sampling).
    let (d, _) = load("disk-ro", "WorldBegin\nReverseOrientation\nShape \"disk\"\n");
    assert!(faces_along(only(&d), |_| -Vec3::Z));
    let (d, _) = load("disk-mirror", "WorldBegin\nScale 1 1 -1\nShape \"disk\"\n");
    assert!(faces_along(only(&d), |_| -Vec3::Z), "the mirrored +z is −z");
    let e = fail("disk-bad", "WorldBegin\nShape \"disk\" \"float radius\" 1 \"float innerradius\" 2\n");
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("scene.pbrt:2:7"), "{e}");
}

#[test]
fn cylinders_and_partial_spheres() {
    let (d, _) =
        load("cylinder", "WorldBegin\nShape \"cylinder\" \"float radius\" 0.5 \"float zmin\" -1 \"float zmax\" 2\n");
    let m = only(&d);
    let exact = 2.0 * PI * 0.5 * 3.0;
    assert!((mesh_area(m) - exact).abs() < 1e-5 * exact, "{} vs {exact}", mesh_area(m));
    assert!(faces_along(m, |c| Vec3::new(c.x, c.y, 0.0)), "normals outward");
    assert_uv(m, |p| {
        (phi(p) > 1e-3 && phi(p) < std::f32::consts::TAU - 0.01)
            .then(|| Vec2::new(phi(p) / std::f32::consts::TAU, 1.0 - (p.z + 1.0) / 3.0))
    });

    // A quarter of the upper half of a sphere of radius 2, cut at z = 1.
    let (d, _) = load(
        "partial-sphere",
        "WorldBegin\nShape \"sphere\" \"float radius\" 2 \"float zmin\" 1 \"float zmax\" 3 \"float phimax\" 90\n",
    );
    assert_eq!(d.shapes[0].parameterization, Parameterization::Mesh, "a cut sphere is tessellated");
    let m = only(&d);
    let exact = 0.5 * PI * 2.0 * (2.0 - 1.0); // φmax·r·(zmax − zmin), zmax clamped to r
    assert!((mesh_area(m) - exact).abs() < 1e-4 * exact, "{} vs {exact}", mesh_area(m));
    assert!(faces_along(m, |c| c), "outward");
    assert!(m.positions.iter().all(|p| p.z >= 1.0 - 1e-3 && p.x >= -1e-6 && p.y >= -1e-6));
    // pbrt's v runs from zmin (θ = 60°) to zmax (θ = 0).
    let theta0 = 0.5f32.acos();
    assert_uv(m, |p| {
        let theta = (p.z / p.length()).acos();
        (phi(p) > 1e-3 && phi(p) < 1.57)
            .then(|| Vec2::new(phi(p) / (std::f32::consts::PI / 2.0), 1.0 - (theta0 - theta) / theta0))
    });
    // A whole sphere keeps the analytic parameterisation, with the radius in its transform.
    let (d, _) = load("sphere", "WorldBegin\nTranslate 1 0 0\nShape \"sphere\" \"float radius\" 3\n");
    let Parameterization::Sphere { to_world } = d.shapes[0].parameterization else { panic!() };
    assert!(close(to_world.transform_point3(Vec3::Z), Vec3::new(1.0, 0.0, 3.0)));
    let e = fail("sphere-bad", "WorldBegin\nShape \"sphere\" \"float radius\" -1\n");
    assert!(e.to_string().contains("scene.pbrt:2:7") && e.to_string().contains("radius"), "{e}");
}

/// ∫∫ over the unit square of √(1 + x² + y²), the area of z = xy there (midpoint rule).
fn saddle_area() -> f64 {
    let n = 2000;
    let h = 1.0 / n as f64;
    let mut sum = 0.0;
    for i in 0..n {
        for j in 0..n {
            let (x, y) = ((i as f64 + 0.5) * h, (j as f64 + 0.5) * h);
            sum += (1.0 + x * x + y * y).sqrt();
        }
    }
    sum * h * h
}

#[test]
fn bilinear_patches_are_tessellated_by_their_twist() {
    // A parallelogram is affine: two triangles, exactly its area, facing ∂p/∂u × ∂p/∂v = +z.
    let (d, _) =
        load("bilinear-flat", "WorldBegin\nShape \"bilinearmesh\" \"point3 P\" [0 0 0  2 0 0  1 1 0  3 1 0]\n");
    let m = only(&d);
    assert_eq!(m.triangle_count(), 2);
    assert!((mesh_area(m) - 2.0).abs() < 1e-6 && faces_along(m, |_| Vec3::Z));
    // The saddle z = uv: refined until the triangles are within 10⁻³ of the patch's size.
    let (d, _) = load(
        "bilinear-saddle",
        "WorldBegin\nShape \"bilinearmesh\" \"point3 P\" [0 0 0  1 0 0  0 1 0  1 1 1] \"integer indices\" [0 1 2 3]\n",
    );
    let m = only(&d);
    assert!(m.triangle_count() > 50, "{}", m.triangle_count());
    let exact = saddle_area();
    assert!((mesh_area(m) - exact).abs() < 1e-3 * exact, "{} vs {exact}", mesh_area(m));
    for p in &m.positions {
        assert!((p.z - p.x * p.y).abs() < 1e-6, "vertices lie on the patch: {p}");
    }
    assert!(faces_along(m, |_| Vec3::Z));
    // Without uv, pbrt's uv is the patch's (u, v) = (x, y) here (v flipped for lightpath).
    assert_uv(m, |p| Some(Vec2::new(p.x, 1.0 - p.y)));
    // Given uv and N are interpolated bilinearly, and the normals decide the front.
    let (d, _) = load(
        "bilinear-attrs",
        r#"WorldBegin
Shape "bilinearmesh" "point3 P" [0 0 0  1 0 0  0 1 0  1 1 1]
  "point2 uv" [0 0  2 0  0 4  2 4] "normal N" [0 0 -1  0 0 -1  0 0 -1  0 0 -1]"#,
    );
    let m = only(&d);
    assert_uv(m, |p| Some(Vec2::new(2.0 * p.x, 1.0 - 4.0 * p.y)));
    assert!(m.normals.as_ref().unwrap().iter().all(|n| close(*n, -Vec3::Z)));
    assert!(faces_along(m, |_| -Vec3::Z), "turned toward the normals");
    // Several patches share the vertex list.
    let (d, _) = load(
        "bilinear-two",
        "WorldBegin\nShape \"bilinearmesh\" \"point3 P\" [0 0 0  1 0 0  0 1 0  1 1 0  2 0 0  2 1 0] \"integer indices\" [0 1 2 3  1 4 3 5]\n",
    );
    assert!((mesh_area(only(&d)) - 2.0).abs() < 1e-6);
    let e = fail(
        "bilinear-bad",
        "WorldBegin\nShape \"bilinearmesh\" \"point3 P\" [0 0 0  1 0 0  0 1 0  1 1 1] \"integer indices\" [0 1 2]\n",
    );
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("scene.pbrt:2:62"), "{e}");
    let e = fail(
        "bilinear-n",
        "WorldBegin\nShape \"bilinearmesh\" \"point3 P\" [0 0 0  1 0 0  0 1 0  1 1 1] \"normal N\" [0 0 1]\n",
    );
    assert!(e.to_string().contains("scene.pbrt:2:62") && e.to_string().contains("\"N\""), "{e}");
}

#[test]
fn triangle_mesh_attributes_alpha_and_curves() {
    let (d, warnings) = load(
        "attributes",
        r#"WorldBegin
Texture "cutout" "float" "checkerboard" "float tex1" 0 "float tex2" 1
Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "point2 uv" [0 0 1 0 0 1]
  "vector3 S" [1 0 0 1 0 0 1 0 0] "integer faceIndices" [7] "float alpha" 0.25
Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "float alpha" 1
Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "texture alpha" "cutout"
Shape "loopsubdiv" "integer levels" 3 "point3 P" [0 0 0 1 0 0 0 1 0] "integer indices" [0 1 2]
Shape "curve" "point3 P" [0 0 0 1 0 0 1 1 0 0 1 0]
"#,
    );
    assert_eq!(d.shapes.len(), 4, "the curve is not a mesh");
    assert_eq!(d.curves.len(), 1);
    let sub = &d.shapes[3].mesh;
    assert_eq!(sub.indices.len(), 64, "3 levels of one triangle");
    assert!(sub.normals.as_ref().is_some_and(|n| n.len() == sub.positions.len()), "the limit surface's normals");
    // pbrt's (u, v) with v flipped.
    assert_eq!(
        d.shapes[0].mesh.uvs.as_deref(),
        Some(&[Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 0.0)][..])
    );
    // alpha below 1 is a mask around the two-sided material; 1 is opaque.
    let BsdfDesc::Mask { opacity, material } = &d.shapes[0].material.front else {
        panic!("{:?}", d.shapes[0].material)
    };
    assert_eq!(*opacity, Texture::value(0.25));
    assert!(material.back.is_some() && d.shapes[0].material.back.is_none());
    assert!(matches!(d.shapes[1].material.front, BsdfDesc::Diffuse { .. }));
    // A texture alpha is the mask's opacity, pbrt's stochastic alpha test.
    let BsdfDesc::Mask { opacity, .. } = &d.shapes[2].material.front else { panic!("{:?}", d.shapes[2].material) };
    assert!(matches!(opacity, Texture::Checkerboard(_)), "{opacity:?}");
    for (what, at) in [("\"S\"", "scene.pbrt:4:3"), ("faceIndices", "scene.pbrt:4:35")] {
        assert!(warnings.iter().any(|w| w.contains(what) && w.contains(at)), "{what}: {warnings:?}");
    }
    // A flat curve (the default type) renders as a round tube, which a warning says.
    assert!(
        warnings.iter().any(|w| w.contains("flat") && w.contains("scene.pbrt:8:7") && w.contains("round")),
        "{warnings:?}"
    );
    assert!(!warnings.iter().any(|w| w.contains("scene.pbrt:6:")), "loopsubdiv reads all it is given: {warnings:?}");
    // A closed loopsubdiv octahedron: 8·4² triangles at 2 levels, the normals on the side its
    // faces wind clockwise from, and the faces turned to them (pbrt-v4 makes the geometric
    // normal follow the shading one); a bad level count and a non-manifold mesh are errors.
    let octahedron = r#""point3 P" [1 0 0 -1 0 0 0 1 0 0 -1 0 0 0 1 0 0 -1] "integer indices" [0 2 4 2 1 4 1 3 4 3 0 4 2 0 5 1 2 5 3 1 5 0 3 5]"#;
    let (d, _) = load("loop", &format!("WorldBegin\nShape \"loopsubdiv\" \"integer levels\" 2 {octahedron}\n"));
    let m = only(&d);
    assert_eq!(m.indices.len(), 8 * 16);
    let normals = m.normals.as_ref().unwrap();
    for (i, t) in m.indices.iter().enumerate() {
        let [a, b, c] = m.triangle(i);
        let n = normals[t[0] as usize] + normals[t[1] as usize] + normals[t[2] as usize];
        assert!(n.dot(a) < 0.0 && (b - a).cross(c - a).dot(n) > 0.0, "triangle {i}");
    }
    let manifold_broken =
        r#"Shape "loopsubdiv" "point3 P" [0 0 0 1 0 0 0 1 0 1 1 1] "integer indices" [0 1 2 0 1 3 1 0 2]"#;
    for (body, needle) in [
        (format!(r#"Shape "loopsubdiv" "integer levels" 11 {octahedron}"#), r#""levels" must be a whole number"#),
        (manifold_broken.to_string(), "more than two"),
    ] {
        let e = fail("loop-bad", &format!("WorldBegin\n{body}\n"));
        assert!(e.to_string().contains(needle) && e.to_string().contains("scene.pbrt:2:"), "{e}");
    }
    // A PLY mesh's displacement is not applied, with a warning.
    let path = common::write_pbrt(
        "plymesh",
        "WorldBegin\nShape \"plymesh\" \"string filename\" \"tri.ply\" \"texture displacement\" \"bumps\" \"float edgelength\" 0.1\n",
    );
    let ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
               element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    std::fs::write(path.with_file_name("tri.ply"), ply).unwrap();
    let loaded = lightpath_scene::load_scene(&path, &[]).unwrap();
    assert_eq!(loaded.desc.shapes[0].mesh.triangle_count(), 1);
    for (what, at) in [("displacement", "scene.pbrt:2:45"), ("edgelength", "scene.pbrt:2:76")] {
        assert!(loaded.warnings.iter().any(|w| w.contains(what) && w.contains(at)), "{what}: {:?}", loaded.warnings);
    }
    let e = fail("faceindices", &format!("WorldBegin\n{TRIANGLE} \"integer faceIndices\" [1 2]\n"));
    assert!(e.to_string().contains("faceIndices") && e.to_string().contains("scene.pbrt:2:"), "{e}");
    let e = fail("shape", "WorldBegin\nShape \"nurbs\"\n");
    assert!(e.kind == ErrorKind::Unsupported && e.to_string().contains("bilinearmesh"), "{e}");
}

/// A pbrt triangle mesh without uv gets pbrt-v4's per-triangle corner uvs, (0, 0), (1, 0),
/// (1, 1) (v flipped into lightpath's convention like every pbrt uv): at barycentrics
/// (b₁, b₂) the hit's uv is (b₁ + b₂, 1 − b₂), and ∂p/∂u, ∂p/∂v are those of that map. With
/// uvs, the mesh's are used.
#[test]
fn meshes_without_uv_get_pbrt_corner_uvs() {
    let (d, _) = load(
        "corner-uv",
        r#"WorldBegin
Shape "trianglemesh" "point3 P" [0 0 0 2 0 0 2 2 0] "integer indices" [0 1 2]
Shape "trianglemesh" "point3 P" [4 0 0 6 0 0 6 2 0] "point2 uv" [0 0 1 0 0 1] "integer indices" [0 1 2]
"#,
    );
    assert_eq!(d.shapes[0].parameterization, Parameterization::CornerUv);
    assert_eq!(d.shapes[1].parameterization, Parameterization::Mesh);
    let scene = lightpath::scene::Scene::new(d).unwrap();
    let hit_at = |x: f32, y: f32| {
        let ray = lightpath::math::Ray::new(Vec3::new(x, y, 1.0), -Vec3::Z);
        scene.intersect(&ray, f32::INFINITY).expect("a hit")
    };
    // p = (1.5, 0.5): b₁ = 0.5 (toward (2, 0)), b₂ = 0.25 (toward (2, 2)).
    let h = hit_at(1.5, 0.5);
    assert!((h.uv - Vec2::new(0.75, 0.75)).length() < 1e-5, "uv {:?}", h.uv);
    // u = b₁ + b₂, v = 1 − b₂: p = p0 + (u + v − 1)(p1 − p0) + (1 − v)(p2 − p0).
    assert!(
        close(h.dpdu, Vec3::new(2.0, 0.0, 0.0)) && close(h.dpdv, Vec3::new(0.0, -2.0, 0.0)),
        "{:?} {:?}",
        h.dpdu,
        h.dpdv
    );
    // The mesh's own uvs: (0, 1), (1, 1), (0, 0) after the flip.
    let h = hit_at(5.5, 0.5);
    assert!((h.uv - Vec2::new(0.5 + 0.0, 1.0 - 0.25)).length() < 1e-5, "uv {:?}", h.uv);
}

/// Many whole spheres that do not emit are instances of one shared unit sphere (its flipped
/// twin under ReverseOrientation), each keeping its material, alpha and media; a few (up to
/// 16), and emitting ones, are meshes. Flattened, the instances are the meshes the few are.
#[test]
fn many_spheres_share_one_mesh() {
    let spheres = |n: usize| {
        let mut text =
            String::from("WorldBegin\nAttributeBegin\nAreaLightSource \"diffuse\"\nShape \"sphere\"\nAttributeEnd\n");
        for k in 0..n {
            let flip = if k == 3 { "ReverseOrientation\n" } else { "" };
            let alpha = if k == 5 { " \"float alpha\" 0.5" } else { "" };
            text += &format!(
                "AttributeBegin\nTranslate {k} 1 0\n{flip}Material \"diffuse\" \"rgb reflectance\" [0.{k:02} 0.5 0.5]\n\
                 Shape \"sphere\" \"float radius\" 0.25{alpha}\nAttributeEnd\n"
            );
        }
        load(&format!("spheres-{n}"), &text).0
    };
    let few = spheres(16);
    assert_eq!((few.shapes.len(), few.instances.len()), (17, 0), "16 spheres stay meshes");
    let many = spheres(17);
    assert_eq!((many.shapes.len(), many.instances.len()), (1, 17), "only the emitting sphere is a mesh");
    let groups: std::collections::BTreeSet<u32> = many.instances.iter().map(|i| i.group).collect();
    assert_eq!(groups.len(), 2, "one shared sphere, and its flipped twin");
    let flat = many.flattened();
    for (k, (a, b)) in flat.shapes[1..].iter().zip(&few.shapes[1..]).enumerate() {
        assert_eq!(a.mesh.positions, b.mesh.positions, "sphere {k}");
        assert_eq!(a.mesh.indices, b.mesh.indices, "sphere {k}: winding (ReverseOrientation)");
        assert_eq!((&a.material, &a.parameterization), (&b.material, &b.parameterization), "sphere {k}");
        let p = a.mesh.positions[0];
        assert!((p - Vec3::new(k as f32, 1.0, 0.0)).length() < 0.2501, "sphere {k} placed: {p}");
    }
    let flipped = &flat.shapes[4].mesh;
    let [a, b, c] = flipped.triangle(0);
    assert!((b - a).cross(c - a).dot(a - Vec3::new(3.0, 1.0, 0.0)) < 0.0, "ReverseOrientation points it in");
    assert!(matches!(flat.shapes[6].material.front, BsdfDesc::Mask { .. }), "alpha 0.5 is a mask");
}

/// An emitter with a texture alpha emits α·L where the texture says (pbrt's alpha test
/// masks rays and light samples alike, so α·L on average), and lets rays through as the mask.
#[test]
fn texture_alpha_on_an_area_light() {
    let (d, warnings) = load(
        "alpha-light",
        r#"WorldBegin
Texture "cutout" "float" "checkerboard" "float tex1" 0.25 "float tex2" 1
AreaLightSource "diffuse" "rgb L" [2 4 6]
Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "point2 uv" [0 0 1 0 0 1] "texture alpha" "cutout"
"#,
    );
    assert!(warnings.is_empty(), "{warnings:?}");
    let Some(Texture::Product(p)) = &d.shapes[0].emission else { panic!("{:?}", d.shapes[0].emission) };
    assert_eq!(p.a, Texture::Constant(lightpath::color::Rgb::new(2.0, 4.0, 6.0)));
    assert!(matches!(p.b, Texture::Checkerboard(_)));
    assert!(matches!(d.shapes[0].material.front, BsdfDesc::Mask { .. }));
    let e = fail("alpha-missing", "WorldBegin\nShape \"sphere\" \"texture alpha\" \"nothing\"\n");
    assert!(e.to_string().contains("no float texture named \"nothing\""), "{e}");
}
