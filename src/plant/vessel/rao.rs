//! Response amplitude operators: a table of complex vessel responses per unit
//! wave amplitude over wave frequency and heading. The default sea's table
//! (`assets/rao.toml`, hand-shaped by `scripts/make_rao.py`) is given at the
//! pedestal. The built-in SOV's (`assets/vessel/rao.toml`) is written by
//! `scripts/bem_rao.py` from its hull and mass properties; other vessels'
//! come from their own files (`rao_files.rs`).
//!
//! Convention: a DOF moves as |H| a cos(ωt + arg H) for a wave a cos(ωt) at the
//! table's phase origin (the phase is a lead); the translations are those of the
//! table's reference point and the rotations are about it.

use nalgebra::Complex;
use serde::Deserialize;
use thiserror::Error;

/// The default sea's RAO table, hand-shaped, at the pedestal.
pub const DEFAULT_RAO_TOML: &str = include_str!("../../../assets/rao.toml");
/// The built-in SOV's RAO table, from the BEM, about its centre of gravity.
pub const SOV_RAO_TOML: &str = include_str!("../../../assets/vessel/rao.toml");

#[derive(Debug, Error)]
pub enum RaoError {
    #[error(transparent)]
    File(#[from] crate::config::validate::FileError),
    #[error("{file}: {key}: {reason}")]
    Shape { file: String, key: String, reason: String },
    #[error("{file}: line {line}: {reason}")]
    Line { file: String, line: usize, reason: String },
    #[error("{file}: {reason}")]
    Read { file: String, reason: String },
    #[error("{0}")]
    Vessel(String),
    /// The sea asks for what the table does not hold.
    #[error("{file}: {reason}")]
    Coverage { file: String, reason: String },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RaoFile {
    #[allow(dead_code)]
    vessel: String,
    /// The point whose translations the table gives, and about which it gives
    /// the rotations, m in the vessel's axes (absent: the pedestal).
    reference_point_m: Option<[f64; 3]>,
    /// Where the wave's phase is measured, m (absent: the reference point).
    phase_origin_m: Option<[f64; 2]>,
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
#[derive(Debug, Clone, PartialEq)]
pub struct RaoTable {
    omega_rad_s: Vec<f64>,
    heading_deg: Vec<f64>,
    /// [dof][heading][omega]
    values: [Vec<Vec<Complex<f64>>>; 6],
    /// Where the translations are given and the phase measured (`None`: at
    /// the pedestal, the base frame {0}).
    frame: Option<RaoFrame>,
    /// The file it was read from, for errors.
    file: String,
    /// Whether headings past 180° may take the mirror image of a table of
    /// 0 to 180°: the points it refers to (and, once moved, the pedestal) lie
    /// on the centreline.
    mirror_ok: bool,
}

/// The points a table refers to, m in the vessel's axes (x forward, y to
/// port, z up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RaoFrame {
    /// The point whose translations are given; the rotations are about it.
    pub reference_point_m: [f64; 3],
    /// The point (x, y) where the wave's phase is measured.
    pub phase_origin_m: [f64; 2],
}

/// Wave numbers k = ω²/g for the frame change (deep water).
const G_M_S2: f64 = super::irregular::STANDARD_GRAVITY_M_S2;

impl RaoTable {
    /// The default sea's table (`assets/rao.toml`), at the pedestal.
    pub fn builtin() -> Self {
        static TABLE: std::sync::OnceLock<RaoTable> = std::sync::OnceLock::new();
        TABLE
            .get_or_init(|| {
                Self::from_toml(DEFAULT_RAO_TOML, "assets/rao.toml").expect("the built-in RAO table is valid (tested)")
            })
            .clone()
    }

    /// The built-in SOV's table about its pedestal (read once).
    pub fn sov() -> Self {
        static TABLE: std::sync::OnceLock<RaoTable> = std::sync::OnceLock::new();
        TABLE
            .get_or_init(|| {
                super::ship::Ship::builtin()
                    .rao_about_pedestal()
                    .expect("the built-in SOV is valid (tested)")
            })
            .clone()
    }

    /// Parses and checks a table; `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, RaoError> {
        let raw: RaoFile = crate::config::validate::parse_toml(text, file)?;
        let shape = |key: &str, reason: String| RaoError::Shape {
            file: file.into(),
            key: key.into(),
            reason,
        };
        check_grid(&raw.omega_rad_s, &raw.heading_deg).map_err(|(key, reason)| shape(key, reason))?;
        if raw.phase_origin_m.is_some() && raw.reference_point_m.is_none() {
            return Err(shape("phase_origin_m", "needs reference_point_m beside it".into()));
        }
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !raw.reference_point_m.is_none_or(|p| finite(&p)) || !raw.phase_origin_m.is_none_or(|p| finite(&p)) {
            return Err(shape("reference_point_m", "has a value that is not finite".into()));
        }
        let frame = raw.reference_point_m.map(|r| RaoFrame {
            reference_point_m: r,
            phase_origin_m: raw.phase_origin_m.unwrap_or([r[0], r[1]]),
        });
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
            frame,
            file: file.into(),
            mirror_ok: on_centreline(frame),
        })
    }

    /// A table from its grid (`values[dof][heading][omega]`, m/m and rad/m),
    /// checked as a file's would be.
    pub fn from_grid(
        omega_rad_s: Vec<f64>,
        heading_deg: Vec<f64>,
        values: [Vec<Vec<Complex<f64>>>; 6],
        frame: Option<RaoFrame>,
        file: &str,
    ) -> Result<Self, RaoError> {
        let shape = |key: &str, reason: String| RaoError::Shape {
            file: file.into(),
            key: key.into(),
            reason,
        };
        check_grid(&omega_rad_s, &heading_deg).map_err(|(key, reason)| shape(key, reason))?;
        let (nw, nh) = (omega_rad_s.len(), heading_deg.len());
        for (j, t) in values.iter().enumerate() {
            if t.len() != nh || t.iter().any(|r| r.len() != nw) {
                return Err(shape(
                    DOF_NAMES[j],
                    format!("must be {nh} headings of {nw} frequencies"),
                ));
            }
            if t.iter().flatten().any(|v| !v.re.is_finite() || !v.im.is_finite()) {
                return Err(shape(DOF_NAMES[j], "has a value that is not finite".into()));
            }
        }
        Ok(Self {
            omega_rad_s,
            heading_deg,
            values,
            frame,
            file: file.into(),
            mirror_ok: on_centreline(frame),
        })
    }

    /// The frequencies (rad/s) and headings (deg) of the grid.
    pub fn grid(&self) -> (&[f64], &[f64]) {
        (&self.omega_rad_s, &self.heading_deg)
    }

    /// The value of DOF `dof` at grid point (`heading`, `omega`) indices.
    pub fn value(&self, dof: usize, heading: usize, omega: usize) -> Complex<f64> {
        self.values[dof][heading][omega]
    }

    /// The points the table refers to (`None`: the pedestal).
    pub fn frame(&self) -> Option<RaoFrame> {
        self.frame
    }

    /// The same rigid-body motion as RAOs of the pedestal (the base frame
    /// {0}, at `pedestal_m` in the table's axes), its phase measured at the
    /// pedestal: translations ξ_P = ξ_R + θ × (P − R) (linear, as the RAOs
    /// are), each value times e^{−ik d·(O − P)} for the phase origin O and the
    /// wave direction d. A table already about the pedestal comes back as it is.
    pub fn about_pedestal(&self, pedestal_m: [f64; 3]) -> RaoTable {
        let Some(frame) = self.frame else {
            return self.clone();
        };
        let r = frame.reference_point_m;
        let arm = [pedestal_m[0] - r[0], pedestal_m[1] - r[1], pedestal_m[2] - r[2]];
        let shift = [
            frame.phase_origin_m[0] - pedestal_m[0],
            frame.phase_origin_m[1] - pedestal_m[1],
        ];
        let mut values = self.values.clone();
        for (ih, h) in self.heading_deg.iter().enumerate() {
            let (sb, cb) = h.to_radians().sin_cos();
            for (iw, w) in self.omega_rad_s.iter().enumerate() {
                let k = w * w / G_M_S2;
                let phase = Complex::from_polar(1.0, -k * (cb * shift[0] + sb * shift[1]));
                let v: [Complex<f64>; 6] = std::array::from_fn(|j| self.values[j][ih][iw]);
                let (t, th) = ([v[0], v[1], v[2]], [v[3], v[4], v[5]]);
                let moved = [
                    t[0] + th[1] * arm[2] - th[2] * arm[1],
                    t[1] + th[2] * arm[0] - th[0] * arm[2],
                    t[2] + th[0] * arm[1] - th[1] * arm[0],
                    th[0],
                    th[1],
                    th[2],
                ];
                for j in 0..6 {
                    values[j][ih][iw] = moved[j] * phase;
                }
            }
        }
        RaoTable {
            values,
            frame: None,
            mirror_ok: self.mirror_ok && pedestal_m[1] == 0.0,
            ..self.clone()
        }
    }

    /// Whether the table holds a sea of peak frequency `omega_p_rad_s` at
    /// `heading_deg`: the peak inside its frequencies (components beyond them
    /// take the end values) and the heading inside its headings, or inside
    /// their mirror image for a table of 0 to 180° about the centreline.
    pub fn check_covers(&self, omega_p_rad_s: f64, heading_deg: f64) -> Result<(), RaoError> {
        let refuse = |reason: String| RaoError::Coverage {
            file: self.file.clone(),
            reason,
        };
        let (w0, w1) = (self.omega_rad_s[0], self.omega_rad_s[self.omega_rad_s.len() - 1]);
        if !(w0..=w1).contains(&omega_p_rad_s) {
            return Err(refuse(format!(
                "the sea's peak period {:.2} s lies outside the table's periods {:.2} to {:.2} s: refused",
                std::f64::consts::TAU / omega_p_rad_s,
                std::f64::consts::TAU / w1,
                std::f64::consts::TAU / w0,
            )));
        }
        if self.heading_index(heading_deg).is_none() {
            let (h0, h1) = (self.heading_deg[0], self.heading_deg[self.heading_deg.len() - 1]);
            return Err(refuse(format!(
                "heading {heading_deg} deg lies outside the table's headings {h0} to {h1} deg: refused"
            )));
        }
        Ok(())
    }

    /// The heading to look up and whether it is the mirror image of the one
    /// asked for, or `None` when the table does not hold it.
    fn heading_index(&self, heading_deg: f64) -> Option<(f64, bool)> {
        let h = heading_deg.rem_euclid(360.0);
        let (h0, h1) = (self.heading_deg[0], self.heading_deg[self.heading_deg.len() - 1]);
        if (h0..=h1).contains(&h) {
            return Some((h, false));
        }
        let m = 360.0 - h;
        (h0 == 0.0 && h1 == 180.0 && self.mirror_ok && (h0..=h1).contains(&m)).then_some((m, true))
    }

    /// Complex RAOs of the six DOFs at frequency `omega_rad_s` and heading
    /// `heading_deg` (any angle), interpolated bilinearly on the complex values.
    /// Frequencies beyond the table take its end values. For headings past 180°
    /// a table of 0 to 180° gives its port–starboard mirror image (sway, roll
    /// and yaw change sign); a heading the table does not hold (refused by
    /// [`Self::check_covers`]) takes the nearest end.
    pub fn at(&self, omega_rad_s: f64, heading_deg: f64) -> [Complex<f64>; 6] {
        let (h, mirrored) = self
            .heading_index(heading_deg)
            .unwrap_or((heading_deg.rem_euclid(360.0), false));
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

/// Whether the points a table refers to lie on the centreline (a table
/// without them is at the pedestal, on it).
fn on_centreline(frame: Option<RaoFrame>) -> bool {
    frame.is_none_or(|f| f.reference_point_m[1] == 0.0 && f.phase_origin_m[1] == 0.0)
}

/// The DOFs' names, in order.
pub const DOF_NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

/// A grid's frequencies positive and increasing, its headings increasing in
/// [0, 360]; the error names the key.
fn check_grid(omega_rad_s: &[f64], heading_deg: &[f64]) -> Result<(), (&'static str, String)> {
    let increasing = |v: &[f64]| v.windows(2).all(|w| w[1] > w[0]) && v.iter().all(|x| x.is_finite());
    if omega_rad_s.len() < 2 || !increasing(omega_rad_s) || omega_rad_s[0] <= 0.0 {
        return Err((
            "omega_rad_s",
            "needs at least two positive, increasing frequencies".into(),
        ));
    }
    if heading_deg.len() < 2
        || !increasing(heading_deg)
        || heading_deg[0] < 0.0
        || heading_deg[heading_deg.len() - 1] > 360.0
    {
        return Err((
            "heading_deg",
            "needs at least two increasing headings in [0, 360] deg".into(),
        ));
    }
    Ok(())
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
