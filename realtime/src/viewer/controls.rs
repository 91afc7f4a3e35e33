//! The original's controls as plain functions on the scene, so that real input and scripted
//! input move the camera through the very same code: W/A/S/D move the orbit camera's target in
//! the camera's horizontal frame, the mouse turns it (0.01 rad per pixel while the cursor is
//! captured), the wheel steps the third-person distance (`scroll_level · 0.75`, level 1..=12,
//! level 1 = first person). The player's model follows through [`Scene::sync_player`].

use scene::camera::SCROLL_LEVELS;
use scene::{CameraRig, Scene};

/// Radians of turn per pixel of mouse motion, as in the original.
pub const TURN_PER_PIXEL: f64 = 0.01;
/// Walking speed in scene units per second.
pub const MOVE_SPEED: f64 = 3.0;
/// The pitch limit of the scene file (degrees).
pub const PITCH_LIMIT: f64 = 89.0;
/// Pixels of a touchpad's smooth scroll that make one wheel step.
pub const PIXELS_PER_WHEEL_STEP: f64 = 50.0;

/// A key the viewer acts on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Key {
    /// Next scene.
    T,
    /// Forward.
    W,
    /// Left.
    A,
    /// Back.
    S,
    /// Right.
    D,
    /// Capture or release the cursor.
    Space,
    /// Quit.
    Escape,
    /// Next debug view (`scene::view`).
    V,
    /// Next display of an extension's panel (`compare view`: realtime, reference, FLIP, error).
    R,
    /// Capture the next frame in a graphics debugger (RenderDoc), where one is attached.
    F12,
}

impl Key {
    /// Parses a key name as scripts write it (case-insensitive).
    pub fn parse(s: &str) -> Option<Key> {
        Some(match s.to_ascii_lowercase().as_str() {
            "t" => Key::T,
            "w" => Key::W,
            "a" => Key::A,
            "s" => Key::S,
            "d" => Key::D,
            "space" => Key::Space,
            "escape" | "esc" => Key::Escape,
            "v" => Key::V,
            "r" => Key::R,
            "f12" => Key::F12,
            _ => return None,
        })
    }

    /// The key of a winit key event, if the viewer uses it.
    pub fn from_winit(key: &winit::keyboard::Key) -> Option<Key> {
        use winit::keyboard::{Key as K, NamedKey};
        match key {
            K::Named(NamedKey::Space) => Some(Key::Space),
            K::Named(NamedKey::Escape) => Some(Key::Escape),
            K::Named(NamedKey::F12) => Some(Key::F12),
            K::Character(c) => Key::parse(c.as_str()),
            _ => None,
        }
    }
}

/// Which movement keys are down.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Held {
    /// W
    pub forward: bool,
    /// S
    pub back: bool,
    /// A
    pub left: bool,
    /// D
    pub right: bool,
}

impl Held {
    /// Records a movement key going down or up; other keys are ignored.
    pub fn set(&mut self, key: Key, down: bool) {
        match key {
            Key::W => self.forward = down,
            Key::S => self.back = down,
            Key::A => self.left = down,
            Key::D => self.right = down,
            _ => {}
        }
    }

    /// Whether any movement key is down.
    pub fn any(&self) -> bool {
        self.forward || self.back || self.left || self.right
    }
}

/// Moves the orbit camera's target by `dt` seconds of the held keys, in the camera's horizontal
/// frame (forward is the view direction with its vertical part removed). A fixed camera does
/// not move.
pub fn walk(scene: &mut Scene, held: Held, dt: f64) {
    let CameraRig::Orbit { target, yaw, .. } = &mut scene.camera.rig else { return };
    let (s, c) = yaw.to_radians().sin_cos();
    let forward = [-s, 0.0, -c];
    let right = [c, 0.0, -s];
    let f = (held.forward as i32 - held.back as i32) as f64;
    let r = (held.right as i32 - held.left as i32) as f64;
    if f == 0.0 && r == 0.0 {
        return;
    }
    let step = MOVE_SPEED * dt;
    for k in 0..3 {
        target[k] += step * (f * forward[k] + r * right[k]);
    }
    scene.sync_player();
}

/// Turns the orbit camera by a mouse motion of `(dx, dy)` pixels: right turns right, down looks
/// down; the pitch stays within ±89°.
pub fn turn(scene: &mut Scene, dx: f64, dy: f64) {
    let CameraRig::Orbit { yaw, pitch, .. } = &mut scene.camera.rig else { return };
    *yaw -= (dx * TURN_PER_PIXEL).to_degrees();
    *yaw = yaw.rem_euclid(360.0);
    *pitch = (*pitch - (dy * TURN_PER_PIXEL).to_degrees()).clamp(-PITCH_LIMIT, PITCH_LIMIT);
    scene.sync_player();
}

/// Steps the wheel level by `steps` (positive = wheel up = closer), within 1..=12.
pub fn wheel(scene: &mut Scene, steps: i32) {
    let CameraRig::Orbit { scroll_level, .. } = &mut scene.camera.rig else { return };
    let level = (*scroll_level as i64 - steps as i64).clamp(*SCROLL_LEVELS.start() as i64, *SCROLL_LEVELS.end() as i64);
    *scroll_level = level as u32;
    scene.sync_player();
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stencil() -> Scene {
        scene::load(&scene::assets_dir().join("scenes/stencil.toml")).unwrap()
    }

    fn rig(s: &Scene) -> ([f64; 3], f64, f64, u32) {
        match s.camera.rig {
            CameraRig::Orbit { target, yaw, pitch, scroll_level } => (target, yaw, pitch, scroll_level),
            CameraRig::Fixed { .. } => panic!("orbit camera expected"),
        }
    }

    #[test]
    fn walk_forward_follows_the_view_direction_on_the_ground() {
        let mut s = stencil();
        let (before, ..) = rig(&s);
        let f = s.camera.forward();
        walk(&mut s, Held { forward: true, ..Default::default() }, 1.0);
        let (after, ..) = rig(&s);
        let moved = [after[0] - before[0], after[1] - before[1], after[2] - before[2]];
        assert!(moved[1].abs() < 1e-12, "no vertical motion: {moved:?}");
        let len = (moved[0] * moved[0] + moved[2] * moved[2]).sqrt();
        assert!((len - MOVE_SPEED).abs() < 1e-9, "{len}");
        assert!(moved[0] * f.x + moved[2] * f.z > 0.0, "forward: {moved:?} vs {f}");
        let p = s.player.unwrap();
        assert_eq!(s.objects[p].transform.translation, after, "the player's model follows");
    }

    #[test]
    fn walk_right_is_perpendicular_and_left_undoes_it() {
        let mut s = stencil();
        let (before, ..) = rig(&s);
        walk(&mut s, Held { right: true, ..Default::default() }, 0.5);
        let (mid, ..) = rig(&s);
        let f = s.camera.forward();
        let moved = [mid[0] - before[0], mid[2] - before[2]];
        assert!((moved[0] * f.x + moved[1] * f.z).abs() < 1e-9);
        // Right of a camera looking along −X (yaw 90) is −Z.
        assert!(moved[1] < 0.0, "{moved:?}");
        walk(&mut s, Held { left: true, ..Default::default() }, 0.5);
        let (back, ..) = rig(&s);
        for k in 0..3 {
            assert!((back[k] - before[k]).abs() < 1e-12);
        }
    }

    #[test]
    fn turn_uses_a_hundredth_of_a_radian_per_pixel_and_clamps_pitch() {
        let mut s = stencil();
        let (_, yaw, pitch, _) = rig(&s);
        turn(&mut s, 10.0, 0.0);
        let (_, yaw2, ..) = rig(&s);
        assert!(((yaw - yaw2) - 0.1f64.to_degrees()).abs() < 1e-9, "{yaw} → {yaw2}");
        turn(&mut s, 0.0, 1e6);
        let (_, _, p, _) = rig(&s);
        assert_eq!(p, -PITCH_LIMIT, "from {pitch}");
    }

    #[test]
    fn wheel_reaches_first_person_and_hides_the_player() {
        let mut s = stencil();
        wheel(&mut s, 100);
        assert_eq!(rig(&s).3, 1);
        assert!(!s.objects[s.player.unwrap()].visible);
        wheel(&mut s, -100);
        assert_eq!(rig(&s).3, 12);
        assert!(s.objects[s.player.unwrap()].visible);
    }

    #[test]
    fn key_names_parse() {
        assert_eq!(Key::parse("Space"), Some(Key::Space));
        assert_eq!(Key::parse("escape"), Some(Key::Escape));
        assert_eq!(Key::parse("w"), Some(Key::W));
        assert_eq!(Key::parse("q"), None);
    }
}
