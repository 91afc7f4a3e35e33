//! `compare`: thin binary over the compare library. Exit codes: 0 match (within thresholds),
//! 1 mismatch, 2 error.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

use compare::measure::frame::Frame;
use compare::measure::images::{compare, table, Inputs};
use compare::measure::masks::Masks;
use compare::measure::metrics::DEFAULT_TOLERANCE;

#[derive(Parser)]
#[command(name = "compare", version, about = "Verity's judge: metrics, error maps, the report, the CI gate and the cost of accuracy")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Compare two frames: metrics and error maps.
    ///
    /// Compare a test frame A with a reference frame B (PNG or EXR, same size and format).
    /// Exit 0 when every pixel is within the tolerance, 1 otherwise, 2 on an error.
    Images {
        /// Test frame (e.g. the realtime renderer's).
        a: PathBuf,
        /// Reference frame.
        b: PathBuf,
        /// Mask frame of A (the renderers' `--masks` output): adds per-halo IoU and regions.
        #[arg(long, requires = "masks_ref")]
        masks: Option<PathBuf>,
        /// Mask frame of B.
        #[arg(long, requires = "masks")]
        masks_ref: Option<PathBuf>,
        /// Number of halos to report (default: the largest halo id found in either mask).
        #[arg(long)]
        halos: Option<u32>,
        /// Per-channel tolerance for the "over" share, as a fraction (default one 8-bit step).
        #[arg(long, default_value_t = DEFAULT_TOLERANCE)]
        tolerance: f64,
        /// Folder for the error maps (flip.png, abs.png, signed.exr).
        #[arg(long, default_value = "compare-maps")]
        out: PathBuf,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Render the scenes with both renderers, compare and gate: the report.
    ///
    /// Render every bundled scene (or those given) in every mode with both renderers, compare,
    /// and write OUT/index.html and OUT/report.json. With --gate: exit 0 when every case holds,
    /// 1 when any fails, 2 on errors.
    Report {
        /// Scene files (default: the bundled scenes and the hard cases).
        scenes: Vec<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "report")]
        out: PathBuf,
        /// Thresholds file to gate on (e.g. compare/thresholds.toml).
        #[arg(long)]
        gate: Option<PathBuf>,
        /// Render size for every case (default: each scene's own).
        #[arg(long, value_parser = scene::overrides::parse_size)]
        size: Option<[u32; 2]>,
        /// Reference samples per pixel: N for N×N.
        #[arg(long, default_value_t = 1)]
        spp: u32,
        /// Only the bundled scenes, not the hard cases.
        #[arg(long)]
        no_hard: bool,
        /// Which cases: all (every mode, and the debug views of the bundled scenes), modes (no
        /// debug views) or views (only the debug views, of every scene given).
        #[arg(long, value_parser = parse_case_set, default_value = "all", value_name = "all|modes|views")]
        cases: compare::report::CaseSet,
        /// Render only shard K of N: every N-th case, from the K-th (1 ≤ K ≤ N); `compare merge`
        /// combines the shards' folders into the whole report.
        #[arg(long, value_name = "K/N")]
        shard: Option<compare::report::Shard>,
        /// Compare against the contract's own level of detail and mip chain alone: no envelope
        /// of what a driver may choose in mipmapped lookups (docs/frame-contract.md, "The
        /// driver's freedom"), as the gate compared before it had one.
        #[arg(long)]
        exact_lod: bool,
    },
    /// Combine the shards of a report into one.
    ///
    /// Combine the output folders of `compare report --shard K/N` (every K of one N) into one
    /// report: OUT/index.html, the case pages and OUT/report.json, as the unsharded run writes
    /// them, and its gate verdict: exit 0 when every case holds, 1 when any fails (gated runs),
    /// 2 on errors or shards that do not make one run.
    Merge {
        /// The shards' output folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output folder (may be one of the shards').
        #[arg(long, default_value = "report")]
        out: PathBuf,
    },
    /// Test the gate: which of the catalogue's mistakes it catches.
    ///
    /// Does the gate catch real bugs? Inject each mistake of the realtime renderer's catalogue
    /// (`realtime render --inject list`) into the gated report's cases, render them against the
    /// clean reference, and record what the gate caught; write OUT/index.html and
    /// OUT/mutants.json. Exit 0 when every mistake is caught and the clean renderer passes,
    /// 1 otherwise, 2 on an error.
    Mutants {
        /// Scene files (default: the bundled scenes and the hard cases).
        scenes: Vec<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "report/mutants")]
        out: PathBuf,
        /// Thresholds file of the gate (default: the project's compare/thresholds.toml, wherever
        /// the command runs from).
        #[arg(long)]
        gate: Option<PathBuf>,
        /// Only the quick subset of cases (a few minutes on 2 cores; the CI run).
        #[arg(long)]
        quick: bool,
        /// Only these mistakes (comma-separated names).
        #[arg(long, value_delimiter = ',', value_name = "NAMES")]
        only: Vec<String>,
        /// Compare against the contract's own level of detail and mip chain alone: no envelope
        /// of what a driver may choose in mipmapped lookups (docs/frame-contract.md, "The
        /// driver's freedom"), as the gate compared before it had one.
        #[arg(long)]
        exact_lod: bool,
    },
    /// Explain a frame: the contract, or which mistakes and numbers draw it.
    ///
    /// What explains FRAME, a frame of SCENE (drawn by the realtime renderer or any other
    /// program — a screenshot of one's own build — at the scene's size and camera)? The
    /// reference renders the contract and each mistake and variant of the catalogue that can
    /// change the scene; a hypothesis explains the frame when the gate (the scene's bounds in
    /// the thresholds file) passes the frame against it. Prints the verdict — conforms (with
    /// the variants it takes), explained by mistakes, or not explained — what each named
    /// entry breaks, and the hypotheses best first (ties folded; combinations of up to five
    /// entries, a beam search, when no single one passes), and the numbers of the scene it fits
    /// beyond the noise floor (a spot opening off by a degree: `spot.opening ≈ 19.0° (18.9–19.1; the scene says 20.0°)`). Exit 0 when
    /// a hypothesis passes (conforms or explained), 1 when none does, 2 on an error (an
    /// unreadable, blank or other-sized frame). See docs/your-build.md and docs/explain.md.
    Explain {
        /// The frame to explain (PNG, RGB or RGBA, or EXR).
        frame: PathBuf,
        /// The scene it shows.
        scene: PathBuf,
        /// The mode, size and camera the frame was drawn with.
        #[command(flatten)]
        mode: scene::cli::ModeOptions,
        /// The frame was drawn with 4× MSAA (as the assignment's program draws): the reference
        /// renders the GPU's 4× pattern, so that edges compare edge for edge. 1: no MSAA.
        #[arg(long, default_value_t = 1, value_parser = parse_msaa, value_name = "1|4")]
        msaa: u32,
        /// A rectangle of the frame to leave out, in pixels from the top-left corner: a UI
        /// panel drawn over the frame (repeatable).
        #[arg(long, value_parser = compare::explain::Rect::parse, value_name = "X,Y,W,H")]
        ignore: Vec<compare::explain::Rect>,
        /// The gate whose bounds decide what explains the frame (default: the bundled
        /// compare/thresholds.toml).
        #[arg(long, value_name = "THRESHOLDS.toml")]
        gate: Option<PathBuf>,
        /// Print JSON instead of the table.
        #[arg(long)]
        json: bool,
        /// Print every ranked row of the table (default: the first ten, and how many more).
        #[arg(long)]
        all: bool,
        /// Also write OUT/index.html (the verdict, the frame, the closest hypothesis's
        /// reference, both FLIP maps, the ranking) and OUT/explain.json.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Do not fit the scene's numbers (the catalogue's hypotheses alone: faster).
        #[arg(long)]
        no_fits: bool,
    },
    /// Grade a build: every requirement judged across all of its frames.
    ///
    /// DIR holds one build's frames, each named by its mode
    /// (`<flat|gouraud|phong>-<phong|blinn>-<off|opengl|direct3d>.png`, `stencil.png`; any subset).
    /// Each frame is explained against its scene, then the evidence adds up: a mistake every frame
    /// that shows it names is the build's (confined to one shading model where the others show
    /// it and are explained without it), and each requirement of the statement's grid (E1–E22,
    /// annex B.1 and B.2) is met, not met (named or not), not shown by these frames, or not
    /// checkable from frames. Prints the grid; exit 0 when no requirement is found not met, 1
    /// otherwise, 2 on an error (a misnamed file, a frame of the wrong size, a blank frame, a
    /// mode given twice: named before anything is rendered).
    Grade {
        /// The build's folder of frames; several: a class of builds, each graded, with one
        /// table of every build's grid.
        #[arg(required_unless_present = "plan")]
        dirs: Vec<PathBuf>,
        /// Print a capture plan instead: the frames that together show every mistake the
        /// catalogue can show in these scenes and tell each from the others, the most telling
        /// first, and how many mistakes each newly shows and newly separates (the 18 lighting
        /// modes with the sphere, the cube and the monkey, the stencil scene, and the layouts).
        #[arg(long)]
        plan: bool,
        /// With --plan: another layout to consider (a scene file, drawn in its own mode;
        /// repeatable). Default: the stencil capture layouts (assets/scenes/capture/) and the hard cases with halos or glass.
        #[arg(long, value_name = "SCENE.toml")]
        layout: Vec<PathBuf>,
        /// The lighting scene its lighting frames show (default: the bundled one).
        #[arg(long, value_name = "SCENE.toml")]
        lighting: Option<PathBuf>,
        /// The stencil scene its stencil frame shows (default: the bundled one).
        #[arg(long, value_name = "SCENE.toml")]
        stencil: Option<PathBuf>,
        /// The frames were drawn with 4× MSAA (the assignment's program): 4. 1: no MSAA.
        #[arg(long, default_value_t = 1, value_parser = parse_msaa, value_name = "1|4")]
        msaa: u32,
        /// A rectangle of every frame to leave out (the panel), in pixels from the top-left
        /// corner (repeatable).
        #[arg(long, value_parser = compare::explain::Rect::parse, value_name = "X,Y,W,H")]
        ignore: Vec<compare::explain::Rect>,
        /// The gate whose bounds decide what explains a frame (default: the bundled
        /// compare/thresholds.toml).
        #[arg(long, value_name = "THRESHOLDS.toml")]
        gate: Option<PathBuf>,
        /// Print the grade as JSON instead of the table.
        #[arg(long)]
        json: bool,
        /// Also write OUT/index.html (the grid with its evidence, then each frame's explain
        /// page) and OUT/grade.json; for several builds, each build's under OUT/<build>/ and
        /// the class table in OUT/index.html and OUT/class.json.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Grade only shard K of N of the builds given: every N-th build, from the K-th;
        /// `compare grade-merge` combines the shards' folders.
        #[arg(long, value_name = "K/N")]
        shard: Option<compare::report::Shard>,
        /// Search every frame in full, its ties and pairs, instead of screening it first against
        /// the contract and the mistakes the build's earlier frames named (slower; the same
        /// verdicts where a screen passes).
        #[arg(long)]
        thorough: bool,
    },
    /// Combine the shards of a class's grades into one.
    ///
    /// Combine the output folders of `compare grade DIRS --shard K/N --out` (every K of one N)
    /// into one: each build's page and the class table of every build's grid. Exit 0 when
    /// every build passes, 1 when any does not, 2 on errors or shards that do not make one
    /// class.
    GradeMerge {
        /// The shards' output folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "grades")]
        out: PathBuf,
    },
    /// Open the viewer with the reference beside it.
    ///
    /// Open the realtime viewer with a "reference" panel: the Embree reference of the current
    /// view rendered in the background, then realtime / reference / FLIP / error shown with R,
    /// the metrics and the pixel under the mouse (see docs/debug-views.md).
    View {
        /// The scene to start on (default: the bundled lighting scene); T cycles.
        scene: Option<PathBuf>,
        /// Drive the viewer with a script (docs/viewer.md), then exit.
        #[arg(long, value_name = "FILE")]
        script: Option<PathBuf>,
        /// On exit, write the last window contents (panel included) as a PNG.
        #[arg(long, value_name = "PATH")]
        screenshot: Option<PathBuf>,
        /// Where "Save frame" writes frame-N.png and frame-N.toml (default: the current folder).
        #[arg(long, value_name = "DIR")]
        save_dir: Option<PathBuf>,
    },
    /// Measure what accuracy costs in time.
    ///
    /// The cost of accuracy: render each scene (default: the bundled ones) under a grid of
    /// settings with both renderers, time them and measure their error against the best
    /// reference; write OUT/index.md, OUT/cost.json and a chart per scene. Exit 0, or 2 when
    /// any scene failed.
    Cost {
        /// Scene files (default: the bundled scenes).
        scenes: Vec<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "report/cost")]
        out: PathBuf,
        /// The small grid (256×256, fewer tessellations and samples, 3 runs) instead of the full
        /// one (800×800, 5 runs).
        #[arg(long)]
        quick: bool,
        /// Timed runs per setting (default: the grid's, 5 full or 3 quick).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        runs: Option<u64>,
    },
}

fn default_scenes(no_hard: bool) -> Result<Vec<PathBuf>> {
    let mut scenes = scene::bundled_scenes();
    if !no_hard {
        let dir = scene::assets_dir().join("scenes/hard");
        let mut hard: Vec<PathBuf> = std::fs::read_dir(&dir)
            .with_context(|| format!("reading {}", dir.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
        hard.sort();
        scenes.extend(hard);
    }
    Ok(scenes)
}

fn parse_msaa(s: &str) -> Result<u32, String> {
    match s {
        "1" => Ok(1),
        "4" => Ok(4),
        _ => Err(format!("expected 1 (no MSAA) or 4 (4× MSAA), got {s:?}")),
    }
}

fn parse_case_set(s: &str) -> Result<compare::report::CaseSet, String> {
    use compare::report::CaseSet;
    match s {
        "all" => Ok(CaseSet::All),
        "modes" => Ok(CaseSet::Modes),
        "views" => Ok(CaseSet::Views),
        _ => Err(format!("expected all, modes or views, got {s:?}")),
    }
}

/// Prints what failed and the verdict of a report's JSON; the exit code.
fn verdict(json: &serde_json::Value, out: &std::path::Path) -> ExitCode {
    let (pass, fail, error) = compare::report::counts_of(json);
    let empty = vec![];
    for c in json["cases"].as_array().unwrap_or(&empty) {
        let id = compare::report::page::case_id(c);
        for f in c["failures"].as_array().unwrap_or(&empty) {
            eprintln!("FAIL {id}: {}", f["message"].as_str().unwrap_or(""));
        }
        if let Some(e) = c["error"].as_str() {
            eprintln!("ERROR {id}: {e}");
        }
    }
    for e in json["scene_errors"].as_array().unwrap_or(&empty) {
        eprintln!("ERROR {}: {}", e[0].as_str().unwrap_or(""), e[1].as_str().unwrap_or(""));
    }
    println!("{pass} passed, {fail} failed, {error} errors in {:.1} s", json["seconds"].as_f64().unwrap_or(0.0));
    println!("report: {}", out.join("index.html").display());
    if error > 0 {
        ExitCode::from(2)
    } else if fail > 0 && json["gated"].as_bool().unwrap_or(false) {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

fn merge(dirs: Vec<PathBuf>, out: PathBuf) -> Result<ExitCode> {
    let json = compare::report::merge(&dirs, &out).map_err(anyhow::Error::msg)?;
    eprintln!("compare merge: {} shards, {} cases", dirs.len(), json["cases"].as_array().map_or(0, |c| c.len()));
    Ok(verdict(&json, &out))
}

#[allow(clippy::too_many_arguments)]
fn report(scenes: Vec<PathBuf>, out: PathBuf, gate: Option<PathBuf>, size: Option<[u32; 2]>, spp: u32, no_hard: bool, cases: compare::report::CaseSet, shard: Option<compare::report::Shard>, exact_lod: bool) -> Result<ExitCode> {
    use compare::report::backends::{Realtime, Reference};
    use compare::report::{run_shard, ReportOptions};
    let thresholds = gate.as_deref().map(compare::report::gate::Thresholds::load).transpose().map_err(anyhow::Error::msg)?;
    let scenes = if scenes.is_empty() { default_scenes(no_hard)? } else { scenes };
    let mut realtime = Realtime::new().map_err(anyhow::Error::msg)?;
    eprintln!("compare: realtime on {}, reference on Embree 4 ({} scene files)", realtime.adapter(), scenes.len());
    let mut reference = Reference { settings: reference::Settings { spp, ..Default::default() }, exact_lod };
    if let Some(s) = shard {
        eprintln!("compare: shard {}/{}: every {}-th case from the {}-th", s.index, s.count, s.count, s.index);
    }
    // On a terminal a bar (cases, elapsed, estimate, the case drawn now); otherwise one line
    // per finished scene.
    let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let bar = indicatif::ProgressBar::new(0);
    if !terminal {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    bar.set_style(indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} cases [{elapsed} / ~{duration}] {msg}").expect("valid template"));
    let start = std::time::Instant::now();
    let (mut scene_now, mut scene_cases, mut scene_start) = (String::new(), 0usize, 0.0f64);
    let mut progress = |done: usize, total: usize, id: &str| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        bar.set_message(id.to_string());
        let scene = if done == total { String::new() } else { id.rsplit_once('/').map_or(id, |(s, _)| s).to_string() };
        if scene != scene_now {
            let t = start.elapsed().as_secs_f64();
            if !scene_now.is_empty() {
                bar.suspend(|| eprintln!("compare: {done}/{total} cases, scene {scene_now} drawn ({scene_cases} cases in {:.1} s)", t - scene_start));
            }
            (scene_now, scene_cases, scene_start) = (scene, 0, t);
        }
        scene_cases += 1;
    };
    let mut opts = ReportOptions { scenes, out: &out, size, thresholds: thresholds.as_ref(), progress: &mut progress, cases };
    let r = run_shard(&mut opts, shard, &mut realtime, &mut reference).map_err(anyhow::Error::msg)?;
    bar.finish_and_clear();
    // Where the time went: each stage summed over the cases (drawing runs on one thread, the
    // comparison, encoding and pages on one worker per core meanwhile, so the sums exceed the
    // wall-clock time when the workers overlap the drawing).
    let mut stages: Vec<(String, f64)> = vec![];
    for c in &r.cases {
        for (k, v) in &c.seconds {
            match stages.iter_mut().find(|(n, _)| n == k) {
                Some(e) => e.1 += v.as_f64().unwrap_or(0.0),
                None => stages.push((k.clone(), v.as_f64().unwrap_or(0.0))),
            }
        }
    }
    let order = |k: &str| ["realtime", "reference", "compare", "encode", "page"].iter().position(|s| *s == k).unwrap_or(usize::MAX);
    stages.sort_by_key(|(k, _)| order(k));
    let parts: Vec<String> = stages.iter().map(|(k, v)| format!("{k} {v:.1} s")).collect();
    eprintln!("compare: {:.1} s wall-clock; summed over the cases: {}", r.seconds, parts.join(", "));
    let json = serde_json::to_value(&r).context("the report as JSON")?;
    Ok(verdict(&json, &out))
}

fn mutants(scenes: Vec<PathBuf>, out: PathBuf, gate: Option<PathBuf>, quick: bool, only: Vec<String>, exact_lod: bool) -> Result<ExitCode> {
    use compare::report::backends::{Realtime, Reference};
    use compare::mutants::{run, MutantsOptions};
    let gate = gate.unwrap_or_else(|| scene::assets_dir().join("../compare/thresholds.toml"));
    let thresholds = compare::report::gate::Thresholds::load(&gate).map_err(anyhow::Error::msg)?;
    let only = only
        .iter()
        .map(|n| realtime::Mutant::by_name(n).ok_or_else(|| anyhow::anyhow!("--only: no mistake {n:?} (see realtime render --inject list)")))
        .collect::<Result<Vec<_>>>()?;
    let scenes = if scenes.is_empty() { default_scenes(false)? } else { scenes };
    let mut realtime = Realtime::new().map_err(anyhow::Error::msg)?;
    eprintln!(
        "compare mutants: {} mistakes, {} cases of {} scene files, realtime on {}",
        if only.is_empty() { realtime::Mutant::mistakes().count() } else { only.len() },
        if quick { "the quick" } else { "every" },
        scenes.len(),
        realtime.adapter()
    );
    let mut reference = Reference { settings: reference::Settings::default(), exact_lod };
    let bar = indicatif::ProgressBar::new(0);
    let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
    if !terminal {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    bar.set_style(indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} renders [{elapsed}] {msg}").expect("valid template"));
    let mut last_case = String::new();
    let mut progress = |done: usize, total: usize, what: &str| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        bar.set_message(what.to_string());
        // Off a terminal: one plain line per case.
        let case = what.split(':').next().unwrap_or(what).to_string();
        if !terminal && case != last_case {
            eprintln!("compare mutants: {done}/{total} renders, {case}");
            last_case = case;
        }
    };
    let mut opts = MutantsOptions { scenes, thresholds: &thresholds, quick, only, out: &out, progress: &mut progress };
    let r = run(&mut opts, &mut realtime, &mut reference).map_err(anyhow::Error::msg)?;
    bar.finish_and_clear();
    for m in &r.mutants {
        match (&m.metric, &m.region) {
            (Some(metric), Some(region)) => println!(
                "caught  {:28} by {metric} ({region}{}) in {} of {} cases; worst {}",
                m.name,
                if m.region_matches { "" } else { ", not its effect's region" },
                m.cases_caught.len(),
                m.cases_run,
                m.worst_case.as_deref().unwrap_or("")
            ),
            _ => println!("MISSED  {:28} in {} cases", m.name, m.cases_run),
        }
    }
    for c in &r.false_alarm_cases {
        println!("FALSE ALARM {c}");
    }
    for u in &r.untried {
        println!("UNTRIED {u}: no case given shows its effect");
    }
    let caught = r.mutants.iter().filter(|m| m.caught).count();
    println!(
        "{caught} of {} mistakes caught ({:.1} %), {:.1} % through their effect's region; {} false alarms in {} clean cases; {:.1} s",
        r.mutants.len(),
        100.0 * r.detection_rate,
        100.0 * r.region_rate,
        r.false_alarms,
        r.clean_cases,
        r.seconds
    );
    println!("mutants: {}", out.join("index.html").display());
    Ok(if r.passed() { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

fn cost(scenes: Vec<PathBuf>, out: PathBuf, quick: bool, runs: Option<u64>) -> Result<ExitCode> {
    use compare::report::cost::{machine, study_scene, write};
    use compare::report::study::Grid;
    let mut grid = if quick { Grid::quick() } else { Grid::full() };
    if let Some(n) = runs {
        grid.runs = n as usize;
    }
    let scenes = if scenes.is_empty() { scene::bundled_scenes() } else { scenes };
    let mut backend = compare::report::backends::CostRenderers::new().map_err(anyhow::Error::msg)?;
    let machine = machine(&backend.adapter());
    eprintln!(
        "compare cost: {} grid ({}x{}, {} runs per setting), {} scene files, on {machine}",
        if quick { "quick" } else { "full" },
        grid.size[0],
        grid.size[1],
        grid.runs,
        scenes.len()
    );
    let bar = indicatif::ProgressBar::new_spinner();
    if !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    bar.set_style(indicatif::ProgressStyle::with_template("{spinner} [{elapsed}] {pos} settings measured, now {msg}").expect("valid template"));
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    let mut studies = vec![];
    let mut errors = 0;
    for path in &scenes {
        let scene = match scene::load(path) {
            Ok(s) => s,
            Err(e) => {
                bar.suspend(|| eprintln!("ERROR {}: {e}", path.display()));
                errors += 1;
                continue;
            }
        };
        let mut progress = |what: &str| {
            bar.inc(1);
            bar.set_message(what.to_string());
        };
        match study_scene(&scene, &grid, &mut backend, &mut progress) {
            Ok(s) => studies.push(s),
            Err(e) => {
                bar.suspend(|| eprintln!("ERROR {}: {e}", path.display()));
                errors += 1;
            }
        }
    }
    bar.finish_and_clear();
    if !studies.is_empty() {
        let index = write(&out, &mut studies, &machine).map_err(anyhow::Error::msg)?;
        for s in &studies {
            let front: Vec<&str> = s.rows.iter().filter(|r| r.pareto).map(|r| r.label.as_str()).collect();
            println!("{}: {} settings, Pareto front: {}", s.scene, s.rows.len(), front.join(", "));
        }
        println!("cost study: {}", index.display());
    }
    Ok(if errors > 0 || studies.is_empty() { ExitCode::from(2) } else { ExitCode::SUCCESS })
}

fn images(a: PathBuf, b: PathBuf, masks: Option<PathBuf>, masks_ref: Option<PathBuf>, halos: Option<u32>, tolerance: f64, out: PathBuf, json: bool) -> Result<ExitCode> {
    anyhow::ensure!(tolerance.is_finite() && tolerance >= 0.0, "--tolerance must be a non-negative number, got {tolerance}");
    let fa = Frame::load(&a)?;
    let fb = Frame::load(&b)?;
    fa.check_comparable(&a.display().to_string(), &fb, &b.display().to_string())?;
    let loaded = match (masks, masks_ref) {
        (Some(ma), Some(mb)) => {
            let (ma, mb) = (Masks::load(&ma).map_err(anyhow::Error::msg)?, Masks::load(&mb).map_err(anyhow::Error::msg)?);
            let found = ma.halo.iter().chain(&mb.halo).copied().max().unwrap_or(0) as u32;
            Some((ma, mb, halos.unwrap_or(found)))
        }
        _ => None,
    };
    let c = compare(&Inputs {
        test: &fa,
        reference: &fb,
        masks: loaded.as_ref().map(|(a, b, n)| (a, b, *n, &[][..])),
        highlights: None,
        sky: false,
        tolerance,
        maps_dir: Some(&out),
    })
    .map_err(anyhow::Error::msg)?;
    if json {
        println!("{}", serde_json::to_string_pretty(&c).context("serialising the comparison")?);
    } else {
        print!("{}", table(&c));
    }
    let all = c.region("all").expect("the all region is always present");
    Ok(if all.metrics.over_tolerance_pixels == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

/// `compare explain`: the table or JSON on stdout, progress on stderr.
#[allow(clippy::too_many_arguments)]
fn explain(frame: &std::path::Path, scene_path: &std::path::Path, overrides: scene::Overrides, msaa: u32, ignore: &[compare::explain::Rect], gate: Option<&std::path::Path>, json: bool, all: bool, out: Option<&std::path::Path>, fits: bool) -> Result<ExitCode> {
    let mut scene = scene::load(scene_path)?;
    overrides.apply(&mut scene)?;
    let thresholds = gate.map(compare::report::gate::Thresholds::load).transpose().map_err(anyhow::Error::msg)?;
    let tty = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let mut progress = |done: usize, total: usize, what: &str| {
        if tty {
            eprint!("\rexplain: {done}/{total} {what:<56}");
        }
    };
    let e = compare::explain::run::explain(&mut compare::explain::ExplainOptions { frame, scene: &scene, thresholds: thresholds.as_ref(), msaa, ignore, out, progress: &mut progress, fits, screen: None, leave_out: &[] })?;
    if tty {
        eprint!("\r{:<76}\r", "");
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&e)?);
    } else {
        print!("{}", e.table_first(if all { usize::MAX } else { compare::explain::TABLE_ROWS }));
        eprintln!("explain: {} hypotheses in {:.2} s", e.hypotheses.len(), e.seconds);
    }
    if let Some(out) = out {
        eprintln!("explain: wrote {}", out.join("index.html").display());
    }
    Ok(if e.explained { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

#[allow(clippy::too_many_arguments)]
fn grade(dirs: &[PathBuf], lighting: Option<PathBuf>, stencil: Option<PathBuf>, msaa: u32, ignore: &[compare::explain::Rect], gate: Option<&std::path::Path>, json: bool, out: Option<&std::path::Path>, shard: Option<compare::report::Shard>, thorough: bool) -> Result<ExitCode> {
    let scenes = scene::assets_dir().join("scenes");
    let lighting = lighting.unwrap_or_else(|| scenes.join("lighting.toml"));
    let stencil = stencil.unwrap_or_else(|| scenes.join("stencil.toml"));
    let thresholds = gate.map(compare::report::gate::Thresholds::load).transpose().map_err(anyhow::Error::msg)?;
    let tty = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let mut progress = |done: usize, total: usize, what: &str| {
        if tty {
            eprint!("\rgrade: {done}/{total} frames, {what:<40}");
        } else if done < total {
            eprintln!("grade: frame {}/{total}: {what}", done + 1);
        }
    };
    let clear = || {
        if tty {
            eprint!("\r{:<76}\r", "");
        }
    };
    if dirs.len() == 1 && shard.is_none() {
        let r = compare::grade::grade(&mut compare::grade::GradeOptions { dir: &dirs[0], lighting: &lighting, stencil: &stencil, msaa, ignore, thresholds: thresholds.as_ref(), out, progress: &mut progress, thorough })?;
        clear();
        if json {
            println!("{}", serde_json::to_string_pretty(&r)?);
        } else {
            print!("{}", r.table());
            eprintln!("grade: {} frames in {:.1} s", r.frames.len(), r.seconds);
        }
        if let Some(out) = out {
            eprintln!("grade: wrote {}", out.join("index.html").display());
        }
        return Ok(if r.grade.passes() { ExitCode::SUCCESS } else { ExitCode::from(1) });
    }
    let opts = compare::grade::GradeOptions { dir: &dirs[0], lighting: &lighting, stencil: &stencil, msaa, ignore, thresholds: thresholds.as_ref(), out: None, progress: &mut |_, _, _| {}, thorough };
    let mut each = |done: usize, total: usize, what: &str| eprintln!("grade: build {}/{total}: {what}", done + 1);
    let (class, reports) = compare::grade::class::grade_class(dirs, shard, &opts, out, &mut each)?;
    clear();
    if json {
        println!("{}", serde_json::to_string_pretty(&serde_json::json!({ "class": class, "builds": reports }))?);
    } else {
        print!("{}", compare::grade::class::table(&class));
    }
    if let Some(out) = out {
        eprintln!("grade: wrote {}", out.join("index.html").display());
    }
    Ok(if class.rows.iter().all(|r| r.passes) { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

fn grade_plan(lighting: Option<PathBuf>, stencil: Option<PathBuf>, layouts: Vec<PathBuf>, json: bool) -> Result<ExitCode> {
    let scenes = scene::assets_dir().join("scenes");
    // The bundled lighting scene and its copies with the other models, or the one given.
    let lightings = match lighting {
        Some(l) => vec![l],
        None => std::iter::once(scenes.join("lighting.toml")).chain(compare::grade::plan::model_layouts()).collect(),
    };
    let stencil = stencil.unwrap_or_else(|| scenes.join("stencil.toml"));
    let layouts = if layouts.is_empty() {
        // The capture layouts of the stencil scene and the hard cases with halos or glass:
        // stencil layouts the bundled one is not.
        let mut hard: Vec<PathBuf> = std::fs::read_dir(scenes.join("hard"))?.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.extension().is_some_and(|x| x == "toml")).collect();
        hard.sort();
        hard.retain(|p| scene::load(p).is_ok_and(|s| {
            let e = scene::Effects::of(&s);
            !e.halos.is_empty() || !e.glass.is_empty()
        }));
        compare::grade::plan::stencil_layouts().into_iter().chain(hard).collect()
    } else {
        layouts
    };
    let mut progress = |done: usize, total: usize, what: &str| eprintln!("grade --plan: {}/{total} {what}", done + 1);
    let p = compare::grade::plan::plan(&lightings, &stencil, &layouts, &mut progress)?;
    if json {
        println!("{}", serde_json::to_string_pretty(&p)?);
    } else {
        print!("{}", p.table());
    }
    Ok(ExitCode::SUCCESS)
}

fn grade_merge(dirs: &[PathBuf], out: &std::path::Path) -> Result<ExitCode> {
    let class = compare::grade::class::merge(dirs, out)?;
    print!("{}", compare::grade::class::table(&class));
    eprintln!("grade-merge: {} shards, {} builds -> {}", dirs.len(), class.rows.len(), out.join("index.html").display());
    Ok(if class.rows.iter().all(|r| r.passes) { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

fn main() -> ExitCode {
    scene::cli::exit_quietly_on_closed_pipe();
    let cli = Cli::parse();
    // No "XDG_RUNTIME_DIR is invalid" from Mesa's device-select layer on headless runs (a
    // window's subcommand has a display, and then this does nothing).
    realtime::quiet_device_select();
    let result = match cli.command {
        Command::Images { a, b, masks, masks_ref, halos, tolerance, out, json } => images(a, b, masks, masks_ref, halos, tolerance, out, json),
        Command::Report { scenes, out, gate, size, spp, no_hard, cases, shard, exact_lod } => report(scenes, out, gate, size, spp, no_hard, cases, shard, exact_lod),
        Command::Merge { dirs, out } => merge(dirs, out),
        Command::View { scene, script, screenshot, save_dir } => {
            let options = realtime::viewer::Options { scene, script, screenshot, report_frame_times: false, save_dir, inject: realtime::Mutants::NONE };
            realtime::viewer::run_with(options, Box::new(compare::view::ReferencePanel::new())).map(|_| ExitCode::SUCCESS).map_err(anyhow::Error::new)
        }
        Command::Cost { scenes, out, quick, runs } => cost(scenes, out, quick, runs),
        Command::Mutants { scenes, out, gate, quick, only, exact_lod } => mutants(scenes, out, gate, quick, only, exact_lod),
        Command::Grade { plan: true, lighting, stencil, layout, json, .. } => grade_plan(lighting, stencil, layout, json),
        Command::Grade { dirs, lighting, stencil, msaa, ignore, gate, json, out, shard, thorough, .. } => grade(&dirs, lighting, stencil, msaa, &ignore, gate.as_deref(), json, out.as_deref(), shard, thorough),
        Command::GradeMerge { dirs, out } => grade_merge(&dirs, &out),
        Command::Explain { frame, scene, mode, msaa, ignore, gate, json, all, out, no_fits } => explain(&frame, &scene, mode.overrides(), msaa, &ignore, gate.as_deref(), json, all, out.as_deref(), !no_fits),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("compare: error: {e:#}");
            ExitCode::from(2)
        }
    }
}
