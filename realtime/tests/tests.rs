//! The realtime renderer's tests, one binary (one shared `Renderer` on lavapipe). Every render
//! test looks at real pixels of a real frame; frames are also written under
//! `target/realtime-tests/` for a look.

mod util;

mod cli;
mod finite;
mod frame_plan;
mod layers;
mod layouts;
mod lighting_scene;
mod limits;
mod msaa;
mod shading_functions;
mod sky;
mod stencil_scene;
mod viewer;
