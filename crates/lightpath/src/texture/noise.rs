//! Perlin's gradient noise as pbrt-v4 defines it (`util/noise.cpp`), and the fractal sums
//! of it that its `fbm`, `wrinkled`, `windy` and `marble` textures are made of.
//!
//! The lattice hash is Perlin's permutation table (Perlin 2002, "Improving Noise"), the
//! gradients pbrt's choice of twelve edge directions (four of them twice) picked by the
//! hash's low four bits, and the interpolation weight Perlin's quintic 6t⁵ − 15t⁴ + 10t³.
//! pbrt limits the octaves of its sums by the ray differentials' footprint; lightpath has
//! no ray differentials and sums every octave (pbrt's result for a zero footprint): the
//! pixel averages agree wherever the pixels resolve the finest octave.

use crate::math::Vec3;

/// Perlin's permutation of 0..=255 (the reference implementation's, as in pbrt).
const PERM: [u8; 256] = [
    151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140, 36, 103, 30, 69, 142, 8, 99, 37, 240,
    21, 10, 23, 190, 6, 148, 247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219, 203, 117, 35, 11, 32, 57, 177, 33, 88,
    237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175, 74, 165, 71, 134, 139, 48, 27, 166, 77, 146, 158, 231, 83,
    111, 229, 122, 60, 211, 133, 230, 220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54, 65, 25, 63, 161, 1, 216,
    80, 73, 209, 76, 132, 187, 208, 89, 18, 169, 200, 196, 135, 130, 116, 188, 159, 86, 164, 100, 109, 198, 173, 186,
    3, 64, 52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85, 212, 207, 206, 59, 227, 47, 16, 58, 17,
    182, 189, 28, 42, 223, 183, 170, 213, 119, 248, 152, 2, 44, 154, 163, 70, 221, 153, 101, 155, 167, 43, 172, 9, 129,
    22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232, 178, 185, 112, 104, 218, 246, 97, 228, 251, 34, 242, 193, 238,
    210, 144, 12, 191, 179, 162, 241, 81, 51, 145, 235, 249, 14, 239, 107, 49, 192, 214, 31, 181, 199, 106, 157, 184,
    84, 204, 176, 115, 121, 50, 45, 127, 4, 150, 254, 138, 236, 205, 93, 222, 114, 67, 29, 24, 72, 243, 141, 128, 195,
    78, 66, 215, 61, 156, 180,
];

/// An upper bound of |noise|, for texture ranges (the largest value found is about 1.04).
pub(crate) const BOUND: f32 = 1.1;

/// The table at `i` modulo 256 (pbrt repeats the table once, which is the same).
fn perm(i: usize) -> usize {
    PERM[i & 255] as usize
}

/// The gradient of lattice point (x, y, z) dotted with the offset d from it.
fn grad(x: usize, y: usize, z: usize, d: Vec3) -> f32 {
    let h = perm(perm(perm(x) + y) + z) & 15;
    let u = if h < 8 || h == 12 || h == 13 { d.x } else { d.y };
    let v = if h < 4 || h == 12 || h == 13 { d.y } else { d.z };
    (if h & 1 != 0 { -u } else { u }) + (if h & 2 != 0 { -v } else { v })
}

/// Perlin's quintic fade, whose first and second derivatives vanish at 0 and 1.
fn weight(t: f32) -> f32 {
    t * t * t * (10.0 + t * (6.0 * t - 15.0))
}

fn lerp(t: f32, a: f32, b: f32) -> f32 {
    (1.0 - t) * a + t * b
}

/// pbrt's `Noise(p)`: 0 at every lattice point, continuous with continuous derivatives.
pub fn noise(p: Vec3) -> f32 {
    // pbrt wraps coordinates at 2³⁰ so that their cells fit 32-bit integers.
    let wrap = (1u32 << 30) as f32;
    let p = Vec3::new(p.x % wrap, p.y % wrap, p.z % wrap);
    let cell = p.floor();
    let d = p - cell;
    // Two's complement & 255 is the cell index modulo 256, negative cells included.
    let [x, y, z] = [cell.x, cell.y, cell.z].map(|c| (c as i32 & 255) as usize);
    let corner = |i: usize, j: usize, k: usize| grad(x + i, y + j, z + k, d - Vec3::new(i as f32, j as f32, k as f32));
    let (wx, wy, wz) = (weight(d.x), weight(d.y), weight(d.z));
    let x00 = lerp(wx, corner(0, 0, 0), corner(1, 0, 0));
    let x10 = lerp(wx, corner(0, 1, 0), corner(1, 1, 0));
    let x01 = lerp(wx, corner(0, 0, 1), corner(1, 0, 1));
    let x11 = lerp(wx, corner(0, 1, 1), corner(1, 1, 1));
    lerp(wz, lerp(wy, x00, x10), lerp(wy, x01, x11))
}

/// pbrt's `DNoise(p)`: the gradient of [`noise`] by forward differences of 0.01 (not the
/// analytic one), as pbrt-v4's cloud medium perturbs its lookups with it.
pub fn dnoise(p: Vec3) -> Vec3 {
    const DELTA: f32 = 0.01;
    let n = noise(p);
    let ahead = Vec3::new(noise(p + Vec3::X * DELTA), noise(p + Vec3::Y * DELTA), noise(p + Vec3::Z * DELTA));
    (ahead - Vec3::splat(n)) / DELTA
}

/// pbrt's frequency step between octaves (not 2, so that the octaves' lattices do not line up).
const LACUNARITY: f32 = 1.99;

/// Fractional Brownian motion: Σᵢ ωⁱ·noise(1.99ⁱ·p) over `octaves` octaves.
pub fn fbm(p: Vec3, omega: f32, octaves: u32) -> f32 {
    let (mut sum, mut lambda, mut o) = (0.0, 1.0, 1.0);
    for _ in 0..octaves {
        sum += o * noise(lambda * p);
        lambda *= LACUNARITY;
        o *= omega;
    }
    sum
}

/// pbrt's turbulence: Σᵢ ωⁱ·|noise(1.99ⁱ·p)|, plus the 0.2·ω^octaves that pbrt adds for the
/// first octave beyond the sum (its estimate of that octave's mean, which it adds at every
/// footprint).
pub fn turbulence(p: Vec3, omega: f32, octaves: u32) -> f32 {
    let (mut sum, mut lambda, mut o) = (0.0, 1.0, 1.0);
    for _ in 0..octaves {
        sum += o * noise(lambda * p).abs();
        lambda *= LACUNARITY;
        o *= omega;
    }
    sum + 0.2 * o
}

/// Σᵢ |ω|ⁱ over `octaves` octaves: the largest factor a fractal sum puts on the noise bound.
pub(crate) fn octave_weight(omega: f32, octaves: u32) -> f32 {
    (0..octaves).map(|i| omega.abs().powi(i as i32)).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;

    /// A typo in the table would almost surely break its being a permutation.
    #[test]
    fn table_is_a_permutation() {
        let mut seen = [false; 256];
        for &v in &PERM {
            assert!(!seen[v as usize], "{v} appears twice");
            seen[v as usize] = true;
        }
        assert_eq!(PERM[..4], [151, 160, 137, 91]);
        assert_eq!(PERM[252..], [215, 61, 156, 180]);
    }

    /// Zero on the lattice (negative cells and pbrt's wrap included), continuous across cell
    /// faces, bounded by `BOUND`, about zero on average and not trivially small.
    #[test]
    fn noise_is_gradient_noise() {
        for p in [Vec3::ZERO, Vec3::new(3.0, -7.0, 12.0), Vec3::new(-1.0, -1.0, -1.0), Vec3::new(255.0, 256.0, 1e6)] {
            assert_eq!(noise(p), 0.0, "at {p}");
        }
        let mut rng = Pcg32::new(7, 1);
        let (mut sum, mut sum_abs, mut max, n) = (0.0f64, 0.0f64, 0.0f32, 200_000);
        for _ in 0..n {
            let p = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 64.0 - 32.0;
            let v = noise(p);
            sum += v as f64;
            sum_abs += v.abs() as f64;
            max = max.max(v.abs());
            // Across the face x = ⌊x⌋ + 1 the two cells agree.
            let face = Vec3::new(p.x.floor() + 1.0, p.y, p.z);
            let (below, above) = (noise(face - Vec3::X * 1e-4), noise(face + Vec3::X * 1e-4));
            assert!((below - above).abs() < 1e-3, "jump at {face}: {below} {above}");
        }
        assert!(max < BOUND, "max |noise| {max}");
        let (mean, mean_abs) = (sum / n as f64, sum_abs / n as f64);
        assert!(mean.abs() < 0.01 && (0.15..0.3).contains(&mean_abs), "mean {mean}, mean |noise| {mean_abs}");
    }

    /// The sums' octaves: one octave is the noise itself, each further one adds ω times the
    /// noise at 1.99 times the frequency; turbulence adds 0.2·ω^octaves.
    #[test]
    fn sums_follow_pbrt() {
        let p = Vec3::new(0.3, 1.7, -2.2);
        assert_eq!(fbm(p, 0.5, 1), noise(p));
        assert!((fbm(p, 0.5, 2) - (noise(p) + 0.5 * noise(1.99 * p))).abs() < 1e-6);
        let t = noise(p).abs() + 0.5 * noise(1.99 * p).abs() + 0.2 * 0.25;
        assert!((turbulence(p, 0.5, 2) - t).abs() < 1e-6);
        assert_eq!(octave_weight(0.5, 3), 1.75);
    }
}
