//! Screenshot tests on the software GPU (Mesa's lavapipe, which the test command
//! installs): golden images compared with a stated tolerance, and semantic
//! checks that a blank or wrong image cannot pass — the kinematics says where
//! the tip, the booms and the platform are, and those pixels must have their
//! colours; the sky must be above and the sea below.
//!
//! Regenerate the goldens on purpose with
//! `GANGWAY_UPDATE_GOLDENS=1 cargo test --test screenshot` (then look at them).
#![cfg(feature = "gui")]

mod images;

use gangway_sim::drive::scenario::Scenario;
use gangway_sim::gui::render::lighting::{Conditions, Floodlights, TimeOfDay};
use gangway_sim::gui::render::CameraPreset;
use gangway_sim::gui::screenshot::{screenshot, Shot, ShotOptions};
use gangway_sim::model::kinematics::link_poses_in_world;
use image::{Rgba, RgbaImage};
use nalgebra::Point3;
use std::path::PathBuf;

fn shot(scenario: &Scenario, time_s: f64, camera: CameraPreset, size: (u32, u32), ui: bool) -> Shot {
    shot_in(scenario, time_s, camera, size, ui, Conditions::default())
}

fn shot_in(
    scenario: &Scenario,
    time_s: f64,
    camera: CameraPreset,
    size: (u32, u32),
    ui: bool,
    conditions: Conditions,
) -> Shot {
    let opts = ShotOptions {
        time_s,
        camera,
        size,
        ui,
        controller: None,
        msaa: 4,
        scene: Default::default(),
        conditions,
        cctv_inset: true,
    };
    screenshot(scenario, &opts).unwrap_or_else(|e| panic!("rendering failed (is Mesa's lavapipe installed?): {e}"))
}

fn builtin(name: &str) -> Scenario {
    Scenario::load(name).unwrap()
}

// ---------------------------------------------------------------------------
// Goldens

use images::{difference, panel_outliers, MEAN_TOL, OUTLIER_FRACTION, PANEL_LEVEL, PANEL_MAX_PIXELS};

fn golden_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(format!("{name}.png"))
}

/// Compares a shot with its golden: the whole image at the default
/// tolerance, and, where the shot has panels, the panels' region at
/// [`PANEL_MAX_PIXELS`].
fn compare_golden(name: &str, s: &Shot) {
    let img = &s.image;
    let path = golden_path(name);
    if std::env::var_os("GANGWAY_UPDATE_GOLDENS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        img.save(&path).unwrap();
        eprintln!("wrote {}", path.display());
        return;
    }
    let golden = image::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (GANGWAY_UPDATE_GOLDENS=1 makes it)", path.display()))
        .to_rgba8();
    assert_eq!(golden.dimensions(), img.dimensions(), "{name}: size");
    let (mean, frac) = difference(&golden, img);
    let panels = panel_outliers(&golden, img, s.viewport_px);
    if mean > MEAN_TOL || frac > OUTLIER_FRACTION || panels > PANEL_MAX_PIXELS {
        let out = std::env::temp_dir().join(format!("gangway-{name}-actual.png"));
        let _ = img.save(&out);
        panic!(
            "{name}: differs from its golden (mean {mean:.3}/255, {:.3} % outliers, {panels} pixels of the panels off by over {PANEL_LEVEL}); the image is in {}",
            100.0 * frac,
            out.display()
        );
    }
    println!(
        "{name}: mean difference {mean:.3}/255, outliers {:.3} %, panels' outliers {panels}",
        100.0 * frac
    );
}

#[test]
fn golden_default_scene_at_rest() {
    let s = shot(&builtin("demo"), 0.0, CameraPreset::Overview, (320, 180), false);
    compare_golden("default-rest", &s);
}

#[test]
fn golden_amc_at_a_wave_crest() {
    // heave sin(2π t / 12) peaks at t = 3 s
    let s = shot(&builtin("amc"), 3.0, CameraPreset::Side, (320, 180), false);
    assert!(
        (s.sample.vessel.heave_m - 1.0).abs() < 1e-6,
        "crest: heave {}",
        s.sample.vessel.heave_m
    );
    compare_golden("amc-crest", &s);
}

#[test]
fn golden_bumper_in_contact() {
    let s = shot(&builtin("bumper"), 6.0, CameraPreset::TipCloseUp, (320, 180), false);
    assert!(
        s.sample.contact_force_n > 2000.0,
        "in contact: {} N",
        s.sample.contact_force_n
    );
    compare_golden("bumper-contact", &s);
}

#[test]
fn golden_console_view() {
    let s = shot(&builtin("amc"), 3.0, CameraPreset::Console, (480, 270), false);
    compare_golden("console", &s);
}

#[test]
fn golden_cctv_view() {
    let s = shot(&builtin("bumper"), 6.0, CameraPreset::Cctv, (480, 270), false);
    compare_golden("cctv", &s);
}

#[test]
fn golden_night_view() {
    let night = Conditions {
        time_of_day: TimeOfDay::Night,
        ..Default::default()
    };
    let s = shot_in(
        &builtin("bumper"),
        6.0,
        CameraPreset::Overview,
        (480, 270),
        false,
        night,
    );
    compare_golden("night", &s);
}

#[test]
fn golden_ui_panels() {
    let s = shot(&builtin("demo"), 2.0, CameraPreset::Overview, (960, 540), true);
    compare_golden("ui-panels", &s);
}

/// The panels' region check catches what the whole image's share lets
/// through: 40 ms later the 3-D view has barely moved, but the panels'
/// readouts (the time, the joints, the plots' ends) have changed.
#[test]
fn a_changed_readout_fails_the_panels_region_check() {
    let golden = image::open(golden_path("ui-panels")).unwrap().to_rgba8();
    let later = shot(&builtin("demo"), 2.04, CameraPreset::Overview, (960, 540), true);
    let panels = panel_outliers(&golden, &later.image, later.viewport_px);
    println!("{panels} pixels of the panels changed");
    assert!(panels > 4 * PANEL_MAX_PIXELS, "{panels} pixels of the panels changed");
    // the viewport is the 3-D view's: inside it nothing counts
    let [x, y, w, h] = later.viewport_px;
    assert!(
        w > 300 && h > 200 && x + w <= 960 && y + h <= 540,
        "{:?}",
        later.viewport_px
    );
}

// ---------------------------------------------------------------------------
// Semantic checks

fn pixel(img: &RgbaImage, (x, y): (f32, f32)) -> Rgba<u8> {
    let (x, y) = (x.round() as i64, y.round() as i64);
    assert!(
        x >= 0 && y >= 0 && (x as u32) < img.width() && (y as u32) < img.height(),
        "({x}, {y}) is outside the image"
    );
    *img.get_pixel(x as u32, y as u32)
}

fn is_yellow(p: Rgba<u8>) -> bool {
    p[0] > 140 && p[1] > 90 && (p[2] as i32) < (p[1] as i32) - 60
}
fn is_whitish(p: Rgba<u8>) -> bool {
    p[0] > 150 && p[1] > 150 && p[2] > 150
}
fn is_sky(p: Rgba<u8>) -> bool {
    p[2] > p[0] && p[2] > 120
}
fn is_sea(p: Rgba<u8>) -> bool {
    p[2] >= p[0] && (p[0] as u32 + p[1] as u32 + p[2] as u32) < 3 * 130
}

/// A point fixed in a link, in the world, for the shot's joints and vessel pose.
fn point_on(shot: &Shot, link: &str, local: [f64; 3]) -> Point3<f64> {
    let scene = gangway_sim::plant::scene::Scene::builtin(&gangway_sim::plant::vessel::VesselConfig::Still).unwrap();
    let model = &scene.model;
    let i = model.link_index(link).unwrap();
    let poses = link_poses_in_world(model, &shot.world_from_vessel, &shot.sample.joints.position);
    poses[i] * Point3::new(local[0], local[1], local[2])
}

#[test]
fn known_points_have_their_colours_where_the_kinematics_puts_them() {
    let size = (480, 270);
    let s = shot(&builtin("amc"), 3.0, CameraPreset::Side, size, false);
    let img = &s.image;
    let px = |p: Point3<f64>| s.camera.project(&p, size.0, size.1).expect("in front of the camera");
    // the telescopic boom's starboard face (yellow), the luffing boom's (white)
    let tele = pixel(img, px(point_on(&s, "tele_boom", [4.5, -0.45, 0.05])));
    assert!(is_yellow(tele), "telescopic boom: {tele:?}");
    let luff = pixel(img, px(point_on(&s, "luff_boom", [4.5, -0.55, 0.0])));
    assert!(is_whitish(luff), "luffing boom: {luff:?}");
    // the turbine tower (white) and its transition piece (yellow), fixed in the world
    let tower = pixel(img, px(Point3::new(16.29, -2.8, 12.0)));
    assert!(is_whitish(tower), "tower: {tower:?}");
    let tp = pixel(img, px(Point3::new(16.29, -3.0, -1.5)));
    assert!(is_yellow(tp), "transition piece: {tp:?}");
    // sky at the top, sea at the bottom
    let top = pixel(img, (size.0 as f32 * 0.15, 3.0));
    assert!(is_sky(top), "sky: {top:?}");
    let bottom = pixel(img, (size.0 as f32 * 0.8, size.1 as f32 - 3.0));
    assert!(is_sea(bottom), "sea: {bottom:?}");
}

#[test]
fn the_tip_close_up_centres_the_bumper() {
    let size = (320, 240);
    let s = shot(&builtin("bumper"), 6.0, CameraPreset::TipCloseUp, size, false);
    // the camera looks at the tip: it projects to the centre...
    let (x, y) = s.camera.project(&s.sample.tip_in_world, size.0, size.1).unwrap();
    assert!((x - 160.0).abs() < 0.5 && (y - 120.0).abs() < 0.5, "({x}, {y})");
    // ...and the black rubber bumper is just behind it, on the boom's end
    let bumper = point_on(&s, "tip", [-0.2, 0.0, 0.47]);
    let p = pixel(&s.image, s.camera.project(&bumper, size.0, size.1).unwrap());
    assert!((p[0] as u32 + p[1] as u32 + p[2] as u32) < 3 * 70, "bumper: {p:?}");
}

#[test]
fn the_image_changes_when_a_joint_moves_and_only_near_the_gangway() {
    let at = |luff_deg: f64| {
        let text = format!(
            "duration_s = 1.0\n[initial]\nslew_deg = 0.0\nluff_deg = {luff_deg}\ntelescope_m = 1.5\n[platform]\ncontact = false\n"
        );
        let sc = Scenario::from_toml(&text, "still.toml").unwrap();
        shot(&sc, 0.0, CameraPreset::Side, (320, 180), false)
    };
    let (a, b) = (at(0.0), at(12.0));
    let mut changed = 0;
    let (mut lo_x, mut hi_x) = (u32::MAX, 0);
    for (x, y, pa) in a.image.enumerate_pixels() {
        let pb = b.image.get_pixel(x, y);
        if (0..3).any(|c| pa[c].abs_diff(pb[c]) > 40) {
            changed += 1;
            lo_x = lo_x.min(x);
            hi_x = hi_x.max(x);
        }
    }
    assert!(changed > 300, "only {changed} pixels changed");
    // the change lies between the pedestal and the tip's two positions, not everywhere
    let xs: Vec<f32> = [&a, &b]
        .iter()
        .flat_map(|s| {
            [
                s.camera.project(&Point3::new(0.0, 0.0, 1.82), 320, 180).unwrap().0,
                s.camera.project(&s.sample.tip_in_world, 320, 180).unwrap().0,
            ]
        })
        .collect();
    let (min, max) = xs.iter().fold((f32::MAX, f32::MIN), |(l, h), v| (l.min(*v), h.max(*v)));
    assert!(
        lo_x as f32 >= min - 15.0 && hi_x as f32 <= max + 15.0,
        "changed x {lo_x}..{hi_x}, gangway {min}..{max}"
    );
}

#[test]
fn an_odd_width_reads_back_correctly() {
    // 301 px: rows are padded to 256 bytes in the readback
    let s = shot(&builtin("demo"), 0.0, CameraPreset::Side, (301, 151), false);
    assert_eq!(s.image.dimensions(), (301, 151));
    let top = pixel(&s.image, (150.0, 2.0));
    let right_top = pixel(&s.image, (299.0, 2.0));
    assert!(is_sky(top) && is_sky(right_top), "{top:?} {right_top:?}");
}

#[test]
fn bad_screenshot_options_are_refused() {
    let sc = builtin("demo");
    let bad = |time_s: f64, size: (u32, u32)| {
        screenshot(
            &sc,
            &ShotOptions {
                time_s,
                camera: CameraPreset::Overview,
                size,
                ui: false,
                controller: None,
                ..Default::default()
            },
        )
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default()
    };
    assert!(bad(-1.0, (64, 64)).contains("--time"));
    assert!(bad(0.0, (4, 64)).contains("--size"));
}

#[test]
fn the_traffic_light_shows_the_safety_state() {
    // the bumper scenario; a load-cell failure at 1 s raises an alarm (red) after 0.5 s
    let text = format!(
        "{}\n[[faults]]\nt_s = 1.0\nkind = \"load_cell_fail\"\n",
        include_str!("../assets/scenarios/bumper.toml")
    );
    let sc = Scenario::from_toml(&text, "bumper-fault.toml").unwrap();
    let size = (480, 270);
    let lamp_pixel = |t: f64| {
        let s = shot(&sc, t, CameraPreset::Side, size, false);
        let scene =
            gangway_sim::plant::scene::Scene::builtin(&gangway_sim::plant::vessel::VesselConfig::Still).unwrap();
        let poses = link_poses_in_world(&scene.model, &s.world_from_vessel, &s.sample.joints.position);
        let lamp = gangway_sim::gui::render::traffic_light_in_world(&scene.model, &poses);
        let p = s.camera.project(&lamp, size.0, size.1).expect("in front of the camera");
        (pixel(&s.image, p), s.sample.control.safety.state)
    };
    let (green, state) = lamp_pixel(0.5);
    assert_eq!(state.light(), gangway_sim::plant::safety::TrafficLight::Green);
    let (r, g, b) = (green[0] as i32, green[1] as i32, green[2] as i32);
    assert!(g > 150 && g > r + 60 && g > b + 60, "green lamp: {green:?}");
    let (red, state) = lamp_pixel(2.5);
    assert_eq!(
        state.light(),
        gangway_sim::plant::safety::TrafficLight::Red,
        "{state:?}"
    );
    let (r, g, b) = (red[0] as i32, red[1] as i32, red[2] as i32);
    assert!(r > 150 && r > g + 80 && r > b + 80, "red lamp: {red:?}");
}

#[test]
fn the_console_and_cctv_views_see_the_boom_and_the_bumper_where_the_kinematics_puts_them() {
    let size = (480, 270);
    let s = shot(&builtin("amc"), 3.0, CameraPreset::Console, size, false);
    let px = |s: &Shot, p: Point3<f64>| s.camera.project(&p, size.0, size.1).expect("in front of the camera");
    // from the console: the luffing boom's starboard handrail (yellow) beside the operator
    let rail = pixel(&s.image, px(&s, point_on(&s, "luff_boom", [1.5, -0.52, 1.47])));
    assert!(is_yellow(rail), "handrail: {rail:?}");
    // the console camera looks at the tip: it is in the middle of the picture
    let (x, y) = px(&s, s.sample.tip_in_world);
    assert!((x - 240.0).abs() < 0.5 && (y - 135.0).abs() < 0.5, "({x}, {y})");
    // the tip's camera sees the black bumper on the centre line, below the middle
    let c = shot(&builtin("bumper"), 6.0, CameraPreset::Cctv, size, false);
    let bumper = pixel(&c.image, px(&c, point_on(&c, "tip", [-0.2, 0.0, 0.5])));
    assert!(
        (bumper[0] as u32 + bumper[1] as u32 + bumper[2] as u32) < 3 * 60,
        "bumper: {bumper:?}"
    );
    // and the landing zone's striped band on the platform beside it: yellow and black along it
    let band: Vec<Rgba<u8>> = (-15..=15)
        .map(|k| pixel(&c.image, px(&c, Point3::new(9.29 + 0.3, 0.05 * k as f64, 1.7 + 0.22))))
        .collect();
    let yellow = band.iter().filter(|p| is_yellow(**p)).count();
    let black = band
        .iter()
        .filter(|p| (p[0] as u32 + p[1] as u32 + p[2] as u32) < 3 * 50)
        .count();
    assert!(
        yellow >= 6 && black >= 6,
        "landing zone: {yellow} yellow, {black} black of {}",
        band.len()
    );
}

/// Mean brightness of a 5 x 5 patch around a pixel.
fn brightness(img: &RgbaImage, (x, y): (f32, f32)) -> f64 {
    let mut sum = 0.0;
    for dy in -2..=2 {
        for dx in -2..=2 {
            let p = pixel(img, (x + dx as f32, y + dy as f32));
            sum += (p[0] as f64 + p[1] as f64 + p[2] as f64) / 3.0;
        }
    }
    sum / 25.0
}

#[test]
fn at_night_the_floodlights_light_the_walkway_and_the_emergency_lights_less() {
    let size = (480, 270);
    let at = |floodlights| {
        let c = Conditions {
            time_of_day: TimeOfDay::Night,
            floodlights,
            ..Default::default()
        };
        let s = shot_in(&builtin("amc"), 3.0, CameraPreset::Side, size, false, c);
        // the luffing boom's white side, lit from above and the side
        let p = s
            .camera
            .project(&point_on(&s, "luff_boom", [3.0, -0.55, 0.0]), size.0, size.1)
            .unwrap();
        brightness(&s.image, p)
    };
    let (on, low, off) = (at(Floodlights::Auto), at(Floodlights::Emergency), at(Floodlights::Off));
    assert!(off < 8.0, "unlit at night: {off}");
    assert!(
        on > 60.0 && on > low + 25.0 && low > off + 10.0,
        "on {on}, emergency {low}, off {off}"
    );
}

#[test]
fn fog_hides_the_transition_piece_and_clear_air_does_not() {
    let size = (320, 180);
    let tower = |visibility_m| {
        let c = Conditions {
            visibility_m,
            ..Default::default()
        };
        let s = shot_in(&builtin("amc"), 3.0, CameraPreset::Overview, size, false, c);
        let p = s
            .camera
            .project(&Point3::new(16.29, -3.0, -1.5), size.0, size.1)
            .unwrap();
        pixel(&s.image, p)
    };
    let (clear, fog) = (tower(1800.0), tower(25.0));
    // the tower is 40 m from the overview's eye: in 25 m visibility it is the fog's colour
    let d = |a: Rgba<u8>, b: Rgba<u8>| (0..3).map(|c| a[c].abs_diff(b[c]) as u32).sum::<u32>();
    let s = shot_in(
        &builtin("amc"),
        3.0,
        CameraPreset::Overview,
        size,
        false,
        Conditions {
            visibility_m: 25.0,
            ..Default::default()
        },
    );
    let sky = pixel(&s.image, (5.0, 5.0));
    assert!(
        d(fog, sky) < 40,
        "fogged transition piece {fog:?} against the haze {sky:?}"
    );
    assert!(is_yellow(clear), "the transition piece in clear air: {clear:?}");
    assert!(!is_yellow(fog), "the transition piece in fog: {fog:?}");
}

/// The panels are drawn without a fill of their own: the renderer clears the
/// target to the panels' ground (`ui::backdrop`). Their most common colour is
/// that ground, not the black of a plain clear, and the 3-D view between them
/// is not. (The plots' strip is mostly the plots' own darker ground.)
#[test]
fn the_panels_ground_is_the_renderers_clear() {
    let s = shot(&builtin("demo"), 2.0, CameraPreset::Overview, (1280, 720), true);
    let ctx = egui::Context::default();
    gangway_sim::gui::ui::headless::setup(&ctx);
    let ground = gangway_sim::gui::ui::backdrop(&ctx);
    let mode = |x0: u32, x1: u32, y0: u32, y1: u32| {
        let mut counts = std::collections::HashMap::new();
        for y in y0..y1 {
            for x in x0..x1 {
                *counts.entry(s.image.get_pixel(x, y).0).or_insert(0u32) += 1;
            }
        }
        counts
            .into_iter()
            .max_by_key(|(_, n)| *n)
            .map(|(c, _)| c)
            .expect("pixels")
    };
    let expect = [ground.r(), ground.g(), ground.b(), 255];
    assert_eq!(mode(0, 230, 0, 720), expect, "left (control) panel");
    assert_eq!(mode(1060, 1280, 0, 720), expect, "right (status) panel");
    assert_ne!(mode(300, 1000, 100, 400), expect, "the 3-D view");
}

fn is_orange(p: Rgba<u8>) -> bool {
    let (r, g, b) = (p[0] as f32, p[1] as f32, p[2] as f32);
    r > 120.0 && g < 0.75 * r && b < 0.35 * r
}

/// How many orange pixels lie within 1 pixel of `at`.
fn orange_near(img: &RgbaImage, (x, y): (f32, f32)) -> usize {
    let mut n = 0;
    for dy in -1..=1 {
        for dx in -1..=1 {
            n += usize::from(is_orange(pixel(img, (x + dx as f32, y + dy as f32))));
        }
    }
    n
}

#[test]
fn the_platforms_wind_sock_streams_downwind() {
    use gangway_sim::gui::render::wind_sock::{sock_axis_in_world, MAST_HEIGHT_M, ON_PLATFORM_M};
    use gangway_sim::plant::station::WindSample;
    let size = (1920, 1080);
    // a 12 m/s wind from the port quarter or the starboard bow: the sock is
    // straight out, across the overview camera's line of sight
    let at = |from_deg: f64| {
        let text = format!(
            "{}\n[station]\nwind_m_s = 12.0\nwind_from_deg = {from_deg}\ncurrent_m_s = 0.0\nseed = 3\n",
            include_str!("../assets/scenarios/bumper.toml")
        );
        let sc = Scenario::from_toml(&text, "windy.toml").unwrap();
        shot(&sc, 4.0, CameraPreset::Overview, size, false)
    };
    // the middle (orange) stripe's centre, 0.9 m along the sock from the mast's top
    let stripe = |s: &Shot, from_deg: f64| {
        let wind = s.sample.wind.expect("a station's wind in the sample");
        assert!(wind.speed_m_s > 7.7, "the sock streams out: {} m/s", wind.speed_m_s);
        let dir = sock_axis_in_world(&WindSample {
            from_rad: from_deg.to_radians(),
            ..wind
        });
        let [x, y, z] = ON_PLATFORM_M;
        let top = point_on(s, "platform", [x, y, z + MAST_HEIGHT_M]);
        s.camera.project(&(top + dir * 0.9), size.0, size.1).expect("in view")
    };
    let (quarter, bow) = (at(135.0), at(315.0));
    for (s, from, other) in [(&quarter, 135.0, 315.0), (&bow, 315.0, 135.0)] {
        let here = orange_near(&s.image, stripe(s, from));
        assert!(here > 0, "the sock downwind of a wind from {from}°: no orange pixel");
        let there = orange_near(&s.image, stripe(s, other));
        assert_eq!(there, 0, "no sock upwind of a wind from {from}°");
    }
}
