//! pbrt's `loopsubdiv` shape: Loop subdivision of a triangle mesh (Loop 1987, "Smooth
//! Subdivision Surfaces Based on Triangles"), `levels` times, with the vertices then moved to
//! their limit positions and given the limit surface's normals, as pbrt-v4's `LoopSubdivide`
//! (after pbrt-v3 §3.8) computes them:
//!
//! - even (old) vertices: interior ones `(1 − nβ) v + β Σ ring`, β = 1/16 for valence 6
//!   (regular), else 3/16 for valence 3 and 3/(8n) otherwise; boundary ones
//!   `3/4 v + 1/8 (ends of the boundary ring)`;
//! - odd (edge) vertices: `3/8 (a + b) + 1/8 (c + d)` with c, d the opposite corners of the two
//!   faces, `1/2 (a + b)` on a boundary edge;
//! - limit positions: the one-ring rule with γ = 1/(n + 3/(8β)), or the boundary rule with
//!   1/5 for boundary vertices; normals the cross product of the two tangents of the limit
//!   surface (pbrt's weights for interior and boundary one-rings).
//!
//! Vertices are indices into arrays; a face knows its three corners, its three neighbours
//! across edges (`f[i]` across the edge from corner i to corner i + 1) and, once split, its
//! four children (child i at corner i, child 3 in the middle).

use glam::DVec3;
use std::collections::HashMap;
use std::f64::consts::PI;

const NONE: usize = usize::MAX;

fn next(i: usize) -> usize {
    (i + 1) % 3
}

fn prev(i: usize) -> usize {
    (i + 2) % 3
}

/// A vertex; after a refinement, vertex i of the old mesh is (moved) vertex i of the new one.
#[derive(Clone, Copy)]
struct Vertex {
    p: DVec3,
    start_face: usize,
    regular: bool,
    boundary: bool,
}

#[derive(Clone, Copy)]
struct Face {
    v: [usize; 3],
    f: [usize; 3],
    children: [usize; 4],
}

struct Mesh {
    vertices: Vec<Vertex>,
    faces: Vec<Face>,
}

/// An undirected edge, its vertices in increasing order.
fn edge(a: usize, b: usize) -> (usize, usize) {
    (a.min(b), a.max(b))
}

/// β of the one-ring rule for valence `n`.
fn beta(n: usize) -> f64 {
    if n == 3 {
        3.0 / 16.0
    } else {
        3.0 / (8.0 * n as f64)
    }
}

/// γ of the limit-position rule for valence `n`.
fn loop_gamma(n: usize) -> f64 {
    1.0 / (n as f64 + 3.0 / (8.0 * beta(n)))
}

impl Mesh {
    fn vnum(&self, face: usize, vert: usize) -> usize {
        self.faces[face].v.iter().position(|&v| v == vert).expect("the vertex is a corner of the face")
    }
    fn next_face(&self, face: usize, vert: usize) -> usize {
        self.faces[face].f[self.vnum(face, vert)]
    }
    fn prev_face(&self, face: usize, vert: usize) -> usize {
        self.faces[face].f[prev(self.vnum(face, vert))]
    }
    fn next_vert(&self, face: usize, vert: usize) -> usize {
        self.faces[face].v[next(self.vnum(face, vert))]
    }
    fn prev_vert(&self, face: usize, vert: usize) -> usize {
        self.faces[face].v[prev(self.vnum(face, vert))]
    }
    /// The corner of `face` that is neither `a` nor `b`.
    fn other_vert(&self, face: usize, a: usize, b: usize) -> usize {
        *self.faces[face].v.iter().find(|&&v| v != a && v != b).expect("a triangle has a third corner")
    }

    /// The number of edges at `vert` (for a boundary vertex, faces + 1).
    fn valence(&self, vert: usize) -> usize {
        let v = &self.vertices[vert];
        let mut f = v.start_face;
        let mut n = 1;
        if !v.boundary {
            loop {
                f = self.next_face(f, vert);
                if f == v.start_face {
                    return n;
                }
                n += 1;
            }
        }
        loop {
            f = self.next_face(f, vert);
            if f == NONE {
                break;
            }
            n += 1;
        }
        f = v.start_face;
        loop {
            f = self.prev_face(f, vert);
            if f == NONE {
                break;
            }
            n += 1;
        }
        n + 1
    }

    /// The neighbours of `vert` in order around it (for a boundary vertex, from one boundary
    /// neighbour to the other).
    fn one_ring(&self, vert: usize) -> Vec<DVec3> {
        let v = &self.vertices[vert];
        let mut ring = Vec::new();
        let mut face = v.start_face;
        if !v.boundary {
            loop {
                ring.push(self.vertices[self.next_vert(face, vert)].p);
                face = self.next_face(face, vert);
                if face == v.start_face {
                    return ring;
                }
            }
        }
        loop {
            let f2 = self.next_face(face, vert);
            if f2 == NONE {
                break;
            }
            face = f2;
        }
        ring.push(self.vertices[self.next_vert(face, vert)].p);
        while face != NONE {
            ring.push(self.vertices[self.prev_vert(face, vert)].p);
            face = self.prev_face(face, vert);
        }
        ring
    }

    fn weight_one_ring(&self, vert: usize, beta: f64) -> DVec3 {
        let ring = self.one_ring(vert);
        let p = self.vertices[vert].p * (1.0 - ring.len() as f64 * beta);
        ring.iter().fold(p, |p, &r| p + r * beta)
    }

    fn weight_boundary(&self, vert: usize, beta: f64) -> DVec3 {
        let ring = self.one_ring(vert);
        self.vertices[vert].p * (1.0 - 2.0 * beta) + ring[0] * beta + ring[ring.len() - 1] * beta
    }

    /// One level of subdivision: every face into four.
    fn refine(&self) -> Mesh {
        let mut vertices: Vec<Vertex> = Vec::with_capacity(self.vertices.len() * 4);
        for (i, v) in self.vertices.iter().enumerate() {
            // Even vertices keep their place (index i) in the new mesh.
            let p = if !v.boundary {
                self.weight_one_ring(i, if v.regular { 1.0 / 16.0 } else { beta(self.valence(i)) })
            } else {
                self.weight_boundary(i, 1.0 / 8.0)
            };
            vertices.push(Vertex { p, start_face: NONE, regular: v.regular, boundary: v.boundary });
        }
        let mut faces: Vec<Face> = Vec::with_capacity(self.faces.len() * 4);
        let mut split: Vec<Face> = self.faces.clone();
        for f in split.iter_mut() {
            let first = faces.len();
            f.children = [first, first + 1, first + 2, first + 3];
            faces.extend([Face { v: [NONE; 3], f: [NONE; 3], children: [NONE; 4] }; 4]);
        }
        // Odd vertices, one per edge.
        let mut edge_verts: HashMap<(usize, usize), usize> = HashMap::new();
        for (fi, face) in split.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (face.v[k], face.v[next(k)]);
                edge_verts.entry(edge(a, b)).or_insert_with(|| {
                    let boundary = face.f[k] == NONE;
                    let (pa, pb) = (self.vertices[a].p, self.vertices[b].p);
                    let p = if boundary {
                        (pa + pb) * 0.5
                    } else {
                        let c = self.vertices[self.other_vert(fi, a, b)].p;
                        let d = self.vertices[self.other_vert(face.f[k], a, b)].p;
                        (pa + pb) * (3.0 / 8.0) + (c + d) * (1.0 / 8.0)
                    };
                    vertices.push(Vertex { p, start_face: face.children[3], regular: true, boundary });
                    vertices.len() - 1
                });
            }
        }
        // Even vertices start at the child face at their corner of their start face.
        for (i, v) in self.vertices.iter().enumerate() {
            let corner = self.vnum(v.start_face, i);
            vertices[i].start_face = split[v.start_face].children[corner];
        }
        // The children's neighbours and corners.
        for face in &split {
            for j in 0..3 {
                faces[face.children[3]].f[j] = face.children[next(j)];
                faces[face.children[j]].f[next(j)] = face.children[3];
                let across = |f2: usize| if f2 == NONE { NONE } else { split[f2].children[self.vnum(f2, face.v[j])] };
                faces[face.children[j]].f[j] = across(face.f[j]);
                faces[face.children[j]].f[prev(j)] = across(face.f[prev(j)]);
            }
            for j in 0..3 {
                faces[face.children[j]].v[j] = face.v[j];
                let odd = edge_verts[&edge(face.v[j], face.v[next(j)])];
                faces[face.children[j]].v[next(j)] = odd;
                faces[face.children[next(j)]].v[j] = odd;
                faces[face.children[3]].v[j] = odd;
            }
        }
        Mesh { vertices, faces }
    }

    /// The limit surface's normal at `vert` (unnormalised; pbrt's tangent weights).
    fn limit_normal(&self, vert: usize) -> DVec3 {
        let ring = self.one_ring(vert);
        let n = ring.len();
        let p = self.vertices[vert].p;
        let (s, t) = if !self.vertices[vert].boundary {
            let mut s = DVec3::ZERO;
            let mut t = DVec3::ZERO;
            for (j, &r) in ring.iter().enumerate() {
                let a = 2.0 * PI * j as f64 / n as f64;
                s += r * a.cos();
                t += r * a.sin();
            }
            (s, t)
        } else {
            let s = ring[n - 1] - ring[0];
            let t = match n {
                2 => ring[0] + ring[1] - 2.0 * p,
                3 => ring[1] - p,
                4 => -ring[0] + 2.0 * ring[1] + 2.0 * ring[2] - ring[3] - 2.0 * p,
                _ => {
                    let theta = PI / (n - 1) as f64;
                    let mut t = (ring[0] + ring[n - 1]) * theta.sin();
                    for (k, &r) in ring.iter().enumerate().take(n - 1).skip(1) {
                        t += r * ((2.0 * theta.cos() - 2.0) * (k as f64 * theta).sin());
                    }
                    -t
                }
            };
            (s, t)
        };
        s.cross(t)
    }
}

/// A subdivided mesh on its limit surface.
#[derive(Debug)]
pub(super) struct Subdivided {
    /// Limit positions.
    pub positions: Vec<DVec3>,
    /// Limit normals (unnormalised).
    pub normals: Vec<DVec3>,
    /// Triangles, as indices into both.
    pub triangles: Vec<[u32; 3]>,
}

/// The subdivided mesh of `positions` and `triangles` after `levels` steps; an error for a
/// non-manifold input (an edge of more than two triangles) or a vertex no triangle uses.
pub(super) fn loop_subdivide(positions: &[DVec3], triangles: &[[usize; 3]], levels: u32) -> Result<Subdivided, String> {
    let mut mesh = Mesh {
        vertices: positions.iter().map(|&p| Vertex { p, start_face: NONE, regular: false, boundary: false }).collect(),
        faces: triangles.iter().map(|&v| Face { v, f: [NONE; 3], children: [NONE; 4] }).collect(),
    };
    for (fi, t) in triangles.iter().enumerate() {
        if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            return Err(format!("triangle {fi} repeats a vertex"));
        }
        for &v in t {
            mesh.vertices[v].start_face = fi;
        }
    }
    if let Some(v) = mesh.vertices.iter().position(|v| v.start_face == NONE) {
        return Err(format!("vertex {v} belongs to no triangle"));
    }
    // Neighbours across shared edges; an edge seen a third time is not a manifold's.
    let mut open: HashMap<(usize, usize), (usize, usize)> = HashMap::new();
    let mut closed: std::collections::HashSet<(usize, usize)> = std::collections::HashSet::new();
    for fi in 0..triangles.len() {
        for k in 0..3 {
            let e = edge(mesh.faces[fi].v[k], mesh.faces[fi].v[next(k)]);
            if closed.contains(&e) {
                return Err(format!("the edge between vertices {} and {} has more than two triangles", e.0, e.1));
            }
            match open.remove(&e) {
                None => {
                    open.insert(e, (fi, k));
                }
                Some((f0, k0)) => {
                    mesh.faces[f0].f[k0] = fi;
                    mesh.faces[fi].f[k] = f0;
                    closed.insert(e);
                }
            }
        }
    }
    for i in 0..mesh.vertices.len() {
        let start = mesh.vertices[i].start_face;
        let mut f = start;
        let mut steps = 0;
        loop {
            f = mesh.next_face(f, i);
            steps += 1;
            if f == NONE || f == start {
                break;
            }
            if steps > triangles.len() {
                return Err(format!("the triangles around vertex {i} are not oriented consistently"));
            }
        }
        mesh.vertices[i].boundary = f == NONE;
        let valence = mesh.valence(i);
        let v = &mut mesh.vertices[i];
        v.regular = (!v.boundary && valence == 6) || (v.boundary && valence == 4);
    }
    for _ in 0..levels {
        mesh = mesh.refine();
    }
    let limit: Vec<DVec3> = (0..mesh.vertices.len())
        .map(|i| {
            if mesh.vertices[i].boundary {
                mesh.weight_boundary(i, 1.0 / 5.0)
            } else {
                mesh.weight_one_ring(i, loop_gamma(mesh.valence(i)))
            }
        })
        .collect();
    for (v, p) in mesh.vertices.iter_mut().zip(&limit) {
        v.p = *p;
    }
    let normals = (0..mesh.vertices.len()).map(|i| mesh.limit_normal(i)).collect();
    let triangles = mesh.faces.iter().map(|f| f.v.map(|v| v as u32)).collect();
    Ok(Subdivided { positions: limit, normals, triangles })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A regular octahedron's faces, counter-clockwise from outside.
    fn octahedron() -> (Vec<DVec3>, Vec<[usize; 3]>) {
        let p = vec![DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z, -DVec3::Z];
        let f = vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
        (p, f)
    }

    /// Each level quadruples the faces; a closed mesh stays closed (V − E + F = 2), it shrinks
    /// towards its centre (Loop's surface lies inside the control hull), symmetric under the
    /// octahedron's reflections, and
    /// its normals are pbrt's S × T, which point to the side from which the faces wind
    /// clockwise: inward for this outward-wound octahedron.
    #[test]
    fn octahedron_subdivides_into_a_closed_smooth_surface() {
        let (p, f) = octahedron();
        for levels in 0..4 {
            let Subdivided { positions: pos, normals: nrm, triangles: tris } = loop_subdivide(&p, &f, levels).unwrap();
            assert_eq!(tris.len(), 8 * 4usize.pow(levels));
            let edges = tris.len() * 3 / 2;
            assert_eq!(pos.len() + tris.len() - edges, 2, "Euler characteristic at level {levels}");
            for (q, n) in pos.iter().zip(&nrm) {
                assert!(q.length() < 1.0 && q.length() > 0.4, "{q}");
                assert!(n.normalize().dot(q.normalize()) < -0.9, "normal {n} at {q}");
                // The mirror image of every vertex is a vertex.
                assert!(pos.iter().any(|o| (*o - DVec3::new(-q.x, q.y, q.z)).length() < 1e-9));
            }
        }
    }

    /// The octahedron's corners (valence 4, irregular) have a closed-form limit: the
    /// γ-weighted one ring after no subdivision, (1 − 4γ) v + γ Σ ring with γ = 1/(4 + 3/(8β)),
    /// β = 3/32; and with one level the corner's limit is the same point, since subdividing
    /// does not move the limit surface.
    #[test]
    fn limit_positions_are_independent_of_the_level() {
        let (p, f) = octahedron();
        let gamma = 1.0 / (4.0 + 3.0 / (8.0 * 3.0 / 32.0));
        let want = 1.0 - 4.0 * gamma; // the ring's four points sum to zero
        for levels in 0..4 {
            let pos = loop_subdivide(&p, &f, levels).unwrap().positions;
            assert!((pos[0] - DVec3::X * want).length() < 1e-12, "level {levels}: {} vs {want}", pos[0]);
        }
    }

    /// An open, flat patch stays flat with normals along its plane's normal (on the clockwise
    /// side, as above), boundary rules included; non-manifold edges and unused vertices are
    /// errors.
    #[test]
    fn flat_patches_and_errors() {
        let p = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ];
        let Subdivided { positions: pos, normals: nrm, triangles: tris } =
            loop_subdivide(&p, &[[0, 1, 2], [0, 2, 3]], 3).unwrap();
        assert_eq!(tris.len(), 2 * 64);
        for (q, n) in pos.iter().zip(&nrm) {
            assert!(q.z.abs() < 1e-12 && n.x.abs() < 1e-9 * n.length() && n.y.abs() < 1e-9 * n.length(), "{q} {n}");
            assert!(n.z < 0.0, "counter-clockwise faces seen from +z: normals along −z, {n}");
        }
        let fan = [[0, 1, 2], [0, 2, 3], [0, 2, 1]];
        assert!(loop_subdivide(&p, &fan, 1).unwrap_err().contains("more than two"));
        let extra = [p.clone(), vec![DVec3::ONE]].concat();
        assert!(loop_subdivide(&extra, &[[0, 1, 2], [0, 2, 3]], 1).unwrap_err().contains("vertex 4"));
    }
}
