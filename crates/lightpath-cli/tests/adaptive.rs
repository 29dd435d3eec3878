//! Adaptive sampling and time budgets (`lightpath::render::render_progressive`), on the
//! environment-map reference scene, whose noise is very uneven: a noiseless sky, a glass sphere
//! and its caustic under a small bright sun, a rough copper sphere. Skipped where `shared/` is
//! absent.

mod common;

use common::*;
use lightpath::film::{Film, Image};
use lightpath::render::{render_progressive, Allocation, Schedule, Stop};
use lightpath::scene::{Scene, SceneDesc};
use lightpath::stats::{z_test, z_test_with_counts};
use std::sync::atomic::AtomicBool;

fn progressive(scene: &Scene, schedule: &Schedule) -> lightpath::render::Progressive {
    render_progressive(scene, schedule, &|| {}, &AtomicBool::new(false), &mut |_| {}).expect("not cancelled")
}

/// The largest relative standard error over pixels that a film's sample counts give, measured
/// with the reference's per-sample variance (independent of the render's own samples, which
/// adaptive sampling looked at to decide): per pixel, the mean over channels of
/// √(var_ref / n) / max(ref, 10⁻³), the quantity `--noise-threshold` bounds.
fn max_relative_std_error(counts: &[u32], reference: &Image, ref_var: &Image) -> f64 {
    let pixel = |i: usize| {
        (0..3)
            .map(|c| {
                let (m, v) = (reference.data[i][c] as f64, ref_var.data[i][c] as f64);
                (v / counts[i] as f64).sqrt() / m.abs().max(1e-3)
            })
            .sum::<f64>()
            / 3.0
    };
    (0..counts.len()).map(pixel).fold(0.0, f64::max)
}

/// The environment-map reference scene, its mean and its per-sample variance; `None`, with a
/// message naming `test`, where `shared/` is absent.
fn envmap_reference(test: &str) -> Option<(SceneDesc, Image, Image)> {
    let Some(shared) = shared_dir() else {
        eprintln!("skipping {test}: ../shared/references not found");
        return None;
    };
    let dir = shared.join("references/envmap");
    let (reference, ref_var) = (read_exr_rgb(&dir.join("ref.exr")), read_exr_rgb(&dir.join("ref_var.exr")));
    Some((load(&dir.join("scene.xml"), &[]), reference, ref_var))
}

fn counts(film: &Film) -> Vec<u32> {
    film.pixels.iter().map(|p| p.count).collect()
}

/// At the same total number of samples, adaptive sampling leaves a lower maximum per-pixel
/// relative error than uniform sampling (by more than a third, asserted on the exact error the
/// reference's variance gives each pixel's count), and its image passes the reference z-test
/// with each pixel's own count: stopping a tile early does not bias what it kept.
#[test]
fn adaptive_sampling_lowers_the_worst_error_and_stays_unbiased() {
    let Some((mut desc, reference, ref_var)) = envmap_reference("the adaptive sampling test") else { return };
    desc.sampler.spp = 512;
    desc.sampler.seed = 21;
    let scene = Scene::new(desc.clone()).unwrap();
    let schedule = Schedule {
        spp: 512,
        first_pass: 16,
        noise_threshold: Some(0.2),
        min_spp: 16,
        time_budget: None,
        sample_budget: None,
        allocation: Allocation::Uniform,
    };
    let adaptive = progressive(&scene, &schedule);
    let adaptive_counts = counts(&adaptive.film);
    let total: u64 = adaptive_counts.iter().map(|&n| n as u64).sum();
    let (min, max) = (adaptive_counts.iter().min().unwrap(), adaptive_counts.iter().max().unwrap());
    assert_eq!(adaptive.stats.samples, total);

    // Uniform sampling with at least as many samples in all.
    let uniform_spp = total.div_ceil(adaptive_counts.len() as u64) as u32;
    desc.sampler.spp = uniform_spp;
    let (uniform, _) = render_desc(desc);
    let uniform_counts = counts(&uniform);
    let worst_adaptive = max_relative_std_error(&adaptive_counts, &reference, &ref_var);
    let worst_uniform = max_relative_std_error(&uniform_counts, &reference, &ref_var);
    eprintln!(
        "adaptive: {} passes, {min}..{max} spp, mean {:.1}, worst relative error {worst_adaptive:.4}; \
         uniform {uniform_spp} spp: {worst_uniform:.4}",
        adaptive.passes,
        total as f64 / adaptive_counts.len() as f64
    );
    assert!(min < max, "adaptive sampling spent samples evenly");
    assert!(worst_adaptive < 0.67 * worst_uniform, "adaptive {worst_adaptive} vs uniform {worst_uniform}");

    let z = z_test_with_counts(&adaptive.film.develop(), &reference, &ref_var, &adaptive_counts);
    assert!(z.passed(), "adaptive image against the reference: {z:?}");
    let z = z_test(&uniform.develop(), &reference, &ref_var, uniform_spp);
    assert!(z.passed(), "uniform image against the reference: {z:?}");
}

/// The z-test with per-pixel counts has the power to see the bias of a per-pixel stopping rule
/// with no tile pooling and no minimum: a pixel stopped after its first samples, when they
/// happen to agree, mis-estimates the rare paths it has not yet seen, and a relative-error rule
/// stops most readily where the early estimate is high. The threshold is 0.1: the pixels that
/// keep going then reach many samples, against which the early stoppers' bias stands out (the
/// image means move by 4–5σ). At 0.2 they moved by 2–3σ, too close to the test's limit to be
/// a reliable demonstration; lowering the environment's light-sample variance (MIS
/// compensation) took that rule's bias below it.
#[test]
fn a_per_pixel_stopping_rule_without_minimum_is_caught_as_biased() {
    let Some((mut desc, reference, ref_var)) = envmap_reference("the stopping-rule bias test") else { return };
    desc.sampler.spp = 256;
    let scene = Scene::new(desc).unwrap();
    // Per pixel: keep sampling while the relative standard error is at least 0.1, from 2 spp.
    let mut film = Film::new(scene.film.width, scene.film.height);
    let (w, h) = (scene.film.width, scene.film.height);
    let mut done = 0;
    let mut active: Vec<bool> = vec![true; (w * h) as usize];
    for end in [2u32, 4, 8, 16, 32, 64, 128, 256] {
        let mut pass = Film::new(w, h);
        lightpath::render::render_samples(&scene, &mut pass, done..end, &|| {}, &AtomicBool::new(false)).unwrap();
        for (i, (p, q)) in film.pixels.iter_mut().zip(&pass.pixels).enumerate() {
            if active[i] {
                for c in 0..3 {
                    p.sum[c] += q.sum[c];
                    p.sum_sq[c] += q.sum_sq[c];
                }
                p.count += q.count;
                active[i] = p.relative_std_error() >= 0.1;
            }
        }
        done = end;
    }
    let z = z_test_with_counts(&film.develop(), &reference, &ref_var, &counts(&film));
    assert!(!z.passed(), "a per-pixel rule from 2 spp passed: {z:?}");
}

/// A time budget ends the render on a pass boundary (passes are shortened to what the time
/// left affords at the last pass's speed; the unit test `the_time_budget_shortens_and_ends_passes`
/// checks that rule exactly), and the pixels all have the same count. How close the end is to
/// the budget depends on the speed staying steady, which a loaded test machine does not
/// promise, so here only a gross overrun fails (ignoring the budget would render 2²⁰ spp,
/// hours).
#[test]
fn a_time_budget_stops_the_render() {
    let mut desc = lightpath::scene::cornell_box();
    (desc.film.width, desc.film.height) = (32, 32);
    desc.sampler.spp = 1 << 20;
    let scene = Scene::new(desc).unwrap();
    let budget = 0.5;
    let schedule = Schedule {
        spp: 1 << 20,
        first_pass: 1,
        noise_threshold: None,
        min_spp: 1,
        time_budget: Some(budget),
        sample_budget: None,
        allocation: Allocation::Uniform,
    };
    let r = progressive(&scene, &schedule);
    assert_eq!(r.stop, Stop::TimeBudget);
    assert!(r.seconds < 4.0 * budget, "{} s for a {budget} s budget", r.seconds);
    let n = r.film.pixels[0].count;
    assert!(n > 16 && r.film.pixels.iter().all(|p| p.count == n), "{n} spp");
}

/// Adaptive passes are the same samples as a plain render: with a threshold no tile reaches,
/// the film is bit-identical to one render of the same spp.
#[test]
fn passes_are_bit_identical_to_one_render() {
    let mut desc = lightpath::scene::cornell_box();
    (desc.film.width, desc.film.height, desc.sampler.spp) = (24, 20, 64);
    let scene = Scene::new(desc.clone()).unwrap();
    let schedule = Schedule {
        spp: 64,
        first_pass: 4,
        noise_threshold: Some(1e-9),
        min_spp: 4,
        time_budget: None,
        sample_budget: None,
        allocation: Allocation::Uniform,
    };
    let r = progressive(&scene, &schedule);
    assert_eq!((r.stop, r.passes), (Stop::SampleLimit, 5));
    let (plain, _) = render_desc(desc);
    for (a, b) in r.film.pixels.iter().zip(&plain.pixels) {
        assert_eq!((a.sum, a.sum_sq, a.count), (b.sum, b.sum_sq, b.count));
    }
}

/// The relative MSE that per-pixel sample `counts` leave, computed from the reference's
/// per-sample variance (the expectation over renders, independent of the samples that decided
/// the counts): the mean over pixel-channels of var / (n · (ref² + ε)).
fn expected_rel_mse(counts: &[u32], reference: &Image, ref_var: &Image) -> f64 {
    let eps = lightpath::metrics::REL_MSE_EPSILON;
    let sum: f64 = (0..counts.len())
        .flat_map(|i| (0..3).map(move |c| (i, c)))
        .map(|(i, c)| {
            let (m, v) = (reference.data[i][c] as f64, ref_var.data[i][c] as f64);
            v / (counts[i] as f64 * (m * m + eps))
        })
        .sum();
    sum / (3 * counts.len()) as f64
}

/// Error-driven allocation (what `--time` and `--mean-spp` do by default): for the same total
/// samples, the counts it chose leave a relative MSE well below uniform sampling's (asserted on
/// the expectation the reference's variance gives those counts, so not on one render's noise),
/// and its image passes the reference z-test with each pixel's own count.
#[test]
fn error_driven_allocation_lowers_the_relative_mse_and_stays_unbiased() {
    let Some((mut desc, reference, ref_var)) = envmap_reference("the error-driven allocation test") else { return };
    desc.sampler.spp = 1024;
    desc.sampler.seed = 5;
    let scene = Scene::new(desc).unwrap();
    let pixels = (scene.film.width * scene.film.height) as u64;
    let budget = 64 * pixels;
    let schedule = Schedule {
        spp: 1024,
        first_pass: 1,
        noise_threshold: None,
        min_spp: 16,
        time_budget: None,
        sample_budget: Some(budget),
        allocation: Allocation::RelMse,
    };
    let r = progressive(&scene, &schedule);
    let counts = counts(&r.film);
    let total: u64 = counts.iter().map(|&n| n as u64).sum();
    assert_eq!(r.stop, Stop::SampleBudget);
    assert!(total <= budget && total as f64 >= 0.95 * budget as f64, "{total} samples for a budget of {budget}");
    let uniform = vec![(total / pixels) as u32; counts.len()];
    let (allocated, even) =
        (expected_rel_mse(&counts, &reference, &ref_var), expected_rel_mse(&uniform, &reference, &ref_var));
    let (min, max) = (counts.iter().min().unwrap(), counts.iter().max().unwrap());
    eprintln!(
        "allocation: {} passes, {min}..{max} spp, expected relMSE {allocated:.3e} against uniform {even:.3e} ({:.2}x)",
        r.passes,
        allocated / even
    );
    assert!(allocated < 0.7 * even, "allocated {allocated} vs uniform {even}");
    let z = z_test_with_counts(&r.film.develop(), &reference, &ref_var, &counts);
    assert!(z.passed(), "allocated image against the reference: {z:?}");
}
