//! The tests of `case.rs`.

use super::*;

fn result(tip: f64, force: f64, stroke: f64, alarms: &[&str]) -> CaseResult {
    CaseResult {
        tip_excursion_m: tip,
        force_deviation_fraction: force,
        stroke_usage: stroke,
        alarms: alarms.iter().map(|a| a.to_string()).collect(),
        ..CaseResult::before_run(Case {
            index: 0,
            hs_m: 1.0,
            tp_s: 8.0,
            heading_deg: 180.0,
            seed: 1,
        })
    }
}

fn criteria() -> Criteria {
    Criteria {
        max_tip_excursion_m: 0.1,
        force_band_fraction: 0.25,
        max_stroke_usage: 0.9,
        no_alarm: true,
        max_prealarm_fraction: 0.1,
    }
}

fn judge_m(r: &CaseResult, mode: SweepMode, c: &Criteria) -> Vec<&'static str> {
    judge(r, mode, c, Question::Machine)
}

#[test]
fn each_criterion_fails_on_its_own_and_nan_fails() {
    let c = criteria();
    let b = SweepMode::Bumper;
    assert!(judge_m(&result(0.05, 0.2, 0.5, &[]), b, &c).is_empty());
    assert_eq!(judge_m(&result(0.2, 0.2, 0.5, &[]), b, &c), ["tip_excursion"]);
    assert_eq!(judge_m(&result(0.05, 0.3, 0.5, &[]), b, &c), ["force_band"]);
    assert!(
        judge_m(&result(0.05, 0.3, 0.5, &[]), SweepMode::Amc, &c).is_empty(),
        "AMC has no band"
    );
    assert_eq!(judge_m(&result(0.05, 0.2, 0.95, &[]), b, &c), ["stroke_usage"]);
    assert_eq!(judge_m(&result(0.05, 0.2, 0.5, &["pressure_high"]), b, &c), ["alarm"]);
    assert_eq!(judge_m(&result(f64::NAN, 0.2, 0.5, &[]), b, &c), ["tip_excursion"]);
    let mut d = result(0.05, 0.2, 0.5, &[]);
    d.status = RunStatus::Error("diverged".into());
    assert_eq!(judge_m(&d, b, &c), ["diverged"]);
}

#[test]
fn the_light_fails_a_case_and_the_compensation_sets_the_sea_limit_aside() {
    let c = criteria();
    let b = SweepMode::Bumper;
    let both = |r: &CaseResult| {
        (
            judge(r, b, &c, Question::Machine),
            judge(r, b, &c, Question::Compensation),
        )
    };
    // above the in-service sea limit: red for the machine, nothing for
    // the compensation
    let mut sea = result(0.05, 0.2, 0.5, &["sea_state"]);
    sea.light.red_s = 117.0;
    assert_eq!(both(&sea), (vec!["alarm", "red_light"], vec![]));
    // the sea limit's prealarm the whole time: yellow past the share
    let mut yellow = result(0.05, 0.2, 0.5, &[]);
    yellow.light.prealarm_fraction = 1.0;
    assert_eq!(both(&yellow), (vec!["prealarm"], vec![]));
    yellow.light.prealarm_fraction = 0.1;
    assert_eq!(both(&yellow).0, Vec::<&str>::new(), "a share at the limit passes");
    // another alarm counts for both questions
    let mut other = result(0.05, 0.2, 0.5, &["mru_disagree", "sea_state"]);
    other.light.red_s = 5.0;
    other.light_without_sea_limit.red_s = 5.0;
    assert_eq!(both(&other), (vec!["alarm", "red_light"], vec!["alarm", "red_light"]));
    // a lift-off held back (red) without any alarm still fails
    let mut held = result(0.05, 0.2, 0.5, &[]);
    held.light_without_sea_limit.red_s = 0.002;
    assert_eq!(both(&held).1, ["red_light"]);
    // a NaN share fails
    let mut nan = result(0.05, 0.2, 0.5, &[]);
    nan.light.prealarm_fraction = f64::NAN;
    assert_eq!(both(&nan).0, ["prealarm"]);
}

/// A sweep file's `[station]` puts every case's vessel on DP in that weather,
/// its gusts and reference noise seeded by the case's seed; a bad value is
/// named with its key; without the table no case has station keeping.
#[test]
fn a_sweeps_station_table_reaches_each_case_with_the_cases_seed() {
    let text = crate::drive::sweep::spec::BUILTIN[0].1;
    assert_eq!(text.matches("[criteria]").count(), 1);
    let with = text.replace(
        "[criteria]",
        "[station]\nwind_m_s = 15.0\ncurrent_m_s = 0.5\n[criteria]",
    );
    let spec = SweepSpec::from_toml(&with, "dp.toml").expect("a sweep on DP");
    let cases = spec.cases();
    let sc = scenario(&spec, &cases[1]);
    let st = sc.station.expect("on DP");
    assert_eq!((st.wind_m_s, st.current_m_s, st.seed), (15.0, 0.5, cases[1].seed));
    let bad = with.replace("wind_m_s = 15.0", "wind_m_s = -1.0");
    let e = SweepSpec::from_toml(&bad, "dp.toml").unwrap_err().to_string();
    assert!(e.contains("station.wind_m_s"), "{e}");
    let plain = SweepSpec::from_toml(text, "standard.toml").unwrap();
    assert!(scenario(&plain, &plain.cases()[0]).station.is_none());
}
