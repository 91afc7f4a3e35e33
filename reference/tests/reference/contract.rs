//! Hypotheses rendered from a kept contract (`reference::Contract`): byte for byte the frame a
//! full render of the same mistakes gives, for every entry of the catalogue (and pairs of them)
//! on every bundled scene and hard case, with and without MSAA; and a hypothesis really traces
//! only part of the frame again.

use reference::{render, render_contract, Outputs, Settings};
use scene::mutants::{Mutant, Mutants};
use scene::{Overrides, Scene, Shading, SpotModel};

use crate::util::bundled;

fn at(scene: &Scene, size: u32, shading: Option<(Shading, bool, SpotModel)>) -> Scene {
    let mut s = scene.clone();
    let o = Overrides { size: Some([size, size]), shading: shading.map(|m| m.0), blinn: shading.map(|m| m.1), spot: shading.map(|m| m.2), camera: None, set: vec![] };
    o.apply(&mut s).unwrap_or_else(|e| panic!("{e}"));
    s
}

/// Every set of `sets` rendered from the contract equals its full render, pixel for pixel.
fn check(name: &str, scene: &Scene, msaa: u32, sets: &[Mutants]) {
    let settings = Settings { msaa, outputs: Outputs::COMPARE, ..Default::default() };
    let (contract_frame, contract) = render_contract(scene, &settings).unwrap_or_else(|e| panic!("{name}: {e}"));
    let full_contract = render(scene, &Settings { outputs: Outputs::COLOR, ..settings.clone() }).expect("contract");
    assert_eq!(contract_frame.color.rgba, full_contract.color.rgba, "{name}: the kept contract's colour is the contract's");
    let mut previous = None;
    for &m in sets {
        let full = render(scene, &Settings { mistakes: m, outputs: Outputs::COLOR, ..settings.clone() }).unwrap_or_else(|e| panic!("{name} {m}: {e}"));
        let mine = contract.render(scene, m, previous.take()).unwrap_or_else(|e| panic!("{name} {m}: {e}"));
        if mine.color.rgba != full.color.rgba {
            let differ = mine.color.rgba.chunks(4).zip(full.color.rgba.chunks(4)).position(|(a, b)| a != b).expect("some pixel differs");
            let w = scene.size[0] as usize;
            panic!("{name}, msaa {msaa}, {m}: pixel ({}, {}) is {:?} from the contract, {:?} rendered in full", differ % w, differ / w, &mine.color.rgba[4 * differ..4 * differ + 3], &full.color.rgba[4 * differ..4 * differ + 3]);
        }
        previous = Some(mine);
    }
}

fn singles() -> Vec<Mutants> {
    Mutant::ALL.iter().map(|&m| Mutants::NONE.with(m)).collect()
}

/// Every pair of the entries that can change `scene` and can be in one build (not two answers
/// to one choice: `Mutant::combines_with`).
fn pairs(scene: &Scene) -> Vec<Mutants> {
    let e: Vec<Mutant> = Mutant::ALL.iter().copied().filter(|m| m.applies_to(scene)).collect();
    let mut v = vec![];
    for (i, &a) in e.iter().enumerate() {
        for &b in &e[i + 1..] {
            if a.combines_with(b) {
                v.push(Mutants::NONE.with(a).with(b));
            }
        }
    }
    v
}

#[test]
fn every_entry_from_the_contract_is_its_full_render_on_the_bundled_scenes() {
    let lighting = bundled("lighting");
    for mode in [(Shading::Phong, true, SpotModel::Direct3D), (Shading::Gouraud, false, SpotModel::OpenGl), (Shading::Flat, false, SpotModel::Off)] {
        let s = at(&lighting, 240, Some(mode));
        check(&format!("lighting {mode:?}"), &s, 4, &singles());
    }
    let stencil = at(&bundled("stencil"), 240, None);
    check("stencil", &stencil, 4, &singles());
    check("stencil", &stencil, 1, &singles());
}

#[test]
fn pairs_from_the_contract_are_their_full_renders() {
    let lighting = at(&bundled("lighting"), 128, Some((Shading::Phong, true, SpotModel::Direct3D)));
    check("lighting", &lighting, 4, &pairs(&lighting));
    let stencil = at(&bundled("stencil"), 128, None);
    check("stencil", &stencil, 4, &pairs(&stencil));
}

#[test]
fn every_entry_from_the_contract_is_its_full_render_on_the_hard_cases() {
    let dir = scene::assets_dir().join("scenes").join("hard");
    let mut paths: Vec<_> = std::fs::read_dir(&dir).expect("hard cases").map(|e| e.expect("entry").path()).collect();
    paths.sort();
    assert!(paths.len() >= 20, "the hard cases are there");
    for p in paths {
        let s = scene::load(&p).unwrap_or_else(|e| panic!("{e}"));
        let s = at(&s, 96, None);
        let sets: Vec<Mutants> = Mutant::ALL.iter().filter(|m| m.applies_to(&s)).map(|&m| Mutants::NONE.with(m)).collect();
        check(&p.display().to_string(), &s, 4, &sets);
    }
}

#[test]
fn a_hypothesis_traces_only_what_its_mistake_changes() {
    let lighting = at(&bundled("lighting"), 240, Some((Shading::Phong, true, SpotModel::Direct3D)));
    let (_, contract) = render_contract(&lighting, &Settings { msaa: 4, outputs: Outputs::COLOR, ..Default::default() }).expect("contract");
    let share = |m: Mutant| contract.traced_share(&lighting, Mutants::NONE.with(m)).expect("share");
    // The lit model covers a small part of the frame; the markers less.
    let lit = share(Mutant::D3dGated);
    assert!(lit > 0.0 && lit < 0.3, "a lighting mistake traces the lit blocks only: {lit}");
    let markers = share(Mutant::MarkersLit);
    assert!(markers > 0.0 && markers < lit, "markers-lit traces the markers' blocks: {markers} (lit {lit})");
    // Nothing of a halo or a glass pass is in the lighting scene.
    assert_eq!(share(Mutant::OneStencilBit), 0.0);
    assert_eq!(share(Mutant::GlassBlendAdditive), 0.0);
    let stencil = at(&bundled("stencil"), 240, None);
    let (_, contract) = render_contract(&stencil, &Settings { msaa: 4, outputs: Outputs::COLOR, ..Default::default() }).expect("contract");
    let halos = contract.traced_share(&stencil, Mutants::NONE.with(Mutant::OneStencilBit)).expect("share");
    assert!(halos > 0.0 && halos < 1.0, "a halo mistake traces the halos' rectangles: {halos}");
    assert_eq!(contract.traced_share(&stencil, Mutants::NONE.with(Mutant::D3dGated)).expect("share"), 0.0, "nothing is lit in the stencil scene");
}

/// A lighting or map hypothesis casts no ray: every query of the blocks it traces again is read
/// from the contract's log. A halo-pass mistake that changes the lanes or a depth bound of a
/// query casts those queries afresh and reads the rest; one that changes a mesh casts everything
/// it traces.
#[test]
fn a_shading_hypothesis_casts_no_ray() {
    let cast = |r: &reference::stats::RayCounts| r.primary + r.marker_recast + r.halo_objects + r.glass + r.halos;
    let lighting = at(&bundled("lighting"), 160, Some((Shading::Phong, true, SpotModel::Direct3D)));
    let (_, contract) = render_contract(&lighting, &Settings { msaa: 4, outputs: Outputs::COLOR, ..Default::default() }).expect("contract");
    for m in [Mutant::D3dGated, Mutant::DiffuseMapOnSpecular, Mutant::MarkersLit, Mutant::AlphaThreshold05] {
        let f = contract.render(&lighting, Mutants::NONE.with(m), None).expect("hypothesis");
        let rays = &f.stats.rays;
        if m == Mutant::AlphaThreshold05 {
            // Another threshold: the queries that ran alpha tests are cast again.
            assert!(rays.replayed < cast(rays) && rays.primary > 0, "{m:?}: {rays:?}");
        } else {
            assert!(rays.primary > 0 && rays.replayed == cast(rays), "{m:?}: {rays:?}");
        }
    }
    let stencil = at(&bundled("stencil"), 160, None);
    let (_, contract) = render_contract(&stencil, &Settings { msaa: 4, outputs: Outputs::COLOR, ..Default::default() }).expect("contract");
    let rays = |m: Mutant| contract.render(&stencil, Mutants::NONE.with(m), None).expect("hypothesis").stats.rays;
    let one_bit = rays(Mutant::OneStencilBit);
    // One bit for all: the rings are cast where another bit hid them, the rest is read.
    assert!(one_bit.halos > 0 && one_bit.replayed < cast(&one_bit) && one_bit.replayed as f64 >= 0.9 * cast(&one_bit) as f64, "{one_bit:?}");
    let through = rays(Mutant::AllyDepthLess);
    assert!(through.replayed > 0 && through.replayed < cast(&through), "the ally's rings bounded by depth now: {through:?}");
    let thick = rays(Mutant::HaloThickness012);
    assert!(thick.halos > 0 && thick.replayed == 0, "its own meshes: {thick:?}");
}

#[test]
fn a_contract_is_the_colour_of_the_contract() {
    let s = at(&bundled("stencil"), 32, None);
    let with = Settings { mistakes: Mutants::NONE.with(Mutant::OneStencilBit), ..Default::default() };
    let Err(e) = render_contract(&s, &with) else { panic!("refused") };
    assert!(e.to_string().contains("one-stencil-bit"), "{e}");
    let view = Settings { view: scene::View::Depth, ..Default::default() };
    assert!(render_contract(&s, &view).is_err());
    // A hypothesis of another scene is refused, not rendered from the wrong blocks.
    let (_, contract) = render_contract(&s, &Settings::default()).expect("contract");
    let other = at(&bundled("stencil"), 48, None);
    let Err(e) = contract.render(&other, Mutants::NONE.with(Mutant::OneStencilBit), None) else { panic!("refused") };
    assert!(e.to_string().contains("48x48"), "{e}");
    assert!(contract.render(&s, Mutants::NONE.with(Mutant::OneStencilBit), None).is_ok());
}

/// `scene` with `p` moved two of its steps up or down (`sign`; a parameter that takes whole
/// values: one step), kept within its range.
fn shifted(scene: &Scene, p: scene::Param, sign: f64) -> (Scene, f64) {
    let v = p.get(scene).expect("applies");
    let (lo, hi) = p.range(v);
    let w = (v + sign * if p.whole() { 1.0 } else { 2.0 * p.step(v) }).clamp(lo, hi);
    let mut s = scene.clone();
    p.set(&mut s, w).unwrap_or_else(|e| panic!("{e}"));
    (s, w)
}

#[test]
fn every_parameter_from_the_contract_is_its_full_render() {
    // A fitted number (`scene::params`) that changes the shading, the alpha test, the halo
    // meshes or the glass is rendered from the contract (`Contract::render_changed`), declared
    // by its reach: byte for byte the scene's full render with that value, alone and on top of
    // a mistake of the catalogue.
    use reference::mistakes::changes::Changes;
    let lighting = bundled("lighting");
    let cases = [
        ("lighting d3d", at(&lighting, 128, Some((Shading::Phong, true, SpotModel::Direct3D))), 4),
        ("lighting gouraud opengl", at(&lighting, 128, Some((Shading::Gouraud, false, SpotModel::OpenGl))), 4),
        ("lighting flat", at(&lighting, 128, Some((Shading::Flat, false, SpotModel::Off))), 1),
        ("stencil", at(&bundled("stencil"), 160, None), 4),
        ("stencil", at(&bundled("stencil"), 160, None), 1),
    ];
    for (name, scene, msaa) in cases {
        let settings = Settings { msaa, outputs: Outputs::COMPARE, ..Default::default() };
        let (_, contract) = render_contract(&scene, &settings).unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut tried = 0;
        for p in scene::Param::of(&scene) {
            let Some(also) = Changes::of_reach(p.reach()) else { continue };
            // Down two steps too: a glass alpha below 0.955 discards the panes (its alpha test).
            for (changed, w) in [shifted(&scene, p, 1.0), shifted(&scene, p, -1.0), shifted(&scene, p, -3.0)] {
            let mistake = Mutant::ALL.iter().copied().find(|m| m.applies_to(&scene) && !m.is_variant()).map_or(Mutants::NONE, Mutants::from);
            for m in [Mutants::NONE, mistake] {
                let full = render(&changed, &Settings { mistakes: m, outputs: Outputs::COLOR, ..settings.clone() }).unwrap_or_else(|e| panic!("{name} {p}={w}: {e}"));
                let mine = contract.render_changed(&changed, m, also, None).unwrap_or_else(|e| panic!("{name} {p}={w}: {e}"));
                assert!(mine.color.rgba == full.color.rgba, "{name}, msaa {msaa}, {p}={w} with {m}: the frame from the contract differs from the full render");
                if m == Mutants::NONE && contract.render(&scene, m, None).unwrap().color.rgba != full.color.rgba {
                    // The value changes the frame (else this check proves little).
                    tried += 1;
                }
            }
            }
        }
        assert!(tried >= if name.starts_with("lighting") { 10 } else { 2 }, "{name}: {tried} parameters change the frame");
    }
}
