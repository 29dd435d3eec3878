//! Mitsuba 3's `hide_emitters`: camera rays pass through emitting shapes (Mitsuba 3.9.1 renders
//! neither their emission nor their surface there), while emitters seen after a bounce, even a
//! specular one, stay visible.

mod common;

use common::{load_str, render_desc};

/// An emitting square facing the camera, its front diffuse in `front`, in front of a grey wall
/// that a point light off to the side lights (the square casts no shadow on the wall's centre);
/// `hide` sets `hide_emitters`.
fn scene(front: &str, hide: bool) -> String {
    format!(
        r#"<scene version="3.0.0">
        <integrator type="path"><integer name="max_depth" value="4"/><boolean name="hide_emitters" value="{hide}"/></integrator>
        <sensor type="perspective"><float name="fov" value="30"/>
            <transform name="to_world"><lookat origin="0,0,4" target="0,0,0" up="0,1,0"/></transform>
            <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/><rfilter type="box"/></film>
            <sampler type="independent"><integer name="sample_count" value="64"/></sampler></sensor>
        <emitter type="point"><point name="position" x="3" y="0" z="3"/><rgb name="intensity" value="10"/></emitter>
        <shape type="rectangle"><transform name="to_world"><scale value="0.4"/></transform>
            <bsdf type="diffuse"><rgb name="reflectance" value="{front}"/></bsdf>
            <emitter type="area"><rgb name="radiance" value="3"/></emitter></shape>
        <shape type="rectangle"><transform name="to_world"><scale value="3"/><translate z="-1"/></transform>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf></shape>
        </scene>"#
    )
}

/// Hidden, the square's own surface is not seen: a red front and a black one give the same
/// image sample for sample (its front faces away from the wall, so it lights and reflects
/// nothing the camera sees), and its centre pixel shows the wall, lit, not 3 + red. Visible,
/// the centre is the emission plus the lit red diffuse.
#[test]
fn hidden_emitters_are_passed_through_by_camera_rays() {
    let image = |front: &str, hide: bool| render_desc(load_str(&scene(front, hide))).0.develop();
    let (red, black, visible) = (image("0.9, 0, 0", true), image("0", true), image("0.9, 0, 0", false));
    assert!(red.data == black.data, "the hidden square's surface changed the image");
    let [r, g, b] = red.get(8, 8);
    assert!(r == g && g == b && r > 0.0, "the wall, grey and lit, behind the hidden square: {:?}", [r, g, b]);
    let [r, g, _] = visible.get(8, 8);
    assert!(r > 3.0 && (g - 3.0).abs() < 1e-3, "emission 3 plus a red diffuse: {:?}", visible.get(8, 8));
}

/// Seen in a mirror, a hidden emitter still shows its emission.
#[test]
fn hidden_emitters_stay_visible_after_a_bounce() {
    let xml = r#"<scene version="3.0.0">
        <integrator type="path"><integer name="max_depth" value="4"/><boolean name="hide_emitters" value="true"/></integrator>
        <sensor type="perspective"><float name="fov" value="20"/>
            <transform name="to_world"><lookat origin="0,0,4" target="0,0,0" up="0,1,0"/></transform>
            <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/><rfilter type="box"/></film>
            <sampler type="independent"><integer name="sample_count" value="16"/></sampler></sensor>
        <shape type="rectangle"><transform name="to_world"><rotate y="1" angle="45"/></transform>
            <bsdf type="conductor"><string name="material" value="none"/></bsdf></shape>
        <shape type="rectangle"><transform name="to_world"><scale value="0.5"/><rotate y="1" angle="-90"/><translate x="2"/></transform>
            <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
            <emitter type="area"><rgb name="radiance" value="3"/></emitter></shape>
        </scene>"#;
    let (film, _) = render_desc(load_str(xml));
    let c = film.develop().get(8, 8);
    assert!(c.iter().all(|&v| (v - 3.0).abs() < 1e-5), "the mirrored emitter: {c:?}");
}
