//! Sample clamping is off by default and changes the image only where it says it does: the
//! same seed draws the same paths with and without a clamp, so the direct and indirect parts of
//! a render can be compared pixel by pixel. The built-in Cornell box, small.

mod common;

use common::*;
use lightpath::film::Image;
use lightpath::scene::{cornell_box, IntegratorDesc, SampleClamp, SceneDesc};

fn cornell(max_depth: u32, clamp: SampleClamp) -> SceneDesc {
    let mut desc = cornell_box();
    (desc.film.width, desc.film.height, desc.sampler.spp) = (32, 32, 16);
    desc.integrator.max_depth = Some(max_depth);
    desc.integrator.clamp = clamp;
    desc
}

fn image(desc: SceneDesc) -> Image {
    render_desc(desc).0.develop()
}

fn max_abs_difference(a: &Image, b: &Image) -> f32 {
    a.data.iter().zip(&b.data).flat_map(|(x, y)| (0..3).map(move |c| (x[c] - y[c]).abs())).fold(0.0, f32::max)
}

#[test]
fn clamping_is_off_by_default() {
    assert_eq!(IntegratorDesc::default().clamp, SampleClamp { direct: None, indirect: None });
    assert_eq!(cornell_box().integrator.clamp, SampleClamp::default());
    // A cap no contribution reaches changes nothing, bit for bit.
    let huge = SampleClamp { direct: Some(f32::MAX), indirect: Some(f32::MAX) };
    assert_eq!(image(cornell(16, huge)).data, image(cornell(16, SampleClamp::default())).data);
}

/// An indirect cap leaves direct lighting alone: with a tiny cap, a full render is the
/// direct-only render (depth 2, the same first-bounce samples) plus at most the cap per
/// indirect contribution (fewer than 2 per segment, 16 segments). Without the cap, indirect
/// light adds far more than that.
#[test]
fn an_indirect_cap_keeps_direct_light() {
    let cap = 1e-4;
    let direct = image(cornell(2, SampleClamp::default()));
    assert_eq!(image(cornell(2, SampleClamp { direct: None, indirect: Some(cap) })).data, direct.data);
    let capped = image(cornell(16, SampleClamp { direct: None, indirect: Some(cap) }));
    let bound = 2.0 * 16.0 * cap;
    for (c, d) in capped.data.iter().zip(&direct.data) {
        for k in 0..3 {
            assert!(c[k] >= d[k] - 1e-6 && c[k] <= d[k] + bound, "{c:?} vs direct {d:?}");
        }
    }
    let full = image(cornell(16, SampleClamp::default()));
    assert!(max_abs_difference(&full, &direct) > 100.0 * bound);
}

/// A direct cap leaves indirect light alone: full minus direct-only is the same with and without
/// it (to float rounding), while the direct part itself drops: a sample's direct light is at
/// most three capped contributions (emission seen by the camera, the light sample and the BSDF
/// sample at the first hit), and the lamp, seen directly, falls to the cap.
#[test]
fn a_direct_cap_keeps_indirect_light() {
    let cap = 0.5;
    let clamp = SampleClamp { direct: Some(cap), indirect: None };
    let (full, direct) = (image(cornell(16, SampleClamp::default())), image(cornell(2, SampleClamp::default())));
    let (full_c, direct_c) = (image(cornell(16, clamp)), image(cornell(2, clamp)));
    for i in 0..full.data.len() {
        for k in 0..3 {
            let (indirect, indirect_c) = (full.data[i][k] - direct.data[i][k], full_c.data[i][k] - direct_c.data[i][k]);
            assert!(
                (indirect - indirect_c).abs() <= 1e-5 * (1.0 + full.data[i][k]),
                "pixel {i}: {indirect} vs {indirect_c}"
            );
        }
    }
    let lamp_max = direct_c.data.iter().flat_map(|p| *p).fold(0.0, f32::max);
    assert!(lamp_max <= 3.0 * cap * 1.0001, "brightest direct pixel {lamp_max} above 3 × the cap {cap}");
    assert!(max_abs_difference(&direct, &direct_c) > 1.0, "the cap changed nothing");
}
