//! The sky's cube map on the GPU, from worked values: OpenGL 4.6 core, table 8.19 ("Selection of
//! cube map images"), written out here by hand, against the frames the realtime renderer draws
//! (wgpu's cube faces are OpenGL's: array layers +X, −X, +Y, −Y, +Z, −Z).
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
use realtime::CaptureOptions;
use scene::mutants::Mutant;
use scene::texture::Filter;
use scene::{Image, Pass, Scene, Sky};

use crate::util::{out_dir, renderer};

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

/// A scene of the sky alone (its one object hidden), `size` pixels, a fixed camera at the origin
/// looking along `look`, vertical field of view `fov`.
fn sky_scene(size: [u32; 2], look: [f64; 3], fov: f64, faces: [Image; 6], filter: Filter) -> Scene {
    let dir = out_dir();
    let text = format!(
        "size = [{}, {}]\n[camera]\nmode = \"fixed\"\nposition = [0.0, 0.0, 0.0]\ntarget = [{}, {}, {}]\nfov_y = {fov}\n\
         [materials.m]\nlit = false\n[[objects]]\nname = \"hidden\"\nmesh = {{ kind = \"cube\" }}\nmaterial = \"m\"\nvisible = false\n",
        size[0], size[1], look[0], look[1], look[2]
    );
    let mut scene = scene::parse(&dir.join("sky.toml"), &text).unwrap_or_else(|e| panic!("{e}"));
    scene.sky = Some(Sky::new(faces, filter, Pass::LightMarkers));
    scene
}

fn draw(scene: &Scene) -> scene::Image {
    renderer().capture(scene, &CaptureOptions { msaa: 1, ..Default::default() }).unwrap_or_else(|e| panic!("{e}")).color
}

/// Six 3×3 frames, fov 90°, from the origin along each axis: each pixel's ray is a face's centre
/// (the middle pixel), a corner (the four corner pixels) or an edge midpoint (the others), its
/// minor components ±2/3 — inside one texel of a 3×3 face with nearest filtering (s, t ∈ {1/6,
/// 1/2, 5/6}).
///
/// Looking along `f` with +Y up (−Z up looking straight up, +Z looking straight down), screen
/// right is `f × up` and pixel `(x, y)` looks along `f + xn·right + yn·up`, `xn = (2x + 1)/3 − 1`,
/// `yn = 1 − (2y + 1)/3`. By the table, on every face that is `sc = −xn`, `tc = −yn`: pixel
/// `(x, y)` shows column `2 − x`, row `y` (seen from inside, an image appears mirrored left to
/// right, its first row at the top).
const ALONG: [([f64; 3], u8); 6] = [([1.0, 0.0, 0.0], 0), ([-1.0, 0.0, 0.0], 1), ([0.0, 1.0, 0.0], 2), ([0.0, -1.0, 0.0], 3), ([0.0, 0.0, 1.0], 4), ([0.0, 0.0, -1.0], 5)];

#[test]
fn sky_faces_centres_corners_and_edges_look_up_the_tables_texel() {
    for (look, face) in ALONG {
        let frame = draw(&sky_scene([3, 3], look, 90.0, labelled_faces(), Filter::Nearest));
        for y in 0..3u32 {
            for x in 0..3u32 {
                let (col, row) = (2 - x as u8, y as u8);
                let want = [10 + 40 * face, 30 + 60 * col, 30 + 60 * row, 255];
                assert_eq!(frame.texel(x, y), want, "looking along {look:?}: pixel ({x}, {y}) is face {face}, column {col}, row {row}");
            }
        }
    }
}

/// Flat-coloured faces seen down +Z with a 120° field of view: every pixel takes the colour of
/// the face its ray's major axis selects, a closed form over the whole frame. Nearest filtering,
/// so that the GPU's seamless filtering (which mixes a neighbour face's texels within half a
/// texel of an edge under linear filtering) changes nothing; pixels whose two largest
/// components are within f32 rounding of each other are left out (which face wins a tie is the
/// GPU's rounding).
#[test]
fn sky_alone_frame_is_the_major_axis_face_colour() {
    let colours: [[u8; 4]; 6] = [[200, 40, 40, 255], [40, 200, 40, 255], [40, 40, 200, 255], [200, 200, 40, 255], [40, 200, 200, 255], [200, 40, 200, 255]];
    let (w, h) = (64u32, 48u32);
    let frame = draw(&sky_scene([w, h], [0.0, 0.0, 1.0], 120.0, colours.map(|c| Image::solid(8, 8, c)), Filter::Nearest));
    // Looking down +Z with +Y up: screen right is −X.
    let tan = 60f64.to_radians().tan();
    let aspect = w as f64 / h as f64;
    let (mut checked, mut ties) = (0u32, 0u32);
    for y in 0..h {
        for x in 0..w {
            let xn = 2.0 * (x as f64 + 0.5) / w as f64 - 1.0;
            let yn = 1.0 - 2.0 * (y as f64 + 0.5) / h as f64;
            let d = DVec3::new(-xn * tan * aspect, yn * tan, 1.0);
            let a = d.abs();
            let mut sorted = [a.x, a.y, a.z];
            sorted.sort_by(f64::total_cmp);
            if sorted[2] - sorted[1] < 1e-4 * sorted[2] {
                ties += 1;
                continue;
            }
            let face = if a.x >= a.y && a.x >= a.z {
                if d.x > 0.0 { 0 } else { 1 }
            } else if a.y >= a.z {
                if d.y > 0.0 { 2 } else { 3 }
            } else {
                4
            };
            assert_eq!(frame.texel(x, y), colours[face], "pixel ({x}, {y}), direction {d}");
            checked += 1;
        }
    }
    // (The ties are the pixels on the frame's diagonals, where |x| = |y| exactly.)
    assert!(ties * 50 < w * h && checked + ties == w * h, "{checked} pixels checked, {ties} ties left out");
}

/// The bundled scenes draw the sky: the top rows see only the sky, not the clear colour (which
/// `sky-depth-less`, the sky never passing its depth test at the far plane, leaves there); in
/// the stencil scene's order the sky is drawn before the glass, which blends over it
/// (`sky-after-glass` replaces the glass where only the sky is behind it).
#[test]
fn sky_bundled_scenes_draw_it_behind_everything() {
    let stencil = crate::util::bundled("stencil");
    assert_eq!(stencil.sky.as_ref().map(|s| s.after), Some(Pass::HaloObjects));
    let lighting = crate::util::bundled("lighting");
    assert_eq!(lighting.sky.as_ref().map(|s| s.after), Some(Pass::LightMarkers));
    let with = |scene: &Scene, m: Mutant| renderer().capture(scene, &CaptureOptions { msaa: 1, inject: m.into(), ..Default::default() }).unwrap_or_else(|e| panic!("{e}")).color;
    for scene in [&stencil, &lighting] {
        let frame = draw(scene);
        let (x, y) = (frame.width / 2, 1);
        assert_ne!(frame.texel(x, y), [255, 255, 255, 255], "{}: the sky at the top, not the clear colour", scene.name);
        assert_eq!(with(scene, Mutant::SkyDepthLess).texel(x, y), [255, 255, 255, 255], "{}: sky-depth-less leaves the clear colour", scene.name);
    }
    // The bundled stencil view has no pane against the sky; the hard case has.
    let glass = scene::load(&scene::assets_dir().join("scenes/hard/sky-behind-glass.toml")).unwrap();
    let (frame, after) = (draw(&glass), with(&glass, Mutant::SkyAfterGlass));
    let changed = frame.rgba.chunks(4).zip(after.rgba.chunks(4)).filter(|(a, b)| a != b).count();
    assert!(changed > 1000, "the glass over the sky: {changed} pixels change when the sky is drawn after it");
}
