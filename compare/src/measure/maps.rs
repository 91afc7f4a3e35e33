//! Error maps written beside the metrics: FLIP in magma (PNG), absolute error as a heat map
//! (PNG) and signed error `test − reference` per channel (EXR, readable by tev).

use crate::measure::frame::Frame;
use std::path::Path;

/// The absolute error that maps to the top of the heat map: 16 8-bit steps.
pub const HEAT_FULL_SCALE: f32 = 16.0 / 255.0;

/// Heat ramp black → red → yellow → white for `t` in [0, 1].
fn heat(t: f32) -> [u8; 3] {
    let t = t.clamp(0.0, 1.0) * 3.0;
    let c = |x: f32| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
    [c(t), c(t - 1.0), c(t - 2.0)]
}

/// The heat map of the largest channel error, RGB8; zero error is black, one 8-bit step is
/// visibly red, `HEAT_FULL_SCALE` and above white.
pub fn abs_heat_rgb8(test: &Frame, reference: &Frame) -> Vec<u8> {
    test.rgb
        .iter()
        .zip(&reference.rgb)
        .flat_map(|(a, b)| {
            let e = (0..3).map(|c| (a[c] - b[c]).abs()).fold(0f32, f32::max);
            // A non-zero error never maps to pure black.
            let t = if e > 0.0 { (e / HEAT_FULL_SCALE).max(0.08) } else { 0.0 };
            heat(t)
        })
        .collect()
}

/// A map that cannot be written: `{path}: {why}`.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", .path.display())]
pub struct MapWriteError {
    /// The map's file.
    pub path: std::path::PathBuf,
    /// Why it cannot be written.
    pub source: scene::output::WriteError,
}

/// Writes RGB8 bytes as a PNG ([`scene::output`]).
pub fn write_rgb8_png(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<(), MapWriteError> {
    scene::output::write_rgb8_png(path, width, height, rgb).map_err(|source| MapWriteError { path: path.to_path_buf(), source })
}

/// Writes `test − reference` per channel as an f32 EXR.
pub fn write_signed_exr(path: &Path, test: &Frame, reference: &Frame) -> Result<(), MapWriteError> {
    let diff: Vec<[f32; 3]> = test.rgb.iter().zip(&reference.rgb).map(|(a, b)| [a[0] - b[0], a[1] - b[1], a[2] - b[2]]).collect();
    scene::output::write_rgb_exr(path, test.width, test.height, &diff).map_err(|source| MapWriteError { path: path.to_path_buf(), source })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::frame::Format;

    #[test]
    fn heat_zero_is_black_and_any_error_is_not() {
        let a = Frame { width: 3, height: 1, rgb: vec![[0.5; 3]; 3], format: Format::Png };
        let mut b = a.clone();
        b.rgb[1][0] += 1.0 / 255.0;
        b.rgb[2][2] -= 1.0;
        let h = abs_heat_rgb8(&b, &a);
        assert_eq!(&h[0..3], &[0, 0, 0]);
        assert!(h[3] > 0, "one step shows");
        assert_eq!(&h[6..9], &[255, 255, 255], "full scale is white");
    }

    #[test]
    fn signed_exr_round_trips() {
        let dir = std::env::temp_dir().join(format!("verity-signed-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let a = Frame { width: 2, height: 2, rgb: vec![[0.5; 3]; 4], format: Format::Png };
        let mut b = a.clone();
        b.rgb[3] = [0.25, 0.75, 0.5];
        let p = dir.join("s.exr");
        write_signed_exr(&p, &b, &a).unwrap();
        let back = Frame::load(&p).unwrap();
        assert_eq!(back.rgb[3], [-0.25, 0.25, 0.0]);
        assert_eq!(back.rgb[0], [0.0; 3]);
        std::fs::remove_dir_all(&dir).ok();
    }
}
