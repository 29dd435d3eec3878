//! Pixel filters end to end: the camera looks straight at an emitter whose edge is a vertical
//! line on the film, so each pixel's expectation is the fraction of its filter that lies on
//! the emitter side, `∫_D f(x − c)·[x < e] dx / ∫_D f(x − c) dx` for the pixel centre c, over
//! the domain D the convention gives it: the whole support for pbrt, the part inside the
//! image for Mitsuba (whose film only places samples in the image and normalises by the
//! weights that landed there; checked against Mitsuba 3.9.1 renders when this was written).

mod common;

use common::*;
use lightpath::scene::{FilterDesc, FilterProfile};

const WIDTH: u32 = 24;

/// A crop window of the film's columns: its first column and its width.
type Crop = Option<(u32, u32)>;

/// The scene: a 24×4 image, fov 45° along x at an emitter plane 5 units away whose radiance
/// is 1 left of film coordinate `edge` (pixels) and 0 right of it (nothing behind).
fn scene(edge: f64, filter: FilterDesc) -> lightpath::scene::SceneDesc {
    scene_in(edge, filter, None)
}

/// [`scene`] with the film's crop window `crop`.
fn scene_in(edge: f64, filter: FilterDesc, crop: Crop) -> lightpath::scene::SceneDesc {
    let crop = crop.map_or(String::new(), |(x, w)| {
        format!(r#"<integer name="crop_offset_x" value="{x}"/><integer name="crop_width" value="{w}"/>"#)
    });
    let half = 5.0 * 22.5f64.to_radians().tan();
    let x_edge = -half + edge * 2.0 * half / WIDTH as f64;
    // The rectangle spans x ∈ [x_edge − 40, x_edge], all of the image's height.
    let xml = format!(
        r#"<scene version="3.0.0">
        <integrator type="path"><integer name="max_depth" value="1"/></integrator>
        <sensor type="perspective"><float name="fov" value="45"/><string name="fov_axis" value="x"/>
            <transform name="to_world"><lookat origin="0, 0, 0" target="0, 0, -1" up="0, 1, 0"/></transform>
            <sampler type="independent"><integer name="sample_count" value="2048"/></sampler>
            <film type="hdrfilm"><integer name="width" value="{WIDTH}"/><integer name="height" value="4"/>{crop}</film>
        </sensor>
        <shape type="rectangle">
            <transform name="to_world"><scale x="20" y="20"/><translate x="{}" z="-5"/></transform>
            <emitter type="area"><rgb name="radiance" value="1, 1, 1"/></emitter>
        </shape>
    </scene>"#,
        x_edge - 20.0
    );
    let mut desc = load_str(&xml);
    desc.film.filter = filter;
    desc
}

/// Per pixel: the exact value, the filter's share on the emitter side by fine quadrature of the
/// profile (whose values `film::filter` tests against the definitions), and the share of |f|
/// there, the chance that one sample sees the emitter.
fn expected(f: FilterProfile, clip: bool, edge: f64) -> Vec<(f64, f64)> {
    expected_in(f, clip, edge, None)
}

/// [`expected`] for the image's columns in the crop window `crop`, at whose edges a clipped
/// filter is clipped.
fn expected_in(f: FilterProfile, clip: bool, edge: f64, crop: Crop) -> Vec<(f64, f64)> {
    let r = f.radius() as f64;
    let (first, width) = crop.unwrap_or((0, WIDTH));
    let (lo, hi) = (first as f64, (first + width) as f64);
    (first..first + width)
        .map(|i| {
            let c = i as f64 + 0.5;
            let (a, b) = if clip { ((c - r).max(lo), (c + r).min(hi)) } else { (c - r, c + r) };
            let n = 200_000;
            let h = (b - a) / n as f64;
            let (mut lit, mut all, mut lit_abs, mut all_abs) = (0.0, 0.0, 0.0, 0.0);
            for k in 0..n {
                let x = a + (k as f64 + 0.5) * h;
                let w = f.eval(x - c);
                all += w;
                all_abs += w.abs();
                if x < edge {
                    lit += w;
                    lit_abs += w.abs();
                }
            }
            (lit / all, lit_abs / all_abs)
        })
        .collect()
}

/// Each pixel within the Šidák-corrected bound (α = 0.01 over all pixel-channels) of its own
/// standard error. A pixel none of whose samples saw the emitter has no variance to test
/// with: it passes only if its value is the expected one, or if missing the emitter with
/// every sample was not unlikely (probability over 10⁻⁴: a lit share in the filter's tail).
fn check(f: FilterProfile, clip: bool, edge: f64) {
    check_in(f, clip, edge, None)
}

/// [`check`] of the image of the crop window `crop`.
fn check_in(f: FilterProfile, clip: bool, edge: f64, crop: Crop) {
    let (film, _) = render_desc(scene_in(edge, FilterDesc::Separable { x: f, y: f, clip_to_image: clip }, crop));
    let want = expected_in(f, clip, edge, crop);
    assert_eq!(film.width as usize, want.len(), "the image is the window's width");
    let alpha = sidak(0.01, 3 * film.pixels.len());
    for (i, p) in film.pixels.iter().enumerate() {
        let (e, share) = want[i % want.len()];
        let (m, v, n) = (p.mean(), p.variance(), p.count as f64);
        for c in 0..3 {
            if v[c] == 0.0 {
                let missed = (1.0 - share).powf(n);
                assert!(
                    (m[c] - e).abs() < 1e-5 || (m[c] == 0.0 && missed > 1e-4),
                    "{f:?}, clip {clip}: pixel {i} is {} with no variance, expected {e}",
                    m[c]
                );
            } else {
                let z = (m[c] - e) / (v[c] / n).sqrt();
                assert!(p_value(z) > alpha, "{f:?}, clip {clip}: pixel {i} is {} (z = {z}), expected {e}", m[c]);
            }
        }
    }
}

fn profiles() -> [FilterProfile; 4] {
    [
        FilterProfile::Tent { radius: 1.0 },
        FilterProfile::Gaussian { stddev: 0.5, radius: 2.0 },
        FilterProfile::Mitchell { b: 1.0 / 3.0, c: 1.0 / 3.0, radius: 2.0 },
        FilterProfile::Lanczos { radius: 3.0, tau: 3.0 },
    ]
}

/// An edge inside the image: every pixel near it, negative lobes included, as the filter says.
#[test]
fn an_edge_is_filtered_as_the_profile_says() {
    for f in profiles() {
        check(f, true, 11.3);
        check(f, false, 11.3);
    }
}

/// An emitter just beyond the left border: a clipped filter never sees it (the first column
/// is exactly black), an unclipped one lights the columns within its radius.
#[test]
fn the_border_clips_mitsuba_filters_only() {
    for f in profiles() {
        check(f, true, -0.3);
        check(f, false, -0.3);
        assert!(expected(f, false, -0.3)[0].0.abs() > 1e-3 && expected(f, true, -0.3)[0].0 == 0.0, "{f:?}");
    }
}

/// A crop window is the film's pixels in it, the filter clipped at the window's edges: an
/// edge inside it lands where it lies on the whole film, and one just left of it never
/// reaches its first column (Mitsuba 3.9.1, rendering this scene with a tent filter and the
/// window from column 7, 10 wide: 0, 0, … for the edge at 6.8, where the whole film has 0.049
/// in column 7; 1, 1, 1, 0.978, 0.321, 0, … for the edge at 11.3).
#[test]
fn crop_windows_are_the_film_clipped_at_their_edges() {
    let f = FilterProfile::Tent { radius: 1.0 };
    for edge in [11.3, 6.8] {
        check_in(f, true, edge, Some((7, 10)));
    }
    assert!(expected_in(f, true, 6.8, Some((7, 10)))[0].0 == 0.0 && expected(f, true, 6.8)[7].0 > 0.04);
    // Column 10's tent (centre 10.5) is dark beyond 11.3: a corner of area (1 − 0.8)²/2.
    let dark = (1.0f64 - 0.8).powi(2) / 2.0;
    assert!((expected_in(f, true, 11.3, Some((7, 10)))[3].0 - (1.0 - dark)).abs() < 1e-4);
}

/// Mitsuba's default filter is the clipped Gaussian: a scene that names none renders with it.
#[test]
fn mitsuba_default_filter_is_the_clipped_gaussian() {
    let desc = scene(-0.3, FilterDesc::Box);
    let default = load_str(r#"<scene version="3.0.0"><sensor type="perspective"/></scene>"#).film.filter;
    assert_eq!(default, FilterDesc::MITSUBA_DEFAULT);
    let (film, _) = render_desc(lightpath::scene::SceneDesc {
        film: lightpath::scene::FilmDesc { filter: default, ..desc.film },
        ..desc
    });
    assert!(film.pixels.iter().all(|p| p.mean() == [0.0; 3]), "light from beyond the border reached the image");
}
