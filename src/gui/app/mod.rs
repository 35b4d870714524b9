//! The interactive window (feature `gui`): winit + wgpu draw the scene and the
//! egui panels; the simulation runs in its own thread (`sim_thread`); keyboard,
//! mouse (and a gamepad with feature `gamepad`) go back as commands.

mod horn;
mod input;
#[cfg(feature = "server")]
pub mod remote;
mod running;

use crate::drive::live::sim_thread::{self, SimHandle};
use crate::drive::scenario::Scenario;
use crate::drive::session::Action;
use crate::gui::render::offscreen::{device, instance, RenderError};
use crate::gui::render::{CameraPreset, CameraRig, OrbitCamera, Renderer, SceneView, UiPaint};
use crate::gui::ui::{self, Command, History, UiState};
use crate::model::Model;
use crate::plant::scene::SceneSource;
use crate::plant::vessel::VesselMotion;
use running::Running;
use std::collections::HashSet;
use std::io::Write as _;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;
use thiserror::Error;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{KeyCode, ModifiersState, PhysicalKey};
use winit::window::{Window, WindowId};

#[derive(Debug, Error)]
pub enum AppError {
    #[error(
        "no display: neither DISPLAY nor WAYLAND_DISPLAY is set. The window needs X11 or Wayland \
         (on a server: `xvfb-run -s \"-screen 0 1280x720x24\" gangway-sim`). Without a display, use the \
         headless commands: `gangway-sim run SCENARIO` (trace, summary, plots) or \
         `gangway-sim screenshot SCENARIO --time T --out FILE.png`"
    )]
    NoDisplay,
    #[error(
        "cannot open the display {0} ({1}): no X11 or Wayland server answers there. Check that the \
         server runs and that this user may connect to it, or start a virtual one \
         (`xvfb-run -a -s \"-screen 0 1280x720x24\" gangway-sim`). Without a display, use the \
         headless commands: `gangway-sim run SCENARIO` or `gangway-sim screenshot SCENARIO`"
    )]
    DisplayUnavailable(String, String),
    #[error(
        "{0}. The window closed; the session's recording (if any) is complete up to here in \
         recordings/. Start the window again, or use the headless commands"
    )]
    Gpu(String),
    #[error("cannot open the window: {0}")]
    Window(#[source] Box<dyn std::error::Error + Send + Sync>),
    #[error("no drawing surface: {0}")]
    Surface(#[source] wgpu::CreateSurfaceError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Sim(#[from] sim_thread::SimThreadError),
    #[error(transparent)]
    Scene(#[from] crate::plant::scene::SceneError),
    #[error(transparent)]
    Mesh(#[from] crate::gui::render::MeshError),
    #[error(transparent)]
    Sea(#[from] crate::plant::vessel::RaoError),
    #[cfg(feature = "server")]
    #[error(transparent)]
    Serve(#[from] crate::serve::ServeError),
    #[cfg(feature = "server")]
    #[error(transparent)]
    Remote(#[from] crate::serve::remote::RemoteError),
    #[error(transparent)]
    Session(#[from] crate::drive::session::SessionError),
    #[error("the parameter file's {0}")]
    Joystick(#[from] crate::gui::joystick::MappingError),
}

/// What the window opens on and how.
#[derive(Default)]
pub struct WindowOptions {
    pub controller: Option<String>,
    /// Quit after this many seconds, printing the frame rate and drift.
    pub bench_s: Option<f64>,
    /// Samples per pixel of the 3-D view; `None` picks 4 on a GPU and 1 on a
    /// CPU (software) adapter, where 4× costs about 2.5× the frame time (measured).
    pub msaa: Option<u32>,
    /// Open the instructor station at start.
    pub instructor: bool,
    /// Where the sessions are recorded (`None`: `--no-record`).
    pub record_dir: Option<std::path::PathBuf>,
    /// The session is this exercise (its scenario is `scenario`): the briefing
    /// shows first, the objectives and the score follow it.
    pub exercise: Option<crate::drive::exercise::Exercise>,
    /// Who trains in the exercise, and the training record its attempt goes into.
    pub trainee: Option<sim_thread::Trainee>,
    /// Start from a recording: take over at a step (the session goes on live
    /// from the exact recorded state), or play it back with a timeline.
    pub from_recording: Option<sim_thread::FromRecording>,
    /// Time of day, floodlights and visibility at start (the panels change them).
    pub conditions: crate::gui::render::lighting::Conditions,
    /// Serve the instructor console beside the window, on this address with
    /// these tokens.
    #[cfg(feature = "server")]
    pub serve: Option<(std::net::SocketAddr, crate::serve::Tokens)>,
    /// Open on a session another process serves instead of running one:
    /// its state is drawn, the seat decides what is sent back.
    #[cfg(feature = "server")]
    pub connect: Option<remote::RemoteOptions>,
    /// The camera preset at start (default: overview).
    pub camera: Option<CameraPreset>,
    /// The window's size at start, pixels (default 1280 × 720).
    pub size: Option<(u32, u32)>,
}

/// Opens the window on `scenario` and runs until it is closed (or, with
/// `bench_s`, for that many seconds, then prints the frame rate and drift).
pub fn run(source: SceneSource, scenario: Scenario, opts: WindowOptions) -> Result<(), AppError> {
    if cfg!(target_os = "linux")
        && std::env::var_os("DISPLAY").is_none()
        && std::env::var_os("WAYLAND_DISPLAY").is_none()
    {
        return Err(AppError::NoDisplay);
    }
    let event_loop = EventLoop::new().map_err(|e| AppError::DisplayUnavailable(display_names(), winit_reason(&e)))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    // Ctrl-C or SIGTERM closes the window as its close button does: the
    // simulation thread stops and the recording is closed whole
    let interrupted = Arc::new(AtomicBool::new(false));
    let flag = interrupted.clone();
    let _ = ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed));
    let mut app = App {
        source,
        scenario,
        opts,
        running: None,
        error: None,
        interrupted,
    };
    event_loop
        .run_app(&mut app)
        .map_err(|e| AppError::Window(Box::new(e)))?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// The display variables that are set, as `NAME=value` (what the window tried to open).
/// winit's reason, without the source location it prefixes to OS errors
/// (`os error at FILE:LINE: …`), which means nothing to a user.
fn winit_reason(e: &winit::error::EventLoopError) -> String {
    let text = e.to_string();
    match (text.strip_prefix("os error at "), text.find(".rs:")) {
        (Some(_), Some(at)) => {
            let rest = &text[at + 4..];
            rest.split_once(": ").map_or(rest, |(_, why)| why).to_string()
        }
        _ => text,
    }
}

fn display_names() -> String {
    let set: Vec<String> = ["WAYLAND_DISPLAY", "DISPLAY"]
        .iter()
        .filter_map(|v| std::env::var(v).ok().map(|x| format!("{v}={x}")))
        .collect();
    set.join(" or ")
}

struct App {
    source: SceneSource,
    scenario: Scenario,
    opts: WindowOptions,
    running: Option<Running>,
    error: Option<AppError>,
    /// Set by Ctrl-C or SIGTERM: the window closes at the next pass.
    interrupted: Arc<AtomicBool>,
}

impl App {
    fn start(&mut self, el: &ActiveEventLoop) -> Result<Running, AppError> {
        let attrs = Window::default_attributes()
            .with_title(format!("gangway-sim — {}", self.scenario.name))
            .with_inner_size({
                let (w, h) = self.opts.size.unwrap_or((1280, 720));
                winit::dpi::PhysicalSize::new(w, h)
            });
        let window = Arc::new(el.create_window(attrs).map_err(|e| AppError::Window(Box::new(e)))?);
        let inst = instance();
        let surface = inst.create_surface(window.clone()).map_err(AppError::Surface)?;
        let (adapter, device, queue) = device(&inst, Some(&surface))?;
        let caps = surface.get_capabilities(&adapter);
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| AppError::Window("the surface offers no format".into()))?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            color_space: wgpu::SurfaceColorSpace::Auto,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
        };
        surface.configure(&device, &config);
        let scene = self.source.load(&self.scenario.vessel)?;
        let view = SceneView::new(&scene.model)?;
        let software = adapter.get_info().device_type == wgpu::DeviceType::Cpu;
        let msaa = self
            .opts
            .msaa
            .unwrap_or(if software { 1 } else { crate::gui::render::gpu::MSAA });
        let health = crate::gui::render::DeviceHealth::watch(&device);
        let renderer = Renderer::new(device, queue, format, &view.geometry, &view.sea, msaa);
        let inset_texture = renderer.inset_texture();
        #[cfg(feature = "server")]
        let remote = self.opts.connect.clone();
        #[cfg(not(feature = "server"))]
        let remote: Option<()> = None;
        // a remote window draws the served session: the operator's seat with
        // the trainee's panels, a viewer's and the deck's with none
        #[cfg(feature = "server")]
        let panels = match &remote {
            None => ui::Panels::All,
            Some(r) if r.seat == crate::serve::view::Seat::Operator => ui::Panels::Operator,
            Some(_) => ui::Panels::None,
        };
        #[cfg(not(feature = "server"))]
        let panels = ui::Panels::All;
        let sim = match remote {
            #[cfg(feature = "server")]
            Some(r) => {
                let local =
                    crate::drive::session::Session::load(self.scenario.clone(), &self.source, &Default::default())?;
                let template = crate::gui::ui::Status::from_session(&local, crate::gui::ui::VesselChoice::Scenario);
                window.set_title(&format!("gangway-sim — {} seat on {}", r.seat.name(), r.addr));
                remote::connect(&r, template)?
            }
            _ => sim_thread::spawn(
                self.source.clone(),
                self.scenario.clone(),
                self.opts.controller.clone(),
                self.opts.record_dir.clone(),
                self.opts.exercise.clone(),
                self.opts.trainee.clone(),
                self.opts.from_recording.take(),
            )?,
        };
        #[cfg(feature = "server")]
        let server = match self.opts.serve.take() {
            Some((addr, tokens)) => {
                let link = crate::serve::SessionLink {
                    records: self.opts.trainee.as_ref().map(|t| t.records.clone()),
                    ..crate::serve::SessionLink::of(&sim)
                };
                let s = crate::serve::Server::start(link, addr, tokens)?;
                print!("{}", s.banner());
                let _ = std::io::stdout().flush();
                Some(s)
            }
            None => None,
        };
        let egui_ctx = egui::Context::default();
        ui::headless::setup(&egui_ctx);
        let egui_state = egui_winit::State::new(
            egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            None,
        );
        let published = sim.latest();
        let motion = published.vessel.build()?;
        #[cfg(target_os = "linux")]
        let stick = crate::gui::joystick::Joystick::new(&scene.params.joystick)?;
        Ok(Running {
            window,
            surface,
            config,
            renderer,
            health,
            view,
            model: scene.model,
            motion,
            epoch: published.epoch,
            egui_ctx,
            egui_state,
            ui_state: {
                let mut u = UiState::new(&self.scenario.name);
                u.instructor.open = self.opts.instructor;
                u.conditions = self.opts.conditions;
                // the ripples and the CCTV inset each cost a software renderer
                // about a tenth of its frame (measured): there they start off
                u.conditions.ripples &= !software;
                u.show_cctv = !software && panels != ui::Panels::None;
                u.inset_texture = Some(inset_texture);
                u.camera = self.opts.camera.or(u.camera);
                u
            },
            panels,
            #[cfg(target_os = "linux")]
            stick,
            stick_axes: None,
            stick_lost: None,
            history: History::default(),
            sim,
            orbit: None,
            keys: HashSet::new(),
            modifiers: ModifiersState::empty(),
            joystick: [0.0; 3],
            drag: None,
            cursor: (0.0, 0.0),
            frames: 0,
            fps_since: Instant::now(),
            fps: 0.0,
            started: Instant::now(),
            total_frames: 0,
            frames_since_resize: 0,
            pending_textures: Default::default(),
            #[cfg(feature = "gamepad")]
            gamepad: gilrs::Gilrs::new().ok(),
            horn: horn::Horn::open(),
            #[cfg(feature = "server")]
            _server: server,
        })
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, el: &ActiveEventLoop) {
        if self.running.is_some() {
            return;
        }
        match self.start(el) {
            Ok(r) => self.running = Some(r),
            Err(e) => {
                self.error = Some(e);
                el.exit();
            }
        }
    }

    fn window_event(&mut self, el: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(r) = self.running.as_mut() else { return };
        let consumed = r.egui_state.on_window_event(&r.window, &event).consumed;
        match event {
            WindowEvent::CloseRequested => el.exit(),
            // a minimised window has size zero: keep the old surface until it comes back
            WindowEvent::Resized(size) if size.width > 0 && size.height > 0 => {
                r.config.width = size.width;
                r.config.height = size.height;
                r.surface.configure(&r.renderer.device, &r.config);
                r.frames_since_resize = 0;
            }
            WindowEvent::ModifiersChanged(m) => r.modifiers = m.state(),
            WindowEvent::KeyboardInput { event, .. } if !consumed || !r.egui_ctx.egui_wants_keyboard_input() => {
                if let PhysicalKey::Code(code) = event.physical_key {
                    if event.state == ElementState::Pressed {
                        if !event.repeat && r.key_pressed(code) {
                            el.exit();
                        }
                        r.keys.insert(code);
                    } else {
                        r.keys.remove(&code);
                    }
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                let (x, y) = (position.x, position.y);
                if let Some((button, last)) = r.drag {
                    let size = r.window.inner_size();
                    let (dx, dy) = ((x - last.0) as f32, (y - last.1) as f32);
                    r.ensure_orbit();
                    if let Some(o) = r.orbit.as_mut() {
                        if button == MouseButton::Left {
                            o.orbit(-dx * 0.005, dy * 0.005);
                        } else {
                            o.pan(dx / size.width.max(1) as f32, dy / size.height.max(1) as f32);
                        }
                    }
                    r.drag = Some((button, (x, y)));
                }
                r.cursor = (x, y);
            }
            WindowEvent::MouseInput { state, button, .. } => {
                if state == ElementState::Pressed && !consumed && !r.egui_ctx.egui_wants_pointer_input() {
                    r.drag = Some((button, r.cursor));
                } else if state == ElementState::Released {
                    r.drag = None;
                }
            }
            WindowEvent::MouseWheel { delta, .. } if !consumed && !r.egui_ctx.egui_wants_pointer_input() => {
                let lines = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                r.ensure_orbit();
                if let Some(o) = r.orbit.as_mut() {
                    o.zoom(0.9f32.powf(lines));
                }
            }
            WindowEvent::RedrawRequested => {
                if let Some(problem) = r.health.problem() {
                    self.error = Some(AppError::Gpu(problem));
                    el.exit();
                    return;
                }
                r.frame();
                if let Some(limit) = self.opts.bench_s {
                    let wall = r.started.elapsed().as_secs_f64();
                    if wall >= limit {
                        let p = r.sim.latest();
                        // (a closed stdout loses only this line)
                        let _ = writeln!(
                            std::io::stdout().lock(),
                            "window bench: {:.1} FPS over {:.1} s at {}x{} ({} frames, {} since the last resize); simulation drift against wall time {:+.2} % (speed {}x)",
                            r.total_frames as f64 / wall,
                            wall,
                            r.config.width,
                            r.config.height,
                            r.total_frames,
                            r.frames_since_resize,
                            p.status.drift_pct,
                            p.status.speed
                        );
                        el.exit();
                    }
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, el: &ActiveEventLoop) {
        if self.interrupted.load(Ordering::Relaxed) {
            el.exit();
            return;
        }
        if let Some(r) = &self.running {
            r.window.request_redraw();
        }
    }
}
