//! What accuracy costs in time: a grid of settings per scene, each measured for time per frame
//! (median and spread of repeated runs in the same process, so they share the machine's noise)
//! and for error against the most accurate reference of that scene. Written as a table
//! (markdown and JSON), a chart (error against time, log scales, Pareto front marked) as PNG and
//! SVG, and a short reading of the result.

use std::path::{Path, PathBuf};

use scene::{MaterialKind, Role, Scene, Shading};

use crate::measure::flip::flip_map;
use crate::measure::frame::Frame;
use crate::measure::metrics;
use crate::report::study::{CostBackend, CostError, Grid, Precision, Row, SceneStudy, Setting};

/// Index of the object whose lit model is a UV sphere, if any.
fn sphere_model(scene: &Scene) -> Option<usize> {
    scene.objects.iter().position(|o| {
        o.role == Role::Opaque && matches!(scene.materials[o.material].kind, MaterialKind::Lit { .. }) && scene.meshes[o.mesh].name.starts_with("sphere")
    })
}

/// `scene` with its lit sphere re-tessellated at `segments` (rings = segments / 2).
pub fn with_tessellation(scene: &Scene, segments: u32) -> Scene {
    let mut s = scene.clone();
    if let Some(i) = sphere_model(&s) {
        let mesh = scene::primitives::uv_sphere(segments, (segments / 2).max(2));
        let rings = (segments / 2).max(2);
        s.meshes.push(scene::MeshAsset {
            name: format!("sphere {segments}x{rings}"),
            report: Default::default(),
            mesh,
            source: Some(scene::file::MeshSpec::Sphere { segments, rings }),
        });
        s.objects[i].mesh = s.meshes.len() - 1;
    }
    s
}

fn stats(mut secs: Vec<f64>) -> (f64, f64, f64) {
    secs.sort_by(|a, b| a.partial_cmp(b).expect("finite times"));
    let ms = |v: f64| v * 1e3;
    (ms(secs[secs.len() / 2]), ms(secs[0]), ms(*secs.last().expect("at least one run")))
}

/// Marks the rows no other row dominates (at most as slow and at most as wrong, one strictly).
pub fn mark_pareto(rows: &mut [Row]) {
    let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.median_ms, r.flip_mean)).collect();
    for (i, r) in rows.iter_mut().enumerate() {
        let (t, e) = pts[i];
        r.pareto = !pts.iter().enumerate().any(|(j, &(tj, ej))| j != i && tj <= t && ej <= e && (tj < t || ej < e));
    }
}

/// Measures one scene.
pub fn study_scene(scene: &Scene, grid: &Grid, backend: &mut dyn CostBackend, progress: &mut dyn FnMut(&str)) -> Result<SceneStudy, CostError> {
    let mut base = scene.clone();
    base.size = grid.size;
    let sphere = sphere_model(&base).is_some();
    let lit = base.lighting.is_some() && scene::Effects::of(&base).lighting.is_some();
    let finest = grid.tessellation.iter().copied().max();
    let tess_of = |t: Option<u32>| match t {
        Some(t) => with_tessellation(&base, t),
        None => base.clone(),
    };
    let best_spp = *grid.spp.iter().max().ok_or(CostError::NoSamples)?;
    let best_tess = if sphere { finest } else { None };
    let mut best_scene = tess_of(best_tess);
    if lit {
        scene::Overrides { shading: Some(Shading::Phong), ..Default::default() }.apply(&mut best_scene)?;
    }
    progress(&format!("{}: best reference", scene.name));
    let (best_img, _) = backend.reference(&best_scene, best_spp, Precision::F64, 1)?;
    let best = Frame::from_image(&best_img);
    let best_label = format!(
        "the reference at {best_spp} spp in f64{}{}",
        if lit { ", Phong" } else { "" },
        best_tess.map_or(String::new(), |t| format!(", the sphere at {t} segments"))
    );

    let mut settings = vec![];
    let shadings: Vec<Option<Shading>> = if lit { grid.shadings.iter().map(|&s| Some(s)).collect() } else { vec![None] };
    let tess: Vec<Option<u32>> = if sphere { grid.tessellation.iter().map(|&t| Some(t)).collect() } else { vec![None] };
    for &shading in &shadings {
        for &t in &tess {
            for &msaa in &grid.msaa {
                settings.push(Setting::Realtime { shading, msaa, tessellation: t });
            }
        }
    }
    for &spp in &grid.spp {
        for &precision in &grid.precisions {
            settings.push(Setting::Reference { spp, precision, tessellation: best_tess });
        }
    }

    let mut rows = vec![];
    for setting in settings {
        let label = setting.label();
        progress(&format!("{}: {label}", scene.name));
        let (img, secs) = match &setting {
            Setting::Realtime { shading, msaa, tessellation } => {
                let mut s = tess_of(*tessellation);
                if shading.is_some() {
                    scene::Overrides { shading: *shading, ..Default::default() }.apply(&mut s)?;
                }
                backend.realtime(&s, *msaa, grid.runs)?
            }
            Setting::Reference { spp, precision, tessellation } => {
                let mut s = tess_of(*tessellation);
                if lit {
                    scene::Overrides { shading: Some(Shading::Phong), ..Default::default() }.apply(&mut s)?;
                }
                backend.reference(&s, *spp, *precision, grid.runs)?
            }
        };
        let f = Frame::from_image(&img);
        let flip = flip_map(&f, &best).stats(None).mean;
        let rmse = metrics::compute(&f, &best, None, metrics::DEFAULT_TOLERANCE).rmse;
        let (median_ms, min_ms, max_ms) = stats(secs);
        rows.push(Row { scene: scene.name.clone(), setting, label, median_ms, min_ms, max_ms, flip_mean: flip, rmse, pareto: false });
    }
    mark_pareto(&mut rows);
    let reading = read(&rows, &best_label);
    Ok(SceneStudy { scene: scene.name.clone(), best: best_label, rows, charts: vec![], reading })
}

/// A short written reading of one scene's rows.
fn read(rows: &[Row], best: &str) -> Vec<String> {
    let mut out = vec![format!("Errors are FLIP means against {best}.")];
    let find = |f: &dyn Fn(&Setting) -> bool| rows.iter().find(|r| f(&r.setting));
    // Gouraud over Flat, and Phong over Gouraud, at the finest tessellation and MSAA 1.
    let finest = rows.iter().filter_map(|r| match r.setting { Setting::Realtime { tessellation, .. } => tessellation, _ => None }).max();
    let rt = |s: Shading| find(&|x| matches!(x, Setting::Realtime { shading: Some(m), msaa: 1, tessellation } if *m == s && *tessellation == finest));
    for (cheap, dear) in [(Shading::Flat, Shading::Gouraud), (Shading::Gouraud, Shading::Phong)] {
        if let (Some(a), Some(b)) = (rt(cheap), rt(dear)) {
            let de = a.flip_mean - b.flip_mean;
            let dt = b.median_ms - a.median_ms;
            // Timing noise can make the dearer model measure faster: say so rather than divide.
            let rate = if dt > 0.0 {
                format!("{:.2e} FLIP saved per extra ms", de / dt)
            } else {
                format!("{} measured no slower than {} here (timing noise at this size)", dear.name(), cheap.name())
            };
            out.push(format!(
                "{} over {}: FLIP {:.4} → {:.4} ({}{:.4}) for {:+.2} ms per frame: {rate}.",
                dear.name(), cheap.name(), a.flip_mean, b.flip_mean, if de >= 0.0 { "−" } else { "+" }, de.abs(), dt
            ));
        }
    }
    // Tessellation for Phong.
    let tess: Vec<&Row> = rows.iter().filter(|r| matches!(r.setting, Setting::Realtime { shading: Some(Shading::Phong), msaa: 1, tessellation: Some(_) })).collect();
    if tess.len() > 1 {
        let parts: Vec<String> = tess
            .iter()
            .map(|r| match r.setting {
                Setting::Realtime { tessellation: Some(t), .. } => format!("{t} segments {:.4} ({:.2} ms)", r.flip_mean, r.median_ms),
                _ => unreachable!(),
            })
            .collect();
        out.push(format!("Phong by sphere tessellation: {}.", parts.join(", ")));
    }
    // MSAA.
    let msaa_pairs: Vec<(&Row, &Row)> = rows
        .iter()
        .filter_map(|a| match a.setting {
            Setting::Realtime { shading, msaa: 1, tessellation } => {
                find(&|x| matches!(x, Setting::Realtime { shading: s, msaa: 4, tessellation: t } if *s == shading && *t == tessellation)).map(|b| (a, b))
            }
            _ => None,
        })
        .collect();
    if let Some((a, b)) = msaa_pairs.last() {
        out.push(format!("MSAA 4 for {}: FLIP {:.4} → {:.4} for {:+.2} ms.", a.label.trim_end_matches(" msaa1"), a.flip_mean, b.flip_mean, b.median_ms - a.median_ms));
    }
    // Supersampling: where it stops paying.
    let mut spp: Vec<&Row> = rows.iter().filter(|r| matches!(r.setting, Setting::Reference { precision: Precision::F64, .. })).collect();
    spp.sort_by_key(|r| match r.setting {
        Setting::Reference { spp, .. } => spp,
        _ => 0,
    });
    if spp.len() > 1 {
        let mut steps = vec![];
        for w in spp.windows(2) {
            let (a, b) = (w[0], w[1]);
            let rate = (a.flip_mean - b.flip_mean) / (b.median_ms - a.median_ms).max(1e-9);
            steps.push(format!("{} → {}: {:.2e} FLIP per ms", a.label, b.label, rate));
        }
        out.push(format!("Reference supersampling (f64): {}. The last step measures against itself only at the best setting, so read the earlier ones for where supersampling stops paying.", steps.join("; ")));
    }
    let f32_64: Vec<String> = spp
        .iter()
        .filter_map(|b| {
            let Setting::Reference { spp: n, .. } = b.setting else { return None };
            let a = find(&|x| matches!(x, Setting::Reference { spp, precision: Precision::F32, .. } if *spp == n))?;
            Some(format!("{n} spp: f32 {:.2e} vs f64 {:.2e} FLIP ({:.2} vs {:.2} ms)", a.flip_mean, b.flip_mean, a.median_ms, b.median_ms))
        })
        .collect();
    if !f32_64.is_empty() {
        out.push(format!("Reference precision: {}.", f32_64.join("; ")));
    }
    let front: Vec<&str> = rows.iter().filter(|r| r.pareto).map(|r| r.label.as_str()).collect();
    out.push(format!("Pareto front: {}.", front.join(", ")));
    out
}

/// The machine a study runs on, read now: the CPU model (`/proc/cpuinfo`, where there is
/// one), the cores this process may use, the wgpu adapter, and the load average at the start
/// (`/proc/loadavg`: other jobs on a shared machine slow both renderers down).
pub fn machine(adapter: &str) -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| t.lines().find(|l| l.starts_with("model name")).and_then(|l| l.split_once(':')).map(|(_, v)| v.trim().to_string()))
        .unwrap_or_else(|| format!("an unnamed {} CPU", std::env::consts::ARCH));
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut s = format!("{cpu}, {cores} core{}, wgpu adapter {adapter}", if cores == 1 { "" } else { "s" });
    if let Some(load) = std::fs::read_to_string("/proc/loadavg").ok().and_then(|t| t.split_whitespace().next().map(str::to_string)) {
        s += &format!(", load average {load} at the start");
    }
    s
}

/// Why the study's files are not written.
#[derive(Debug, thiserror::Error)]
pub enum CostWriteError {
    /// The folder cannot be made.
    #[error("{}: {source}", .dir.display())]
    Dir {
        /// The folder.
        dir: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A chart cannot be drawn.
    #[error(transparent)]
    Chart(#[from] crate::report::chart::ChartError),
    /// The JSON does not serialise.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// `cost.json` or the reading cannot be written.
    #[error(transparent)]
    Io(#[from] std::io::Error),
}

/// Writes the table, JSON, charts and reading into `dir`; returns the study with chart names.
pub fn write(dir: &Path, studies: &mut [SceneStudy], machine: &str) -> Result<PathBuf, CostWriteError> {
    std::fs::create_dir_all(dir).map_err(|source| CostWriteError::Dir { dir: dir.to_path_buf(), source })?;
    for s in studies.iter_mut() {
        let stem = s.scene.replace('/', "-");
        for ext in ["svg", "png"] {
            let name = format!("chart-{stem}.{ext}");
            crate::report::chart::draw(&dir.join(&name), &s.scene, &s.rows)?;
            s.charts.push(name);
        }
    }
    let json = serde_json::to_string_pretty(&serde_json::json!({ "machine": machine, "scenes": &*studies }))?;
    std::fs::write(dir.join("cost.json"), json)?;
    let mut md = format!("# What accuracy costs in time\n\nMeasured on {machine}. Time is per frame: realtime = render and readback of the colour frame; reference = the whole ray-cast colour frame. Median (min–max) of repeated runs in one process.\n");
    for s in studies.iter() {
        md += &format!("\n## {}\n\n", s.scene);
        for c in &s.charts {
            if c.ends_with(".png") {
                md += &format!("![{}]({})\n\n", s.scene, c);
            }
        }
        md += "| setting | median ms | min ms | max ms | FLIP mean | RMSE | Pareto |\n| --- | ---: | ---: | ---: | ---: | ---: | :---: |\n";
        for r in &s.rows {
            md += &format!("| {} | {:.2} | {:.2} | {:.2} | {:.5} | {:.5} | {} |\n", r.label, r.median_ms, r.min_ms, r.max_ms, r.flip_mean, r.rmse, if r.pareto { "●" } else { "" });
        }
        md += "\n";
        for line in &s.reading {
            md += &format!("- {line}\n");
        }
    }
    let index = dir.join("index.md");
    std::fs::write(&index, md)?;
    Ok(index)
}
