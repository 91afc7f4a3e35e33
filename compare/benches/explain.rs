//! `compare explain`'s measure on frames drawn as another program draws them: the realtime
//! renderer with 4× MSAA (the original's framebuffer) and the bundled scenes' samplers (the
//! original's), each case drawn clean, with each variant and with each mistake of the catalogue
//! that applies, each frame explained with the reference's 4× MSAA pattern. Prints one line
//! per frame (what was drawn, the verdict, the closest hypothesis, whether explain said what was
//! drawn, the time), then the figures: correct frames (clean and variants) accepted with their
//! variants named and nothing else, frames with one mistake explained by it, the confusions,
//! and the time per frame.
//!
//! Cases: the lighting scene in all 18 modes and the stencil scene. Options: `--quick` (two
//! lighting modes and the stencil scene), `--size WxH` (default 400x400: every entry still
//! shows at that size and the run takes minutes, not an hour; 800x800 is the scenes' own),
//! `--msaa 1|4` (default 4).

use compare::explain::bench::confusion;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let value = |flag: &str| args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).cloned();
    let quick = args.iter().any(|a| a == "--quick");
    let size = value("--size").map(|s| scene::overrides::parse_size(&s).unwrap_or_else(|e| panic!("--size: {e}"))).unwrap_or([400, 400]);
    let msaa: u32 = value("--msaa").map_or(4, |m| m.parse().expect("--msaa 1|4"));
    let cases = compare::explain::bench::bench_cases(quick, size);
    println!("{} cases at {}x{}, realtime and reference with {}", cases.len(), size[0], size[1], if msaa == 4 { "4x MSAA" } else { "no MSAA" });
    println!("{:<32} {:<28} {:>9} {:<13} {:<40} {:>5} {:>7}", "case", "drawn", "changed", "verdict", "closest", "right", "seconds");
    let rows = confusion(&cases, &[], msaa, &mut |r| {
        println!(
            "{:<32} {:<28} {:>8.4}% {:<13} {:<40} {:>5} {:>7.2}{}",
            r.case,
            r.drawn,
            r.changed * 100.0,
            format!("{:?}", r.verdict),
            r.closest,
            if r.right { "yes" } else { "NO" },
            r.seconds,
            if r.shows { "" } else { "  (does not show)" }
        );
    })
    .unwrap_or_else(|e| panic!("confusion run: {e}"));

    let share = |rows: &[&compare::explain::bench::ConfusionRow]| {
        let right = rows.iter().filter(|r| r.right).count();
        format!("{right} of {} ({:.1} %)", rows.len(), 100.0 * right as f64 / rows.len().max(1) as f64)
    };
    let clean: Vec<_> = rows.iter().filter(|r| r.kind.is_none()).collect();
    let variants: Vec<_> = rows.iter().filter(|r| r.kind == Some(scene::mutants::Kind::Variant)).collect();
    let shown_variants: Vec<_> = variants.iter().copied().filter(|r| r.shows).collect();
    let mistakes: Vec<_> = rows.iter().filter(|r| r.kind == Some(scene::mutants::Kind::Mistake) && r.shows).collect();
    let hidden = rows.iter().filter(|r| r.kind == Some(scene::mutants::Kind::Mistake) && !r.shows).count();
    println!("\nclean frames that conform, no variant named: {}", share(&clean));
    println!("variant frames that conform (with the variant named where it shows): {}; of those where it shows: {}", share(&variants), share(&shown_variants));
    println!("frames with one mistake that shows, explained by it: {} ({hidden} frames where the mistake does not show)", share(&mistakes));
    let wrong: Vec<&compare::explain::bench::ConfusionRow> = mistakes.iter().chain(&variants).chain(&clean).copied().filter(|r| !r.right).collect();
    if !wrong.is_empty() {
        println!("\nframes where explain did not say what was drawn:\n| case | drawn | verdict | closest | tied |\n|---|---|---|---|---|");
        for r in wrong {
            println!("| {} | {} | {:?} | {} | {} |", r.case, r.drawn, r.verdict, r.closest, r.tied.join(", "));
        }
    }
    let seconds: f64 = rows.iter().map(|r| r.seconds).sum();
    let hypotheses: usize = rows.iter().map(|r| r.hypotheses).sum();
    let slowest = rows.iter().map(|r| r.seconds).fold(0.0, f64::max);
    println!(
        "\ntime: {:.2} s per frame (slowest {slowest:.2} s), {:.3} s per hypothesis, {} frames, {hypotheses} hypotheses",
        seconds / rows.len() as f64,
        seconds / hypotheses.max(1) as f64,
        rows.len()
    );
}
