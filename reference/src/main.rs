//! `reference`: renders a scene file with the Embree reference.
//!
//! ```text
//! reference render SCENE --out FRAME.png [--exr FRAME.exr] [--layers LAYERS.exr]
//!     [--masks MASKS.png] [--shading flat|gouraud|phong] [--blinn | --phong-highlights]
//!     [--spot off|opengl|direct3d]
//!     [--spp N | --msaa 4] [--precision f32|f64] [--size WxH] [--camera PX,PY,PZ:TX,TY,TZ]
//!     [--view NAME] [--stats STATS.json] [--threads N] [--inject NAME]
//!     [--bound contract|low|high]
//! ```
//!
//! Option names are the realtime renderer's where they overlap (both flatten
//! `scene::cli::RenderOptions` and check their outputs with `scene::overrides::check_outputs`).
//! Exit codes: 0 on success, 2 on any error (a missing or invalid scene, an output that cannot
//! be written — checked before rendering —, bad options).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{bail, Context};
use clap::{Args, Parser, Subcommand};

use reference::{Outputs, Precision, Settings};
use scene::View;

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
    /// Colour, depth, normal, object id and halo masks, f32 EXR.
    #[arg(long, value_name = "LAYERS.exr")]
    layers: Option<PathBuf>,
    /// The options `realtime render` takes too.
    #[command(flatten)]
    options: scene::cli::RenderOptions,
    /// N for N×N stratified samples per pixel (1..=16).
    #[arg(long, default_value_t = 1, value_name = "N")]
    spp: u32,
    /// 4: the GPU's 4× MSAA pattern (`realtime render --msaa 4`, the original's framebuffer):
    /// visibility at the four standard sample positions, shading once per pixel and primitive
    /// at the pixel centre, the samples averaged. 1: off.
    #[arg(long, default_value_t = 1, value_name = "1|4")]
    msaa: u32,
    /// Precision of the lighting equation.
    #[arg(long, value_parser = Precision::parse, default_value = "f64", value_name = "f32|f64")]
    precision: Precision,
    /// The plan, settings, rays and times as JSON.
    #[arg(long, value_name = "STATS.json")]
    stats: Option<PathBuf>,
    /// Worker threads (default: one per core).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Render the contract with a mistake of the catalogue instead (the names of
    /// `realtime render --inject`, listed by `realtime render --inject list`); repeat it to
    /// make several.
    #[arg(long, value_parser = scene::mutants::Mutant::parse, value_name = "NAME")]
    inject: Vec<scene::mutants::Mutant>,
    /// Draw every mipmapped lookup at one end of what a conformant driver may return (its level
    /// of detail, sub-texel precision and mip chain rounding; docs/frame-contract.md, "The
    /// driver's freedom"): `low` or `high` per colour channel, or the contract's own choice.
    #[arg(long, value_parser = reference::textures::Bound::parse, default_value = "contract", value_name = "contract|low|high")]
    bound: reference::textures::Bound,
}

fn render(args: &RenderArgs) -> anyhow::Result<()> {
    if !(1..=16).contains(&args.spp) {
        bail!("--spp must be 1..=16 (N for N×N samples), got {}", args.spp);
    }
    if args.threads == Some(0) {
        bail!("--threads must be at least 1");
    }
    let mut outputs = args.options.outputs(Some(&args.out));
    outputs.extend([("--layers", "layers EXR", args.layers.as_deref()), ("--stats", "stats file", args.stats.as_deref())].into_iter().filter_map(|(o, w, p)| p.map(|p| (o, w, p))));
    scene::overrides::check_outputs(&outputs).map_err(anyhow::Error::msg)?;

    let mut scene = scene::load(&args.scene)?;
    args.options.overrides().apply(&mut scene)?;

    // Only what is written is computed.
    let outputs = Outputs { hdr: args.options.exr.is_some() || args.layers.is_some(), layers: args.layers.is_some(), masks: args.options.masks.is_some(), specular: false };
    let settings = Settings {
        spp: args.spp,
        msaa: args.msaa,
        precision: args.precision,
        threads: args.threads,
        progress: std::io::stderr().is_terminal(),
        view: args.options.view,
        control: None,
        outputs,
        mistakes: scene::mutants::Mutants::of(&args.inject),
        texture_bound: args.bound,
    };
    let mut frame = reference::render(&scene, &settings)?;

    let write_start = Instant::now();
    frame.write_png(&args.out)?;
    if let Some(p) = &args.options.exr {
        frame.write_exr(p)?;
    }
    if let Some(p) = &args.layers {
        frame.write_layers(p)?;
    }
    if let Some(p) = &args.options.masks {
        frame.write_masks(p)?;
    }
    frame.stats.seconds.write = write_start.elapsed().as_secs_f64();
    if let Some(p) = &args.stats {
        let json = serde_json::to_string_pretty(&frame.stats)?;
        std::fs::write(p, json + "\n").with_context(|| format!("cannot write {}", p.display()))?;
    }
    if args.options.view != View::Color {
        for line in scene::view::legend(args.options.view, &scene) {
            println!("{}: {line}", args.options.view);
        }
    }
    let s = &frame.stats.seconds;
    eprintln!(
        "reference: {} {}x{} spp {}x{}{}: build {:.3} s, render {:.3} s, write {:.3} s -> {}",
        scene.name,
        frame.width(),
        frame.height(),
        args.spp,
        args.spp,
        if args.msaa == 4 { ", 4x MSAA" } else { "" },
        s.build,
        s.render,
        s.write,
        args.out.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    scene::cli::exit_quietly_on_closed_pipe();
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
