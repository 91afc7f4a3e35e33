//! `compare explain` names the mistake behind a frame: for each effect family (lighting, maps,
//! interpolation, halos, glass) a realtime frame drawn with one mistake of the catalogue is
//! explained by that mistake, ahead of the contract and every other hypothesis; a clean frame
//! is explained by the contract; and end to end, the binary on a frame written by
//! `realtime render --inject`, its JSON, its page and its exit codes.

use std::path::{Path, PathBuf};
use std::process::Command;

use compare::explain::{explain_frame, ExplainOptions, Explanation};
use compare::frame::Frame;
use scene::mutants::Mutant;
use scene::{Overrides, Shading, SpotModel};

/// Frames at 400×400 keep the tests quick; every mistake below still shows at that size.
const SIZE: [u32; 2] = [400, 400];

fn scene(name: &str, shading: Option<Shading>) -> scene::Scene {
    let path = scene::assets_dir().join("scenes").join(name);
    let mut s = scene::load(&path).unwrap();
    let lit = s.lighting.is_some();
    Overrides {
        shading,
        blinn: lit.then_some(true),
        spot: lit.then_some(SpotModel::Direct3D),
        size: Some(SIZE),
        camera: None,
    }
    .apply(&mut s)
    .unwrap();
    s
}

fn explain(scene: &scene::Scene, inject: Option<Mutant>) -> Explanation {
    let renderer = realtime::Renderer::new_headless().unwrap();
    let o = realtime::CaptureOptions { hdr: false, masks: false, msaa: 1, view: scene::View::Color, inject };
    let frame = Frame::from_image(&renderer.capture(scene, &o).unwrap().color);
    let label = PathBuf::from("frame.png");
    explain_frame(&frame, &mut ExplainOptions { frame: &label, scene, floor: None, out: None, progress: &mut |_, _, _| {} }).unwrap()
}

/// The drawn mistake is the closest hypothesis, reaches the noise floor, and explains the frame
/// clearly better than the contract.
fn assert_explained_by(scene: &scene::Scene, m: Mutant) {
    assert!(m.applies_to(scene), "{m} applies to {}", scene.name);
    let e = explain(scene, Some(m));
    let names: Vec<&str> = e.hypotheses.iter().map(|h| h.name.as_str()).collect();
    assert_eq!(e.closest, m.name(), "{m}: ranking {names:?}");
    assert!(e.explained, "{m}: FLIP {} above the floor {}", e.hypotheses[0].flip_mean, e.floor);
    // Where the effect is (its region: a halo mistake changes few of the frame's pixels), the
    // contract explains the frame clearly worse.
    let region = |h: &compare::explain::Hypothesis| h.regions.iter().find(|r| r.region == m.effect().region()).map(|r| r.flip_mean).unwrap();
    let (contract, best) = (region(e.contract()), region(&e.hypotheses[0]));
    assert!(contract > 2.0 * best, "{m}: in {}, the contract (FLIP {contract}) against the closest ({best})", m.effect().region());
    assert!(e.hypotheses[0].gain > 0.0);
    assert!(e.hypotheses.len() > 5 && e.hypotheses.iter().all(|h| h.mistakes.len() <= 1), "singles only when one explains the frame");
}

#[test]
fn lighting_mistake_is_named() {
    assert_explained_by(&scene("lighting.toml", Some(Shading::Phong)), Mutant::D3dGated);
}

#[test]
fn maps_mistake_is_named() {
    assert_explained_by(&scene("lighting.toml", Some(Shading::Phong)), Mutant::SpecularMapIgnored);
}

#[test]
fn interpolation_mistake_is_named() {
    assert_explained_by(&scene("lighting.toml", Some(Shading::Flat)), Mutant::FlatVertex0NotCentroid);
}

#[test]
fn halo_mistake_is_named() {
    assert_explained_by(&scene("stencil.toml", None), Mutant::AllyNoWriteOnDepthFail);
}

#[test]
fn glass_mistake_is_named() {
    assert_explained_by(&scene("stencil.toml", None), Mutant::GlassBlendAdditive);
}

#[test]
fn clean_frame_is_explained_by_the_contract() {
    let s = scene("stencil.toml", None);
    let e = explain(&s, None);
    assert_eq!(e.closest, "contract");
    assert!(e.explained);
    // Only the effects the stencil scene calls for are simulated: no lighting mistake.
    assert!(e.hypotheses.iter().all(|h| h.mistakes.iter().all(|m| m.applies_to(&s))));
    assert!(!e.hypotheses.iter().any(|h| h.name == "d3d-gated"), "the stencil scene has no Direct3D spot");
}

fn run(c: &mut Command) -> (i32, String, String) {
    let out = c.output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

fn temp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("verity-explain-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn realtime_bin() -> PathBuf {
    // The realtime binary beside this test's compare binary (the workspace's target folder).
    let compare = Path::new(env!("CARGO_BIN_EXE_compare"));
    compare.with_file_name(format!("realtime{}", std::env::consts::EXE_SUFFIX))
}

#[test]
fn end_to_end_on_a_frame_written_by_a_mutant() {
    let d = temp("e2e");
    let frame = d.join("bug.png");
    let scene = scene::assets_dir().join("scenes/lighting.toml");
    let realtime = realtime_bin();
    let status = if realtime.exists() {
        Command::new(&realtime).arg("render").arg(&scene).args(["--size", "400x400", "--spot", "opengl", "--inject", "opengl-no-exponent", "--out"]).arg(&frame).status().unwrap()
    } else {
        Command::new(env!("CARGO")).args(["run", "-q", "-p", "realtime", "--", "render"]).arg(&scene).args(["--size", "400x400", "--spot", "opengl", "--inject", "opengl-no-exponent", "--out"]).arg(&frame).status().unwrap()
    };
    assert!(status.success(), "realtime render --inject");

    let out = d.join("page");
    let (code, stdout, stderr) = run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&frame).arg(&scene).args(["--size", "400x400", "--spot", "opengl", "--json", "--out"]).arg(&out));
    assert_eq!(code, 0, "explained: {stderr}");
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let h = json["hypotheses"].as_array().unwrap();
    assert_eq!(h[0]["name"], "opengl-no-exponent", "best first");
    assert!(h.iter().any(|h| h["name"] == "contract"), "the contract is a hypothesis");
    for k in ["flip_mean", "interior_within_tolerance", "regions"] {
        assert!(!h[0][k].is_null(), "{k}");
    }
    assert!(h.windows(2).all(|w| w[0]["flip_mean"].as_f64() <= w[1]["flip_mean"].as_f64()), "sorted by FLIP");
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(page.contains("opengl-no-exponent") && page.contains("closest.png") && page.contains("flip-contract.png"));
    for f in ["frame.png", "closest.png", "contract.png", "flip-closest.png", "flip-contract.png", "explain.json"] {
        assert!(out.join(f).is_file(), "{f}");
    }

    // The table names the closest hypothesis and the contract.
    let (code, stdout, _) = run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&frame).arg(&scene).args(["--size", "400x400", "--spot", "opengl"]));
    assert_eq!(code, 0);
    assert!(stdout.starts_with("closest: opengl-no-exponent, FLIP ") && stdout.contains("the contract: FLIP "), "{stdout}");

    // Another size, an unreadable file: clear errors, exit 2.
    let (code, _, stderr) = run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&frame).arg(&scene));
    assert_eq!(code, 2);
    assert!(stderr.contains("400x400") && stderr.contains("800x800"), "{stderr}");
    let (code, _, stderr) = run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&frame).arg(&scene).args(["--size", "400x400", "--floor", "nan"]));
    assert_eq!(code, 2);
    assert!(stderr.contains("between 0 and 1"), "{stderr}");
    let junk = d.join("junk.png");
    std::fs::write(&junk, b"not a png").unwrap();
    let (code, _, stderr) = run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&junk).arg(&scene));
    assert_eq!(code, 2);
    assert!(stderr.contains("junk.png"), "{stderr}");
}

#[test]
fn two_mistakes_are_found_as_a_pair() {
    // A frame with two mistakes (drawn by the reference: the realtime renderer injects one at a
    // time): no single mistake reaches the floor, so pairs are tried, and the pair wins.
    let s = scene("lighting.toml", Some(Shading::Phong));
    let both = scene::mutants::Mutants::of(&[Mutant::NoGlobalAmbient, Mutant::D3dGated]);
    let settings = reference::Settings { outputs: reference::Outputs::COLOR, mistakes: both, ..Default::default() };
    let frame = Frame::from_image(&reference::render(&s, &settings).unwrap().color);
    let label = PathBuf::from("two.png");
    let e = explain_frame(&frame, &mut ExplainOptions { frame: &label, scene: &s, floor: None, out: None, progress: &mut |_, _, _| {} }).unwrap();
    assert!(e.pairs_tried, "no single mistake explains it");
    assert_eq!(e.closest, both.to_string());
    assert!(e.explained);
}
