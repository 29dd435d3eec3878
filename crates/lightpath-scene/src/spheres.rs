//! Spheres as the loaders place them. A sphere is an 81 920-triangle mesh
//! ([`primitives::sphere`]), about 15 MB with its BVH, so a scene of many spheres shares one:
//! more than [`MESHES_UP_TO`] spheres that do not emit become instances of one unit sphere
//! (and of its flipped twin), each with its own material and media
//! ([`InstanceDesc::surface`]). A few stay world-space meshes, which trace faster (an
//! instance costs a ray transform and a second traversal: 13% more instructions per sample
//! on the material-spheres reference, BENCHMARKS.md). Emitting spheres are always meshes,
//! since lights are sampled in world space; loaders keep those out of here.

use crate::mesh::primitives;
use glam::{DMat4, Mat4};
use lightpath::geometry::Placement;
use lightpath::medium::MediumBoundary;
use lightpath::scene::{BsdfDesc, InstanceDesc, InstanceSurface, Parameterization, ShapeDesc, ShapeGroupDesc};
use lightpath::texture::Texture;

/// Up to this many spheres are world-space meshes; more are instances of one shared sphere.
pub const MESHES_UP_TO: usize = 16;

/// A sphere that does not emit: the unit sphere placed by `to_world`, its normals flipped
/// (pointing in) if `flip`, with Mitsuba's analytic parameterisation.
pub struct Sphere {
    /// Where it came from, for messages.
    pub name: String,
    pub to_world: DMat4,
    pub flip: bool,
    pub surface: InstanceSurface,
}

impl Sphere {
    /// The sphere as a world-space mesh.
    pub fn mesh_shape(self) -> ShapeDesc {
        let mut shape = unit_sphere(self.flip).transformed(&self.to_world.as_mat4());
        (shape.name, shape.material, shape.media) = (self.name, self.surface.material, self.surface.media);
        shape
    }
}

/// The unit sphere, its normals flipped if `flip`, in a placeholder material.
fn unit_sphere(flip: bool) -> ShapeDesc {
    let mut mesh = primitives::sphere();
    if flip {
        mesh.flip_normals();
    }
    ShapeDesc {
        parameterization: Parameterization::Sphere { to_world: Mat4::IDENTITY },
        name: "unit sphere".into(),
        mesh,
        material: lightpath::scene::MaterialDesc::one_sided(BsdfDesc::Diffuse { reflectance: Texture::value(0.5) }),
        emission: None,
        two_sided_emission: false,
        media: MediumBoundary::None,
    }
}

/// Adds `spheres` to a scene: as meshes to `shapes` if there are at most [`MESHES_UP_TO`],
/// else as instances of shared unit spheres appended to `groups`. A sphere whose transform
/// cannot be inverted (which an instance needs) is a mesh, degenerate as its transform.
pub fn place(
    spheres: Vec<Sphere>,
    shapes: &mut Vec<ShapeDesc>,
    groups: &mut Vec<ShapeGroupDesc>,
    instances: &mut Vec<InstanceDesc>,
) {
    let share = spheres.len() > MESHES_UP_TO;
    let mut group_of = [None; 2];
    for s in spheres {
        let to_world = s.to_world.as_mat4();
        if !share || !Placement::is_invertible(&to_world) {
            shapes.push(s.mesh_shape());
            continue;
        }
        let group = *group_of[s.flip as usize].get_or_insert_with(|| {
            groups.push(ShapeGroupDesc { name: "spheres".into(), shapes: vec![unit_sphere(s.flip)] });
            groups.len() as u32 - 1
        });
        instances.push(InstanceDesc { name: s.name, group, to_world, surface: Some(s.surface), motion: None });
    }
}
