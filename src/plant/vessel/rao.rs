//! Response amplitude operators: a table of complex vessel responses per unit
//! wave amplitude over wave frequency and heading (`assets/rao.toml`, generated
//! and explained by `scripts/make_rao.py`).

use nalgebra::Complex;
use serde::Deserialize;
use thiserror::Error;

/// The built-in RAO table.
pub const DEFAULT_RAO_TOML: &str = include_str!("../../../assets/rao.toml");

#[derive(Debug, Error)]
pub enum RaoError {
    #[error(transparent)]
    File(#[from] crate::validate::FileError),
    #[error("{file}: {key}: {reason}")]
    Shape { file: String, key: String, reason: String },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RaoFile {
    #[allow(dead_code)]
    vessel: String,
    omega_rad_s: Vec<f64>,
    heading_deg: Vec<f64>,
    surge: DofTable,
    sway: DofTable,
    heave: DofTable,
    roll: DofTable,
    pitch: DofTable,
    yaw: DofTable,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DofTable {
    amplitude: Vec<Vec<f64>>,
    phase_deg: Vec<Vec<f64>>,
}

/// RAOs of the six DOFs, as complex numbers (m/m, rad/m) on a grid.
#[derive(Debug, Clone)]
pub struct RaoTable {
    omega_rad_s: Vec<f64>,
    heading_deg: Vec<f64>,
    /// [dof][heading][omega]
    values: [Vec<Vec<Complex<f64>>>; 6],
}

impl RaoTable {
    /// The built-in table (`assets/rao.toml`).
    pub fn builtin() -> Self {
        Self::from_toml(DEFAULT_RAO_TOML, "assets/rao.toml").expect("the built-in RAO table is valid (tested)")
    }

    /// Parses and checks a table; `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, RaoError> {
        let raw: RaoFile = crate::validate::parse_toml(text, file)?;
        let shape = |key: &str, reason: String| RaoError::Shape {
            file: file.into(),
            key: key.into(),
            reason,
        };
        let increasing = |v: &[f64]| v.windows(2).all(|w| w[1] > w[0]);
        if raw.omega_rad_s.len() < 2 || !increasing(&raw.omega_rad_s) || raw.omega_rad_s[0] <= 0.0 {
            return Err(shape(
                "omega_rad_s",
                "needs at least two positive, increasing frequencies".into(),
            ));
        }
        if raw.heading_deg.len() < 2
            || !increasing(&raw.heading_deg)
            || raw.heading_deg[0] != 0.0
            || *raw.heading_deg.last().unwrap_or(&0.0) != 180.0
        {
            return Err(shape(
                "heading_deg",
                "needs increasing headings from 0 to 180 deg".into(),
            ));
        }
        let (nw, nh) = (raw.omega_rad_s.len(), raw.heading_deg.len());
        let tables = [
            ("surge", raw.surge, 1.0),
            ("sway", raw.sway, 1.0),
            ("heave", raw.heave, 1.0),
            ("roll", raw.roll, 1f64.to_radians()),
            ("pitch", raw.pitch, 1f64.to_radians()),
            ("yaw", raw.yaw, 1f64.to_radians()),
        ];
        let mut values: [Vec<Vec<Complex<f64>>>; 6] = Default::default();
        for (j, (name, t, scale)) in tables.into_iter().enumerate() {
            for (key, m) in [("amplitude", &t.amplitude), ("phase_deg", &t.phase_deg)] {
                if m.len() != nh || m.iter().any(|row| row.len() != nw) {
                    return Err(shape(
                        &format!("{name}.{key}"),
                        format!("must be {nh} rows (headings) of {nw} values (frequencies)"),
                    ));
                }
                if m.iter().flatten().any(|v| !v.is_finite()) {
                    return Err(shape(&format!("{name}.{key}"), "has a value that is not finite".into()));
                }
            }
            if t.amplitude.iter().flatten().any(|v| *v < 0.0) {
                return Err(shape(&format!("{name}.amplitude"), "has a negative amplitude".into()));
            }
            values[j] = t
                .amplitude
                .iter()
                .zip(&t.phase_deg)
                .map(|(a, p)| {
                    a.iter()
                        .zip(p)
                        .map(|(a, p)| Complex::from_polar(a * scale, p.to_radians()))
                        .collect()
                })
                .collect();
        }
        Ok(Self {
            omega_rad_s: raw.omega_rad_s,
            heading_deg: raw.heading_deg,
            values,
        })
    }

    /// Complex RAOs of the six DOFs at frequency `omega_rad_s` and heading
    /// `heading_deg` (any angle), interpolated bilinearly on the complex values.
    /// Frequencies beyond the table take its end values. For headings past 180°
    /// the port–starboard mirror image is used (sway, roll and yaw change sign).
    pub fn at(&self, omega_rad_s: f64, heading_deg: f64) -> [Complex<f64>; 6] {
        let h = heading_deg.rem_euclid(360.0);
        let (h, mirrored) = if h > 180.0 { (360.0 - h, true) } else { (h, false) };
        let (iw, fw) = bracket(&self.omega_rad_s, omega_rad_s);
        let (ih, fh) = bracket(&self.heading_deg, h);
        std::array::from_fn(|j| {
            let t = &self.values[j];
            let lerp = |row: &Vec<Complex<f64>>| row[iw] * (1.0 - fw) + row[iw + 1] * fw;
            let v = lerp(&t[ih]) * (1.0 - fh) + lerp(&t[ih + 1]) * fh;
            if mirrored && matches!(j, 1 | 3 | 5) {
                -v
            } else {
                v
            }
        })
    }
}

/// Index i and fraction f with x ≈ grid[i]·(1−f) + grid[i+1]·f, clamped to the grid.
fn bracket(grid: &[f64], x: f64) -> (usize, f64) {
    let n = grid.len();
    if x <= grid[0] {
        return (0, 0.0);
    }
    if x >= grid[n - 1] {
        return (n - 2, 1.0);
    }
    let i = grid.partition_point(|g| *g <= x).saturating_sub(1).min(n - 2);
    (i, (x - grid[i]) / (grid[i + 1] - grid[i]))
}
