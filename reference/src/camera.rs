//! Primary rays: which ray the reference casts for a pixel (or a sub-pixel sample), and the
//! packet of rays in flight that Embree's filter callbacks look at.
//!
//! The GPU rasterizes pixel `(x, y)` at its centre, NDC `x = 2(x + 0.5)/W − 1`,
//! `y = 1 − 2(y + 0.5)/H`. The reference unprojects that point through the inverse of
//! `clip_from_view · view_from_world` (f64) and casts from the eye. Directions are scaled so
//! that their view-space `z` is exactly −1: the ray parameter `t` *is* the view-space depth, the
//! near and far planes become `tnear = near`, `tfar = far`, and the depth test ("less") is a
//! comparison of `t`.
//!
//! At fixed view depth the direction is an affine function of the pixel position, so the
//! camera stores the direction at the pixel origin and its steps per pixel in x and y (computed
//! once by unprojection; [`RayCamera::unproject_world`] is the per-ray unprojection they equal,
//! to rounding).

use glam::{DMat4, DVec3};

use crate::PACKET;

/// The camera as the reference casts it: eye, affine per-pixel directions, near and far.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayCamera {
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// World-space eye.
    pub eye: DVec3,
    /// Near plane distance (view depth).
    pub near: f64,
    /// Far plane distance (view depth).
    pub far: f64,
    /// `view_from_world` of the frame.
    pub view_from_world: DMat4,
    /// `clip_from_view · view_from_world`.
    pub clip_from_world: DMat4,
    world_from_clip: DMat4,
    view_from_clip: DMat4,
    // Directions (view z = −1) at pixel position (0, 0) (the top-left corner) and their steps
    // per pixel: dir(sx, sy) = d0 + sx·dx + sy·dy.
    view_d0: DVec3,
    view_dx: DVec3,
    view_dy: DVec3,
    world_d0: DVec3,
    world_dx: DVec3,
    world_dy: DVec3,
}

impl RayCamera {
    /// The camera of `camera` for a `size[0] × size[1]` frame.
    pub fn new(camera: &scene::Camera, size: [u32; 2]) -> Self {
        let aspect = size[0] as f64 / size[1] as f64;
        let view_from_world = camera.view_from_world();
        let clip_from_view = camera.clip_from_view(aspect);
        let clip_from_world = clip_from_view * view_from_world;
        let mut c = RayCamera {
            width: size[0],
            height: size[1],
            eye: camera.eye(),
            near: camera.near,
            far: camera.far,
            view_from_world,
            clip_from_world,
            world_from_clip: clip_from_world.inverse(),
            view_from_clip: clip_from_view.inverse(),
            view_d0: DVec3::ZERO,
            view_dx: DVec3::ZERO,
            view_dy: DVec3::ZERO,
            world_d0: DVec3::ZERO,
            world_dx: DVec3::ZERO,
            world_dy: DVec3::ZERO,
        };
        let (v0, w0) = (c.unproject_view(0.0, 0.0), c.unproject_world(0.0, 0.0));
        c.view_d0 = v0;
        c.view_dx = c.unproject_view(1.0, 0.0) - v0;
        c.view_dy = c.unproject_view(0.0, 1.0) - v0;
        c.world_d0 = w0;
        c.world_dx = c.unproject_world(1.0, 0.0) - w0;
        c.world_dy = c.unproject_world(0.0, 1.0) - w0;
        c
    }

    /// NDC of the continuous pixel position `(sx, sy)` (pixel `(x, y)`'s centre is
    /// `(x + 0.5, y + 0.5)`).
    pub fn ndc(&self, sx: f64, sy: f64) -> (f64, f64) {
        (2.0 * sx / self.width as f64 - 1.0, 1.0 - 2.0 * sy / self.height as f64)
    }

    /// View-space direction through `(sx, sy)` by unprojecting its near-plane point through
    /// `inverse(clip_from_view)`, scaled to `z = −1`.
    pub fn unproject_view(&self, sx: f64, sy: f64) -> DVec3 {
        let (nx, ny) = self.ndc(sx, sy);
        let p = self.view_from_clip.project_point3(DVec3::new(nx, ny, 0.0));
        p / -p.z
    }

    /// World-space direction through `(sx, sy)` by unprojecting its near- and far-plane points
    /// through `inverse(clip_from_view · view_from_world)`, scaled so that `t` is the view depth
    /// (the difference of the two points, not a point minus the nearby eye, keeps the digits).
    pub fn unproject_world(&self, sx: f64, sy: f64) -> DVec3 {
        let (nx, ny) = self.ndc(sx, sy);
        let a = self.world_from_clip.project_point3(DVec3::new(nx, ny, 0.0));
        let b = self.world_from_clip.project_point3(DVec3::new(nx, ny, 1.0));
        (b - a) / (self.far - self.near)
    }

    /// View-space direction through `(sx, sy)` (view z = −1; origin at the eye, the view
    /// space origin).
    #[inline]
    pub fn view_direction(&self, sx: f64, sy: f64) -> DVec3 {
        self.view_d0 + self.view_dx * sx + self.view_dy * sy
    }

    /// World-space direction through `(sx, sy)` (from [`eye`](Self::eye); `t` = view depth).
    #[inline]
    pub fn world_direction(&self, sx: f64, sy: f64) -> DVec3 {
        self.world_d0 + self.world_dx * sx + self.world_dy * sy
    }

    /// View-space direction through the centre of pixel `(x, y)`.
    #[inline]
    pub fn pixel_center_direction(&self, x: i64, y: i64) -> DVec3 {
        self.view_direction(x as f64 + 0.5, y as f64 + 0.5)
    }

    /// The pixel rectangle `[x0, x1) × [y0, y1)` that holds the projection of a world-space
    /// box, one pixel wider on each side; the whole frame when part of the box lies in front of
    /// the near plane's far side (behind or beside the eye), where projection is not bounded.
    pub fn screen_rect(&self, lo: DVec3, hi: DVec3) -> PixelRect {
        let full = PixelRect { x0: 0, y0: 0, x1: self.width, y1: self.height };
        let (mut min_x, mut min_y, mut max_x, mut max_y) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for i in 0..8 {
            let p = DVec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            );
            let v = self.view_from_world.transform_point3(p);
            if -v.z < self.near * 0.5 {
                return full;
            }
            let c = self.clip_from_world.project_point3(p);
            let sx = (c.x + 1.0) * 0.5 * self.width as f64;
            let sy = (1.0 - c.y) * 0.5 * self.height as f64;
            min_x = min_x.min(sx);
            max_x = max_x.max(sx);
            min_y = min_y.min(sy);
            max_y = max_y.max(sy);
        }
        if !(min_x.is_finite() && max_x.is_finite() && min_y.is_finite() && max_y.is_finite()) {
            return full;
        }
        let clamp = |v: f64, hi: u32| v.clamp(0.0, hi as f64) as u32;
        PixelRect {
            x0: clamp(min_x.floor() - 1.0, self.width),
            y0: clamp(min_y.floor() - 1.0, self.height),
            x1: clamp(max_x.ceil() + 1.0, self.width),
            y1: clamp(max_y.ceil() + 1.0, self.height),
        }
    }
}

/// A rectangle of pixels `[x0, x1) × [y0, y1)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct PixelRect {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// One past the last column.
    pub x1: u32,
    /// One past the last row.
    pub y1: u32,
}

impl PixelRect {
    /// Whether the block of `w × h` pixels at `(x, y)` overlaps the rectangle.
    #[inline]
    pub fn overlaps(&self, x: u32, y: u32, w: u32, h: u32) -> bool {
        x < self.x1 && x + w > self.x0 && y < self.y1 && y + h > self.y0
    }
}

/// Sub-pixel positions of an `n × n` supersampling grid, in `[0, 1)²`: the centre of each
/// stratum, row by row (deterministic; for `n = 1` the pixel centre).
pub fn sample_offsets(n: u32) -> Vec<[f64; 2]> {
    let n = n.max(1);
    let step = 1.0 / n as f64;
    (0..n * n).map(|i| [((i % n) as f64 + 0.5) * step, ((i / n) as f64 + 0.5) * step]).collect()
}

/// The standard sample positions of 4× MSAA (Vulkan's and Direct3D's, which OpenGL drivers use
/// for a 4-sample framebuffer), in `[0, 1)²` from the pixel's top-left corner: a rotated grid.
pub const MSAA4_POSITIONS: [[f64; 2]; 4] = [[0.375, 0.125], [0.875, 0.375], [0.125, 0.625], [0.625, 0.875]];

/// The exact rays of a packet: Embree casts their f32 directions, and a filter gets only those
/// and the lane (the ray id), so the queries carry these to the filters
/// ([`crate::filters::FilterContext`]).
#[derive(Clone, Copy, Debug)]
pub struct PacketRays {
    /// Exact view-space direction per lane (what decides visibility: the sample's position).
    pub view_dirs: [DVec3; PACKET],
    /// Where each lane is shaded: its own ray (`view_dirs`) with supersampling, the pixel
    /// centre's ray with MSAA (a fragment is shaded once, at the centre, for every sample its
    /// primitive covers; the hit triangle's plane is met there, barycentrics extrapolated).
    pub shade_dirs: [DVec3; PACKET],
    /// Pixel per lane (its quad gives the texture derivatives).
    pub pixels: [[u32; 2]; PACKET],
    /// Whether the shading rays pass through their pixels' centres (then a hit's own uv is
    /// the centre's, reused by the derivatives).
    pub centred: bool,
    /// Whether the shading rays differ from the visibility rays (MSAA): a hit is then shaded
    /// where the centre's ray meets its triangle's plane.
    pub shade_at_centre: bool,
}

impl Default for PacketRays {
    fn default() -> Self {
        PacketRays { view_dirs: [DVec3::ZERO; PACKET], shade_dirs: [DVec3::ZERO; PACKET], pixels: [[0; 2]; PACKET], centred: true, shade_at_centre: false }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use scene::{Camera, CameraRig};

    fn camera() -> RayCamera {
        let cam = Camera::new(CameraRig::Orbit { target: [1.0, 0.5, -2.0], yaw: 30.0, pitch: -20.0, scroll_level: 6 });
        RayCamera::new(&cam, [320, 200])
    }

    #[test]
    fn camera_affine_directions_match_unprojection() {
        let c = camera();
        for (sx, sy) in [(0.5, 0.5), (319.5, 199.5), (160.25, 17.75), (3.0, 150.0)] {
            let (a, b) = (c.world_direction(sx, sy), c.unproject_world(sx, sy));
            assert!((a - b).length() < 1e-12 * b.length(), "world {a} vs {b}");
            let (a, b) = (c.view_direction(sx, sy), c.unproject_view(sx, sy));
            assert!((a - b).length() < 1e-12 * b.length(), "view {a} vs {b}");
            assert!((a.z + 1.0).abs() < 1e-12, "view z {}", a.z);
        }
    }

    #[test]
    fn camera_ray_parameter_is_view_depth() {
        let c = camera();
        let d = c.world_direction(40.5, 90.5);
        let p = c.eye + d * 7.25;
        let v = c.view_from_world.transform_point3(p);
        assert!((v.z + 7.25).abs() < 1e-12, "view z {} for t 7.25", v.z);
        // And the point projects back to the pixel centre.
        let ndc = c.clip_from_world.project_point3(p);
        let (nx, ny) = c.ndc(40.5, 90.5);
        assert!((ndc.x - nx).abs() < 1e-12 && (ndc.y - ny).abs() < 1e-12, "{ndc} vs ({nx}, {ny})");
    }

    #[test]
    fn sample_offsets_are_stratum_centres() {
        assert_eq!(sample_offsets(1), vec![[0.5, 0.5]]);
        assert_eq!(sample_offsets(2), vec![[0.25, 0.25], [0.75, 0.25], [0.25, 0.75], [0.75, 0.75]]);
        assert_eq!(sample_offsets(3)[4], [0.5, 0.5]);
    }

    #[test]
    fn screen_rect_holds_projected_box() {
        let c = camera();
        let r = c.screen_rect(DVec3::new(0.5, 0.0, -2.5), DVec3::new(1.5, 1.0, -1.5));
        // The target (1, 0.5, -2) is at the frame's centre.
        assert!(r.overlaps(160, 100, 1, 1), "{r:?}");
        assert!(r.x1 - r.x0 < 320 && r.y1 - r.y0 < 200, "{r:?}");
    }
}
