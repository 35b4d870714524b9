//! The trace schema: one table of every column, with its unit, its meaning,
//! how to read it from a [`Sample`] and, where the summary reports its
//! extremes, under which key and in which unit. The CSV header and rows, the
//! summary's extremes, the book's column table, the PNG plots and the live
//! plots all come from [`COLUMNS`].

use super::decimal::Sci;
use crate::math::units::{pa_to_bar, rad_s_to_rpm};
use crate::plant::sim::Sample;

/// How a column is read from a sample.
#[derive(Clone, Copy)]
pub enum Read {
    Number(fn(&Sample) -> f64),
    Text(fn(&Sample) -> String),
}

/// The summary reports `{min, max}` of a column, over every step, as `key`,
/// converted by `convert` (the summary speaks bar and rpm). A conversion is
/// a positive scale, non-decreasing, so the summary converts the column's
/// two extremes, not every value.
#[derive(Clone, Copy)]
pub struct Extreme {
    pub key: &'static str,
    pub convert: fn(f64) -> f64,
}

/// One trace column.
#[derive(Clone, Copy)]
pub struct Column {
    /// CSV header (the unit is its suffix).
    pub name: &'static str,
    pub unit: &'static str,
    /// One line for the book's column table.
    pub meaning: &'static str,
    pub read: Read,
    pub extreme: Option<Extreme>,
}

impl Column {
    /// The numeric value of this column for `s` (`None` for a text column).
    pub fn number(&self, s: &Sample) -> Option<f64> {
        match self.read {
            Read::Number(f) => Some(f(s)),
            Read::Text(_) => None,
        }
    }

    /// The CSV cell: numbers in `{:.9e}` (every digit an f64 round trip of the
    /// plots needs, and fixed width for diffs), text as it is.
    pub fn cell(&self, s: &Sample) -> Cell {
        self.cell_with(s, false)
    }

    /// The CSV cell; with `exact`, a number is the shortest text that reads
    /// back as the same f64 (every bit).
    pub fn cell_with(&self, s: &Sample, exact: bool) -> Cell {
        match self.read {
            Read::Number(f) if exact => Cell::Text(format!("{:e}", f(s))),
            Read::Number(f) => Cell::Number(Sci::new(f(s))),
            Read::Text(f) => Cell::Text(f(s)),
        }
    }
}

/// One CSV cell's text: a number's on the stack, or owned text.
pub enum Cell {
    Number(Sci),
    Text(String),
}

impl Cell {
    pub fn as_str(&self) -> &str {
        match self {
            Cell::Number(n) => n.as_str(),
            Cell::Text(t) => t,
        }
    }
}

impl AsRef<[u8]> for Cell {
    fn as_ref(&self) -> &[u8] {
        self.as_str().as_bytes()
    }
}

fn same(v: f64) -> f64 {
    v
}

const fn num(name: &'static str, unit: &'static str, meaning: &'static str, f: fn(&Sample) -> f64) -> Column {
    Column {
        name,
        unit,
        meaning,
        read: Read::Number(f),
        extreme: None,
    }
}

const fn with_extreme(c: Column, key: &'static str, convert: fn(f64) -> f64) -> Column {
    Column {
        extreme: Some(Extreme { key, convert }),
        ..c
    }
}

const fn text(name: &'static str, meaning: &'static str, f: fn(&Sample) -> String) -> Column {
    Column {
        name,
        unit: "",
        meaning,
        read: Read::Text(f),
        extreme: None,
    }
}

fn relief_names(s: &Sample) -> String {
    let names = ["slew", "luff", "telescope"];
    let open: Vec<&str> = (0..3).filter(|k| s.reliefs.open[*k]).map(|k| names[k]).collect();
    open.join("+")
}

/// Every trace column, in CSV order.
pub static COLUMNS: [Column; 40] = [
    num("t_s", "s", "simulated time", |s| s.t_s),
    num("slew_rad", "rad", "slew angle (URDF coordinates)", |s| {
        s.joints.position[0]
    }),
    num("luff_rad", "rad", "boom elevation (URDF coordinates)", |s| {
        s.joints.position[1]
    }),
    num("telescope_m", "m", "telescope extension from retracted", |s| {
        s.joints.position[2]
    }),
    with_extreme(
        num("slew_rate_rad_s", "rad/s", "slew rate", |s| s.joints.rate[0]),
        "slew_rate_rpm",
        rad_s_to_rpm,
    ),
    num("luff_rate_rad_s", "rad/s", "luff rate", |s| s.joints.rate[1]),
    num("telescope_rate_m_s", "m/s", "telescope rate", |s| s.joints.rate[2]),
    with_extreme(
        num(
            "motor_speed_rad_s",
            "rad/s",
            "slew motor speed (gear ratio × slew rate)",
            |s| s.actuators.motor_speed_rad_s,
        ),
        "motor_speed_rad_s",
        same,
    ),
    num(
        "luff_cyl_len_m",
        "m",
        "luffing cylinder length between its mounts",
        |s| s.actuators.luff_cylinder.length_m,
    ),
    with_extreme(
        num("luff_cyl_vel_m_s", "m/s", "luffing cylinder rate", |s| {
            s.actuators.luff_cylinder.velocity_m_s
        }),
        "luff_cyl_vel_m_s",
        same,
    ),
    num("tele_cyl_len_m", "m", "telescopic cylinder length", |s| {
        s.actuators.tele_cylinder.length_m
    }),
    with_extreme(
        num("tele_cyl_vel_m_s", "m/s", "telescopic cylinder rate", |s| {
            s.actuators.tele_cylinder.velocity_m_s
        }),
        "tele_cyl_vel_m_s",
        same,
    ),
    with_extreme(
        num(
            "p_pump_pa",
            "Pa",
            "pump outlet (pressure pipe, pump end), absolute",
            |s| s.pressures.pump_pa,
        ),
        "p_pump_bar",
        pa_to_bar,
    ),
    with_extreme(
        num("p_slew_a_pa", "Pa", "slew motor line A", |s| s.pressures.slew.a_pa),
        "p_slew_a_bar",
        pa_to_bar,
    ),
    with_extreme(
        num("p_slew_b_pa", "Pa", "slew motor line B", |s| s.pressures.slew.b_pa),
        "p_slew_b_bar",
        pa_to_bar,
    ),
    with_extreme(
        num("p_luff_a_pa", "Pa", "luffing cylinder piston side", |s| {
            s.pressures.luff.a_pa
        }),
        "p_luff_a_bar",
        pa_to_bar,
    ),
    with_extreme(
        num("p_luff_b_pa", "Pa", "luffing cylinder rod side", |s| {
            s.pressures.luff.b_pa
        }),
        "p_luff_b_bar",
        pa_to_bar,
    ),
    with_extreme(
        num("p_tele_a_pa", "Pa", "telescopic cylinder piston side", |s| {
            s.pressures.tele.a_pa
        }),
        "p_tele_a_bar",
        pa_to_bar,
    ),
    with_extreme(
        num("p_tele_b_pa", "Pa", "telescopic cylinder rod side", |s| {
            s.pressures.tele.b_pa
        }),
        "p_tele_b_bar",
        pa_to_bar,
    ),
    num("u_slew", "1", "slew DCV spool command, −1 … 1", |s| {
        s.valve_signals[0]
    }),
    num("u_luff", "1", "luff DCV spool command, −1 … 1", |s| {
        s.valve_signals[1]
    }),
    num("u_tele", "1", "telescope DCV spool command, −1 … 1", |s| {
        s.valve_signals[2]
    }),
    num("ship_x_m", "m", "vessel surge", |s| s.vessel.surge_m),
    num("ship_y_m", "m", "vessel sway", |s| s.vessel.sway_m),
    num("ship_z_m", "m", "vessel heave", |s| s.vessel.heave_m),
    num("ship_roll_rad", "rad", "vessel roll", |s| s.vessel.roll_rad),
    num("ship_pitch_rad", "rad", "vessel pitch", |s| s.vessel.pitch_rad),
    num("ship_yaw_rad", "rad", "vessel yaw", |s| s.vessel.yaw_rad),
    num("tip_x_m", "m", "bumper point, world x", |s| s.tip_in_world.x),
    num("tip_y_m", "m", "bumper point, world y", |s| s.tip_in_world.y),
    num("tip_z_m", "m", "bumper point, world z", |s| s.tip_in_world.z),
    with_extreme(
        num("contact_force_n", "N", "bumper normal force on the platform", |s| {
            s.contact_force_n
        }),
        "contact_force_n",
        same,
    ),
    text("mode", "operating mode: `joint`, `amc` or `bumper`", |s| {
        s.control.mode.name().into()
    }),
    num(
        "min_pressure_pa",
        "Pa",
        "lowest absolute pressure of any hydraulic node",
        |s| s.pressures.min_pa,
    ),
    text(
        "relief_open",
        "relief valves passing flow (`slew`, `luff`, `telescope`, joined by `+`)",
        relief_names,
    ),
    text(
        "alarms",
        "active alarms joined by `+` (the names are listed below)",
        |s| s.control.alarms.names(),
    ),
    text(
        "safety_state",
        "`normal`, `prealarm`, `alarm`, `lift_off` or `estop`",
        |s| s.control.safety.state.name().into(),
    ),
    text(
        "traffic_light",
        "the light at the gangway root: `green`, `yellow` or `red`",
        |s| s.control.safety.state.light().name().into(),
    ),
    text(
        "warning_remaining_s",
        "s to the automatic lift-off while `alarm` counts down (empty otherwise)",
        |s| {
            s.control
                .safety
                .warning_remaining_s
                .map_or(String::new(), |v| format!("{v:.3}"))
        },
    ),
    text(
        "faults",
        "injected faults in effect, joined by `+` (`kind` or `kind:axis`; empty when none)",
        |s| s.control.safety.faults.names(),
    ),
];

/// The column named `name`.
pub fn column(name: &str) -> Option<&'static Column> {
    COLUMNS.iter().find(|c| c.name == name)
}

/// The CSV header.
pub fn header() -> impl Iterator<Item = &'static str> {
    COLUMNS.iter().map(|c| c.name)
}

/// One CSV row.
pub fn row(s: &Sample) -> impl Iterator<Item = Cell> + '_ {
    row_with(s, false)
}

/// One CSV row, every number exact with `exact` (see [`Column::cell_with`]).
pub fn row_with(s: &Sample, exact: bool) -> impl Iterator<Item = Cell> + '_ {
    COLUMNS.iter().map(move |c| c.cell_with(s, exact))
}

/// The book's column table (Markdown, `docs/src/formats/trace.md`), one row per column.
pub fn markdown_table() -> String {
    let mut t = String::from("| column | unit | meaning |\n|---|---|---|\n");
    for c in &COLUMNS {
        let unit = if c.unit.is_empty() { "text" } else { c.unit };
        t.push_str(&format!("| `{}` | {} | {} |\n", c.name, unit, c.meaning));
    }
    t
}

/// How a plotted line shows a column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scale {
    /// As stored (SI).
    Si,
    /// Pa shown in bar.
    Bar,
    /// rad/s shown in rpm.
    Rpm,
    /// Minus a fixed offset (a position shown about its working point), same unit.
    Minus(f64),
    /// Minus the first sample's value, × 1000 (m shown as mm from the start).
    MmFromFirst,
}

/// One plotted line: a label, a column and how to show it.
#[derive(Debug, Clone, Copy)]
pub struct Series {
    pub label: &'static str,
    pub column: &'static str,
    pub scale: Scale,
}

impl Series {
    pub const fn new(label: &'static str, column: &'static str, scale: Scale) -> Self {
        Self { label, column, scale }
    }

    /// The points of this line over `samples`: (t, value).
    pub fn points<'a>(&self, samples: impl Iterator<Item = &'a Sample>) -> Vec<(f64, f64)> {
        let Some(c) = column(self.column) else {
            return Vec::new();
        };
        let mut first = None;
        samples
            .filter_map(|s| {
                let v = c.number(s)?;
                let shown = match self.scale {
                    Scale::Si => v,
                    Scale::Bar => pa_to_bar(v),
                    Scale::Rpm => rad_s_to_rpm(v),
                    Scale::Minus(o) => v - o,
                    Scale::MmFromFirst => (v - *first.get_or_insert(v)) * 1e3,
                };
                Some((s.t_s, shown))
            })
            .collect()
    }
}

/// A plot panel: a title and its lines.
#[derive(Debug, Clone, Copy)]
pub struct PanelSpec {
    pub title: &'static str,
    pub series: &'static [Series],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_carry_their_unit() {
        for (k, c) in COLUMNS.iter().enumerate() {
            assert!(COLUMNS[..k].iter().all(|o| o.name != c.name), "{} twice", c.name);
            let suffix = match c.unit {
                "s" => "_s",
                "rad" => "_rad",
                "m" => "_m",
                "rad/s" => "_rad_s",
                "m/s" => "_m_s",
                "Pa" => "_pa",
                "N" => "_n",
                _ => "",
            };
            assert!(c.name.ends_with(suffix), "{} in {}", c.name, c.unit);
        }
    }

    #[test]
    fn extremes_have_unique_keys() {
        let keys: Vec<_> = COLUMNS.iter().filter_map(|c| c.extreme.map(|e| e.key)).collect();
        for (k, key) in keys.iter().enumerate() {
            assert!(!keys[..k].contains(key), "{key} twice");
        }
        assert_eq!(keys.len(), 12);
    }

    /// The summary converts a column's two extremes, not every value: each
    /// conversion must keep the order of any two values.
    #[test]
    fn every_conversion_of_an_extreme_keeps_order() {
        let mut values: Vec<f64> = (-400..=400).map(|k| f64::from(k) * 1.37e4).collect();
        values.extend([
            -1e9,
            -1.0,
            -1e-12,
            -0.0,
            0.0,
            1e-12,
            1.0,
            2.5e7,
            1e9,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ]);
        values.sort_by(f64::total_cmp);
        for e in COLUMNS.iter().filter_map(|c| c.extreme) {
            for w in values.windows(2) {
                assert!(
                    (e.convert)(w[0]) <= (e.convert)(w[1]),
                    "{}: {} and {}",
                    e.key,
                    w[0],
                    w[1]
                );
            }
        }
    }
}
