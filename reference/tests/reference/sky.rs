//! The sky's cube map, from worked values: OpenGL 4.6 core, table 8.19 ("Selection of cube map
//! images"), written out here by hand, against the reference's lookup and its frames.
//!
//! | major axis | face | sc | tc |
//! | --- | --- | --- | --- |
//! | +rx | +X (0) | −rz | −ry |
//! | −rx | −X (1) | +rz | −ry |
//! | +ry | +Y (2) | +rx | +rz |
//! | −ry | −Y (3) | +rx | −rz |
//! | +rz | +Z (4) | +rx | −ry |
//! | −rz | −Z (5) | −rx | −ry |
//!
//! `s = (sc/|ma| + 1)/2`, `t = (tc/|ma| + 1)/2`, `t = 0` the image's first row.

use glam::DVec3;
use scene::texture::Filter;
use scene::{Image, Pass, Scene, Sky};

use crate::util::{parse_scene, render, temp_dir};

/// A 3×3 texel face per cube face, each texel its own colour: R = 10 + 40·face,
/// G = 30 + 60·column, B = 30 + 60·row.
fn labelled_faces() -> [Image; 6] {
    std::array::from_fn(|f| {
        let mut rgba = vec![];
        for row in 0..3u8 {
            for col in 0..3u8 {
                rgba.extend_from_slice(&[10 + 40 * f as u8, 30 + 60 * col, 30 + 60 * row, 255]);
            }
        }
        Image { width: 3, height: 3, rgba }
    })
}

fn texel_colour(face: u8, col: u8, row: u8) -> [u8; 3] {
    [10 + 40 * face, 30 + 60 * col, 30 + 60 * row]
}

/// A scene of the sky alone (its one object hidden), `size` pixels, a fixed camera at `eye`
/// looking at `eye + look`, vertical field of view `fov`.
fn sky_scene(name: &str, size: [u32; 2], look: [f64; 3], fov: f64, faces: [Image; 6], filter: Filter) -> Scene {
    let dir = temp_dir(name);
    let text = format!(
        "size = [{}, {}]\n[camera]\nmode = \"fixed\"\nposition = [0.0, 0.0, 0.0]\ntarget = [{}, {}, {}]\nfov_y = {fov}\n\
         [materials.m]\nlit = false\n[[objects]]\nname = \"hidden\"\nmesh = {{ kind = \"cube\" }}\nmaterial = \"m\"\nvisible = false\n",
        size[0], size[1], look[0], look[1], look[2]
    );
    let mut scene = parse_scene(&dir, &text);
    scene.sky = Some(Sky::new(faces, filter, Pass::LightMarkers));
    scene
}

#[test]
fn select_follows_table_8_19_for_each_face() {
    // (direction, face, s, t), by hand from the table: a face's centre, a corner and an edge.
    let cases: [([f64; 3], usize, f64, f64); 18] = [
        ([1.0, 0.0, 0.0], 0, 0.5, 0.5),
        ([1.0, 0.5, 0.5], 0, 0.25, 0.25), // sc = −rz = −0.5, tc = −ry = −0.5
        ([2.0, 0.0, -1.0], 0, 0.75, 0.5), // sc = 1/2
        ([-1.0, 0.0, 0.0], 1, 0.5, 0.5),
        ([-1.0, 0.5, 0.5], 1, 0.75, 0.25), // sc = +rz
        ([-2.0, -1.0, 0.0], 1, 0.5, 0.75),
        ([0.0, 1.0, 0.0], 2, 0.5, 0.5),
        ([0.5, 1.0, 0.5], 2, 0.75, 0.75), // sc = +rx, tc = +rz
        ([-1.0, 2.0, 0.0], 2, 0.25, 0.5),
        ([0.0, -1.0, 0.0], 3, 0.5, 0.5),
        ([0.5, -1.0, 0.5], 3, 0.75, 0.25), // tc = −rz
        ([0.0, -2.0, -1.0], 3, 0.5, 0.75),
        ([0.0, 0.0, 1.0], 4, 0.5, 0.5),
        ([0.5, 0.5, 1.0], 4, 0.75, 0.25), // sc = +rx, tc = −ry
        ([0.0, -1.0, 2.0], 4, 0.5, 0.75),
        ([0.0, 0.0, -1.0], 5, 0.5, 0.5),
        ([0.5, 0.5, -1.0], 5, 0.25, 0.25), // sc = −rx
        ([-1.0, 0.0, -2.0], 5, 0.75, 0.5),
    ];
    for (d, face, s, t) in cases {
        let got = reference::sky::select(DVec3::from(d)).expect("a direction");
        assert_eq!(got, (face, s, t), "direction {d:?}");
    }
    assert_eq!(reference::sky::select(DVec3::ZERO), None);
}

/// Six 3×3 frames, fov 90°, from the origin along each axis: each pixel's ray is a face's
/// centre (the middle pixel), a corner (the four corner pixels) or an edge midpoint (the
/// others), its minor components ±2/3 — well inside one texel of a 3×3 face with nearest
/// filtering (s, t ∈ {1/6, 1/2, 5/6}).
///
/// The camera (`scene::Camera`, looking along `f` with +Y up, or −Z/+Z up when looking
/// straight up/down) puts screen-right at `r = f × up` and screen-up at `u`; pixel `(x, y)` looks
/// along `f + xn·r + yn·u` with `xn = (2x + 1)/3 − 1`, `yn = 1 − (2y + 1)/3`:
/// - along +X: r = +Z, u = +Y; the +X face's sc = −rz = −xn, tc = −ry = −yn;
/// - along −X: r = −Z, u = +Y; −X's sc = +rz = −xn, tc = −yn;
/// - along +Y: up −Z, r = −X, u = −Z; +Y's sc = +rx = −xn, tc = +rz = −yn;
/// - along −Y: up +Z, r = −X, u = +Z; −Y's sc = +rx = −xn, tc = −rz = −yn;
/// - along +Z: r = −X, u = +Y; +Z's sc = +rx = −xn, tc = −ry = −yn;
/// - along −Z: r = +X, u = +Y; −Z's sc = −rx = −xn, tc = −yn.
///
/// So on every face pixel `(x, y)` shows column `2 − x`, row `y`: seen from inside, each image
/// appears mirrored left to right, its first row at the top (the cube map's convention).
pub const ALONG: [([f64; 3], u8); 6] = [([1.0, 0.0, 0.0], 0), ([-1.0, 0.0, 0.0], 1), ([0.0, 1.0, 0.0], 2), ([0.0, -1.0, 0.0], 3), ([0.0, 0.0, 1.0], 4), ([0.0, 0.0, -1.0], 5)];

#[test]
fn sky_faces_centres_corners_and_edges_look_up_the_tables_texel() {
    for (look, face) in ALONG {
        let scene = sky_scene(&format!("sky-face-{face}"), [3, 3], look, 90.0, labelled_faces(), Filter::Nearest);
        let frame = render(&scene);
        for y in 0..3u32 {
            for x in 0..3u32 {
                let want = texel_colour(face, 2 - x as u8, y as u8);
                let got = frame.color.texel(x, y);
                assert_eq!([got[0], got[1], got[2]], want, "looking along {look:?}: pixel ({x}, {y})");
            }
        }
    }
}

/// Flat-coloured faces seen down +Z with a 120° field of view: every pixel takes the colour of
/// the face its ray's major axis selects — a closed form over the whole frame (the reference
/// filters within a face, so even next to an edge a flat face gives its own colour).
#[test]
fn sky_alone_frame_is_the_major_axis_face_colour() {
    let colours: [[u8; 4]; 6] = [[200, 40, 40, 255], [40, 200, 40, 255], [40, 40, 200, 255], [200, 200, 40, 255], [40, 200, 200, 255], [200, 40, 200, 255]];
    let faces = colours.map(|c| Image::solid(8, 8, c));
    let (w, h) = (64u32, 48u32);
    let scene = sky_scene("sky-alone", [w, h], [0.0, 0.0, 1.0], 120.0, faces, Filter::Linear);
    let frame = render(&scene);
    // Looking down +Z with +Y up: screen-right is −X.
    let tan = (60f64).to_radians().tan();
    let aspect = w as f64 / h as f64;
    let mut near_edge = 0u32;
    for y in 0..h {
        for x in 0..w {
            let xn = 2.0 * (x as f64 + 0.5) / w as f64 - 1.0;
            let yn = 1.0 - 2.0 * (y as f64 + 0.5) / h as f64;
            let d = DVec3::new(-xn * tan * aspect, yn * tan, 1.0);
            let a = d.abs();
            let face = if a.x >= a.y && a.x >= a.z {
                if d.x > 0.0 { 0 } else { 1 }
            } else if a.y >= a.z {
                if d.y > 0.0 { 2 } else { 3 }
            } else {
                4
            };
            let mut sorted = [a.x, a.y, a.z];
            sorted.sort_by(f64::total_cmp);
            if sorted[2] - sorted[1] < 1e-9 * sorted[2] {
                near_edge += 1;
                continue;
            }
            assert_eq!(frame.color.texel(x, y), colours[face], "pixel ({x}, {y}), direction {d}");
        }
    }
    // (Those are the pixels on the frame's diagonals, where |x| = |y| exactly: a tie.)
    assert!(near_edge * 50 < w * h, "{near_edge} pixels exactly on an edge");
}

#[test]
fn sky_stencil_scene_is_drawn_before_the_glass_and_lighting_last() {
    let stencil = crate::util::bundled("stencil");
    assert_eq!(stencil.sky.as_ref().map(|s| s.after), Some(Pass::HaloObjects));
    let frame = render(&stencil);
    // The top row sees only the sky: not the white clear colour, the sky's blue-ish face.
    let p = frame.color.texel(400, 2);
    assert!(p[2] > p[0] && p != [255, 255, 255, 255], "{p:?}");
    // `sky-after-glass` replaces the glass wherever only the sky is behind it; `sky-depth-less`
    // leaves the clear colour.
    let less = reference::render(&stencil, &reference::Settings { mistakes: scene::mutants::Mutant::SkyDepthLess.into(), ..Default::default() }).unwrap();
    assert_eq!(less.color.texel(400, 2), [255, 255, 255, 255]);
    // The bundled stencil view has no pane against the sky; the hard case has.
    let glass = scene::load(&scene::assets_dir().join("scenes/hard/sky-behind-glass.toml")).unwrap();
    let before = render(&glass);
    let after = reference::render(&glass, &reference::Settings { mistakes: scene::mutants::Mutant::SkyAfterGlass.into(), ..Default::default() }).unwrap();
    let changed = before.color.rgba.chunks(4).zip(after.color.rgba.chunks(4)).filter(|(a, b)| a != b).count();
    assert!(changed > 1000, "the glass over the sky: {changed} pixels");
}
