//! The DP's footprint: the largest distance of the ship's origin from its set
//! point, and the thrust it takes, in the design wind and current (15 m/s and
//! 0.5 m/s from ahead) in each sea of the standard sweep, and in the design
//! condition (Hs 2.5 m, Tp 8 s, head seas) with the DP's cycle halved and
//! quartered (without the reference noise, which each cycle draws anew). The book's station-keeping chapter quotes it.
//!
//! `cargo run --release --example station_footprint [-- SCALE]`: SCALE
//! multiplies the DP's closed-loop natural periods (1: the file's), to show
//! how the footprint depends on the DP's tuning.

use gangway_sim::plant::station::{Hull, Station, StationConfig, StationParams};
use gangway_sim::plant::vessel::{IrregularConfig, IrregularSea, RaoTable};
use std::sync::Arc;

/// Settled after ten minutes; judged over the next `judged_s`.
const SETTLE_S: f64 = 600.0;

fn footprint(params: &StationParams, hs_m: f64, tp_s: f64, travel_deg: f64, seed: u64, judged_s: f64) -> (f64, f64) {
    let config = StationConfig {
        dp: true,
        wind_m_s: 15.0,
        wind_from_deg: 0.0,
        current_m_s: 0.5,
        current_from_deg: 0.0,
        seed,
    };
    let sea = IrregularSea::new(
        &IrregularConfig {
            heading_deg: travel_deg,
            seed,
            ..IrregularConfig::new(hs_m, tp_s)
        },
        &RaoTable::builtin(),
    )
    .expect("a sea of the standard sweep");
    let mut s = Station::new(Arc::new(params.clone()), config, Hull::builtin(), Some(&sea));
    let dt = 0.1;
    let (mut peak, mut thrust) = (0.0_f64, 0.0_f64);
    let n = ((SETTLE_S + judged_s) / dt).round() as u64;
    for k in 0..n {
        let t = k as f64 * dt;
        s.advance(t, t + dt);
        if t >= SETTLE_S {
            peak = peak.max(s.offset_m());
            thrust = thrust.max(s.thrust()[0].abs() / params.dp.thrust_max[0]);
        }
    }
    (peak, thrust)
}

fn main() {
    let mut params = StationParams::builtin();
    if let Some(a) = std::env::args().nth(1) {
        let scale: f64 = match a.parse() {
            Ok(v) if v > 0.0 => v,
            _ => {
                eprintln!("SCALE '{a}' is not a positive number");
                std::process::exit(2);
            }
        };
        params.dp.natural_period_s = params.dp.natural_period_s.map(|t| t * scale);
        println!("the DP's natural periods: {:?} s", params.dp.natural_period_s);
    }
    println!("sea (Hs m, Tp s, waves towards deg): footprint m over 20 min after 10 min, peak surge thrust / capacity");
    for tp in [6.0, 8.0, 10.0] {
        for heading in [150.0, 180.0, 210.0] {
            for hs in [1.0, 1.5, 2.0, 2.5, 3.0] {
                let (a, ta) = footprint(&params, hs, tp, heading, 1, 1200.0);
                let (b, tb) = footprint(&params, hs, tp, heading, 2, 1200.0);
                println!(
                    "Hs {hs:.1} Tp {tp:>4.1} heading {heading:>5.1}: {:.2} m, thrust {:.0} %",
                    a.max(b),
                    100.0 * ta.max(tb)
                );
            }
        }
    }
    // the position reference's noise is drawn once a cycle, so another cycle
    // draws another realisation of it: the cycle's own effect is judged
    // without it
    println!("design condition (Hs 2.5 m, Tp 8 s, head seas), three hours, no reference noise, by DP cycle:");
    for cycle in [0.25, 0.125, 0.0625] {
        let mut p = params.clone();
        p.dp.cycle_s = cycle;
        p.dp.reference_noise_m = 0.0;
        let (peak, thrust) = footprint(&p, 2.5, 8.0, 180.0, 1, 3.0 * 3600.0);
        println!(
            "cycle {cycle} s: footprint {peak:.4} m, peak surge thrust {:.2} %",
            100.0 * thrust
        );
    }
}
