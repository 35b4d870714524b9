//! Which columns are plotted, and how: the runner's PNG files and the window's
//! live plots, both as [`PanelSpec`]s over the schema's columns.

use super::schema::{PanelSpec, Scale, Series};

const S: Scale = Scale::Si;

/// The runner's PNG files: (file name, panels).
pub static PNG_PLOTS: [(&str, &[PanelSpec]); 3] = [
    (
        "actuators.png",
        &[
            PanelSpec {
                title: "slew rate (rpm) and valve signals",
                series: &[
                    Series::new("slew rpm", "slew_rate_rad_s", Scale::Rpm),
                    Series::new("u_slew", "u_slew", S),
                    Series::new("u_luff", "u_luff", S),
                    Series::new("u_tele", "u_tele", S),
                ],
            },
            PanelSpec {
                title: "cylinder velocities (m/s)",
                series: &[
                    Series::new("luff cylinder", "luff_cyl_vel_m_s", S),
                    Series::new("telescopic cylinder", "tele_cyl_vel_m_s", S),
                ],
            },
            PanelSpec {
                title: "joints (rad, m)",
                series: &[
                    Series::new("slew rad", "slew_rad", S),
                    Series::new("luff rad", "luff_rad", S),
                    Series::new("telescope m", "telescope_m", S),
                ],
            },
        ],
    ),
    (
        "pressures.png",
        &[
            PanelSpec {
                title: "pump and slew lines (bar)",
                series: &[
                    Series::new("pump", "p_pump_pa", Scale::Bar),
                    Series::new("slew A", "p_slew_a_pa", Scale::Bar),
                    Series::new("slew B", "p_slew_b_pa", Scale::Bar),
                ],
            },
            PanelSpec {
                title: "luffing cylinder (bar)",
                series: &[
                    Series::new("piston side", "p_luff_a_pa", Scale::Bar),
                    Series::new("rod side", "p_luff_b_pa", Scale::Bar),
                ],
            },
            PanelSpec {
                title: "telescopic cylinder (bar)",
                series: &[
                    Series::new("piston side", "p_tele_a_pa", Scale::Bar),
                    Series::new("rod side", "p_tele_b_pa", Scale::Bar),
                ],
            },
        ],
    ),
    (
        "tip.png",
        &[
            PanelSpec {
                title: "tip and ship, world x (m)",
                series: &[Series::new("tip x", "tip_x_m", S), Series::new("ship x", "ship_x_m", S)],
            },
            PanelSpec {
                title: "tip and ship, world z (m)",
                series: &[Series::new("tip z", "tip_z_m", S), Series::new("ship z", "ship_z_m", S)],
            },
            PanelSpec {
                title: "contact force (N)",
                series: &[Series::new("contact", "contact_force_n", S)],
            },
        ],
    ),
];

/// The window's live plots, left to right. The tip is shown about the
/// reference AMC pose's tip (9.3 m, 1.82 m) so that it shares the ship's axis.
pub static LIVE_PLOTS: [PanelSpec; 4] = [
    PanelSpec {
        title: "tip",
        series: &[
            Series::new("tip x m", "tip_x_m", Scale::Minus(9.3)),
            Series::new("tip z m", "tip_z_m", Scale::Minus(1.82)),
            Series::new("ship x m", "ship_x_m", S),
            Series::new("ship z m", "ship_z_m", S),
        ],
    },
    PanelSpec {
        title: "force",
        series: &[Series::new("contact N", "contact_force_n", S)],
    },
    PanelSpec {
        title: "pressures",
        series: &[
            Series::new("luff A bar", "p_luff_a_pa", Scale::Bar),
            Series::new("luff B bar", "p_luff_b_pa", Scale::Bar),
            Series::new("tele A bar", "p_tele_a_pa", Scale::Bar),
            Series::new("tele B bar", "p_tele_b_pa", Scale::Bar),
        ],
    },
    PanelSpec {
        title: "valves",
        series: &[
            Series::new("u slew", "u_slew", S),
            Series::new("u luff", "u_luff", S),
            Series::new("u tele", "u_tele", S),
        ],
    },
];

/// The `compare` command's lines, one per preset: (panel title, column, scale).
pub static COMPARE_PLOTS: [(&str, &str, Scale); 3] = [
    (
        "tip motion in the world, x (mm from the start)",
        "tip_x_m",
        Scale::MmFromFirst,
    ),
    (
        "tip motion in the world, z (mm from the start)",
        "tip_z_m",
        Scale::MmFromFirst,
    ),
    ("contact force (N)", "contact_force_n", Scale::Si),
];

#[cfg(test)]
mod tests {
    use super::super::schema::column;
    use super::*;

    #[test]
    fn every_plotted_column_is_a_numeric_column_of_the_schema() {
        let all = PNG_PLOTS
            .iter()
            .flat_map(|(_, p)| p.iter())
            .chain(LIVE_PLOTS.iter())
            .flat_map(|p| p.series.iter().map(|s| s.column))
            .chain(COMPARE_PLOTS.iter().map(|c| c.1));
        for name in all {
            let c = column(name).unwrap_or_else(|| panic!("no column {name}"));
            assert!(matches!(c.read, super::super::schema::Read::Number(_)), "{name}");
        }
    }
}
