//! Dispersion, rendered: glass whose index varies with wavelength (pbrt-v4's spectral `eta`),
//! checked by what `lightpath::spectrum` promises: channel c of the image is the average, over
//! its band b_c, of the images with the index at each wavelength. Each test compares estimates
//! against independent ones by z-scores from the renders' own per-pixel variances.

mod common;
use common::load_pbrt;
use lightpath::film::Film;
use lightpath::spectrum::band_mass_below;
use lightpath::stats::{sidak_alpha, z_for_p_value};

/// The film of pbrt-v4 scene `text` with `seed` (independent sampler, so that the variances
/// hold; renders compared with each other get seeds of their own, so that they are
/// independent too).
fn render(tag: &str, text: &str, seed: u64) -> Film {
    let (mut desc, _) = load_pbrt(tag, text);
    desc.sampler.seed = seed;
    let scene = lightpath::scene::Scene::new(desc).unwrap();
    lightpath::render::render(&scene, &|| {}, &std::sync::atomic::AtomicBool::new(false)).unwrap().0
}

/// A scene of one glass sphere of index `eta` (a pbrt parameter) seen by a 24² camera at
/// `spp`, with `world` around it.
fn sphere_scene(eta: &str, spp: u32, world: &str) -> String {
    format!(
        "LookAt 0 0 -4  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" 30\n\
         Film \"rgb\" \"integer xresolution\" 24 \"integer yresolution\" 24\nPixelFilter \"box\"\n\
         Sampler \"independent\" \"integer pixelsamples\" {spp}\nIntegrator \"path\" \"integer maxdepth\" 64\n\
         WorldBegin\n{world}\nMaterial \"dielectric\" {eta}\nShape \"sphere\" \"float radius\" 1\n"
    )
}

/// Under a uniform sky of radiance 1 and nothing else, a lossless dispersive sphere is
/// invisible at every wavelength (its Fresnel reflection and refraction conserve energy, and
/// the 1/η² of radiance entering glass is undone leaving it), so every channel of every pixel
/// has mean 1: dispersion must neither gain nor lose light (which channel sees which index is
/// the next test's question: a weight of 1 for every channel would pass here). z-tested over the image
/// (4σ) and over 6×6-pixel tiles (Šidák over 3·16 tiles at 1%): a pixel's 256 samples of a
/// weight that is mostly near 0 or near 3 are too skewed for a normal z, a tile's 9216 are
/// not.
#[test]
fn dispersive_glass_vanishes_in_a_white_furnace() {
    let spp = 256;
    let film = render(
        "dispersion-furnace",
        &sphere_scene("\"spectrum eta\" \"glass-F11\"", spp, "LightSource \"infinite\" \"rgb L\" [1 1 1]"),
        1,
    );
    let z_max = z_for_p_value(sidak_alpha(0.01, 3 * 16));
    for c in 0..3 {
        let (mut sum, mut var) = (0.0, 0.0);
        for tile in 0..16 {
            let (tx, ty) = (6 * (tile % 4), 6 * (tile / 4));
            let (mut tile_sum, mut tile_var) = (0.0, 0.0);
            for (x, y) in (0..36).map(|i| (tx + i % 6, ty + i / 6)) {
                let p = &film.pixels[y * 24 + x];
                tile_sum += p.mean()[c] - 1.0;
                tile_var += p.variance()[c] / p.count as f64;
            }
            let z = tile_sum / tile_var.sqrt();
            assert!(z.abs() < z_max, "channel {c}, tile {tile}: mean {} at z = {z}", 1.0 + tile_sum / 36.0);
            sum += tile_sum;
            var += tile_var;
        }
        let z = sum / var.sqrt();
        assert!(z.abs() < 4.0, "channel {c}: mean {} off by z = {z}", 1.0 + sum / film.pixels.len() as f64);
    }
}

/// An index that steps at 550 nm, 1.3 below and 1.9 above, seen against a checkered floor:
/// channel c must be m_c·I(1.3) + (1 − m_c)·I(1.9), with m_c = ∫ b_c below 550 nm and I(η)
/// the image of a sphere of constant index η, rendered on its own. z-scores per
/// pixel-channel from all three renders' variances: their maximum within the Šidák bound at
/// 1%, their mean square within 4σ of 1 (the σ of a mean of N squared normals being √(2/N)).
/// Ignoring the index's variation, or weighting channels by anything but b_c/p, moves blue
/// (m ≈ 1) and red (m ≈ 0.1) far from their mixes.
#[test]
fn each_channel_sees_the_index_of_its_band() {
    let spp = 512;
    let world = "LightSource \"infinite\" \"rgb L\" [1 1 1]\n\
        Texture \"checks\" \"spectrum\" \"checkerboard\" \"float uscale\" 8 \"float vscale\" 8 \
        \"rgb tex1\" [0.9 0.9 0.9] \"rgb tex2\" [0.05 0.05 0.05]\n\
        AttributeBegin\nMaterial \"diffuse\" \"texture reflectance\" \"checks\"\n\
        Shape \"bilinearmesh\" \"point3 P\" [-4 -4 3  4 -4 3  -4 4 3  4 4 3] \"point2 uv\" [0 0 1 0 0 1 1 1]\nAttributeEnd";
    let step = "\"spectrum eta\" [360 1.3 549.99 1.3 550 1.9 830 1.9]";
    let dispersed = render("dispersion-step", &sphere_scene(step, spp, world), 2);
    let low = render("dispersion-low", &sphere_scene("\"float eta\" 1.3", spp, world), 3);
    let high = render("dispersion-high", &sphere_scene("\"float eta\" 1.9", spp, world), 4);
    let n = 3 * dispersed.pixels.len();
    let z_max = z_for_p_value(sidak_alpha(0.01, n));
    let (mut sum_sq, mut worst) = (0.0, 0.0f64);
    let mut apart = 0.0; // how far the two constant-index images are, in σ: the test's power
    for c in 0..3 {
        let m = band_mass_below(c, 550.0);
        for ((d, l), h) in dispersed.pixels.iter().zip(&low.pixels).zip(&high.pixels) {
            let se2 = |p: &lightpath::film::Pixel| p.variance()[c] / p.count as f64;
            let expect = m * l.mean()[c] + (1.0 - m) * h.mean()[c];
            let var = se2(d) + m * m * se2(l) + (1.0 - m) * (1.0 - m) * se2(h);
            if var == 0.0 {
                assert_eq!(d.mean()[c], expect, "channel {c}: a noiseless pixel");
                continue;
            }
            let z = (d.mean()[c] - expect) / var.sqrt();
            sum_sq += z * z;
            worst = worst.max(z.abs());
            apart += (l.mean()[c] - h.mean()[c]).powi(2) / (se2(l) + se2(h)).max(1e-30);
        }
    }
    let mean_sq = sum_sq / n as f64;
    assert!(worst < z_max, "a pixel-channel at z = {worst} (bound {z_max})");
    assert!((mean_sq - 1.0).abs() < 4.0 * (2.0 / n as f64).sqrt(), "mean z² = {mean_sq} over {n}");
    assert!(apart / n as f64 > 25.0, "the two indices' images differ by only {} σ² a pixel", apart / n as f64);
}
