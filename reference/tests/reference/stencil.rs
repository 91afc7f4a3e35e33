//! The bundled stencil scene's masks. Its file says where everything is: the ally hidden behind
//! the rock (its halo shows through it), one enemy in plain view, one partly hidden by the rock.

use crate::util::{bundled, render};

fn object(scene: &scene::Scene, name: &str) -> usize {
    scene.objects.iter().position(|o| o.name == name).unwrap_or_else(|| panic!("no object {name:?}"))
}

fn stencil_scene() -> scene::Scene {
    let mut s = bundled("stencil");
    s.size = [400, 400];
    s
}

#[test]
fn stencil_ally_ring_shows_over_the_rock_that_hides_it() {
    let scene = stencil_scene();
    let frame = render(&scene);
    let (rock, ally) = (object(&scene, "rock"), object(&scene, "ally"));
    let bit = scene::Effects::of(&scene).halo_bit(ally).unwrap() as usize;
    let ally_visible = frame.object_id.iter().filter(|&&id| id as usize == ally + 1).count();
    let over_rock = (0..frame.object_id.len()).filter(|&i| frame.halo_masks[bit][i] == 1 && frame.object_id[i] as usize == rock + 1).count();
    let ring = frame.halo_masks[bit].iter().filter(|&&m| m == 1).count();
    assert!(ally_visible < 10, "the ally should be hidden behind the rock, {ally_visible} pixels show it");
    assert!(over_rock > 30 && over_rock * 10 > ring * 8, "ally ring: {ring} pixels, {over_rock} of them over the rock");
    // The mask target says the same thing: G = bit + 1 where the ally's halo is the last drawn.
    let g = (0..frame.object_id.len()).filter(|&i| frame.masks.rgba[i * 4 + 1] as usize == bit + 1).count();
    assert!(g > 0 && g <= ring, "mask target G marks {g} ally pixels, the halo mask {ring}");
}

#[test]
fn stencil_enemy_ring_is_cut_where_the_rock_hides_it() {
    let scene = stencil_scene();
    let frame = render(&scene);
    let (rock, enemy) = (object(&scene, "rock"), object(&scene, "enemy partly hidden"));
    let bit = scene::Effects::of(&scene).halo_bit(enemy).unwrap() as usize;
    let mut no_rock = scene.clone();
    no_rock.objects[rock].visible = false;
    let open = render(&no_rock);
    // Bits are assigned in file order among halo objects: hiding the rock does not change them.
    assert_eq!(scene::Effects::of(&no_rock).halo_bit(enemy).unwrap() as usize, bit);
    let n = frame.object_id.len();
    let rock_px = |i: usize| frame.object_id[i] as usize == rock + 1;
    let visible = (0..n).filter(|&i| frame.halo_masks[bit][i] == 1).count();
    let over_rock = (0..n).filter(|&i| frame.halo_masks[bit][i] == 1 && rock_px(i)).count();
    let cut = (0..n).filter(|&i| open.halo_masks[bit][i] == 1 && rock_px(i)).count();
    assert!(visible > 20, "the enemy's ring shows where nothing hides it: {visible} pixels");
    assert_eq!(over_rock, 0, "the enemy's ring never shows over the rock in front of it");
    assert!(cut > 10, "without the rock the ring covers {cut} pixels the rock hides: the cut");
    // Where the rock does not hide it, the ring is unchanged.
    let elsewhere = (0..n).filter(|&i| !rock_px(i) && frame.halo_masks[bit][i] != open.halo_masks[bit][i]).count();
    assert_eq!(elsewhere, 0, "{elsewhere} ring pixels away from the rock changed");
}

#[test]
fn stencil_halos_show_through_glass() {
    let scene = stencil_scene();
    let frame = render(&scene);
    let glass = object(&scene, "glass wall");
    let n = frame.object_id.len();
    let halo_behind_glass = (0..n).filter(|&i| frame.masks.rgba[i * 4 + 1] > 0 && frame.masks.rgba[i * 4 + 2] as usize == glass + 1).count();
    assert!(halo_behind_glass > 50, "halos drawn where glass was composited: {halo_behind_glass}");
    // The halo pixel keeps the halo's flat colour (drawn after the glass).
    let i = (0..n).find(|&i| frame.masks.rgba[i * 4 + 1] == 1).expect("an ally halo pixel");
    assert_eq!(frame.color.rgba[i * 4..i * 4 + 3], [0, 0, 255]);
}
