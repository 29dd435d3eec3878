//! The BVH with the watertight triangle test against a linear scan, on random and degenerate
//! triangle soups, and watertightness of closed and planar meshes. Both the generic [`Bvh`]
//! (with a scalar triangle test in its closure) and the [`TriangleBvh`] (4-wide triangle
//! groups) are checked, and they must agree bit for bit. All randomness is seeded
//! (Pcg32), so a failure reproduces exactly.

use std::collections::HashMap;

use lightpath::accel::{Bvh, TriangleBvh};
use lightpath::geometry::triangle::{intersect_triangle, RayShear};
use lightpath::math::{Aabb, Mat3, Ray, Vec3};
use lightpath::sampler::Pcg32;

type Tri = [Vec3; 3];

struct Rng(Pcg32);

impl Rng {
    fn new(seed: u64) -> Rng {
        Rng(Pcg32::new(seed, 0x5eed))
    }
    fn f(&mut self) -> f32 {
        self.0.next_f32()
    }
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.f()
    }
    fn below(&mut self, n: u32) -> u32 {
        self.0.next_u32() % n
    }
    fn in_cube(&mut self, r: f32) -> Vec3 {
        Vec3::new(self.range(-r, r), self.range(-r, r), self.range(-r, r))
    }
    fn unit(&mut self) -> Vec3 {
        loop {
            let v = self.in_cube(1.0);
            let l = v.length_squared();
            if l > 1e-4 && l <= 1.0 {
                return v / l.sqrt();
            }
        }
    }
    fn in_ball(&mut self, r: f32) -> Vec3 {
        loop {
            let v = self.in_cube(1.0);
            if v.length_squared() <= 1.0 {
                return v * r;
            }
        }
    }
    /// A random point of the triangle (uniform barycentrics).
    fn on_triangle(&mut self, t: &Tri) -> Vec3 {
        let (mut u, mut v) = (self.f(), self.f());
        if u + v > 1.0 {
            (u, v) = (1.0 - u, 1.0 - v);
        }
        t[0] * (1.0 - u - v) + t[1] * u + t[2] * v
    }
    /// A direction with zero components: an axis (±, including −0.0 in the other
    /// components) or a random direction in a coordinate plane.
    fn axis_aligned(&mut self) -> Vec3 {
        let s = if self.below(2) == 0 { 1.0 } else { -1.0 };
        let z = if self.below(2) == 0 { 0.0 } else { -0.0 };
        let mut d = [z; 3];
        let a = self.below(3) as usize;
        d[a] = s;
        if self.below(2) == 0 {
            d[(a + 1) % 3] = self.range(-1.0, 1.0);
        }
        Vec3::from(d)
    }
}

fn boxes(tris: &[Tri]) -> Vec<Aabb> {
    tris.iter().map(|t| Aabb::from_points(t)).collect()
}

fn brute_closest(tris: &[Tri], ray: &Ray, t_max: f32) -> Option<(u32, f32)> {
    let shear = RayShear::new(ray);
    let mut best = None;
    let mut t_best = t_max;
    for (i, t) in tris.iter().enumerate() {
        if let Some(h) = shear.intersect(t[0], t[1], t[2], t_best) {
            t_best = h.t;
            best = Some((i as u32, h.t));
        }
    }
    best
}

/// The same triangles in both acceleration structures.
struct Accel {
    bvh: Bvh,
    tri: TriangleBvh,
}

fn build(tris: &[Tri]) -> Accel {
    Accel { bvh: Bvh::build(&boxes(tris)), tri: TriangleBvh::build(tris) }
}

fn bvh_closest(bvh: &Bvh, tris: &[Tri], ray: &Ray, t_max: f32) -> Option<(u32, f32)> {
    bvh.closest_hit(ray, t_max, |i, t_max| {
        let [p0, p1, p2] = tris[i as usize];
        intersect_triangle(ray, p0, p1, p2, t_max).map(|h| h.t)
    })
}

fn bvh_any(bvh: &Bvh, tris: &[Tri], ray: &Ray, t_max: f32) -> bool {
    bvh.any_hit(ray, t_max, |i, t_max| {
        let [p0, p1, p2] = tris[i as usize];
        intersect_triangle(ray, p0, p1, p2, t_max).is_some()
    })
}

/// BVH, triangle BVH and linear scan agree: same primitive, or (a tie between primitives)
/// the same `t`, bit for bit. Returns the brute-force result.
fn check_ray(accel: &Accel, tris: &[Tri], ray: &Ray, t_max: f32, what: &str) -> Option<(u32, f32)> {
    let bvh = &accel.bvh;
    let brute = brute_closest(tris, ray, t_max);
    let fast = bvh_closest(bvh, tris, ray, t_max);
    let packed_hit = accel.tri.closest_hit(ray, t_max);
    if let Some(h) = packed_hit {
        assert_eq!(h.corners, tris[h.id as usize], "{what}: triangle BVH reports other corners for {}", h.id);
    }
    let packed = packed_hit.map(|h| (h.id as u32, h.hit.t));
    let agree = |other: Option<(u32, f32)>| match (brute, other) {
        (None, None) => true,
        (Some((i, t)), Some((j, u))) => (i == j && t.to_bits() == u.to_bits()) || t.to_bits() == u.to_bits(),
        _ => false,
    };
    assert!(agree(fast), "{what}: brute {brute:?} != bvh {fast:?} for {ray:?}, t_max {t_max}");
    assert!(agree(packed), "{what}: brute {brute:?} != triangle bvh {packed:?} for {ray:?}, t_max {t_max}");
    assert_eq!(accel.tri.any_hit(ray, t_max), brute.is_some(), "{what}: triangle BVH any_hit for {ray:?}");
    assert_eq!(bvh_any(bvh, tris, ray, t_max), brute.is_some(), "{what}: any_hit for {ray:?}, t_max {t_max}");
    brute
}

fn random_soup(rng: &mut Rng, n: usize) -> Vec<Tri> {
    // Triangle size shrinks with count so that large soups are not one dense blob.
    let size = 0.6 / (n.max(1) as f32).cbrt();
    (0..n)
        .map(|_| {
            let c = rng.in_cube(1.0);
            let s = size * rng.range(0.2, 2.0);
            [c + rng.in_cube(s), c + rng.in_cube(s), c + rng.in_cube(s)]
        })
        .collect()
}

/// A mix of rays: origins inside and outside the unit cube, random, axis-aligned and
/// zero-component directions of various lengths, and rays aimed at vertices and edge
/// midpoints of the soup.
fn random_ray(rng: &mut Rng, tris: &[Tri]) -> Ray {
    let kind = rng.below(7);
    let o = if kind & 1 == 0 { rng.in_cube(1.2) } else { rng.unit() * 4.0 };
    let d = match kind {
        0 => rng.unit(),
        1 => rng.in_cube(1.0) - o,
        2 | 3 => rng.axis_aligned(),
        4 => rng.unit() * 10f32.powf(rng.range(-3.0, 3.0)),
        _ if tris.is_empty() => rng.unit(),
        _ => {
            let t = &tris[rng.below(tris.len() as u32) as usize];
            let k = rng.below(3) as usize;
            let target = if rng.below(2) == 0 { t[k] } else { 0.5 * (t[k] + t[(k + 1) % 3]) };
            target - o
        }
    };
    Ray::new(o, d)
}

fn random_t_max(rng: &mut Rng) -> f32 {
    if rng.below(3) == 0 {
        rng.range(0.0, 4.0)
    } else {
        f32::INFINITY
    }
}

#[test]
fn random_soups_match_linear_scan() {
    for (n, rays) in [(0, 200), (1, 2000), (2, 2000), (10, 2000), (1000, 2000), (10_000, 600)] {
        let mut rng = Rng::new(n as u64 + 1);
        let tris = random_soup(&mut rng, n);
        let bvh = build(&tris);
        let mut hits = 0;
        for _ in 0..rays {
            let ray = random_ray(&mut rng, &tris);
            let t_max = random_t_max(&mut rng);
            hits += check_ray(&bvh, &tris, &ray, t_max, &format!("soup of {n}")).is_some() as usize;
        }
        if n >= 10 {
            assert!(hits > rays / 10, "too few hits ({hits}) to be a meaningful test");
        }
        if n >= 1000 {
            // The tree must actually prune: far fewer primitive tests than a linear scan.
            let mut calls = 0usize;
            for _ in 0..200 {
                let ray = Ray::new(rng.in_cube(1.2), rng.unit());
                bvh.bvh.closest_hit(&ray, f32::INFINITY, |i, t_max| {
                    calls += 1;
                    let [p0, p1, p2] = tris[i as usize];
                    intersect_triangle(&ray, p0, p1, p2, t_max).map(|h| h.t)
                });
            }
            let per_ray = calls as f64 / 200.0;
            assert!(per_ray < 0.1 * n as f64, "{per_ray} primitive tests per ray for {n}");
        }
    }
}

#[test]
fn degenerate_triangles_match_and_never_hit() {
    let mut rng = Rng::new(77);
    let mut tris = random_soup(&mut rng, 300);
    let real = tris.len();
    for _ in 0..300 {
        let a = rng.in_cube(1.0);
        let b = a + rng.in_cube(0.3);
        match rng.below(4) {
            0 => tris.push([a, b, a + (b - a) * rng.f()]), // collinear
            1 => tris.push([a, a, b]),                     // repeated vertex
            2 => tris.push([a, b, b]),
            _ => tris.push([a, a, a]), // a point
        }
    }
    let bvh = build(&tris);
    for _ in 0..4000 {
        // Half of the rays aim at points of the degenerate triangles.
        let ray = if rng.below(2) == 0 {
            let t = tris[real + rng.below(300) as usize];
            let o = rng.in_cube(2.0);
            Ray::new(o, rng.on_triangle(&t) - o)
        } else {
            random_ray(&mut rng, &tris)
        };
        if let Some((i, _)) = check_ray(&bvh, &tris, &ray, f32::INFINITY, "degenerate") {
            assert!((i as usize) < real, "degenerate triangle {i} was hit");
        }
    }
}

#[test]
fn identical_triangles() {
    let mut rng = Rng::new(5);
    let t = [Vec3::new(-0.5, -0.4, 0.1), Vec3::new(0.6, -0.2, -0.1), Vec3::new(0.0, 0.7, 0.3)];
    let tris = vec![t; 500];
    let bvh = build(&tris);
    let mut hits = 0;
    for _ in 0..2000 {
        let o = rng.unit() * 3.0;
        let ray = if rng.below(2) == 0 { Ray::new(o, rng.on_triangle(&t) - o) } else { random_ray(&mut rng, &tris) };
        hits += check_ray(&bvh, &tris, &ray, random_t_max(&mut rng), "identical").is_some() as usize;
    }
    assert!(hits > 500);
}

#[test]
fn huge_coordinates() {
    // Unit-sized triangles around 1e6 (coordinate spacing 1/16), and triangles scaled to 1e6.
    let shifted = |v: Vec3| v + Vec3::new(1e6, -2e6, 3e6);
    let scaled = |v: Vec3| v * 1e6;
    for (name, f) in [("shifted", &shifted as &dyn Fn(Vec3) -> Vec3), ("scaled", &scaled)] {
        let mut rng = Rng::new(1234);
        let local = random_soup(&mut rng, 2000);
        let tris: Vec<Tri> = local.iter().map(|t| [f(t[0]), f(t[1]), f(t[2])]).collect();
        let bvh = build(&tris);
        let mut hits = 0;
        for _ in 0..2000 {
            let r = random_ray(&mut rng, &local);
            // The same ray, mapped into the transformed frame.
            let target = f(r.o + r.d);
            let o = f(r.o);
            let ray = Ray::new(o, if target == o { r.d } else { target - o });
            hits += check_ray(&bvh, &tris, &ray, f32::INFINITY, name).is_some() as usize;
        }
        assert!(hits > 200, "{name}: {hits}");
    }
}

/// A height field over [0, 1]² with `n × n` quads, two triangles each, sharing vertices.
fn height_field(rng: &mut Rng, n: usize, bumps: f32) -> (Vec<Vec3>, Vec<Tri>) {
    let verts: Vec<Vec3> = (0..=n)
        .flat_map(|j| (0..=n).map(move |i| (i, j)))
        .map(|(i, j)| Vec3::new(i as f32 / n as f32, j as f32 / n as f32, 0.0))
        .map(|v| v + Vec3::Z * bumps * rng.f())
        .collect();
    let at = |i: usize, j: usize| verts[j * (n + 1) + i];
    let mut tris = Vec::new();
    for j in 0..n {
        for i in 0..n {
            tris.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            tris.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    (verts, tris)
}

#[test]
fn rays_along_edges_and_through_shared_vertices() {
    let mut rng = Rng::new(99);
    let (verts, tris) = height_field(&mut rng, 24, 0.2);
    let bvh = build(&tris);
    for _ in 0..3000 {
        let ray = match rng.below(3) {
            // Along a triangle edge, starting before it, exactly in its direction.
            0 => {
                let t = tris[rng.below(tris.len() as u32) as usize];
                let k = rng.below(3) as usize;
                let (a, b) = (t[k], t[(k + 1) % 3]);
                Ray::new(a - (b - a) * rng.range(0.0, 2.0), b - a)
            }
            // Through a shared vertex, from above, below or the side.
            1 => {
                let v = verts[rng.below(verts.len() as u32) as usize];
                let o = rng.in_cube(2.0) + Vec3::splat(0.5);
                Ray::new(o, v - o)
            }
            // Through a vertex, axis-aligned (origin shares two coordinates with it).
            _ => {
                let v = verts[rng.below(verts.len() as u32) as usize];
                let d = if rng.below(2) == 0 { Vec3::Z } else { Vec3::new(-0.0, 0.0, -1.0) };
                Ray::new(v - d * 2.0, d)
            }
        };
        check_ray(&bvh, &tris, &ray, f32::INFINITY, "edges/vertices");
    }
}

/// An icosphere: the icosahedron with each face split `levels` times into four, vertices
/// projected onto the unit sphere. Midpoints are shared between neighbouring faces, so the
/// mesh is closed.
fn icosphere(levels: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let p = (1.0 + 5f32.sqrt()) / 2.0;
    let mut verts: Vec<Vec3> = [
        (-1.0, p, 0.0),
        (1.0, p, 0.0),
        (-1.0, -p, 0.0),
        (1.0, -p, 0.0),
        (0.0, -1.0, p),
        (0.0, 1.0, p),
        (0.0, -1.0, -p),
        (0.0, 1.0, -p),
        (p, 0.0, -1.0),
        (p, 0.0, 1.0),
        (-p, 0.0, -1.0),
        (-p, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
    .collect();
    let mut faces: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        let mut midpoint = |a: u32, b: u32, verts: &mut Vec<Vec3>| {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                verts.push((verts[a as usize] + verts[b as usize]).normalize());
                verts.len() as u32 - 1
            })
        };
        faces = faces
            .iter()
            .flat_map(|&[a, b, c]| {
                let ab = midpoint(a, b, &mut verts);
                let bc = midpoint(b, c, &mut verts);
                let ca = midpoint(c, a, &mut verts);
                [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
            })
            .collect();
    }
    (verts, faces)
}

/// Counts rays (from `make`) that miss the closed mesh; both queries must hit.
fn count_misses(accel: &Accel, tris: &[Tri], rays: impl Iterator<Item = Ray>) -> (usize, usize, Vec<Ray>) {
    let (mut total, mut misses, mut examples) = (0, 0, Vec::new());
    for ray in rays {
        total += 1;
        let closest = bvh_closest(&accel.bvh, tris, &ray, f32::INFINITY);
        let any = bvh_any(&accel.bvh, tris, &ray, f32::INFINITY);
        let packed = accel.tri.closest_hit(&ray, f32::INFINITY);
        let packed_any = accel.tri.any_hit(&ray, f32::INFINITY);
        if closest.is_none() || !any || packed.is_none() || !packed_any {
            misses += 1;
            if examples.len() < 5 {
                examples.push(ray);
            }
        }
    }
    (total, misses, examples)
}

#[test]
fn icosphere_is_watertight() {
    let (verts, faces) = icosphere(5);
    let tris: Vec<Tri> = faces.iter().map(|f| f.map(|i| verts[i as usize])).collect();
    assert_eq!(tris.len(), 20 * 4usize.pow(5));
    let bvh = build(&tris);
    let mut rng = Rng::new(2024);
    // The inradius of the subdivided icosahedron is above 0.99; stay well inside.
    let mut inside = Vec::new();
    for i in 0..20_000 {
        let o = if i % 10 == 0 { Vec3::ZERO } else { rng.in_ball(0.9) };
        let d = match i % 4 {
            0 => rng.unit(),
            1 => rng.axis_aligned(),
            // Exactly at a vertex, or at an edge's midpoint.
            2 => verts[rng.below(verts.len() as u32) as usize] - o,
            _ => {
                let f = faces[rng.below(faces.len() as u32) as usize];
                let k = rng.below(3) as usize;
                0.5 * (verts[f[k] as usize] + verts[f[(k + 1) % 3] as usize]) - o
            }
        };
        inside.push(Ray::new(o, d));
    }
    let (total, misses, ex) = count_misses(&bvh, &tris, inside.into_iter());
    assert_eq!(misses, 0, "{misses} of {total} rays from inside escaped, e.g. {ex:?}");

    // From outside, through a surface point (vertex, edge midpoint or random point), going
    // inwards within 60° of the radial direction so the line enters the interior.
    let mut outside = Vec::new();
    for i in 0..20_000 {
        let target = match i % 3 {
            0 => verts[rng.below(verts.len() as u32) as usize],
            1 => {
                let f = faces[rng.below(faces.len() as u32) as usize];
                0.5 * (verts[f[0] as usize] + verts[f[1] as usize])
            }
            _ => {
                let t = tris[rng.below(tris.len() as u32) as usize];
                rng.on_triangle(&t)
            }
        };
        let radial = target.normalize();
        let w = loop {
            let w = rng.unit();
            if w.dot(radial) > 0.5 {
                break w;
            }
        };
        let o = target + w * rng.range(0.5, 5.0);
        outside.push(Ray::new(o, target - o));
    }
    let (total, misses, ex) = count_misses(&bvh, &tris, outside.into_iter());
    assert_eq!(misses, 0, "{misses} of {total} rays from outside missed, e.g. {ex:?}");
}

/// The cube [−1, 1]³ with each face an `n × n` grid, vertices shared across faces.
fn grid_cube(n: i32) -> Vec<Tri> {
    let mut tris = Vec::new();
    let p = |v: [i32; 3]| Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32) * (2.0 / n as f32) - Vec3::ONE;
    for axis in 0..3 {
        for side in [0, n] {
            for j in 0..n {
                for i in 0..n {
                    let corner = |di: i32, dj: i32| {
                        let mut v = [0; 3];
                        v[axis] = side;
                        v[(axis + 1) % 3] = i + di;
                        v[(axis + 2) % 3] = j + dj;
                        p(v)
                    };
                    tris.push([corner(0, 0), corner(1, 0), corner(1, 1)]);
                    tris.push([corner(0, 0), corner(1, 1), corner(0, 1)]);
                }
            }
        }
    }
    tris
}

#[test]
fn grid_cube_is_watertight_for_axis_aligned_and_diagonal_rays() {
    let n = 24;
    let tris = grid_cube(n);
    let bvh = build(&tris);
    let mut rng = Rng::new(8);
    let grid = |k: i32| k as f32 * (2.0 / n as f32) - 1.0;
    let mut rays = Vec::new();
    // Axis-aligned rays from inside through every face vertex (including those on cube
    // edges, reached from the interior along the face plane's normal).
    for axis in 0..3 {
        for j in 0..=n {
            for i in 0..=n {
                let (a, b) = (grid(i), grid(j));
                if a.abs() >= 1.0 || b.abs() >= 1.0 {
                    continue; // would start on the cube's surface
                }
                for s in [1.0f32, -1.0] {
                    let mut o = [0.0; 3];
                    o[axis] = rng.range(-0.9, 0.9);
                    o[(axis + 1) % 3] = a;
                    o[(axis + 2) % 3] = b;
                    let mut d = [0.0; 3];
                    d[axis] = s;
                    rays.push(Ray::new(Vec3::from(o), Vec3::from(d)));
                }
            }
        }
    }
    // From the centre and random inside points exactly at vertices (corners and cube edges
    // included) and in random directions.
    for _ in 0..10_000 {
        let mut v = [0.0; 3];
        let axis = rng.below(3) as usize;
        v[axis] = if rng.below(2) == 0 { 1.0 } else { -1.0 };
        v[(axis + 1) % 3] = grid(rng.below(n as u32 + 1) as i32);
        v[(axis + 2) % 3] = grid(rng.below(n as u32 + 1) as i32);
        let o = if rng.below(4) == 0 { Vec3::ZERO } else { rng.in_cube(0.95) };
        rays.push(Ray::new(o, Vec3::from(v) - o));
        rays.push(Ray::new(rng.in_cube(0.99), rng.unit()));
    }
    let (total, misses, ex) = count_misses(&bvh, &tris, rays.into_iter());
    assert_eq!(misses, 0, "{misses} of {total} rays escaped the cube, e.g. {ex:?}");
}

#[test]
fn plane_grid_vertices_and_edge_midpoints_all_hit() {
    // 128 × 128 quads over [0, 1]²: the 256 × 256 points (i/256, j/256) are the vertices,
    // the midpoints of horizontal/vertical edges and of the diagonals.
    let mut rng = Rng::new(31);
    let (_, tris) = height_field(&mut rng, 128, 0.0);
    let bvh = build(&tris);
    let point = |i: u32, j: u32| Vec3::new(i as f32 / 256.0, j as f32 / 256.0, 0.0);
    let axis_rays = (0..256 * 256).flat_map(|k| {
        let p = point(k % 256, k / 256);
        [Ray::new(p + Vec3::Z, Vec3::new(0.0, 0.0, -1.0)), Ray::new(p - Vec3::Z * 3.0, Vec3::Z * 2.0)]
    });
    let (total, misses, ex) = count_misses(&bvh, &tris, axis_rays);
    assert_eq!(misses, 0, "{misses} of {total} axis-aligned rays fell through, e.g. {ex:?}");

    // Slanted rays at the interior points (a slanted ray through a boundary point may
    // legitimately pass just outside the mesh after rounding).
    let mut slanted = Vec::new();
    for j in 1..256 {
        for i in 1..256 {
            let p = point(i, j);
            let o = p + Vec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(0.1, 1.0));
            slanted.push(Ray::new(o, p - o));
        }
    }
    let (total, misses, ex) = count_misses(&bvh, &tris, slanted.into_iter());
    assert_eq!(misses, 0, "{misses} of {total} slanted rays fell through, e.g. {ex:?}");

    // The same grid rotated to a general orientation: its vertices are no longer exactly
    // representable on the grid, but neighbouring triangles still share them exactly.
    let rot = Mat3::from_axis_angle(Vec3::new(0.3, -0.5, 0.8).normalize(), 0.7);
    let rotated: Vec<Tri> = tris.iter().map(|t| t.map(|v| rot * v)).collect();
    let bvh = build(&rotated);
    let normal = rot * Vec3::Z;
    let mut rays = Vec::new();
    for j in 1..256 {
        for i in 1..256 {
            let p = rot * point(i, j);
            let side = if (i + j) % 2 == 0 { 1.0 } else { -1.0 };
            // Keep the ray well away from grazing: the conservative t test rejects hits whose
            // t error bound exceeds t, which happens for rays within ~1e-4 rad of the plane.
            let c = rng.in_cube(0.5);
            let tangent = c - normal * c.dot(normal);
            let o = p + (normal * rng.range(0.3, 1.0) + tangent) * side;
            rays.push(Ray::new(o, p - o));
        }
    }
    let (total, misses, ex) = count_misses(&bvh, &rotated, rays.into_iter());
    assert_eq!(misses, 0, "{misses} of {total} rays fell through the rotated grid, e.g. {ex:?}");
}
