//! The event loop: winit's `ApplicationHandler`, the input handlers shared by real and scripted
//! input, and the frame (scene render, blit, panel, present; the files it then writes are
//! `shots`'s).

use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Instant;

use winit::application::ApplicationHandler;
use winit::event::{DeviceEvent, DeviceId, ElementState, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{CursorGrabMode, Window, WindowId};

use super::blit::Blit;
use super::controls::{self, Held, Key};
use super::extension::Extension;
use super::gpu::{Acquired, FrameCapture, Gpu, Skip};
use super::options::{Options, Outcome, ViewerError};
use super::panel_layer::{self, compose, PanelLayer};
use super::panels::FramePanel;
use super::scenes::{load_scenes, ModelMeshes, SceneSlot};
use super::shots::{save_frame, write_png, Shots};
use super::script::{Command, Script, Step};
use super::target::{ColorTexture, Pending, SceneTarget};
use super::timing::{FrameTimes, Stages};

/// The window's size in logical pixels, as the original's.
const WINDOW_SIZE: f64 = 800.0;
/// The panel's width in points (its widest row, a colour with its label).
const PANEL_WIDTH: f32 = 270.0;
/// Seconds between updates of the frame-time readout.
const READOUT_PERIOD: f64 = 0.25;
/// Seconds per frame for scripted walking (scripts are frame-exact, not time-exact).
const SCRIPT_DT: f64 = 1.0 / 60.0;

/// Everything that exists only while the window does.
struct WindowState {
    // Field order is drop order: GPU resources before the GPU, the window last.
    egui_renderer: egui_wgpu::Renderer,
    blit: Blit,
    target: Option<SceneTarget>,
    panel: Option<PanelLayer>,
    egui_state: egui_winit::State,
    egui_ctx: egui::Context,
    gpu: Gpu,
    gpu_error: Arc<Mutex<Option<String>>>,
    /// When the panel's clock started.
    started: Instant,
    window: Arc<Window>,
}

/// A "Save frame" to do with the next frame drawn.
struct SaveRequest {
    png: PathBuf,
}

struct App {
    options: Options,
    slots: Vec<SceneSlot>,
    current: usize,
    meshes: ModelMeshes,
    script: Option<Script>,
    held: Held,
    captured: bool,
    ws: Option<WindowState>,
    /// The window, for the input handlers (which also run while a frame holds `ws`).
    window: Option<Arc<Window>>,
    error: Option<ViewerError>,
    times: FrameTimes,
    stages: Stages,
    frame_panel: FramePanel,
    quit_after_frame: bool,
    save: Option<SaveRequest>,
    screenshot: Option<PathBuf>,
    last_frame: Option<Instant>,
    written: Vec<PathBuf>,
    /// Minimized: no redraws until the window is resized to a visible size.
    paused: bool,
    /// When the frame-time readout last changed.
    readout_at: Option<Instant>,
    /// Another crate's panel (`compare view`'s reference).
    extension: Option<Box<dyn Extension>>,
    /// What the extension shows instead of the frame, uploaded: its number, texture, blit group.
    overlay: Option<(u64, ColorTexture, wgpu::BindGroup)>,
    /// `screenshot-frame`: write the frame as shown, without the panel.
    frameshot: Option<PathBuf>,
    /// F12: capture the next frame in a graphics debugger.
    capture_next: bool,
    /// The cursor, in physical pixels of the window.
    cursor: Option<[f64; 2]>,
    /// The view and scene the panel's legend was made for.
    legend_for: Option<(scene::View, usize)>,
}

pub(super) fn run(options: Options, extension: Option<Box<dyn Extension>>) -> Result<Outcome, ViewerError> {
    let script = options.script.as_deref().map(Script::load).transpose()?;
    let (slots, current) = load_scenes(options.scene.as_deref())?;
    #[cfg(all(unix, not(target_os = "macos")))]
    if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() && std::env::var_os("WAYLAND_SOCKET").is_none() {
        return Err(ViewerError::NoDisplay("neither DISPLAY nor WAYLAND_DISPLAY is set".into()));
    }
    let event_loop = EventLoop::new().map_err(|e| ViewerError::NoDisplay(e.to_string()))?;
    event_loop.set_control_flow(ControlFlow::Wait);
    let mut app = App {
        options,
        slots,
        current,
        meshes: ModelMeshes::default(),
        script,
        held: Held::default(),
        captured: false,
        ws: None,
        window: None,
        error: None,
        times: FrameTimes::default(),
        stages: Stages::default(),
        frame_panel: FramePanel::default(),
        quit_after_frame: false,
        save: None,
        screenshot: None,
        last_frame: None,
        written: vec![],
        paused: false,
        readout_at: None,
        extension,
        overlay: None,
        frameshot: None,
        capture_next: false,
        cursor: None,
        legend_for: None,
    };
    event_loop.run_app(&mut app).map_err(|e| ViewerError::Surface(format!("the window's event loop failed: {e}")))?;
    // Close the GPU and the window before reporting.
    app.ws = None;
    app.window = None;
    if let Some(e) = app.error.take() {
        return Err(e);
    }
    Ok(Outcome { frame_times: app.options.report_frame_times.then(|| app.times.report()), written: app.written })
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: ViewerError) {
        if self.error.is_none() {
            self.error = Some(e);
        }
        event_loop.exit();
    }

    fn open_window(&mut self, event_loop: &ActiveEventLoop) -> Result<(), ViewerError> {
        let scene = &self.slots[self.current].scene;
        let attrs = Window::default_attributes()
            .with_title(format!("Verity — {}", scene.name))
            .with_inner_size(winit::dpi::LogicalSize::new(WINDOW_SIZE, WINDOW_SIZE));
        let window = Arc::new(event_loop.create_window(attrs).map_err(|e| ViewerError::NoDisplay(e.to_string()))?);
        let vsync = self.options.script.is_none();
        let gpu = Gpu::new(window.clone(), event_loop.owned_display_handle(), vsync)?;
        let device = gpu.renderer.device();
        let gpu_error = Arc::new(Mutex::new(None));
        let sink = gpu_error.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            let mut slot = sink.lock().unwrap_or_else(|p| p.into_inner());
            if slot.is_none() {
                *slot = Some(e.to_string());
            }
        }));
        let egui_ctx = egui::Context::default();
        // No window shadow: on a software rasterizer its wide feathered edges cost as much as
        // the rest of the panel.
        egui_ctx.all_styles_mut(|s| s.visuals.window_shadow = egui::epaint::Shadow::NONE);
        let max_texture = device.limits().max_texture_dimension_2d as usize;
        let egui_state = egui_winit::State::new(
            egui_ctx.clone(),
            egui::ViewportId::ROOT,
            event_loop,
            Some(window.scale_factor() as f32),
            window.theme(),
            Some(max_texture),
        );
        let egui_renderer = egui_wgpu::Renderer::new(device, gpu.view_format, egui_wgpu::RendererOptions::default());
        let mut blit = Blit::new(device);
        blit.prepare(device, gpu.view_format);
        eprintln!(
            "realtime view: {} on {}, {:?}; ESC quits, T next scene, Space captures the mouse",
            scene.name,
            gpu.adapter_description(),
            gpu.present_mode()
        );
        self.window = Some(window.clone());
        self.ws = Some(WindowState { egui_renderer, blit, target: None, panel: None, egui_state, egui_ctx, gpu, gpu_error, started: Instant::now(), window });
        Ok(())
    }

    // ---- input, shared by real events and scripts ------------------------------------------

    fn on_key(&mut self, key: Key, down: bool, repeat: bool) {
        self.held.set(key, down);
        if !down || repeat {
            return;
        }
        match key {
            Key::T => {
                self.current = (self.current + 1) % self.slots.len();
                if let Some(w) = &self.window {
                    w.set_title(&format!("Verity — {}", self.slots[self.current].scene.name));
                }
            }
            Key::Space => self.set_captured(!self.captured),
            Key::Escape => self.quit_after_frame = true,
            Key::V => {
                let all = scene::View::ALL;
                let i = all.iter().position(|v| *v == self.frame_panel.view).unwrap_or(0);
                self.frame_panel.view = all[(i + 1) % all.len()];
            }
            Key::R => {
                if let Some(e) = &mut self.extension {
                    e.next_display();
                }
            }
            Key::F12 => self.capture_next = true,
            Key::W | Key::A | Key::S | Key::D => {}
        }
    }

    fn set_captured(&mut self, on: bool) {
        self.captured = on;
        let Some(w) = &self.window else { return };
        if on {
            // Locked where the platform has it (Wayland, macOS), else Confined (X11, Windows).
            let grab = w.set_cursor_grab(CursorGrabMode::Locked).or_else(|_| w.set_cursor_grab(CursorGrabMode::Confined));
            if let Err(e) = grab {
                eprintln!("realtime view: cannot capture the cursor ({e}); mouse motion still turns the camera");
            }
            w.set_cursor_visible(false);
        } else {
            let _ = w.set_cursor_grab(CursorGrabMode::None);
            w.set_cursor_visible(true);
        }
    }

    fn on_mouse_motion(&mut self, dx: f64, dy: f64) {
        if self.captured {
            controls::turn(&mut self.slots[self.current].scene, dx, dy);
        }
    }

    fn on_wheel(&mut self, steps: i32) {
        controls::wheel(&mut self.slots[self.current].scene, steps);
    }

    fn run_command(&mut self, c: Command) -> Result<(), ViewerError> {
        match c {
            Command::Mouse(dx, dy) => self.on_mouse_motion(dx, dy),
            Command::Wheel(n) => self.on_wheel(n),
            Command::Set(name, value) if name.starts_with("frame.") => {
                self.frame_panel.set(&name["frame.".len()..], &value).map_err(|e| ViewerError::Command(format!("set {name} {value}: {e}")))?;
            }
            Command::Set(name, value) if self.extension.as_ref().is_some_and(|e| name.starts_with(&format!("{}.", e.name()))) => {
                let ext = self.extension.as_mut().expect("checked");
                let field = &name[ext.name().len() + 1..];
                ext.set(field, &value).map_err(|e| ViewerError::Command(format!("set {name} {value}: {e}")))?;
            }
            Command::Set(name, value) => {
                let slot = &mut self.slots[self.current];
                let scene = slot.scene.name.clone();
                slot.set(&name, &value, &mut self.meshes).map_err(|e| ViewerError::Command(format!("set {name} {value} (scene {scene:?}): {e}")))?;
            }
            Command::Save(png) => self.save = Some(SaveRequest { png }),
            Command::Screenshot(p) => self.screenshot = Some(p),
            Command::FrameShot(p) => self.frameshot = Some(p),
            Command::Pointer(x, y) => {
                if let Some(e) = &mut self.extension {
                    e.pointer(Some([x, y]));
                }
            }
            Command::Quit => self.quit_after_frame = true,
            Command::Wait(_) | Command::Key(..) | Command::Idle(_) => {}
        }
        Ok(())
    }

    fn run_script(&mut self) -> Result<(), ViewerError> {
        let busy = self.extension.as_ref().is_some_and(|e| e.busy());
        let Some(script) = &mut self.script else { return Ok(()) };
        let steps = script.step_with(busy);
        let finished = script.finished();
        for s in steps {
            match s {
                Step::Press(k) => self.on_key(k, true, false),
                Step::Release(k) => self.on_key(k, false, false),
                Step::Run(c) => self.run_command(c)?,
                Step::IdleTimeout(n) => {
                    return Err(ViewerError::Command(format!("idle: background work is still running after {n} frames")));
                }
            }
        }
        if finished {
            self.quit_after_frame = true;
        }
        Ok(())
    }

    /// The next free `frame-N.png` in the save folder.
    fn next_save_path(&self) -> PathBuf {
        let dir = self.options.save_dir.clone().unwrap_or_else(|| PathBuf::from("."));
        (1..)
            .map(|n| dir.join(format!("frame-{n}.png")))
            .find(|p| !p.exists() && !p.with_extension("toml").exists())
            .expect("some frame number is free")
    }

    // ---- the frame --------------------------------------------------------------------------

    fn frame(&mut self, event_loop: &ActiveEventLoop) -> Result<(), ViewerError> {
        let Some(mut ws) = self.ws.take() else { return Ok(()) };
        let result = self.frame_with(&mut ws, event_loop);
        self.ws = Some(ws);
        result
    }

    /// One frame: acquire the surface, take this frame's input, run the panel, make sure the
    /// scene and its targets are ready (and the extension's display), encode the scene, the
    /// panel and the shots asked for, present, then write the files of this frame.
    fn frame_with(&mut self, ws: &mut WindowState, event_loop: &ActiveEventLoop) -> Result<(), ViewerError> {
        let t_start = Instant::now();
        let Some((surface_texture, reconfigure)) = self.acquire(ws, event_loop)? else { return Ok(()) };
        let t_acquired = Instant::now();
        let scene_name = self.slots[self.current].scene.name.clone();
        self.times.frame_started(t_start, &scene_name, self.stages);
        let mut stages = Stages { acquire: ms(t_start, t_acquired), ..Default::default() };

        self.input(t_start)?;
        let texture_size = surface_texture.texture.size();
        let size = [texture_size.width, texture_size.height];
        let panel_output = self.panel(ws, event_loop, size, t_start);
        self.prepare(ws, size)?;
        let view = self.frame_panel.view;
        self.update_extension(ws, size, view);
        let t_encode = Instant::now();
        stages.ui = ms(t_acquired, t_encode);

        let shots = self.encode(ws, &surface_texture, size, panel_output.paint_jobs, panel_output.screen, panel_output.textures_changed)?;
        let t_present = Instant::now();
        stages.encode = ms(t_encode, t_present);
        ws.window.pre_present_notify();
        ws.gpu.renderer.queue().present(surface_texture);
        stages.present = ms(t_present, Instant::now());
        for id in &panel_output.to_free {
            ws.egui_renderer.free_texture(id);
        }
        if let Some(e) = ws.gpu_error.lock().unwrap_or_else(|p| p.into_inner()).take() {
            return Err(ViewerError::Gpu(e));
        }
        self.stages = stages;

        self.write_shots(shots, ws.gpu.renderer.device(), view)?;
        if reconfigure {
            // Suboptimal: the frame was presented; the next one gets a fresh configuration.
            ws.gpu.reconfigure();
        }
        if self.quit_after_frame {
            event_loop.exit();
        }
        Ok(())
    }

    /// The surface texture of this frame and whether to reconfigure after presenting it, or
    /// `None` when there is none now (the window is gone, minimized, or the surface is busy).
    fn acquire(&mut self, ws: &mut WindowState, event_loop: &ActiveEventLoop) -> Result<Option<(wgpu::SurfaceTexture, bool)>, ViewerError> {
        match ws.gpu.acquire()? {
            Acquired::Frame { texture, reconfigure } => Ok(Some((texture, reconfigure))),
            Acquired::Gone => {
                eprintln!("realtime view: the window is gone");
                self.paused = true;
                event_loop.exit();
                Ok(None)
            }
            Acquired::Skip(why) => {
                self.times.interrupt();
                self.last_frame = None;
                if why == Skip::Minimized {
                    // Nothing to draw until the window comes back (a Resized event).
                    self.paused = true;
                } else {
                    std::thread::sleep(std::time::Duration::from_millis(5));
                }
                Ok(None)
            }
        }
    }

    /// Inputs of this frame: the script's, then held keys.
    fn input(&mut self, t_start: Instant) -> Result<(), ViewerError> {
        self.run_script()?;
        let dt = if self.script.is_some() { SCRIPT_DT } else { self.last_frame.map_or(0.0, |t| t_start.duration_since(t).as_secs_f64().min(0.1)) };
        self.last_frame = Some(t_start);
        if self.held.any() {
            controls::walk(&mut self.slots[self.current].scene, self.held, dt);
        }
        Ok(())
    }

    /// The panel (and the extension's): it writes the values that changed into the scene
    /// before the scene is drawn, uploads its textures and says what to draw of it.
    fn panel(&mut self, ws: &mut WindowState, event_loop: &ActiveEventLoop, size: [u32; 2], t_start: Instant) -> PanelOutput {
        let raw_input = egui_input(ws, size);
        let count = self.slots.len();
        let slot = &mut self.slots[self.current];
        slot.scene.size = size;
        self.frame_panel.scene = format!("{} ({}/{count})", slot.scene.name, self.current + 1);
        self.frame_panel.size = size;
        // The readout changes a few times a second (a panel that changes every frame would be
        // drawn every frame: see `panel_layer`).
        let stale = self.readout_at.is_none_or(|t| t_start.duration_since(t).as_secs_f64() >= READOUT_PERIOD);
        if stale || (self.frame_panel.last_ms == 0.0 && self.times.last > 0.0) {
            self.readout_at = Some(t_start);
            self.frame_panel.smoothed_ms = self.times.smoothed;
            self.frame_panel.last_ms = self.times.last;
        }
        // The legend (the depth view's reads every vertex) follows the readout's pace, and at
        // once when the view or the scene changes.
        let legend_for = (self.frame_panel.view, self.current);
        if stale || self.legend_for != Some(legend_for) {
            self.legend_for = Some(legend_for);
            self.frame_panel.legend = if self.frame_panel.view == scene::View::Color { vec![] } else { scene::view::legend(self.frame_panel.view, &slot.scene) };
        }
        let before = slot.panels.clone();
        let frame_panel = &mut self.frame_panel;
        let panels = &mut slot.panels;
        let extension = &mut self.extension;
        let panel_id = egui::Id::unique(("scene parameters", self.current));
        let mut full_output = ws.egui_ctx.run_ui(raw_input, |ui| {
            // One panel window per scene (each keeps its place and fits its own controls), as
            // tall as its contents, scrolling within the window's height.
            let max_height = (size[1] as f32 / ui.ctx().pixels_per_point() - 64.0).max(100.0);
            // Bottom left at first: the bundled scenes keep their subjects in the middle and
            // top of the frame (the stencil scene's lower part is ground). It grows upwards.
            let bottom = size[1] as f32 / ui.ctx().pixels_per_point() - 8.0;
            egui::Window::new("Scene Parameters")
                .id(panel_id)
                .pivot(egui::Align2::LEFT_BOTTOM)
                // After T the next scene's panel shows at once, not faded in over frames.
                .fade_in(false)
                .default_pos([8.0, bottom])
                .auto_sized()
                .show(ui.ctx(), |ui| {
                egui::ScrollArea::vertical().max_height(max_height).show(ui, |ui| {
                    // Separators take the width they are offered: offer no more than the rows need.
                    ui.set_max_width(PANEL_WIDTH);
                    frame_panel.ui(ui);
                    if let Some(p) = &mut panels.lighting {
                        ui.separator();
                        p.ui(ui);
                    }
                    if !panels.lights.is_empty() {
                        ui.separator();
                        for l in &mut panels.lights {
                            l.ui(ui);
                        }
                    }
                    if let Some(p) = &mut panels.stencil {
                        ui.separator();
                        p.ui(ui);
                    }
                });
            });
            if let Some(ext) = extension {
                let right = size[0] as f32 / ui.ctx().pixels_per_point() - 8.0;
                egui::Window::new(ext.name().to_string())
                    .id(egui::Id::unique(("extension", ext.name().to_string())))
                    .pivot(egui::Align2::RIGHT_TOP)
                    .fade_in(false)
                    .default_pos([right, 8.0])
                    .auto_sized()
                    .show(ui.ctx(), |ui| {
                        ui.set_max_width(PANEL_WIDTH + 60.0);
                        ext.ui(ui);
                    });
            }
        });
        // Upload the panel's textures now, whatever happens below.
        let device = ws.gpu.renderer.device();
        let queue = ws.gpu.renderer.queue();
        let textures_changed = !full_output.textures_delta.set.is_empty();
        // `set` may hold several deltas per texture (a full image, then patches): all, in order.
        for (id, deltas) in full_output.textures_delta.set.drain() {
            for delta in &deltas {
                ws.egui_renderer.update_texture(device, queue, id, delta);
            }
        }
        let to_free = std::mem::take(&mut full_output.textures_delta.free).into_iter().collect();
        if let Err(e) = slot.apply_panels(&before, &mut self.meshes) {
            self.frame_panel.last_saved = Some(e.to_string());
        }
        if std::mem::take(&mut self.frame_panel.save_requested) {
            self.save = Some(SaveRequest { png: self.next_save_path() });
        }
        if self.quit_after_frame {
            if let Some(p) = self.options.screenshot.clone() {
                self.screenshot = Some(p);
            }
        }
        let mut platform_output = full_output.platform_output;
        if self.captured {
            platform_output.cursor_icon = egui::CursorIcon::None;
        }
        ws.egui_state.handle_platform_output_with_event_loop(&ws.window, event_loop, platform_output);
        let pixels_per_point = full_output.pixels_per_point;
        let paint_jobs = ws.egui_ctx.tessellate(full_output.shapes, pixels_per_point);
        let screen = egui_wgpu::ScreenDescriptor { size_in_pixels: size, pixels_per_point };
        PanelOutput { paint_jobs, screen, textures_changed, to_free }
    }

    /// Scene resources (prepared again only when meshes or textures changed), the scene target
    /// and the panel layer, each made again only when the frame no longer fits it.
    fn prepare(&mut self, ws: &mut WindowState, size: [u32; 2]) -> Result<(), ViewerError> {
        let renderer = &ws.gpu.renderer;
        let slot = &mut self.slots[self.current];
        if slot.prepared.is_none() {
            slot.prepared = Some(renderer.prepare(&slot.scene)?);
        }
        let depth_format = renderer.depth_format_for(&scene::Effects::of(&slot.scene));
        if !ws.target.as_ref().is_some_and(|t| t.fits(size, depth_format)) {
            ws.target = Some(SceneTarget::new(renderer, &ws.blit, size, depth_format));
        }
        let view_format = ws.gpu.view_format;
        if !ws.panel.as_ref().is_some_and(|p| p.fits(size, view_format)) {
            ws.panel = Some(PanelLayer::new(renderer.device(), &ws.blit, size, view_format));
        }
        Ok(())
    }

    /// The extension's turn: the pixel under the pointer, an update for the current view, and
    /// the image it wants shown instead of the frame (uploaded when it changed).
    fn update_extension(&mut self, ws: &mut WindowState, size: [u32; 2], view: scene::View) {
        let Some(ext) = &mut self.extension else { return };
        let renderer = &ws.gpu.renderer;
        if self.script.is_none() && !self.captured {
            let over_panel = ws.egui_ctx.is_pointer_over_egui();
            let pixel = self
                .cursor
                .filter(|_| !over_panel)
                .and_then(|[x, y]| (x >= 0.0 && y >= 0.0 && (x as u32) < size[0] && (y as u32) < size[1]).then_some([x as u32, y as u32]));
            ext.pointer(pixel);
        }
        ext.update(renderer, &self.slots[self.current].scene, view);
        match ext.display() {
            Some((number, image)) if [image.width, image.height] == size => {
                if self.overlay.as_ref().is_none_or(|(n, t, _)| *n != number || t.size != size) {
                    let device = renderer.device();
                    let texture = ColorTexture::new(device, "viewer: extension display", size, crate::COLOR_FORMAT);
                    renderer.queue().write_texture(
                        texture.texture.as_image_copy(),
                        &image.rgba,
                        wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(4 * size[0]), rows_per_image: Some(size[1]) },
                        wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 },
                    );
                    let group = ws.blit.bind(device, &texture.view);
                    self.overlay = Some((number, texture, group));
                }
            }
            _ => self.overlay = None,
        }
    }

    /// Records and submits the frame: the scene exactly as the headless path draws it, the
    /// panel when it changed, the blit and the panel over it into the surface, and the copies
    /// asked for (screenshot, frame shot, saved frame), whose readbacks it returns.
    fn encode(
        &mut self,
        ws: &mut WindowState,
        surface_texture: &wgpu::SurfaceTexture,
        size: [u32; 2],
        paint_jobs: Vec<egui::ClippedPrimitive>,
        screen: egui_wgpu::ScreenDescriptor,
        textures_changed: bool,
    ) -> Result<Shots, ViewerError> {
        let renderer = &ws.gpu.renderer;
        let (device, queue) = (renderer.device(), renderer.queue());
        let view_format = ws.gpu.view_format;
        let slot = &self.slots[self.current];
        let target = ws.target.as_ref().expect("made by prepare");
        let panel = ws.panel.as_mut().expect("made by prepare");
        let shown = self.overlay.as_ref().map_or(&target.blit_group, |(_, _, g)| g);
        let capture = std::mem::take(&mut self.capture_next).then(|| FrameCapture::start(device));

        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("viewer frame") });
        let prepared = slot.prepared.as_ref().expect("made by prepare");
        renderer.encode(&mut encoder, prepared, &slot.scene, &crate::TargetViews { view: self.frame_panel.view, inject: self.options.inject, ..target.views() })?;
        let signature = panel_layer::signature(&paint_jobs, &screen);
        let mut egui_commands = vec![];
        if panel.stale(signature, textures_changed) {
            egui_commands = ws.egui_renderer.update_buffers(device, queue, &mut encoder, &paint_jobs, &screen);
            panel.redraw(&mut encoder, &ws.egui_renderer, &paint_jobs, &screen, signature);
        }
        let surface_view = surface_texture.texture.create_view(&wgpu::TextureViewDescriptor { format: Some(view_format), ..Default::default() });
        compose(&mut encoder, &surface_view, view_format, &ws.blit, shown, Some(panel));
        let mut shot = |path: PathBuf, label: &str, panel: Option<&PanelLayer>| -> Result<(PathBuf, Pending), ViewerError> {
            // The blit is prepared for the surface's format: the shot is drawn in it too (the
            // readback turns BGRA into RGBA).
            if !matches!(view_format, wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Rgba8Unorm) {
                return Err(ViewerError::Surface(format!("screenshots need an 8-bit RGBA or BGRA surface, this one is {view_format:?}")));
            }
            let copy = ColorTexture::new(device, label, size, view_format);
            compose(&mut encoder, &copy.view, view_format, &ws.blit, shown, panel);
            Ok((path, copy.copy_out(device, &mut encoder)))
        };
        let screenshot = self.screenshot.take().map(|p| shot(p, "viewer: screenshot", Some(panel))).transpose()?;
        let frameshot = self.frameshot.take().map(|p| shot(p, "viewer: frame shot", None)).transpose()?;
        let saved = self.save.take().map(|s| (s.png, target.color.copy_out(device, &mut encoder), slot.scene.clone()));
        queue.submit(egui_commands.into_iter().chain([encoder.finish()]));
        if capture.is_some() {
            eprintln!("realtime view: F12: this frame went to the graphics debugger, if one is attached (RenderDoc)");
        }
        // Stops the capture: this frame is submitted.
        drop(capture);
        Ok(Shots { saved, frameshot, screenshot })
    }

    /// The files of this frame, once it is presented: the saved frame and its scene file, the
    /// frame shot, the screenshot.
    fn write_shots(&mut self, shots: Shots, device: &wgpu::Device, view: scene::View) -> Result<(), ViewerError> {
        if let Some((png, pending, scene)) = shots.saved {
            match save_frame(&png, pending, &scene, device) {
                Ok(toml) => {
                    // In a debug view the PNG is the view; the scene file renders it again with
                    // `--view NAME`.
                    let again = if view == scene::View::Color { String::new() } else { format!(" ({view} view: render with --view {view})") };
                    eprintln!("realtime view: saved {} and {}{again}", png.display(), toml.display());
                    self.frame_panel.last_saved = Some(format!("saved {}{again}", png.file_name().unwrap_or_default().to_string_lossy()));
                    self.written.push(png);
                    self.written.push(toml);
                }
                Err(e) if self.script.is_some() => return Err(ViewerError::Command(e.to_string())),
                Err(e) => {
                    eprintln!("realtime view: {e}");
                    self.frame_panel.last_saved = Some(e.to_string());
                }
            }
        }
        for (path, pending) in [shots.frameshot, shots.screenshot].into_iter().flatten() {
            let image = pending.finish(device).map_err(|e| ViewerError::Gpu(e.to_string()))?;
            write_png(&path, &image).map_err(|e| ViewerError::Command(e.to_string()))?;
            self.written.push(path);
        }
        Ok(())
    }
}

/// What the panel gives the frame to draw.
struct PanelOutput {
    paint_jobs: Vec<egui::ClippedPrimitive>,
    screen: egui_wgpu::ScreenDescriptor,
    /// Whether a texture of the panel changed (the layer is then drawn again).
    textures_changed: bool,
    /// Textures to free once the frame is presented.
    to_free: Vec<egui::TextureId>,
}

/// The panel's input of this frame: what `egui_winit::State::take_egui_input` gives, but with
/// the size the surface was acquired at instead of asking the window (which fails once another
/// client has destroyed it).
fn egui_input(ws: &mut WindowState, size: [u32; 2]) -> egui::RawInput {
    let native = ws.window.scale_factor() as f32;
    let pixels_per_point = native * ws.egui_ctx.zoom_factor();
    let mut raw = ws.egui_state.egui_input_mut().take();
    raw.time = Some(ws.started.elapsed().as_secs_f64());
    raw.screen_rect = Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(size[0] as f32, size[1] as f32) / pixels_per_point));
    raw.viewport_id = egui::ViewportId::ROOT;
    raw.viewports.entry(egui::ViewportId::ROOT).or_default().native_pixels_per_point = Some(native);
    raw
}

fn ms(a: Instant, b: Instant) -> f64 {
    b.duration_since(a).as_secs_f64() * 1e3
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.ws.is_some() {
            return;
        }
        if let Err(e) = self.open_window(event_loop) {
            self.fail(event_loop, e);
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(ws) = &mut self.ws else { return };
        // The panel sees every event except the pointer's while the cursor is captured.
        let pointer = matches!(event, WindowEvent::CursorMoved { .. } | WindowEvent::MouseInput { .. } | WindowEvent::MouseWheel { .. });
        if !(self.captured && pointer) {
            let _ = ws.egui_state.on_window_event(&ws.window, &event);
        }
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::CursorMoved { position, .. } => self.cursor = Some([position.x, position.y]),
            WindowEvent::CursorLeft { .. } => self.cursor = None,
            WindowEvent::Destroyed => {
                // Destroyed by someone else: nothing more can be drawn or asked of it.
                self.paused = true;
                event_loop.exit();
            }
            WindowEvent::Resized(size) => {
                ws.gpu.resize(size.width, size.height);
                if size.width > 0 && size.height > 0 {
                    self.paused = false;
                }
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.frame(event_loop) {
                    self.fail(event_loop, e);
                }
            }
            WindowEvent::KeyboardInput { event: key, .. } => {
                if ws.egui_ctx.egui_wants_keyboard_input() {
                    return;
                }
                if let Some(k) = Key::from_winit(&key.logical_key) {
                    self.on_key(k, key.state == ElementState::Pressed, key.repeat);
                }
            }
            WindowEvent::MouseWheel { delta, .. } => {
                if !self.captured && ws.egui_ctx.is_pointer_over_egui() {
                    return;
                }
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y.round() as i32,
                    MouseScrollDelta::PixelDelta(p) => (p.y / controls::PIXELS_PER_WHEEL_STEP).round() as i32,
                };
                if steps != 0 {
                    self.on_wheel(steps);
                }
            }
            // Keys released while another window has the focus never come back: forget them
            // (not in scripts, whose keys are not the keyboard's).
            WindowEvent::Focused(false) if self.script.is_none() => self.held = Held::default(),
            _ => {}
        }
    }

    fn device_event(&mut self, _event_loop: &ActiveEventLoop, _id: DeviceId, event: DeviceEvent) {
        if let DeviceEvent::MouseMotion { delta: (dx, dy) } = event {
            if self.script.is_none() {
                self.on_mouse_motion(dx, dy);
            }
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(ws) = &self.ws {
            if !self.paused {
                ws.window.request_redraw();
            }
        }
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        // Drop the surface and the GPU while the window still exists.
        self.ws = None;
        self.window = None;
    }
}
