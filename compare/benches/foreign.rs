//! `compare explain` on "foreign" frames: builds of the assignment as another program draws
//! them, with several mistakes at once. The realtime renderer draws each case with 4× MSAA (the
//! original's framebuffer), the bundled scenes' samplers (the original's) and two to four
//! mistakes of the catalogue injected together, with a variant beside them where one applies
//! (`realtime render --inject A,B,C`); and once with variants only (a correct build with the
//! original's conventions). Each frame is explained with the reference's 4× MSAA pattern, the
//! catalogue alone (no numeric fits), the beam search over combinations on.
//!
//! What a frame holds is what shows in it: an injected entry is *visible* when taking it out
//! changes at least 0.01 % of the pixels by more than one 8-bit step; the others are not
//! counted (a frame cannot tell them). A frame is **right** when the closest hypothesis (or one
//! the frame cannot tell from it, in its row) holds exactly its visible entries — the mistakes
//! as mistakes, the variants as variants — with the verdict "explained" (or "conforms" for
//! variants alone), or a set the reference draws byte for byte alike (the frame cannot tell
//! them apart: "same"). Also counted: frames "explained" while a visible mistake is left out (the
//! goal is none), and the time per frame.
//!
//! Cases: the lighting scene in all 18 modes and the stencil scene. Options: `--quick` (two
//! lighting modes and the stencil scene), `--size WxH` (default 400x400), `--per-case N` (frames
//! with mistakes per case, default 3: two, three and four mistakes), `--seed S`.

use std::path::Path;
use std::time::Instant;

// An entry shows when it changes at least `SHOWS` of the pixels (explain's rule).
use compare::explain::{explain_frame, ExplainOptions, Verdict, SHOWS};
use compare::measure::frame::Frame;
use compare::explain::bench::Rng;
use scene::mutants::{Mutant, Mutants};

/// The share of pixels changed by more than one 8-bit step on some channel.
fn changed_share(a: &scene::Image, b: &scene::Image) -> f64 {
    let n = a.rgba.len() / 4;
    let changed = (0..n).filter(|&i| (0..3).any(|c| (a.rgba[4 * i + c] as i32 - b.rgba[4 * i + c] as i32).abs() > 1)).count();
    changed as f64 / n as f64
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let value = |flag: &str| args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).cloned();
    let quick = args.iter().any(|a| a == "--quick");
    let size = value("--size").map(|s| scene::overrides::parse_size(&s).unwrap_or_else(|e| panic!("--size: {e}"))).unwrap_or([400, 400]);
    let per_case: usize = value("--per-case").map_or(3, |n| n.parse().expect("--per-case N"));
    let mut rng = Rng(value("--seed").map_or(0x5eed_1234_abcd, |n| n.parse().expect("--seed S")));
    let cases: Vec<(String, scene::Scene)> = compare::explain::bench::bench_cases(quick, size)
        .into_iter()
        .map(|(name, path, overrides)| {
            let mut s = scene::load(&path).expect("a bundled scene loads");
            overrides.apply(&mut s).expect("the case's overrides apply");
            (name, s)
        })
        .collect();
    let renderer = realtime::Renderer::new_headless().expect("a GPU (lavapipe)");
    let draw = |s: &scene::Scene, m: Mutants| renderer.capture(s, &realtime::CaptureOptions { msaa: 4, inject: m, ..Default::default() }).expect("the realtime frame").color;
    println!("{} cases at {}x{}, realtime 4x MSAA with several entries injected, explained with the reference's 4x pattern (no fits)", cases.len(), size[0], size[1]);
    println!("{:<30} {:<78} {:<13} {:<5} {:>7}  closest", "case", "visible (drawn)", "verdict", "right", "seconds");
    struct Row {
        mistakes: usize,
        right: bool,
        equivalent: bool,
        missed_but_explained: bool,
        variants_only: bool,
        variants_right: bool,
        seconds: f64,
    }
    let mut rows: Vec<Row> = vec![];
    for (case, s) in &cases {
        let mistakes: Vec<Mutant> = Mutant::mistakes().filter(|m| m.applies_to(s)).collect();
        let variants: Vec<Mutant> = Mutant::variants().filter(|m| m.applies_to(s)).collect();
        // Frames with 2, 3, 4 mistakes (cycling), a variant beside them every other frame; then
        // one with variants only.
        let mut plans: Vec<Vec<Mutant>> = vec![];
        for k in 0..per_case {
            let want = 2 + k % 3;
            // Mistakes that each show beside the others (a build's mistakes are seen; one that
            // another hides is not a mistake this frame can hold): up to 20 draws of a set.
            let mut set: Vec<Mutant> = vec![];
            for _ in 0..20 {
                set.clear();
                for _ in 0..200 {
                    if set.len() == want {
                        break;
                    }
                    let m = mistakes[rng.next(mistakes.len())];
                    if set.iter().all(|&e| e.combines_with(m)) {
                        set.push(m);
                    }
                }
                let drawn = Mutants::of(&set);
                let frame = draw(s, drawn);
                if set.iter().all(|&e| changed_share(&frame, &draw(s, drawn.without(e))) >= SHOWS) {
                    break;
                }
            }
            if !variants.is_empty() && k % 2 == 0 {
                set.push(variants[rng.next(variants.len())]);
            }
            plans.push(set);
        }
        if !variants.is_empty() {
            let v = variants[rng.next(variants.len())];
            let mut set = vec![v];
            if variants.len() > 1 && rng.next(2) == 0 {
                let w = variants[rng.next(variants.len())];
                if w != v {
                    set.push(w);
                }
            }
            plans.push(set);
        }
        for set in plans {
            let drawn = Mutants::of(&set);
            let frame = draw(s, drawn);
            // What shows: each entry whose removal changes the frame.
            let visible: Vec<Mutant> = set.iter().copied().filter(|&e| changed_share(&frame, &draw(s, drawn.without(e))) >= SHOWS).collect();
            let expected = Mutants::of(&visible);
            let f = Frame::from_image(&frame);
            let t = Instant::now();
            let e = explain_frame(&f, &mut ExplainOptions { frame: Path::new("foreign.png"), scene: s, thresholds: None, msaa: 4, ignore: &[], out: None, progress: &mut |_, _, _| {}, fits: false, screen: None, leave_out: &[] })
                .unwrap_or_else(|err| panic!("{case}: explain: {err}"));
            let seconds = t.elapsed().as_secs_f64();
            let best = &e.hypotheses[0];
            let named = Mutants::of(&best.members());
            let in_row = e.rows[0].hypotheses.iter().any(|h| *h == expected.to_string());
            let visible_mistakes: Vec<Mutant> = visible.iter().copied().filter(|m| !m.is_variant()).collect();
            let verdict_ok = if visible_mistakes.is_empty() { e.verdict == Verdict::Conforms } else { e.verdict == Verdict::Explained };
            // A set the frame cannot tell from the drawn one: the reference draws both alike,
            // byte for byte (o-negated and reflect-l-not-negated both negate R·O; the diffuse
            // map on every term or on the specular alone, without emission).
            let equivalent = verdict_ok && named != expected && !in_row && best.fits.is_empty() && {
                let settings = reference::Settings { msaa: 4, outputs: reference::Outputs::COLOR, ..Default::default() };
                let of = |m: Mutants| reference::render(s, &reference::Settings { mistakes: m, ..settings.clone() }).expect("the reference").color.rgba;
                of(expected) == of(named)
            };
            let right = verdict_ok && (named == expected || in_row || equivalent);
            let missed = e.verdict != Verdict::NotExplained && visible_mistakes.iter().any(|m| !named.has(*m)) && !in_row && !equivalent;
            let variants_only = visible_mistakes.is_empty();
            let variants_right = visible.iter().filter(|m| m.is_variant()).all(|v| best.variants.contains(v) || in_row);
            let label = if visible.len() == set.len() { expected.to_string() } else { format!("{expected} (drawn {drawn})") };
            let mark = if equivalent { "same" } else if right { "yes" } else { "NO" };
            println!("{case:<30} {label:<78} {:<13} {mark:<5} {seconds:>7.2}  {}", format!("{:?}", e.verdict), e.closest);
            rows.push(Row { mistakes: visible_mistakes.len(), right, equivalent, missed_but_explained: missed, variants_only, variants_right, seconds });
        }
    }
    let share = |rs: &[&Row]| {
        let right = rs.iter().filter(|r| r.right).count();
        format!("{right} of {} ({:.1} %)", rs.len(), 100.0 * right as f64 / rs.len().max(1) as f64)
    };
    let with: Vec<&Row> = rows.iter().filter(|r| !r.variants_only).collect();
    let correct: Vec<&Row> = rows.iter().filter(|r| r.variants_only).collect();
    println!(
        "\nframes with mistakes, every visible entry named and nothing else: {} ({} of them by a set the reference draws byte for byte alike: 'same')",
        share(&with),
        with.iter().filter(|r| r.equivalent).count()
    );
    for k in 1..=4 {
        let of_k: Vec<&Row> = with.iter().copied().filter(|r| r.mistakes == k).collect();
        if !of_k.is_empty() {
            println!("  with {k} visible mistake{}: {}", if k == 1 { "" } else { "s" }, share(&of_k));
        }
    }
    println!("frames 'explained' while a visible mistake is left out: {}", rows.iter().filter(|r| r.missed_but_explained).count());
    println!("variants named as variants: {} of {} frames with a visible variant", rows.iter().filter(|r| r.variants_right).count(), rows.len());
    println!("correct frames (variants only) accepted with their variants named: {}", share(&correct));
    let seconds: f64 = rows.iter().map(|r| r.seconds).sum();
    let slowest = rows.iter().map(|r| r.seconds).fold(0.0, f64::max);
    println!("time: {:.2} s per frame (slowest {slowest:.2} s), {} frames", seconds / rows.len().max(1) as f64, rows.len());
}
