//! The driver's freedom in mipmapped lookups as a bound (`reference::textures::Bound`,
//! `reference::render_envelope`), from values worked out by hand from OpenGL's rules: `ρ`
//! anywhere in `[max(m_u, m_v), m_u + m_v]`, the level of detail ± 1/16, coordinates ± 1/32
//! texel, and the chain's box filter rounded either way.

use reference::textures::{bound_chain, lod, lod_range, sample, sample_bound, Bound, LOD_PRECISION, SUBTEXEL_PRECISION};
use scene::texture::{Filter, Mipmaps, Sampler, Wrap};
use scene::{Image, Texture};

/// An 8×8 checkerboard of one-texel squares, white where `x + y` is even, trilinear and
/// repeating.
fn checkerboard() -> Texture {
    let mut rgba = vec![];
    for y in 0..8u32 {
        for x in 0..8u32 {
            let v = if (x + y) % 2 == 0 { 255 } else { 0 };
            rgba.extend_from_slice(&[v, v, v, 255]);
        }
    }
    let mut t = Texture::new("checkerboard", Image { width: 8, height: 8, rgba });
    t.sampler = Sampler { filter: Filter::Linear, mipmaps: Mipmaps::Linear, wrap: Wrap::Repeat };
    t
}

fn centre(x: u32, y: u32) -> [f64; 2] {
    [(x as f64 + 0.5) / 8.0, (y as f64 + 0.5) / 8.0]
}

#[test]
fn precisions_are_the_stated_bits() {
    // Half a step of 4 bits of sub-texel precision; twice half a step of 4 bits of LOD fraction.
    assert_eq!(SUBTEXEL_PRECISION, 0.5 / 16.0);
    assert_eq!(LOD_PRECISION, 2.0 * 0.5 / 16.0);
}

#[test]
fn lod_range_of_a_texel_aligned_quad_is_opengls_bounds_of_rho() {
    let t = checkerboard();
    // Two texels per pixel along both axes, the quad aligned with the texels: m_u = m_v = 2, so ρ
    // may be anything from max(2, 2) = 2 to 2 + 2 = 4, λ from 1 to 2 (the contract's exact
    // length gives 1), each end ± 1/16.
    let (dx, dy) = ([2.0 / 8.0, 0.0], [0.0, 2.0 / 8.0]);
    assert_eq!(lod(&t, dx, dy), 1.0);
    assert_eq!(lod_range(&t, [dx; 2], [dy; 2], 0.0), [1.0 - 1.0 / 16.0, 2.0 + 1.0 / 16.0]);
    // Minified along u alone (four texels per pixel): m_u = 4, m_v = 0, ρ = 4 whichever f, so λ
    // is 2 up to its precision.
    let (dx, dy) = ([4.0 / 8.0, 0.0], [0.0, 0.0]);
    assert_eq!(lod_range(&t, [dx; 2], [dy; 2], 0.0), [2.0 - 1.0 / 16.0, 2.0 + 1.0 / 16.0]);
    // The quad's other row minifies more (coarse derivatives): its m_u + m_v = 6 + 2 = 8 is the
    // top end, λ = 3, the chain's last level (8×8 has levels 0..=3: the 1/16 clamped away).
    let range = lod_range(&t, [[2.0 / 8.0, 0.0], [6.0 / 8.0, 0.0]], [[0.0, 2.0 / 8.0]; 2], 0.0);
    assert_eq!(range, [1.0 - 1.0 / 16.0, 3.0]);
    // Magnified: ρ ≤ 1 at both ends clamps to level 0.
    let (dx, dy) = ([0.25 / 8.0, 0.0], [0.0, 0.25 / 8.0]);
    assert_eq!(lod_range(&t, [dx; 2], [dy; 2], 0.0), [0.0, 0.0]);
}

#[test]
fn bound_chains_round_the_box_mean_down_and_up() {
    let t = checkerboard();
    // Level 1: each texel the mean of two whites and two blacks, 510 / 4 = 127.5: the contract
    // rounds to 128, the low chain down to 127, the high one up to 128; deeper levels keep them.
    let (low, high) = (bound_chain(&t, Bound::Low), bound_chain(&t, Bound::High));
    assert_eq!(low.levels[0], t.levels[0]);
    for k in 1..t.levels.len() {
        assert_eq!(t.levels[k].texel(0, 0), [128, 128, 128, 255], "contract, level {k}");
        assert_eq!(low.levels[k].texel(0, 0), [127, 127, 127, 255], "low, level {k}");
        assert_eq!(high.levels[k].texel(0, 0), [128, 128, 128, 255], "high, level {k}");
    }
    // A ramp: every texel of every level of the contract between the two chains.
    let rgba: Vec<u8> = (0..16 * 16).flat_map(|i| [(i * 7 % 256) as u8, (i * 13 % 256) as u8, (i % 256) as u8, 200]).collect();
    let ramp = Texture::new("ramp", Image { width: 16, height: 16, rgba });
    let (low, high) = (bound_chain(&ramp, Bound::Low), bound_chain(&ramp, Bound::High));
    for k in 0..ramp.levels.len() {
        for (i, &c) in ramp.levels[k].rgba.iter().enumerate() {
            assert!(low.levels[k].rgba[i] <= c && c <= high.levels[k].rgba[i], "level {k} byte {i}");
            if i % 4 == 3 {
                assert_eq!((low.levels[k].rgba[i], high.levels[k].rgba[i]), (c, c), "alpha is the contract's");
            }
        }
    }
}

#[test]
fn a_minified_checkerboard_is_bounded_by_the_levels_its_lod_range_reaches() {
    let t = checkerboard();
    let (low_t, high_t) = (bound_chain(&t, Bound::Low), bound_chain(&t, Bound::High));
    let (dx, dy) = ([2.0 / 8.0, 0.0], [0.0, 2.0 / 8.0]);
    let lods = lod_range(&t, [dx; 2], [dy; 2], 0.0);
    let contract_lod = lod(&t, dx, dy);
    // At a white texel's centre the contract takes level 1 alone: 128.
    let uv = centre(2, 4);
    assert_eq!(sample(&t, uv, contract_lod)[0], 128.0 / 255.0);
    // λ runs over [15/16, 33/16]. Lowest: level 1 of the low chain (127) from λ = 1 up (levels
    // 2 and 3 are 127 too). Highest: at λ = 15/16, 1/16 of level 0 (white: 255 at the centre,
    // whatever the 1/32-texel shift, being the top of its peak) and 15/16 of level 1 (128).
    let low = sample_bound(&low_t, uv, lods, contract_lod, Bound::Low);
    let high = sample_bound(&high_t, uv, lods, contract_lod, Bound::High);
    assert_eq!(low[0], 127.0 / 255.0);
    assert!((high[0] - (255.0 / 16.0 + 128.0 * 15.0 / 16.0) / 255.0).abs() < 1e-12, "{}", high[0]);
    // At a black texel's centre: lowest 15/16 of level 1's 127 (level 0 is 0 there); highest
    // 128 (level 1 and deeper of the high chain; at λ = 15/16 level 0 may give at most the
    // 1/32-texel shift's 255/32, and 255/32/16 + 128·15/16 is below 128).
    let uv = centre(3, 4);
    let low = sample_bound(&low_t, uv, lods, contract_lod, Bound::Low);
    let high = sample_bound(&high_t, uv, lods, contract_lod, Bound::High);
    assert!((low[0] - 127.0 * 15.0 / 16.0 / 255.0).abs() < 1e-12, "{}", low[0]);
    assert_eq!(high[0], 128.0 / 255.0);
    // Alpha is the contract's.
    assert_eq!((low[3], high[3]), (1.0, 1.0));
    // The contract's own sample lies inside.
    let c = sample(&t, uv, contract_lod)[0];
    assert!(low[0] <= c && c <= high[0]);
}

#[test]
fn the_contract_bound_is_the_contracts_sample() {
    let t = checkerboard();
    let uv = [0.37, 0.81];
    assert_eq!(sample_bound(&t, uv, [0.2, 1.7], 0.9, Bound::Contract), sample(&t, uv, 0.9));
}

#[test]
fn at_level_zero_the_bound_is_the_subtexel_shift_of_bilinear_weights() {
    // A magnified checkerboard at the midpoint between a white and a black texel centre (weight
    // ½): the coordinate may move 1/32 texel either way, the weight with it: 255 · (½ ± 1/32).
    let t = checkerboard();
    let uv = [(2.0 + 1.0) / 8.0, (4.0 + 0.5) / 8.0];
    let low = sample_bound(&t, uv, [0.0, 0.0], 0.0, Bound::Low)[0];
    let high = sample_bound(&t, uv, [0.0, 0.0], 0.0, Bound::High)[0];
    assert!((low - (0.5 - 1.0 / 32.0)).abs() < 1e-12 && (high - (0.5 + 1.0 / 32.0)).abs() < 1e-12, "{low} {high}");
}

#[test]
fn the_bundled_stencil_scene_has_an_envelope_around_its_frame_and_the_lighting_scene_none() {
    let dir = scene::assets_dir().join("scenes");
    let mut stencil = scene::load(&dir.join("stencil.toml")).expect("stencil scene");
    stencil.size = [200, 200];
    let settings = reference::Settings { outputs: reference::Outputs::COLOR, ..Default::default() };
    let frame = reference::render(&stencil, &settings).expect("render");
    let e = reference::render_envelope(&stencil, &settings).expect("envelope").expect("the ground is mipmapped");
    let (mut wider, mut outside) = (0, 0);
    for (i, &c) in frame.color.rgba.iter().enumerate() {
        let (lo, hi) = (e.low.rgba[i], e.high.rgba[i]);
        // Each end is rounded on its own: at most a step past the contract's.
        outside += (lo > c || hi < c) as usize;
        assert!(lo <= c.saturating_add(1) && hi.saturating_add(1) >= c, "byte {i}: {lo} {c} {hi}");
        wider += (hi > lo) as usize;
    }
    assert!(outside * 1000 < frame.color.rgba.len(), "{outside} bytes a step outside");
    // The ground covers most of the frame: most of its colours have room.
    assert!(wider * 4 > frame.color.rgba.len(), "{wider} bytes with room");
    let lighting = scene::load(&dir.join("lighting.toml")).expect("lighting scene");
    assert!(!reference::samples_mipmaps(&lighting), "the original's lightmaps have no mipmaps");
    assert!(reference::render_envelope(&lighting, &settings).expect("no envelope").is_none());
}
