//! The stencil scene at its own size (800×800: the halos are about two pixels wide there), seen
//! by its default camera: every halo case of the frame contract, found through the mask target
//! (R object + 1, G halo bit + 1, B glass object + 1) and checked in the colour frame.

use std::collections::HashSet;
use std::sync::OnceLock;

use realtime::Frame;
use scene::Scene;

use crate::util::{bundled, capture, id, object, pixels_where};

const BLUE: [u8; 4] = [0, 0, 255, 255];
const RED: [u8; 4] = [255, 0, 0, 255];

struct Stencil {
    scene: Scene,
    frame: Frame,
}

/// The default frame, rendered once for every test here.
fn stencil() -> &'static Stencil {
    static FRAME: OnceLock<Stencil> = OnceLock::new();
    FRAME.get_or_init(|| {
        let scene = bundled("stencil");
        let frame = capture("stencil", &scene, false);
        Stencil { scene, frame }
    })
}

/// The default frame with `name` hidden.
fn without(name: &str) -> (Scene, Frame) {
    let mut scene = bundled("stencil");
    let i = object(&scene, name);
    scene.objects[i].visible = false;
    let frame = capture(&format!("stencil-without-{}", name.replace(' ', "-")), &scene, false);
    (scene, frame)
}

fn halo_bit(scene: &Scene, name: &str) -> u8 {
    let e = scene::Effects::of(scene);
    e.halo_bit(object(scene, name)).unwrap_or_else(|| panic!("{name} has no halo")) as u8
}

#[test]
fn stencil_ally_halo_shows_over_the_rock_that_hides_it() {
    let Stencil { scene, frame } = stencil();
    let (ally, rock) = (object(scene, "ally"), object(scene, "rock"));
    let bit = halo_bit(scene, "ally");
    let visible_ally = pixels_where(frame, |m| m[0] == id(ally));
    assert!(visible_ally.is_empty(), "the ally should be hidden behind the rock, yet {} of its pixels are nearest", visible_ally.len());
    let over_rock = pixels_where(frame, |m| m[1] == bit + 1 && m[0] == id(rock));
    assert!(over_rock.len() >= 100, "ally halo pixels over the rock: {} (want ≥ 100)", over_rock.len());
    for &(x, y) in &over_rock {
        assert_eq!(frame.pixel(x, y), BLUE, "ally halo pixel ({x}, {y}) over the rock is pure blue");
    }
    // The ally marks its whole silhouette even where it fails the depth test, so its halo is a
    // ring, the very ring it has with the rock out of the way.
    let (_, clear) = without("rock");
    let ring = |f: &Frame| pixels_where(f, |m| m[1] == bit + 1).into_iter().collect::<HashSet<_>>();
    let (hidden, in_view) = (ring(frame), ring(&clear));
    let silhouette = pixels_where(&clear, |m| m[0] == id(ally));
    let filled = silhouette.iter().filter(|p| hidden.contains(p)).count();
    assert_eq!(filled, 0, "the ally's halo covers {filled} of its own {} silhouette pixels behind the rock", silhouette.len());
    assert_eq!(hidden.len(), in_view.len(), "ally ring pixels behind the rock vs in view");
    assert!(hidden == in_view, "the ally's ring differs behind the rock: {} pixels not in its unobstructed ring", hidden.difference(&in_view).count());
}

#[test]
fn stencil_enemy_halo_missing_exactly_where_the_rock_hides_the_enemy() {
    let Stencil { scene, frame } = stencil();
    let (enemy, rock) = (object(scene, "enemy partly hidden"), object(scene, "rock"));
    let bit = halo_bit(scene, "enemy partly hidden");
    let (_, clear) = without("rock");
    let ring = |f: &Frame| pixels_where(f, |m| m[1] == bit + 1).into_iter().collect::<HashSet<_>>();
    let (partial, full) = (ring(frame), ring(&clear));
    let enemy_visible = pixels_where(frame, |m| m[0] == id(enemy)).len();
    let enemy_full = pixels_where(&clear, |m| m[0] == id(enemy)).len();
    assert!(enemy_visible > 200 && enemy_visible + 100 < enemy_full, "partly hidden: {enemy_visible} of {enemy_full} enemy pixels visible");
    assert!(!partial.is_empty() && partial.len() + 20 < full.len(), "ring pixels: {} partly hidden vs {} in full view", partial.len(), full.len());
    let m = frame.masks.as_ref().unwrap();
    for &(x, y) in full.difference(&partial) {
        let mask = m.texel(x, y);
        assert_eq!(mask[0], id(rock), "ring pixel ({x}, {y}) missing from the partly hidden enemy's halo is not behind the rock: mask {mask:?}");
    }
    for &(x, y) in &partial {
        assert!(full.contains(&(x, y)), "halo pixel ({x}, {y}) of the partly hidden enemy is not part of its full ring");
        assert_eq!(frame.pixel(x, y), RED, "enemy halo pixel ({x}, {y}) is pure red");
    }
}

#[test]
fn stencil_enemy_in_view_has_a_full_ring() {
    let Stencil { scene, frame } = stencil();
    let enemy = object(scene, "enemy in view");
    let bit = halo_bit(scene, "enemy in view");
    let m = frame.masks.as_ref().unwrap();
    let body = pixels_where(frame, |p| p[0] == id(enemy));
    let ring = pixels_where(frame, |p| p[1] == bit + 1);
    assert!(body.len() > 500 && ring.len() > 150, "enemy in view: {} body pixels, {} ring pixels", body.len(), ring.len());
    // Every pixel at the edge of the silhouette borders the ring: nothing cuts it.
    let mut open = vec![];
    for &(x, y) in &body {
        for (dx, dy) in [(-1i32, 0i32), (1, 0), (0, -1), (0, 1)] {
            let (nx, ny) = (x as i32 + dx, y as i32 + dy);
            let n = m.texel(nx as u32, ny as u32);
            if n[0] != id(enemy) && n[1] != bit + 1 {
                open.push(((x, y), n));
            }
        }
    }
    assert!(open.is_empty(), "{} silhouette edge pixels of the enemy in view have no halo beside them, e.g. {:?}", open.len(), &open[..open.len().min(5)]);
    for &(x, y) in &ring {
        assert_eq!(frame.pixel(x, y), RED, "enemy halo pixel ({x}, {y})");
    }
}

#[test]
fn stencil_halo_never_inside_its_own_silhouette() {
    let Stencil { scene, frame } = stencil();
    for h in scene::Effects::of(scene).halos {
        let inside = pixels_where(frame, |m| m[1] == h.bit as u8 + 1 && m[0] == id(h.object));
        assert!(inside.is_empty(), "halo of {} drawn over its own monkey at {} pixels, e.g. {:?}", scene.objects[h.object].name, inside.len(), inside.first());
    }
}

#[test]
fn stencil_halos_show_through_the_glass_and_its_frame() {
    let Stencil { scene, frame } = stencil();
    let glass = object(scene, "glass wall");
    // The wall's opaque frame: exactly its grey where nothing is behind the wall but sky/ground.
    let mut empty = bundled("stencil");
    for name in ["ally", "enemy in view", "enemy partly hidden"] {
        let i = object(&empty, name);
        empty.objects[i].visible = false;
    }
    let bare = capture("stencil-without-monkeys", &empty, false);
    let grey = [128, 128, 128, 255];
    let frame_pixels: HashSet<_> = pixels_where(&bare, |m| m[2] == id(glass)).into_iter().filter(|&(x, y)| bare.pixel(x, y) == grey).collect();
    assert!(frame_pixels.len() > 1000, "wall frame pixels: {}", frame_pixels.len());
    let mut over_frame = 0;
    for h in scene::Effects::of(scene).halos {
        let name = &scene.objects[h.object].name;
        let through = pixels_where(frame, |m| m[1] == h.bit as u8 + 1 && m[2] == id(glass));
        assert!(through.len() > 50, "halo of {name} seen through the glass: {} pixels", through.len());
        let colour = if h.ally { BLUE } else { RED };
        for &(x, y) in &through {
            assert_eq!(frame.pixel(x, y), colour, "halo of {name} at ({x}, {y}) behind the glass is not tinted by it");
        }
        over_frame += through.iter().filter(|p| frame_pixels.contains(p)).count();
    }
    assert!(over_frame > 5, "halo pixels drawn over the wall's opaque frame: {over_frame}");
}

/// The wall's tint from one side: the centre pixel of a view straight through a pane equals
/// `α·pane + (1 − α)·background`, the background read from the same view without the wall.
fn assert_tint(side: &str, position: [f64; 3], target: [f64; 3], pane: [f64; 3]) {
    let mut scene = bundled("stencil");
    scene::Overrides { camera: Some((position, target)), size: Some([64, 64]), ..Default::default() }.apply(&mut scene).unwrap();
    let with = capture(&format!("stencil-tint-{side}"), &scene, false);
    let glass = object(&scene, "glass wall");
    scene.objects[glass].visible = false;
    let behind = capture(&format!("stencil-tint-{side}-bare"), &scene, false);
    let alpha = scene::procedural::GLASS_PANE_ALPHA as f64 / 255.0;
    for (x, y) in [(32, 32), (28, 36), (36, 28)] {
        assert_eq!(with.mask(x, y).unwrap()[2], id(glass), "{side}: ({x}, {y}) sees the glass");
        let (c, b) = (with.pixel(x, y), behind.pixel(x, y));
        for k in 0..3 {
            let expect = alpha * pane[k] + (1.0 - alpha) * b[k] as f64 / 255.0;
            let got = c[k] as f64 / 255.0;
            assert!((got - expect).abs() <= 2.0 / 255.0, "{side} ({x}, {y}) channel {k}: {} vs expected {:.1} (behind {:?})", c[k], expect * 255.0, b);
        }
        assert_ne!(c, b, "{side}: the wall changes the pixel");
    }
}

#[test]
fn stencil_wall_tints_what_is_behind_it_from_both_sides() {
    // From the player's side through the green (middle) pane, and from behind through the blue
    // pane (z < −1), which the reverse side shows on the viewer's left.
    assert_tint("front", [6.0, 0.2, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
    assert_tint("back", [0.5, 0.0, -2.0], [2.0, 0.0, -2.0], [0.0, 0.0, 1.0]);
}

#[test]
fn stencil_depth24_format_draws_the_same_halos() {
    let Stencil { scene, frame } = stencil();
    let mut r = realtime::Renderer::new_headless().unwrap();
    r.set_stencil_format(wgpu::TextureFormat::Depth24PlusStencil8).unwrap();
    assert!(r.set_stencil_format(wgpu::TextureFormat::Depth32Float).is_err(), "a format without stencil is refused");
    let other = r.capture(scene, &realtime::CaptureOptions { hdr: false, masks: true, msaa: 1, ..Default::default() }).unwrap();
    assert_eq!(other.plan.depth_format, "Depth24PlusStencil8");
    let (a, b) = (frame.masks.as_ref().unwrap(), other.masks.as_ref().unwrap());
    let differ = a.rgba.chunks_exact(4).zip(b.rgba.chunks_exact(4)).filter(|(x, y)| x[1] != y[1]).count();
    assert!(differ <= 20, "halo masks differ at {differ} pixels between {} and Depth24PlusStencil8", frame.plan.depth_format);
}
