//! The search for the limits against the whole grid, on the two built-in
//! sweeps (the hand-shaped table's and the SOV's): the same limits, the same
//! `limited_by` and `seeds_above`, from fewer cases. Minutes of closed-loop
//! runs: scripts/test.sh runs it in a release build.

use gangway_sim::drive::sweep::{self, Search, Shard, SweepOptions, SweepSpec};
use std::path::Path;
use std::sync::atomic::AtomicBool;

mod scratch;

fn limits(dir: &Path) -> (serde_json::Value, serde_json::Value) {
    let text = std::fs::read_to_string(dir.join("operability.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut monotone = Vec::new();
    for q in ["machine", "compensation"] {
        for l in v[q]["limits"].as_array_mut().unwrap() {
            monotone.push(l.as_object_mut().unwrap().remove("monotone").unwrap());
        }
    }
    (
        serde_json::json!([v["machine"]["limits"], v["compensation"]["limits"], v["cases"]]),
        serde_json::Value::Array(monotone),
    )
}

fn run(spec: &SweepSpec, text: &str, dir: &Path) {
    let opts = SweepOptions {
        out_dir: dir.to_path_buf(),
        jobs: None,
        shard: Shard::WHOLE,
        scene: Default::default(),
        progress: false,
        early_stop: true,
    };
    sweep::run(spec, text, &opts, &AtomicBool::new(false)).unwrap();
}

#[test]
#[ignore = "minutes of closed-loop runs (two sweeps of 90 cases as grids): scripts/test.sh runs it in release"]
fn the_search_and_the_grid_agree_on_the_built_in_sweeps() {
    for name in ["standard", "standard-sov"] {
        let (searched, text) = SweepSpec::load(name).unwrap();
        assert_eq!(searched.search, Search::Limits, "{name} asks for its limits");
        let grid = SweepSpec {
            search: Search::Grid,
            ..searched.clone()
        };
        let (s_dir, g_dir) = (
            scratch::scratch(&format!("search-{name}")),
            scratch::scratch(&format!("grid-{name}")),
        );
        run(&searched, &text, &s_dir);
        run(&grid, &text, &g_dir);
        let (found, unknown) = limits(&s_dir);
        let (all, monotone) = limits(&g_dir);
        assert!(unknown.as_array().unwrap().iter().all(|m| m.is_null()));
        // the grid checks the assumption the search rests on, line by line
        println!("{name}: the grid's lines monotone: {monotone}");
        assert!(
            monotone.as_array().unwrap().iter().all(|m| m == true),
            "{name}: {monotone}"
        );
        let (n_search, n_grid) = (found[2].as_u64().unwrap(), all[2].as_u64().unwrap());
        println!("{name}: the search ran {n_search} of the grid's {n_grid} cases");
        assert_eq!(n_grid, 90);
        assert!(n_search < n_grid);
        assert_eq!(found[0], all[0], "{name}: the machine's limits");
        assert_eq!(found[1], all[1], "{name}: the compensation's limits");
    }
}
