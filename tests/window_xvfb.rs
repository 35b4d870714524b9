//! The real window under Xvfb survives what a desktop does to it: shrunk to
//! a single pixel, unmapped (what minimising does to an X window) and mapped
//! again, then resized. It must keep running, reconfigure
//! its surface (Vulkan reports the old swapchain outdated) and draw again at the
//! new size. Needs Xvfb and xdotool, so the tests are ignored by a plain
//! `cargo test`: `scripts/test.sh` runs them with `--ignored` where the tools
//! are, and fails in CI where they are not.
#![cfg(feature = "gui")]

mod scratch;
#[cfg(feature = "server")]
mod served;
use scratch::scratch;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn have(tool: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

fn xdotool(display: &str, args: &[&str]) -> Option<String> {
    let out = Command::new("xdotool")
        .env("DISPLAY", display)
        .args(args)
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// One window at a time: the tests share two cores, and one measures a
/// frame rate that a second window beside it would halve.
static ONE_WINDOW: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn one_window() -> std::sync::MutexGuard<'static, ()> {
    ONE_WINDOW.lock().unwrap_or_else(|p| p.into_inner())
}

struct Kill(std::process::Child);
impl Drop for Kill {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// An X server of our own, ended with SIGTERM so that it removes its lock
/// file and socket (a killed one leaves them, and its display number then
/// looks taken to the next server).
struct Xvfb {
    server: std::process::Child,
    display: String,
}
impl Drop for Xvfb {
    fn drop(&mut self) {
        let pid = self.server.id().to_string();
        let _ = Command::new("kill").args(["-TERM", &pid]).status();
        let start = Instant::now();
        while self.server.try_wait().ok().flatten().is_none() {
            if start.elapsed() > Duration::from_secs(5) {
                let _ = self.server.kill();
                break;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        let _ = self.server.wait();
    }
}

/// Xvfb on a display it picks itself among the free ones (`-displayfd`: it
/// writes the number once it accepts clients), with no server reset when its
/// last client leaves (`-noreset`: a reset between the readiness check and
/// the window's connection refuses the window).
fn xvfb() -> Xvfb {
    use std::io::BufRead;
    let mut server = Command::new("Xvfb")
        .args(["-displayfd", "1", "-noreset", "-nolisten", "tcp"])
        .args(["-screen", "0", "1280x720x24"])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("Xvfb starts");
    let mut line = String::new();
    let read = std::io::BufReader::new(server.stdout.take().expect("Xvfb's stdout")).read_line(&mut line);
    let number = line.trim().to_string();
    let display = format!(":{number}");
    let xvfb = Xvfb { server, display };
    assert!(
        read.is_ok() && !number.is_empty() && number.bytes().all(|b| b.is_ascii_digit()),
        "Xvfb gave no display number: {line:?}"
    );
    let start = Instant::now();
    while xdotool(&xvfb.display, &["getdisplaygeometry"]).is_none() {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "Xvfb on {} answers no client",
            xvfb.display
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    xvfb
}

/// What `child` wrote to its stderr (once it has ended or been killed).
fn stderr_of(child: &mut std::process::Child) -> String {
    let mut err = String::new();
    if let Some(mut e) = child.stderr.take() {
        use std::io::Read;
        let _ = e.read_to_string(&mut err);
    }
    err
}

/// The id of the first window named gangway-sim on `display`, once it shows
/// (within `limit`); `what` names the window in the failure, with the
/// program's stderr, when it does not.
fn wait_for_window(display: &str, child: &mut Kill, limit: Duration, what: &str) -> String {
    let start = Instant::now();
    loop {
        if let Some(w) = xdotool(display, &["search", "--name", "gangway-sim"]) {
            if let Some(first) = w.lines().next() {
                return first.to_string();
            }
        }
        if start.elapsed() > limit || child.0.try_wait().ok().flatten().is_some() {
            let _ = child.0.kill();
            panic!("{what}; its stderr:\n{}", stderr_of(&mut child.0));
        }
        std::thread::sleep(Duration::from_millis(200));
    }
}

/// The whole screen of `display`, grabbed with ImageMagick's `import` into `path`.
fn grab_screen(display: &str, path: &std::path::Path) -> image::RgbImage {
    let grabbed = Command::new("import")
        .args(["-display", display, "-window", "root"])
        .arg(path)
        .status()
        .expect("import runs");
    assert!(grabbed.success(), "import grabbed the screen");
    image::open(path).expect("a PNG").to_rgb8()
}

/// SIGTERM, as a desktop's logout or `kill` sends it; the window must close
/// within 15 s. Its exit status and stderr.
fn sigterm_and_wait(child: &mut Kill) -> (std::process::ExitStatus, String) {
    let pid = child.0.id().to_string();
    assert!(Command::new("kill").args(["-TERM", &pid]).status().unwrap().success());
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.0.try_wait().unwrap() {
            break s;
        }
        assert!(
            start.elapsed() < Duration::from_secs(15),
            "SIGTERM did not close the window"
        );
        std::thread::sleep(Duration::from_millis(100));
    };
    (status, stderr_of(&mut child.0))
}

/// The program, to run under the X server `display` with its runtime folder
/// `rt` (no Wayland, so winit takes X), stdout and stderr piped.
fn gangway_on(display: &str, rt: &std::path::Path) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_gangway-sim"));
    cmd.env("DISPLAY", display)
        .env_remove("WAYLAND_DISPLAY")
        .env("XDG_RUNTIME_DIR", rt)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    cmd
}

/// A folder only this user may enter (what XDG_RUNTIME_DIR must be).
fn private_dir(dir: &std::path::Path) {
    std::fs::create_dir_all(dir).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(dir, std::fs::Permissions::from_mode(0o700)).unwrap();
    }
}

#[test]
#[ignore = "needs Xvfb and xdotool: scripts/test.sh runs it where they are, and fails in CI where they are not"]
fn the_window_survives_being_shrunk_minimised_restored_and_resized() {
    let _one = one_window();
    assert!(
        have("Xvfb") && have("xdotool"),
        "the window test needs Xvfb and xdotool (scripts/test.sh installs xvfb and xdotool)"
    );
    let xvfb = xvfb();
    let display = xvfb.display.clone();
    let scratch = scratch("xvfb");
    let rt = scratch.join("rt");
    private_dir(&rt);
    let child = gangway_on(&display, &rt)
        .args(["window", "amc", "--bench", "14", "--no-record"])
        .spawn()
        .expect("the window starts");
    let mut child = Kill(child);
    let wid = wait_for_window(
        &display,
        &mut child,
        Duration::from_secs(20),
        "the window did not appear",
    );
    std::thread::sleep(Duration::from_secs(2));
    let step = |args: &[&str]| {
        let mut a = args.to_vec();
        a.insert(1, wid.as_str());
        xdotool(&display, &a).unwrap_or_else(|| panic!("xdotool {a:?}"));
        std::thread::sleep(Duration::from_millis(800));
    };
    // X has no zero-sized window: one pixel is the smallest a desktop makes
    step(&["windowsize", "1", "1"]);
    step(&["windowunmap"]);
    step(&["windowmap"]);
    step(&["windowsize", "640", "360"]);
    let out = std::mem::replace(&mut child.0, Command::new("true").spawn().unwrap())
        .wait_with_output()
        .expect("the window ends");
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(out.status.success(), "exit {:?}\n{stdout}\n{stderr}", out.status);
    assert!(!stderr.contains("panicked"), "{stderr}");
    // it drew on at the new size, after every change
    let line = stdout
        .lines()
        .find(|l| l.starts_with("window bench:"))
        .unwrap_or_else(|| panic!("no bench line: {stdout}\n{stderr}"));
    eprintln!("{line}");
    assert!(line.contains("at 640x360"), "{line}");
    let since: u64 = line
        .split(", ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{line}"));
    assert!(since >= 3, "frames after the last resize: {line}");
}

/// The README's first command as a user runs it: the bare binary, no
/// arguments, on a display. It opens the default scene, draws it (a screen
/// grab is not one colour), and a SIGTERM closes it cleanly with its
/// recording ended whole. Needs Xvfb, xdotool and ImageMagick's `import`.
#[test]
#[ignore = "needs Xvfb, xdotool and ImageMagick: scripts/test.sh runs it where they are, and fails in CI where they are not"]
fn the_bare_command_draws_the_default_scene_and_ends_cleanly_on_sigterm() {
    let _one = one_window();
    assert!(
        have("Xvfb") && have("xdotool") && have("import"),
        "the bare-command test needs Xvfb, xdotool and ImageMagick (scripts/test.sh installs xvfb, xdotool and imagemagick)"
    );
    let xvfb = xvfb();
    let display = xvfb.display.clone();
    let dir = scratch("bare");
    private_dir(&dir.join("rt"));
    // exactly as the README gives it: the binary and nothing else
    let child = gangway_on(&display, &dir.join("rt"))
        .current_dir(&dir)
        .spawn()
        .expect("the binary starts");
    let mut child = Kill(child);
    wait_for_window(
        &display,
        &mut child,
        Duration::from_secs(30),
        "the bare command opened no window",
    );
    // a few seconds of frames, then a grab of the screen
    std::thread::sleep(Duration::from_secs(4));
    let img = grab_screen(&display, &dir.join("screen.png"));
    let mut counts = std::collections::HashMap::new();
    for p in img.pixels() {
        *counts.entry(p.0).or_insert(0u64) += 1;
    }
    let total = (img.width() * img.height()) as u64;
    let most = counts.values().copied().max().unwrap_or(0);
    assert!(
        counts.len() > 200 && most < total * 6 / 10,
        "the screen is nearly one colour: {} colours, the commonest {most} of {total} pixels",
        counts.len()
    );
    // SIGTERM, as a desktop's logout or `kill` sends it
    let (status, err) = sigterm_and_wait(&mut child);
    assert!(status.success(), "exit {status:?} on SIGTERM; stderr:\n{err}");
    assert!(!err.contains("panicked"), "{err}");
    // its recording of the default scene is closed whole
    let recs: Vec<_> = std::fs::read_dir(dir.join("recordings"))
        .expect("the session was recorded")
        .flatten()
        .map(|e| e.path())
        .collect();
    assert_eq!(recs.len(), 1, "{recs:?}");
    let text = std::fs::read_to_string(&recs[0]).unwrap();
    assert!(
        text.contains("\"scenario_name\":\"demo\""),
        "the default scene: {}",
        &text[..200.min(text.len())]
    );
    let last = text.lines().last().unwrap_or("");
    assert!(last.starts_with("{\"end_step\":"), "ended whole: {last}");
}

#[cfg(feature = "server")]
/// `window --bench S [--serve …]` under its own Xvfb, with `viewers`
/// consoles reading the state stream meanwhile: (FPS, the bench line).
fn window_fps(serve: bool, viewers: usize) -> (f64, String) {
    use std::io::BufRead;
    let xvfb = xvfb();
    let dir = scratch("serve-window");
    let rt = dir.join("rt");
    private_dir(&rt);
    let token = "instructor-token-for-the-window-test";
    std::fs::write(
        dir.join("tokens.toml"),
        format!(
            "instructor = \"{token}\"\noperator = \"operator-token-0123456\"\nviewer = \"viewer-token-0123456789\"\n"
        ),
    )
    .unwrap();
    let mut cmd = gangway_on(&xvfb.display, &rt);
    cmd.args(["window", "amc", "--bench", "12", "--no-record"]);
    if serve {
        cmd.args(["--serve", "127.0.0.1:0", "--token-file", "tokens.toml"]);
    }
    let mut child = Kill(
        cmd.current_dir(&*dir)
            .stderr(Stdio::null())
            .spawn()
            .expect("the window starts"),
    );
    let (tx, rx) = std::sync::mpsc::channel::<String>();
    let out = child.0.stdout.take().unwrap();
    std::thread::spawn(move || {
        for line in std::io::BufReader::new(out).lines().map_while(Result::ok) {
            let _ = tx.send(line);
        }
    });
    let mut readers = Vec::new();
    let mut bench = None;
    let until = Instant::now() + Duration::from_secs(60);
    while bench.is_none() && Instant::now() < until {
        let Ok(line) = rx.recv_timeout(Duration::from_secs(1)) else {
            continue;
        };
        if line.starts_with("window bench:") {
            bench = Some(line);
        } else if let Some(url) = line.split_whitespace().find(|w| w.contains(token)) {
            // the console beside the window serves its state, and the viewers connect
            let addr = url.trim_start_matches("http://").split('/').next().unwrap().to_string();
            let state = {
                use std::io::{Read, Write};
                let mut s = std::net::TcpStream::connect(&addr).unwrap();
                write!(
                    s,
                    "GET /state?token={token} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n"
                )
                .unwrap();
                let mut text = String::new();
                s.read_to_string(&mut text).unwrap();
                text
            };
            assert!(
                state.starts_with("HTTP/1.1 200") && state.contains("\"scenario\":\"amc\""),
                "{state}"
            );
            for _ in 0..viewers {
                let addr = addr.clone();
                readers.push(std::thread::spawn(move || {
                    let stream = std::net::TcpStream::connect(&addr).unwrap();
                    stream.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
                    let url = format!("ws://{addr}/ws?token={token}");
                    let (mut ws, _) = tungstenite::client(url.as_str(), stream).unwrap();
                    let mut frames = 0u32;
                    while ws.read().is_ok() {
                        frames += 1;
                    }
                    frames
                }));
            }
        }
    }
    let bench = bench.expect("the window's bench line");
    let frames: Vec<u32> = readers.into_iter().map(|r| r.join().unwrap()).collect();
    assert!(
        frames.iter().all(|&n| n > 100),
        "every viewer got the stream: {frames:?}"
    );
    let fps: f64 = bench
        .trim_start_matches("window bench: ")
        .split(' ')
        .next()
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("{bench}"));
    (fps, bench)
}

#[cfg(feature = "server")]
/// The console beside the window: it serves the session's state, and twenty
/// viewers on it leave the window's frame rate within 10 % of none. A
/// software renderer's frame rate on a shared 2-core machine drifts by up
/// to 15 % between two runs of the same case, more than the 10 % asked, so
/// no single pair of runs can judge it. The two cases alternate five times,
/// each served run is set against the lone run just before it, and the
/// median of the five ratios is judged: two lucky or unlucky runs cannot
/// decide, while a real cost shows in most pairs.
#[test]
#[ignore = "needs Xvfb and xdotool: scripts/test.sh runs it where they are, and fails in CI where they are not"]
fn twenty_console_viewers_leave_the_windows_frame_rate_within_ten_percent() {
    let _one = one_window();
    assert!(have("Xvfb"), "the window test needs Xvfb");
    const PAIRS: usize = 5;
    let mut ratios = Vec::new();
    for _ in 0..PAIRS {
        let (alone, a) = window_fps(false, 0);
        let (served, b) = window_fps(true, 20);
        eprintln!("alone: {a}\nwith 20 viewers: {b}");
        ratios.push(served / alone);
    }
    eprintln!("served / alone, pair by pair: {ratios:.3?}");
    ratios.sort_by(f64::total_cmp);
    let median = ratios[PAIRS / 2];
    assert!(
        median >= 0.9,
        "with 20 viewers the window draws {:.1} % of its lone frame rate (the median of {ratios:.3?})",
        100.0 * median
    );
}

#[cfg(feature = "server")]
#[test]
#[ignore = "needs Xvfb, xdotool and ImageMagick: scripts/test.sh runs it where they are, and fails in CI where they are not"]
fn a_remote_window_draws_the_served_session_and_its_operators_keys_reach_it() {
    use gangway_sim::serve::{remote::RemoteView, view::Seat};
    let _one = one_window();
    assert!(
        have("Xvfb") && have("xdotool") && have("import"),
        "the remote window test needs Xvfb, xdotool and ImageMagick"
    );
    let served = served::Served::start("amc", 120.0);
    let xvfb = xvfb();
    let display = xvfb.display.clone();
    let dir = scratch("remote-window");
    private_dir(&dir.join("rt"));
    let child = gangway_on(&display, &dir.join("rt"))
        .args([
            "window",
            "--connect",
            &served.addr,
            "--token",
            served::token("operator"),
        ])
        .args(["--seat", "operator", "--camera", "side"])
        .current_dir(&dir)
        .spawn()
        .expect("the binary starts");
    let mut child = Kill(child);
    let id = wait_for_window(
        &display,
        &mut child,
        Duration::from_secs(30),
        "the remote window did not open",
    );
    std::thread::sleep(Duration::from_secs(3));
    let img = grab_screen(&display, &dir.join("screen.png"));
    let colours: std::collections::HashSet<_> = img.pixels().map(|p| p.0).collect();
    assert!(
        colours.len() > 200,
        "the remote window draws the scene: {} colours",
        colours.len()
    );
    // the operator's key 1 (joint mode) reaches the served session
    let mut watch = RemoteView::connect(&served.addr, served::token("viewer"), Seat::Viewer).expect("a viewer");
    assert_eq!(
        watch.next_frame().unwrap().sample.control.mode,
        gangway_sim::plant::control::Mode::Amc
    );
    xdotool(&display, &["windowfocus", "--sync", id.trim()]);
    xdotool(&display, &["key", "--window", id.trim(), "1"]);
    let until = Instant::now() + Duration::from_secs(10);
    let mut mode = gangway_sim::plant::control::Mode::Amc;
    while mode != gangway_sim::plant::control::Mode::Joint && Instant::now() < until {
        mode = watch.next_frame().expect("frames").sample.control.mode;
    }
    assert_eq!(
        mode,
        gangway_sim::plant::control::Mode::Joint,
        "the operator's seat switched the mode"
    );
    watch.close();
    let (status, err) = sigterm_and_wait(&mut child);
    assert!(status.success() && !err.contains("panicked"), "exit {status:?}: {err}");
    assert!(
        !dir.join("recordings").exists(),
        "a remote window records nothing of its own"
    );
    let (_, log) = served.stop();
    assert!(log.contains("took the operator seat"), "{log}");
}

/// Eight remote windows (viewers, 640 × 360, on the software renderer) on
/// one served session: the session keeps its pace. One measurement on a
/// shared machine cannot judge 1 %, so windows of 20 s alone and with the
/// eight windows open alternate three times, and the medians are judged:
/// the pace with the windows within 1 % of wall time, and within 1 % of the
/// pace alone just before.
#[cfg(feature = "server")]
#[test]
#[ignore = "needs Xvfb and xdotool: scripts/test.sh runs it where they are, and fails in CI where they are not"]
fn eight_remote_windows_leave_the_sessions_pace_within_one_percent() {
    const WINDOWS: usize = 8;
    const PAIRS: usize = 3;
    const WINDOW_S: f64 = 20.0;
    let _one = one_window();
    assert!(have("Xvfb") && have("xdotool"), "needs Xvfb and xdotool");
    let served = served::Served::start("amc", PAIRS as f64 * (2.0 * WINDOW_S + 90.0) + 60.0);
    let xvfb = xvfb();
    let display = xvfb.display.clone();
    let dir = scratch("remote-eight");
    private_dir(&dir.join("rt"));
    let cameras = [
        "cctv", "overview", "side", "tip", "platform", "console", "operator", "overview",
    ];
    let (mut with, mut ratios) = (Vec::new(), Vec::new());
    for _ in 0..PAIRS {
        let alone = served::pace(&served, WINDOW_S);
        let mut windows: Vec<Kill> = cameras[..WINDOWS]
            .iter()
            .map(|camera| {
                let child = gangway_on(&display, &dir.join("rt"))
                    .args(["window", "--connect", &served.addr, "--token", served::token("viewer")])
                    .args(["--camera", camera, "--size", "640x360", "--msaa", "1"])
                    .current_dir(&dir)
                    .stdout(Stdio::null())
                    .spawn()
                    .expect("the binary starts");
                Kill(child)
            })
            .collect();
        let until = Instant::now() + Duration::from_secs(60);
        loop {
            let open = xdotool(&display, &["search", "--name", "seat on"]).map_or(0, |w| w.lines().count());
            if open >= WINDOWS {
                break;
            }
            for w in &mut windows {
                assert!(
                    w.0.try_wait().unwrap().is_none(),
                    "a remote window ended: {}",
                    stderr_of(&mut w.0)
                );
            }
            assert!(
                Instant::now() < until,
                "{open} of {WINDOWS} remote windows opened in 60 s"
            );
            std::thread::sleep(Duration::from_millis(500));
        }
        let pace = served::pace(&served, WINDOW_S);
        let mut ws = served.ws(served::token("instructor")).expect("the console");
        served::next(&mut ws, "hello");
        let seats = served::next(&mut ws, "state")["frame"]["clients"]
            .as_array()
            .map_or(0, |c| c.len());
        assert!(seats > WINDOWS, "every window holds its seat: {seats} clients");
        drop(ws);
        drop(windows);
        eprintln!("pace alone {alone:.4}, with {WINDOWS} remote windows {pace:.4}");
        with.push(pace);
        ratios.push(pace / alone);
        // the windows gone before the next lone window
        std::thread::sleep(Duration::from_secs(2));
    }
    served::judge_pace(with, ratios, &format!("{WINDOWS} remote windows"));
    served.stop();
}
