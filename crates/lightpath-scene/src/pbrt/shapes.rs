//! pbrt-v4's `Shape` directive: its shapes as triangle meshes, with pbrt's front faces (its
//! normal `n = ∂p/∂u × ∂p/∂v`, before `ReverseOrientation`) and texture coordinates.
//!
//! Curved shapes are tessellated: `disk` (`height`, `radius`, `innerradius`, `phimax`),
//! `cylinder` (`radius`, `zmin`, `zmax`, `phimax`) and partial `sphere`s (`zmin`, `zmax`,
//! `phimax`) on a grid of [`SEGMENTS_PER_TURN`] segments per turn of φ (and
//! [`SPHERE_ROWS`] rows per π of θ), with pbrt's uv, `u = φ/φmax` and `v` from `zmin` (or, for
//! disks, from the rim) to `zmax` (the centre), and the exact normals at the vertices. As for
//! Mitsuba's tessellated shapes, the polygon is enlarged about the z axis until its area is the
//! analytic shape's, so emitted power and area-sampling densities are the analytic ones.
//!
//! A `bilinearmesh` patch (`P`, four `indices` per patch in pbrt's order p00, p10, p01, p11,
//! optional per-vertex `N` and `uv`) is in general not planar: it is tessellated into n × n
//! quads of its bilinear map (positions, normals and uv interpolated bilinearly), n the least
//! for which the two-triangle split of every quad is within [`BILINEAR_TOLERANCE`] of the
//! patch's size of the bilinear surface (at most 64). The bilinear term's size, |p00 − p10 −
//! p01 + p11|, bounds that error: it is 0 for a parallelogram, whose map is affine and which
//! stays 2 triangles; any other quadrilateral, planar or not, is refined, so that its
//! parameterisation (pbrt's uv default to the patch's (u, v)) is followed too.

use super::{GraphicsState, InstanceUse, Loader, ObjectDefinition, Params, Token, SUPPORTED_SHAPES};
use crate::error::{LoadError, Location, Result};
use crate::spheres;
use glam::{DMat4, DVec2, DVec3, Mat4, Vec2, Vec3};
use lightpath::geometry::curve::{CurveProfile, CurveSegment};
use lightpath::geometry::TriangleMesh;
use lightpath::scene::{BsdfDesc, CurvesDesc, InstanceSurface, MaterialDesc, Parameterization, ShapeDesc};
use lightpath::texture::{Product, Texture};
use std::f64::consts::{PI, TAU};
use std::path::Path;
use std::sync::Arc;

/// Segments of a full turn of φ.
pub const SEGMENTS_PER_TURN: usize = 256;
/// Rows of a sphere over θ from pole to pole.
pub const SPHERE_ROWS: usize = 128;
/// Largest distance of a tessellated bilinear patch from the patch, relative to its size.
pub const BILINEAR_TOLERANCE: f64 = 1e-3;
/// Most quads along each side of a tessellated bilinear patch.
const MAX_BILINEAR_LEVEL: usize = 64;

/// Triangle `t` of `mesh` as a mesh of its own: its three vertices with their attributes.
fn single_triangle(mesh: &TriangleMesh, t: usize) -> TriangleMesh {
    TriangleMesh {
        indices: vec![[0, 1, 2]],
        face_colors: mesh.face_colors.as_ref().map(|f| vec![f[t]]),
        ..mesh.with_vertices(&mesh.indices[t])
    }
}

/// Whether triangle `t` of `mesh` is degenerate (it emits nothing and is never hit).
fn is_degenerate_triangle(mesh: &TriangleMesh, t: usize) -> bool {
    let [a, b, c] = mesh.triangle(t);
    lightpath::geometry::triangle::is_degenerate(a, b, c)
}

/// pbrt's texture coordinates in lightpath's convention: pbrt's image textures read row
/// `(1 − v)·height` from the top, lightpath's read row `v·height`, so `v` flips.
pub fn pbrt_uv(u: f64, v: f64) -> Vec2 {
    Vec2::new(u as f32, (1.0 - v) as f32)
}

/// A tessellated shape in object space.
pub struct ObjectMesh {
    /// The triangles.
    pub mesh: TriangleMesh,
    /// The mesh comes from an analytic surface (its normals are the surface's), so
    /// `ReverseOrientation` flips its normals; otherwise vertex normals decide the front.
    pub analytic: bool,
}

/// One vertex of a parametric surface at parameters (s, t) ∈ [0, 1]².
struct Vertex {
    p: DVec3,
    n: Option<DVec3>,
    /// pbrt's (u, v).
    uv: DVec2,
}

/// Appends to `mesh` the `nu × nv` quads of a parametric surface, vertex (i, j) at
/// `at(i/nu, j/nv)`, each quad split into two triangles wound counter-clockwise about
/// ∂p/∂s × ∂p/∂t. With `closed`, the column s = 1 reuses the positions and normals of s = 0
/// (a full turn: the seam's vertices are bit-identical, so rays cannot slip through it).
/// Triangles of zero area (at poles, or at a disk's centre) are dropped.
fn grid(mesh: &mut TriangleMesh, nu: usize, nv: usize, closed: bool, at: impl Fn(f64, f64) -> Vertex) {
    let base = mesh.positions.len() as u32;
    for i in 0..=nu {
        for j in 0..=nv {
            let (s, t) = (i as f64 / nu as f64, j as f64 / nv as f64);
            let v = at(s, t);
            let (p, n) = if closed && i == nu {
                let first = at(0.0, t);
                (first.p, first.n)
            } else {
                (v.p, v.n)
            };
            mesh.positions.push(p.as_vec3());
            if let (Some(ns), Some(n)) = (&mut mesh.normals, n) {
                ns.push(n.normalize_or_zero().as_vec3());
            }
            mesh.uvs.get_or_insert_with(Vec::new).push(pbrt_uv(v.uv.x, v.uv.y));
        }
    }
    let index = |i: usize, j: usize| base + (i * (nv + 1) + j) as u32;
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1));
            for tri in [[a, b, c], [a, c, d]] {
                let [p0, p1, p2] = tri.map(|k| mesh.positions[k as usize]);
                if (p1 - p0).cross(p2 - p0) != glam::Vec3::ZERO {
                    mesh.indices.push(tri);
                }
            }
        }
    }
}

/// Segments for an arc of `phi_max` radians.
fn segments(phi_max: f64) -> usize {
    ((SEGMENTS_PER_TURN as f64 * phi_max / TAU).ceil() as usize).max(1)
}

/// Scales a tessellation inscribed in a curved surface away from the z axis (x and y; z too
/// when `with_z`) until its area is the surface's `exact` area; the area grows with the scale
/// `k` as `k^exponent` (2 for a disk, or a sphere scaled in all axes; 1 for a tube).
fn match_area(mesh: &mut TriangleMesh, exact: f64, exponent: i32, with_z: bool) {
    let area = crate::mesh::primitives::mesh_area(mesh);
    if area <= 0.0 {
        return;
    }
    let k = (exact / area).powf(1.0 / exponent as f64) as f32;
    for p in &mut mesh.positions {
        p.x *= k;
        p.y *= k;
        if with_z {
            p.z *= k;
        }
    }
}

fn empty(with_normals: bool) -> TriangleMesh {
    TriangleMesh { normals: with_normals.then(Vec::new), uvs: Some(Vec::new()), ..Default::default() }
}

/// A parameter that must be finite, and positive when `positive`.
fn checked(params: &Params, name: &str, default: f64, positive: bool, at: &Location) -> Result<f64> {
    let v = params.float(name, default)?;
    if !v.is_finite() || (positive && v <= 0.0) {
        let need = if positive { "positive and finite" } else { "finite" };
        return Err(LoadError::invalid(at, format!("\"{name}\" must be {need}, found {v}")));
    }
    Ok(v)
}

/// pbrt's `phimax` in radians (degrees in the file, clamped to [0, 360] as pbrt does); 0 is
/// refused (the shape would be empty).
fn phi_max(params: &Params, at: &Location) -> Result<f64> {
    let phi = checked(params, "phimax", 360.0, true, at)?;
    Ok(phi.min(360.0).to_radians())
}

/// `disk`: the annulus `innerradius ≤ r ≤ radius` at z = `height`, φ from 0 to `phimax`,
/// front face +z; uv = (φ/φmax, (radius − r)/(radius − innerradius)).
pub fn disk(params: &Params, at: &Location) -> Result<ObjectMesh> {
    let h = checked(params, "height", 0.0, false, at)?;
    let r = checked(params, "radius", 1.0, true, at)?;
    let ri = checked(params, "innerradius", 0.0, false, at)?;
    if !(0.0..r).contains(&ri) {
        return Err(LoadError::invalid(at, format!("disk: \"innerradius\" {ri} must be in [0, radius {r})")));
    }
    let phi = phi_max(params, at)?;
    let mut mesh = empty(false);
    grid(&mut mesh, segments(phi), 1, phi == TAU, |s, t| {
        let (sin, cos) = (s * phi).sin_cos();
        let rho = r - t * (r - ri);
        Vertex { p: DVec3::new(rho * cos, rho * sin, h), n: None, uv: DVec2::new(s, t) }
    });
    match_area(&mut mesh, 0.5 * phi * (r * r - ri * ri), 2, false);
    Ok(ObjectMesh { mesh, analytic: true })
}

/// `cylinder`: the tube of `radius` about z from `zmin` to `zmax`, φ from 0 to `phimax`,
/// normals outward; uv = (φ/φmax, (z − zmin)/(zmax − zmin)).
pub fn cylinder(params: &Params, at: &Location) -> Result<ObjectMesh> {
    let r = checked(params, "radius", 1.0, true, at)?;
    let (z0, z1) = (checked(params, "zmin", -1.0, false, at)?, checked(params, "zmax", 1.0, false, at)?);
    let (z0, z1) = (z0.min(z1), z0.max(z1));
    if z0 == z1 {
        return Err(LoadError::invalid(at, "cylinder: \"zmin\" and \"zmax\" must differ"));
    }
    let phi = phi_max(params, at)?;
    let mut mesh = empty(true);
    grid(&mut mesh, segments(phi), 1, phi == TAU, |s, t| {
        let (sin, cos) = (s * phi).sin_cos();
        let z = z0 + t * (z1 - z0);
        Vertex { p: DVec3::new(r * cos, r * sin, z), n: Some(DVec3::new(cos, sin, 0.0)), uv: DVec2::new(s, t) }
    });
    match_area(&mut mesh, phi * r * (z1 - z0), 1, false);
    Ok(ObjectMesh { mesh, analytic: true })
}

/// Where `zmin`, `zmax` and `phimax` cut a sphere (radians for φ).
pub struct SphereCut {
    z0: f64,
    z1: f64,
    phi: f64,
}

/// The parameters of a `sphere`: radius, and the cut when `zmin`/`zmax`/`phimax` cut it (pbrt
/// clamps the z range to the sphere); `None` for the whole sphere.
pub fn sphere_cut(params: &Params, at: &Location) -> Result<(f64, Option<SphereCut>)> {
    let r = checked(params, "radius", 1.0, true, at)?;
    let z0 = checked(params, "zmin", -r, false, at)?;
    let z1 = checked(params, "zmax", r, false, at)?;
    let (z0, z1) = (z0.min(z1).clamp(-r, r), z0.max(z1).clamp(-r, r));
    if z0 == z1 {
        return Err(LoadError::invalid(at, "sphere: \"zmin\" and \"zmax\" leave nothing of the sphere"));
    }
    let phi = phi_max(params, at)?;
    let whole = z0 == -r && z1 == r && phi == TAU;
    Ok((r, (!whole).then_some(SphereCut { z0, z1, phi })))
}

/// A sphere of radius `r` cut to `z0 ≤ z ≤ z1` and `φ ≤ phi`: pbrt's uv = (φ/φmax,
/// (θ − θ(zmin))/(θ(zmax) − θ(zmin))), normals outward.
pub fn partial_sphere(r: f64, &SphereCut { z0, z1, phi }: &SphereCut) -> ObjectMesh {
    let (theta0, theta1) = ((z0 / r).clamp(-1.0, 1.0).acos(), (z1 / r).clamp(-1.0, 1.0).acos());
    let rows = ((SPHERE_ROWS as f64 * (theta0 - theta1) / PI).ceil() as usize).max(1);
    let mut mesh = empty(true);
    grid(&mut mesh, segments(phi), rows, phi == TAU, |s, t| {
        let theta = theta0 + t * (theta1 - theta0);
        let (sin_phi, cos_phi) = (s * phi).sin_cos();
        let n = DVec3::new(theta.sin() * cos_phi, theta.sin() * sin_phi, theta.cos());
        Vertex { p: n * r, n: Some(n), uv: DVec2::new(s, t) }
    });
    match_area(&mut mesh, phi * r * (z1 - z0), 2, true);
    ObjectMesh { mesh, analytic: true }
}

impl Params {
    /// A list of `D`-vectors (points, normals, uvs), one per vertex when `count` is given.
    pub(super) fn vectors<const D: usize>(
        &self,
        name: &str,
        count: Option<usize>,
    ) -> Result<Option<(Vec<[f64; D]>, Location)>> {
        let Some((v, loc)) = self.numbers(name)? else { return Ok(None) };
        if !v.len().is_multiple_of(D) || count.is_some_and(|n| v.len() != D * n) {
            let per = count.map_or(String::new(), |n| format!(" for each of the {n} points"));
            return Err(LoadError::invalid(loc, format!("\"{name}\" must hold {D} numbers{per}")));
        }
        Ok(Some((v.chunks_exact(D).map(|c| std::array::from_fn(|i| c[i])).collect(), loc.clone())))
    }

    /// Vertex indices: a multiple of `per` values, each below `n`; `None` when absent.
    pub(super) fn indices(&self, per: usize, n: usize) -> Result<Option<Vec<usize>>> {
        let Some((v, loc)) = self.numbers("indices")? else { return Ok(None) };
        if !v.len().is_multiple_of(per) || v.iter().any(|&i| !(i >= 0.0 && i.fract() == 0.0 && (i as usize) < n)) {
            return Err(LoadError::invalid(
                loc,
                format!("\"indices\" must hold {per} integers per primitive, each below the {n} points"),
            ));
        }
        Ok(Some(v.iter().map(|&i| i as usize).collect()))
    }
}

/// `bilinearmesh`: bilinear patches, tessellated (see the module docs).
pub fn bilinear_mesh(params: &Params, at: &Location) -> Result<ObjectMesh> {
    let (p, _) =
        params.vectors::<3>("P", None)?.ok_or_else(|| LoadError::invalid(at, "bilinearmesh needs \"point3 P\""))?;
    let n = p.len();
    let indices = match params.indices(4, n)? {
        Some(i) => i,
        None if n == 4 => vec![0, 1, 2, 3],
        None => return Err(LoadError::invalid(at, "bilinearmesh without \"indices\" needs exactly 4 points")),
    };
    let normals = params.vectors::<3>("N", Some(n))?.map(|(v, _)| v);
    let uvs = params.vectors::<2>("uv", Some(n))?.map(|(v, _)| v);
    let mut mesh = empty(normals.is_some());
    for patch in indices.chunks_exact(4) {
        let [p00, p10, p01, p11] = [0, 1, 2, 3].map(|k| DVec3::from(p[patch[k]]));
        let bilerp = |a: DVec3, b: DVec3, c: DVec3, d: DVec3, s: f64, t: f64| {
            (1.0 - t) * ((1.0 - s) * a + s * b) + t * ((1.0 - s) * c + s * d)
        };
        let size = (p10 - p00).length().max((p01 - p00).length()).max((p11 - p00).length());
        let twist = (p00 - p10 - p01 + p11).length();
        let level = if size > 0.0 { (twist / (4.0 * BILINEAR_TOLERANCE * size)).sqrt().ceil() as usize } else { 1 };
        let level = level.clamp(1, MAX_BILINEAR_LEVEL);
        let corner_normals = normals.as_ref().map(|ns| [0, 1, 2, 3].map(|k| DVec3::from(ns[patch[k]])));
        let corner_uvs = uvs.as_ref().map(|uv| [0, 1, 2, 3].map(|k| DVec2::from(uv[patch[k]]).extend(0.0)));
        grid(&mut mesh, level, level, false, |s, t| {
            let n = corner_normals.map(|[a, b, c, d]| bilerp(a, b, c, d, s, t));
            let uv = corner_uvs.map_or(DVec2::new(s, t), |[a, b, c, d]| bilerp(a, b, c, d, s, t).truncate());
            Vertex { p: bilerp(p00, p10, p01, p11, s, t), n, uv }
        });
    }
    Ok(ObjectMesh { mesh, analytic: false })
}

/// `loopsubdiv`: `P` and `indices` subdivided `levels` times (default 3) onto Loop's limit
/// surface, with its normals (`loop_subdiv`).
fn loop_subdivision(ty: &Token, params: &Params) -> Result<TriangleMesh> {
    let (p, _) =
        params.vectors::<3>("P", None)?.ok_or_else(|| LoadError::invalid(&ty.loc, "loopsubdiv needs \"point3 P\""))?;
    let indices = params
        .indices(3, p.len())?
        .ok_or_else(|| LoadError::invalid(&ty.loc, "loopsubdiv needs \"integer indices\""))?;
    let levels = params.float("levels", 3.0)?;
    // Each level quadruples the triangles: 10 levels of one triangle are a million.
    if !(0.0..=10.0).contains(&levels) || levels.fract() != 0.0 {
        let loc = params.find("levels").map_or(ty.loc.clone(), |p| p.loc.clone());
        return Err(LoadError::invalid(
            &loc,
            format!("loopsubdiv \"levels\" must be a whole number in [0, 10], found {levels}"),
        ));
    }
    let triangles: Vec<[usize; 3]> = indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
    if triangles.len() << (2 * levels as u32) > 1 << 26 {
        return Err(LoadError::invalid(
            &ty.loc,
            format!("loopsubdiv: {} triangles at {levels} levels are too many", triangles.len()),
        ));
    }
    let positions: Vec<DVec3> = p.into_iter().map(DVec3::from).collect();
    let sub = super::loop_subdiv::loop_subdivide(&positions, &triangles, levels as u32)
        .map_err(|e| LoadError::invalid(&ty.loc, format!("loopsubdiv: {e}")))?;
    Ok(TriangleMesh {
        positions: sub.positions.iter().map(|p| p.as_vec3()).collect(),
        normals: Some(sub.normals.iter().map(|n| n.normalize_or_zero().as_vec3()).collect()),
        indices: sub.triangles,
        ..Default::default()
    })
}

/// pbrt's materials shade both sides; an alpha is Mitsuba's mask around them.
/// A quadratic Bézier's control points as the cubic's that traces it (degree elevation).
fn elevate([q0, q1, q2]: [Vec3; 3]) -> [Vec3; 4] {
    [q0, q0 + (q1 - q0) * (2.0 / 3.0), q2 + (q1 - q2) * (2.0 / 3.0), q2]
}

fn surface_material(st: &GraphicsState, alpha: Option<Texture>) -> MaterialDesc {
    match alpha {
        Some(opacity) => MaterialDesc::one_sided(BsdfDesc::Mask {
            opacity,
            material: Box::new(MaterialDesc::either_side(st.material.bsdf.clone())),
        }),
        None => MaterialDesc::either_side(st.material.bsdf.clone()),
    }
}

impl Loader {
    /// `Shape`: the mesh in world space with pbrt's front faces, its material (on both sides, in a
    /// mask for `alpha`) and the current area light, added to the scene or to the object being
    /// defined.
    /// A shape whose start and end transforms differ: made in its object space as a group of
    /// its own (which no object name can reach), placed by an instance that moves from the one transform to the other
    /// (pbrt-v4's `AnimatedPrimitive`). A moving area light, curve, or shape inside an object
    /// definition is refused.
    fn moving_shape(&mut self, ty: &Token, params: &Params, dir: &Path) -> Result<()> {
        let refuse = |what: &str| Err(LoadError::unsupported(&ty.loc, format!("{what} with an animated transform")));
        if self.open_object.is_some() {
            return refuse("a shape inside ObjectBegin");
        }
        if ty.text == "curve" {
            return refuse("a curve");
        }
        if self.st().area_light.is_some() {
            return refuse("an area light (as in pbrt-v4)");
        }
        let name = format!("moving shape at {}", ty.loc);
        let saved = self.st().clone();
        let st = self.st();
        (st.ctm, st.ctm_end) = (DMat4::IDENTITY, DMat4::IDENTITY);
        self.open_object = Some((name.clone(), ObjectDefinition { shapes: Vec::new() }));
        let made = self.shape(ty, params, dir);
        let (_, definition) = self.open_object.take().expect("set above");
        *self.st() = saved.clone();
        made?;
        let (to_world, end, loc) = (saved.ctm, Some(saved.ctm_end), ty.loc.clone());
        self.instances.push(InstanceUse { name, own: Some(definition.shapes), to_world, end, loc });
        Ok(())
    }

    pub(super) fn shape(&mut self, ty: &Token, params: &Params, dir: &Path) -> Result<()> {
        if self.ctm_moves() {
            return self.moving_shape(ty, params, dir);
        }
        let st = self.st().clone();
        // The object-space mesh, and for a whole sphere the object-to-world of the analytic
        // parameterisation (`Parameterization::Sphere`, whose uv is pbrt's sphere uv).
        let mut sphere = None;
        let ObjectMesh { mut mesh, analytic } = match ty.text.as_str() {
            "trianglemesh" => ObjectMesh { mesh: self.triangle_mesh(ty, params)?, analytic: false },
            "plymesh" => {
                let name = params
                    .string("filename")?
                    .ok_or_else(|| LoadError::invalid(&ty.loc, "plymesh needs \"string filename\""))?;
                let path = dir.join(&name);
                let data = super::read_file(&path, &ty.loc)?;
                for unsupported in ["displacement", "edgelength"] {
                    if let Some(p) = params.find(unsupported) {
                        self.warnings.push(format!(
                            "{}: plymesh: \"{}\" (displacement) is not supported; the mesh is not displaced",
                            p.loc, p.name
                        ));
                    }
                }
                let mut mesh = crate::mesh::ply::parse_ply(&data, &path)?;
                // The PLY file holds pbrt's uv; lightpath stores them as `pbrt_uv` does.
                mesh.uvs.iter_mut().flatten().for_each(|uv| uv.y = 1.0 - uv.y);
                ObjectMesh { mesh, analytic: false }
            }
            "sphere" => match sphere_cut(params, &ty.loc)? {
                // A whole sphere that does not emit joins the others (`spheres::place`).
                (r, None) if st.area_light.is_none() && self.open_object.is_none() => {
                    let alpha = self.opacity(params)?;
                    let surface = InstanceSurface {
                        material: surface_material(&st, alpha),
                        media: self.shape_media(&st, &ty.loc)?,
                    };
                    let to_world = st.ctm * DMat4::from_scale(DVec3::splat(r));
                    let flip = st.reverse_orientation;
                    self.spheres.push(spheres::Sphere { name: ty.loc.to_string(), to_world, flip, surface });
                    return Ok(());
                }
                (r, None) => {
                    let mut m = crate::mesh::primitives::sphere();
                    m.transform(&Mat4::from_scale(Vec3::splat(r as f32)));
                    sphere = Some((st.ctm * DMat4::from_scale(DVec3::splat(r))).as_mat4());
                    ObjectMesh { mesh: m, analytic: true }
                }
                (r, Some(cut)) => partial_sphere(r, &cut),
            },
            "disk" => disk(params, &ty.loc)?,
            "cylinder" => cylinder(params, &ty.loc)?,
            "bilinearmesh" => bilinear_mesh(params, &ty.loc)?,
            "loopsubdiv" => ObjectMesh { mesh: loop_subdivision(ty, params)?, analytic: false },
            "curve" => return self.curve(ty, params, &st),
            other => {
                return Err(LoadError::unsupported(
                    &ty.loc,
                    format!("Shape \"{other}\" (supported: {SUPPORTED_SHAPES})"),
                ))
            }
        };
        mesh.transform(&st.ctm.as_mat4());
        match &mesh.normals {
            // ReverseOrientation flips an analytic surface's normal (pbrt's `reverseOrientation`
            // of its shapes), the shading normals with it.
            _ if analytic => {
                if st.reverse_orientation {
                    mesh.flip_normals();
                }
            }
            // pbrt-v4 turns a triangle's geometric normal toward its shading normals, so the
            // front face (where an area light emits) is the normals' side.
            Some(ns) => {
                for t in &mut mesh.indices {
                    let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
                    let n = ns[t[0] as usize] + ns[t[1] as usize] + ns[t[2] as usize];
                    if (b - a).cross(c - a).dot(n) < 0.0 {
                        t.swap(1, 2);
                    }
                }
            }
            // Otherwise the winding decides (`transform` keeps it for mirroring transforms,
            // as pbrt's handedness flip does), reversed by ReverseOrientation.
            None => {
                if st.reverse_orientation {
                    mesh.flip_winding();
                }
            }
        }
        let alpha = self.opacity(params)?;
        // pbrt-v4 makes one light per triangle and normalises `power` by each one's own area,
        // so every triangle of a mesh emits Φ: split such a mesh into its triangles.
        if let Some(l) = st.area_light.as_ref().filter(|l| l.power.is_some() && self.open_object.is_none()) {
            if sphere.is_none() && mesh.triangle_count() > 1 {
                self.warnings.push(format!(
                    "{}: \"power\" on a mesh of {} triangles: each triangle emits it (pbrt-v4's rule)",
                    l.loc,
                    mesh.triangle_count()
                ));
                for t in (0..mesh.triangle_count()).filter(|&t| !is_degenerate_triangle(&mesh, t)) {
                    self.add_shape(ty, &st, single_triangle(&mesh, t), None, alpha.clone())?;
                }
                return Ok(());
            }
        }
        self.add_shape(ty, &st, mesh, sphere, alpha)
    }

    /// Pushes one shape with the state's material and area light.
    fn add_shape(
        &mut self,
        ty: &Token,
        st: &GraphicsState,
        mesh: TriangleMesh,
        sphere: Option<Mat4>,
        alpha: Option<Texture>,
    ) -> Result<()> {
        let emission = match &st.area_light {
            Some(_) if self.open_object.is_some() => {
                // pbrt-v4 ignores area lights in object definitions, with this warning.
                self.warnings.push(format!(
                    "{}: area lights are not supported with object instancing; the shape does not emit",
                    ty.loc
                ));
                None
            }
            Some(l) => {
                let constant_alpha = alpha.as_ref().map_or(Some(1.0), |a| a.constant().map(|c| c.r));
                if constant_alpha == Some(0.0) {
                    self.warnings.push(format!(
                        "{}: an area light with alpha 0 is invisible in pbrt-v4 but still lights the scene; here \
                         it emits nothing",
                        ty.loc
                    ));
                }
                // pbrt's alpha test lets a ray through with probability 1 − α, so the emission
                // seen (by rays and by light samples alike) is α·L on average.
                let radiance = l.radiance(crate::mesh::primitives::mesh_area(&mesh), constant_alpha.unwrap_or(1.0))?;
                Some(match (&alpha, constant_alpha) {
                    (Some(a), None) => Texture::Product(Arc::new(Product { a: radiance, b: a.clone() })),
                    _ => radiance,
                })
            }
            None => None,
        };
        let material = surface_material(st, alpha);
        let media = self.shape_media(st, &ty.loc)?;
        let shape = ShapeDesc {
            // pbrt's corner uvs where a mesh has none (tessellated shapes carry their own).
            parameterization: match sphere {
                Some(to_world) => Parameterization::Sphere { to_world },
                None if mesh.uvs.is_none() => Parameterization::CornerUv,
                None => Parameterization::Mesh,
            },
            name: ty.loc.to_string(),
            mesh,
            material,
            two_sided_emission: emission.is_some() && st.area_light.as_ref().is_some_and(|l| l.two_sided),
            emission,
            media,
        };
        match &mut self.open_object {
            Some((_, def)) => def.shapes.push(shape),
            None => self.shapes.push(shape),
        }
        Ok(())
    }

    /// `curve`: pbrt-v4's curves (`P`; `basis` "bezier" or "bspline"; `degree` 3 or 2; `width`,
    /// or `width0` to `width1` along the curve) as round tubes of that diameter (see
    /// `lightpath::geometry::curve`), scaled with the transform (by the cube root of its
    /// determinant). pbrt's `cylinder` type is such a tube, shaded as round; its default
    /// `flat` and its `ribbon` type are ribbons that pbrt turns to face each ray, whose
    /// silhouettes the tube has, but not their shading (a warning says so, once). u runs along
    /// the whole curve, as in pbrt.
    fn curve(&mut self, ty: &Token, params: &Params, st: &GraphicsState) -> Result<()> {
        let (points, loc) =
            params.vectors::<3>("P", None)?.ok_or_else(|| LoadError::invalid(&ty.loc, "curve needs \"point3 P\""))?;
        let degree = params.float("degree", 3.0)?;
        let basis = params.string("basis")?.unwrap_or_else(|| "bezier".into());
        let kind = params.string("type")?.unwrap_or_else(|| "flat".into());
        let width = params.float("width", 1.0)?;
        let (w0, w1) = (params.float("width0", width)?, params.float("width1", width)?);
        let _ = (params.find("splitdepth"), params.find("N"));
        let bad = |m: String| Err(LoadError::invalid(&ty.loc, format!("curve: {m}")));
        if degree != 2.0 && degree != 3.0 {
            return bad(format!("\"degree\" must be 2 or 3, found {degree}"));
        }
        if !(w0.is_finite() && w1.is_finite() && w0 >= 0.0 && w1 >= 0.0 && w0.max(w1) > 0.0) {
            return bad(format!("widths {w0} and {w1} must be finite, ≥ 0 and not both 0"));
        }
        let d = degree as usize;
        let n = points.len();
        let segments = match basis.as_str() {
            "bezier" if n > d && (n - 1) % d == 0 => (n - 1) / d,
            "bspline" if n > d => n - d,
            "bezier" | "bspline" => {
                return Err(LoadError::invalid(
                    &loc,
                    format!("{n} control points do not make {basis} segments of degree {d}"),
                ))
            }
            other => return bad(format!("unknown basis \"{other}\" (bezier or bspline)")),
        };
        match kind.as_str() {
            "cylinder" => {}
            "flat" | "ribbon" => {
                if !self.warned_flat_curves {
                    self.warned_flat_curves = true;
                    self.warnings.push(format!(
                        "{}: curves of type \"{kind}\" (ribbons pbrt turns to face each ray) are rendered as round \
                         tubes of the same width, shaded as round",
                        ty.loc
                    ));
                }
            }
            other => return bad(format!("unknown type \"{other}\" (flat, cylinder or ribbon)")),
        }
        if st.area_light.is_some() || st.material.interior.is_some() {
            return Err(LoadError::unsupported(&ty.loc, "curves that emit or have a subsurface material"));
        }
        if self.open_object.is_some() {
            return Err(LoadError::unsupported(&ty.loc, "curves inside ObjectBegin (instanced curves)"));
        }
        let scale = st.ctm.determinant().abs().cbrt() as f32;
        let p: Vec<Vec3> = points.iter().map(|&c| st.ctm.transform_point3(DVec3::from(c)).as_vec3()).collect();
        let mut out = Vec::with_capacity(segments);
        for i in 0..segments {
            // The segment's cubic Bézier control points.
            let bezier: [Vec3; 4] = match (basis.as_str(), d) {
                ("bezier", 3) => [p[3 * i], p[3 * i + 1], p[3 * i + 2], p[3 * i + 3]],
                ("bezier", _) => elevate([p[2 * i], p[2 * i + 1], p[2 * i + 2]]),
                (_, 3) => CurveSegment::bspline([p[i], p[i + 1], p[i + 2], p[i + 3]], [0.0; 4], [0.0, 1.0]).p,
                // A uniform quadratic B-spline span as a quadratic Bézier: its ends at the
                // midpoints of the control polygon's legs.
                _ => elevate([(p[i] + p[i + 1]) / 2.0, p[i + 1], (p[i + 1] + p[i + 2]) / 2.0]),
            };
            let u = [i as f32 / segments as f32, (i + 1) as f32 / segments as f32];
            let radius = |u: f32| 0.5 * scale * (w0 as f32 + (w1 - w0) as f32 * u);
            let mut seg = CurveSegment::linear(bezier[0], bezier[3], radius(u[0]), radius(u[1]), u);
            // pbrt's curves end where their parameter does.
            (seg.p, seg.caps, seg.profile) = (bezier, [i > 0, i + 1 < segments], CurveProfile::Circles);
            out.push(seg);
        }
        let joined = (0..segments).map(|i| i > 0).collect();
        self.curves.push(CurvesDesc {
            name: ty.loc.to_string(),
            segments: out,
            joined,
            material: MaterialDesc::either_side(st.material.bsdf.clone()),
        });
        Ok(())
    }

    /// A shape's `alpha`, the opacity of pbrt's stochastic alpha test (a hit is kept with
    /// probability α): a constant below 1, or a float texture; `None` when opaque (1 and
    /// above).
    fn opacity(&mut self, params: &Params) -> Result<Option<Texture>> {
        let Some(p) = params.find("alpha") else { return Ok(None) };
        if p.ty == "texture" {
            let t = self.float_texture(params, "alpha", 1.0)?;
            return Ok(t.constant().filter(|c| c.max_component() >= 1.0).is_none().then_some(t));
        }
        let a = params.float("alpha", 1.0)?;
        if !a.is_finite() {
            return Err(LoadError::invalid(&p.loc, format!("\"alpha\" must be finite, found {a}")));
        }
        Ok((a < 1.0).then(|| Texture::value(a.max(0.0) as f32)))
    }

    /// `trianglemesh`: `P`, `indices` (optional for a single triangle), per-vertex `N` and
    /// `uv`; `S` (tangents) and `faceIndices` (for Ptex lookups) are read and ignored, with a
    /// warning.
    fn triangle_mesh(&mut self, ty: &Token, params: &Params) -> Result<TriangleMesh> {
        let (p, _) = params
            .vectors::<3>("P", None)?
            .ok_or_else(|| LoadError::invalid(&ty.loc, "trianglemesh needs \"point3 P\""))?;
        let n = p.len();
        let indices = match params.indices(3, n)? {
            Some(i) => i,
            None if n == 3 => vec![0, 1, 2],
            None => return Err(LoadError::invalid(&ty.loc, "trianglemesh without indices needs exactly 3 points")),
        };
        let to_vec3 = |v: Vec<[f64; 3]>| v.into_iter().map(|c| DVec3::from(c).as_vec3()).collect::<Vec<_>>();
        let normals = params.vectors::<3>("N", Some(n))?.map(|(v, _)| to_vec3(v));
        let uvs = params.vectors::<2>("uv", Some(n))?.map(|(v, _)| v.into_iter().map(|[u, v]| pbrt_uv(u, v)).collect());
        if let Some((_, loc)) = params.vectors::<3>("S", Some(n))? {
            self.warnings.push(format!("{loc}: trianglemesh: tangents \"S\" are not supported and are ignored"));
        }
        if let Some((f, loc)) = params.numbers("faceIndices")? {
            if f.len() != indices.len() / 3 {
                return Err(LoadError::invalid(loc, "\"faceIndices\" must hold one value per triangle"));
            }
            self.warnings.push(format!(
                "{loc}: trianglemesh: \"faceIndices\" (for Ptex textures) are not supported and are ignored"
            ));
        }
        Ok(TriangleMesh {
            positions: to_vec3(p),
            normals,
            uvs,
            indices: indices.chunks_exact(3).map(|t| [t[0] as u32, t[1] as u32, t[2] as u32]).collect(),
            ..Default::default()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The grid winds its triangles about ∂p/∂s × ∂p/∂t and drops degenerate ones.
    #[test]
    fn grid_orientation_and_degenerate_triangles() {
        let mut m = empty(false);
        // A fan around the origin (t = 1 collapses onto the centre): only the outer
        // triangles survive, all facing +z.
        grid(&mut m, 4, 1, true, |s, t| {
            let (sin, cos) = (s * TAU).sin_cos();
            Vertex { p: DVec3::new((1.0 - t) * cos, (1.0 - t) * sin, 0.0), n: None, uv: DVec2::new(s, t) }
        });
        assert_eq!(m.indices.len(), 4);
        for t in 0..4 {
            let [a, b, c] = m.triangle(t);
            assert!((b - a).cross(c - a).z > 0.0);
        }
        // Closed: the last column's positions are the first's, bit for bit.
        assert_eq!(m.positions[0], m.positions[8]);
        assert_eq!(m.uvs.as_ref().unwrap()[8], Vec2::new(1.0, 1.0));
    }
}
