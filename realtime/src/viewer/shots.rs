//! What a frame writes once it is presented: the saved frame ("Save frame": its PNG and the
//! scene file that renders it again), the frame shot and the screenshot, from the readbacks the
//! frame recorded, and why one is not written.

use std::path::{Path, PathBuf};

use super::target::Pending;

/// The readbacks a frame recorded, written once it is presented.
pub(super) struct Shots {
    /// "Save frame": the PNG's path, the frame's readback, the scene that renders it.
    pub(super) saved: Option<(PathBuf, Pending, scene::Scene)>,
    /// `screenshot-frame`: the frame as shown, without the panel.
    pub(super) frameshot: Option<(PathBuf, Pending)>,
    /// `--screenshot` / `screenshot`: the window's contents, panel included.
    pub(super) screenshot: Option<(PathBuf, Pending)>,
}

/// Why a saved frame, frame shot or screenshot is not written.
#[derive(Debug, thiserror::Error)]
pub(super) enum SaveError {
    #[error("cannot make {}: {source}", .dir.display())]
    MakeDir { dir: PathBuf, source: std::io::Error },
    #[error("cannot write {}: {source}", .path.display())]
    Png { path: PathBuf, source: crate::output::WriteError },
    #[error("cannot write the scene of {}: {source}", .png.display())]
    SceneText { png: PathBuf, source: scene::file::WriteError },
    #[error("cannot write {}: {source}", .path.display())]
    SceneFile { path: PathBuf, source: std::io::Error },
    #[error(transparent)]
    Readback(#[from] super::target::ReadbackError),
}

pub(super) fn write_png(path: &Path, image: &scene::Image) -> Result<(), SaveError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| SaveError::MakeDir { dir: dir.to_path_buf(), source })?;
    }
    crate::output::write_color_png(path, image).map_err(|source| SaveError::Png { path: path.to_path_buf(), source })
}

/// Writes the frame as `png` and the scene that renders it as the `.toml` beside it.
pub(super) fn save_frame(png: &Path, pending: Pending, scene: &scene::Scene, device: &wgpu::Device) -> Result<PathBuf, SaveError> {
    let image = pending.finish(device)?;
    let toml_path = png.with_extension("toml");
    let text = scene::file::to_toml(scene).map_err(|source| SaveError::SceneText { png: png.to_path_buf(), source })?;
    write_png(png, &image)?;
    std::fs::write(&toml_path, text).map_err(|source| SaveError::SceneFile { path: toml_path.clone(), source })?;
    Ok(toml_path)
}
