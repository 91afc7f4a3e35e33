//! The window's GPU side: the instance, the surface and its configuration, and the
//! [`Renderer`] opened on an adapter that can present to it. Handles what wgpu 30's
//! `get_current_texture()` can answer: Suboptimal (present, then reconfigure), Timeout and
//! Occluded (skip the frame), Outdated (reconfigure), Lost (make the surface again), and never
//! configures a zero-sized surface (a minimized window).

use std::sync::Arc;

use winit::window::Window;

use super::options::ViewerError;
use crate::Renderer;

/// What acquiring the next surface texture gave.
pub enum Acquired {
    /// A texture to draw into.
    Frame {
        /// The surface texture.
        texture: wgpu::SurfaceTexture,
        /// Suboptimal: reconfigure the surface after presenting it.
        reconfigure: bool,
    },
    /// No frame now: try again later (or, minimized, once the window has a size again).
    Skip(Skip),
    /// The surface was lost and the window cannot have a new one: it is gone.
    Gone,
}

/// Why [`Gpu::acquire`] has no texture now.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Skip {
    /// The window has a zero size: nothing to draw until it is resized.
    Minimized,
    /// The surface timed out.
    Timeout,
    /// The window is occluded.
    Occluded,
    /// The surface was reconfigured (outdated).
    Outdated,
    /// The surface was lost and made again.
    Lost,
}

/// Instance, surface and renderer of the window.
pub struct Gpu {
    // Field order is drop order: the surface goes before the device and the window.
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    /// The renderer (and its device and queue), shared by the scene and the panel.
    pub renderer: Renderer,
    instance: wgpu::Instance,
    adapter: wgpu::Adapter,
    /// The format the blit and the panel draw in: the surface's, without sRGB.
    pub view_format: wgpu::TextureFormat,
    /// The window's size as its last `Resized` event gave it (asking the window itself fails
    /// once the window is gone, e.g. destroyed by another client in the middle of a frame).
    window_size: [u32; 2],
    window: Arc<Window>,
}

fn pick_format(formats: &[wgpu::TextureFormat]) -> Option<wgpu::TextureFormat> {
    use wgpu::TextureFormat as F;
    formats
        .iter()
        .copied()
        .find(|f| matches!(f, F::Bgra8Unorm | F::Rgba8Unorm))
        .or_else(|| formats.iter().copied().find(|f| matches!(f, F::Bgra8UnormSrgb | F::Rgba8UnormSrgb)))
        .or_else(|| formats.first().copied())
}

impl Gpu {
    /// Opens the GPU for `window`: Vulkan, Metal or DX12 first, then GL (`WGPU_BACKEND` and the
    /// other wgpu variables apply), on an adapter that can present to the window.
    pub fn new(window: Arc<Window>, display: winit::event_loop::OwnedDisplayHandle, vsync: bool) -> Result<Gpu, ViewerError> {
        let from_env = std::env::var_os("WGPU_BACKEND").is_some();
        let tries: Vec<Option<wgpu::Backends>> = if from_env { vec![None] } else { vec![Some(wgpu::Backends::PRIMARY), Some(wgpu::Backends::GL)] };
        let mut last_error = String::new();
        for backends in tries {
            let mut desc = wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(display.clone()));
            if let Some(b) = backends {
                desc.backends = b;
            }
            let instance = wgpu::Instance::new(desc);
            let surface = match instance.create_surface(window.clone()) {
                Ok(s) => s,
                Err(e) => {
                    last_error = format!("cannot make a surface for the window: {e}");
                    continue;
                }
            };
            let options = wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: Some(&surface),
                ..Default::default()
            };
            let adapter = match pollster::block_on(instance.request_adapter(&options)) {
                Ok(a) => a,
                Err(e) => {
                    last_error = e.to_string();
                    continue;
                }
            };
            let renderer = Renderer::from_adapter(&adapter).map_err(ViewerError::Render)?;
            let caps = surface.get_capabilities(&adapter);
            let format = pick_format(&caps.formats).ok_or_else(|| ViewerError::Surface(format!("the adapter {} cannot present to this window", adapter.get_info().name)))?;
            let view_format = format.remove_srgb_suffix();
            let size = window.inner_size();
            let mut config = surface
                .get_default_config(&adapter, size.width.max(1), size.height.max(1))
                .ok_or_else(|| ViewerError::Surface("the surface is not supported by the adapter".into()))?;
            config.format = format;
            config.view_formats = if view_format != format { vec![view_format] } else { vec![] };
            config.usage = wgpu::TextureUsages::RENDER_ATTACHMENT;
            config.present_mode = if vsync { wgpu::PresentMode::AutoVsync } else { wgpu::PresentMode::AutoNoVsync };
            config.alpha_mode = if caps.alpha_modes.contains(&wgpu::CompositeAlphaMode::Opaque) { wgpu::CompositeAlphaMode::Opaque } else { caps.alpha_modes[0] };
            let window_size = [size.width, size.height];
            let gpu = Gpu { renderer, instance, adapter, surface, config, view_format, window_size, window };
            if size.width > 0 && size.height > 0 {
                gpu.surface.configure(gpu.renderer.device(), &gpu.config);
            }
            return Ok(gpu);
        }
        Err(ViewerError::Render(crate::Error::NoAdapter(last_error)))
    }

    /// The surface size in pixels (the window's physical size).
    pub fn size(&self) -> [u32; 2] {
        [self.config.width, self.config.height]
    }

    /// Follows a new window size; a zero size (minimized) leaves the surface as it is.
    pub fn resize(&mut self, width: u32, height: u32) {
        self.window_size = [width, height];
        if width == 0 || height == 0 {
            return;
        }
        if [width, height] != self.size() {
            self.config.width = width;
            self.config.height = height;
            self.surface.configure(self.renderer.device(), &self.config);
        }
    }

    /// Configures the surface again at the window's current size.
    pub fn reconfigure(&mut self) {
        let [width, height] = self.window_size;
        if width == 0 || height == 0 {
            return;
        }
        self.config.width = width;
        self.config.height = height;
        self.surface.configure(self.renderer.device(), &self.config);
    }

    /// The next texture to draw into, or why there is none now.
    pub fn acquire(&mut self) -> Result<Acquired, ViewerError> {
        let [width, height] = self.window_size;
        if width == 0 || height == 0 {
            return Ok(Acquired::Skip(Skip::Minimized));
        }
        if [width, height] != self.size() {
            self.resize(width, height);
        }
        Ok(match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(texture) => Acquired::Frame { texture, reconfigure: false },
            wgpu::CurrentSurfaceTexture::Suboptimal(texture) => Acquired::Frame { texture, reconfigure: true },
            wgpu::CurrentSurfaceTexture::Timeout => Acquired::Skip(Skip::Timeout),
            wgpu::CurrentSurfaceTexture::Occluded => Acquired::Skip(Skip::Occluded),
            wgpu::CurrentSurfaceTexture::Outdated => {
                self.reconfigure();
                Acquired::Skip(Skip::Outdated)
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                self.surface = self
                    .instance
                    .create_surface(self.window.clone())
                    .map_err(|e| ViewerError::Surface(format!("the surface was lost and cannot be made again: {e}")))?;
                let caps = self.surface.get_capabilities(&self.adapter);
                if caps.formats.is_empty() {
                    return Ok(Acquired::Gone);
                }
                if !caps.formats.contains(&self.config.format) {
                    return Err(ViewerError::Surface(format!("the new surface does not offer {:?}", self.config.format)));
                }
                self.reconfigure();
                Acquired::Skip(Skip::Lost)
            }
            wgpu::CurrentSurfaceTexture::Validation => return Err(ViewerError::Surface("validation error while acquiring the surface texture".into())),
        })
    }

    /// The window's size in pixels (as last reported).
    pub fn window_size(&self) -> [u32; 2] {
        self.window_size
    }

    /// The adapter's name and backend, for reports.
    pub fn adapter_description(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} ({:?})", info.name, info.backend)
    }

    /// The present mode in use.
    pub fn present_mode(&self) -> wgpu::PresentMode {
        self.config.present_mode
    }
}

/// A graphics-debugger capture of one frame (F12), stopped when dropped: also when the frame
/// fails before its submission.
pub(super) struct FrameCapture<'d> {
    device: &'d wgpu::Device,
}

impl<'d> FrameCapture<'d> {
    pub(super) fn start(device: &'d wgpu::Device) -> Self {
        // SAFETY: wgpu requires that nothing else starts or stops a capture meanwhile and that
        // the frame's work is submitted before the capture stops: only this thread starts
        // captures, one per frame, and the frame stops it after its submission (or on drop if
        // the frame fails). Without a graphics debugger attached the call does nothing.
        unsafe { device.start_graphics_debugger_capture() };
        FrameCapture { device }
    }
}

impl Drop for FrameCapture<'_> {
    fn drop(&mut self) {
        // SAFETY: the capture was started by `start` on this thread and not stopped since.
        unsafe { self.device.stop_graphics_debugger_capture() };
    }
}
