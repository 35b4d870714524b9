//! The book's scenario reference (`docs/src/formats/scenarios.md`) against
//! the reader itself: every key the reader takes has a row, every row is a
//! key it takes, the required keys are the ones whose absence is refused,
//! the ranges are the range table's, and every example on the page reads.

use gangway_sim::config::limits::{self, InputRange};
use gangway_sim::drive::scenario::Scenario;
use std::collections::BTreeSet;

const PAGE: &str = include_str!("../docs/src/formats/scenarios.md");

/// The smallest scenario: its required keys.
const MINIMAL: &str = "duration_s = 10.0\n[initial]\nslew_deg = 0.0\nluff_deg = 0.0\ntelescope_m = 1.5\n";

/// The keys the reader expects where `probe` (a scenario with an unknown
/// key `zzz`) has it, from its own error message.
fn expected(probe: &str) -> Vec<String> {
    let e = Scenario::from_toml(probe, "probe.toml").expect_err(probe).to_string();
    let list = e
        .split("unknown field `zzz`, expected ")
        .nth(1)
        .unwrap_or_else(|| panic!("not an unknown-key error: {e}"));
    let list = list.strip_prefix("one of ").unwrap_or(list);
    list.lines()
        .next()
        .unwrap_or("")
        .split(", ")
        .map(|k| k.trim().trim_matches('`').to_string())
        .collect()
}

/// Every key path the reader takes, as the page writes them.
fn reader_keys() -> BTreeSet<String> {
    let mut keys = BTreeSet::new();
    let with = |table: &str, body: &str| format!("{MINIMAL}{table}\n{body}zzz = 1\n");
    for k in expected(&format!("zzz = 1\n{MINIMAL}")) {
        // the tables' own keys are listed below
        if !matches!(
            k.as_str(),
            "initial" | "vessel" | "load" | "platform" | "control" | "mru" | "events" | "faults" | "safety" | "station"
        ) {
            keys.insert(k);
        }
    }
    let initial = "duration_s = 10.0\n[initial]\nslew_deg = 0.0\nluff_deg = 0.0\ntelescope_m = 1.5\nzzz = 1\n";
    for k in expected(initial) {
        keys.insert(format!("initial.{k}"));
    }
    for (table, prefix) in [
        ("[load]", "load"),
        ("[platform]", "platform"),
        ("[control]", "control"),
        ("[mru]", "mru"),
        ("[safety]", "safety"),
        ("[station]", "station"),
        ("[[events]]", "events[]"),
        ("[[faults]]", "faults[]"),
    ] {
        for k in expected(&with(table, "")) {
            keys.insert(format!("{prefix}.{k}"));
        }
    }
    keys.insert("vessel.kind".into());
    for k in expected(&with("[vessel]", "kind = \"irregular\"\nhs_m = 1.0\ntp_s = 8.0\n")) {
        keys.insert(format!("vessel.{k}"));
    }
    let dofs = expected(&with("[vessel]", "kind = \"regular\"\n"));
    assert_eq!(dofs, ["surge", "sway", "heave", "roll", "pitch", "yaw"]);
    keys.insert("vessel.<dof>".into());
    let harmonic =
        format!("{MINIMAL}[vessel]\nkind = \"regular\"\nsurge = {{ amplitude = 0.1, period_s = 9.0, zzz = 1 }}\n");
    for k in expected(&harmonic) {
        keys.insert(format!("vessel.<dof>.{k}"));
    }
    keys
}

/// The reference table's rows: (keys, type, unit, range, default, required).
fn rows() -> Vec<(Vec<String>, Vec<String>)> {
    let table = PAGE.split("## Every key").nth(1).expect("the page has its table");
    table
        .lines()
        .skip_while(|l| !l.starts_with("| key"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            let cells: Vec<String> = l
                .trim()
                .trim_matches('|')
                .split('|')
                .map(|c| c.trim().to_string())
                .collect();
            // "`a`, `b` (regular)": each key in backticks before any remark
            let keys = cells[0]
                .split('(')
                .next()
                .unwrap_or("")
                .split(", ")
                .map(|k| k.trim().trim_matches('`').to_string())
                .collect();
            (keys, cells)
        })
        .collect()
}

#[test]
fn the_reference_lists_every_key_the_reader_takes_and_no_other() {
    let reader = reader_keys();
    let page: BTreeSet<String> = rows().into_iter().flat_map(|(k, _)| k).collect();
    let missing: Vec<&String> = reader.difference(&page).collect();
    let extra: Vec<&String> = page.difference(&reader).collect();
    assert!(
        missing.is_empty(),
        "keys the reader takes that the page leaves out: {missing:?}"
    );
    assert!(extra.is_empty(), "rows for keys the reader refuses: {extra:?}");
    // every row says its type, and whether it is required
    for (keys, cells) in rows() {
        assert_eq!(cells.len(), 6, "{keys:?}: {cells:?}");
        assert!(!cells[1].is_empty() && !cells[5].is_empty(), "{keys:?}: {cells:?}");
    }
}

#[test]
fn the_required_keys_are_the_ones_a_file_cannot_leave_out() {
    Scenario::from_toml(MINIMAL, "minimal.toml").expect("the required keys alone make a scenario");
    let required: Vec<String> = rows()
        .into_iter()
        .filter(|(_, c)| c[5] == "**yes**")
        .flat_map(|(k, _)| k)
        .collect();
    assert_eq!(
        required,
        [
            "duration_s",
            "initial.slew_deg",
            "initial.luff_deg",
            "initial.telescope_m"
        ]
    );
    for key in &required {
        let name = key.rsplit('.').next().unwrap_or(key);
        let without: String = MINIMAL
            .lines()
            .filter(|l| !l.starts_with(&format!("{name} =")))
            .map(|l| format!("{l}\n"))
            .collect();
        let e = Scenario::from_toml(&without, "short.toml").expect_err(key).to_string();
        assert!(e.contains(&format!("missing field `{name}`")), "{key}: {e}");
    }
}

#[test]
fn the_references_ranges_are_the_range_tables() {
    let table: [(&str, InputRange); 11] = [
        ("load.tip_mass_kg", limits::TIP_MASS_KG),
        ("control.force_target_n", limits::FORCE_TARGET_N),
        ("vessel.hs_m", limits::HS_M),
        ("vessel.tp_s", limits::TP_S),
        ("vessel.gamma", limits::GAMMA),
        ("vessel.heading_deg", limits::HEADING_DEG),
        ("events[].hs_m", limits::HS_M),
        ("events[].tp_s", limits::TP_S),
        ("events[].heading_deg", limits::HEADING_DEG),
        ("events[].u_slew", limits::JOYSTICK),
        ("events[].tip_vel_m_s", limits::TIP_VELOCITY_M_S),
    ];
    let rows = rows();
    for (key, range) in table {
        let (_, cells) = rows
            .iter()
            .find(|(k, _)| k.iter().any(|k| k == key))
            .unwrap_or_else(|| panic!("no row for {key}"));
        assert!(
            cells[3].contains(&range.text()),
            "{key}: the page says {:?}, the range table {}",
            cells[3],
            range.text()
        );
    }
    // the drifts and the regular amplitudes, two ranges in one cell
    let cell = |key: &str| rows.iter().find(|(k, _)| k.iter().any(|k| k == key)).unwrap().1[3].clone();
    for r in [limits::MRU_DRIFT_RATE_M_S, limits::LOAD_CELL_DRIFT_RATE_N_S] {
        assert!(cell("faults[].rate").contains(&r.text()), "{}", r.text());
    }
    for r in [limits::REGULAR_TRANSLATION_M, limits::REGULAR_ROTATION_RAD] {
        assert!(cell("vessel.<dof>.amplitude").contains(&r.text()), "{}", r.text());
    }
}

#[test]
fn every_example_on_the_page_reads() {
    let blocks: Vec<&str> = PAGE
        .split("```toml\n")
        .skip(1)
        .map(|b| b.split("```").next().unwrap_or(""))
        .collect();
    assert_eq!(blocks.len(), 4, "the annotated file and one example per vessel kind");
    let mut kinds = BTreeSet::new();
    for b in blocks {
        let s = Scenario::from_toml(b, "example.toml").unwrap_or_else(|e| panic!("{e}\n{b}"));
        kinds.insert(format!("{:?}", s.vessel).split('(').next().unwrap_or("").to_string());
    }
    assert_eq!(kinds.len(), 3, "still, regular and irregular: {kinds:?}");
}

#[test]
fn an_unknown_key_is_named_at_its_own_line() {
    // in a table whose `kind` picks its keys, the reader itself points at
    // the table's header
    let text = format!("{MINIMAL}[vessel]\nkind = \"irregular\"\nhs_m = 1.0\n\ntp_s = 8.0\nhs_max = 2.0\n");
    let e = Scenario::from_toml(&text, "mine.toml").unwrap_err().to_string();
    assert!(e.contains("line 11") && e.contains("hs_max = 2.0"), "{e}");
    assert!(
        e.contains("unknown field `hs_max`") && e.contains("expected one of"),
        "{e}"
    );
}
