//! The built-in vessel: its hull (`assets/vessel/hull.gdf`), its mass
//! properties and the gangway's place on it (`assets/vessel/vessel.toml`), and
//! its RAOs (`assets/vessel/rao.toml`, written from the two by
//! `scripts/bem_rao.py`). The mass file is checked against the hull's
//! hydrostatics when it is read.

use super::hull::{Hull, Hydrostatics};
use super::{RaoError, RaoTable};
use serde::Deserialize;

pub const VESSEL_TOML: &str = include_str!("../../../assets/vessel/vessel.toml");
pub const HULL_GDF: &str = include_str!("../../../assets/vessel/hull.gdf");

/// How far the mass file may stray from the hull: the displacement by 0.1 %,
/// the metacentric heights by 1 cm (the file rounds them to 1 mm and 1 cm),
/// the centre of gravity from over the centre of buoyancy by 1 cm.
const DISPLACEMENT_TOLERANCE: f64 = 1e-3;
const GM_TOLERANCE_M: f64 = 0.01;
const TRIM_TOLERANCE_M: f64 = 0.01;

/// `vessel.toml`: a vessel's mass properties in its own axes (x forward, y to
/// port, z up, origin on the still waterline), m.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VesselSpec {
    pub name: String,
    /// The hull's GDF file and the RAO file, beside this one.
    pub hull: String,
    pub rao: String,
    pub water_density_kg_m3: f64,
    pub displacement_t: f64,
    pub centre_of_gravity_m: [f64; 3],
    /// About the centre of gravity: roll, pitch, yaw.
    pub radii_of_gyration_m: [f64; 3],
    pub gm_t_m: f64,
    pub gm_l_m: f64,
    /// Viscous roll damping added to the BEM's, a fraction of critical.
    pub roll_damping_fraction: f64,
    /// The pedestal's bottom centre, the base frame {0}.
    pub pedestal_m: [f64; 3],
}

/// The built-in vessel, read and checked.
#[derive(Debug, Clone)]
pub struct Ship {
    pub spec: VesselSpec,
    pub hull: Hull,
    pub hydrostatics: Hydrostatics,
}

impl Ship {
    /// The built-in vessel (tested to load).
    pub fn builtin() -> Self {
        Self::from_texts(
            VESSEL_TOML,
            HULL_GDF,
            "assets/vessel/vessel.toml",
            "assets/vessel/hull.gdf",
        )
        .expect("the built-in vessel is valid (tested)")
    }

    /// Reads a mass file and its hull and checks the one against the other.
    pub fn from_texts(vessel_toml: &str, hull_gdf: &str, vessel_file: &str, hull_file: &str) -> Result<Self, RaoError> {
        let spec: VesselSpec = crate::config::validate::parse_toml(vessel_toml, vessel_file)?;
        let hull = Hull::from_gdf(hull_gdf, hull_file).map_err(|e| RaoError::Vessel(e.to_string()))?;
        let hydrostatics = hull.hydrostatics();
        let wrong = |key: &str, reason: String| RaoError::Shape {
            file: vessel_file.into(),
            key: key.into(),
            reason,
        };
        let positive = [
            ("water_density_kg_m3", spec.water_density_kg_m3),
            ("displacement_t", spec.displacement_t),
        ];
        for (key, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(wrong(key, format!("must be positive, found {v}")));
            }
        }
        if !spec.radii_of_gyration_m.iter().all(|k| k.is_finite() && *k > 0.0) {
            return Err(wrong("radii_of_gyration_m", "must be positive".into()));
        }
        if !(0.0..=1.0).contains(&spec.roll_damping_fraction) {
            return Err(wrong("roll_damping_fraction", "must be in [0, 1]".into()));
        }
        let hull_t = spec.water_density_kg_m3 * hydrostatics.volume_m3 / 1000.0;
        if (spec.displacement_t - hull_t).abs() > DISPLACEMENT_TOLERANCE * hull_t {
            return Err(wrong(
                "displacement_t",
                format!(
                    "{} t is not the hull's {hull_t:.2} t (ρ × its volume)",
                    spec.displacement_t
                ),
            ));
        }
        let [xb, yb, _] = hydrostatics.centre_of_buoyancy_m;
        let [xg, yg, zg] = spec.centre_of_gravity_m;
        if (xg - xb).hypot(yg - yb) > TRIM_TOLERANCE_M {
            return Err(wrong(
                "centre_of_gravity_m",
                format!("must stand over the centre of buoyancy ({xb:.3}, {yb:.3}) for the hull to float level"),
            ));
        }
        let (gm_t, gm_l) = hydrostatics.metacentric_heights_m(zg);
        for (key, file_m, hull_m) in [("gm_t_m", spec.gm_t_m, gm_t), ("gm_l_m", spec.gm_l_m, gm_l)] {
            if (file_m - hull_m).abs() > GM_TOLERANCE_M {
                return Err(wrong(
                    key,
                    format!("{file_m} m is not the hull's {hull_m:.3} m with this KG"),
                ));
            }
        }
        if gm_t <= 0.0 {
            return Err(wrong(
                "centre_of_gravity_m",
                format!("leaves the vessel unstable (GM_T {gm_t:.3} m)"),
            ));
        }
        Ok(Ship {
            spec,
            hull,
            hydrostatics,
        })
    }

    /// The built-in RAOs as the simulator uses them: about the pedestal.
    pub fn rao_about_pedestal(&self) -> Result<RaoTable, RaoError> {
        let table = RaoTable::from_toml(super::rao::SOV_RAO_TOML, "assets/vessel/rao.toml")?;
        Ok(table.about_pedestal(self.spec.pedestal_m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_vessel_is_its_hull() {
        let ship = Ship::builtin();
        let h = ship.hydrostatics;
        eprintln!("{h:?}");
        // a ship's proportions: block coefficient and waterplane coefficient
        let cb = h.volume_m3 / (76.0 * 18.0 * 5.0);
        let cw = h.waterplane_area_m2 / (76.0 * 18.0);
        assert!(
            (0.6..0.75).contains(&cb) && (0.75..0.9).contains(&cw),
            "Cb {cb}, Cw {cw}"
        );
        // the RAO file names the mass file's centre of gravity as its reference
        let table = RaoTable::from_toml(super::super::rao::SOV_RAO_TOML, "rao.toml").unwrap();
        assert_eq!(table.frame().unwrap().reference_point_m, ship.spec.centre_of_gravity_m);
    }

    #[test]
    fn a_mass_file_that_is_not_the_hull_is_refused() {
        let cases = [
            (
                "displacement_t = 4877.16",
                "displacement_t = 4900.0",
                "displacement_t: 4900 t is not the hull's",
            ),
            ("gm_t_m = 1.594", "gm_t_m = 1.7", "gm_t_m: 1.7 m is not the hull's"),
            (
                "[-3.459, 0.0, 1.5]",
                "[-2.0, 0.0, 1.5]",
                "centre_of_gravity_m: must stand over",
            ),
            (
                "roll_damping_fraction = 0.08",
                "roll_damping_fraction = 2.0",
                "must be in [0, 1]",
            ),
        ];
        for (from, to, want) in cases {
            assert!(VESSEL_TOML.contains(from), "{from}");
            let text = VESSEL_TOML.replacen(from, to, 1);
            let e = Ship::from_texts(&text, HULL_GDF, "vessel.toml", "hull.gdf")
                .unwrap_err()
                .to_string();
            assert!(e.starts_with("vessel.toml: ") && e.contains(want), "{e}");
        }
    }
}
