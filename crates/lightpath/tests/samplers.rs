//! The samplers' claims: the Sobol' samplers' pixel samples are (0, m, 2)-nets in every draw
//! (after Owen scrambling), ZSobol's 2 × 2 pixel blocks share one net, the stratified sampler
//! puts one sample in each stratum; and every sampler's 1D and 2D draws are uniform, across
//! pixels and between two draws of one sample (χ² tests through `lightpath::testing`).

use glam::{UVec2, Vec2};
use lightpath::sampler::{strata_grid, SampleStream, Sampler};
use lightpath::scene::{SamplerDesc, SamplerKind};
use lightpath::testing::{chi2_discrete, Chi2Test};

/// One draw of a stream.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Draw {
    One(f32),
    Two(Vec2),
}

/// The draw shapes of a camera path with three bounces, in the integrator's order (film, lens,
/// then per bounce: light pick, light point, roulette, lobe, direction): 17 draws, 25 dimensions.
const LAYOUT: [u8; 17] = [2, 2, 1, 2, 1, 1, 2, 1, 2, 1, 1, 2, 1, 2, 1, 1, 2];

fn draws(s: &mut SampleStream) -> Vec<Draw> {
    LAYOUT.iter().map(|&n| if n == 1 { Draw::One(s.next_1d()) } else { Draw::Two(s.next_2d()) }).collect()
}

fn sampler(kind: SamplerKind, spp: u32, resolution: UVec2, seed: u64) -> Sampler {
    Sampler::new(&SamplerDesc { kind, spp, seed }, resolution)
}

/// `samples[i][d]`: draw `d` of each sample of `pixels`, in pixel then index order.
fn pixel_draws(s: &Sampler, pixels: &[UVec2], spp: u32) -> Vec<Vec<Draw>> {
    pixels.iter().flat_map(|&p| (0..spp).map(move |i| draws(&mut s.stream(p, i)))).collect()
}

/// Every elementary interval [a/2^i, (a+1)/2^i) × [b/2^j, (b+1)/2^j) with i + j = m holds
/// exactly one of the 2^m points (equivalently, no two share one).
fn check_net(points: &[Vec2]) -> Result<(), String> {
    assert!(points.len().is_power_of_two());
    let m = points.len().trailing_zeros();
    for i in 0..=m {
        let j = m - i;
        let mut seen = vec![false; points.len()];
        for p in points {
            assert!((0.0..1.0).contains(&p.x) && (0.0..1.0).contains(&p.y), "{p} outside [0, 1)²");
            let a = (p.x as f64 * (1u64 << i) as f64) as usize;
            let b = (p.y as f64 * (1u64 << j) as f64) as usize;
            if std::mem::replace(&mut seen[(a << j) | b], true) {
                return Err(format!("two of {} points in interval ({a}, {b}) of the 2^{i} × 2^{j} grid", points.len()));
            }
        }
    }
    Ok(())
}

/// Every 1D draw splits into `n` strata [k/n, (k+1)/n), one value in each.
fn check_strata_1d(values: &[f32], n: u32) -> Result<(), String> {
    let mut seen = vec![false; n as usize];
    for &u in values {
        assert!((0.0..1.0).contains(&u));
        let k = (u as f64 * n as f64) as usize;
        if std::mem::replace(&mut seen[k], true) {
            return Err(format!("two values in stratum {k} of {n}"));
        }
    }
    Ok(())
}

/// Each draw of the given samples: 1D values are stratified in `n1` strata, 2D points pass
/// `check_2d`.
fn check_draws(samples: &[Vec<Draw>], n1: u32, check_2d: impl Fn(&[Vec2]) -> Result<(), String>) -> Result<(), String> {
    for d in 0..LAYOUT.len() {
        let (ones, twos): (Vec<_>, Vec<_>) = samples.iter().map(|s| s[d]).partition(|x| matches!(x, Draw::One(_)));
        let ones: Vec<f32> = ones.iter().map(|x| if let Draw::One(u) = x { *u } else { unreachable!() }).collect();
        let twos: Vec<Vec2> = twos.iter().map(|x| if let Draw::Two(u) = x { *u } else { unreachable!() }).collect();
        if !ones.is_empty() {
            check_strata_1d(&ones, n1).map_err(|e| format!("draw {d}: {e}"))?;
        } else {
            check_2d(&twos).map_err(|e| format!("draw {d}: {e}"))?;
        }
    }
    Ok(())
}

const PIXELS: [UVec2; 4] = [UVec2::new(0, 0), UVec2::new(5, 3), UVec2::new(36, 22), UVec2::new(17, 0)];
const RESOLUTION: UVec2 = UVec2::new(37, 23);

/// Every pixel's 2^m samples form a (0, m, 2)-net in each 2D draw and are stratified into 2^m
/// strata in each 1D draw, for even and odd m (ZSobol treats odd powers of two apart).
#[test]
fn sobol_samplers_give_each_pixel_a_net_in_every_draw() {
    for kind in [SamplerKind::Sobol, SamplerKind::ZSobol] {
        for m in 0..=8 {
            let spp = 1u32 << m;
            for seed in [0, 77] {
                let s = sampler(kind, spp, RESOLUTION, seed);
                for p in PIXELS {
                    let samples = pixel_draws(&s, &[p], spp);
                    check_draws(&samples, spp, check_net)
                        .unwrap_or_else(|e| panic!("{kind:?}, {spp} spp, seed {seed}, pixel {p}: {e}"));
                }
            }
        }
    }
}

/// ZSobol deals one net to each aligned 2 × 2 block of pixels (and 4 × 4, …): the blue-noise
/// construction. The padded sampler scrambles pixels independently and so does not, which
/// shows the check can fail.
#[test]
fn zsobol_pixel_blocks_share_one_net() {
    let spp = 8;
    let block = |origin: UVec2, side: u32| -> Vec<UVec2> {
        (0..side * side).map(|k| origin + UVec2::new(k % side, k / side)).collect()
    };
    let z = sampler(SamplerKind::ZSobol, spp, RESOLUTION, 3);
    for (origin, side) in [(UVec2::new(0, 0), 2), (UVec2::new(6, 10), 2), (UVec2::new(4, 4), 4), (UVec2::new(16, 0), 8)]
    {
        let samples = pixel_draws(&z, &block(origin, side), spp);
        check_draws(&samples, spp * side * side, check_net).unwrap_or_else(|e| panic!("block at {origin}: {e}"));
    }
    let padded = sampler(SamplerKind::Sobol, spp, RESOLUTION, 3);
    let samples = pixel_draws(&padded, &block(UVec2::new(6, 10), 2), spp);
    assert!(check_draws(&samples, spp * 4, check_net).is_err());
}

/// Independent samples are not nets: the net check has the power to fail.
#[test]
fn independent_samples_fail_the_net_check() {
    let s = sampler(SamplerKind::Independent, 16, RESOLUTION, 0);
    for p in PIXELS {
        assert!(check_draws(&pixel_draws(&s, &[p], 16), 16, check_net).is_err(), "pixel {p}");
    }
}

/// One sample per stratum: `spp` strata in 1D draws, the `strata_grid` in 2D ones, for
/// square, oblong and prime counts.
#[test]
fn stratified_puts_one_sample_in_each_stratum() {
    for spp in [1u32, 4, 7, 8, 12, 16, 30] {
        let (nx, ny) = strata_grid(spp);
        let grid = |points: &[Vec2]| -> Result<(), String> {
            let mut seen = vec![false; (nx * ny) as usize];
            for p in points {
                let (a, b) = ((p.x as f64 * nx as f64) as u32, (p.y as f64 * ny as f64) as u32);
                if std::mem::replace(&mut seen[(b * nx + a) as usize], true) {
                    return Err(format!("two points in stratum ({a}, {b}) of {nx} × {ny}"));
                }
            }
            Ok(())
        };
        for jitter in [true, false] {
            let s = sampler(SamplerKind::Stratified { jitter }, spp, RESOLUTION, 9);
            for p in PIXELS {
                check_draws(&pixel_draws(&s, &[p], spp), spp, grid)
                    .unwrap_or_else(|e| panic!("{spp} spp, jitter {jitter}, pixel {p}: {e}"));
            }
        }
    }
}

/// A sample's numbers depend on (pixel, index, seed) alone: drawing them again, pixels in
/// another order, gives the same bits; another seed gives others.
#[test]
fn streams_are_pure_functions_of_pixel_index_and_seed() {
    for kind in ALL {
        let a = sampler(kind, 16, RESOLUTION, 5);
        let first = pixel_draws(&a, &PIXELS, 16);
        let mut reversed = PIXELS;
        reversed.reverse();
        let again: Vec<Vec<Draw>> = pixel_draws(&a, &reversed, 16).chunks(16).rev().flatten().cloned().collect();
        assert_eq!(first, again, "{kind:?}");
        let other = pixel_draws(&sampler(kind, 16, RESOLUTION, 6), &PIXELS, 16);
        assert_ne!(first, other, "{kind:?}: the seed changes nothing");
    }
}

/// Skipping draws leaves every later draw as it was: the same dimension, the same bits, for
/// every sampler (the stratified one with and without jitter, whose skip must step its jitter
/// generator exactly as the draws would).
#[test]
fn skipped_draws_leave_later_draws_unchanged() {
    let kinds = ALL.into_iter().chain([SamplerKind::Stratified { jitter: false }]);
    for kind in kinds {
        let s = sampler(kind, 16, RESOLUTION, 5);
        for (pixel, index) in [(PIXELS[1], 3), (PIXELS[2], 15)] {
            let all = draws(&mut s.stream(pixel, index));
            // Skip every other draw of the layout, and separately all but the last.
            for keep in [|d: usize| d % 2 == 0, |d: usize| d == LAYOUT.len() - 1] {
                let mut stream = s.stream(pixel, index);
                for (d, &n) in LAYOUT.iter().enumerate() {
                    if keep(d) {
                        let got = if n == 1 { Draw::One(stream.next_1d()) } else { Draw::Two(stream.next_2d()) };
                        assert_eq!(got, all[d], "{kind:?}: draw {d} after skips");
                    } else {
                        stream.skip(n as u32);
                    }
                }
                assert_eq!(stream.dimension(), LAYOUT.iter().map(|&n| n as u32).sum::<u32>());
            }
        }
    }
}

const ALL: [SamplerKind; 4] =
    [SamplerKind::Independent, SamplerKind::Stratified { jitter: true }, SamplerKind::Sobol, SamplerKind::ZSobol];

/// χ² tests below (4 per sampler), for the Šidák correction.
const FAMILY: usize = 16;

/// Marginals across pixels: the film draw and the third bounce's BSDF direction (2D), and
/// the second bounce's roulette number (1D), over a 64 × 64 image at 16 spp (65 536 samples; 256 and 64
/// cells, ≥ 256 expected per cell).
#[test]
fn marginals_across_pixels_are_uniform() {
    let (res, spp) = (UVec2::new(64, 64), 16u32);
    let pixels: Vec<UVec2> = (0..res.x * res.y).map(|k| UVec2::new(k % res.x, k / res.x)).collect();
    for kind in ALL {
        let name = kind.name();
        let samples = pixel_draws(&sampler(kind, spp, res, 21), &pixels, spp);
        for d in [0, 16] {
            let mut it = samples.iter().map(|s| match s[d] {
                Draw::Two(u) => u,
                Draw::One(_) => unreachable!("draw {d} is 2D"),
            });
            Chi2Test::planar(format!("sampler_{name}_draw{d}"), Vec2::ZERO, Vec2::ONE)
                .resolution(16, 16)
                .samples(samples.len())
                .test_count(FAMILY)
                .run_with_rng(|_| it.next(), |_| 1.0)
                .assert_passed();
        }
        let mut it = samples.iter().map(|s| match s[9] {
            Draw::One(u) => u,
            Draw::Two(_) => unreachable!("draw 9 is 1D"),
        });
        chi2_discrete(
            &format!("sampler_{name}_draw9"),
            &[1.0; 64],
            |_| (it.next().unwrap() * 64.0) as usize,
            samples.len(),
            FAMILY,
        )
        .assert_passed();
    }
}

/// Two draws of one sample are independent of each other: within one pixel at 4096 spp, the
/// pair (film x, lens x) is uniform over [0, 1)² (16 × 16 cells, 16 expected each). A sampler
/// that reused one point set for both draws (no padding) would put every pair on a curve.
#[test]
fn draws_within_a_pixel_are_independent() {
    let spp = 4096;
    for kind in ALL {
        let samples = pixel_draws(&sampler(kind, spp, RESOLUTION, 8), &[UVec2::new(3, 5)], spp);
        let mut it = samples.iter().map(|s| match (s[0], s[1]) {
            (Draw::Two(film), Draw::Two(lens)) => Vec2::new(film.x, lens.x),
            _ => unreachable!(),
        });
        Chi2Test::planar(format!("sampler_{}_film_lens", kind.name()), Vec2::ZERO, Vec2::ONE)
            .resolution(16, 16)
            .samples(spp as usize)
            .test_count(FAMILY)
            .run_with_rng(|_| it.next(), |_| 1.0)
            .assert_passed();
    }
}
