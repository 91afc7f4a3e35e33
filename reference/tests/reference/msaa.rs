//! The 4× MSAA pattern (`Settings::msaa = 4`): visibility at the four standard sample positions,
//! shading once per pixel and primitive at its centre, the samples averaged.

use reference::{render, Outputs, Settings};
use scene::{Image, Texture};

use crate::util::{parse_scene, temp_dir};

const W: u32 = 64;

/// A white unlit plane facing the camera whose right edge crosses pixel column `x0` at
/// fraction `f` of the pixel (in pixel coordinates `x0 + f`), over a black background.
fn edge_scene(x0: u32, f: f64) -> scene::Scene {
    let half = 3.0 * (35f64).to_radians().tan();
    let edge = (2.0 * (x0 as f64 + f) / W as f64 - 1.0) * half;
    let text = format!(
        r#"
name = "edge"
size = [{W}, {W}]
clear_color = [0.0, 0.0, 0.0, 1.0]
[camera]
mode = "fixed"
position = [0.0, 0.0, 3.0]
target = [0.0, 0.0, 0.0]
[materials.white]
lit = false
color = [1.0, 1.0, 1.0, 1.0]
[[objects]]
name = "plane"
mesh = {{ kind = "plane", size = 20.0 }}
material = "white"
rotation = [90.0, 0.0, 0.0]
translation = [{tx}, 0.0, 0.0]
"#,
        tx = edge - 10.0
    );
    parse_scene(&temp_dir("msaa-edge"), &text)
}

fn red(frame: &reference::Frame, x: u32, y: u32) -> u8 {
    frame.color.rgba[4 * (y * W + x) as usize]
}

#[test]
fn an_edge_pixel_counts_the_standard_positions_it_covers() {
    // The four positions' x offsets are 0.375, 0.875, 0.125, 0.625: an edge at 0.2 of the pixel
    // covers one, at 0.5 two, at 0.7 three. A 2×2 grid (x offsets 0.25, 0.75) covers 0, 2, 2.
    let msaa = Settings { msaa: 4, outputs: Outputs::COLOR, ..Default::default() };
    let grid = Settings { spp: 2, outputs: Outputs::COLOR, ..Default::default() };
    let resolve = |covered: u32, of: u32| (255.0 * covered as f64 / of as f64 + 0.5).floor() as u8;
    for (f, by_msaa, by_grid) in [(0.2, 1, 0), (0.5, 2, 2), (0.7, 3, 2)] {
        let s = edge_scene(40, f);
        let m = render(&s, &msaa).unwrap();
        let g = render(&s, &grid).unwrap();
        for y in [10, 32, 50] {
            assert_eq!(red(&m, 40, y), resolve(by_msaa, 4), "MSAA, edge at {f}, row {y}");
            assert_eq!(red(&g, 40, y), resolve(by_grid, 4), "2×2 grid, edge at {f}, row {y}");
            assert_eq!((red(&m, 39, y), red(&m, 41, y)), (255, 0), "the neighbours are inside and outside");
        }
    }
}

#[test]
fn a_pixel_is_shaded_once_at_its_centre() {
    // A plane textured with a horizontal ramp (linear, no mipmaps) fills the middle of the
    // frame: where all four samples are on it, MSAA gives exactly the pixel-centre colour (one
    // shading at the centre), while supersampling averages four lookups of the ramp.
    let dir = temp_dir("msaa-centre");
    let white = scene::assets_dir().join("textures/white.png");
    let text = format!(
        r#"
name = "ramp"
size = [{W}, {W}]
[camera]
mode = "fixed"
position = [0.0, 0.0, 3.0]
target = [0.0, 0.0, 0.0]
[materials.ramp]
lit = false
texture = "{white}"
sampler = {{ mipmaps = "none", wrap = "clamp_to_edge" }}
[[objects]]
name = "plane"
mesh = {{ kind = "plane", size = 2.0 }}
material = "ramp"
rotation = [90.0, 0.0, 0.0]
"#,
        white = white.display()
    );
    let mut s = parse_scene(&dir, &text);
    let rgba: Vec<u8> = (0..16u32).flat_map(|_| (0..16u32).flat_map(|x| [(x * 17) as u8, 128, 0, 255])).collect();
    s.textures[0] = Texture::new("ramp", Image { width: 16, height: 16, rgba }).with_sampler(s.textures[0].sampler);
    let one = render(&s, &Settings { outputs: Outputs::COLOR, ..Default::default() }).unwrap();
    let msaa = render(&s, &Settings { msaa: 4, outputs: Outputs::COLOR, ..Default::default() }).unwrap();
    let grid = render(&s, &Settings { spp: 2, outputs: Outputs::COLOR, ..Default::default() }).unwrap();
    let mut differs = 0;
    for y in 26..38 {
        for x in 26..38 {
            assert_eq!(red(&msaa, x, y), red(&one, x, y), "pixel ({x}, {y}): the centre's colour");
            differs += (red(&grid, x, y) != red(&one, x, y)) as u32;
        }
    }
    assert!(differs > 0, "supersampling averages four lookups somewhere");
}

#[test]
fn msaa_settings_are_checked() {
    let s = edge_scene(40, 0.5);
    for bad in [Settings { msaa: 2, ..Default::default() }, Settings { msaa: 4, spp: 2, ..Default::default() }, Settings { msaa: 4, view: scene::View::Depth, ..Default::default() }] {
        let e = render(&s, &bad).expect_err("refused");
        assert!(matches!(e, reference::Error::Settings(_)), "{e}");
    }
}

#[test]
fn an_msaa_frame_is_the_same_with_or_without_its_centre_sample() {
    // The colour is the four samples' resolve; the centre sample is traced only for the
    // outputs that are the centre's (layers, masks, the specular term).
    for name in ["lighting", "stencil"] {
        let mut s = crate::util::bundled(name);
        s.size = [61, 43];
        let all = render(&s, &Settings { msaa: 4, outputs: Outputs::ALL, ..Default::default() }).unwrap();
        let color = render(&s, &Settings { msaa: 4, outputs: Outputs::COLOR, ..Default::default() }).unwrap();
        assert_eq!(all.color, color.color, "{name}");
        assert!(color.stats.rays.primary < all.stats.rays.primary, "{name}: no centre rays for the colour alone");
    }
}
