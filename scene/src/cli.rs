//! The render options `realtime render` and `reference render` share, as one `clap::Args`
//! group that both binaries flatten (`#[command(flatten)]`), so the two take the same names,
//! values and help where they overlap and a user can swap one word between them.

use std::path::{Path, PathBuf};

use crate::overrides::{parse_camera, parse_shading, parse_size, parse_spot, Overrides};
use crate::{Shading, SpotModel, View};

/// Lets the process end quietly, as command-line tools do, when what it prints goes to a pipe
/// closed early (`compare explain … | head`): SIGPIPE's default action, which Rust's runtime
/// replaces by ignoring the signal (so that `println!` then panics on the write's error). Call
/// it first in `main`.
pub fn exit_quietly_on_closed_pipe() {
    #[cfg(unix)]
    // SAFETY: sets one signal's disposition to its default, before any other thread runs.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// The options both render commands take besides the scene and `--out`.
#[derive(Clone, Debug, clap::Args)]
pub struct RenderOptions {
    /// Also write the HDR colour (before clamping) as f32 RGBA OpenEXR (the realtime renderer
    /// draws it into an Rgba16Float target).
    #[arg(long, value_name = "FRAME.exr")]
    pub exr: Option<PathBuf>,
    /// Also write the mask target as RGBA8 PNG (R object+1, G halo bit+1, B glass object+1).
    #[arg(long, value_name = "MASKS.png")]
    pub masks: Option<PathBuf>,
    /// The mode, size and camera of the frame.
    #[command(flatten)]
    pub mode: ModeOptions,
    /// Show a debug view instead of the colour (color, stencil, depth, normals, ids, emission,
    /// ambient, diffuse, specular, spot1..spot3; see docs/debug-views.md). Single-sample.
    #[arg(long, value_parser = View::parse, default_value = "color", value_name = "NAME")]
    pub view: View,
}

/// What a frame is drawn in: the scene's overrides (shading, highlights, spot model, size,
/// camera), taken by both render commands and by `compare explain` (a frame's mode).
#[derive(Clone, Debug, clap::Args)]
pub struct ModeOptions {
    /// Shading model of lit objects.
    #[arg(long, value_parser = parse_shading, value_name = "flat|gouraud|phong")]
    pub shading: Option<Shading>,
    /// Blinn highlights instead of Phong.
    #[arg(long, conflicts_with = "phong_highlights")]
    pub blinn: bool,
    /// Phong highlights (overrides the scene's `blinn = true`).
    #[arg(long)]
    pub phong_highlights: bool,
    /// Spot model.
    #[arg(long, value_parser = parse_spot, value_name = "off|opengl|direct3d")]
    pub spot: Option<SpotModel>,
    /// Frame size.
    #[arg(long, value_parser = parse_size, value_name = "WxH")]
    pub size: Option<[u32; 2]>,
    /// A fixed camera: position and target.
    #[arg(long, value_parser = parse_camera, value_name = "PX,PY,PZ:TX,TY,TZ", allow_hyphen_values = true)]
    pub camera: Option<([f64; 3], [f64; 3])>,
    /// Set a number of the scene or of the annex's formulas to another value (repeatable):
    /// `spot.opening=19`, `material.shininess=80`, `d3d.exponent-base=1.1`, `camera.yaw=25`,
    /// … (`scene::params`; docs/explain.md lists them).
    #[arg(long = "set", value_parser = crate::params::Param::parse_setting, value_name = "NAME=VALUE")]
    pub set: Vec<(crate::params::Param, f64)>,
}

impl ModeOptions {
    /// What these options change in a loaded scene.
    pub fn overrides(&self) -> Overrides {
        Overrides {
            shading: self.shading,
            blinn: if self.blinn { Some(true) } else { self.phong_highlights.then_some(false) },
            spot: self.spot,
            size: self.size,
            camera: self.camera,
            set: self.set.clone(),
        }
    }
}

impl RenderOptions {
    /// What these options change in a loaded scene.
    pub fn overrides(&self) -> Overrides {
        self.mode.overrides()
    }

    /// `(option, what it is, path)` of `--out` (when given) and of this group's outputs, for
    /// [`crate::overrides::check_outputs`]; a binary appends its own.
    pub fn outputs<'a>(&'a self, out: Option<&'a Path>) -> Vec<(&'static str, &'static str, &'a Path)> {
        [("--out", "frame", out), ("--exr", "EXR frame", self.exr.as_deref()), ("--masks", "mask image", self.masks.as_deref())]
            .into_iter()
            .filter_map(|(option, what, p)| p.map(|p| (option, what, p)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        options: RenderOptions,
    }

    #[test]
    fn overrides_and_outputs() {
        let cli = Cli::try_parse_from(["x", "--phong-highlights", "--size", "4x2", "--masks", "m.png", "--camera", "-1,0,0:0,0,0"]).unwrap();
        let o = cli.options.overrides();
        assert_eq!((o.blinn, o.size, o.camera), (Some(false), Some([4, 2]), Some(([-1.0, 0.0, 0.0], [0.0; 3]))));
        let outputs: Vec<_> = cli.options.outputs(Some(Path::new("f.png"))).into_iter().map(|(o, _, _)| o).collect();
        assert_eq!(outputs, ["--out", "--masks"]);
        assert!(Cli::try_parse_from(["x", "--blinn", "--phong-highlights"]).is_err());
        assert_eq!(Cli::try_parse_from(["x", "--blinn"]).unwrap().options.overrides().blinn, Some(true));
        assert_eq!(Cli::try_parse_from(["x"]).unwrap().options.overrides(), Overrides::default());
    }
}
