//! The realtime renderer's errors: each says what failed and, where the user can act, what to
//! do about it.

/// What went wrong.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// `wgpu` found no adapter (no Vulkan/GL driver).
    #[error(
        "no GPU adapter found: install Mesa's software Vulkan driver (Debian: apt-get install mesa-vulkan-drivers libvulkan1), or run scripts/setup ({0})"
    )]
    NoAdapter(String),
    /// The adapter refused the device.
    #[error("the GPU adapter {adapter} refused to open a device: {message}")]
    Device {
        /// Adapter name.
        adapter: String,
        /// wgpu's message.
        message: String,
    },
    /// The frame needs a feature the device lacks.
    #[error("the GPU adapter {adapter} lacks {feature}, which {needed_for} needs")]
    MissingFeature {
        /// Adapter name.
        adapter: String,
        /// Feature name.
        feature: &'static str,
        /// What needs it.
        needed_for: &'static str,
    },
    /// wgpu reported a validation error (a bug of this crate, or a limit of the device).
    #[error("GPU validation error while {what}: {message}")]
    Gpu {
        /// What was being done.
        what: String,
        /// wgpu's message.
        message: String,
    },
    /// The scene cannot be drawn as given.
    #[error("scene {scene:?}: {message}")]
    Scene {
        /// Scene name.
        scene: String,
        /// What is wrong.
        message: String,
    },
    /// The MSAA sample count is not one this device can draw with.
    #[error("the GPU adapter {adapter} cannot draw with {samples} samples per pixel (MSAA): use one of {supported:?}")]
    UnsupportedSamples {
        /// Adapter name.
        adapter: String,
        /// The count asked for.
        samples: u32,
        /// The counts the device accepts.
        supported: Vec<u32>,
    },
    /// The frame or the scene needs more than a limit of the device allows (checked before
    /// anything is drawn; `docs/limits.md` lists every limit and what is answered past it).
    #[error("the GPU adapter {adapter} cannot {what}: it needs {needed}, past the device limit {limit} = {value}")]
    Limit {
        /// Adapter name.
        adapter: String,
        /// What could not be done (`draw a 16385x16 frame`).
        what: String,
        /// What it needs, in the limit's unit (`width 16385`).
        needed: String,
        /// The name of the `wgpu::Limits` field.
        limit: &'static str,
        /// Its value on this device.
        value: u64,
    },
    /// The device could not allocate a resource (its memory, or the memory of the machine on a
    /// software adapter, ran out).
    #[error("the GPU adapter {adapter} ran out of memory while {what}: {message} (docs/limits.md lists what fits)")]
    OutOfMemory {
        /// Adapter name.
        adapter: String,
        /// What was being allocated.
        what: String,
        /// wgpu's message.
        message: String,
    },
    /// A [`crate::Prepared`] or target does not fit the scene or frame it is used with.
    #[error("{0}")]
    Mismatch(String),
    /// Mapping a readback buffer failed.
    #[error("reading the frame back failed: {0}")]
    Readback(String),
}
