//! The video file: MP4 (H.264) through the system's ffmpeg where there is
//! one, or animated PNG (APNG) written by the `png` crate, which every current
//! browser plays, where there is none.
//!
//! Either file is playable after any number of frames: ffmpeg runs in its own
//! process group (a Ctrl-C on the terminal reaches the simulator, which closes
//! ffmpeg's input, and ffmpeg then finishes the file), and an APNG whose
//! frames stop short has its frame count written again before it is closed.

use image::RgbaImage;
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum EncodeError {
    #[error("{}: {reason}", path.display())]
    File { path: PathBuf, reason: String },
    #[error("ffmpeg ({program}): {reason}")]
    Ffmpeg { program: String, reason: String },
    #[error("--encoder ffmpeg: no ffmpeg found (looked for '{0}'; GANGWAY_FFMPEG names another)")]
    NoFfmpeg(String),
}

/// Which encoder writes the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EncoderChoice {
    /// ffmpeg for an `.mp4` where it is found, else APNG.
    Auto,
    /// ffmpeg, or an error.
    Ffmpeg,
    /// APNG, whatever the file's name says.
    Builtin,
}

impl EncoderChoice {
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "auto" => Some(Self::Auto),
            "ffmpeg" => Some(Self::Ffmpeg),
            "builtin" => Some(Self::Builtin),
            _ => None,
        }
    }
}

/// The ffmpeg program to look for: `GANGWAY_FFMPEG`, else `ffmpeg` on the PATH.
pub fn ffmpeg_program() -> String {
    std::env::var("GANGWAY_FFMPEG").unwrap_or_else(|_| "ffmpeg".into())
}

/// Whether `program` runs as an ffmpeg.
pub fn ffmpeg_found(program: &str) -> bool {
    Command::new(program)
        .args(["-hide_banner", "-version"])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// What was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    pub path: PathBuf,
    /// "MP4 (H.264, by ffmpeg)" or "animated PNG".
    pub format: &'static str,
    pub frames: u64,
    /// Why the file is not the one asked for ("ffmpeg was not found …").
    pub fallback: Option<String>,
}

/// A video file being written, one frame at a time.
pub enum Encoder {
    Ffmpeg {
        child: Child,
        stdin: Option<ChildStdin>,
        log: std::thread::JoinHandle<String>,
        program: String,
        written: Written,
    },
    Apng {
        writer: Option<png::Writer<std::io::BufWriter<std::fs::File>>>,
        written: Written,
    },
}

impl Encoder {
    /// Opens `out` for `frames` frames of `size` pixels at `fps`. The format
    /// follows `choice` and the name: `.mp4` through ffmpeg, `.png`/`.apng`
    /// built in; an `.mp4` without ffmpeg under `Auto` becomes `NAME.apng`.
    pub fn open(
        out: &Path,
        size: (u32, u32),
        fps: u32,
        frames: u64,
        choice: EncoderChoice,
    ) -> Result<Self, EncodeError> {
        let ext = out
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        let file_err = |reason: String| EncodeError::File {
            path: out.to_path_buf(),
            reason,
        };
        let wants_mp4 = match ext.as_str() {
            "mp4" => true,
            "png" | "apng" => false,
            _ => {
                return Err(file_err(
                    "a video is .mp4 (ffmpeg's H.264) or .apng (animated PNG)".into(),
                ))
            }
        };
        let program = ffmpeg_program();
        let apng_of = |why: String| {
            Self::apng(
                &out.with_extension("apng"),
                size,
                fps,
                frames,
                Some(format!("{why}: wrote animated PNG instead")),
            )
        };
        match choice {
            EncoderChoice::Builtin if wants_mp4 => apng_of("--encoder builtin".into()),
            EncoderChoice::Builtin => Self::apng(out, size, fps, frames, None),
            EncoderChoice::Ffmpeg if !wants_mp4 => Err(file_err("--encoder ffmpeg writes an .mp4".into())),
            EncoderChoice::Ffmpeg if !ffmpeg_found(&program) => Err(EncodeError::NoFfmpeg(program)),
            EncoderChoice::Ffmpeg => Self::ffmpeg(out, size, fps, &program),
            EncoderChoice::Auto if !wants_mp4 => Self::apng(out, size, fps, frames, None),
            EncoderChoice::Auto if ffmpeg_found(&program) => Self::ffmpeg(out, size, fps, &program),
            EncoderChoice::Auto => apng_of(format!("no ffmpeg found ('{program}') for the MP4")),
        }
    }

    fn ffmpeg(out: &Path, size: (u32, u32), fps: u32, program: &str) -> Result<Self, EncodeError> {
        use std::os::unix::process::CommandExt as _;
        let (w, h) = size;
        let mut child = Command::new(program)
            .args([
                "-hide_banner",
                "-loglevel",
                "error",
                "-y",
                "-f",
                "rawvideo",
                "-pix_fmt",
                "rgba",
            ])
            .args(["-s", &format!("{w}x{h}"), "-framerate", &fps.to_string(), "-i", "-"])
            // H.264 in 4:2:0 wants even sides: an odd one gets a pixel of padding
            .args([
                "-vf",
                "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                "-c:v",
                "libx264",
                "-pix_fmt",
                "yuv420p",
            ])
            .args(["-preset", "veryfast", "-crf", "20", "-movflags", "+faststart"])
            .arg(out)
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            // its own process group: the terminal's Ctrl-C is the simulator's
            // to handle, and it ends ffmpeg by closing its input
            .process_group(0)
            .spawn()
            .map_err(|e| EncodeError::Ffmpeg {
                program: program.into(),
                reason: e.to_string(),
            })?;
        let stdin = child.stdin.take();
        let mut stderr = child.stderr.take().expect("stderr was piped");
        let log = std::thread::spawn(move || {
            let mut s = String::new();
            let _ = stderr.read_to_string(&mut s);
            s
        });
        Ok(Self::Ffmpeg {
            child,
            stdin,
            log,
            program: program.into(),
            written: Written {
                path: out.to_path_buf(),
                format: "MP4 (H.264, by ffmpeg)",
                frames: 0,
                fallback: None,
            },
        })
    }

    fn apng(
        out: &Path,
        size: (u32, u32),
        fps: u32,
        frames: u64,
        fallback: Option<String>,
    ) -> Result<Self, EncodeError> {
        let err = |e: &dyn std::fmt::Display| EncodeError::File {
            path: out.to_path_buf(),
            reason: e.to_string(),
        };
        let frames_u32 = u32::try_from(frames.max(1)).map_err(|_| err(&"too many frames for an animated PNG"))?;
        let file = std::fs::File::create(out).map_err(|e| err(&e))?;
        let mut enc = png::Encoder::new(std::io::BufWriter::new(file), size.0, size.1);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Fast);
        enc.set_animated(frames_u32, 0).map_err(|e| err(&e))?;
        enc.set_frame_delay(1, u16::try_from(fps).map_err(|_| err(&"the frame rate"))?)
            .map_err(|e| err(&e))?;
        let writer = enc.write_header().map_err(|e| err(&e))?;
        Ok(Self::Apng {
            writer: Some(writer),
            written: Written {
                path: out.to_path_buf(),
                format: "animated PNG",
                frames: 0,
                fallback,
            },
        })
    }

    /// The file being written.
    pub fn written(&self) -> &Written {
        match self {
            Self::Ffmpeg { written, .. } | Self::Apng { written, .. } => written,
        }
    }

    /// Adds one frame (of the size the encoder was opened for).
    pub fn push(&mut self, frame: &RgbaImage) -> Result<(), EncodeError> {
        match self {
            Self::Ffmpeg {
                stdin,
                program,
                written,
                ..
            } => {
                let pipe = stdin.as_mut().expect("open until finished");
                pipe.write_all(frame.as_raw()).map_err(|e| EncodeError::Ffmpeg {
                    program: program.clone(),
                    reason: format!("it stopped taking frames: {e}"),
                })?;
                written.frames += 1;
            }
            Self::Apng { writer, written } => {
                let w = writer.as_mut().expect("open until finished");
                w.write_image_data(frame.as_raw()).map_err(|e| EncodeError::File {
                    path: written.path.clone(),
                    reason: e.to_string(),
                })?;
                written.frames += 1;
            }
        }
        Ok(())
    }

    /// Closes the file, playable with the frames pushed so far.
    pub fn finish(self) -> Result<Written, EncodeError> {
        match self {
            Self::Ffmpeg {
                mut child,
                stdin,
                log,
                program,
                written,
            } => {
                drop(stdin);
                let status = child.wait().map_err(|e| EncodeError::Ffmpeg {
                    program: program.clone(),
                    reason: e.to_string(),
                })?;
                let log = log.join().unwrap_or_default();
                if !status.success() {
                    return Err(EncodeError::Ffmpeg {
                        program,
                        reason: format!("{status}: {}", log.trim()),
                    });
                }
                Ok(written)
            }
            Self::Apng { mut writer, written } => {
                let w = writer.take().expect("open until finished");
                // dropping the writer ends the file (IEND) even with frames short
                drop(w);
                set_apng_frame_count(&written.path, written.frames.max(1) as u32).map_err(|e| EncodeError::File {
                    path: written.path.clone(),
                    reason: e.to_string(),
                })?;
                Ok(written)
            }
        }
    }
}

/// Rewrites the frame count of an APNG's animation control chunk (`acTL`)
/// and its CRC: the file then says it has the frames it holds.
pub fn set_apng_frame_count(path: &Path, frames: u32) -> std::io::Result<()> {
    let mut f = std::fs::OpenOptions::new().read(true).write(true).open(path)?;
    let mut pos = 8u64; // the signature
    loop {
        f.seek(SeekFrom::Start(pos))?;
        let mut head = [0u8; 8];
        f.read_exact(&mut head)?;
        let len = u32::from_be_bytes(head[..4].try_into().expect("four bytes")) as u64;
        if &head[4..] == b"acTL" {
            let mut data = [0u8; 8];
            f.read_exact(&mut data)?;
            data[..4].copy_from_slice(&frames.to_be_bytes());
            let mut crc = crc32fast::Hasher::new();
            crc.update(b"acTL");
            crc.update(&data);
            f.seek(SeekFrom::Start(pos + 8))?;
            f.write_all(&data)?;
            f.write_all(&crc.finalize().to_be_bytes())?;
            return f.sync_all();
        }
        if &head[4..] == b"IDAT" || &head[4..] == b"IEND" {
            return Err(std::io::Error::other("no acTL chunk before the image data"));
        }
        pos += 12 + len;
    }
}
