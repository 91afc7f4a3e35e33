//! What one hypothesis of `compare explain` costs, by the kind of change it makes, before and
//! after the kept contract: "before" renders it as a whole new reference frame
//! (`reference::render`) and scores it over the whole frame (a `Judge` with no base: FLIP and
//! the region sums of every tile); "after" renders it from the contract (`Contract::render`:
//! only the blocks its change reaches, queries read from the contract's log) and scores only
//! the tiles it changed. A camera change cannot be served by the contract: its "after" is its
//! "before". Then `compare explain` itself on frames drawn by the reference with one and with
//! two mistakes (no single passes the second: explain tries the pairs).
//!
//! Frames: the bundled scenes at 800×800 with 4× MSAA, the lighting scene in Phong / Blinn /
//! Direct3D (every lighting entry applies). Medians of `--runs N` (default 3).

use std::path::Path;
use std::time::Instant;

use compare::explain::run::{bounds_of, bundled_thresholds, candidates, contract_regions, explain_frame, ExplainOptions};
use compare::measure::frame::Frame;
use compare::measure::flip::flip_map_whole;
use compare::report::gate::check;
use compare::measure::images::{Comparison, RegionMetrics};
use compare::measure::metrics;
use compare::explain::score::Judge;
use reference::mistakes::changes::Changes;
use reference::{render, render_contract, Outputs, Settings};
use scene::mutants::{Effect, Mutant, Mutants};
use scene::{Overrides, Scene, Shading, SpotModel};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time<R>(runs: usize, mut f: impl FnMut() -> R) -> (f64, R) {
    let mut out = None;
    let t: Vec<f64> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            out = Some(f());
            t.elapsed().as_secs_f64()
        })
        .collect();
    (median(t), out.expect("one run at least"))
}

/// The kind of a hypothesis, from what it changes.
fn kind(m: Mutant) -> &'static str {
    let c = Changes::of(m);
    match () {
        _ if c.lit && m.effect() == Effect::Maps => "maps",
        _ if c.lit => "lighting",
        _ if c.markers => "markers",
        _ if c.alpha => "alpha test",
        _ if c.halo_passes => "halo passes",
        _ if c.halo_meshes => "halo meshes",
        _ if c.glass_mesh => "glass mesh",
        _ => "glass",
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let runs: usize = args.iter().position(|a| a == "--runs").and_then(|i| args.get(i + 1)).map_or(3, |r| r.parse().expect("--runs N"));
    let load = |name: &str, o: Overrides| -> Scene {
        let mut s = scene::load(&scene::assets_dir().join("scenes").join(format!("{name}.toml"))).expect("bundled scene");
        o.apply(&mut s).expect("overrides");
        s
    };
    let size = Some([800, 800]);
    let scenes = [
        ("lighting", load("lighting", Overrides { shading: Some(Shading::Phong), blinn: Some(true), spot: Some(SpotModel::Direct3D), size, camera: None, set: vec![] })),
        ("stencil", load("stencil", Overrides { size, ..Default::default() })),
    ];
    let settings = Settings { msaa: 4, outputs: Outputs::COLOR, ..Default::default() };
    let thresholds = bundled_thresholds();
    println!("per hypothesis, 800x800, 4x MSAA, median of {runs} ({} threads)", rayon::current_num_threads());
    println!("{:<10} {:<28} {:<12} {:>10} {:>10} {:>10} {:>10} {:>7}", "scene", "hypothesis", "kind", "render", "from", "score", "from", "traced");
    println!("{:<10} {:<28} {:<12} {:>10} {:>10} {:>10} {:>10} {:>7}", "", "", "", "in full", "contract", "whole", "contract", "blocks");
    let mut by_kind: std::collections::BTreeMap<&str, Vec<[f64; 4]>> = Default::default();
    for (name, s) in &scenes {
        let (_, (contract_frame, contract)) = time(1, || render_contract(s, &Settings { outputs: Outputs::COMPARE, ..settings.clone() }).expect("contract"));
        // The frame judged: the reference drawn with the first entry (any frame will do: the
        // cost is the hypothesis's change, not the frame's).
        let singles = candidates(s);
        let frame_image = render(s, &Settings { mistakes: Mutants::NONE.with(singles[0]), ..settings.clone() }).expect("frame").color;
        let frame = Frame::from_image(&frame_image);
        let regions = contract_regions(s, &contract_frame, &[]);
        let bounds = bounds_of(s, &thresholds);
        // Before: nv-flip over the whole frame, the region metrics over the whole frame.
        let whole = |rgba: &[u8]| {
            let reference = Frame::from_image(&scene::Image { width: s.size[0], height: s.size[1], rgba: rgba.to_vec() });
            let flip = flip_map_whole(&frame, &reference);
            let mut comparison = Comparison { size: s.size, regions: vec![], halos: vec![], object_mismatch_pixels: None, maps: vec![] };
            for (name, sel) in &regions {
                let metrics = metrics::compute(&frame, &reference, Some(sel), metrics::DEFAULT_TOLERANCE);
                let mean = flip.mean(Some(sel));
                comparison.regions.push(RegionMetrics { region: (*name).into(), metrics, flip: compare::measure::flip::FlipStats { mean, ..Default::default() } });
            }
            check(&bounds, &comparison).len()
        };
        let mut from = Judge::new(&frame, &[], &regions, bounds.clone());
        from.score_as_base(&contract_frame.color.rgba);
        for &m in &singles {
            let set = Mutants::NONE.with(m);
            let (full, _) = time(runs, || render(s, &Settings { mistakes: set, ..settings.clone() }).expect("full"));
            let (inc, hyp) = time(runs, || contract.render(s, set, None).expect("from the contract"));
            let (score_whole, _) = time(runs, || whole(&hyp.color.rgba));
            let (score_inc, _) = time(runs, || from.score(&hyp.color.rgba));
            let traced = contract.traced_share(s, set).expect("share");
            let k = kind(m);
            println!("{name:<10} {:<28} {k:<12} {:>8.1}ms {:>8.1}ms {:>8.1}ms {:>8.1}ms {:>6.1}%", m.name(), full * 1e3, inc * 1e3, score_whole * 1e3, score_inc * 1e3, traced * 100.0);
            by_kind.entry(k).or_default().push([full, inc, score_whole, score_inc]);
        }
        // A camera one wheel step away: a new frame for the contract, cast and scored in full.
        let mut moved = s.clone();
        if let scene::CameraRig::Orbit { scroll_level, .. } = &mut moved.camera.rig {
            *scroll_level += 1;
        }
        let (full, moved_frame) = time(runs, || render(&moved, &settings).expect("moved"));
        let (score_whole, _) = time(runs, || whole(&moved_frame.color.rgba));
        println!("{name:<10} {:<28} {:<12} {:>8.1}ms {:>10} {:>8.1}ms {:>10}", "camera +1 wheel step", "camera", full * 1e3, "(= full)", score_whole * 1e3, "(= whole)");
        by_kind.entry("camera").or_default().push([full, full, score_whole, score_whole]);
    }
    println!("\nby kind (mean ms per hypothesis): render in full -> from the contract, score whole -> from the contract, total before -> after");
    println!("| kind | hypotheses | render before | render after | score before | score after | total before | total after |\n|---|---:|---:|---:|---:|---:|---:|---:|");
    for (k, v) in &by_kind {
        let mean = |i: usize| v.iter().map(|r| r[i]).sum::<f64>() / v.len() as f64 * 1e3;
        println!("| {k} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} |", v.len(), mean(0), mean(1), mean(2), mean(3), mean(0) + mean(2), mean(1) + mean(3));
    }

    // `compare explain` itself: the frame drawn with one mistake (singles), and with two (no
    // single passes: the closest with each other one, the pairs).
    println!("\ncompare explain, 800x800, reference-drawn frames with 4x MSAA:");
    for (name, s) in &scenes {
        let named = |n: &str| *Mutant::ALL.iter().find(|m| m.name() == n).expect("in the catalogue");
        let (one, two) = if *name == "lighting" { ("d3d-gated", "no-global-ambient") } else { ("ally-depth-less", "glass-blend-additive") };
        for drawn in [vec![named(one)], vec![named(one), named(two)]] {
            let image = render(s, &Settings { mistakes: Mutants::of(&drawn), ..settings.clone() }).expect("frame").color;
            let frame = Frame::from_image(&image);
            let label = Path::new("drawn");
            let (t, e) = time(runs, || explain_frame(&frame, &mut ExplainOptions { frame: label, scene: s, thresholds: Some(&thresholds), msaa: 4, ignore: &[], out: None, progress: &mut |_, _, _| {}, fits: false, screen: None, leave_out: &[] }).expect("explain"));
            let names: Vec<&str> = drawn.iter().map(|m| m.name()).collect();
            println!("{name:<10} drawn {:<48} {:>5.2} s  {} hypotheses, pairs {}, {:?}: {}", names.join(" + "), t, e.hypotheses.len(), e.pairs_tried, e.verdict, e.closest);
        }
    }
}
