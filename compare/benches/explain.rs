//! `compare explain`'s measure: each bundled scene in the modes that show every mistake of the
//! catalogue, drawn by the realtime renderer clean and with each mistake that applies, each
//! frame explained. Prints one line per frame (the mistake drawn, the closest hypothesis, the
//! drawn one's rank, the time), the confusion table of the mistakes that show, and the figures
//! the targets name: the share ranked first (target ≥ 90 %), whether the clean frames are
//! explained by the contract, and the time per 800×800 frame (target ≤ 10 s on 2 cores) and per
//! hypothesis. `--quick` runs one case per scene.

use std::collections::BTreeMap;
use std::path::PathBuf;

use compare::explain::confusion;
use scene::{Overrides, Shading, SpotModel};

fn mode(shading: Shading, blinn: bool, spot: SpotModel) -> Overrides {
    Overrides { shading: Some(shading), blinn: Some(blinn), spot: Some(spot), ..Default::default() }
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let scenes = scene::bundled_scenes();
    let (lighting, stencil) = (scenes[0].clone(), scenes[1].clone());
    let mut cases: Vec<(String, PathBuf, Overrides)> = vec![
        ("lighting/phong-blinn-direct3d".into(), lighting.clone(), mode(Shading::Phong, true, SpotModel::Direct3D)),
        ("stencil/default".into(), stencil, Overrides::default()),
    ];
    if !quick {
        // The modes in which the other mistakes show: OpenGL's exponent, Phong highlights,
        // Gouraud's and Flat's own mistakes; and no spot at all, where lights left in world
        // space and a spot axis without its minus no longer look alike.
        cases.push(("lighting/phong-phong-opengl".into(), lighting.clone(), mode(Shading::Phong, false, SpotModel::OpenGl)));
        cases.push(("lighting/gouraud-phong-opengl".into(), lighting.clone(), mode(Shading::Gouraud, false, SpotModel::OpenGl)));
        cases.push(("lighting/flat-blinn-direct3d".into(), lighting.clone(), mode(Shading::Flat, true, SpotModel::Direct3D)));
        cases.push(("lighting/phong-phong-nospot".into(), lighting, mode(Shading::Phong, false, SpotModel::Off)));
    }
    println!("{:<32} {:<28} {:>9} {:<28} {:>5} {:>7}", "case", "drawn", "changed", "closest", "rank", "seconds");
    let rows = confusion(&cases, &[], &mut |r| {
        println!("{:<32} {:<28} {:>8.4}% {:<28} {:>5} {:>7.2}{}", r.case, r.drawn, r.changed * 100.0, r.closest, r.rank, r.seconds, if r.shows { "" } else { "  (does not show)" });
    })
    .unwrap_or_else(|e| panic!("confusion run: {e}"));

    let mistakes: Vec<_> = rows.iter().filter(|r| r.drawn != "contract" && r.shows).collect();
    let first = mistakes.iter().filter(|r| r.rank == 1).count();
    let tied = mistakes.iter().filter(|r| r.rank != 1 && r.first_or_tied).count();
    let clean: Vec<_> = rows.iter().filter(|r| r.drawn == "contract").collect();
    let clean_ok = clean.iter().filter(|r| r.closest == "contract").count();
    let seconds: f64 = rows.iter().map(|r| r.seconds).sum();
    let hypotheses: usize = rows.iter().map(|r| r.hypotheses).sum();
    let slowest = rows.iter().map(|r| r.seconds).fold(0.0, f64::max);

    println!("\nconfusion (drawn -> closest, the mistakes that show):");
    let mut table: BTreeMap<(&str, &str), usize> = BTreeMap::new();
    for r in &mistakes {
        *table.entry((r.drawn.as_str(), r.closest.as_str())).or_default() += 1;
    }
    println!("| drawn | closest | frames |\n|---|---|---|");
    for ((d, c), n) in &table {
        println!("| {d} | {}{c} | {n} |", if d == c { "" } else { "**≠** " });
    }
    println!(
        "\nranked first: {first} of {} frames whose mistake shows ({:.1} %; target >= 90 %); {} frames of mistakes that do not show",
        mistakes.len(),
        100.0 * first as f64 / mistakes.len().max(1) as f64,
        rows.iter().filter(|r| !r.shows).count()
    );
    println!("tied for first (the frame cannot tell the two apart): {tied} more");
    println!("clean frames explained by the contract: {clean_ok} of {}", clean.len());
    println!(
        "time: {:.2} s per frame (slowest {slowest:.2} s; target <= 10 s), {:.3} s per hypothesis, {} frames, {hypotheses} hypotheses",
        seconds / rows.len() as f64,
        seconds / hypotheses as f64,
        rows.len()
    );
}
