//! Writing frames to files: colour as RGB8 PNG, masks as RGBA8 PNG, the HDR copy as an f32
//! RGBA OpenEXR file — the workspace's one writer, [`scene::output`].

pub use scene::output::{write_color_png, write_exr, write_rgba_png, WriteError};
