//! The camera of the original (first and third person, 70° vertical, near 0.1, far 200) and a
//! fixed camera given by position and target. Matrices are built in f64 so the reference can
//! cast rays from the exact camera; the realtime renderer rounds them to f32 once.

use glam::{DMat3, DMat4, DVec3};
use serde::{Deserialize, Serialize};

/// How the camera is placed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)]
pub enum CameraRig {
    /// The original's camera: it looks from `eye` (the player's head) along yaw/pitch; with
    /// `scroll_level > 1` it sits `scroll_level · 0.75` behind that point (third person).
    Orbit {
        /// The player's position (first person eye, third person look-at point).
        target: [f64; 3],
        /// Turn about +Y in degrees; 0 looks along −Z, 90 along −X.
        yaw: f64,
        /// Elevation in degrees; positive looks up. Kept within ±89°.
        pitch: f64,
        /// Wheel level 1..=12; 1 is first person.
        scroll_level: u32,
    },
    /// A camera at `position` looking at `target`, +Y up.
    Fixed {
        /// Eye position.
        position: [f64; 3],
        /// Look-at point.
        target: [f64; 3],
    },
}

/// A camera: placement plus projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Placement.
    pub rig: CameraRig,
    /// Vertical field of view in degrees.
    pub fov_y_degrees: f64,
    /// Near plane distance.
    pub near: f64,
    /// Far plane distance.
    pub far: f64,
}

/// Distance behind the player per wheel level, as in the original.
pub const SCROLL_STEP: f64 = 0.75;
/// Wheel levels of the original.
pub const SCROLL_LEVELS: std::ops::RangeInclusive<u32> = 1..=12;

impl Camera {
    /// The original's projection (70°, 0.1, 200) with the given rig.
    pub fn new(rig: CameraRig) -> Self {
        Self { rig, fov_y_degrees: 70.0, near: 0.1, far: 200.0 }
    }

    /// Unit view direction.
    pub fn forward(&self) -> DVec3 {
        match self.rig {
            CameraRig::Orbit { yaw, pitch, .. } => forward_from_angles(yaw, pitch),
            CameraRig::Fixed { position, target } => {
                (DVec3::from(target) - DVec3::from(position)).normalize_or(DVec3::NEG_Z)
            }
        }
    }

    /// Whether the camera is in first person (the player's own model is not drawn then).
    pub fn is_first_person(&self) -> bool {
        matches!(self.rig, CameraRig::Orbit { scroll_level: 1, .. })
    }

    /// World-space eye position.
    pub fn eye(&self) -> DVec3 {
        match self.rig {
            CameraRig::Orbit { target, scroll_level, .. } => {
                let distance = if scroll_level <= 1 { 0.0 } else { scroll_level as f64 * SCROLL_STEP };
                DVec3::from(target) - self.forward() * distance
            }
            CameraRig::Fixed { position, .. } => DVec3::from(position),
        }
    }

    /// `view_from_world`: right-handed, camera looking along −Z, +Y up.
    pub fn view_from_world(&self) -> DMat4 {
        let eye = self.eye();
        let f = self.forward();
        // A view straight up or down has no unique "up": pick −Z/+Z as the up hint then.
        let up = if f.cross(DVec3::Y).length_squared() < 1e-12 { DVec3::Z * -f.y.signum() } else { DVec3::Y };
        DMat4::look_to_rh(eye, f, up)
    }

    /// `clip_from_view` for wgpu's clip space (depth 0..1).
    pub fn clip_from_view(&self, aspect: f64) -> DMat4 {
        DMat4::perspective_rh(self.fov_y_degrees.to_radians(), aspect, self.near, self.far)
    }
}

/// The unit direction of the original's yaw/pitch (degrees).
pub fn forward_from_angles(yaw_degrees: f64, pitch_degrees: f64) -> DVec3 {
    let (yaw, pitch) = (yaw_degrees.to_radians(), pitch_degrees.to_radians());
    DVec3::new(-yaw.sin() * pitch.cos(), pitch.sin(), -yaw.cos() * pitch.cos())
}

/// The matrix that takes object normals to the space of `m`'s output: the inverse transpose of
/// `m`'s 3×3, defined everywhere as the cofactor matrix times `sign(det)` (which has the same
/// direction wherever the inverse exists, and stays finite for a singular `m`; `sign(0) = 1`).
/// Normals are normalized after it, so its scale does not matter.
pub fn normal_matrix(m: DMat3) -> DMat3 {
    let [c0, c1, c2] = [m.x_axis, m.y_axis, m.z_axis];
    // Columns of the cofactor matrix of M (= det · M^-T).
    let cof = DMat3::from_cols(c1.cross(c2), c2.cross(c0), c0.cross(c1));
    let det = m.determinant();
    if det < 0.0 {
        -cof
    } else {
        cof
    }
}

/// The spot direction of the original's light orientation (degrees): `Ry(b) · Rx(a) · (0, −1, 0)`.
pub fn spot_direction(orientation_degrees: [f64; 2]) -> DVec3 {
    let [a, b] = orientation_degrees;
    let r = DMat3::from_rotation_y(b.to_radians()) * DMat3::from_rotation_x(a.to_radians());
    r * DVec3::NEG_Y
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn camera_third_person_sits_behind_target() {
        let cam = Camera::new(CameraRig::Orbit { target: [1.0, 2.0, 3.0], yaw: 0.0, pitch: 0.0, scroll_level: 8 });
        let eye = cam.eye();
        let expected = DVec3::new(1.0, 2.0, 3.0 + 8.0 * 0.75);
        assert!((eye - expected).length() < 1e-12, "eye {eye} expected {expected}");
        // The target projects to the centre of the view.
        let t = cam.view_from_world().transform_point3(DVec3::new(1.0, 2.0, 3.0));
        assert!(t.x.abs() < 1e-12 && t.y.abs() < 1e-12 && (t.z + 6.0).abs() < 1e-12, "target in view {t}");
    }

    #[test]
    fn camera_first_person_eye_is_target() {
        let cam = Camera::new(CameraRig::Orbit { target: [1.0, 2.0, 3.0], yaw: 30.0, pitch: -20.0, scroll_level: 1 });
        assert!(cam.is_first_person());
        assert_eq!(cam.eye(), DVec3::new(1.0, 2.0, 3.0));
    }

    #[test]
    fn camera_yaw_ninety_looks_along_negative_x() {
        let f = forward_from_angles(90.0, 0.0);
        assert!((f - DVec3::NEG_X).length() < 1e-12, "{f}");
    }

    #[test]
    fn camera_fixed_looks_at_target() {
        let cam = Camera::new(CameraRig::Fixed { position: [0.0, 5.0, 5.0], target: [0.0, 0.0, 0.0] });
        let t = cam.view_from_world().transform_point3(DVec3::ZERO);
        assert!(t.x.abs() < 1e-12 && t.y.abs() < 1e-12 && t.z < 0.0, "{t}");
        // Straight down is still a valid view.
        let down = Camera::new(CameraRig::Fixed { position: [0.0, 5.0, 0.0], target: [0.0, 0.0, 0.0] });
        assert!(down.view_from_world().is_finite());
    }

    #[test]
    fn camera_projection_maps_near_far_to_zero_one() {
        let cam = Camera::new(CameraRig::Fixed { position: [0.0; 3], target: [0.0, 0.0, -1.0] });
        let p = cam.clip_from_view(1.0);
        let near = p.project_point3(DVec3::new(0.0, 0.0, -0.1));
        let far = p.project_point3(DVec3::new(0.0, 0.0, -200.0));
        assert!(near.z.abs() < 1e-12 && (far.z - 1.0).abs() < 1e-12, "near {near} far {far}");
        // 70° vertical: a point at the top edge of the frustum maps to y = 1.
        let top = p.project_point3(DVec3::new(0.0, (35f64).to_radians().tan(), -1.0));
        assert!((top.y - 1.0).abs() < 1e-12, "{top}");
    }

    #[test]
    fn normal_matrix_matches_inverse_transpose_when_invertible() {
        let m = DMat3::from_cols_array(&[2.0, 0.3, 0.0, -0.5, 1.0, 0.2, 0.1, 0.0, 3.0]);
        let a = normal_matrix(m);
        let b = m.inverse().transpose();
        for n in [DVec3::X, DVec3::Y, DVec3::new(0.3, -0.4, 0.8)] {
            let (x, y) = ((a * n).normalize(), (b * n).normalize());
            assert!((x - y).length() < 1e-12, "{x} vs {y}");
        }
    }

    #[test]
    fn normal_matrix_mirroring_keeps_outward_normals() {
        let m = DMat3::from_diagonal(DVec3::new(-1.0, 1.0, 1.0));
        let n = normal_matrix(m) * DVec3::X;
        assert!((n - DVec3::NEG_X).length() < 1e-12, "{n}");
    }

    #[test]
    fn normal_matrix_singular_is_finite_and_flattens() {
        let m = DMat3::from_diagonal(DVec3::new(1.0, 1.0, 0.0));
        let nm = normal_matrix(m);
        assert!(nm.is_finite());
        let n = (nm * DVec3::new(0.3, 0.4, 0.5)).normalize();
        assert!((n - DVec3::Z).length() < 1e-12, "a flattened object's normals point along z: {n}");
    }

    #[test]
    fn spot_direction_of_red_light_points_at_origin() {
        let d = spot_direction([45.0, 55.0]);
        let to_origin = (-DVec3::new(1.5, 2.0, 1.0)).normalize();
        assert!(d.dot(to_origin) > 0.99, "{d} vs {to_origin}");
        assert!((d.length() - 1.0).abs() < 1e-12);
    }
}
