//! `compare`: thin binary over the compare library. Exit codes: 0 match (within thresholds),
//! 1 mismatch, 2 error.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

use compare::frame::Frame;
use compare::images::{compare, table, Inputs};
use compare::masks::Masks;
use compare::metrics::DEFAULT_TOLERANCE;

#[derive(Parser)]
#[command(name = "compare", version, about = "Verity's judge: metrics, error maps, the report and the CI gate")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Images { a, b, masks, masks_ref, halos, tolerance, out, json } => images(a, b, masks, masks_ref, halos, tolerance, out, json),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("compare: error: {e:#}");
            ExitCode::from(2)
        }
    }
}
