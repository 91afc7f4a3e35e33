//! `compare mutants`: does the gate catch real bugs? Each mistake of the realtime renderer's
//! catalogue (`scene::mutants`, injected as `realtime::mutants` says) is injected in turn, the gated report's cases are rendered
//! with it against the clean reference, and the gate's verdict is recorded — as mutation
//! testing measures a test suite.
//!
//! The run is case-major and reuses the report's machinery: for each case, one reference frame
//! serves the clean realtime frame (which must pass: no false alarm) and every mistake that can
//! change that case's frame ([`Mutant::applies_to`]: only the effects the scene calls for are
//! simulated). A mistake is caught when the gate fails at least one of its cases. Its worst
//! case is the one it fails most severely (a failure's severity is how far past its bound it
//! is, relative to the bound's distance from a perfect value), and its flagging bound is the
//! worst case's failure in the narrowest region (an effect's own pixels — `halos`, `glass`,
//! `lit` — before `interior` and `all`), the most severe there.

use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

use realtime::Mutant;
use scene::{Scene, View};

use crate::report::backends::{Realtime, Reference};
use crate::report::page::esc;
use crate::report::gate::{check, Failure, Thresholds};
use crate::report::compared::save_png;
use crate::report::{cases_of, compare_rendered, Case, CaseRenderer, Rendered};

/// The cases of the quick run (`--quick`): a subset of the gated report's cases that still
/// shows every mistake of the catalogue (chosen from the full run, see docs/mutants.md).
pub const QUICK_CASES: &[&str] = &[
    // The bundled scenes, once each (the clean renderer must pass them too).
    "lighting/phong-blinn-direct3d",
    "stencil/default",
    // A set cover of the full run: each mistake is caught by at least one of these.
    "hard/emission-maps/flat-blinn-opengl",
    "hard/emission-maps/gouraud-blinn-nospot",
    "hard/glass-behind/default",
    "hard/halos-8/default",
    "hard/zero-normals/phong-blinn-direct3d",
    "hard/grazing/phong-phong-nospot",
    "hard/singular-scale/phong-blinn-nospot",
    // The glass against the sky: the one view where the sky drawn after the glass shows.
    "hard/sky-behind-glass/default",
];

/// Options of a mutants run.
pub struct MutantsOptions<'a> {
    /// Scene files.
    pub scenes: Vec<PathBuf>,
    /// The gate.
    pub thresholds: &'a Thresholds,
    /// Only [`QUICK_CASES`].
    pub quick: bool,
    /// Only these mistakes (all when empty).
    pub only: Vec<Mutant>,
    /// Output folder (index.html, mutants.json, the worst case of each mistake).
    pub out: &'a Path,
    /// Progress: (renders done, renders in all, what now).
    pub progress: &'a mut dyn FnMut(usize, usize, &str),
}

/// What the gate did with one mistake.
#[derive(Clone, Debug, Serialize)]
pub struct MutantResult {
    /// The mistake's name.
    pub name: String,
    /// What it models.
    pub models: String,
    /// The requirement it breaks.
    pub breaks: String,
    /// The region of the effect it breaks (`lit`, `halo`, `glass`).
    pub effect_region: String,
    /// Whether the gate failed at least one case.
    pub caught: bool,
    /// The flagging bound's metric.
    pub metric: Option<String>,
    /// The flagging bound's region.
    pub region: Option<String>,
    /// Whether that region is the effect's own.
    pub region_matches: bool,
    /// The case it fails most severely.
    pub worst_case: Option<String>,
    /// The worst case's most severe failure, as the gate words it.
    pub worst_failure: Option<String>,
    /// The cases it was tried on, and those the gate failed.
    pub cases_run: usize,
    /// Cases the gate failed with this mistake.
    pub cases_caught: Vec<String>,
}

/// The whole run.
#[derive(Clone, Debug, Serialize)]
pub struct MutantsReport {
    /// One entry per mistake tried, in catalogue order.
    pub mutants: Vec<MutantResult>,
    /// Clean cases the gate failed (each a false alarm).
    pub false_alarms: usize,
    /// Those cases and why.
    pub false_alarm_cases: Vec<String>,
    /// Clean cases run.
    pub clean_cases: usize,
    /// Share of mistakes caught.
    pub detection_rate: f64,
    /// Share of caught mistakes whose flagging region is their effect's.
    pub region_rate: f64,
    /// Whether the quick subset ran.
    pub quick: bool,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Mistakes of the catalogue that no case given could show (not tried).
    pub untried: Vec<String>,
}

impl MutantsReport {
    /// Every mistake caught and no false alarm.
    pub fn passed(&self) -> bool {
        self.false_alarms == 0 && self.untried.is_empty() && self.mutants.iter().all(|m| m.caught)
    }
}

/// How far past its bound a failure is, relative to the bound's distance from a perfect value
/// (0 for FLIP and shares of differing pixels, 1 for IoU and shares within tolerance).
fn severity(f: &Failure) -> f64 {
    let higher_is_worse = !(f.metric.contains("within_tolerance") || f.metric.starts_with("halo_iou"));
    if higher_is_worse {
        if f.bound > 0.0 {
            f.value / f.bound
        } else {
            f64::INFINITY
        }
    } else if f.bound < 1.0 {
        (1.0 - f.value) / (1.0 - f.bound)
    } else {
        f64::INFINITY
    }
}

/// Regions from the narrowest (an effect's own pixels) to the widest.
fn specificity(region: &str) -> u32 {
    match region {
        "halos" | "glass" | "lit" | "sky" => 0,
        "interior" => 1,
        _ => 2,
    }
}

/// The frames of a mistake's worst case, kept to be written once the run is done.
struct Worst {
    severity: f64,
    case: String,
    scene: Scene,
    test: Rendered,
    reference_index: usize,
}

/// Why a mutants run stops.
#[derive(Debug, thiserror::Error)]
pub enum MutantsError {
    /// A folder cannot be made.
    #[error("{}: {source}", .dir.display())]
    Dir {
        /// The folder.
        dir: std::path::PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A scene does not load.
    #[error(transparent)]
    Scene(#[from] scene::SceneError),
    /// A case's overrides do not apply.
    #[error(transparent)]
    Overrides(#[from] scene::overrides::OverrideError),
    /// A renderer fails on a case (`what`: the case, with the mistake, and the renderer).
    #[error("{what}: {source}")]
    Render {
        /// E.g. `lighting/phong: reference` or `lighting/phong with M: realtime`.
        what: String,
        /// Why.
        source: crate::report::RenderError,
    },
    /// Two frames cannot be compared.
    #[error(transparent)]
    Compared(#[from] crate::report::ComparedError),
    /// A worst-case frame cannot be written.
    #[error(transparent)]
    Png(#[from] crate::report::PngWriteError),
    /// The report does not serialise.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// A page file (`mutants.json`, `index.html`) cannot be written.
    #[error("{name}: {source}")]
    Page {
        /// The file's name.
        name: &'static str,
        /// Why.
        source: std::io::Error,
    },
}

/// Runs every mistake over the cases of `opts.scenes` (see the module docs).
pub fn run(opts: &mut MutantsOptions, realtime: &mut Realtime, reference: &mut Reference) -> Result<MutantsReport, MutantsError> {
    let start = Instant::now();
    std::fs::create_dir_all(opts.out).map_err(|source| MutantsError::Dir { dir: opts.out.to_path_buf(), source })?;
    // The catalogue's mistakes: its variants are correct frames, not something to catch.
    let mutants: Vec<Mutant> = if opts.only.is_empty() { Mutant::mistakes().collect() } else { opts.only.clone() };
    // Every case of every scene, its overrides applied.
    let mut cases: Vec<(Case, Scene)> = vec![];
    for p in &opts.scenes {
        let s = scene::load(p)?;
        for case in cases_of(&s) {
            if opts.quick && !QUICK_CASES.contains(&case.id().as_str()) {
                continue;
            }
            let mut cs = s.clone();
            case.overrides(None).apply(&mut cs)?;
            cases.push((case, cs));
        }
    }
    let total: usize = cases.iter().map(|(_, s)| 1 + mutants.iter().filter(|m| m.applies_to(s)).count()).sum();
    let mut done = 0;
    let mut results: Vec<(Vec<(String, Failure)>, usize, Vec<String>)> = vec![(vec![], 0, vec![]); mutants.len()];
    let mut worst: Vec<Option<Worst>> = (0..mutants.len()).map(|_| None).collect();
    let mut references: Vec<(Scene, Rendered)> = vec![];
    let (mut false_alarm_cases, mut clean_cases) = (vec![], 0);
    for (case, s) in &cases {
        let id = case.id();
        let bounds = opts.thresholds.bounds(&case.scene, &id);
        (opts.progress)(done, total, &format!("{id}: reference"));
        let r = reference.render(s, View::Color).map_err(|source| MutantsError::Render { what: format!("{id}: reference"), source })?;
        let gate = |test: &Rendered| -> Result<Vec<Failure>, MutantsError> {
            let c = compare_rendered(s, ("realtime", &test.color, &test.masks), ("reference", &r.color, &r.masks), r.highlights.as_deref(), r.envelope.as_ref(), None)?;
            Ok(check(&bounds, &c.comparison))
        };
        realtime.inject = realtime::Mutants::NONE;
        let clean = realtime.render(s, View::Color).map_err(|source| MutantsError::Render { what: format!("{id}: realtime"), source })?;
        let failures = gate(&clean)?;
        clean_cases += 1;
        done += 1;
        if !failures.is_empty() {
            false_alarm_cases.push(format!("{id}: {}", failures.iter().map(|f| f.message.as_str()).collect::<Vec<_>>().join("; ")));
        }
        let mut keep_reference = false;
        for (k, &m) in mutants.iter().enumerate() {
            if !m.applies_to(s) {
                continue;
            }
            (opts.progress)(done, total, &format!("{id}: {m}"));
            realtime.inject = m.into();
            let test = realtime.render(s, View::Color).map_err(|source| MutantsError::Render { what: format!("{id} with {m}: realtime"), source })?;
            let failures = gate(&test)?;
            done += 1;
            let entry = &mut results[k];
            entry.1 += 1;
            if failures.is_empty() {
                continue;
            }
            entry.2.push(id.clone());
            let sev = failures.iter().map(severity).fold(0.0, f64::max);
            if worst[k].as_ref().is_none_or(|w| sev > w.severity) {
                worst[k] = Some(Worst { severity: sev, case: id.clone(), scene: s.clone(), test, reference_index: references.len() });
                keep_reference = true;
            }
            entry.0.extend(failures.into_iter().map(|f| (id.clone(), f)));
        }
        if keep_reference {
            references.push((s.clone(), r));
        }
    }
    realtime.inject = realtime::Mutants::NONE;
    (opts.progress)(total, total, "writing the page");

    let mut out = vec![];
    let mut untried = vec![];
    for (k, &m) in mutants.iter().enumerate() {
        let (failures, cases_run, cases_caught) = &results[k];
        if *cases_run == 0 {
            untried.push(m.name().to_string());
        }
        // The flagging bound: in the worst case, the narrowest region, then the most severe.
        let w = worst[k].as_ref();
        let flag = failures.iter().filter(|(c, _)| w.is_some_and(|w| *c == w.case)).min_by(|a, b| {
            specificity(&a.1.region).cmp(&specificity(&b.1.region)).then(severity(&b.1).total_cmp(&severity(&a.1)))
        });
        let worst_failure = w.and_then(|w| {
            failures.iter().filter(|(c, _)| *c == w.case).max_by(|a, b| severity(&a.1).total_cmp(&severity(&b.1))).map(|(_, f)| f.message.clone())
        });
        let region = flag.map(|(_, f)| f.region.clone());
        out.push(MutantResult {
            name: m.name().into(),
            models: m.models().into(),
            breaks: m.breaks().into(),
            effect_region: m.effect().region().into(),
            caught: !cases_caught.is_empty(),
            metric: flag.map(|(_, f)| f.metric.clone()),
            region_matches: region.as_deref() == Some(m.effect().region()),
            region,
            worst_case: w.map(|w| w.case.clone()),
            worst_failure,
            cases_run: *cases_run,
            cases_caught: cases_caught.clone(),
        });
    }
    // The worst case of each caught mistake: both frames and the error maps.
    for (k, w) in worst.iter().enumerate() {
        let Some(w) = w else { continue };
        let dir = opts.out.join(mutants[k].name());
        std::fs::create_dir_all(&dir).map_err(|source| MutantsError::Dir { dir: dir.clone(), source })?;
        let (_, r) = &references[w.reference_index];
        save_png(&dir.join("realtime.png"), &w.test.color, true)?;
        save_png(&dir.join("reference.png"), &r.color, true)?;
        compare_rendered(&w.scene, ("realtime", &w.test.color, &w.test.masks), ("reference", &r.color, &r.masks), r.highlights.as_deref(), r.envelope.as_ref(), Some(&dir))?;
    }
    let tried: Vec<&MutantResult> = out.iter().filter(|m| m.cases_run > 0).collect();
    let caught: Vec<&&MutantResult> = tried.iter().filter(|m| m.caught).collect();
    let report = MutantsReport {
        detection_rate: caught.len() as f64 / tried.len().max(1) as f64,
        region_rate: caught.iter().filter(|m| m.region_matches).count() as f64 / caught.len().max(1) as f64,
        false_alarms: false_alarm_cases.len(),
        false_alarm_cases,
        clean_cases,
        quick: opts.quick,
        seconds: start.elapsed().as_secs_f64(),
        untried,
        mutants: out,
    };
    let json = serde_json::to_string_pretty(&report)?;
    std::fs::write(opts.out.join("mutants.json"), json).map_err(|source| MutantsError::Page { name: "mutants.json", source })?;
    std::fs::write(opts.out.join("index.html"), page(&report)).map_err(|source| MutantsError::Page { name: "index.html", source })?;
    Ok(report)
}

/// The page: the rates, then one row per mistake with its verdict and its worst case's frames.
pub fn page(r: &MutantsReport) -> String {
    let caught = r.mutants.iter().filter(|m| m.caught).count();
    let mut h = String::from(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>Verity mutants</title><style>\
         body{font:14px system-ui,sans-serif;margin:1.5em}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 6px;vertical-align:top}\
         .no{background:#fdd}.ok{background:#dfd}img{width:160px;image-rendering:pixelated}</style></head><body>",
    );
    h += &format!(
        "<h1>Does the gate catch real bugs?</h1><p>{caught} of {} mistakes caught ({:.0} %), {:.0} % of them through their effect's own region; \
         {} false alarms in {} clean cases{}; {:.0} s.</p>",
        r.mutants.len(),
        100.0 * r.detection_rate,
        100.0 * r.region_rate,
        r.false_alarms,
        r.clean_cases,
        if r.quick { " (quick subset)" } else { "" },
        r.seconds
    );
    for c in &r.false_alarm_cases {
        h += &format!("<p class=\"no\">false alarm: {}</p>", esc(c));
    }
    h += "<table><tr><th>mistake</th><th>breaks</th><th>caught</th><th>by</th><th>worst case</th><th>realtime</th><th>reference</th><th>FLIP</th></tr>";
    for m in &r.mutants {
        let by = match (&m.metric, &m.region) {
            (Some(metric), Some(region)) => format!("{} ({region}{})", esc(metric), if m.region_matches { "" } else { ", not its effect's region" }),
            _ => "—".into(),
        };
        let imgs = if m.worst_case.is_some() {
            ["realtime.png", "reference.png", "flip.png"].map(|f| format!("<td><a href=\"{0}/{f}\"><img src=\"{0}/{f}\" alt=\"{f}\"></a></td>", esc(&m.name))).concat()
        } else {
            "<td></td><td></td><td></td>".into()
        };
        h += &format!(
            "<tr class=\"{}\"><td><b>{}</b><br>{}</td><td>{}</td><td>{} of {} cases</td><td>{by}</td><td>{}<br>{}</td>{imgs}</tr>",
            if m.caught { "ok" } else { "no" },
            esc(&m.name),
            esc(&m.models),
            esc(&m.breaks),
            m.cases_caught.len(),
            m.cases_run,
            esc(m.worst_case.as_deref().unwrap_or("—")),
            esc(m.worst_failure.as_deref().unwrap_or("")),
        );
    }
    h += "</table></body></html>\n";
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    fn failure(metric: &str, region: &str, value: f64, bound: f64) -> Failure {
        Failure { metric: metric.into(), region: region.into(), value, bound, message: String::new() }
    }

    #[test]
    fn severity_is_relative_to_the_bounds_distance_from_perfect() {
        assert_eq!(severity(&failure("flip_mean", "all", 0.01, 0.005)), 2.0);
        // Interior within tolerance 0.99 against 0.999: ten times the allowed share out.
        assert!((severity(&failure("interior_within_tolerance", "interior", 0.99, 0.999)) - 10.0).abs() < 1e-9);
        assert!((severity(&failure("halo_iou[bit 0]", "halos", 0.9, 0.999)) - 100.0).abs() < 1e-6);
        assert_eq!(severity(&failure("differing", "all", 0.1, 0.0)), f64::INFINITY);
    }

    #[test]
    fn narrowest_region_first() {
        assert!(specificity("lit") < specificity("interior") && specificity("interior") < specificity("all"));
        assert_eq!(specificity("halos"), specificity("glass"));
    }

    #[test]
    fn quick_cases_are_cases_of_the_bundled_and_hard_scenes() {
        let mut ids = vec![];
        let mut paths = scene::bundled_scenes();
        paths.extend(std::fs::read_dir(scene::assets_dir().join("scenes/hard")).unwrap().map(|e| e.unwrap().path()));
        for p in paths {
            ids.extend(cases_of(&scene::load(&p).unwrap()).into_iter().map(|c| c.id()));
        }
        for q in QUICK_CASES {
            assert!(ids.iter().any(|i| i == q), "{q} is a case of the report");
        }
    }

    #[test]
    fn page_says_what_was_caught() {
        let r = MutantsReport {
            mutants: vec![MutantResult {
                name: "no-emission".into(),
                models: "m".into(),
                breaks: "E20".into(),
                effect_region: "lit".into(),
                caught: true,
                metric: Some("lit.flip_mean".into()),
                region: Some("lit".into()),
                region_matches: true,
                worst_case: Some("a/b".into()),
                worst_failure: None,
                cases_run: 3,
                cases_caught: vec!["a/b".into()],
            }],
            false_alarms: 0,
            false_alarm_cases: vec![],
            clean_cases: 3,
            detection_rate: 1.0,
            region_rate: 1.0,
            quick: true,
            seconds: 1.0,
            untried: vec![],
        };
        assert!(r.passed());
        let p = page(&r);
        assert!(p.contains("1 of 1 mistakes caught (100 %)") && p.contains("1 of 3 cases") && p.contains("no-emission/flip.png"), "{p}");
    }
}
