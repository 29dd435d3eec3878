//! The Cornell box, built in: the published measurements of the Cornell University Program of
//! Computer Graphics box (geometry in millimetres), with the RGB reflectances and light
//! radiance of `references/cornell/scene.xml`, so `lightpath render` works with no scene file
//! and renders the same image as that file.

use super::desc::*;
use crate::color::Rgb;
use crate::geometry::TriangleMesh;
use crate::math::{look_at, Vec3};
use crate::texture::Texture;

/// Quads as four corners in counter-clockwise order seen from the front (the lit side).
type Quad = [[f32; 3]; 4];

const FLOOR: Quad = [[552.8, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 559.2], [549.6, 0.0, 559.2]];
const CEILING: Quad = [[556.0, 548.8, 0.0], [556.0, 548.8, 559.2], [0.0, 548.8, 559.2], [0.0, 548.8, 0.0]];
const BACK_WALL: Quad = [[549.6, 0.0, 559.2], [0.0, 0.0, 559.2], [0.0, 548.8, 559.2], [556.0, 548.8, 559.2]];
const SHORT_BLOCK: [Quad; 5] = [
    [[130.0, 165.0, 65.0], [82.0, 165.0, 225.0], [240.0, 165.0, 272.0], [290.0, 165.0, 114.0]],
    [[290.0, 0.0, 114.0], [290.0, 165.0, 114.0], [240.0, 165.0, 272.0], [240.0, 0.0, 272.0]],
    [[130.0, 0.0, 65.0], [130.0, 165.0, 65.0], [290.0, 165.0, 114.0], [290.0, 0.0, 114.0]],
    [[82.0, 0.0, 225.0], [82.0, 165.0, 225.0], [130.0, 165.0, 65.0], [130.0, 0.0, 65.0]],
    [[240.0, 0.0, 272.0], [240.0, 165.0, 272.0], [82.0, 165.0, 225.0], [82.0, 0.0, 225.0]],
];
const TALL_BLOCK: [Quad; 5] = [
    [[423.0, 330.0, 247.0], [265.0, 330.0, 296.0], [314.0, 330.0, 456.0], [472.0, 330.0, 406.0]],
    [[423.0, 0.0, 247.0], [423.0, 330.0, 247.0], [472.0, 330.0, 406.0], [472.0, 0.0, 406.0]],
    [[472.0, 0.0, 406.0], [472.0, 330.0, 406.0], [314.0, 330.0, 456.0], [314.0, 0.0, 456.0]],
    [[314.0, 0.0, 456.0], [314.0, 330.0, 456.0], [265.0, 330.0, 296.0], [265.0, 0.0, 296.0]],
    [[265.0, 0.0, 296.0], [265.0, 330.0, 296.0], [423.0, 330.0, 247.0], [423.0, 0.0, 247.0]],
];
const RED_WALL: Quad = [[552.8, 0.0, 0.0], [549.6, 0.0, 559.2], [556.0, 548.8, 559.2], [556.0, 548.8, 0.0]];
const GREEN_WALL: Quad = [[0.0, 0.0, 559.2], [0.0, 0.0, 0.0], [0.0, 548.8, 0.0], [0.0, 548.8, 559.2]];
const LIGHT: Quad = [[343.0, 548.7, 227.0], [343.0, 548.7, 332.0], [213.0, 548.7, 332.0], [213.0, 548.7, 227.0]];

const WHITE: Rgb = Rgb::new(0.885809, 0.698859, 0.666422);
const RED: Rgb = Rgb::new(0.570068, 0.0430135, 0.0443706);
const GREEN: Rgb = Rgb::new(0.105421, 0.37798, 0.076425);
const LIGHT_RADIANCE: Rgb = Rgb::new(18.387, 13.9873, 6.75357);

/// A mesh of quads, each split along its first diagonal into two triangles.
fn quads(qs: &[Quad]) -> TriangleMesh {
    let mut mesh = TriangleMesh::default();
    for q in qs {
        let base = mesh.positions.len() as u32;
        mesh.positions.extend(q.iter().map(|&p| Vec3::from(p)));
        mesh.indices.push([base, base + 1, base + 2]);
        mesh.indices.push([base, base + 2, base + 3]);
    }
    mesh
}

fn shape(name: &str, mesh: TriangleMesh, reflectance: Rgb, emission: Option<Rgb>) -> ShapeDesc {
    ShapeDesc {
        parameterization: Parameterization::Mesh,
        name: format!("cornell box {name}"),
        mesh,
        material: MaterialDesc::two_sided(BsdfDesc::Diffuse { reflectance: Texture::Constant(reflectance) }),
        emission: emission.map(Texture::Constant),
        two_sided_emission: false,
        media: crate::medium::MediumBoundary::None,
    }
}

/// The Cornell box at 128×128 (the reference's resolution is the default; the CLI overrides
/// it), 64 spp, `max_depth` 16, `rr_depth` 5, box filter: `references/cornell/scene.xml`.
pub fn cornell_box() -> SceneDesc {
    let mut white = vec![FLOOR, CEILING, BACK_WALL];
    white.extend_from_slice(&SHORT_BLOCK);
    white.extend_from_slice(&TALL_BLOCK);
    SceneDesc {
        camera: CameraDesc {
            projection: Projection::Perspective,
            to_world: look_at(Vec3::new(278.0, 273.0, -800.0), Vec3::new(278.0, 273.0, -799.0), Vec3::Y)
                .expect("constant, non-degenerate camera frame"),
            fov_degrees: 39.3076481,
            fov_axis: FovAxis::Y,
            near_clip: 0.001,
            far_clip: 100000.0,
            aperture_radius: 0.0,
            focus_distance: 1.0,
            principal_point_offset: glam::Vec2::ZERO,
            medium: None,
            shutter: [0.0, 0.0],
            motion: None,
        },
        film: FilmDesc::new(128, 128, FilterDesc::Box),
        integrator: IntegratorDesc { max_depth: Some(16), rr_depth: 5, ..Default::default() },
        sampler: SamplerDesc::default(),
        shapes: vec![
            shape("white surfaces", quads(&white), WHITE, None),
            shape("red wall", quads(&[RED_WALL]), RED, None),
            shape("green wall", quads(&[GREEN_WALL]), GREEN, None),
            shape("light", quads(&[LIGHT]), Rgb::BLACK, Some(LIGHT_RADIANCE)),
        ],
        groups: Vec::new(),
        instances: Vec::new(),
        lights: Vec::new(),
        curves: Vec::new(),
    }
}
