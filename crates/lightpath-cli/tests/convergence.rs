//! Convergence against Mitsuba 3's Cornell box reference (`shared/references/cornell`, 128²):
//! the independent sampler's relMSE falls as 1/spp (a log-log slope of −1 ± 0.1), and ZSobol
//! reaches a lower relMSE than independent at equal spp. Both are asserted on measured values
//! with their uncertainty, estimated from independent seeds. Skipped where `shared/` is absent.

mod common;

use common::*;
use lightpath::film::Image;
use lightpath::scene::{SamplerKind, SceneDesc};
use std::path::Path;

/// Samples in the reference (its `ref.json`): its own noise, ref_var / N, is subtracted.
const REFERENCE_SPP: f64 = 32768.0;

/// relMSE's ε, which keeps dark pixels from dominating the mean.
const EPSILON: f64 = 1e-2;

/// Independent renders per configuration: each gives one slope (or relMSE), and their spread
/// the uncertainty of the mean.
const SEEDS: u64 = 6;

struct Reference {
    desc: SceneDesc,
    mean: Image,
    var: Image,
}

impl Reference {
    fn load(dir: &Path) -> Reference {
        let (mean, var) = (read_exr_rgb(&dir.join("ref.exr")), read_exr_rgb(&dir.join("ref_var.exr")));
        Reference { desc: load(&dir.join("scene.xml"), &[]), mean, var }
    }

    /// The image's relMSE, mean over pixel-channels of (x − ref)² / (ref² + ε), less the
    /// reference's own expected contribution var_ref / N_ref: an unbiased estimate of the
    /// render's relMSE against the exact image.
    fn rel_mse(&self, kind: SamplerKind, spp: u32, seed: u64) -> f64 {
        let mut desc = self.desc.clone();
        (desc.sampler.kind, desc.sampler.spp, desc.sampler.seed) = (kind, spp, seed);
        let img = render_desc(desc).0.develop();
        let terms = img.data.iter().zip(&self.mean.data).zip(&self.var.data).flat_map(|((x, r), v)| {
            (0..3).map(move |c| {
                let (x, r, v) = (x[c] as f64, r[c] as f64, v[c] as f64);
                ((x - r).powi(2) - v / REFERENCE_SPP) / (r * r + EPSILON)
            })
        });
        terms.sum::<f64>() / (3 * img.data.len()) as f64
    }
}

/// Mean and standard error of the mean.
fn mean_and_error(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

/// Least-squares slope of y against x.
fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

/// For each seed, the independent sampler's relMSE at 1, 2, 4 and 8 spp is fitted by a line in
/// log-log; the mean slope must be −1 within 0.1. The slopes' standard error (about 0.01; the
/// test prints it) must be below 0.025, so that a sampler whose error fell as spp^−0.8 would
/// fail by more than 4σ: the test has power. ZSobol's relMSE at 8 spp must then be below
/// independent's by more than 4 standard errors of the difference.
#[test]
fn independent_converges_as_one_over_spp_and_zsobol_beats_it() {
    let Some(shared) = shared_dir() else {
        eprintln!("skipping the convergence test: ../shared/references not found");
        return;
    };
    let reference = Reference::load(&shared.join("references/cornell"));
    let levels = [1u32, 2, 4, 8];
    let log_spp: Vec<f64> = levels.iter().map(|&n| (n as f64).ln()).collect();
    let mut slopes = Vec::new();
    let mut independent_at_8 = Vec::new();
    for seed in 0..SEEDS {
        let rel: Vec<f64> =
            levels.iter().map(|&n| reference.rel_mse(SamplerKind::Independent, n, 100 + seed)).collect();
        let log_rel: Vec<f64> = rel.iter().map(|r| r.ln()).collect();
        slopes.push(slope(&log_spp, &log_rel));
        independent_at_8.push(rel[3]);
    }
    let (s, s_err) = mean_and_error(&slopes);
    eprintln!("independent: log-log slope {s:.4} ± {s_err:.4} (slopes {slopes:.4?})");
    assert!(s_err < 0.025, "slope uncertainty {s_err} too large for the test to have power");
    assert!((s + 1.0).abs() < 0.1, "relMSE ∝ spp^{s:.3} ± {s_err:.3}, expected spp^−1");

    let zsobol_at_8: Vec<f64> = (0..SEEDS).map(|seed| reference.rel_mse(SamplerKind::ZSobol, 8, 200 + seed)).collect();
    let ((ind, ind_err), (z, z_err)) = (mean_and_error(&independent_at_8), mean_and_error(&zsobol_at_8));
    let diff_err = (ind_err.powi(2) + z_err.powi(2)).sqrt();
    eprintln!("relMSE at 8 spp: independent {ind:.5} ± {ind_err:.5}, zsobol {z:.5} ± {z_err:.5}");
    assert!(ind - z > 4.0 * diff_err, "zsobol {z} ± {z_err} is not below independent {ind} ± {ind_err}");
}
