//! The cost-of-accuracy study on a tiny grid with the real renderers (wgpu on lavapipe, Embree):
//! every row is timed and measured, the best reference has no error against itself, more
//! reference samples do not make it worse, the front is the front, and the charts are real
//! files; plus the `compare cost` exit codes that need no rendering.

use std::path::PathBuf;
use std::process::Command;

use compare::report::backends::CostRenderers;
use compare::report::cost::{study_scene, write};
use compare::report::study::{Grid, Precision, SceneStudy, Setting};
use scene::Shading;

/// How much the reference's FLIP mean against the best one may rise from one sample count to
/// the next larger: none beyond FLIP's own noise on a 48×48 frame (one pixel in 2304 changing
/// by a visible step moves the mean by about 4e-4).
const SPP_NOISE: f64 = 1e-3;

fn temp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("verity-cost-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn tiny() -> Grid {
    Grid {
        shadings: vec![Shading::Flat, Shading::Phong],
        msaa: vec![1, 4],
        tessellation: vec![8, 16],
        spp: vec![1, 4, 16],
        precisions: vec![Precision::F32, Precision::F64],
        runs: 2,
        size: [48, 48],
    }
}

fn study(name: &str, backend: &mut CostRenderers) -> SceneStudy {
    let s = scene::load(&scene::assets_dir().join(format!("scenes/{name}.toml"))).unwrap();
    let mut seen = vec![];
    let st = study_scene(&s, &tiny(), backend, &mut |what| seen.push(what.to_string())).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(seen.len(), st.rows.len() + 1, "{name}: one progress call per setting and one for the best reference");
    st
}

#[test]
fn cost_study_on_a_tiny_grid_with_the_real_renderers() {
    let mut backend = CostRenderers::new().unwrap_or_else(|e| panic!("{e}"));
    let mut studies = vec![study("lighting", &mut backend), study("stencil", &mut backend)];
    // lighting: 2 shadings × 2 tessellations × 2 MSAA + 3 spp × 2 precisions; stencil (unlit,
    // no sphere): 2 MSAA + 6.
    assert_eq!(studies.iter().map(|s| s.rows.len()).collect::<Vec<_>>(), [14, 8]);

    for st in &studies {
        for r in &st.rows {
            assert!(r.min_ms > 0.0 && r.median_ms >= r.min_ms && r.max_ms >= r.median_ms, "{}/{}: times {} {} {}", st.scene, r.label, r.min_ms, r.median_ms, r.max_ms);
            assert!(r.flip_mean.is_finite() && r.flip_mean >= 0.0 && r.rmse.is_finite(), "{}/{}: FLIP {} RMSE {}", st.scene, r.label, r.flip_mean, r.rmse);
        }
        // The best setting (16 spp in f64, finest sphere) against itself.
        let best = st.rows.iter().find(|r| matches!(r.setting, Setting::Reference { spp: 16, precision: Precision::F64, .. })).unwrap();
        assert_eq!((best.flip_mean, best.rmse), (0.0, 0.0), "{}: {} against itself", st.scene, best.label);
        // More samples never make the reference worse (beyond noise), in either precision.
        for p in [Precision::F32, Precision::F64] {
            let mut by_spp: Vec<(u32, f64)> = st
                .rows
                .iter()
                .filter_map(|r| match r.setting {
                    Setting::Reference { spp, precision, .. } if precision == p => Some((spp, r.flip_mean)),
                    _ => None,
                })
                .collect();
            by_spp.sort_by_key(|&(spp, _)| spp);
            assert_eq!(by_spp.len(), 3);
            for w in by_spp.windows(2) {
                assert!(w[1].1 <= w[0].1 + SPP_NOISE, "{} {p:?}: {} spp FLIP {} vs {} spp FLIP {}", st.scene, w[1].0, w[1].1, w[0].0, w[0].1);
            }
            assert!(by_spp[0].1 > by_spp[2].1, "{} {p:?}: 1 spp ({}) is further from the best than 16 ({})", st.scene, by_spp[0].1, by_spp[2].1);
        }
        // The front: non-empty, and nothing dominates a front row.
        let front: Vec<_> = st.rows.iter().filter(|r| r.pareto).collect();
        assert!(!front.is_empty(), "{}: empty Pareto front", st.scene);
        for f in &front {
            for r in &st.rows {
                let dominates = r.median_ms <= f.median_ms && r.flip_mean <= f.flip_mean && (r.median_ms < f.median_ms || r.flip_mean < f.flip_mean);
                assert!(!dominates, "{}: front row {} is dominated by {}", st.scene, f.label, r.label);
            }
        }
        for r in st.rows.iter().filter(|r| !r.pareto) {
            assert!(
                st.rows.iter().any(|o| o.median_ms <= r.median_ms && o.flip_mean <= r.flip_mean && (o.median_ms < r.median_ms || o.flip_mean < r.flip_mean)),
                "{}: {} is off the front but nothing dominates it",
                st.scene,
                r.label
            );
        }
    }

    let dir = temp("study");
    let machine = compare::report::cost::machine(&backend.adapter());
    let index = write(&dir, &mut studies, &machine).unwrap();
    let md = std::fs::read_to_string(&index).unwrap();
    assert!(md.contains(&machine) && md.contains("## lighting") && md.contains("## stencil"), "{md}");
    assert!(machine.contains("core") && machine.contains(&backend.adapter()), "{machine}");
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("cost.json")).unwrap()).unwrap();
    assert_eq!(json["scenes"].as_array().unwrap().len(), 2);
    for scene in ["lighting", "stencil"] {
        let png = dir.join(format!("chart-{scene}.png"));
        let img = image::open(&png).unwrap_or_else(|e| panic!("{}: {e}", png.display()));
        assert!(img.width() >= 800 && img.height() >= 500, "{}: {}x{}", png.display(), img.width(), img.height());
        let svg = std::fs::read_to_string(dir.join(format!("chart-{scene}.svg"))).unwrap();
        assert!((svg.starts_with("<svg") || svg.starts_with("<?xml")) && svg.trim_end().ends_with("</svg>"), "chart-{scene}.svg is not an SVG document");
        assert!(svg.contains("Pareto front") && svg.contains("time per frame"), "chart-{scene}.svg has its legend and axes");
        assert!(md.contains(&format!("](chart-{scene}.png)")), "index.md shows chart-{scene}.png");
    }
    std::fs::remove_dir_all(&dir).ok();
}

fn compare() -> Command {
    Command::new(env!("CARGO_BIN_EXE_compare"))
}

#[test]
fn cost_cli_exits_2_on_a_missing_scene_and_on_zero_runs() {
    let d = temp("cli");
    let out = compare().args(["cost", "--quick", "--out"]).arg(d.join("c")).arg(d.join("nope.toml")).output().unwrap();
    let log = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{log}");
    assert!(log.contains("nope.toml"), "names the scene: {log}");
    assert!(log.contains("core") && log.contains("wgpu adapter"), "names the machine: {log}");
    assert!(!d.join("c/index.md").exists(), "nothing measured, nothing written");
    let out = compare().args(["cost", "--runs", "0"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    std::fs::remove_dir_all(&d).ok();
}
