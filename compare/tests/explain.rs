//! `compare explain` names the mistake behind a frame: for each effect family (lighting, maps,
//! interpolation, halos, glass) a realtime frame drawn with one mistake of the catalogue is
//! explained by that mistake, ahead of the contract and every other hypothesis; a clean frame
//! conforms; a frame drawn with a variant conforms with that variant named; a 4× MSAA frame is
//! compared edge for edge; "explained" is the gate's verdict (a frame the gate fails against
//! every hypothesis is not explained); and end to end, the binary on a frame written by
//! `realtime render --inject`, on a screenshot with a panel over it, its JSON, its page and its
//! exit codes.

use std::path::{Path, PathBuf};
use std::process::Command;

use compare::explain::{explain_frame, ExplainOptions, Explanation, Verdict, TABLE_ROWS};
use compare::measure::frame::Frame;
use scene::mutants::{Mutant, Mutants};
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
        set: vec![],
    }
    .apply(&mut s)
    .unwrap();
    s
}

fn draw(scene: &scene::Scene, inject: Option<Mutant>, msaa: u32) -> Frame {
    let renderer = realtime::Renderer::new_headless().unwrap();
    let o = realtime::CaptureOptions { hdr: false, masks: false, msaa, view: scene::View::Color, inject: inject.map_or(Mutants::NONE, Mutants::from) };
    Frame::from_image(&renderer.capture(scene, &o).unwrap().color)
}

fn explain_drawn(scene: &scene::Scene, frame: &Frame, msaa: u32) -> Explanation {
    let label = PathBuf::from("frame.png");
    explain_frame(frame, &mut ExplainOptions { frame: &label, scene, thresholds: None, msaa, ignore: &[], out: None, progress: &mut |_, _, _| {}, fits: false, screen: None, leave_out: &[] }).unwrap()
}

fn explain(scene: &scene::Scene, inject: Option<Mutant>) -> Explanation {
    explain_drawn(scene, &draw(scene, inject, 1), 1)
}

/// The drawn mistake is the closest hypothesis, the gate passes the frame against it (and not
/// against the contract), and where the effect is the contract explains the frame clearly worse.
fn assert_explained_by(scene: &scene::Scene, m: Mutant) {
    assert!(m.applies_to(scene), "{m} applies to {}", scene.name);
    let e = explain(scene, Some(m));
    let names: Vec<&str> = e.hypotheses.iter().map(|h| h.name.as_str()).collect();
    assert_eq!(e.closest, m.name(), "{m}: ranking {names:?}");
    assert_eq!(e.verdict, Verdict::Explained, "{m}: {}", e.table());
    assert!(e.hypotheses[0].passes && !e.contract().passes, "{m}: the gate passes it against {m} and fails it against the contract");
    assert_eq!(e.entries.len(), 1);
    assert_eq!((e.entries[0].name, e.entries[0].breaks), (m.name(), m.breaks()), "the requirement it breaks is named");
    // Where the effect is (its region: a halo mistake changes few of the frame's pixels), the
    // contract explains the frame clearly worse.
    let region = |h: &compare::explain::Hypothesis| h.regions.iter().find(|r| r.region == m.effect().region()).map(|r| r.flip_mean).unwrap();
    let (contract, best) = (region(e.contract()), region(&e.hypotheses[0]));
    assert!(contract > 2.0 * best, "{m}: in {}, the contract (FLIP {contract}) against the closest ({best})", m.effect().region());
    assert!(e.hypotheses[0].gain > 0.0);
    // Singles only when one explains the frame, and the check that it is complete: pairs of it
    // with each entry that helped, none of which brings more pixels within one step.
    assert!(!e.pairs_tried && e.hypotheses.len() > 5, "singles only when one explains the frame");
    assert!(e.hypotheses.iter().all(|h| h.members().len() <= 1 || (h.members().len() == 2 && h.members().contains(&m))), "{m}: only pairs with it: {names:?}");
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
fn clean_frame_conforms() {
    let s = scene("stencil.toml", None);
    let e = explain(&s, None);
    assert_eq!(e.closest, "contract");
    assert_eq!(e.verdict, Verdict::Conforms);
    assert!(e.entries.is_empty() && e.sentence() == "conforms", "{}", e.sentence());
    // Only the effects the stencil scene calls for are simulated: no lighting mistake.
    assert!(e.hypotheses.iter().all(|h| h.members().iter().all(|m| m.applies_to(&s))));
    assert!(!e.hypotheses.iter().any(|h| h.name == "d3d-gated"), "the stencil scene has no Direct3D spot");
}

/// A frame drawn with a variant — the other side of a choice the statement leaves open — is a
/// correct frame: it conforms, with that variant named, and no mistake.
fn assert_conforms_with(scene: &scene::Scene, v: Mutant) {
    assert!(v.is_variant() && v.applies_to(scene));
    let e = explain(scene, Some(v));
    assert_eq!(e.verdict, Verdict::Conforms, "{v}: {}", e.table());
    assert_eq!(e.closest, v.name(), "{v}: {}", e.table());
    assert!(e.hypotheses[0].mistakes.is_empty() && e.hypotheses[0].variants == [v]);
    assert_eq!(e.sentence(), format!("conforms, with the variant {v}"));
    assert!(e.explained);
}

#[test]
fn ambient_not_spotted_is_a_variant() {
    assert_conforms_with(&scene("lighting.toml", Some(Shading::Phong)), Mutant::AmbientNotSpotted);
}

#[test]
fn the_spot_facing_gate_is_a_variant() {
    assert_conforms_with(&scene("lighting.toml", Some(Shading::Gouraud)), Mutant::SpotFacingGate);
}

#[test]
fn a_4x_msaa_frame_is_compared_edge_for_edge() {
    // The lighting scene drawn with 4× MSAA (as the original's framebuffer): against the
    // reference at pixel centres its edges differ; against the reference's 4× pattern they
    // agree, and the frame conforms.
    let s = scene("lighting.toml", Some(Shading::Phong));
    let frame = draw(&s, None, 4);
    let edges = |e: &Explanation| e.contract().regions.iter().find(|r| r.region == "edges").map(|r| r.flip_mean).unwrap();
    let centred = explain_drawn(&s, &frame, 1);
    let msaa = explain_drawn(&s, &frame, 4);
    assert_eq!(msaa.verdict, Verdict::Conforms, "{}", msaa.table());
    assert_eq!(msaa.closest, "contract");
    assert!(edges(&msaa) * 3.0 < edges(&centred), "edges FLIP {} with the 4× pattern, {} at pixel centres", edges(&msaa), edges(&centred));
}

#[test]
fn explained_means_the_gate_passes() {
    // Highlights in the lights' ambient colour instead of their specular one: no entry of the
    // catalogue (which holds the diffuse colour's confusion, `light-specular-is-diffuse`), and a
    // frame every hypothesis's reference fails in the highlights region. The frame is not
    // explained, whatever hypothesis comes closest by FLIP.
    let s = scene("lighting.toml", Some(Shading::Phong));
    let mut wrong = s.clone();
    for l in &mut wrong.lighting.as_mut().unwrap().lights {
        l.specular = l.ambient;
    }
    let e = explain_drawn(&s, &draw(&wrong, None, 1), 1);
    assert_eq!(e.verdict, Verdict::NotExplained, "{}", e.table());
    assert!(!e.explained && e.hypotheses.iter().all(|h| !h.passes));
    assert!(e.contract().failures.iter().any(|f| f.contains("highlights")), "the highlights region fails: {:?}", e.contract().failures);

    // The table a terminal shows: the first rows, and how many more (`--all`: every row).
    assert!(e.rows.len() > TABLE_ROWS, "a frame nothing explains ranks many rows: {}", e.rows.len());
    let short = e.table_first(TABLE_ROWS);
    let ranked = |t: &str| t.lines().filter(|l| l.starts_with(|c: char| c.is_ascii_digit())).count();
    assert_eq!(ranked(&short), TABLE_ROWS, "{short}");
    assert!(short.ends_with(&format!("… {} more rows (--all shows every row)\n", e.rows.len() - TABLE_ROWS)), "{short}");
    let all = e.table();
    assert_eq!(ranked(&all), e.rows.len());
    assert!(!all.contains("more row"), "{all}");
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
    assert_eq!(json["verdict"], "explained");
    assert_eq!(h[0]["passes"], true);
    assert!(json["rows"].as_array().unwrap().len() < h.len(), "ties folded into rows");
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(page.contains("opengl-no-exponent") && page.contains("closest.png") && page.contains("flip-contract.png"));
    for f in ["frame.png", "closest.png", "contract.png", "flip-closest.png", "flip-contract.png", "explain.json"] {
        assert!(out.join(f).is_file(), "{f}");
    }

    // The table names the closest hypothesis and the contract.
    let (code, stdout, _) = run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&frame).arg(&scene).args(["--size", "400x400", "--spot", "opengl"]));
    assert_eq!(code, 0);
    assert!(stdout.starts_with("explained by opengl-no-exponent: FLIP ") && stdout.contains("the contract: FLIP "), "{stdout}");
    assert!(stdout.contains("opengl-no-exponent: E17, annex B.2"), "the requirement it breaks, in words: {stdout}");

    // Another size, an unreadable file: clear errors, exit 2.
    let (code, _, stderr) = run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&frame).arg(&scene));
    assert_eq!(code, 2);
    assert!(stderr.contains("400x400") && stderr.contains("800x800"), "{stderr}");
    let (code, _, stderr) = run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&frame).arg(&scene).args(["--size", "400x400", "--msaa", "2"]));
    assert_eq!(code, 2);
    assert!(stderr.contains("1 (no MSAA) or 4"), "{stderr}");
    let blank = d.join("blank.png");
    image::RgbImage::from_pixel(400, 400, image::Rgb([255, 255, 255])).save(&blank).unwrap();
    let (code, _, stderr) = run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&blank).arg(&scene).args(["--size", "400x400"]));
    assert_eq!(code, 2);
    assert!(stderr.contains("blank") && stderr.contains("(255, 255, 255)"), "{stderr}");
    let junk = d.join("junk.png");
    std::fs::write(&junk, b"not a png").unwrap();
    let (code, _, stderr) = run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&junk).arg(&scene));
    assert_eq!(code, 2);
    assert!(stderr.contains("junk.png"), "{stderr}");
    // A frame cut short: its cause said once, not once per layer of the error.
    let cut = d.join("cut.png");
    let bytes = std::fs::read(&frame).unwrap();
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let (code, _, stderr) = run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&cut).arg(&scene).args(["--size", "400x400"]));
    assert_eq!(code, 2);
    let cause = stderr.trim().rsplit(": ").next().unwrap();
    assert!(!cause.is_empty() && stderr.matches(cause).count() == 1, "the cause {cause:?} once: {stderr}");
    assert_eq!(stderr.matches("cut.png").count(), 1, "{stderr}");
}

#[test]
fn two_mistakes_are_found_as_a_pair() {
    // A frame with two mistakes (drawn by the reference): no single mistake reaches the floor,
    // so pairs are tried, and the pair wins.
    let s = scene("lighting.toml", Some(Shading::Phong));
    let both = scene::mutants::Mutants::of(&[Mutant::NoGlobalAmbient, Mutant::D3dGated]);
    let settings = reference::Settings { outputs: reference::Outputs::COLOR, mistakes: both, ..Default::default() };
    let frame = Frame::from_image(&reference::render(&s, &settings).unwrap().color);
    let label = PathBuf::from("two.png");
    let e = explain_frame(&frame, &mut ExplainOptions { frame: &label, scene: &s, thresholds: None, msaa: 1, ignore: &[], out: None, progress: &mut |_, _, _| {}, fits: false, screen: None, leave_out: &[] }).unwrap();
    assert!(e.pairs_tried, "no single mistake explains it");
    assert_eq!(e.closest, both.to_string());
    assert_eq!(e.verdict, Verdict::Explained);
}

#[test]
fn mistakes_that_compensate_are_found_together() {
    // The diffuse term counted twice, then divided by the distance to the light (about 2): each
    // alone is further from the frame than the contract (and than the map's channels swapped,
    // the third mistake), so the beam alone never grows into the pair; the pair predicted from
    // the changes each makes finds it (a foreign frame: the realtime renderer, 4× MSAA).
    let mut s = scene("lighting.toml", Some(Shading::Gouraud));
    Overrides { blinn: Some(false), ..Default::default() }.apply(&mut s).unwrap();
    let drawn = [Mutant::DiffuseTwice, Mutant::AttenuationLinear, Mutant::DiffuseMapBgr];
    let renderer = realtime::Renderer::new_headless().unwrap();
    let o = realtime::CaptureOptions { msaa: 4, inject: Mutants::of(&drawn), ..Default::default() };
    let frame = Frame::from_image(&renderer.capture(&s, &o).unwrap().color);
    let e = explain_drawn(&s, &frame, 4);
    let flip = |name: &str| e.hypotheses.iter().find(|h| h.name == name).map(|h| h.flip_mean).unwrap();
    for m in &drawn[..2] {
        assert!(flip(m.name()) > flip("contract") && flip(m.name()) > flip(Mutant::DiffuseMapBgr.name()), "{m} alone moves the frame away: {}", e.table());
    }
    assert_eq!(e.verdict, Verdict::Explained, "{}", e.table());
    assert_eq!(e.closest, Mutants::of(&drawn).to_string(), "{}", e.table());
}

#[test]
fn a_screenshot_with_a_panel_over_it() {
    // As a user grabs their own window: an RGBA PNG, a UI panel drawn over its top-left corner.
    // Without --ignore the panel fails the gate against every hypothesis; with it the frame
    // conforms, and the page says so.
    let d = temp("panel");
    let s = scene("lighting.toml", Some(Shading::Phong));
    let renderer = realtime::Renderer::new_headless().unwrap();
    let o = realtime::CaptureOptions { hdr: false, masks: false, msaa: 1, view: scene::View::Color, inject: Mutants::NONE };
    let mut img = renderer.capture(&s, &o).unwrap().color;
    for y in 0..120 {
        for x in 0..160 {
            let i = 4 * (y * img.width as usize + x);
            img.rgba[i..i + 4].copy_from_slice(&[40, 40, 48, 255]);
        }
    }
    let shot = d.join("screenshot.png");
    image::RgbaImage::from_raw(img.width, img.height, img.rgba).unwrap().save(&shot).unwrap();
    let scene_file = scene::assets_dir().join("scenes/lighting.toml");
    let args = ["--size", "400x400", "--shading", "phong", "--blinn", "--spot", "direct3d"];
    let (code, stdout, stderr) = run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&shot).arg(&scene_file).args(args));
    assert_eq!(code, 1, "the panel is no mistake of the catalogue: {stdout}{stderr}");
    let out = d.join("page");
    let (code, stdout, stderr) =
        run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&shot).arg(&scene_file).args(args).args(["--ignore", "0,0,160,120", "--out"]).arg(&out));
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(stdout.starts_with("conforms: FLIP "), "{stdout}");
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(page.contains("<b>conforms</b>") && page.contains("1 ignored rectangle"), "the page reads as its verdict");
    // A rectangle outside the frame is an error.
    let (code, _, stderr) = run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&shot).arg(&scene_file).args(args).args(["--ignore", "400,0,10,10"]));
    assert_eq!(code, 2);
    assert!(stderr.contains("outside the 400x400 frame"), "{stderr}");
}

#[test]
fn lit_light_markers_are_a_variant() {
    // The original's skeleton draws the markers through the model's lit shader with emission =
    // the light's colour: a correct build, whatever the shading model.
    assert_conforms_with(&scene("lighting.toml", Some(Shading::Flat)), Mutant::MarkersLit);
}

#[test]
fn scores_of_the_changed_pixels_are_the_whole_frames_for_every_hypothesis() {
    // explain scores each hypothesis from the contract's comparison, again only where its frame
    // differs (compare::explain::score::Judge): for every entry of the catalogue on the bundled scenes,
    // a realtime frame against each hypothesis's reference, bit for bit the same scores as the
    // judge without a base, whose FLIP map is bit for bit nv-flip's whole-frame call.
    use compare::measure::flip::{flip_map_changed, flip_map_whole};
    use compare::explain::score::Judge;
    let small = |name: &str, shading: Option<Shading>| {
        let mut s = scene(name, shading);
        Overrides { size: Some([160, 160]), ..Default::default() }.apply(&mut s).unwrap();
        s
    };
    for s in [small("lighting.toml", Some(Shading::Phong)), small("lighting.toml", Some(Shading::Flat)), small("stencil.toml", None)] {
        let frame = draw(&s, None, 1);
        let settings = reference::Settings { outputs: reference::Outputs::COMPARE, ..Default::default() };
        let (contract, kept) = reference::render_contract(&s, &settings).unwrap();
        let regions = compare::explain::run::contract_regions(&s, &contract, &[]);
        let bounds = compare::explain::run::bounds_of(&s, &compare::explain::bundled_thresholds());
        let fresh = Judge::new(&frame, &[], &regions, bounds.clone());
        let mut judge = Judge::new(&frame, &[], &regions, bounds);
        let (_, _, base) = judge.score_as_base(&contract.color.rgba);
        let contract_frame = Frame::from_image(&contract.color);
        let mut checked = 0;
        for m in compare::explain::run::candidates(&s) {
            let h = kept.render(&s, m.into(), None).unwrap();
            let (inc, inc_failures, inc_map) = judge.score(&h.color.rgba);
            let (whole, whole_failures, whole_map) = fresh.score(&h.color.rgba);
            assert_eq!((&inc, &inc_failures), (&whole, &whole_failures), "{}: {m}", s.name);
            let hf = Frame::from_image(&h.color);
            let nv = flip_map_whole(&frame, &hf);
            let changed = flip_map_changed(&frame, &hf, &base, &frame, &contract_frame);
            for (what, map) in [("from the base", &inc_map), ("without a base", &whole_map), ("flip_map_changed", &changed)] {
                let differ = nv.values.iter().zip(&map.values).filter(|(a, b)| a.to_bits() != b.to_bits()).count();
                assert_eq!(differ, 0, "{}: {m}: {what}: {differ} pixels differ from nv-flip's whole frame", s.name);
            }
            checked += 1;
        }
        assert!(checked > 5, "{}: {checked} entries", s.name);
    }
}

// ---- numbers fitted (`compare::explain::fit`, `scene::params`) ------------------------------------------

/// `scene` with `set` applied (`--set NAME=VALUE`).
fn with(scene: &scene::Scene, set: &[(scene::Param, f64)]) -> scene::Scene {
    let mut s = scene.clone();
    scene::params::apply(set, &mut s).unwrap();
    s
}

fn explain_fitted(scene: &scene::Scene, frame: &Frame) -> Explanation {
    let label = PathBuf::from("frame.png");
    explain_frame(frame, &mut ExplainOptions { frame: &label, scene, thresholds: None, msaa: 4, ignore: &[], out: None, progress: &mut |_, _, _| {}, fits: true, screen: None, leave_out: &[] }).unwrap()
}

#[test]
fn a_number_off_is_fitted_and_its_interval_holds_it() {
    use scene::Param;
    let mut lighting = scene("lighting.toml", Some(Shading::Phong));
    Overrides { spot: Some(SpotModel::OpenGl), blinn: Some(false), ..Default::default() }.apply(&mut lighting).unwrap();
    let stencil = scene("stencil.toml", None);
    for (s, p, v) in [(&lighting, Param::SpotOpening, 19.0), (&stencil, Param::HaloThickness, 0.13)] {
        let e = explain_fitted(s, &draw(&with(s, &[(p, v)]), None, 4));
        let fits = e.closest_fits();
        assert_eq!(fits.len(), 1, "{p}={v}: {}", e.table());
        let f = fits[0];
        assert_eq!(f.parameter, p.name());
        assert_eq!(f.base, "contract");
        assert!(f.holds(v) && !f.holds(p.get(s).unwrap()), "{p}={v}: {} does not hold it, or holds the scene's value", f.value_text());
        assert!(f.flip_after < f.flip_before, "{p}: the region's FLIP improves");
        assert_eq!(e.verdict, Verdict::Explained, "{p}={v}: {}", e.table());
        // No more digits than the interval allows, and the sentence says the scene's value.
        assert_eq!(f.digits, compare::explain::fit::digits_for(f.interval[1] - f.interval[0]));
        assert!(e.sentence().starts_with(&format!("explained by {} ≈ ", p.name())) && e.sentence().contains("the scene says"), "{}", e.sentence());
    }
    // The clean frames fit nothing: every search's best stays within the floor of the scene's.
    for s in [&lighting, &stencil] {
        let e = explain_fitted(s, &draw(s, None, 4));
        assert!(e.fits.is_empty(), "{}: a clean frame fits {:?}", s.name, e.fits.iter().map(|f| f.sentence()).collect::<Vec<_>>());
        assert_eq!(e.verdict, Verdict::Conforms, "{}", e.table());
        assert!(!e.fits_searched.is_empty() && e.fits_searched.iter().all(|f| !f.counts), "{}: searched, nothing beyond the floor", s.name);
    }
}

#[test]
fn both_renderers_draw_the_annex_constants_alike() {
    // A scene with the Direct3D band's constants and the alpha threshold set: the realtime
    // frame (pipeline constants) is the reference's of that scene (the gate passes it), and the
    // contract's is not: the constants reach both renderers' frames, the same way.
    use scene::Param;
    let s = scene("lighting.toml", Some(Shading::Phong));
    let set = with(&s, &[(Param::D3dExponentBase, 1.3), (Param::D3dExponentSlope, 0.8), (Param::AlphaThreshold, 0.45)]);
    let frame = draw(&set, None, 1);
    assert_eq!(explain_drawn(&set, &frame, 1).verdict, Verdict::Conforms, "the reference of the same numbers");
    assert_ne!(explain_drawn(&s, &frame, 1).verdict, Verdict::Conforms, "the statement's numbers differ");
    // Glass alpha above 1 clamps in both.
    let st = scene("stencil.toml", None);
    let set = with(&st, &[(Param::GlassAlpha, 2.0)]);
    let frame = draw(&set, None, 1);
    assert_eq!(explain_drawn(&set, &frame, 1).verdict, Verdict::Conforms, "glass alpha 2");
    assert_ne!(explain_drawn(&st, &frame, 1).verdict, Verdict::Conforms);
    // A level-of-detail bias (textureSampleBias; the reference's λ + bias) on the mipmapped
    // ground.
    let set = with(&st, &[(Param::LodBias, 1.0)]);
    let frame = draw(&set, None, 1);
    assert_eq!(explain_drawn(&set, &frame, 1).verdict, Verdict::Conforms, "lod bias 1");
    assert_ne!(explain_drawn(&st, &frame, 1).verdict, Verdict::Conforms);
}

#[test]
fn end_to_end_a_fit_in_the_json_the_table_and_the_page() {
    let d = temp("fit");
    let frame = d.join("spot19.png");
    let scene = scene::assets_dir().join("scenes/lighting.toml");
    let args = ["--size", "400x400", "--spot", "opengl", "--msaa", "4"];
    let status = Command::new(realtime_bin()).arg("render").arg(&scene).args(args).args(["--set", "spot.opening=19", "--out"]).arg(&frame).status().unwrap();
    assert!(status.success(), "realtime render --set");
    let out = d.join("page");
    let (code, stdout, stderr) = run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&frame).arg(&scene).args(args).args(["--json", "--out"]).arg(&out));
    assert_eq!(code, 0, "explained: {stderr}");
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let f = &json["fits"][0];
    for k in ["parameter", "scene_value", "fitted", "interval", "flip_before", "flip_after", "region"] {
        assert!(!f[k].is_null(), "fits[0].{k}: {f}");
    }
    assert_eq!(f["parameter"], "spot.opening");
    assert_eq!(f["region"], "lit");
    assert_eq!(f["scene_value"], 20.0);
    let [lo, hi] = [0, 1].map(|i| f["interval"][i].as_f64().unwrap());
    assert!((lo..=hi).contains(&19.0) && hi < 20.0, "{f}");
    assert_eq!(json["hypotheses"][0]["fits"][0]["parameter"], "spot.opening", "the closest hypothesis is the fit");
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(page.contains("spot.opening ≈ 19.") && page.contains("the scene says 20.0°") && page.contains("Numbers fitted"), "the page says the fit");
    let (code, stdout, _) = run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&frame).arg(&scene).args(args));
    assert_eq!(code, 0);
    assert!(stdout.starts_with("explained by spot.opening ≈ 19."), "{stdout}");
    // Without fits the number is not found, and a bad --set is refused with the list.
    let (code, stdout, _) = run(Command::new(env!("CARGO_BIN_EXE_compare")).arg("explain").arg(&frame).arg(&scene).args(args).arg("--no-fits"));
    assert!(!stdout.contains("spot.opening"), "{stdout}");
    assert_ne!(code, 2);
    let (code, _, stderr) = run(Command::new(realtime_bin()).arg("render").arg(&scene).args(["--set", "spot.openning=19", "--out"]).arg(d.join("x.png")));
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("no parameter \"spot.openning\"") && stderr.contains("spot.opening"), "{stderr}");
    let (code, _, stderr) = run(Command::new(realtime_bin()).arg("render").arg(&scene).args(["--set", "halo.thickness=0.2", "--out"]).arg(d.join("x.png")));
    assert_ne!(code, 0);
    assert!(stderr.contains("halo.thickness does not apply"), "{stderr}");
}

#[test]
fn a_frame_no_entry_explains_is_located_in_the_part_of_the_equation_that_differs() {
    // The specular term at half its colour (`material.specular` = 0.5, no entry of the
    // catalogue) under Phong shading and Phong's highlights, spots off: nothing passes, and the
    // difference is the specular term at about half — the material's property, E20. The same
    // frame with the specular family left out and no number off: the contract's frame conforms
    // and locates nothing.
    let mut s = scene("lighting.toml", Some(Shading::Phong));
    Overrides { blinn: Some(false), spot: Some(SpotModel::Off), set: vec![(scene::params::Param::Material(scene::params::Term::Specular), 0.5)], ..Default::default() }.apply(&mut s).unwrap();
    let frame = draw(&s, None, 1);
    let mut contract_scene = s.clone();
    scene::params::apply(&[(scene::params::Param::Material(scene::params::Term::Specular), 1.0)], &mut contract_scene).unwrap();
    let e = explain_drawn(&contract_scene, &frame, 1);
    assert_eq!(e.verdict, Verdict::NotExplained, "{}", e.table());
    let first = e.located.first().unwrap_or_else(|| panic!("located: {}", e.table()));
    assert_eq!((first.component.as_str(), first.requirement, first.channel), ("specular", "E20", "rgb"), "{}", e.table());
    assert!((0.35..0.65).contains(&first.factor), "about half: {}", first.factor);
    assert!(first.share > 0.5 && first.words.contains("specular term"), "{first:?}");
    assert!(e.sentence().starts_with("not named — located: the specular term"), "{}", e.sentence());
    // The contract's frame: nothing to locate.
    let clean = explain_drawn(&contract_scene, &draw(&contract_scene, None, 1), 1);
    assert!(clean.verdict == Verdict::Conforms && clean.located.is_empty());
}
