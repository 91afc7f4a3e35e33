//! Generated meshes: UV sphere, cube, plane, ground, a low-poly rock, the glass wall and the
//! skybox. All counter-clockwise seen from outside, unit normals, deterministic.

use crate::mesh::Mesh;
use std::f32::consts::PI;

fn build(positions: Vec<[f32; 3]>, normals: Vec<[f32; 3]>, uvs: Vec<[f32; 2]>, indices: Vec<[u32; 3]>) -> Mesh {
    // Generated data is valid by construction; going through validation keeps one code path.
    Mesh::from_parts(positions, Some(normals), Some(uvs), indices).expect("generated mesh is valid").0
}

/// Unit UV sphere (radius 1) with `segments` around the axis (≥ 3) and `rings` from pole to
/// pole (≥ 2). Pole triangles that would be degenerate are left out.
pub fn uv_sphere(segments: u32, rings: u32) -> Mesh {
    let (segments, rings) = (segments.max(3), rings.max(2));
    let (mut p, mut n, mut uv, mut idx) = (vec![], vec![], vec![], vec![]);
    for r in 0..=rings {
        let theta = PI * r as f32 / rings as f32; // 0 at +Y
        for s in 0..=segments {
            let phi = 2.0 * PI * s as f32 / segments as f32;
            let v = [theta.sin() * phi.sin(), theta.cos(), theta.sin() * phi.cos()];
            p.push(v);
            n.push(v);
            uv.push([s as f32 / segments as f32, r as f32 / rings as f32]);
        }
    }
    let row = segments + 1;
    for r in 0..rings {
        for s in 0..segments {
            let (a, b) = (r * row + s, (r + 1) * row + s);
            if r != 0 {
                idx.push([a, b, a + 1]);
            }
            if r != rings - 1 {
                idx.push([a + 1, b, b + 1]);
            }
        }
    }
    build(p, n, uv, idx)
}

/// Axis-aligned cube from −1 to 1, one quad per face with its own normals and uvs.
pub fn cube() -> Mesh {
    let (mut p, mut n, mut uv, mut idx) = (vec![], vec![], vec![], vec![]);
    // (normal, u axis, v axis): u × v = normal, so the quad is counter-clockwise from outside.
    let faces: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
        ([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
        ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    ];
    for (normal, u, v) in faces {
        let base = p.len() as u32;
        for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            p.push([0, 1, 2].map(|k| normal[k] + su * u[k] + sv * v[k]));
            n.push(normal);
            uv.push([(su + 1.0) * 0.5, 1.0 - (sv + 1.0) * 0.5]);
        }
        idx.push([base, base + 1, base + 2]);
        idx.push([base, base + 2, base + 3]);
    }
    build(p, n, uv, idx)
}

/// A square in the XZ plane facing +Y, `size` wide, split into `divisions`² quads, texture
/// repeated `uv_repeat` times across.
pub fn plane(size: f32, divisions: u32, uv_repeat: f32) -> Mesh {
    let d = divisions.max(1);
    let (mut p, mut n, mut uv, mut idx) = (vec![], vec![], vec![], vec![]);
    for j in 0..=d {
        for i in 0..=d {
            let (fx, fz) = (i as f32 / d as f32, j as f32 / d as f32);
            p.push([(fx - 0.5) * size, 0.0, (fz - 0.5) * size]);
            n.push([0.0, 1.0, 0.0]);
            uv.push([fx * uv_repeat, fz * uv_repeat]);
        }
    }
    for j in 0..d {
        for i in 0..d {
            let a = j * (d + 1) + i;
            let b = a + d + 1;
            // Seen from +Y, (a, b, a+1) runs counter-clockwise (z grows towards the viewer).
            idx.push([a, b, a + 1]);
            idx.push([a + 1, b, b + 1]);
        }
    }
    build(p, n, uv, idx)
}

/// The original's ground: 60 × 60, texture repeated 30 times (place it at y = −1).
pub fn ground() -> Mesh {
    plane(60.0, 8, 30.0)
}

/// A deterministic integer hash to [0, 1).
fn hash01(mut x: u32) -> f32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^= x >> 16;
    (x >> 8) as f32 / (1u32 << 24) as f32
}

/// A low-poly rock: an icosahedron subdivided once (80 faces), each vertex pushed in or out by
/// up to `roughness` (seeded, deterministic), flattened to 0.7 in y, faceted (per-face normals).
pub fn rock(seed: u32, roughness: f32) -> Mesh {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut verts: Vec<[f32; 3]> = [
        [-1.0, t, 0.0], [1.0, t, 0.0], [-1.0, -t, 0.0], [1.0, -t, 0.0],
        [0.0, -1.0, t], [0.0, 1.0, t], [0.0, -1.0, -t], [0.0, 1.0, -t],
        [t, 0.0, -1.0], [t, 0.0, 1.0], [-t, 0.0, -1.0], [-t, 0.0, 1.0],
    ]
    .to_vec();
    let faces: [[usize; 3]; 20] = [
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
        [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
        [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
        [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ];
    let unit = |v: [f32; 3]| {
        let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        v.map(|c| c / l)
    };
    let mut midpoints = std::collections::BTreeMap::new();
    let mut mid = |a: usize, b: usize, verts: &mut Vec<[f32; 3]>| {
        *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
            let (va, vb) = (verts[a], verts[b]);
            verts.push([0, 1, 2].map(|k| (va[k] + vb[k]) * 0.5));
            verts.len() - 1
        })
    };
    let mut tris = vec![];
    for [a, b, c] in faces {
        let (ab, bc, ca) = (mid(a, b, &mut verts), mid(b, c, &mut verts), mid(c, a, &mut verts));
        tris.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
    }
    let shaped: Vec<[f32; 3]> = verts
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            let r = 1.0 + roughness * (2.0 * hash01(seed.wrapping_mul(7919).wrapping_add(i as u32)) - 1.0);
            let u = unit(v);
            [u[0] * r, u[1] * r * 0.7, u[2] * r]
        })
        .collect();
    let (mut p, mut n, mut uv, mut idx) = (vec![], vec![], vec![], vec![]);
    for tri in tris {
        let [a, b, c] = tri.map(|i| shaped[i]);
        let e1 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let e2 = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let f = unit([e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]]);
        let base = p.len() as u32;
        for v in [a, b, c] {
            p.push(v);
            n.push(f);
            // Planar projection: the rock texture is noise, so seams do not show. Centred and
            // within (0, 1) (|v| ≤ 1 + roughness), so that clamp-to-edge sampling, the
            // original's, never reaches the edge texels.
            uv.push([0.5 + v[0] * 0.25 + v[2] * 0.125, 0.5 + v[1] * 0.25 + v[2] * 0.125]);
        }
        idx.push([base, base + 1, base + 2]);
    }
    build(p, n, uv, idx)
}

/// Width (along z) and height (along y) of the glass wall.
pub const GLASS_WALL_SIZE: [f32; 2] = [6.0, 2.0];

/// The glass wall: one quad in the plane x = 0, 6 wide along z and 2 high (y from 0 to 2),
/// facing +x (it is drawn without culling, so both sides show). Its texture carries the three
/// panes and the opaque frame.
pub fn glass_wall() -> Mesh {
    let [w, h] = GLASS_WALL_SIZE;
    let p = vec![[0.0, 0.0, w / 2.0], [0.0, 0.0, -w / 2.0], [0.0, h, -w / 2.0], [0.0, h, w / 2.0]];
    let n = vec![[1.0, 0.0, 0.0]; 4];
    let uv = vec![[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]];
    build(p, n, uv, vec![[0, 1, 2], [0, 2, 3]])
}

/// A cube seen from inside (for the skybox), from −1 to 1.
pub fn skybox() -> Mesh {
    cube().flipped()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn face_normal(m: &Mesh, t: [u32; 3]) -> [f32; 3] {
        let [a, b, c] = t.map(|i| m.positions[i as usize]);
        let e1 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let e2 = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]]
    }

    /// Every face's winding agrees with its vertex normals (counter-clockwise from outside).
    fn assert_outward(m: &Mesh, name: &str) {
        for &t in &m.indices {
            let f = face_normal(m, t);
            let nv = m.normals[t[0] as usize];
            let d = f[0] * nv[0] + f[1] * nv[1] + f[2] * nv[2];
            assert!(d > 0.0, "{name}: triangle {t:?} winds against its normal");
        }
    }

    #[test]
    fn sphere_is_closed_unit_and_outward() {
        let m = uv_sphere(16, 8);
        assert_eq!(m.indices.len(), 2 * 16 * (8 - 1));
        for p in &m.positions {
            let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            assert!((r - 1.0).abs() < 1e-6);
        }
        assert_outward(&m, "sphere");
    }

    #[test]
    fn cube_plane_rock_wall_are_outward() {
        assert_outward(&cube(), "cube");
        assert_outward(&plane(2.0, 3, 1.0), "plane");
        assert_outward(&rock(7, 0.25), "rock");
        assert_outward(&glass_wall(), "glass wall");
        let sky = skybox();
        for &t in &sky.indices {
            let f = face_normal(&sky, t);
            let c = sky.positions[t[0] as usize];
            assert!(f[0] * c[0] + f[1] * c[1] + f[2] * c[2] < 0.0, "skybox faces inward");
        }
    }

    #[test]
    fn ground_is_sixty_wide() {
        let (lo, hi) = ground().bounds();
        assert_eq!((lo[0], hi[0], lo[2], hi[2]), (-30.0, 30.0, -30.0, 30.0));
    }

    /// FNV-1a over the bits of every position, normal, uv and index.
    fn digest(m: &Mesh) -> u64 {
        let words = m.positions.iter().chain(&m.normals).flatten().chain(m.uvs.iter().flatten()).map(|x| x.to_bits()).chain(m.indices.iter().flatten().copied());
        words.flat_map(u32::to_le_bytes).fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
    }

    #[test]
    fn rock_is_deterministic_and_seeded() {
        // Against a stored digest: the same seed gives the same rock on every run and machine
        // (the stencil scene's frames depend on it), not just twice in one process.
        assert_eq!(digest(&rock(3, 0.2)), 2_048_111_916_414_413_831, "rock(3, 0.2) changed");
        assert_ne!(rock(3, 0.2).positions, rock(4, 0.2).positions);
        assert_eq!(rock(3, 0.2).indices.len(), 80);
    }

    #[test]
    fn rock_uvs_stay_inside_the_texture() {
        // Sampled clamp-to-edge (the original's state): a uv outside (0, 1) would smear the
        // edge texels over the rock.
        for seed in 0..20 {
            let m = rock(seed, 0.25);
            assert!(m.uvs.iter().flatten().all(|&c| c > 0.0 && c < 1.0), "rock({seed}) has a uv outside (0, 1)");
        }
    }

    #[test]
    fn glass_wall_is_two_by_six_in_x_plane() {
        let (lo, hi) = glass_wall().bounds();
        assert_eq!((lo[0], hi[0]), (0.0, 0.0));
        assert_eq!((hi[1] - lo[1], hi[2] - lo[2]), (2.0, 6.0));
    }
}
