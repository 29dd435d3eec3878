//! Agreement with independent references: Mitsuba 3's renders of the same scene files
//! (`shared/references/`, compared by the z-tests its README defines), and the analytic
//! answer of the closed furnace. Skipped, with a message, where `shared/` is absent.

mod common;

use common::*;
use lightpath::scene::{LightSampler, SamplerKind};
use lightpath::stats::z_test;

/// Renders `shared/references/<case>/scene.xml` at its own resolution with `spp` samples and
/// `seed`, and asserts agreement with Mitsuba 3's mean and per-sample variance by the
/// per-pixel criterion and the tile/image-mean tests of the references' README.
fn assert_matches_reference(case: &str, spp: u32, seed: u64) {
    assert_matches_reference_with(case, None, spp, seed)
}

/// [`assert_matches_reference`] with `sampler` in place of the file's (the independent one).
/// The reference's per-sample variance is that of independent samples; the stratified and
/// Sobol' samplers' errors are smaller, so for them the z-tests are conservative tests of
/// bias.
fn assert_matches_reference_with(case: &str, sampler: Option<SamplerKind>, spp: u32, seed: u64) {
    assert_matches_reference_by(case, sampler, None, spp, seed)
}

/// [`assert_matches_reference_with`] with lights picked by `light_sampler` in place of
/// Mitsuba's uniform rule. The BVH's variance is no larger than uniform selection's on these
/// scenes, so the reference's variance keeps the z-tests conservative.
fn assert_matches_reference_by(
    case: &str,
    sampler: Option<SamplerKind>,
    light_sampler: Option<LightSampler>,
    spp: u32,
    seed: u64,
) {
    let Some(shared) = shared_dir() else {
        eprintln!("skipping the {case} reference test: ../shared/references not found");
        return;
    };
    let dir = shared.join("references").join(case);
    let mut desc = load(&dir.join("scene.xml"), &[("spp", &spp.to_string())]);
    desc.sampler.seed = seed;
    if let Some(kind) = sampler {
        desc.sampler.kind = kind;
    }
    if let Some(rule) = light_sampler {
        desc.integrator.light_sampler = rule;
    }
    let (film, stats) = render_desc(desc);
    assert_eq!(stats.nan_samples, 0);
    let (reference, ref_var) = (read_exr_rgb(&dir.join("ref.exr")), read_exr_rgb(&dir.join("ref_var.exr")));
    assert_eq!((reference.width, reference.height), (film.width, film.height));
    let z = z_test(&film.develop(), &reference, &ref_var, spp);
    assert!(z.passed(), "{case}, {sampler:?}, {light_sampler:?}: {z:?}");
}

/// The Cornell box scene file, rendered at its own resolution, agrees with Mitsuba 3's mean
/// and per-sample variance by Mitsuba's per-pixel criterion and the tile/image-mean tests.
#[test]
fn cornell_matches_mitsuba() {
    assert_matches_reference("cornell", 256, 7);
}

/// The other samplers agree with Mitsuba's references too (none biases the estimate; one
/// correlating two decisions would): stratified and sobol on the Cornell box at 32 spp, and
/// the default, zsobol, on Veach's MIS scene (on the Cornell box it renders
/// `embedded_cornell_matches_mitsuba`).
#[test]
fn other_samplers_match_mitsuba() {
    for kind in [SamplerKind::Stratified { jitter: true }, SamplerKind::Sobol] {
        assert_matches_reference_with("cornell", Some(kind), 32, 7);
    }
    assert_matches_reference_with("veach_mis", Some(SamplerKind::ZSobol), 64, 11);
}

/// Veach's MIS scene: four GGX `roughconductor` plates (α 0.005 to 0.1) lit by four sphere
/// lights of very different sizes, against Mitsuba's reference.
#[test]
fn veach_mis_matches_mitsuba() {
    assert_matches_reference("veach_mis", 64, 11);
}

/// The light BVH agrees with Mitsuba's references where it has lights to choose among: the
/// four sphere lights (their triangles) of Veach's scene, and the environment-map scene,
/// whose sky is its one light: a light at infinity, which the BVH holds beside its tree.
#[test]
fn light_bvh_matches_mitsuba() {
    assert_matches_reference_by("veach_mis", None, Some(LightSampler::Bvh), 64, 12);
    assert_matches_reference_by("envmap", None, Some(LightSampler::Bvh), 128, 6);
}

/// Environment-map importance sampling, a rough copper sphere, a glass sphere and diffuse
/// surfaces under a procedural sky with a bright sun agree with Mitsuba 3's reference.
#[test]
fn envmap_matches_mitsuba() {
    assert_matches_reference("envmap", 128, 5);
}

/// Eight spheres, one BSDF each (rough and smooth conductors and dielectrics, plastic, rough
/// plastic, principled), on a checkerboard floor under an HDRI and a small area light.
#[test]
fn material_spheres_matches_mitsuba() {
    assert_matches_reference("material_spheres", 256, 13);
}

/// Bitmap and checkerboard textures, a normal-mapped rough silver sphere (its silhouette
/// depends on Mitsuba's flipped normals, its terminator on the shadowing term), a spot and a
/// point light under an EXR sky. 512 spp: at 256 a single rare bright floor path (one pixel
/// at z ≈ 4.7) failed a tile in 2 of 9 seeds; at 512, 5 of 5 seeds passed.
#[test]
fn textures_matches_mitsuba() {
    assert_matches_reference("textures", 512, 17);
}

/// The built-in Cornell box is the same scene as the reference file: it passes the same test
/// (with its own default sampler, zsobol).
#[test]
fn embedded_cornell_matches_mitsuba() {
    let Some(shared) = shared_dir() else {
        eprintln!("skipping embedded_cornell_matches_mitsuba: ../shared/references not found");
        return;
    };
    let dir = shared.join("references/cornell");
    let spp = 128;
    let mut desc = lightpath::scene::cornell_box();
    desc.sampler.spp = spp;
    desc.sampler.seed = 3;
    let (film, _) = render_desc(desc);
    let (reference, ref_var) = (read_exr_rgb(&dir.join("ref.exr")), read_exr_rgb(&dir.join("ref_var.exr")));
    let z = z_test(&film.develop(), &reference, &ref_var, spp);
    assert!(z.passed(), "{z:?}");
}

/// A depth cut the reference did not make must be caught: the test has the power to fail.
#[test]
fn cornell_test_detects_truncated_paths() {
    let Some(shared) = shared_dir() else {
        eprintln!("skipping cornell_test_detects_truncated_paths: ../shared/references not found");
        return;
    };
    let dir = shared.join("references/cornell");
    let spp = 128;
    let mut desc = load(&dir.join("scene.xml"), &[]);
    desc.sampler.spp = spp;
    desc.integrator.max_depth = Some(4);
    let (film, _) = render_desc(desc);
    let (reference, ref_var) = (read_exr_rgb(&dir.join("ref.exr")), read_exr_rgb(&dir.join("ref_var.exr")));
    assert!(!z_test(&film.develop(), &reference, &ref_var, spp).passed());
}

/// Inside a closed sphere with albedo 0.5 emitting 0.5, every pixel is 0.5/(1 − 0.5) = 1.
/// Every pixel estimates the same integral, so each is tested against the pooled standard
/// error at a Šidák-corrected level (4.9σ for 32×32×3), and the image mean within 4σ. With
/// the file's independent sampler at 256 spp, and with each other sampler at 64: roulette and
/// long paths draw many dimensions, and every one of them must be uniform and independent of
/// the others.
#[test]
fn furnace_inside_is_one() {
    let Some(shared) = shared_dir() else {
        eprintln!("skipping furnace_inside_is_one: ../shared/references not found");
        return;
    };
    let file = shared.join("references/furnace_inside/scene.xml");
    for kind in SAMPLERS {
        let spp = if kind == SamplerKind::Independent { "256" } else { "64" };
        let mut desc = load(&file, &[("spp", spp), ("resx", "32"), ("resy", "32")]);
        assert_eq!(desc.sampler.kind, SamplerKind::Independent, "the file's sampler");
        desc.sampler.kind = kind;
        let (film, _) = render_desc(desc);
        assert_pixels_equal(&film, |_| 1.0, StdError::Pooled);
    }
}
