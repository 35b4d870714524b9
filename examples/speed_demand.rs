//! What the sea asks of the actuators, whatever the controller: the actuator
//! speeds that hold the tip exactly still in the world while the vessel moves,
//! against the speeds the machine has (its valves fully open, measured in the
//! open-loop tests and written into the `enhanced` preset's feedforward).
//!
//! For each case of the standard sweep (every Hs, Tp, heading and seed), the
//! tip is held where it is at t = 0 (the AMC pose, on the platform face). At
//! every 0.05 s of the 20-minute run the inverse kinematics gives the joints
//! that put it there, the actuator map their lengths, and a central difference
//! over ±5 ms their speeds (its error is below 10⁻⁴ of the speed at wave
//! frequencies). A demand above the machine's speed is one no controller can
//! meet: the tip must move, and in bumper mode the contact is lost.
//!
//! `cargo run --release --example speed_demand [-- SWEEP_FILE [SAMPLE_S]]`

use gangway_sim::drive::sweep::spec::SweepSpec;
use gangway_sim::model::kinematics::{inverse_kinematics_near, tip_in_base, JointVector};
use gangway_sim::plant::scene::Scene;
use gangway_sim::plant::vessel::VesselConfig;
use nalgebra::Point3;

/// The default sampling interval, s (the figures hold at 0.025 and 0.0125 s).
const SAMPLE_S: f64 = 0.05;
const DIFF_S: f64 = 0.005;

/// The peak demanded speed of each actuator in each direction (out, in), in
/// the actuator's units (motor rad/s, m/s), and the time each demand exceeds
/// the machine's speed, s.
struct Demand {
    peak: [[f64; 2]; 3],
    over_s: [[f64; 2]; 3],
}

fn demand(scene: &Scene, duration_s: f64, sample_s: f64, capacity: &[[f64; 2]; 3]) -> Result<Demand, String> {
    let model = &scene.model;
    let q0 = JointVector::new(0.0, 0.0, 1.5);
    let v0 = scene.vessel.state(0.0);
    let target = v0.world_from_vessel * tip_in_base(model, &q0);
    let lengths_at = |t: f64, near: f64| -> Result<(JointVector, [f64; 3]), String> {
        let v = scene.vessel.state(t);
        let in_base: Point3<f64> = v.world_from_vessel.inverse() * target;
        let q = inverse_kinematics_near(model, &in_base, near).map_err(|e| format!("t = {t} s: {e}"))?;
        let (s, _) = scene.actuators.positions_and_transmission(&q);
        Ok((q, [s[0], s[1], s[2]]))
    };
    let mut d = Demand {
        peak: [[0.0; 2]; 3],
        over_s: [[0.0; 2]; 3],
    };
    let n = (duration_s / sample_s).round() as u64;
    let mut slew = 0.0;
    for k in 0..=n {
        let t = k as f64 * sample_s;
        let (q, _) = lengths_at(t, slew)?;
        slew = q[0];
        let (_, before) = lengths_at((t - DIFF_S).max(0.0), slew)?;
        let (_, after) = lengths_at(t + DIFF_S, slew)?;
        let span = t + DIFF_S - (t - DIFF_S).max(0.0);
        for a in 0..3 {
            let rate = (after[a] - before[a]) / span;
            let dir = usize::from(rate < 0.0);
            d.peak[a][dir] = d.peak[a][dir].max(rate.abs());
            if rate.abs() > capacity[a][dir] {
                d.over_s[a][dir] += sample_s;
            }
        }
    }
    Ok(d)
}

fn main() -> Result<(), String> {
    let file = std::env::args().nth(1).unwrap_or_else(|| "standard".into());
    let sample_s = match std::env::args().nth(2) {
        Some(a) => a.parse::<f64>().map_err(|e| format!("SAMPLE_S '{a}': {e}"))?,
        None => SAMPLE_S,
    };
    if !(sample_s > DIFF_S && sample_s.is_finite()) {
        return Err(format!("SAMPLE_S must be over {DIFF_S} s"));
    }
    let (spec, _) = SweepSpec::load(&file).map_err(|e| e.to_string())?;
    let base = Scene::builtin(&VesselConfig::Still).map_err(|e| e.to_string())?;
    let preset = base
        .params
        .control
        .presets
        .get("enhanced")
        .ok_or("no enhanced preset")?;
    // the machine's speeds: the reciprocals of the enhanced preset's
    // feedforward (valve fraction per unit speed, from the open-loop tests)
    let capacity: [[f64; 2]; 3] = std::array::from_fn(|a| {
        let g = preset.actuator(a);
        [1.0 / g.k_ff_out, 1.0 / g.k_ff_in]
    });
    let names = ["slew motor (rad/s)", "luff cylinder (m/s)", "telescope cylinder (m/s)"];
    for (a, name) in names.iter().enumerate() {
        println!(
            "the machine's {name}: out {:.4}, in {:.4}",
            capacity[a][0], capacity[a][1]
        );
    }
    println!("case (Hs m, Tp s, heading deg, seed): peak demand / the machine's speed, out and in, per actuator; time over it, s");
    // the worst demand over the seeds and actuators, per (Tp, heading, Hs)
    let mut worst_of: std::collections::BTreeMap<(u64, u64, u64), f64> = Default::default();
    for case in spec.cases() {
        let scene = Scene::builtin(&VesselConfig::Irregular(spec.sea(&case))).map_err(|e| e.to_string())?;
        let d = demand(&scene, spec.duration_s, sample_s, &capacity)?;
        let cell = |a: usize| {
            format!(
                "{:.2}/{:.2} ({:.1}/{:.1} s)",
                d.peak[a][0] / capacity[a][0],
                d.peak[a][1] / capacity[a][1],
                d.over_s[a][0],
                d.over_s[a][1]
            )
        };
        println!(
            "Hs {:.1} Tp {:>4.1} {:>5.1}° seed {}: slew {}, luff {}, telescope {}",
            case.hs_m,
            case.tp_s,
            case.heading_deg,
            case.seed,
            cell(0),
            cell(1),
            cell(2)
        );
        let worst = (0..3)
            .flat_map(|a| (0..2).map(move |k| (a, k)))
            .map(|(a, k)| d.peak[a][k] / capacity[a][k])
            .fold(0.0, f64::max);
        let key = (case.tp_s.to_bits(), case.heading_deg.to_bits(), case.hs_m.to_bits());
        let w = worst_of.entry(key).or_default();
        *w = w.max(worst);
    }
    println!("the highest Hs whose every seed's demand is within the machine's speeds (Tp s, heading deg):");
    let mut lines: std::collections::BTreeMap<(u64, u64), (Option<f64>, Option<f64>)> = Default::default();
    for (&(tp, heading, hs), &w) in &worst_of {
        let hs = f64::from_bits(hs);
        let line = lines.entry((tp, heading)).or_default();
        // Hs in increasing order: the limit is the last Hs before the first over
        if line.1.is_none() {
            if w > 1.0 {
                line.1 = Some(hs);
            } else {
                line.0 = Some(hs);
            }
        }
    }
    for ((tp, heading), (ok, over)) in &lines {
        let (tp, heading) = (f64::from_bits(*tp), f64::from_bits(*heading));
        let ok = ok.map_or("none".into(), |h| format!("{h:.1} m"));
        let over = over.map_or("none in the grid".into(), |h| format!("{h:.1} m"));
        println!("Tp {tp:>4.1} s, {heading:>5.1}°: {ok} (first over: {over})");
    }
    Ok(())
}
