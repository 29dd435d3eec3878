//! Masks as Mitsuba's path tracer renders them (checked against Mitsuba 3.9.1 renders of these
//! scenes: 0.1246 and 0.7512 at 1024 spp): a path that only passes through a mask's null lobe
//! and then escapes, with no environment and no emitter hit, keeps none of its light.

mod common;

use common::*;

/// A square of `<mask>` (opacity 0.5 over a diffuse 0.5) filling the view, lit head-on by a
/// directional light of irradiance π, with `behind` after it and no environment.
fn masked(behind: &str) -> String {
    format!(
        r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="2"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="30"/>
        <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="256"/></sampler>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/><rfilter type="box"/></film>
    </sensor>
    <emitter type="directional"><vector name="direction" value="0, 0, -1"/><rgb name="irradiance" value="3.14159265"/></emitter>
    <shape type="rectangle"><transform name="to_world"><scale value="3"/></transform>
        <bsdf type="mask"><float name="opacity" value="0.5"/><bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf></bsdf>
    </shape>
    {behind}
</scene>"#
    )
}

/// Light sampling at the mask gives opacity·ρ/π·π = 0.25 on every path; the half of the paths
/// that then pass through and escape are discarded: 0.125. Behind the mask an area light
/// (radiance 1, seen through the null lobe) makes every path count: 0.25 + 0.5·1.
#[test]
fn paths_only_through_null_lobes_are_discarded_unless_they_find_an_emitter() {
    let light = r#"<shape type="rectangle"><transform name="to_world"><scale value="3"/><translate z="-1"/></transform>
        <emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>"#;
    for (behind, expected) in [("", 0.125), (light, 0.75)] {
        let (film, stats) = render_desc(load_str(&masked(behind)));
        assert_eq!(stats.nan_samples, 0);
        assert_pixels_equal(&film, |_| expected, StdError::PerPixel);
    }
}
