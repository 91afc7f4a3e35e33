//! `reference`: renders a scene file with the Embree reference.
//!
//! ```text
//! reference render SCENE --out FRAME.png [--exr FRAME.exr] [--layers LAYERS.exr]
//!     [--masks MASKS.png] [--shading flat|gouraud|phong] [--blinn | --phong-highlights]
//!     [--spot off|opengl|direct3d]
//!     [--spp N] [--precision f32|f64] [--size WxH] [--camera PX,PY,PZ:TX,TY,TZ]
//!     [--view NAME] [--stats STATS.json] [--threads N]
//! ```
//!
//! Option names are the realtime renderer's where they overlap (both use
//! `scene::overrides`). Exit codes: 0 on success, 2 on any error (a missing or invalid scene,
//! an output that cannot be written — checked before rendering —, bad options).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{bail, Context};
use clap::{Args, Parser, Subcommand};

use reference::{Outputs, Precision, Settings};
use scene::overrides::{parse_camera, parse_shading, parse_size, parse_spot};
use scene::{Overrides, Shading, SpotModel, View};

#[derive(Parser)]
#[command(name = "reference", version, about = "Verity's Embree reference: the frame contract, per pixel")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render one frame of a scene file.
    Render(RenderArgs),
}

#[derive(Args)]
struct RenderArgs {
    /// The scene file (TOML).
    scene: PathBuf,
    /// Colour frame, RGB8 PNG.
    #[arg(long, value_name = "FRAME.png")]
    out: PathBuf,
    /// HDR colour (before clamping), f32 EXR.
    #[arg(long, value_name = "FRAME.exr")]
    exr: Option<PathBuf>,
    /// Colour, depth, normal, object id and halo masks, f32 EXR.
    #[arg(long, value_name = "LAYERS.exr")]
    layers: Option<PathBuf>,
    /// The mask target (the realtime renderer's layout), RGBA8 PNG.
    #[arg(long, value_name = "MASKS.png")]
    masks: Option<PathBuf>,
    /// Shading model of lit objects.
    #[arg(long, value_parser = parse_shading, value_name = "flat|gouraud|phong")]
    shading: Option<Shading>,
    /// Blinn highlights instead of Phong.
    #[arg(long, conflicts_with = "phong_highlights")]
    blinn: bool,
    /// Phong highlights (overrides the scene's `blinn = true`).
    #[arg(long)]
    phong_highlights: bool,
    /// Spot model.
    #[arg(long, value_parser = parse_spot, value_name = "off|opengl|direct3d")]
    spot: Option<SpotModel>,
    /// N for N×N stratified samples per pixel (1..=16).
    #[arg(long, default_value_t = 1, value_name = "N")]
    spp: u32,
    /// Precision of the lighting equation.
    #[arg(long, value_parser = Precision::parse, default_value = "f64", value_name = "f32|f64")]
    precision: Precision,
    /// Frame size.
    #[arg(long, value_parser = parse_size, value_name = "WxH")]
    size: Option<[u32; 2]>,
    /// A fixed camera: position and target.
    #[arg(long, value_parser = parse_camera, value_name = "PX,PY,PZ:TX,TY,TZ", allow_hyphen_values = true)]
    camera: Option<([f64; 3], [f64; 3])>,
    /// The plan, settings, rays and times as JSON.
    #[arg(long, value_name = "STATS.json")]
    stats: Option<PathBuf>,
    /// Show a debug view instead of the colour (color, stencil, depth, normals, ids, emission,
    /// ambient, diffuse, specular, spot1..spot3; see docs/debug-views.md). Single-sample.
    #[arg(long, value_parser = View::parse, default_value = "color", value_name = "NAME")]
    view: View,
    /// Worker threads (default: one per core).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
}

/// Fails unless `path` can be written, without clobbering it: an existing file is opened for
/// writing (not truncated); a new one is created and removed again.
fn check_writable(path: &Path) -> anyhow::Result<()> {
    if path.is_dir() {
        bail!("cannot write {}: it is a directory", path.display());
    }
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !parent.is_dir() {
        bail!("cannot write {}: no such directory {}", path.display(), parent.display());
    }
    if path.exists() {
        std::fs::OpenOptions::new().write(true).open(path).with_context(|| format!("cannot write {}", path.display()))?;
    } else {
        std::fs::OpenOptions::new().write(true).create_new(true).open(path).with_context(|| format!("cannot write {}", path.display()))?;
        let _ = std::fs::remove_file(path);
    }
    Ok(())
}

fn render(args: &RenderArgs) -> anyhow::Result<()> {
    if !(1..=16).contains(&args.spp) {
        bail!("--spp must be 1..=16 (N for N×N samples), got {}", args.spp);
    }
    if args.threads == Some(0) {
        bail!("--threads must be at least 1");
    }
    let named: Vec<(&str, &Path)> = [("--out", Some(&args.out)), ("--exr", args.exr.as_ref()), ("--layers", args.layers.as_ref()), ("--masks", args.masks.as_ref()), ("--stats", args.stats.as_ref())]
        .into_iter()
        .filter_map(|(o, p)| p.map(|p| (o, p.as_path())))
        .collect();
    scene::overrides::distinct_outputs(&named).map_err(anyhow::Error::msg)?;
    for (_, p) in &named {
        check_writable(p)?;
    }

    let mut scene = scene::load(&args.scene)?;
    let overrides = Overrides {
        shading: args.shading,
        blinn: if args.blinn { Some(true) } else { args.phong_highlights.then_some(false) },
        spot: args.spot,
        size: args.size,
        camera: args.camera,
    };
    overrides.apply(&mut scene)?;

    // Only what is written is computed.
    let outputs = Outputs { hdr: args.exr.is_some() || args.layers.is_some(), layers: args.layers.is_some(), masks: args.masks.is_some() };
    let settings = Settings {
        spp: args.spp,
        precision: args.precision,
        threads: args.threads,
        progress: std::io::stderr().is_terminal(),
        view: args.view,
        control: None,
        outputs,
    };
    let mut frame = reference::render(&scene, &settings)?;

    let write_start = Instant::now();
    frame.write_png(&args.out)?;
    if let Some(p) = &args.exr {
        frame.write_exr(p)?;
    }
    if let Some(p) = &args.layers {
        frame.write_layers(p)?;
    }
    if let Some(p) = &args.masks {
        frame.write_masks(p)?;
    }
    frame.stats.seconds.write = write_start.elapsed().as_secs_f64();
    if let Some(p) = &args.stats {
        let json = serde_json::to_string_pretty(&frame.stats)?;
        std::fs::write(p, json + "\n").with_context(|| format!("cannot write {}", p.display()))?;
    }
    if args.view != View::Color {
        for line in scene::view::legend(args.view, &scene) {
            println!("{}: {line}", args.view);
        }
    }
    let s = &frame.stats.seconds;
    eprintln!(
        "reference: {} {}x{} spp {}x{}: build {:.3} s, render {:.3} s, write {:.3} s -> {}",
        scene.name,
        frame.width(),
        frame.height(),
        args.spp,
        args.spp,
        s.build,
        s.render,
        s.write,
        args.out.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Render(args) => render(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
