//! What `compare explain` says of mistakes its catalogue lacks: one family of the catalogue at a
//! time is left out (`ExplainOptions::leave_out`), frames of that family's mistakes are drawn
//! by the realtime renderer (the lighting scene in a mode where the mistake shows, 4× MSAA, the
//! original's samplers and sky; alone, and with one mistake of another family) and explained
//! with the rest of the catalogue.
//!
//! Per frame: **located right** (not explained, and a located part of the difference governs a
//! requirement the left-out mistake breaks; counted apart: its largest part does), **located to the other mistake** (a pair located
//! in the drawn catalogue mistake's requirement alone), **located elsewhere**, **not located**, or
//! **explained away** (a wrong entry passes it; counted apart when that entry draws the same
//! frame — byte for byte, or with fewer than `SHOWS` of its pixels moved by more than one step,
//! the catalogue's own measure of a mistake that shows: "or any mistake that draws this
//! frame"); and the seconds locating took.
//! Goals: located right ≥ 80 %, explained away 0 (apart from frames drawn alike), ≤ 1 s
//! added per frame.
//!
//! Mistakes that break no requirement of the grid (Part 2's alpha threshold) are not drawn: no
//! location is right or wrong for them.
//!
//! Options: `--per-family N` mistakes drawn per family (default 4), `--size WxH` (default
//! 400x400), `--seed S`, `--family NAME` (one family alone: `vectors`, `terms`, `maps`,
//! `formulas`, `interpolation`; the draw of the others is skipped, so its frames are not the
//! full run's).

use std::path::Path;

use compare::explain::bench::Rng;
use compare::explain::{explain_frame, ExplainOptions, Verdict};
use compare::grade::build::Mode;
use compare::measure::frame::Frame;
use scene::mutants::{Effect, Family, Kind, Mutant, Mutants};

/// Whether a location in requirement `req` is one `m` breaks in a frame of shading model
/// `shading` (a mistake of the shared equation breaks that frame's illumination model: E13,
/// E14 or E15): its own, or annex B's formula through the requirement that grades it (B.1 by
/// E16, B.2 by E17: the statement's grid has no points for the annex).
fn governs(req: &str, m: Mutant, shading: Option<scene::Shading>) -> bool {
    let r = m.requirements_in(shading);
    r.contains(&req) || (req == "E17" && r.contains(&"B.2")) || (req == "E16" && r.contains(&"B.1"))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let value = |flag: &str| args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).cloned();
    let per_family: usize = value("--per-family").map_or(4, |n| n.parse().expect("--per-family N"));
    let size = value("--size").map(|s| scene::overrides::parse_size(&s).expect("--size WxH")).unwrap_or([400, 400]);
    let mut rng = Rng(value("--seed").map_or(0x10ca7e, |n| n.parse().expect("--seed S")));
    let mut base = scene::load(&scene::assets_dir().join("scenes/lighting.toml")).expect("the bundled lighting scene");
    base.size = size;
    let renderer = realtime::Renderer::new_headless().expect("a GPU (lavapipe where there is none)");
    let capture = |s: &scene::Scene, inject: &[Mutant]| renderer.capture(s, &realtime::CaptureOptions { hdr: false, masks: false, msaa: 4, view: scene::View::Color, inject: Mutants::of(inject) }).expect("capture").color;
    let changed = |a: &scene::Image, b: &scene::Image| compare::measure::metrics::moved_share(&a.rgba, &b.rgba);
    let modes: Vec<Mode> = Mode::all().into_iter().filter(|&m| m != Mode::Stencil).collect();
    println!("compare explain, families left out: {per_family} mistakes per family, alone and with another, {}x{}, 4x MSAA, on {}", size[0], size[1], renderer.adapter_info().name);
    let (mut frames, mut right, mut elsewhere, mut unlocated, mut away, mut away_same, mut to_other) = (0usize, 0usize, 0usize, 0usize, 0usize, 0usize, 0usize);
    let mut right_largest = 0usize;
    let mut locate_seconds: Vec<f64> = vec![];
    let only = value("--family");
    for family in [Family::Vectors, Family::Terms, Family::Maps, Family::Formulas, Family::Interpolation] {
        if only.as_deref().is_some_and(|f| f != family.name()) {
            continue;
        }
        let left: Vec<Mutant> = Mutant::ALL.iter().copied().filter(|m| m.family() == family).collect();
        // The family's mistakes of the lit model (its sky entries are the stencil scene's
        // and the lighting scene's sky, which no location reaches).
        // A mistake of Part 2's instructions (the alpha threshold) breaks no requirement of the
        // grid, so no location can be right or wrong for it: not drawn.
        let mut mistakes: Vec<Mutant> = left.iter().copied().filter(|m| m.kind() == Kind::Mistake && !m.requirements().is_empty() && matches!(m.effect(), Effect::Lighting | Effect::Maps | Effect::Interpolation)).collect();
        let mut drawn = 0;
        let mut fam = (0usize, 0usize);
        while drawn < per_family && !mistakes.is_empty() {
            let m = mistakes.remove(rng.next(mistakes.len()));
            // A mode where it shows.
            let mut showing = vec![];
            for &mode in &modes {
                let mut s = base.clone();
                mode.overrides().apply(&mut s).expect("mode");
                if m.applies_to(&s) && changed(&capture(&s, &[m]), &capture(&s, &[])) >= compare::explain::SHOWS {
                    showing.push((mode, s));
                }
            }
            if showing.is_empty() {
                continue;
            }
            drawn += 1;
            let (mode, s) = showing.swap_remove(rng.next(showing.len()));
            // Another mistake of another family that applies and shows with it.
            let others: Vec<Mutant> = Mutant::ALL.iter().copied().filter(|o| o.kind() == Kind::Mistake && o.family() != family && o.applies_to(&s) && (o.choice().is_none() || o.choice() != m.choice())).collect();
            let other = others[rng.next(others.len())];
            for set in [vec![m], vec![m, other]] {
                let image = capture(&s, &set);
                let frame = Frame::from_image(&image);
                let label = format!("{}-{}.png", mode.stem(), Mutants::of(&set));
                let e = explain_frame(&frame, &mut ExplainOptions { frame: Path::new(&label), scene: &s, thresholds: None, msaa: 4, ignore: &[], out: None, progress: &mut |_, _, _| {}, fits: false, screen: None, leave_out: &left })
                    .expect("explain");
                frames += 1;
                if e.verdict == Verdict::NotExplained {
                    // The frames it ran on (an explained frame is not located).
                    locate_seconds.push(e.locate_seconds);
                }
                let outcome = if e.verdict != Verdict::NotExplained {
                    let named: Vec<Mutant> = e.entries.iter().filter_map(|x| Mutant::by_name(x.name)).collect();
                    // The same frame: byte for byte, or within what the catalogue calls showing
                    // (fewer than SHOWS of the pixels moved by more than one step).
                    let apart = compare::measure::metrics::moved_share(&capture(&s, &named).rgba, &image.rgba);
                    if apart < compare::explain::SHOWS {
                        away_same += 1;
                        format!("explained by {} (the same frame{})", Mutants::of(&named), if apart > 0.0 { format!(" but {:.3} % of its pixels", 100.0 * apart) } else { String::new() })
                    } else {
                        away += 1;
                        format!("EXPLAINED AWAY by {}", Mutants::of(&named))
                    }
                } else if e.located.is_empty() {
                    unlocated += 1;
                    "not located".to_owned()
                } else if e.located.iter().any(|l| governs(l.requirement, m, mode.shading())) {
                    right += 1;
                    fam.0 += 1;
                    let largest = e.located.iter().max_by(|a, b| a.share.total_cmp(&b.share)).expect("located");
                    if governs(largest.requirement, m, mode.shading()) {
                        right_largest += 1;
                    }
                    format!("located right: {}", e.located.iter().map(|l| format!("{} {} ({:.0} %)", l.component, l.requirement, 100.0 * l.share)).collect::<Vec<_>>().join(", "))
                } else if set.len() > 1 && e.located.iter().any(|l| governs(l.requirement, other, mode.shading())) {
                    to_other += 1;
                    format!("located to the other mistake's requirement: {}", e.located.iter().map(|l| format!("{} {} ({:.0} %)", l.component, l.requirement, 100.0 * l.share)).collect::<Vec<_>>().join(", "))
                } else {
                    elsewhere += 1;
                    format!("located elsewhere: {}", e.located.iter().map(|l| format!("{} {} ({:.0} %)", l.component, l.requirement, 100.0 * l.share)).collect::<Vec<_>>().join(", "))
                };
                fam.1 += 1;
                // Where the location is of what the closest set leaves, that set.
                let from = if e.located_from_closest { format!(" (what {} leaves)", e.closest) } else { String::new() };
                println!("{:<13} {:<60} {:<22} {outcome}{from}  [{:.2} s to locate, {:.1} s]", family.name(), Mutants::of(&set).to_string(), mode.stem(), e.locate_seconds, e.seconds);
            }
        }
        println!("{:<13} located right {} of {}", family.name(), fam.0, fam.1);
    }
    let pct = |n: usize| 100.0 * n as f64 / frames.max(1) as f64;
    locate_seconds.sort_by(f64::total_cmp);
    let mean = locate_seconds.iter().sum::<f64>() / locate_seconds.len().max(1) as f64;
    println!("frames: {frames}");
    println!("  located right (a requirement the left-out mistake breaks): {right} ({:.1} %; goal >= 80 %); of the frames no entry draws alike: {:.1} %", pct(right), 100.0 * right as f64 / (frames - away_same).max(1) as f64);
    println!("    its largest component in that requirement: {right_largest}");
    println!("  located to the other drawn mistake's requirement only (pairs): {to_other} ({:.1} %)", pct(to_other));
    println!("  located elsewhere: {elsewhere} ({:.1} %)", pct(elsewhere));
    println!("  not located: {unlocated} ({:.1} %)", pct(unlocated));
    println!("  explained away by a wrong entry: {away} (goal 0); by an entry that draws the same frame: {away_same}");
    println!("  seconds to locate per frame located: mean {mean:.2}, max {:.2} over {} frames (goal <= 1 s)", locate_seconds.last().copied().unwrap_or(0.0), locate_seconds.len());
}
