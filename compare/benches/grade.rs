//! `compare grade` on whole synthetic builds: each a set of 0–5 mistakes and variants of the
//! catalogue (one answer per choice a build makes, `Mutant::choice`), drawn by the realtime
//! renderer with 4× MSAA, the bundled scenes' samplers (the original's) and sky, in all 18
//! lighting modes and the stencil scene, written to a folder as a user's captures are named and
//! graded as a whole (the screen on, as `compare grade` runs by default).
//!
//! Scored per requirement against what was drawn: a requirement is **broken** when a drawn
//! mistake breaks it in a frame it shows in (it moves at least `SHOWS` of that frame's pixels,
//! measured by taking it out of the realtime frame; a mistake of the shared equation breaks the
//! illumination model of each shading model whose frames show it: E13, E14, E15); the grade is **right** on it when it says
//! *not met* for a broken one (named, with a drawn mistake, or not named) and anything but *not
//! met* for one no drawn mistake breaks. Also counted: requirements called *met* that a visible
//! drawn mistake breaks (goal 0), mistakes named that the build does not have (goal 0; apart:
//! those whose frames the drawn set draws byte for byte alike in every frame that names them),
//! and seconds per build.
//!
//! Options: `--builds N` (default 30), `--size WxH` (default 800x800), `--seed S`, `--only K`
//! (grade build K of the draw alone: the others are drawn as sets, not rendered), `--keep DIR`
//! (keep the builds' folders and pages there).

use std::path::PathBuf;
use std::time::Instant;

use compare::explain::bench::Rng;
use compare::grade::build::Mode;
use compare::grade::{grade, GradeOptions, Status};
use scene::mutants::{Kind, Mutant, Mutants};

fn changed_share(a: &scene::Image, b: &scene::Image) -> f64 {
    compare::measure::metrics::moved_share(&a.rgba, &b.rgba)
}

/// A build's entries: up to five, one per choice, mistakes mostly, a variant now and then.
fn draw_set(rng: &mut Rng) -> Vec<Mutant> {
    let n = rng.next(6);
    let mut set: Vec<Mutant> = vec![];
    while set.len() < n {
        let m = Mutant::ALL[rng.next(Mutant::ALL.len())];
        let clash = set.iter().any(|&x| x == m || (x.choice().is_some() && x.choice() == m.choice()));
        if !clash {
            set.push(m);
        }
    }
    set
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let value = |flag: &str| args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).cloned();
    let builds: usize = value("--builds").map_or(30, |n| n.parse().expect("--builds N"));
    let size = value("--size").map(|s| scene::overrides::parse_size(&s).expect("--size WxH")).unwrap_or([800, 800]);
    let mut rng = Rng(value("--seed").map_or(0x6ead_e5, |n| n.parse().expect("--seed S")));
    let keep = value("--keep").map(PathBuf::from);
    let root = keep.clone().unwrap_or_else(|| std::env::temp_dir().join(format!("verity-grade-bench-{}", std::process::id())));
    std::fs::create_dir_all(&root).expect("a folder for the builds");
    let scenes = scene::assets_dir().join("scenes");
    let scene_file = |name: &str| -> PathBuf {
        let mut s = scene::load(&scenes.join(name)).expect("a bundled scene");
        s.size = size;
        let p = root.join(name);
        std::fs::write(&p, scene::file::to_toml(&s).expect("writable")).expect("the scene file");
        p
    };
    let (lighting, stencil) = (scene_file("lighting.toml"), scene_file("stencil.toml"));
    let renderer = realtime::Renderer::new_headless().expect("a GPU (lavapipe where there is none)");
    println!("compare grade bench: {builds} builds of 19 frames at {}x{}, 4x MSAA, on {}", size[0], size[1], renderer.adapter_info().name);
    let (mut right, mut judged, mut met_broken, mut foreign, mut foreign_same, mut seconds) = (0usize, 0usize, 0usize, 0usize, 0usize, vec![]);
    let mut per_req: Vec<(&str, usize, usize)> = scene::mutants::REQUIREMENTS.iter().map(|(r, _)| (*r, 0, 0)).collect();
    let only: Option<usize> = value("--only").map(|k| k.parse().expect("--only K"));
    for b in 0..builds {
        let set = draw_set(&mut rng);
        if only.is_some_and(|k| k != b) {
            continue;
        }
        let dir = root.join(format!("build-{b:02}"));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("the build's folder");
        // Draw the 19 frames; note which drawn mistakes show in which frame.
        let mut visible: Vec<Mutant> = vec![];
        let mut broken: Vec<&str> = vec![];
        let mut frames: Vec<(String, scene::Scene, scene::Image)> = vec![];
        for mode in Mode::all() {
            let mut s = scene::load(if mode == Mode::Stencil { &stencil } else { &lighting }).expect("scene");
            mode.overrides().apply(&mut s).expect("mode");
            let capture = |inject: &[Mutant]| renderer.capture(&s, &realtime::CaptureOptions { hdr: false, masks: false, msaa: 4, view: scene::View::Color, inject: Mutants::of(inject) }).expect("capture").color;
            let applies: Vec<Mutant> = set.iter().copied().filter(|m| m.applies_to(&s)).collect();
            let frame = capture(&applies);
            for &m in applies.iter().filter(|m| m.kind() == Kind::Mistake) {
                let without: Vec<Mutant> = applies.iter().copied().filter(|&x| x != m).collect();
                let new = m.requirements_in(mode.shading()).into_iter().any(|r| !broken.contains(&r));
                if (new || !visible.contains(&m)) && changed_share(&frame, &capture(&without)) >= compare::explain::SHOWS {
                    if !visible.contains(&m) {
                        visible.push(m);
                    }
                    broken.extend(m.requirements_in(mode.shading()));
                }
            }
            scene::output::write_color_png(&dir.join(format!("{}.png", mode.stem())), &frame).expect("write");
            frames.push((mode.stem(), s, frame));
        }
        let t = Instant::now();
        let out = keep.as_ref().map(|k| k.join(format!("grade-{b:02}")));
        let g = grade(&mut GradeOptions { dir: &dir, lighting: &lighting, stencil: &stencil, msaa: 4, ignore: &[], thresholds: None, out: out.as_deref(), progress: &mut |_, _, _| {}, thorough: false }).expect("the build grades");
        seconds.push(t.elapsed().as_secs_f64());
        let mut wrong = vec![];
        for q in g.grade.requirements.iter().filter(|q| q.requirement != "code") {
            let not_met = matches!(q.verdict, Status::NotMetNamed | Status::NotMetUnnamed);
            let is_broken = broken.contains(&q.requirement);
            let ok = not_met == is_broken;
            judged += 1;
            right += ok as usize;
            if let Some(r) = per_req.iter_mut().find(|r| r.0 == q.requirement) {
                r.1 += 1;
                r.2 += ok as usize;
            }
            if is_broken && q.verdict == Status::Met {
                met_broken += 1;
            }
            if !ok {
                wrong.push(format!("{} {}", q.requirement, q.verdict.words()));
            }
        }
        for h in &g.grade.held {
            let m = Mutant::by_name(h.mistake).expect("a catalogue name");
            if !set.contains(&m) {
                // Byte for byte alike where it is named: the frames cannot tell.
                let same = frames.iter().filter(|(stem, _, _)| h.frames.contains(stem)).all(|(_, s, f)| {
                    let mut with: Vec<Mutant> = set.iter().copied().filter(|x| x.applies_to(s)).collect();
                    with.push(m);
                    renderer.capture(s, &realtime::CaptureOptions { hdr: false, masks: false, msaa: 4, view: scene::View::Color, inject: Mutants::of(&with) }).expect("capture").color.rgba == f.rgba
                });
                if same {
                    foreign_same += 1;
                } else {
                    foreign += 1;
                }
            }
        }
        let names: Vec<&str> = set.iter().map(|m| m.name()).collect();
        println!(
            "build {b:02}  {:<70} {:>5.1} s  held {:<40} {}",
            if names.is_empty() { "(none)".to_owned() } else { names.join(",") },
            seconds[seconds.len() - 1],
            g.grade.held.iter().map(|h| h.mistake).collect::<Vec<_>>().join(","),
            if wrong.is_empty() { "all right".to_owned() } else { format!("wrong: {}", wrong.join("; ")) }
        );
    }
    seconds.sort_by(f64::total_cmp);
    let mean = seconds.iter().sum::<f64>() / seconds.len().max(1) as f64;
    println!("verdicts right: {right} of {judged} ({:.1} %)", 100.0 * right as f64 / judged.max(1) as f64);
    println!("met while a visible drawn mistake breaks it: {met_broken}");
    println!("mistakes named that the build does not have: {foreign} (and {foreign_same} its frames draw byte for byte alike)");
    println!("seconds per build: mean {mean:.1}, median {:.1}, max {:.1}", seconds.get(seconds.len() / 2).copied().unwrap_or(0.0), seconds.last().copied().unwrap_or(0.0));
    for (r, n, ok) in per_req {
        println!("  {r:<4} {ok:>3} of {n:>3} right");
    }
    if keep.is_none() {
        let _ = std::fs::remove_dir_all(&root);
    }
}
