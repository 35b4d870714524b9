//! Operability sweeps: the same report whatever the threads or the shards,
//! resuming an interrupted sweep, and every kind of bad input named.

mod scratch;
use gangway_sim::drive::sweep::{self, Shard, SweepError, SweepOptions, SweepSpec};
use scratch::{scratch, Scratch};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

const SPEC: &str = r#"
name = "tiny"
mode = "bumper"
preset = "enhanced"
duration_s = 6.0
tip_mass_kg = 300.0
hs_m = [1.0, 3.0]
tp_s = [8.0]
heading_deg = [150.0, 180.0]
seeds = [1]
[criteria]
max_tip_excursion_m = 0.10
force_band_fraction = 0.25
max_stroke_usage = 0.9
"#;

fn tmp(tag: &str) -> Scratch {
    scratch(&format!("sweep-{tag}"))
}

fn opts(dir: &Path, jobs: usize, shard: Shard) -> SweepOptions {
    SweepOptions {
        out_dir: dir.to_path_buf(),
        jobs: Some(jobs),
        shard,
        scene: Default::default(),
        progress: false,
        early_stop: true,
    }
}

fn spec(text: &str) -> SweepSpec {
    SweepSpec::from_toml(text, "tiny.toml").expect("valid sweep")
}

fn read(dir: &Path, file: &str) -> Vec<u8> {
    std::fs::read(dir.join(file)).unwrap_or_else(|e| panic!("{}/{file}: {e}", dir.display()))
}

const REPORT: [&str; 3] = ["operability.csv", "operability.json", "operability.png"];

#[test]
fn threads_and_shards_give_the_same_report_bit_for_bit() {
    let s = spec(SPEC);
    let no = AtomicBool::new(false);
    let one = tmp("one");
    let out = sweep::run(&s, SPEC, &opts(&one, 1, Shard::WHOLE), &no).unwrap();
    assert_eq!((out.cases, out.ran, out.report), (4, 4, true));
    let two = tmp("two");
    sweep::run(&s, SPEC, &opts(&two, 2, Shard::WHOLE), &no).unwrap();
    let shards: Vec<Scratch> = (0..3).map(|k| tmp(&format!("shard{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        let out = sweep::run(&s, SPEC, &opts(d, 1, Shard::parse(&format!("{k}/3")).unwrap()), &no).unwrap();
        assert!(!out.report, "a shard writes no report");
    }
    let merged = tmp("merged");
    let shard_dirs: Vec<PathBuf> = shards.iter().map(|d| d.to_path_buf()).collect();
    sweep::merge(&shard_dirs, &merged).unwrap();
    for f in REPORT {
        assert_eq!(read(&one, f), read(&two, f), "{f}: 1 vs 2 threads");
        assert_eq!(read(&one, f), read(&merged, f), "{f}: whole vs 3 shards merged");
    }
    // the report's text is rounded: the cases' own files hold every figure
    // at full precision (JSON's shortest exact form), and they agree too
    for k in 0..4 {
        let f = format!("cases/{k:05}.json");
        assert_eq!(read(&one, &f), read(&two, &f), "{f}: 1 vs 2 threads");
        assert_eq!(read(&one, &f), read(&shards[k % 3], &f), "{f}: whole vs its shard");
    }
    // each row is judged by the criteria for both questions, and the limits
    // follow from the rows
    let csv = String::from_utf8(read(&one, "operability.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4);
    let num = |r: &Vec<&str>, k: &str| r[col(k)].parse::<f64>().unwrap();
    // (question, its verdict column, its light's columns, the alarm it sets aside)
    let questions = [
        ("machine", "workable", "red_light_s", "prealarm_fraction", ""),
        (
            "compensation",
            "compensation_workable",
            "red_light_without_sea_limit_s",
            "prealarm_fraction_without_sea_limit",
            "sea_state",
        ),
    ];
    for (_, verdict, red, yellow, set_aside) in questions {
        for r in &rows {
            let alarms = r[col("alarms")].split('+').filter(|a| !a.is_empty() && *a != set_aside);
            let ok = r[col("status")] == "completed"
                && num(r, "tip_excursion_m") <= 0.10
                && num(r, "force_deviation_fraction") <= 0.25
                && num(r, "stroke_usage") <= 0.9
                && alarms.count() == 0
                && num(r, red) == 0.0
                && num(r, yellow) <= 0.1;
            assert_eq!(r[col(verdict)], if ok { "yes" } else { "no" }, "{verdict}: {r:?}");
        }
    }
    // Hs 3.0 m is above the parameter file's in-service sea limit: red for
    // the machine, not for the compensation
    for r in rows.iter().filter(|r| num(r, "hs_m") == 3.0) {
        assert!(r[col("alarms")].split('+').any(|a| a == "sea_state"), "{r:?}");
        assert!(
            num(r, "red_light_s") > 0.0 && num(r, "red_light_without_sea_limit_s") == 0.0,
            "{r:?}"
        );
        assert_eq!(r[col("workable")], "no", "{r:?}");
    }
    let json: serde_json::Value = serde_json::from_slice(&read(&one, "operability.json")).unwrap();
    for (question, verdict, ..) in questions {
        for l in json[question]["limits"].as_array().unwrap() {
            let heading = l["heading_deg"].as_f64().unwrap();
            let workable = |hs: f64| {
                rows.iter()
                    .filter(|r| num(r, "hs_m") == hs && num(r, "heading_deg") == heading)
                    .all(|r| r[col(verdict)] == "yes")
            };
            let want = if !workable(1.0) {
                serde_json::Value::Null
            } else if !workable(3.0) {
                1.0.into()
            } else {
                3.0.into()
            };
            assert_eq!(l["limiting_hs_m"], want, "{l}");
            // a limit at an edge of the grid says so
            let (bound, text) = if want.is_null() {
                ("below", "< 1.0 m")
            } else if want == 3.0 {
                ("at_least", "≥ 3.0 m")
            } else {
                ("within", "1.0 m")
            };
            assert_eq!(l["bound"], bound, "{l}");
            assert_eq!(l["limit"], text, "{l}");
            // above a limit inside the grid, every seed's verdict is shown
            let seeds = l["seeds_above"].as_array().unwrap();
            if bound == "at_least" {
                assert!(seeds.is_empty(), "{l}");
            } else {
                assert!(!seeds.is_empty() && seeds.iter().any(|v| v["workable"] == false), "{l}");
            }
        }
        assert!(json[question]["asks"]
            .as_str()
            .unwrap()
            .contains("in-service sea limit"));
    }
    assert_eq!(json["in_service_hs_m"]["prealarm"], 2.5);
}

#[test]
fn an_interrupted_sweep_keeps_its_cases_and_a_rerun_does_only_the_missing_ones() {
    let s = spec(SPEC);
    let d = tmp("resume");
    let stop = AtomicBool::new(true);
    let e = sweep::run(&s, SPEC, &opts(&d, 1, Shard::WHOLE), &stop).unwrap_err();
    assert!(matches!(e, SweepError::Interrupted { done: 0, total: 4 }), "{e}");
    let no = AtomicBool::new(false);
    sweep::run(&s, SPEC, &opts(&d, 1, Shard::WHOLE), &no).unwrap();
    let before = read(&d, "operability.csv");
    std::fs::remove_file(d.join("cases/00002.json")).unwrap();
    let out = sweep::run(&s, SPEC, &opts(&d, 1, Shard::WHOLE), &no).unwrap();
    assert_eq!(out.ran, 1, "only the missing case runs again");
    assert_eq!(read(&d, "operability.csv"), before);
    // another sweep into the same folder is refused, naming both
    let other = SPEC.replace("name = \"tiny\"", "name = \"other\"");
    let e = sweep::run(&spec(&other), &other, &opts(&d, 1, Shard::WHOLE), &no).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("tiny") && msg.contains("other"), "{msg}");
}

#[test]
fn merge_refuses_gaps_overlaps_and_other_sweeps() {
    let s = spec(SPEC);
    let no = AtomicBool::new(false);
    let a = tmp("m0");
    sweep::run(&s, SPEC, &opts(&a, 1, Shard::parse("0/2").unwrap()), &no).unwrap();
    let gap = sweep::merge(&[a.to_path_buf()], &tmp("mout")).unwrap_err().to_string();
    assert!(gap.contains("missing") && gap.contains("cases 1, 3"), "{gap}");
    let overlap = sweep::merge(&[a.to_path_buf(), a.to_path_buf()], &tmp("mout"))
        .unwrap_err()
        .to_string();
    assert!(overlap.contains("overlapping"), "{overlap}");
    let other = SPEC.replace("seeds = [1]", "seeds = [2]");
    let b = tmp("m1");
    sweep::run(&spec(&other), &other, &opts(&b, 1, Shard::parse("1/2").unwrap()), &no).unwrap();
    let mismatch = sweep::merge(&[a.to_path_buf(), b.to_path_buf()], &tmp("mout"))
        .unwrap_err()
        .to_string();
    assert!(mismatch.contains("different sweep files"), "{mismatch}");
}

#[test]
fn bad_sweep_files_name_the_key() {
    let cases = [
        (SPEC.replace("seeds = [1]", "seeds = [1]\nwave_dir = [0.0]"), "wave_dir"),
        (SPEC.replace("hs_m = [1.0, 3.0]", "hs_m = []"), "hs_m"),
        (SPEC.replace("hs_m = [1.0, 3.0]", "hs_m = [1.0, 25.0]"), "hs_m[1]"),
        (SPEC.replace("tp_s = [8.0]", "tp_s = [1.0]"), "tp_s[0]"),
        (SPEC.replace("mode = \"bumper\"", "mode = \"hover\""), "hover"),
        (SPEC.replace("duration_s = 6.0", "duration_s = 2.0"), "duration_s"),
        (
            SPEC.replace("max_stroke_usage = 0.9", "max_stroke_usage = -1"),
            "criteria.max_stroke_usage",
        ),
    ];
    for (text, key) in cases {
        let e = SweepSpec::from_toml(&text, "bad.toml").unwrap_err().to_string();
        assert!(e.contains("bad.toml") && e.contains(key), "{key}: {e}");
    }
    let bad_preset = spec(&SPEC.replace("preset = \"enhanced\"", "preset = \"turbo\""));
    let e = sweep::run(
        &bad_preset,
        SPEC,
        &opts(&tmp("p"), 1, Shard::WHOLE),
        &AtomicBool::new(false),
    );
    assert!(e.unwrap_err().to_string().contains("turbo"));
    for (s, want) in [
        ("3/2", "out of range"),
        ("1-2", "K/N"),
        ("0/0", "at least 1"),
        ("a/2", "whole"),
    ] {
        let e = Shard::parse(s).unwrap_err().to_string();
        assert!(e.contains(want), "{s}: {e}");
    }
}

#[test]
fn a_cluster_task_finds_its_shard_in_the_environment() {
    let env = |pairs: &'static [(&'static str, &'static str)]| {
        move |k: &str| pairs.iter().find(|(n, _)| *n == k).map(|(_, v)| v.to_string())
    };
    // a Slurm array --array=1-4: ids 1..4, min 1
    let slurm = Shard::from_env(env(&[
        ("SLURM_ARRAY_TASK_ID", "3"),
        ("SLURM_ARRAY_TASK_MIN", "1"),
        ("SLURM_ARRAY_TASK_COUNT", "4"),
    ]));
    assert_eq!(slurm.unwrap(), Some(Shard { index: 2, count: 4 }));
    let k8s = Shard::from_env(env(&[("JOB_COMPLETION_INDEX", "0"), ("JOB_COMPLETIONS", "5")]));
    assert_eq!(k8s.unwrap(), Some(Shard { index: 0, count: 5 }));
    assert_eq!(Shard::from_env(env(&[])).unwrap(), None);
    let bad = Shard::from_env(env(&[("SLURM_ARRAY_TASK_ID", "9"), ("SLURM_ARRAY_TASK_COUNT", "4")]));
    assert!(bad.unwrap_err().to_string().contains("out of range"));
}

#[test]
fn the_standard_sweep_file_loads() {
    let (s, _) = SweepSpec::load("standard").unwrap();
    assert_eq!(s.cases().len(), 5 * 3 * 3 * 2);
}

/// A one-case sweep file: bumper mode, `enhanced`, 300 kg, head seas.
fn one_sea(hs: &str, tp: &str, duration_s: f64) -> SweepSpec {
    spec(
        &SPEC
            .replace("hs_m = [1.0, 3.0]", &format!("hs_m = [{hs}]"))
            .replace("tp_s = [8.0]", &format!("tp_s = [{tp}]"))
            .replace("heading_deg = [150.0, 180.0]", "heading_deg = [180.0]")
            .replace("duration_s = 6.0", &format!("duration_s = {duration_s}")),
    )
}

#[test]
fn a_sea_above_the_in_service_limit_is_red_for_the_machine_and_set_aside_for_the_compensation() {
    // the parameter file's in-service sea limit: prealarm 2.5 m, alarm 3.0 m
    let scene = gangway_sim::plant::scene::SceneSource::default();
    let hs = scene.load(&gangway_sim::plant::vessel::VesselConfig::Still).unwrap();
    let sea = hs.params.safety.envelope.hs_m;
    assert_eq!((sea.prealarm, sea.alarm), (2.5, 3.0));
    let no = AtomicBool::new(false);
    let s = one_sea("2.0, 3.0", "6.0", 30.0);
    let cases = s.cases();
    let run = |k: usize| {
        let c = &cases[k];
        let scene = scene
            .load(&gangway_sim::plant::vessel::VesselConfig::Irregular(s.sea(c)))
            .unwrap();
        sweep::case::run_case(&s, c, scene, &no, false).unwrap()
    };
    let (under, above) = (run(0), run(1));
    // Hs 3.0 m: the light is red from t = 0; the machine, as configured,
    // would let nobody cross, while the compensation holds
    assert!(above.alarms.contains(&"sea_state".to_string()), "{above:?}");
    assert_eq!(above.light.red_s, 27.0, "red the whole settled time: {above:?}");
    assert!(!above.workable && above.failing.contains("red_light"), "{above:?}");
    assert_eq!(above.light_without_sea_limit.red_s, 0.0, "{above:?}");
    assert!(above.compensation_workable, "{above:?}");
    // one step under the in-service limit the sea limit raises nothing, so
    // the two questions have one answer, the compensation's
    assert!(under.alarms.is_empty() && under.prealarms.is_empty(), "{under:?}");
    assert_eq!(under.light, under.light_without_sea_limit);
    assert_eq!(
        (under.workable, &under.failing),
        (under.compensation_workable, &under.compensation_failing)
    );
    assert!(under.workable, "{under:?}");

    // the same case as a run: summary.json names the condition, its source,
    // severity and times, and the state it held after the settling time
    let d = tmp("red-run");
    let opts = gangway_sim::drive::runner::RunOptions::quiet(d.to_path_buf());
    let summary = gangway_sim::drive::runner::run(&sweep::case::scenario(&s, &cases[1]), &opts, &no).unwrap();
    let json: serde_json::Value = serde_json::from_slice(&read(&d, "summary.json")).unwrap();
    let c = &json["conditions"]["sea_state"];
    assert_eq!(c["source"], "envelope", "{c}");
    assert_eq!(c["severity"], "alarm", "{c}");
    // raised at the safety system's first cycle (the log's t = 0), so in the
    // first sample, the end of the first step
    assert_eq!(c["first_t_s"], summary.dt_s, "{c}");
    let raise = summary
        .alarm_log
        .iter()
        .find(|e| e.event.name() == "raise" && e.name.to_string() == "sea_state")
        .expect("the raise is logged");
    assert_eq!(raise.t_s, 0.0);
    assert_eq!(c["active_after_settle_s"], 27.0, "{c}");
    assert_eq!(c["severity_after_settle"], "alarm", "{c}");
    assert!(json["conditions_after_settle"]
        .as_array()
        .unwrap()
        .contains(&"sea_state".into()));
    assert_eq!(json["safety_state_after_settle_s"]["alarm"], 27.0, "{json}");
    // the sweep's bypass holds the countdown's lift-off back, and says how long
    assert_eq!(summary.lift_off_held_back_after_settle_s, 20.0);
    assert_eq!(json["lift_off_held_back_after_settle_s"], 20.0);
}

#[test]
fn the_light_recomputed_from_the_levels_is_the_safety_systems_own() {
    use gangway_sim::drive::session::{Each, Flow, Session, SessionOptions};
    use gangway_sim::drive::sweep::light::LightTally;
    // the sea limit's three levels (its action limit latches the alarm), and
    // a long swell that the compensation does not follow (the envelope's
    // prealarms and alarms come and go)
    let scene = gangway_sim::plant::scene::SceneSource::default();
    let mut states = std::collections::BTreeSet::new();
    for (hs, tp) in [("2.6", "6.0"), ("3.2", "6.0"), ("3.6", "6.0"), ("2.0", "10.0")] {
        let s = one_sea(hs, tp, 40.0);
        let case = s.cases()[0];
        let loaded = scene
            .load(&gangway_sim::plant::vessel::VesselConfig::Irregular(s.sea(&case)))
            .unwrap();
        let mut session = Session::new(sweep::case::scenario(&s, &case), loaded, &SessionOptions::default()).unwrap();
        let mut light = LightTally::recomputed(None, 0);
        let mut compared = 0u64;
        let mut check = Each(|session: &Session| {
            let safety = session.sample().control.safety;
            assert_eq!(
                light.state(&safety),
                safety.state,
                "Hs {hs} m, Tp {tp} s at {} s",
                session.t_s()
            );
            states.insert(format!("{:?}", safety.state));
            compared += 1;
            Flow::Continue
        });
        session.run(session.step_at(40.0), &mut [&mut check]).unwrap();
        assert_eq!(compared, 20_000);
    }
    // every state a bypassed sweep case can be in was compared
    assert_eq!(states.len(), 3, "{states:?}");
}

#[test]
fn changing_only_the_criteria_judges_the_stored_cases_again_without_running_them() {
    let no = AtomicBool::new(false);
    let d = tmp("rejudge");
    // whole runs: their figures are the whole run's under any criteria
    let full = |dir: &Path| SweepOptions {
        early_stop: false,
        ..opts(dir, 1, Shard::WHOLE)
    };
    sweep::run(&spec(SPEC), SPEC, &full(&d), &no).unwrap();
    let tight = SPEC.replace("max_tip_excursion_m = 0.10", "max_tip_excursion_m = 0.001");
    let out = sweep::run(&spec(&tight), &tight, &full(&d), &no).unwrap();
    assert_eq!((out.ran, out.rejudged, out.report), (0, 4, true));
    // the same report, bit for bit, as a sweep run afresh with those criteria
    let fresh = tmp("rejudge-fresh");
    sweep::run(&spec(&tight), &tight, &full(&fresh), &no).unwrap();
    for f in REPORT
        .iter()
        .chain(&["sweep.toml", "sweep.json", "cases/00000.json", "cases/00003.json"])
    {
        assert_eq!(read(&d, f), read(&fresh, f), "{f}: re-judged vs run afresh");
    }
    let csv = String::from_utf8(read(&d, "operability.csv")).unwrap();
    assert!(csv.lines().skip(1).all(|l| l.contains("tip_excursion")), "{csv}");
    // another axis is not a matter of judging: refused, naming what differs
    let other = tight.replace("seeds = [1]", "seeds = [1, 2]");
    let e = sweep::run(&spec(&other), &other, &opts(&d, 1, Shard::WHOLE), &no)
        .unwrap_err()
        .to_string();
    assert!(e.contains("differ in seeds") && !e.contains("criteria"), "{e}");
    // and so is another shard, saying that shards count from 0
    let e = sweep::run(&spec(&tight), &tight, &opts(&d, 1, Shard::parse("1/2").unwrap()), &no)
        .unwrap_err()
        .to_string();
    assert!(e.contains("shard 0/1, not 1/2 (shards count from 0)"), "{e}");
}

/// A sweep whose file asks for the limits: two periods, four Hs, two seeds.
const SEARCHED: &str = r#"
name = "searched"
mode = "bumper"
preset = "enhanced"
duration_s = 30.0
tip_mass_kg = 300.0
hs_m = [0.5, 1.5, 2.5, 3.5]
tp_s = [6.0, 10.0]
heading_deg = [180.0]
seeds = [1, 2]
search = "limits"
[criteria]
max_tip_excursion_m = 0.10
"#;

fn limits_of(dir: &Path) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(&read(dir, "operability.json")).unwrap();
    for q in ["machine", "compensation"] {
        for l in v[q]["limits"].as_array_mut().unwrap() {
            l.as_object_mut().unwrap().remove("monotone");
        }
    }
    serde_json::json!([v["machine"]["limits"], v["compensation"]["limits"]])
}

#[test]
fn the_search_finds_the_grids_limits_with_fewer_cases_and_shards_give_the_same_report() {
    let searched = spec(SEARCHED);
    let grid = spec(&SEARCHED.replace("search = \"limits\"\n", ""));
    assert!(grid.search.is_grid());
    let no = AtomicBool::new(false);
    let (s_dir, g_dir) = (tmp("search"), tmp("grid"));
    let found = sweep::run(&searched, SEARCHED, &opts(&s_dir, 2, Shard::WHOLE), &no).unwrap();
    let all = sweep::run(&grid, SEARCHED, &opts(&g_dir, 2, Shard::WHOLE), &no).unwrap();
    assert_eq!(all.cases, 16);
    assert!(found.cases < all.cases, "the search read {} of 16 cases", found.cases);
    assert_eq!(limits_of(&s_dir), limits_of(&g_dir));
    let text = String::from_utf8(read(&g_dir, "operability.json")).unwrap();
    let report: serde_json::Value = serde_json::from_str(&text).unwrap();
    // the grid checks the search's assumption on each line; the limits are not all trivial
    let limits = report["compensation"]["limits"].as_array().unwrap();
    assert!(
        limits.iter().all(|l| l["monotone"] == serde_json::json!(true)),
        "{text}"
    );
    assert!(limits.iter().any(|l| l["bound"] == "within"), "{text}");
    let s_report: serde_json::Value = serde_json::from_slice(&read(&s_dir, "operability.json")).unwrap();
    assert!(s_report["method"].as_str().unwrap().starts_with("search along Hs"));
    assert_eq!(s_report["cases_in_grid"], 16);
    // the CSV lists the cases the search ran, one row each
    let csv = String::from_utf8(read(&s_dir, "operability.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + found.cases);
    // shards hold whole groups; merged, they give the whole search's report
    let shards: Vec<Scratch> = (0..2).map(|k| tmp(&format!("search-shard{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        let shard = Shard::parse(&format!("{k}/2")).unwrap();
        sweep::run(&searched, SEARCHED, &opts(d, 1, shard), &no).unwrap();
    }
    let merged = tmp("search-merged");
    let dirs: Vec<PathBuf> = shards.iter().map(|d| d.to_path_buf()).collect();
    sweep::merge(&dirs, &merged).unwrap();
    for f in REPORT {
        assert_eq!(
            read(&s_dir, f),
            read(&merged, f),
            "{f}: whole search vs 2 shards merged"
        );
    }
    // a shard missing: the merge names it
    let e = sweep::merge(&dirs[..1], &tmp("search-half")).unwrap_err().to_string();
    assert!(e.contains("no shard holds heading 180°, Tp 10 s"), "{e}");
}

/// Case `k` of the folder `dir`, read back.
fn case_in(dir: &Path, k: usize) -> sweep::CaseResult {
    serde_json::from_slice(&read(dir, &format!("cases/{k:05}.json"))).unwrap()
}

/// Options that run every case its whole duration.
fn full_runs(dir: &Path) -> SweepOptions {
    SweepOptions {
        early_stop: false,
        ..opts(dir, 2, Shard::WHOLE)
    }
}

#[test]
fn an_early_stopped_case_has_its_full_runs_verdict() {
    let grid = spec(&SEARCHED.replace("search = \"limits\"\n", ""));
    let no = AtomicBool::new(false);
    let (early, full) = (tmp("early"), tmp("full"));
    sweep::run(&grid, SEARCHED, &opts(&early, 2, Shard::WHOLE), &no).unwrap();
    sweep::run(&grid, SEARCHED, &full_runs(&full), &no).unwrap();
    let mut stopped = 0;
    for k in 0..16 {
        let f = format!("cases/{k:05}.json");
        let (e, w) = (case_in(&early, k), case_in(&full, k));
        assert_eq!(
            (e.workable, e.compensation_workable),
            (w.workable, w.compensation_workable),
            "{f}: the verdicts"
        );
        assert_eq!(w.stopped_at_s, None, "{f}: a full run runs its duration");
        if let Some(t) = e.stopped_at_s {
            stopped += 1;
            assert!(t < grid.duration_s && !e.compensation_workable, "{f}: stopped at {t} s");
            // what it stopped for, the full run failed too
            for by in e.stopped_by.split('+') {
                assert!(
                    w.compensation_failing.split('+').any(|f| f == by),
                    "{f}: {by} in {}",
                    w.compensation_failing
                );
            }
        } else {
            assert_eq!(e, w, "{f}: a case that ran its duration is the full run's");
        }
    }
    assert!(stopped > 0, "some case stopped early");
    // looser criteria: the stopped cases they no longer fail for good run
    // again, and every verdict is a full run's under those criteria
    let loose_text = SEARCHED.replace(
        "max_tip_excursion_m = 0.10",
        "max_tip_excursion_m = 10.0\nforce_band_fraction = 100.0\nno_alarm = false",
    );
    let loose = spec(&loose_text.replace("search = \"limits\"\n", ""));
    let out = sweep::run(&loose, &loose_text, &opts(&early, 2, Shard::WHOLE), &no).unwrap();
    assert!(out.ran > 0 && out.rejudged < 16, "{out:?}");
    let fresh = tmp("loose-full");
    sweep::run(&loose, &loose_text, &full_runs(&fresh), &no).unwrap();
    for k in 0..16 {
        let (e, w) = (case_in(&early, k), case_in(&fresh, k));
        assert_eq!(
            (e.workable, e.compensation_workable),
            (w.workable, w.compensation_workable),
            "case {k}: the verdicts under the looser criteria"
        );
    }
}
