//! The soak: long runs of irregular sea (Hs 2.5 m, Tp 8 s) through
//! the whole runner, streaming the trace to disk. Every run must complete with
//! no divergence and no unconverged step, with its pressures and speeds (its
//! energy) bounded, its alarms logged, and its peak memory flat in the run's
//! length. CI runs one hour of AMC; the 24-hour runs are ignored tests:
//! `cargo test --release --test soak -- --ignored` (about 12 minutes each on
//! one core; the README gives their figures).

mod scratch;
use gangway_sim::drive::runner::{run, RunOptions};
use gangway_sim::drive::scenario::Scenario;
use gangway_sim::drive::session::RunStatus;
use gangway_sim::output::trace::Summary;
use scratch::scratch;
use std::sync::atomic::AtomicBool;

fn soak(file: &str, preset: &str, duration_s: f64) -> Summary {
    let sc = Scenario::load(&format!("{}/tests/data/{file}", env!("CARGO_MANIFEST_DIR"))).expect("soak scenario");
    let scratch = scratch(&format!("soak-{file}-{preset}-{duration_s}"));
    let dir = scratch.to_path_buf();
    let opts = RunOptions {
        out_dir: dir.clone(),
        duration_s: Some(duration_s),
        dt_s: None,
        sample_hz: 10.0,
        progress: false,
        controller: Some(preset.into()),
        scene: Default::default(),
        plots: false,
        exact_trace: false,
    };
    let summary = run(&sc, &opts, &AtomicBool::new(false)).expect("the soak runs");
    // counted as a stream: reading the whole trace in would be the memory growth under test
    let rows = std::fs::File::open(dir.join("trace.csv"))
        .map(|f| std::io::BufRead::lines(std::io::BufReader::new(f)).count())
        .unwrap_or(0);
    assert_eq!(
        rows as f64,
        1.0 + (duration_s * 10.0).round() + 1.0,
        "the trace streamed every row"
    );
    summary
}

/// Peak resident memory of this process so far, kB (Linux; `None` elsewhere).
fn peak_rss_kb() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    s.lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse().ok())
}

fn check(s: &Summary, duration_s: f64) {
    assert_eq!(s.status, RunStatus::Completed);
    assert!((s.simulated_s - duration_s).abs() < 1e-6);
    assert_eq!(
        s.unconverged_steps, 0,
        "no step accepted unconverged: {:?}",
        s.unconverged_at_s
    );
    // pressures bounded: no node below zero, no actuator line above its reliefs' reach
    assert!(s.min_pressure_pa >= 0.0);
    for (k, r) in &s.extremes {
        assert!(r.min.is_finite() && r.max.is_finite(), "{k} not finite");
        if k.ends_with("_bar") {
            assert!(r.max < 260.0, "{k} reached {} bar", r.max);
        }
    }
    // the energy bounded: no joint faster than its open-loop speed allows
    let speed = |k: &str| s.extreme(k).map_or(0.0, |r| r.min.abs().max(r.max.abs()));
    assert!(speed("luff_cyl_vel_m_s") < 0.32, "luff {}", speed("luff_cyl_vel_m_s"));
    assert!(
        speed("tele_cyl_vel_m_s") < 0.48,
        "telescope {}",
        speed("tele_cyl_vel_m_s")
    );
    // the alarms were logged as they happened (Hs 2.5 m is the in-service limit: a prealarm)
    assert!(
        s.alarm_log.iter().any(|e| e.name.name() == "sea_state"),
        "{:?}",
        s.alarm_log
    );
    assert!(s.alarm_log.windows(2).all(|w| w[0].t_s <= w[1].t_s), "in time order");
}

#[test]
fn one_hour_of_amc_in_an_irregular_sea_is_healthy_and_its_memory_flat() {
    let short = soak("soak-amc.toml", "enhanced", 360.0);
    check(&short, 360.0);
    let after_short = peak_rss_kb();
    let long = soak("soak-amc.toml", "enhanced", 3600.0);
    check(&long, 3600.0);
    match (after_short, peak_rss_kb()) {
        (Some(a), Some(b)) => {
            // ten times the run, the same memory: the runner streams
            assert!(b <= a + 8 * 1024, "peak RSS grew from {a} kB (6 min) to {b} kB (1 h)");
            eprintln!("peak RSS: {a} kB after 6 min, {b} kB after 1 h");
        }
        _ => eprintln!("SKIPPED the peak-RSS check: no /proc/self/status on this system"),
    }
}

#[test]
#[ignore = "a day of simulated time, minutes in a release build: scripts/long-tests.sh runs it"]
fn twenty_four_hours_of_amc_with_each_preset() {
    for preset in ["enhanced", "reference"] {
        let s = soak("soak-amc.toml", preset, 86_400.0);
        check(&s, 86_400.0);
    }
}

#[test]
#[ignore = "a day of simulated time, minutes in a release build: scripts/long-tests.sh runs it"]
fn twenty_four_hours_of_bumper_mode() {
    let s = soak("soak-bumper.toml", "enhanced", 86_400.0);
    check(&s, 86_400.0);
}
