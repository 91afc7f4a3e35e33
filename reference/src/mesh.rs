//! Each visible object's mesh in f64 view space, where the reference recomputes every hit
//! exactly ([`ObjectGeometry::intersect`]): positions, normals, uvs and each triangle's uv
//! plane, and the 2×2 quad's uv derivatives a texture lookup takes its level of detail from
//! ([`uv_derivatives`]; see `crate::textures` for the rule).

use glam::DVec3;

use scene::shading::safe_normalize;
use scene::{Mesh, Scene, V3};

use crate::camera::RayCamera;

/// One mesh in f64 view space, as the reference recomputes its hits.
#[derive(Clone, Debug)]
pub struct ObjectGeometry {
    /// The object's index in the scene.
    pub object: usize,
    /// `view_from_object · p` per vertex.
    pub view_positions: Vec<DVec3>,
    /// `N_i = normal_matrix · n_i` per vertex (view space), not normalized: the GPU interpolates
    /// it as it is and normalizes after rasterization (E19), and so does the reference.
    pub view_normals: Vec<DVec3>,
    /// Texture coordinates per vertex.
    pub uvs: Vec<[f64; 2]>,
    /// Triangles (the mesh's own, in its order).
    pub indices: Vec<[u32; 3]>,
    /// `world_from_object · p` per vertex (f64; Embree gets these rounded to f32).
    pub world_positions: Vec<DVec3>,
    /// Per triangle, its uv as a function of the view direction ([`UvPlane`]).
    pub uv_planes: Vec<UvPlane>,
}

/// A triangle's texture coordinates as a function of the view ray: for a ray `t · d` from the
/// eye, the point where it meets the triangle's plane has `u = d·U / d·C`, `v = d·V / d·C`
/// (Möller–Trumbore's barycentrics are ratios of linear functions of `d`). This is what a
/// GPU's perspective-correct interpolation computes at any pixel, inside the triangle or not
/// (helper lanes), so the texture derivatives cost two dot products and a division per
/// neighbour.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct UvPlane {
    /// Numerator of u.
    pub u: DVec3,
    /// Numerator of v.
    pub v: DVec3,
    /// Common denominator (`(v2 − v0) × (v1 − v0)`).
    pub c: DVec3,
}

impl UvPlane {
    /// The plane of the view-space triangle `p` with texture coordinates `uv`.
    pub fn new(p: [DVec3; 3], uv: [[f64; 2]; 3]) -> Self {
        let (e1, e2, s) = (p[1] - p[0], p[2] - p[0], -p[0]);
        let (a, b, c) = (e2.cross(s), s.cross(e1), e2.cross(e1));
        let k = |i: usize| c * uv[0][i] + a * (uv[1][i] - uv[0][i]) + b * (uv[2][i] - uv[0][i]);
        Self { u: k(0), v: k(1), c }
    }

    /// The uv where the view ray `d` meets the plane (non-finite where it is parallel).
    #[inline]
    pub fn at(&self, d: DVec3) -> [f64; 2] {
        let inv = 1.0 / d.dot(self.c);
        [d.dot(self.u) * inv, d.dot(self.v) * inv]
    }
}

/// Where the ray `t · dir` (from the origin) meets the plane of triangle `v`: `(t, b1, b2)` with
/// the point `(1 − b1 − b2)·v0 + b1·v1 + b2·v2`, barycentrics not clamped (outside the triangle
/// they extrapolate, as a GPU's helper lanes do). `None` when the ray is parallel to the plane
/// or the triangle is degenerate.
#[inline]
pub fn intersect_plane(v: &[DVec3; 3], dir: DVec3) -> Option<(f64, f64, f64)> {
    // Möller–Trumbore with the origin at 0.
    let e1 = v[1] - v[0];
    let e2 = v[2] - v[0];
    let pvec = dir.cross(e2);
    let det = e1.dot(pvec);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let s = -v[0];
    let b1 = s.dot(pvec) * inv;
    let qvec = s.cross(e1);
    let b2 = dir.dot(qvec) * inv;
    let t = e2.dot(qvec) * inv;
    Some((t, b1, b2))
}

impl ObjectGeometry {
    /// Object `object` of `scene` with `mesh` (its own, or its halo's inflated copy).
    pub fn new(scene: &Scene, object: usize, mesh: &Mesh) -> Self {
        let (view_from_object, normal_matrix) = scene.view_from_object(object);
        let world_from_object = scene.world_from_object(object);
        let p64 = |p: &[f32; 3]| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
        let view_normals = mesh
            .normals
            .iter()
            .map(|n| normal_matrix * p64(n))
            .collect();
        let mut g = Self {
            object,
            view_positions: mesh.positions.iter().map(|p| view_from_object.transform_point3(p64(p))).collect(),
            view_normals,
            uvs: mesh.uvs.iter().map(|t| [t[0] as f64, t[1] as f64]).collect(),
            indices: mesh.indices.clone(),
            world_positions: mesh.positions.iter().map(|p| world_from_object.transform_point3(p64(p))).collect(),
            uv_planes: vec![],
        };
        g.uv_planes = (0..g.indices.len()).map(|t| UvPlane::new(g.triangle(t), g.triangle_uvs(t))).collect();
        g
    }

    /// The view-space corners of triangle `tri`.
    #[inline]
    pub fn triangle(&self, tri: usize) -> [DVec3; 3] {
        let [a, b, c] = self.indices[tri];
        [self.view_positions[a as usize], self.view_positions[b as usize], self.view_positions[c as usize]]
    }

    /// The texture coordinates of triangle `tri`'s corners.
    #[inline]
    pub fn triangle_uvs(&self, tri: usize) -> [[f64; 2]; 3] {
        let [a, b, c] = self.indices[tri];
        [self.uvs[a as usize], self.uvs[b as usize], self.uvs[c as usize]]
    }

    /// `(t, [b0, b1, b2])` of the view-space ray `t · dir` on triangle `tri`'s plane.
    #[inline]
    pub fn intersect(&self, tri: usize, dir: DVec3) -> Option<(f64, [f64; 3])> {
        intersect_plane(&self.triangle(tri), dir).map(|(t, b1, b2)| (t, [1.0 - b1 - b2, b1, b2]))
    }

    /// Interpolated texture coordinates.
    #[inline]
    pub fn uv(&self, tri: usize, b: [f64; 3]) -> [f64; 2] {
        let t = self.triangle_uvs(tri);
        [b[0] * t[0][0] + b[1] * t[1][0] + b[2] * t[2][0], b[0] * t[0][1] + b[1] * t[1][1] + b[2] * t[2][1]]
    }

    /// `Σ b_i · N_i` (not normalized).
    #[inline]
    pub fn interpolated_normal(&self, tri: usize, b: [f64; 3]) -> DVec3 {
        let [i0, i1, i2] = self.indices[tri];
        let (i0, i1, i2) = (i0 as usize, i1 as usize, i2 as usize);
        self.view_normals[i0] * b[0] + self.view_normals[i1] * b[1] + self.view_normals[i2] * b[2]
    }

    /// Whether triangle `tri` faces the eye (`dot(cross(v1 − v0, v2 − v0), v0 − eye) < 0`).
    pub fn front_facing(&self, tri: usize) -> bool {
        let v = self.triangle(tri);
        (v[1] - v[0]).cross(v[2] - v[0]).dot(v[0]) < 0.0
    }

    pub(crate) fn world_bounds(&self) -> (DVec3, DVec3) {
        self.world_positions.iter().fold((DVec3::MAX, DVec3::MIN), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
    }
}

/// The uv of triangle `tri` of `g` where the view ray `dir` meets its plane.
#[inline]
pub(crate) fn plane_uv(g: &ObjectGeometry, tri: usize, dir: DVec3) -> [f64; 2] {
    g.uv_planes[tri].at(dir)
}

/// `(ddx, ddy)` of triangle `tri`'s uv at pixel `pixel`, as the pixel's 2×2 quad computes them
/// (fine derivatives; see the module docs). `own`: the uv at the pixel's centre when the caller
/// has it already (a sample at the centre), else it is computed.
pub fn uv_derivatives(camera: &RayCamera, g: &ObjectGeometry, tri: usize, pixel: [u32; 2], own: Option<[f64; 2]>) -> ([f64; 2], [f64; 2]) {
    let (x, y) = (pixel[0] as i64, pixel[1] as i64);
    let (x0, y0) = (x & !1, y & !1);
    let at = |i: i64, j: i64| plane_uv(g, tri, camera.pixel_center_direction(i, j));
    let own = own.unwrap_or_else(|| at(x, y));
    let (left, right) = if x == x0 { (own, at(x0 + 1, y)) } else { (at(x0, y), own) };
    let (top, bottom) = if y == y0 { (own, at(x, y0 + 1)) } else { (at(x, y0), own) };
    ([right[0] - left[0], right[1] - left[1]], [bottom[0] - top[0], bottom[1] - top[1]])
}

/// The uv differences of triangle `tri` over pixel `pixel`'s whole 2×2 quad: `ddx` of both of
/// its rows and `ddy` of both of its columns, the pixel's own (its fine derivatives, as
/// [`uv_derivatives`] gives them) first, the other row's or column's second (the coarse
/// derivatives of a pixel off the quad's origin). What [`crate::textures::lod_range`] bounds the
/// implementation's choice over.
pub fn uv_quad_derivatives(camera: &RayCamera, g: &ObjectGeometry, tri: usize, pixel: [u32; 2]) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
    let (x, y) = (pixel[0] as i64, pixel[1] as i64);
    let (x0, y0) = (x & !1, y & !1);
    let at = |i: i64, j: i64| plane_uv(g, tri, camera.pixel_center_direction(i, j));
    let q = [[at(x0, y0), at(x0 + 1, y0)], [at(x0, y0 + 1), at(x0 + 1, y0 + 1)]];
    let d = |a: [f64; 2], b: [f64; 2]| [b[0] - a[0], b[1] - a[1]];
    let (row, col) = ((y - y0) as usize, (x - x0) as usize);
    let ddx = [d(q[row][0], q[row][1]), d(q[1 - row][0], q[1 - row][1])];
    let ddy = [d(q[0][col], q[1][col]), d(q[0][1 - col], q[1][1 - col])];
    (ddx, ddy)
}

/// `scene::shading::safe_normalize` of an f64 vector (the zero vector for a degenerate one).
#[inline]
pub(crate) fn safe_unit(v: DVec3) -> DVec3 {
    DVec3::from(safe_normalize(V3::<f64>::from_f64(v.to_array())).to_f64())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intersect_plane_finds_point_and_barycentrics() {
        let v = [DVec3::new(-1.0, -1.0, -5.0), DVec3::new(1.0, -1.0, -5.0), DVec3::new(-1.0, 1.0, -5.0)];
        let (t, b1, b2) = intersect_plane(&v, DVec3::new(0.2, 0.1, -1.0)).unwrap();
        let p = DVec3::new(0.2, 0.1, -1.0) * t;
        let q = v[0] * (1.0 - b1 - b2) + v[1] * b1 + v[2] * b2;
        assert!((t - 5.0).abs() < 1e-14 && (p - q).length() < 1e-14, "t {t} p {p} q {q}");
        assert!(intersect_plane(&v, DVec3::new(1.0, 0.0, 0.0)).is_none());
    }

    #[test]
    fn uv_plane_matches_barycentric_interpolation() {
        let v = [DVec3::new(-1.0, -0.5, -4.0), DVec3::new(1.5, -1.0, -6.0), DVec3::new(0.2, 1.2, -5.0)];
        let uv = [[0.1, 0.9], [3.0, 0.2], [-1.5, 7.0]];
        let plane = UvPlane::new(v, uv);
        // Inside and outside the triangle (extrapolated, as helper lanes do).
        for d in [DVec3::new(0.01, 0.02, -1.0), DVec3::new(0.5, -0.4, -1.0), DVec3::new(-0.9, 0.8, -1.0)] {
            let (_, b1, b2) = intersect_plane(&v, d).unwrap();
            let b0 = 1.0 - b1 - b2;
            let want = [0, 1].map(|k| b0 * uv[0][k] + b1 * uv[1][k] + b2 * uv[2][k]);
            let got = plane.at(d);
            assert!((got[0] - want[0]).abs() < 1e-12 && (got[1] - want[1]).abs() < 1e-12, "{got:?} vs {want:?}");
        }
    }
}
