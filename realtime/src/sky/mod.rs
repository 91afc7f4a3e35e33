//! The sky (`scene::sky`): a cube texture of the scene's six faces (`TextureViewDimension::Cube`,
//! array layers +X, −X, +Y, −Y, +Z, −Z: OpenGL's order, which is wgpu's) drawn as the original
//! draws its skybox — a unit cube of 36 vertices with the projection times the view without its
//! translation, `position = .xyww` (the far plane), depth test less-or-equal, no depth write, no
//! stencil, back faces culled (the cube is wound to face inwards), the cube position the
//! direction looked up and `texel.rgb` written with alpha 1 (`draw.wgsl`). It is drawn in the
//! position of the pass order the scene names ([`position`]), only in the colour frame (a
//! surface view shows surfaces, which the sky is not) and writes no mask channel (it owns no
//! depth).
//!
//! Vulkan (and so wgpu) filters cube maps across faces (seamless); the original's OpenGL
//! without `GL_TEXTURE_CUBE_MAP_SEAMLESS` clamps within each face. The reference follows the
//! original; the difference is within half a texel of a face edge, measured in
//! `docs/frame-contract.md` ("The sky").
//!
//! The catalogue's mistakes of the sky change this pass alone: `sky-keeps-translation` the
//! matrix (the whole view), `sky-depth-less` the depth test, `sky-after-glass` its position,
//! `sky-faces-swapped` and `sky-flipped` the lookup (pipeline constants of `draw.wgsl`).

//! [`plan`](mod@plan) is the sky's draw in a frame plan (below the plan, beside the passes), [`gpu`] what
//! the GPU holds of it (above the device, below the prepared scene and the pipelines).

pub mod gpu;
pub mod plan;

pub use self::gpu::SOURCE;
pub use self::plan::{plan, SkyDepth, SkyPlan};
