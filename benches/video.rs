//! The rendering speed of `video`: a second of `bumper` at 10 frames a second
//! (ten frames past the first), 1280x720 with the caption, rendered on
//! whatever adapter wgpu picks (Mesa's lavapipe on a machine without a GPU)
//! and encoded as animated PNG and, where ffmpeg is found, as MP4. Criterion
//! reports frames a second (its throughput, in elements).
//! Run: `cargo bench --bench video`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use gangway_sim::drive::scenario::Scenario;
use gangway_sim::gui::video::{encode, frame_count, video, EncoderChoice, VideoOptions};
use std::sync::atomic::AtomicBool;

fn bench(c: &mut Criterion) {
    let scenario = Scenario::load("bumper").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut encoders = vec![("apng", EncoderChoice::Builtin, "v.apng")];
    if encode::ffmpeg_found(&encode::ffmpeg_program()) {
        encoders.push(("mp4-ffmpeg", EncoderChoice::Ffmpeg, "v.mp4"));
    } else {
        eprintln!("video bench: no ffmpeg found; the MP4 path is not measured");
    }
    let mut g = c.benchmark_group("video_1280x720");
    g.sample_size(10);
    for (name, encoder, file) in encoders {
        let opts = VideoOptions {
            fps: 10,
            from_s: 2.0,
            to_s: Some(3.0),
            encoder,
            ..Default::default()
        };
        let frames = frame_count(2.0, 3.0, 10);
        g.throughput(Throughput::Elements(frames));
        let out = dir.path().join(file);
        g.bench_function(name, |b| {
            b.iter(|| {
                let s = video(&scenario, &[None], &opts, &out, &AtomicBool::new(false), &mut |_, _| {}).unwrap();
                assert_eq!(s.written.frames, frames);
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
