//! Command-line overrides shared by `realtime render` and `reference render`, so a user can swap
//! one word between the two and get the same frame.

use crate::camera::CameraRig;
use crate::lighting::Shading;
use crate::model::Scene;
use crate::shading::SpotModel;

/// What a render command may change in a loaded scene.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    /// Shading model.
    pub shading: Option<Shading>,
    /// Blinn (true) or Phong (false) highlights.
    pub blinn: Option<bool>,
    /// Spot model.
    pub spot: Option<SpotModel>,
    /// Render size.
    pub size: Option<[u32; 2]>,
    /// A fixed camera `(position, target)`.
    pub camera: Option<([f64; 3], [f64; 3])>,
    /// Numbers of the scene or of the annex's formulas set to other values (`--set NAME=VALUE`,
    /// `crate::params`), applied after the rest, in order.
    pub set: Vec<(crate::params::Param, f64)>,
}

/// Why an override does not apply.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum OverrideError {
    /// Lighting options on a scene without a lighting block.
    #[error("scene {0:?} has no [lighting] block: --shading, --blinn and --spot do not apply")]
    NoLighting(String),
    /// A `--set` that does not apply.
    #[error("--set: {0}")]
    Set(#[from] crate::params::ParamError),
}

impl Overrides {
    /// Applies the overrides to `scene`.
    pub fn apply(&self, scene: &mut Scene) -> Result<(), OverrideError> {
        if self.shading.is_some() || self.blinn.is_some() || self.spot.is_some() {
            let Some(l) = scene.lighting.as_mut() else {
                return Err(OverrideError::NoLighting(scene.name.clone()));
            };
            if let Some(s) = self.shading {
                l.shading = s;
            }
            if let Some(b) = self.blinn {
                l.blinn = b;
            }
            if let Some(s) = self.spot {
                l.spot = s;
                // `--spot off` unchecks spotlights and leaves the Direct3D box as it was.
                if s != SpotModel::Off {
                    l.direct3d = s == SpotModel::Direct3D;
                }
            }
        }
        if let Some(s) = self.size {
            scene.size = s;
        }
        if let Some((position, target)) = self.camera {
            scene.camera.rig = CameraRig::Fixed { position, target };
            scene.sync_player();
        }
        crate::params::apply(&self.set, scene)?;
        Ok(())
    }
}

/// Why a command-line value does not parse (each variant holds the value as typed). These are
/// clap value parsers: clap prints the message after the option.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum ParseError {
    /// A size without the `x`.
    #[error("expected WIDTHxHEIGHT, got {0:?}")]
    SizeShape(String),
    /// A size with a side that is not a whole number in 1..=16384.
    #[error("expected WIDTHxHEIGHT with each 1..=16384, got {0:?}")]
    SizeRange(String),
    /// A camera that is not two finite points.
    #[error("expected PX,PY,PZ:TX,TY,TZ (position:target), got {0:?}")]
    Camera(String),
    /// A camera looking at its own position.
    #[error("camera position and target are the same point in {0:?}")]
    CameraSamePoint(String),
    /// An unknown shading model.
    #[error("expected flat, gouraud or phong, got {0:?}")]
    Shading(String),
    /// An unknown spot model.
    #[error("expected off, opengl or direct3d, got {0:?}")]
    Spot(String),
}

/// Why a command's outputs cannot be written ([`check_outputs`]).
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Two options name one file (`first` was given before `second`).
    #[error("{first} and {second} both name {}: each output needs its own file", path.display())]
    SameFile {
        /// The option given first.
        first: String,
        /// The option given second.
        second: String,
        /// The file both name (as the second gave it).
        path: std::path::PathBuf,
    },
    /// The `what` (e.g. "frame") at `path` cannot be written.
    #[error("cannot write the {what} {}: {why}", path.display())]
    NotWritable {
        /// What the file is, e.g. "frame".
        what: String,
        /// The file.
        path: std::path::PathBuf,
        /// Why it cannot be written.
        why: WriteBlock,
    },
}

/// What keeps an output file from being written.
#[derive(Debug, thiserror::Error)]
pub enum WriteBlock {
    /// The path is a directory.
    #[error("it is a directory")]
    IsDirectory,
    /// The folder it would go in does not exist.
    #[error("no such directory {}", .0.display())]
    NoSuchDirectory(std::path::PathBuf),
    /// Opening or creating it failed.
    #[error("{0}")]
    Io(#[from] std::io::Error),
}

/// Parses `WxH` (1..=16384 each).
pub fn parse_size(s: &str) -> Result<[u32; 2], ParseError> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| ParseError::SizeShape(s.to_string()))?;
    let p = |v: &str| v.trim().parse::<u32>().ok().filter(|v| (1..=16384).contains(v));
    match (p(w), p(h)) {
        (Some(w), Some(h)) => Ok([w, h]),
        _ => Err(ParseError::SizeRange(s.to_string())),
    }
}

/// Parses a fixed camera `PX,PY,PZ:TX,TY,TZ` (position, then target).
pub fn parse_camera(s: &str) -> Result<([f64; 3], [f64; 3]), ParseError> {
    let err = || ParseError::Camera(s.to_string());
    let (a, b) = s.split_once(':').ok_or_else(err)?;
    let v = |t: &str| -> Option<[f64; 3]> {
        let parts: Vec<f64> = t.split(',').map(|x| x.trim().parse::<f64>()).collect::<Result<_, _>>().ok()?;
        let arr: [f64; 3] = parts.try_into().ok()?;
        arr.iter().all(|x| x.is_finite()).then_some(arr)
    };
    let (p, t) = (v(a).ok_or_else(err)?, v(b).ok_or_else(err)?);
    if p == t {
        return Err(ParseError::CameraSamePoint(s.to_string()));
    }
    Ok((p, t))
}

/// Parses `flat`, `gouraud` or `phong`.
pub fn parse_shading(s: &str) -> Result<Shading, ParseError> {
    Shading::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| ParseError::Shading(s.to_string()))
}

/// Parses `off`, `opengl` or `direct3d`.
pub fn parse_spot(s: &str) -> Result<SpotModel, ParseError> {
    SpotModel::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| ParseError::Spot(s.to_string()))
}

/// Fails when two of a command's output files are the same file (`(option, path)` pairs, the
/// option as the user typed it): the second write would replace the first. Paths are compared
/// after resolving their folder (`out/../f.png` and `f.png` are the same file), so a folder
/// that does not exist compares as written.
pub fn distinct_outputs(outputs: &[(&str, &std::path::Path)]) -> Result<(), OutputError> {
    let resolved = |p: &std::path::Path| {
        let parent = p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
        match (parent.canonicalize(), p.file_name()) {
            (Ok(dir), Some(name)) => dir.join(name),
            _ => p.to_path_buf(),
        }
    };
    for (i, (a, pa)) in outputs.iter().enumerate() {
        for (b, pb) in &outputs[..i] {
            if resolved(pa) == resolved(pb) {
                return Err(OutputError::SameFile { first: b.to_string(), second: a.to_string(), path: pa.to_path_buf() });
            }
        }
    }
    Ok(())
}

/// The output check of both render commands, before anything is rendered: no two outputs name
/// one file ([`distinct_outputs`]), and each can be written ([`check_writable`]). `outputs` are
/// `(option, what it is, path)`, e.g. `("--out", "frame", "f.png")`.
pub fn check_outputs(outputs: &[(&str, &str, &std::path::Path)]) -> Result<(), OutputError> {
    let named: Vec<(&str, &std::path::Path)> = outputs.iter().map(|&(option, _, p)| (option, p)).collect();
    distinct_outputs(&named)?;
    outputs.iter().try_for_each(|&(_, what, p)| check_writable(p, what))
}

/// Fails unless `path` (the `what`, e.g. "frame") can be written, without clobbering it or
/// leaving a file behind: an existing file is opened for writing (not truncated); a new one is
/// created and removed again. The message is `cannot write the {what} {path}: {why}`.
pub fn check_writable(path: &std::path::Path, what: &str) -> Result<(), OutputError> {
    let fail = |why: WriteBlock| Err(OutputError::NotWritable { what: what.to_string(), path: path.to_path_buf(), why });
    if path.is_dir() {
        return fail(WriteBlock::IsDirectory);
    }
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    if !parent.is_dir() {
        return fail(WriteBlock::NoSuchDirectory(parent.to_path_buf()));
    }
    let mut open = std::fs::OpenOptions::new();
    open.write(true);
    let existed = path.exists();
    if !existed {
        open.create_new(true);
    }
    match open.open(path) {
        Ok(_) if !existed => {
            let _ = std::fs::remove_file(path);
            Ok(())
        }
        Ok(_) => Ok(()),
        Err(e) => fail(e.into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_outputs_names_the_output_and_leaves_nothing_behind() {
        let dir = std::env::temp_dir().join(format!("scene-check-outputs-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("f.png");
        check_outputs(&[("--out", "frame", &f)]).unwrap();
        assert!(!f.exists(), "the check creates nothing");
        std::fs::write(&f, b"keep").unwrap();
        check_outputs(&[("--out", "frame", &f)]).unwrap();
        assert_eq!(std::fs::read(&f).unwrap(), b"keep", "an existing file is not truncated");
        let e = check_outputs(&[("--out", "frame", std::path::Path::new("/nonexistent-dir/f.png"))]).unwrap_err().to_string();
        assert_eq!(e, "cannot write the frame /nonexistent-dir/f.png: no such directory /nonexistent-dir");
        let e = check_outputs(&[("--masks", "mask image", &dir)]).unwrap_err().to_string();
        assert!(e.starts_with("cannot write the mask image ") && e.ends_with("it is a directory"), "{e}");
        let e = check_outputs(&[("--out", "frame", &f), ("--masks", "mask image", &dir.join(".").join("f.png"))]).unwrap_err().to_string();
        assert!(e.contains("--out and --masks both name"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn distinct_outputs_refuses_one_file_named_twice() {
        use std::path::Path;
        let dir = std::env::temp_dir();
        let f = dir.join("verity-distinct-f.png");
        let same = dir.join(".").join("verity-distinct-f.png");
        assert!(distinct_outputs(&[("--out", &f), ("--masks", &dir.join("verity-distinct-m.png"))]).is_ok());
        let e = distinct_outputs(&[("--out", &f), ("--exr", &dir.join("x.exr")), ("--masks", &same)]).unwrap_err().to_string();
        assert!(e.contains("--out and --masks") && e.contains("verity-distinct-f.png"), "{e}");
        assert!(distinct_outputs(&[("--out", Path::new("a.png")), ("--masks", Path::new("./a.png"))]).is_err());
        assert!(distinct_outputs(&[("--out", Path::new("a.png"))]).is_ok());
    }

    #[test]
    fn size_parses_and_refuses_garbage() {
        assert_eq!(parse_size("800x600"), Ok([800, 600]));
        for bad in ["800", "0x10", "x", "10x-1", "99999x1"] {
            assert!(parse_size(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn camera_parses_and_refuses_garbage() {
        assert_eq!(parse_camera("0,1,2:3,4,5"), Ok(([0.0, 1.0, 2.0], [3.0, 4.0, 5.0])));
        for bad in ["0,1,2", "0,1:3,4,5", "a,b,c:1,2,3", "1,1,1:1,1,1", "nan,0,0:1,1,1"] {
            assert!(parse_camera(bad).is_err(), "{bad}");
        }
    }
}
