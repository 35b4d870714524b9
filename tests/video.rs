//! `gangway-sim video` and `compare --video` through the command line: the
//! file each encoder writes opened by a decoder that did not write it, the
//! frames agreeing with `run`'s trace, both presets in one frame, and a
//! playable file after Ctrl-C. They render on Mesa's lavapipe.
//!
//! The MP4 and the ffprobe checks need ffmpeg: they are `#[ignore]`d here and
//! run by scripts/test.sh where ffmpeg is (CI installs it).
#![cfg(feature = "gui")]

mod bin;
use bin::{gangway, gangway_with, text};
use image::AnimationDecoder;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};

/// The frames of an animated PNG, by the `image` crate's decoder.
fn apng_frames(path: &Path) -> Vec<image::RgbaImage> {
    let file = BufReader::new(std::fs::File::open(path).unwrap());
    let decoder = image::codecs::png::PngDecoder::new(file).unwrap();
    assert!(decoder.is_apng(), "{} is animated", path.display());
    decoder.apng().into_frames().map(|f| f.unwrap().into_buffer()).collect()
}

/// (codec, width, height, frames) of a video, as ffprobe counts them.
fn ffprobe(path: &Path) -> (String, u32, u32, u64) {
    let o = Command::new("ffprobe")
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args([
            "-show_entries",
            "stream=codec_name,width,height,nb_read_frames",
            "-of",
            "csv=p=0",
        ])
        .arg(path)
        .output()
        .expect("ffprobe runs (scripts/test.sh runs this test where it is)");
    assert!(o.status.success(), "{}", text(&o));
    let line = String::from_utf8(o.stdout).unwrap();
    let f: Vec<&str> = line.trim().split(',').collect();
    assert_eq!(f.len(), 4, "{line}");
    (
        f[0].into(),
        f[1].parse().unwrap(),
        f[2].parse().unwrap(),
        f[3].parse().unwrap(),
    )
}

const CLIP: [&str; 8] = ["video", "bumper", "--to", "2", "--fps", "10", "--size", "320x180"];

#[test]
fn the_builtin_format_writes_an_animated_png_of_the_frames_asked_for() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = CLIP.to_vec();
    args.extend(["--out", "clip.apng"]);
    let o = gangway(&args, dir.path());
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        text(&o).contains("clip.apng: animated PNG, 21 frames at 10 fps, 320x180"),
        "{}",
        text(&o)
    );
    let frames = apng_frames(&dir.path().join("clip.apng"));
    assert_eq!(frames.len(), 21);
    assert!(frames.iter().all(|f| f.dimensions() == (320, 180)));
    // the run moves: the last frame is not the first
    assert_ne!(frames[0], frames[20]);
}

#[test]
fn an_mp4_without_ffmpeg_falls_back_to_an_animated_png_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = CLIP.to_vec();
    args.extend(["--out", "clip.mp4"]);
    let o = gangway_with(&args, dir.path(), &[("GANGWAY_FFMPEG", "/nonexistent/ffmpeg")]);
    let out = text(&o);
    assert!(o.status.success(), "{out}");
    assert!(
        out.contains("no ffmpeg found ('/nonexistent/ffmpeg') for the MP4: wrote animated PNG instead"),
        "{out}"
    );
    assert!(!dir.path().join("clip.mp4").exists());
    assert_eq!(apng_frames(&dir.path().join("clip.apng")).len(), 21);
    // asked for by name, a missing ffmpeg is an error
    args.extend(["--encoder", "ffmpeg"]);
    let o = gangway_with(&args, dir.path(), &[("GANGWAY_FFMPEG", "/nonexistent/ffmpeg")]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("--encoder ffmpeg: no ffmpeg found"), "{}", text(&o));
}

#[test]
#[ignore = "needs ffmpeg and ffprobe: scripts/test.sh runs it where they are (CI installs them)"]
fn the_system_encoder_writes_an_mp4_that_ffprobe_opens_with_the_frames_and_size() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = CLIP.to_vec();
    args.extend(["--out", "clip.mp4"]);
    let o = gangway(&args, dir.path());
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("MP4 (H.264, by ffmpeg), 21 frames"), "{}", text(&o));
    assert_eq!(ffprobe(&dir.path().join("clip.mp4")), ("h264".into(), 320, 180, 21));
}

#[test]
#[ignore = "needs ffprobe: scripts/test.sh runs it where it is (CI installs it)"]
fn the_builtin_animated_png_opens_in_ffprobe_with_the_frames_and_size() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = CLIP.to_vec();
    args.extend(["--out", "clip.apng", "--encoder", "builtin"]);
    let o = gangway(&args, dir.path());
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(ffprobe(&dir.path().join("clip.apng")), ("apng".into(), 320, 180, 21));
}

/// A trace's rows without its header.
fn rows(csv: &str) -> Vec<String> {
    csv.lines().skip(1).map(str::to_string).collect()
}

#[test]
fn the_frames_are_the_instants_of_runs_trace_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut args = CLIP.to_vec();
    args.extend(["--out", "clip.apng", "--trace", "frames.csv", "--no-overlay"]);
    let o = gangway(&args, d);
    assert!(o.status.success(), "{}", text(&o));
    let o = gangway(
        &[
            "run",
            "bumper",
            "--duration",
            "2",
            "--sample-hz",
            "10",
            "--exact-trace",
            "--no-plots",
            "--out",
            "run",
        ],
        d,
    );
    assert!(o.status.success(), "{}", text(&o));
    let frames = std::fs::read_to_string(d.join("frames.csv")).unwrap();
    let run = std::fs::read_to_string(d.join("run/trace.csv")).unwrap();
    assert_eq!(frames.lines().next(), run.lines().next(), "one schema");
    assert_eq!(rows(&frames).len(), 21);
    assert_eq!(rows(&frames), rows(&run));
}

#[test]
fn the_side_by_side_video_shows_each_preset_as_its_own_video_does() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let common = ["--to", "1", "--fps", "5", "--no-overlay"];
    let o = gangway(
        &[
            &[
                "compare",
                "bumper",
                "--duration",
                "1",
                "--out",
                "cmp",
                "--video",
                "both.apng",
            ][..],
            &common,
            &["--size", "640x180", "--trace", "both.csv"],
        ]
        .concat(),
        d,
    );
    assert!(o.status.success(), "{}", text(&o));
    let both = apng_frames(&d.join("both.apng"));
    assert_eq!(both.len(), 6);
    assert_eq!(both[0].dimensions(), (640, 180));
    let mut traces = Vec::new();
    for (k, preset) in ["reference", "enhanced"].iter().enumerate() {
        let file = format!("{preset}.apng");
        let trace = format!("{preset}.csv");
        let o = gangway(
            &[
                &["video", "bumper", "--controller", preset, "--out", &file][..],
                &common,
                &["--size", "320x180", "--trace", &trace],
            ]
            .concat(),
            d,
        );
        assert!(o.status.success(), "{}", text(&o));
        let alone = apng_frames(&d.join(&file));
        for (f, a) in both.iter().zip(&alone) {
            let half = image::imageops::crop_imm(f, 320 * k as u32, 0, 320, 180).to_image();
            assert_eq!(&half, a, "{preset}: its half of the frame is its own video's frame");
        }
        traces.extend(rows(&std::fs::read_to_string(d.join(&trace)).unwrap()));
    }
    // the rows of both runs, the reference's first, are the side by side's
    assert_eq!(rows(&std::fs::read_to_string(d.join("both.csv")).unwrap()), traces);
    // and the two presets do differ: the halves are two runs, not one twice
    assert_eq!(traces.len(), 12);
    assert_ne!(traces[5], traces[11]);
}

#[test]
fn the_caption_is_drawn_unless_turned_off() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (file, extra) in [("with.apng", None), ("without.apng", Some("--no-overlay"))] {
        let mut args = vec!["video", "bumper", "--to", "0", "--size", "320x180", "--out", file];
        args.extend(extra);
        let o = gangway(&args, d);
        assert!(o.status.success(), "{}", text(&o));
    }
    let with = &apng_frames(&d.join("with.apng"))[0];
    let without = &apng_frames(&d.join("without.apng"))[0];
    let differ = |x0: u32, y0: u32, w: u32, h: u32| {
        (y0..y0 + h)
            .flat_map(|y| (x0..x0 + w).map(move |x| (x, y)))
            .filter(|&(x, y)| with.get_pixel(x, y) != without.get_pixel(x, y))
            .count()
    };
    // the caption's plate, top left, darkens most of its corner; the bottom
    // right is the same picture
    assert!(differ(10, 10, 80, 30) > 80 * 30 / 2, "the caption's corner");
    assert_eq!(differ(200, 120, 120, 60), 0, "away from the caption");
}

#[test]
fn ctrl_c_leaves_a_playable_video_of_the_frames_rendered() {
    let dir = tempfile::tempdir().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_gangway-sim"))
        .args(["video", "bumper", "--to", "60", "--fps", "10", "--size", "160x90"])
        .args(["--out", "long.apng", "--msaa", "1"])
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // wait for the progress to pass frame 20, then interrupt
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let mut line = String::new();
    loop {
        line.clear();
        assert!(err.read_line(&mut line).unwrap() > 0, "the progress stopped");
        let done: Option<u64> = line
            .trim()
            .strip_prefix("rendering: frame ")
            .and_then(|r| r.split(' ').next())
            .and_then(|n| n.parse().ok());
        if done.is_some_and(|n| n >= 20) {
            break;
        }
    }
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut err, &mut rest).unwrap();
    let code = child.wait().unwrap();
    assert_eq!(code.code(), Some(1), "{rest}");
    let said: u64 = rest
        .split("holds the first ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("the interruption names the frames kept: {rest}"));
    assert!((20..601).contains(&said), "{said}");
    assert!(rest.contains("of 601 frames, and plays"), "{rest}");
    // the file's own frame count is the frames it holds: it decodes whole
    assert_eq!(apng_frames(&dir.path().join("long.apng")).len() as u64, said);
}
