//! A build's folder: which file is which mode, refused with the file's name where it is not a
//! frame of one mode given once.

use std::path::{Path, PathBuf};

use scene::{Shading, SpotModel};

/// The mode a frame was captured in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(tag = "scene", rename_all = "snake_case")]
pub enum Mode {
    /// A frame of the lighting scene in one of its 18 modes.
    Lighting {
        /// The shading model.
        shading: Shading,
        /// Blinn's highlights (true) or Phong's.
        blinn: bool,
        /// The spot model.
        spot: SpotModel,
    },
    /// The frame of the stencil scene.
    Stencil,
}

impl Mode {
    /// Every mode, in the order the grid lists frames: the 18 lighting modes, then the stencil.
    pub fn all() -> Vec<Mode> {
        let mut out = vec![];
        for shading in [Shading::Phong, Shading::Gouraud, Shading::Flat] {
            for blinn in [false, true] {
                for spot in [SpotModel::Off, SpotModel::OpenGl, SpotModel::Direct3D] {
                    out.push(Mode::Lighting { shading, blinn, spot });
                }
            }
        }
        out.push(Mode::Stencil);
        out
    }

    /// Its file stem: `phong-blinn-direct3d`, `stencil`.
    pub fn stem(self) -> String {
        match self {
            Mode::Lighting { shading, blinn, spot } => format!("{}-{}-{}", shading.name(), if blinn { "blinn" } else { "phong" }, spot.name()),
            Mode::Stencil => "stencil".into(),
        }
    }

    /// The mode a file stem names (`None`: none).
    pub fn of_stem(stem: &str) -> Option<Mode> {
        Mode::all().into_iter().find(|m| m.stem() == stem)
    }

    /// The scene overrides that draw this mode (none for the stencil scene).
    pub fn overrides(self) -> scene::Overrides {
        match self {
            Mode::Lighting { shading, blinn, spot } => scene::Overrides { shading: Some(shading), blinn: Some(blinn), spot: Some(spot), ..Default::default() },
            Mode::Stencil => scene::Overrides::default(),
        }
    }

    /// The shading model of a lighting frame.
    pub fn shading(self) -> Option<Shading> {
        match self {
            Mode::Lighting { shading, .. } => Some(shading),
            Mode::Stencil => None,
        }
    }
}

/// One frame of a build.
#[derive(Clone, Debug)]
pub struct FrameFile {
    /// The file.
    pub path: PathBuf,
    /// The mode its name says.
    pub mode: Mode,
}

/// Why a folder is not a build.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// The folder cannot be read.
    #[error("{}: {source}", .dir.display())]
    Read {
        /// The folder.
        dir: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file whose name is no mode.
    #[error("{}: not a frame of a mode: name it <flat|gouraud|phong>-<phong|blinn>-<off|opengl|direct3d>.png (e.g. phong-blinn-direct3d.png) or stencil.png", .0.display())]
    Misnamed(PathBuf),
    /// One mode in two files.
    #[error("{} and {} are both the {mode} frame: keep one", .first.display(), .second.display())]
    Twice {
        /// The mode.
        mode: String,
        /// The first file.
        first: PathBuf,
        /// The second.
        second: PathBuf,
    },
    /// No frame at all.
    #[error("{}: no frame (expected files such as phong-phong-off.png or stencil.png)", .0.display())]
    Empty(PathBuf),
}

/// The frames of the build in `dir`, in [`Mode::all`]'s order: every file a PNG or EXR named by
/// its mode (`stencil*.png` for the stencil scene's frame); hidden files are skipped, anything
/// else is refused by name.
pub fn read_build(dir: &Path) -> Result<Vec<FrameFile>, BuildError> {
    let read = |source| BuildError::Read { dir: dir.to_path_buf(), source };
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir).map_err(read)?.map(|e| e.map(|e| e.path())).collect::<Result<_, _>>().map_err(read)?;
    files.sort();
    let mut out: Vec<FrameFile> = vec![];
    for path in files {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if name.starts_with('.') {
            continue;
        }
        let (stem, ext) = name.rsplit_once('.').unwrap_or((name, ""));
        let ext = ext.to_ascii_lowercase();
        let mode = if path.is_file() && (ext == "png" || ext == "exr") {
            if stem.starts_with("stencil") {
                Some(Mode::Stencil)
            } else {
                Mode::of_stem(stem)
            }
        } else {
            None
        };
        let Some(mode) = mode else { return Err(BuildError::Misnamed(path)) };
        if let Some(f) = out.iter().find(|f| f.mode == mode) {
            return Err(BuildError::Twice { mode: mode.stem(), first: f.path.clone(), second: path });
        }
        out.push(FrameFile { path, mode });
    }
    if out.is_empty() {
        return Err(BuildError::Empty(dir.to_path_buf()));
    }
    let order = Mode::all();
    out.sort_by_key(|f| order.iter().position(|m| *m == f.mode));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(name: &str, files: &[&str]) -> PathBuf {
        let d = std::env::temp_dir().join(format!("verity-grade-build-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        for f in files {
            std::fs::write(d.join(f), b"").unwrap();
        }
        d
    }

    #[test]
    fn eighteen_lighting_modes_and_the_stencil_round_trip_their_names() {
        let all = Mode::all();
        assert_eq!(all.len(), 19);
        for m in &all {
            assert_eq!(Mode::of_stem(&m.stem()), Some(*m));
        }
        assert_eq!(all[0].stem(), "phong-phong-off");
        assert_eq!(Mode::of_stem("flat-blinn-direct3d"), Some(Mode::Lighting { shading: Shading::Flat, blinn: true, spot: SpotModel::Direct3D }));
        assert_eq!(Mode::of_stem("phong-blinn-d3d"), None);
    }

    #[test]
    fn a_folder_reads_in_grid_order_and_refuses_what_is_not_a_frame() {
        let d = folder("ok", &["stencil-view.png", "gouraud-phong-opengl.png", "phong-phong-off.png", ".hidden"]);
        let b = read_build(&d).unwrap();
        let stems: Vec<String> = b.iter().map(|f| f.mode.stem()).collect();
        assert_eq!(stems, ["phong-phong-off", "gouraud-phong-opengl", "stencil"]);
        let d = folder("misnamed", &["phong-phong-off.png", "notes.txt"]);
        let e = read_build(&d).unwrap_err().to_string();
        assert!(e.contains("notes.txt") && e.contains("not a frame of a mode"), "{e}");
        let d = folder("twice", &["phong-phong-off.png", "phong-phong-off.exr"]);
        let e = read_build(&d).unwrap_err().to_string();
        assert!(e.contains("both the phong-phong-off frame"), "{e}");
        let d = folder("empty", &[]);
        assert!(matches!(read_build(&d), Err(BuildError::Empty(_))));
        assert!(matches!(read_build(&d.join("nope")), Err(BuildError::Read { .. })));
        for name in ["ok", "misnamed", "twice", "empty"] {
            let _ = std::fs::remove_dir_all(d.with_file_name(format!("verity-grade-build-{name}-{}", std::process::id())));
        }
    }
}
