//! `realtime`: draw a scene with the wgpu renderer, headless, and write the frame.
//!
//! Exit codes: 0 on success, 2 on any error (bad scene file, unwritable output, no adapter).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use scene::View;

#[derive(Parser)]
#[command(name = "realtime", version, about = "Verity's wgpu renderer: draws a scene per the frame contract, headless or in a window")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene file to a PNG (and optionally an EXR and a mask PNG).
    Render(RenderArgs),
    /// Open the interactive viewer (winit + egui) on the same renderer; see docs/viewer.md.
    View(ViewArgs),
}

#[derive(clap::Args)]
struct ViewArgs {
    /// The scene to start on (default: the bundled lighting scene); T cycles through the
    /// bundled scenes and this one.
    scene: Option<PathBuf>,
    /// Drive the viewer with a script of timed inputs, then exit (format: docs/viewer.md).
    #[arg(long, value_name = "FILE")]
    script: Option<PathBuf>,
    /// On exit, write the last window contents (panel included) as a PNG.
    #[arg(long, value_name = "PATH")]
    screenshot: Option<PathBuf>,
    /// On exit, print the median, minimum and maximum frame time.
    #[arg(long)]
    report_frame_times: bool,
    /// Where "Save frame" writes frame-N.png and frame-N.toml (default: the current folder).
    #[arg(long, value_name = "DIR")]
    save_dir: Option<PathBuf>,
    /// Draw every frame with a mistake (or variant) of the catalogue, as `render --inject`
    /// does: a window that stands in for another build of the assignment.
    /// Repeat it (or give names joined by commas) for several at once.
    #[arg(long, value_parser = realtime::Mutant::parse, value_name = "NAME", value_delimiter = ',')]
    inject: Vec<realtime::Mutant>,
}

fn view(args: ViewArgs) -> Result<()> {
    let options = realtime::viewer::Options {
        scene: args.scene,
        script: args.script,
        screenshot: args.screenshot,
        report_frame_times: args.report_frame_times,
        save_dir: args.save_dir,
        inject: scene::mutants::Mutants::of(&args.inject),
    };
    let outcome = realtime::viewer::run(options)?;
    if let Some(report) = outcome.frame_times {
        print!("{report}");
    }
    Ok(())
}

#[derive(clap::Args)]
struct RenderArgs {
    /// The scene file (TOML).
    #[arg(required_unless_present = "inject")]
    scene: Option<PathBuf>,
    /// Colour frame, RGB8 PNG. Required unless only the plan is asked for.
    #[arg(long, value_name = "FRAME.png")]
    out: Option<PathBuf>,
    /// The options `reference render` takes too.
    #[command(flatten)]
    options: scene::cli::RenderOptions,
    /// MSAA samples per pixel (1: none; the renderer draws with 1 or 4). Masks are then drawn
    /// in a second, single-sample frame.
    #[arg(long, value_name = "N", default_value_t = 1)]
    msaa: u32,
    /// Print the frame plan as a table.
    #[arg(long)]
    plan: bool,
    /// Print a JSON record (plan, adapter, timings, outputs) on stdout.
    #[arg(long, visible_alias = "plan-json")]
    json: bool,
    /// Draw the frame with a mistake (or variant) of the catalogue injected (`--inject list`
    /// prints the catalogue; docs/mutants.md describes each). Repeat it, or join names with
    /// commas, for several at once (a build with two to four mistakes).
    #[arg(long, value_name = "NAME|list", value_delimiter = ',')]
    inject: Vec<String>,
}

fn render(args: RenderArgs) -> Result<()> {
    if args.inject.iter().any(|n| n == "list") {
        print!("{}", realtime::Mutant::list());
        return Ok(());
    }
    let inject = scene::mutants::Mutants::of(&args.inject.iter().map(|n| parse_mutant(n)).collect::<Result<Vec<_>>>()?);
    let Some(path) = &args.scene else { bail!("give a scene file to render (or --inject list for the catalogue)") };
    let mut scene = scene::load(path).map_err(anyhow::Error::new)?;
    args.options.overrides().apply(&mut scene)?;
    if args.out.is_none() && !args.plan && !args.json {
        bail!("nothing to do: give --out FRAME.png (or --plan / --json to print the plan)");
    }
    if args.out.is_none() && (args.options.exr.is_some() || args.options.masks.is_some()) {
        bail!("--exr and --masks need --out FRAME.png too");
    }
    let outputs = args.options.outputs(args.out.as_deref());
    scene::overrides::check_outputs(&outputs).map_err(anyhow::Error::msg)?;
    // What a failed render must not leave behind: the outputs that did not exist before it.
    let new: Vec<PathBuf> = outputs.iter().filter(|(_, _, p)| !p.exists()).map(|(_, _, p)| p.to_path_buf()).collect();
    let result = run(&args, &scene, inject);
    if result.is_err() {
        for p in new {
            let _ = std::fs::remove_file(p);
        }
    }
    result
}

/// The mistake called `name`, or an error that lists the catalogue's names.
fn parse_mutant(name: &str) -> Result<realtime::Mutant> {
    realtime::Mutant::by_name(name).ok_or_else(|| {
        let names: Vec<&str> = realtime::Mutant::ALL.iter().map(|m| m.name()).collect();
        anyhow::anyhow!("--inject: no mistake {name:?} in the catalogue; one of: {}", names.join(", "))
    })
}

fn run(args: &RenderArgs, scene: &scene::Scene, inject: scene::mutants::Mutants) -> Result<()> {
    let renderer = realtime::Renderer::new_headless()?;
    let info = renderer.adapter_info().clone();
    renderer.check_samples(args.msaa)?;
    // Also for --plan alone, which draws nothing (a drawn frame is refused by the renderer too).
    if args.options.view != View::Color && args.msaa != 1 {
        bail!("--view {} is single-sample (it shows what each pixel centre sees): drop --msaa {}", args.options.view, args.msaa);
    }
    let (plan, timings) = match &args.out {
        None => (renderer.plan_with(scene, realtime::COLOR_FORMAT, false, args.msaa, args.options.view, inject), None),
        Some(out) => {
            let options =
                realtime::CaptureOptions { hdr: args.options.exr.is_some(), masks: args.options.masks.is_some(), msaa: args.msaa, view: args.options.view, inject };
            let frame = renderer.capture(scene, &options)?;
            realtime::output::write_color_png(out, &frame.color).with_context(|| format!("writing {}", out.display()))?;
            if let (Some(path), Some(hdr)) = (&args.options.exr, &frame.hdr) {
                realtime::output::write_exr(path, scene.size[0], scene.size[1], hdr).with_context(|| format!("writing {}", path.display()))?;
            }
            if let (Some(path), Some(masks)) = (&args.options.masks, &frame.masks) {
                realtime::output::write_rgba_png(path, masks).with_context(|| format!("writing {}", path.display()))?;
            }
            (frame.plan, Some(frame.timings))
        }
    };
    if args.plan {
        print!("{plan}");
    }
    if args.options.view != View::Color && !args.json {
        for line in scene::view::legend(args.options.view, scene) {
            println!("{}: {line}", args.options.view);
        }
    }
    if args.json {
        let record = serde_json::json!({
            "scene": args.scene,
            "inject": inject,
            "adapter": { "name": info.name, "backend": format!("{:?}", info.backend), "driver": info.driver, "driver_info": info.driver_info },
            "outputs": { "color": args.out, "exr": args.options.exr, "masks": args.options.masks },
            "timings": timings,
            "plan": plan,
        });
        println!("{}", serde_json::to_string_pretty(&record)?);
    }
    if !args.plan && !args.json {
        if let (Some(out), Some(t)) = (&args.out, timings) {
            eprintln!(
                "realtime: {} ({}x{}) on {} → {} in {:.1} ms (prepare {:.1}, render {:.1}, readback {:.1})",
                scene.name,
                scene.size[0],
                scene.size[1],
                info.name,
                out.display(),
                t.prepare_ms + t.render_ms + t.readback_ms + t.hdr_ms.unwrap_or(0.0) + t.masks_ms.unwrap_or(0.0),
                t.prepare_ms,
                t.render_ms,
                t.readback_ms
            );
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    scene::cli::exit_quietly_on_closed_pipe();
    // No "XDG_RUNTIME_DIR is invalid" from Mesa's device-select layer on headless runs.
    realtime::quiet_device_select();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => render(args),
        Command::View(args) => view(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("realtime: error: {e:#}");
            ExitCode::from(2)
        }
    }
}
