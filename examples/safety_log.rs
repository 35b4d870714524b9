//! Prints a scenario's safety log: `cargo run --release --example safety_log -- SCENARIO [PRESET]`.
use gangway_sim::drive::scenario::Scenario;
use gangway_sim::drive::session::{Session, SessionOptions};
use gangway_sim::plant::scene::SceneSource;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let sc = Scenario::load(args.get(1).map_or("amc", |s| s.as_str()))?;
    let opts = SessionOptions {
        controller: args.get(2).cloned(),
        ..Default::default()
    };
    let duration = sc.duration_s;
    let mut s = Session::load(sc, &SceneSource::default(), &opts)?;
    while s.t_s() < duration {
        s.run(s.steps() + 1, &mut [])?;
    }
    for e in s.rig().safety.log() {
        println!(
            "{:9.3} {:12} {:28} {:20} {}",
            e.t_s, e.event, e.name, e.severity, e.text
        );
    }
    Ok(())
}
