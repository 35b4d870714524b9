//! Seeded mutation fuzzing of the three input files: the URDF, the scenario
//! and the parameter file. Each case mutates a valid file (numbers made
//! extreme, lines dropped, doubled or swapped, bytes flipped, the file cut
//! short) and loads it. Every case must end in a clear outcome: it loads, or
//! it is refused with a message that names the file; never a panic. The seeds
//! are fixed, so a failure is reproducible: the message gives the seed and
//! the case. `GANGWAY_FUZZ_CASES=N` runs more cases.

mod scratch;
use gangway_sim::config::params::{Params, DEFAULT_PARAMS_TOML};
use gangway_sim::drive::scenario::Scenario;
use gangway_sim::model::load_urdf_str;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use scratch::scratch;

fn cases() -> usize {
    std::env::var("GANGWAY_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1500)
}

const EXTREMES: [&str; 12] = [
    "0",
    "-1",
    "1e30",
    "-1e30",
    "nan",
    "inf",
    "-inf",
    "1e-300",
    "99999999999999999999",
    "0.0",
    "-0.0",
    "\"x\"",
];

fn pick(rng: &mut ChaCha8Rng, n: usize) -> usize {
    (rng.next_u64() % n.max(1) as u64) as usize
}

/// The spans of the number literals in `text`.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit() || (b[i] == b'-' && i + 1 < b.len() && b[i + 1].is_ascii_digit());
        let after_word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if starts && !after_word {
            let s = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || matches!(b[i], b'.' | b'e' | b'E' | b'-' | b'+')) {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

/// One mutation of `text`.
fn mutate(text: &str, rng: &mut ChaCha8Rng) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let nums = numbers(text);
    if lines.is_empty() || nums.is_empty() {
        return format!("{text}x");
    }
    match pick(rng, 7) {
        0 | 1 => {
            // a number made extreme (the most telling mutation: twice as likely)
            let (s, e) = nums[pick(rng, nums.len())];
            format!("{}{}{}", &text[..s], EXTREMES[pick(rng, EXTREMES.len())], &text[e..])
        }
        2 => {
            let k = pick(rng, lines.len());
            lines
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != k)
                .map(|(_, l)| *l)
                .collect::<Vec<_>>()
                .join("\n")
        }
        3 => {
            let k = pick(rng, lines.len());
            let mut v = lines.clone();
            v.insert(k, lines[k]);
            v.join("\n")
        }
        4 => {
            let (a, b) = (pick(rng, lines.len()), pick(rng, lines.len()));
            let mut v = lines.clone();
            v.swap(a, b);
            v.join("\n")
        }
        5 => {
            // a byte flipped (kept valid UTF-8: ASCII stays ASCII)
            let mut bytes = text.as_bytes().to_vec();
            let k = pick(rng, bytes.len());
            const SET: &[u8] = b" =[]{}<>\"/.-0123456789azAZ_#\n";
            if bytes[k].is_ascii() {
                bytes[k] = SET[pick(rng, SET.len())];
            }
            String::from_utf8(bytes).unwrap_or_else(|_| text.to_string())
        }
        _ => {
            // cut short at a character boundary
            let mut k = pick(rng, text.len());
            while !text.is_char_boundary(k) {
                k -= 1;
            }
            text[..k].to_string()
        }
    }
}

/// Runs `cases` mutations of `base` (one to three each) through `load`; a
/// refusal must name `file`.
fn fuzz(base: &str, file: &str, seed: u64, load: impl Fn(&str) -> Result<(), String>) -> (usize, usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut ok, mut refused) = (0, 0);
    for case in 0..cases() {
        let mut text = base.to_string();
        for _ in 0..1 + pick(&mut rng, 3) {
            text = mutate(&text, &mut rng);
        }
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| load(&text)));
        match outcome {
            Ok(Ok(())) => ok += 1,
            Ok(Err(e)) => {
                assert!(
                    e.contains(file) && e.len() > file.len() + 5,
                    "seed {seed}, case {case}: the refusal does not name {file}: {e}\n--- input ---\n{text}"
                );
                refused += 1;
            }
            Err(_) => panic!("seed {seed}, case {case}: the loader panicked on\n{text}"),
        }
    }
    (ok, refused)
}

#[test]
fn mutated_parameter_files_load_or_are_refused_by_name() {
    let (ok, refused) = fuzz(DEFAULT_PARAMS_TOML, "p.toml", 11, |t| {
        Params::from_toml(t, "p.toml").map(|_| ()).map_err(|e| e.to_string())
    });
    eprintln!("parameter file: {ok} loaded, {refused} refused");
    assert!(refused > cases() / 2, "the mutations reach the checks: {refused}");
}

#[test]
fn mutated_scenarios_load_or_are_refused_by_name() {
    let base = format!(
        "{}\n[[faults]]\nt_s = 20.0\nkind = \"dcv_stuck\"\naxis = \"luff\"\nclear_t_s = 30.0\n[mru]\nnoise_position_m = 0.01\nlatency_s = 0.05\n",
        include_str!("../assets/scenarios/bumper.toml")
    );
    let (ok, refused) = fuzz(&base, "s.toml", 12, |t| {
        Scenario::from_toml(t, "s.toml").map(|_| ()).map_err(|e| e.to_string())
    });
    eprintln!("scenario: {ok} loaded, {refused} refused");
    assert!(ok > 0 && refused > 0);
}

#[test]
fn mutated_urdfs_load_or_are_refused_by_name() {
    let (ok, refused) = fuzz(gangway_sim::model::DEFAULT_URDF, "g.urdf", 13, |t| {
        load_urdf_str(t, "g.urdf").map(|_| ()).map_err(|e| e.to_string())
    });
    eprintln!("URDF: {ok} loaded, {refused} refused");
    assert!(ok > 0 && refused > 0);
}

#[test]
fn loaded_mutants_start_a_session_or_are_refused() {
    // the parameter mutants that load are run for a few steps with the
    // built-in URDF: a scene, a session and 50 steps end in a clear outcome
    use gangway_sim::drive::session::{Session, SessionOptions};
    use gangway_sim::plant::scene::SceneSource;
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let dir = scratch("fuzz");
    let mut ran = 0;
    for case in 0..cases() / 10 {
        let text = mutate(DEFAULT_PARAMS_TOML, &mut rng);
        if Params::from_toml(&text, "p.toml").is_err() {
            continue;
        }
        let path = dir.join("p.toml");
        std::fs::write(&path, &text).unwrap();
        let source = SceneSource {
            urdf: None,
            params: Some(path.clone()),
        };
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let sc = Scenario::load("bumper").expect("built-in");
            match Session::load(sc, &source, &SessionOptions::default()) {
                Ok(mut s) => {
                    for _ in 0..50 {
                        if let Err(e) = s.run(s.steps() + 1, &mut []) {
                            return Err(e.to_string());
                        }
                    }
                    Ok(())
                }
                Err(e) => Err(e.to_string()),
            }
        }));
        match outcome {
            Ok(Ok(())) => ran += 1,
            Ok(Err(e)) => assert!(!e.is_empty(), "case {case}: an empty message"),
            Err(_) => panic!("case {case}: a session panicked with\n{text}"),
        }
    }
    assert!(ran > 0, "some mutants run");
}

#[test]
fn mutated_exercises_load_or_are_refused_by_name() {
    let base = include_str!("../assets/exercises/emergency.toml");
    let (ok, refused) = fuzz(base, "e.toml", 16, |t| {
        gangway_sim::drive::exercise::Exercise::from_toml(t, "e", "e.toml")
            .map(|_| ())
            .map_err(|e| e.to_string())
    });
    eprintln!("exercise: {ok} loaded, {refused} refused");
    assert!(ok > 0 && refused > 0);
}
