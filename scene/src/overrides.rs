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
}

/// Why an override does not apply.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum OverrideError {
    /// Lighting options on a scene without a lighting block.
    #[error("scene {0:?} has no [lighting] block: --shading, --blinn and --spot do not apply")]
    NoLighting(String),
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
        Ok(())
    }
}

/// Parses `WxH` (1..=16384 each).
pub fn parse_size(s: &str) -> Result<[u32; 2], String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("expected WIDTHxHEIGHT, got {s:?}"))?;
    let p = |v: &str| v.trim().parse::<u32>().ok().filter(|v| (1..=16384).contains(v));
    match (p(w), p(h)) {
        (Some(w), Some(h)) => Ok([w, h]),
        _ => Err(format!("expected WIDTHxHEIGHT with each 1..=16384, got {s:?}")),
    }
}

/// Parses a fixed camera `PX,PY,PZ:TX,TY,TZ` (position, then target).
pub fn parse_camera(s: &str) -> Result<([f64; 3], [f64; 3]), String> {
    let err = || format!("expected PX,PY,PZ:TX,TY,TZ (position:target), got {s:?}");
    let (a, b) = s.split_once(':').ok_or_else(err)?;
    let v = |t: &str| -> Option<[f64; 3]> {
        let parts: Vec<f64> = t.split(',').map(|x| x.trim().parse::<f64>()).collect::<Result<_, _>>().ok()?;
        let arr: [f64; 3] = parts.try_into().ok()?;
        arr.iter().all(|x| x.is_finite()).then_some(arr)
    };
    let (p, t) = (v(a).ok_or_else(err)?, v(b).ok_or_else(err)?);
    if p == t {
        return Err(format!("camera position and target are the same point in {s:?}"));
    }
    Ok((p, t))
}

/// Parses `flat`, `gouraud` or `phong`.
pub fn parse_shading(s: &str) -> Result<Shading, String> {
    Shading::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| format!("expected flat, gouraud or phong, got {s:?}"))
}

/// Parses `off`, `opengl` or `direct3d`.
pub fn parse_spot(s: &str) -> Result<SpotModel, String> {
    match s {
        "off" => Ok(SpotModel::Off),
        "opengl" => Ok(SpotModel::OpenGl),
        "direct3d" => Ok(SpotModel::Direct3D),
        _ => Err(format!("expected off, opengl or direct3d, got {s:?}")),
    }
}

/// Fails when two of a command's output files are the same file (`(option, path)` pairs, the
/// option as the user typed it): the second write would replace the first. Paths are compared
/// after resolving their folder (`out/../f.png` and `f.png` are the same file), so a folder
/// that does not exist compares as written.
pub fn distinct_outputs(outputs: &[(&str, &std::path::Path)]) -> Result<(), String> {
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
                return Err(format!("{b} and {a} both name {}: each output needs its own file", pa.display()));
            }
        }
    }
    Ok(())
}

/// The output check of both render commands, before anything is rendered: no two outputs name
/// one file ([`distinct_outputs`]), and each can be written ([`check_writable`]). `outputs` are
/// `(option, what it is, path)`, e.g. `("--out", "frame", "f.png")`.
pub fn check_outputs(outputs: &[(&str, &str, &std::path::Path)]) -> Result<(), String> {
    let named: Vec<(&str, &std::path::Path)> = outputs.iter().map(|&(option, _, p)| (option, p)).collect();
    distinct_outputs(&named)?;
    outputs.iter().try_for_each(|&(_, what, p)| check_writable(p, what))
}

/// Fails unless `path` (the `what`, e.g. "frame") can be written, without clobbering it or
/// leaving a file behind: an existing file is opened for writing (not truncated); a new one is
/// created and removed again. The message is `cannot write the {what} {path}: {why}`.
pub fn check_writable(path: &std::path::Path, what: &str) -> Result<(), String> {
    let fail = |why: String| Err(format!("cannot write the {what} {}: {why}", path.display()));
    if path.is_dir() {
        return fail("it is a directory".into());
    }
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    if !parent.is_dir() {
        return fail(format!("no such directory {}", parent.display()));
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
        Err(e) => fail(e.to_string()),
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
        let e = check_outputs(&[("--out", "frame", std::path::Path::new("/nonexistent-dir/f.png"))]).unwrap_err();
        assert_eq!(e, "cannot write the frame /nonexistent-dir/f.png: no such directory /nonexistent-dir");
        let e = check_outputs(&[("--masks", "mask image", &dir)]).unwrap_err();
        assert!(e.starts_with("cannot write the mask image ") && e.ends_with("it is a directory"), "{e}");
        let e = check_outputs(&[("--out", "frame", &f), ("--masks", "mask image", &dir.join(".").join("f.png"))]).unwrap_err();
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
        let e = distinct_outputs(&[("--out", &f), ("--exr", &dir.join("x.exr")), ("--masks", &same)]).unwrap_err();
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
