//! The command line end to end: outputs and statistics, and bad input giving a one-line
//! `error: …` naming the file and line, a non-zero exit, and an existing output untouched.

use std::path::Path;
use std::process::{Command, Output};

fn lightpath(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lightpath")).current_dir(dir).args(args).output().expect("run lightpath")
}

#[test]
fn renders_every_format_and_writes_stats() {
    let dir = tempfile::tempdir().unwrap();
    let out = lightpath(
        dir.path(),
        &[
            "render",
            "--spp",
            "2",
            "--width",
            "24",
            "--height",
            "16",
            "--threads",
            "2",
            "-o",
            "a.png",
            "-o",
            "a.exr",
            "-o",
            "a.hdr",
            "--variance",
            "--stats-json",
            "s.json",
            "--quiet",
        ],
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for f in ["a.png", "a.exr", "a.hdr"] {
        assert!(std::fs::metadata(dir.path().join(f)).unwrap().len() > 0, "{f}");
    }
    let png = image::open(dir.path().join("a.png")).unwrap();
    assert_eq!((png.width(), png.height()), (24, 16));
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("s.json")).unwrap()).unwrap();
    for key in ["spp", "width", "height", "seconds", "samples_per_second", "rays_traced", "nan_samples", "threads"] {
        assert!(stats.get(key).is_some(), "stats lack {key}: {stats}");
    }
    assert_eq!(stats["spp"], 2);
    assert_eq!(stats["width"], 24);
    assert_eq!(stats["threads"], 2);
    assert_eq!(stats["nan_samples"], 0);
    assert!(stats["rays_traced"].as_u64().unwrap() >= 24 * 16 * 2);
    // No temporary files are left behind.
    let names: Vec<String> =
        std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");
}

#[test]
fn default_render_writes_cornell_png_and_exr() {
    let dir = tempfile::tempdir().unwrap();
    let out = lightpath(dir.path(), &["render", "--spp", "1", "--width", "8", "--height", "8", "--quiet"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(dir.path().join("cornell.png").is_file() && dir.path().join("cornell.exr").is_file());
}

/// `--sampler` picks the sampler, the built-in scene's default is zsobol, and the statistics
/// name it; a count the Sobol' samplers cannot make a net of is warned about; an unknown
/// name is refused.
#[test]
fn sampler_flag_overrides_the_default() {
    let dir = tempfile::tempdir().unwrap();
    let render = |extra: &[&str]| {
        let mut args =
            vec!["render", "--width", "8", "--height", "8", "-o", "a.exr", "--stats-json", "s.json", "--quiet"];
        args.extend_from_slice(extra);
        let out = lightpath(dir.path(), &args);
        let stats: Option<serde_json::Value> =
            std::fs::read_to_string(dir.path().join("s.json")).ok().map(|s| serde_json::from_str(&s).unwrap());
        let _ = std::fs::remove_file(dir.path().join("s.json"));
        (out, stats)
    };
    let (out, stats) = render(&["--spp", "2"]);
    assert!(out.status.success() && out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(stats.unwrap()["sampler"], "zsobol");
    for name in ["independent", "stratified", "sobol", "zsobol"] {
        let (out, stats) = render(&["--spp", "2", "--sampler", name]);
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        assert_eq!(stats.unwrap()["sampler"], name);
    }
    let (out, _) = render(&["--spp", "3", "--sampler", "sobol"]);
    assert!(out.status.success() && String::from_utf8_lossy(&out.stderr).contains("power of two"));
    let (out, stats) = render(&["--spp", "2", "--sampler", "halton"]);
    assert!(!out.status.success() && stats.is_none());
    assert!(String::from_utf8_lossy(&out.stderr).contains("halton"), "{}", String::from_utf8_lossy(&out.stderr));
}

/// Runs a failing render of `scene` into an existing output, and returns the error line.
fn failing_render(scene_name: &str, scene: &str, extra: &[(&str, &str)]) -> String {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(scene_name), scene).unwrap();
    for (name, content) in extra {
        std::fs::write(dir.path().join(name), content).unwrap();
    }
    std::fs::write(dir.path().join("keep.png"), b"an earlier render").unwrap();
    let out = lightpath(dir.path(), &["render", scene_name, "--out", "keep.png", "--quiet"]);
    assert!(!out.status.success());
    assert_eq!(std::fs::read(dir.path().join("keep.png")).unwrap(), b"an earlier render", "output was touched");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "expected one line: {stderr}");
    assert!(lines[0].starts_with("error: "), "{stderr}");
    lines[0].to_string()
}

const HEAD: &str = r#"<scene version="3.0.0">
<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>
"#;

#[test]
fn malformed_xml_names_file_and_line() {
    let e = failing_render(
        "bad.xml",
        &format!("{HEAD}<shape type=\"obj\">\n<string name=\"filename\" value=\"x.obj\"\n</scene>"),
        &[],
    );
    assert!(e.contains("bad.xml:"), "{e}");
}

#[test]
fn unknown_plugin_is_named_with_its_line() {
    let e = failing_render("u.xml", &format!("{HEAD}<bsdf type=\"velvet\"/>\n</scene>"), &[]);
    assert!(e.contains("u.xml:3") && e.contains("velvet") && e.contains("diffuse"), "{e}");
}

#[test]
fn missing_mesh_file_is_named() {
    let e = failing_render(
        "m.xml",
        &format!("{HEAD}<shape type=\"obj\"><string name=\"filename\" value=\"nowhere.obj\"/></shape>\n</scene>"),
        &[],
    );
    assert!(e.contains("nowhere.obj"), "{e}");
}

#[test]
fn nan_vertex_is_rejected_with_its_line() {
    let obj = "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n";
    let e = failing_render(
        "n.xml",
        &format!("{HEAD}<shape type=\"obj\"><string name=\"filename\" value=\"tri.obj\"/></shape>\n</scene>"),
        &[("tri.obj", obj)],
    );
    assert!(e.contains("tri.obj") && e.contains('3'), "{e}");
}

/// `info` counts instances apart from the shapes, and names two-sided area lights.
#[test]
fn info_counts_instances() {
    let dir = tempfile::tempdir().unwrap();
    let scene = r#"LookAt 0 0 8  0 0 0  0 1 0
Camera "perspective"
WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "bool twosided" true
  Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0]
AttributeEnd
ObjectBegin "pair"
  Shape "disk"
  Shape "sphere" "float radius" 0.5
ObjectEnd
ObjectInstance "pair"
Translate 3 0 0
ObjectInstance "pair"
"#;
    std::fs::write(dir.path().join("s.pbrt"), scene).unwrap();
    let out = lightpath(dir.path(), &["info", "s.pbrt"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    for line in [
        "shapes:     1\n",
        "instances:  2 of 1 shape group (2 shapes, each stored once)",
        "lights:     1 two-sided area",
    ] {
        assert!(text.contains(line), "missing {line:?} in:\n{text}");
    }
    let triangles = text.lines().find(|l| l.starts_with("triangles:")).unwrap().to_string();
    // Flattened: the same triangles, as world-space copies.
    let out = lightpath(dir.path(), &["info", "s.pbrt", "--flatten-instances"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("shapes:     5\n") && !text.contains("instances:"), "{text}");
    assert!(text.contains(&triangles), "{text}");
}

/// `info` lists a glTF file's material variants, `render --variant` takes one of them, and an
/// unknown one is an error that names the file's.
#[test]
fn gltf_material_variants_on_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let gltf = r#"{"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "extensionsUsed": ["KHR_materials_variants"],
        "extensions": {"KHR_materials_variants": {"variants": [{"name": "red"}, {"name": "blue"}]}},
        "materials": [{}, {"pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 1]}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0,
            "extensions": {"KHR_materials_variants": {"mappings": [{"material": 1, "variants": [0]}]}}}]}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
            "min": [0, 0, 0], "max": [1, 1, 0]}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}],
        "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]}"#;
    std::fs::write(dir.path().join("v.gltf"), gltf).unwrap();
    let out = lightpath(dir.path(), &["info", "v.gltf"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("variants:   red, blue (--variant NAME)"), "{text}");
    let out = lightpath(dir.path(), &["info", "v.gltf", "--variant", "red"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = lightpath(dir.path(), &["info", "v.gltf", "--variant", "green"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("v.gltf") && err.contains("red, blue"), "{err}");
}

/// `info` counts a scene's distinct media, the shapes bounding them and the camera's, and
/// names the grids of heterogeneous ones.
#[test]
fn info_counts_media() {
    let dir = tempfile::tempdir().unwrap();
    let scene = r#"MakeNamedMedium "fog" "string type" "homogeneous"
MakeNamedMedium "ink" "string type" "homogeneous" "rgb sigma_s" [0 0 0]
MakeNamedMedium "smoke" "string type" "uniformgrid" "integer nx" 2 "float density" [0 1] "rgb sigma_s" [0 0 0]
MediumInterface "" "fog"
Camera "perspective"
WorldBegin
LightSource "point"
MediumInterface "ink" "fog"
Shape "sphere"
Translate 3 0 0
Shape "sphere"
MediumInterface "smoke" ""
Shape "sphere"
"#;
    std::fs::write(dir.path().join("s.pbrt"), scene).unwrap();
    let out = lightpath(dir.path(), &["info", "s.pbrt"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    let line = "media:      2 homogeneous and 1 heterogeneous [density grid 2×1×1] (1 scattering), bounded by 3 shapes, the camera in one";
    assert!(
        text.contains(line),
        "missing {line:?} in:
{text}"
    );
}

/// Spheres that share one mesh as instances keep their own materials and media in `info`.
#[test]
fn info_counts_the_surfaces_of_shared_spheres() {
    let dir = tempfile::tempdir().unwrap();
    let mut scene =
        String::from("MakeNamedMedium \"ink\" \"string type\" \"homogeneous\"\nWorldBegin\nLightSource \"point\"\n");
    for k in 0..17 {
        let (material, medium) = match k {
            0 => ("Material \"conductor\"", ""),
            1 => ("Material \"diffuse\"", "MediumInterface \"ink\" \"\"\n"),
            _ => ("Material \"diffuse\"", ""),
        };
        scene += &format!("AttributeBegin\nTranslate {k} 0 0\n{material}\n{medium}Shape \"sphere\" \"float radius\" 0.3\nAttributeEnd\n");
    }
    std::fs::write(dir.path().join("s.pbrt"), scene).unwrap();
    let out = lightpath(dir.path(), &["info", "s.pbrt"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    for line in [
        "instances:  17 of 1 shape group",
        "materials:  1 two-sided conductor, 16 two-sided diffuse",
        "bounded by 1 shape",
    ] {
        assert!(text.contains(line), "missing {line:?} in:\n{text}");
    }
}

#[test]
fn unknown_output_format_fails_before_rendering() {
    let dir = tempfile::tempdir().unwrap();
    let out = lightpath(dir.path(), &["render", "--out", "x.bmp", "--quiet"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("x.bmp"));
}

#[test]
fn info_describes_the_scene_and_env_adds_an_environment() {
    let dir = tempfile::tempdir().unwrap();
    let out = lightpath(dir.path(), &["info"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    for line in
        ["triangles:  32", "lights:     1 area", "materials:  4 two-sided diffuse", "bounds:     [0, 0, 0] to [556"]
    {
        assert!(text.contains(line), "missing {line:?} in:\n{text}");
    }
    // An environment map made by lightpath itself (any EXR will do), added with --env.
    let out =
        lightpath(dir.path(), &["render", "--spp", "1", "--width", "8", "--height", "6", "-o", "env.exr", "--quiet"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = lightpath(dir.path(), &["info", "--env", "env.exr", "--env-scale", "2"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("1 envmap"));
    let out = lightpath(
        dir.path(),
        &["render", "--env", "env.exr", "--spp", "1", "--width", "8", "--height", "8", "-o", "a.exr", "--quiet"],
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // Bad uses: a missing map, a negative scale, --camera without a glTF scene.
    for (args, expect) in [
        (&["info", "--env", "absent.exr"][..], "absent.exr"),
        (&["info", "--env", "env.exr", "--env-scale=-1"][..], "--env-scale"),
        (&["info", "--camera", "1"][..], "--camera"),
    ] {
        let out = lightpath(dir.path(), args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains(expect), "{args:?}: {err}");
    }
}

/// Output to a pipe whose reader has gone (`lightpath info … | head -1`) ends the program
/// quietly, as for any Unix tool, not with a panic about failing to print.
#[cfg(unix)]
#[test]
fn a_closed_stdout_is_no_panic() {
    use std::os::unix::process::ExitStatusExt;
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_lightpath"))
        .args(["info"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run lightpath");
    drop(child.stdout.take()); // the reader goes before the built-in scene is even built
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    // Killed by SIGPIPE (13 on Linux and the BSDs), or done before the reader went.
    assert!(out.status.success() || out.status.signal() == Some(13), "{:?}", out.status);
}
