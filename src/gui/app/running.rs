//! The window while it is open: its surface and renderer, the simulation's
//! handle, the panels' state and the input in progress; each frame drawn.

use super::*;

pub(super) struct Running {
    /// The instructor console's server, while the window is open.
    #[cfg(feature = "server")]
    pub(super) _server: Option<crate::serve::Server>,
    pub(super) window: Arc<Window>,
    pub(super) surface: wgpu::Surface<'static>,
    pub(super) config: wgpu::SurfaceConfiguration,
    pub(super) renderer: Renderer,
    /// A lost device or an uncaptured GPU error, once one happens.
    pub(super) health: crate::gui::render::DeviceHealth,
    pub(super) view: SceneView,
    pub(super) model: Model,
    pub(super) motion: Box<dyn VesselMotion>,
    pub(super) epoch: u64,
    pub(super) egui_ctx: egui::Context,
    pub(super) egui_state: egui_winit::State,
    pub(super) ui_state: UiState,
    pub(super) history: History,
    /// Which panels are drawn (a remote seat's, or none).
    pub(super) panels: ui::Panels,
    /// The operator's joystick (evdev), its axes at the last poll, and the
    /// stick that went and has not come back.
    #[cfg(target_os = "linux")]
    pub(super) stick: crate::gui::joystick::Joystick,
    pub(super) stick_axes: Option<[f64; 3]>,
    pub(super) stick_lost: Option<String>,
    pub(super) sim: SimHandle,
    pub(super) orbit: Option<OrbitCamera>,
    pub(super) keys: HashSet<KeyCode>,
    pub(super) modifiers: ModifiersState,
    pub(super) joystick: [f64; 3],
    pub(super) drag: Option<(MouseButton, (f64, f64))>,
    pub(super) cursor: (f64, f64),
    pub(super) frames: u32,
    pub(super) fps_since: Instant,
    pub(super) fps: f32,
    pub(super) started: Instant,
    pub(super) total_frames: u64,
    /// Frames drawn since the surface last changed size (the bench reports it:
    /// drawing resumed after a resize, a minimise or a lost surface).
    pub(super) frames_since_resize: u64,
    /// Panel texture changes of frames that could not be drawn.
    pub(super) pending_textures: egui::TexturesDelta,
    #[cfg(feature = "gamepad")]
    pub(super) gamepad: Option<gilrs::Gilrs>,
    /// The alarm horn (feature `horn` and an audio device).
    pub(super) horn: Option<horn::Horn>,
}

impl Running {
    pub(super) fn send(&self, c: Command) {
        let _ = self.sim.commands.send(c);
    }

    /// The joystick's axes, buttons and plugging: a stick that goes is the
    /// session's operator-input alarm (its axes centred), one that comes
    /// back clears it.
    #[cfg(target_os = "linux")]
    pub(super) fn poll_stick(&mut self) {
        use crate::gui::joystick::StickEvent;
        let (axes, events) = self.stick.poll();
        self.stick_axes = axes;
        for e in events {
            match e {
                StickEvent::Connected(device) => {
                    if self.stick_lost.take().is_some() {
                        self.send(Command::Session(Action::OperatorInput {
                            connected: true,
                            device,
                        }));
                    }
                }
                StickEvent::Lost(device) => {
                    self.stick_lost = Some(device.clone());
                    self.send(Command::Session(Action::OperatorInput {
                        connected: false,
                        device,
                    }));
                }
                StickEvent::Action(a) => self.send(Command::Session(a)),
            }
        }
    }

    /// Switches from a preset to the mouse's orbit camera, seeing the same view.
    pub(super) fn ensure_orbit(&mut self) {
        if self.orbit.is_none() {
            let p = self.sim.latest();
            let s = &p.status.sample;
            let preset = self.ui_state.camera.unwrap_or(CameraPreset::Overview);
            let rig = CameraRig::new(&self.model, &SceneView::world_from_vessel(s), &s.joints.position);
            let cam = preset.camera(&rig);
            self.orbit = Some(OrbitCamera::from_camera(&cam));
            self.ui_state.camera = None;
        }
    }

    pub(super) fn frame(&mut self) {
        let published = self.sim.latest();
        if published.epoch != self.epoch {
            if let Ok(m) = published.vessel.build() {
                self.motion = m;
            }
            self.epoch = published.epoch;
            self.history.clear();
        }
        while let Ok(s) = self.sim.samples.try_recv() {
            self.history.push(s);
        }
        #[cfg(target_os = "linux")]
        self.poll_stick();
        let axes = self.joystick_axes(published.status.sample.control.mode);
        if axes != self.joystick {
            self.joystick = axes;
            self.send(Command::Session(Action::Joystick(axes)));
        }
        let mut status = published.status.clone();
        status.fps = self.fps;
        if let Some(h) = self.horn.as_mut() {
            h.set(status.sample.control.safety.horn);
        }
        #[cfg(target_os = "linux")]
        {
            status.gamepad = self.stick.name().map(String::from);
        }
        #[cfg(feature = "gamepad")]
        {
            status.gamepad = self
                .gamepad
                .as_ref()
                .and_then(|g| g.gamepads().next().map(|(_, p)| p.name().to_string()));
        }
        let sample = status.sample;
        let camera = match (&self.orbit, self.ui_state.camera) {
            (Some(o), _) => {
                let c = o.camera();
                Box::new(move |_: &CameraRig| c) as Box<dyn FnOnce(&CameraRig) -> _>
            }
            (None, p) => {
                let p = p.unwrap_or(CameraPreset::Overview);
                Box::new(move |rig: &CameraRig| p.camera(rig))
            }
        };
        let mut frame = self.view.frame(
            &self.model,
            self.motion.as_ref(),
            &sample,
            &self.ui_state.conditions,
            camera,
        );
        self.ui_state.view_camera = Some(frame.camera);
        // the panels
        let input = self.egui_state.take_egui_input(&self.window);
        let (ui_state, history) = (&mut self.ui_state, &self.history);
        let mut cmds = Vec::new();
        let panels = self.panels;
        let mut out = self.egui_ctx.run_ui(input, |ui| match panels {
            ui::Panels::All => cmds = ui::draw(ui, ui_state, &status, history),
            ui::Panels::Operator => cmds = ui::operator::draw(ui, ui_state, &status, history),
            ui::Panels::None => {}
        });
        if self.ui_state.camera.is_some() {
            self.orbit = None;
        }
        for c in cmds {
            self.send(c);
        }
        self.egui_state
            .handle_platform_output(&self.window, out.platform_output);
        let ppp = out.pixels_per_point;
        frame.viewport = Some(ui::headless::central_viewport(
            &self.ui_state,
            (self.config.width, self.config.height),
            ppp,
        ));
        // the CCTV feed at every second frame (the inset keeps the last image between)
        if self.total_frames.is_multiple_of(2) {
            frame.set_inset(ui::view::inset_size_px(&self.ui_state, ppp));
        }
        let primitives = self.egui_ctx.tessellate(out.shapes, ppp);
        let textures = std::mem::take(&mut out.textures_delta);
        let texture = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t) | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            other => {
                // outdated or lost: reconfigure; timeout or occluded: try the next frame.
                // The panel textures are kept for that frame.
                if matches!(
                    other,
                    wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost
                ) {
                    self.surface.configure(&self.renderer.device, &self.config);
                }
                self.pending_textures.append(textures);
                return;
            }
        };
        let mut all = std::mem::take(&mut self.pending_textures);
        all.append(textures);
        let target = texture.texture.create_view(&Default::default());
        self.renderer.render(
            &target,
            (self.config.width, self.config.height),
            &frame.input(),
            Some(UiPaint {
                primitives: &primitives,
                textures: all,
                pixels_per_point: ppp,
                backdrop: ui::backdrop(&self.egui_ctx),
            }),
        );
        self.window.pre_present_notify();
        self.renderer.queue.present(texture);
        self.frames += 1;
        self.total_frames += 1;
        self.frames_since_resize += 1;
        let el = self.fps_since.elapsed().as_secs_f32();
        if el >= 1.0 {
            self.fps = self.frames as f32 / el;
            self.frames = 0;
            self.fps_since = Instant::now();
        }
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        // texture changes of undrawn frames are of no use once the window is gone
        self.pending_textures.clear();
    }
}
