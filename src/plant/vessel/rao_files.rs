//! A vessel's RAOs from its own file: the simulator's table, a WAMIT `.4`
//! motion file, or a text table with OrcaFlex's column names. Each becomes a
//! [`RaoTable`] in the simulator's convention (m/m and rad/m, the phase a lead
//! on the wave crest at the phase origin), then moves to the pedestal.
//!
//! - WAMIT `.4`: a line per period, heading and mode: `PER BETA I |ξ| PHA RE IM`,
//!   the period in s (0 and negative periods, the zero- and infinite-frequency
//!   limits, are skipped), the heading in deg, modes 1–6. The motions are
//!   non-dimensional: translations per unit wave amplitude, rotations in rad
//!   per (amplitude / ULEN); the time dependence e^{iωt}, the phase a lead in
//!   deg. The complex value is read from RE and IM.
//! - OrcaFlex-style: blocks, each `HEADING <deg>` (or `DIRECTION <deg>`), a
//!   header line whose first column is `WP` (period, s), `WFR` (frequency,
//!   rad/s) or `WFH` (frequency, Hz) and whose others are `XA XP YA YP ZA ZP
//!   RXA RXP RYA RYP RZA RZP` in any order, then a row per period. Amplitudes
//!   in m/m and deg/m, phases lagging in deg: a DOF moves as A cos(ωt − φ).
//!   Lines starting with `#` are comments.

use super::rao::{RaoFrame, DOF_NAMES};
use super::{RaoError, RaoTable};
use nalgebra::Complex;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};

/// The formats a vessel's RAO file may be in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RaoFormat {
    /// The built-in SOV (`assets/vessel`): its hull's BEM table, about its
    /// pedestal. No other key goes with it.
    Sov,
    /// The simulator's own TOML table.
    Table,
    /// A WAMIT `.4` motion RAO file.
    Wamit,
    /// A text table with OrcaFlex's column names.
    Orcaflex,
}

/// A vessel from its RAO file, as a scenario's `[vessel.rao]` names it. The
/// points are in the file's axes (x forward, y to port, z up), m.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RaoFileConfig {
    pub format: RaoFormat,
    /// The file; relative paths are taken from the scenario file's folder.
    #[serde(default)]
    pub file: Option<PathBuf>,
    /// WAMIT's length scale ULEN, m (WAMIT files only).
    #[serde(default)]
    pub ulen_m: Option<f64>,
    /// The point whose translations the file gives (rotations about it); a
    /// table names its own.
    #[serde(default)]
    pub reference_point_m: Option<[f64; 3]>,
    /// Where the file's phases are measured (default: the reference point).
    #[serde(default)]
    pub phase_origin_m: Option<[f64; 2]>,
    /// The pedestal's bottom centre, the base frame {0}.
    #[serde(default)]
    pub pedestal_m: Option<[f64; 3]>,
}

impl RaoFileConfig {
    /// The built-in SOV.
    pub fn sov() -> Self {
        RaoFileConfig {
            format: RaoFormat::Sov,
            file: None,
            ulen_m: None,
            reference_point_m: None,
            phase_origin_m: None,
            pedestal_m: None,
        }
    }

    /// Names a relative file from `folder` (the scenario's or the sweep
    /// file's).
    pub fn resolve_from(&mut self, folder: &Path) {
        if let Some(file) = self.file.as_mut().filter(|f| f.is_relative()) {
            *file = folder.join(&*file);
        }
    }

    /// Reads the file and gives its RAOs about the pedestal.
    pub fn load(&self) -> Result<RaoTable, RaoError> {
        let bad = |key: &str, reason: &str| RaoError::Shape {
            file: "the scenario".into(),
            key: format!("vessel.rao.{key}"),
            reason: reason.into(),
        };
        if self.format == RaoFormat::Sov {
            let others = self.file.is_some()
                || self.pedestal_m.is_some()
                || self.reference_point_m.is_some()
                || self.phase_origin_m.is_some()
                || self.ulen_m.is_some();
            if others {
                return Err(bad(
                    "format",
                    "\"sov\" is the built-in vessel: it takes no file, pedestal_m, reference_point_m, \
                     phase_origin_m or ulen_m",
                ));
            }
            return Ok(RaoTable::sov());
        }
        let path = self
            .file
            .as_ref()
            .ok_or_else(|| bad("file", "is needed: the vessel's RAO file"))?;
        let pedestal_m = self
            .pedestal_m
            .ok_or_else(|| bad("pedestal_m", "is needed: where the gangway stands in the file's axes"))?;
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| RaoError::Read {
            file: name.clone(),
            reason: format!("cannot read the RAO file: {e}"),
        })?;
        let table = self.parse(&text, &name)?;
        Ok(table.about_pedestal(pedestal_m))
    }

    /// Parses the file's text (`file` names it in errors) into its table, in
    /// the file's frame.
    pub fn parse(&self, text: &str, file: &str) -> Result<RaoTable, RaoError> {
        let bad = |key: &str, reason: &str| RaoError::Shape {
            file: file.into(),
            key: key.into(),
            reason: reason.into(),
        };
        let finite = |p: &[f64]| p.iter().all(|v| v.is_finite());
        if !self.pedestal_m.is_none_or(|p| finite(&p)) {
            return Err(bad("pedestal_m", "has a value that is not finite"));
        }
        let frame = match (self.format, self.reference_point_m) {
            (RaoFormat::Sov, _) => None,
            (RaoFormat::Table, Some(_)) => {
                return Err(bad("reference_point_m", "a table names its own reference point"));
            }
            (RaoFormat::Table, None) => None,
            (_, None) => return Err(bad("reference_point_m", "is needed for a WAMIT or OrcaFlex file")),
            (_, Some(r)) if !finite(&r) => return Err(bad("reference_point_m", "has a value that is not finite")),
            (_, Some(r)) => Some(RaoFrame {
                reference_point_m: r,
                phase_origin_m: self.phase_origin_m.unwrap_or([r[0], r[1]]),
            }),
        };
        if self.ulen_m.is_some() != (self.format == RaoFormat::Wamit) {
            return Err(bad("ulen_m", "is given for a WAMIT file, and only for one"));
        }
        match self.format {
            RaoFormat::Sov => Ok(RaoTable::sov()),
            RaoFormat::Table => {
                if self.phase_origin_m.is_some() {
                    return Err(bad("phase_origin_m", "a table names its own phase origin"));
                }
                RaoTable::from_toml(text, file)
            }
            RaoFormat::Wamit => {
                let ulen = self.ulen_m.unwrap_or(1.0);
                if !(ulen.is_finite() && ulen > 0.0) {
                    return Err(bad("ulen_m", "must be positive"));
                }
                read_wamit(text, file, ulen, frame)
            }
            RaoFormat::Orcaflex => read_orcaflex(text, file, frame),
        }
    }
}

fn line_error(file: &str, line: usize, reason: String) -> RaoError {
    RaoError::Line {
        file: file.into(),
        line,
        reason,
    }
}

/// Frequency (rad/s) as a key that sorts: its bits (positive floats sort as
/// their bits do).
type Key = u64;

/// Values gathered by (heading, ω) with the line each came from, then laid on
/// a full grid or refused with the first hole.
struct Gathered {
    /// (heading bits, ω bits) → per DOF the value, if given
    cells: BTreeMap<(Key, Key), [Option<Complex<f64>>; 6]>,
}

impl Gathered {
    fn grid(self, file: &str, frame: Option<RaoFrame>, what: &str) -> Result<RaoTable, RaoError> {
        let mut headings: Vec<f64> = self.cells.keys().map(|k| f64::from_bits(k.0)).collect();
        let mut omegas: Vec<f64> = self.cells.keys().map(|k| f64::from_bits(k.1)).collect();
        for v in [&mut headings, &mut omegas] {
            v.sort_by(f64::total_cmp);
            v.dedup();
        }
        let mut values: [Vec<Vec<Complex<f64>>>; 6] = Default::default();
        for (j, t) in values.iter_mut().enumerate() {
            for h in &headings {
                let mut row = Vec::with_capacity(omegas.len());
                for w in &omegas {
                    let v = self.cells.get(&(h.to_bits(), w.to_bits())).and_then(|c| c[j]);
                    row.push(v.ok_or_else(|| RaoError::Shape {
                        file: file.into(),
                        key: DOF_NAMES[j].into(),
                        reason: format!("no {what} at heading {h} deg and period {:.4} s", TAU / w),
                    })?);
                }
                t.push(row);
            }
        }
        RaoTable::from_grid(omegas, headings, values, frame, file)
    }
}

fn number(file: &str, line: usize, field: usize, name: &str, text: &str) -> Result<f64, RaoError> {
    let v: f64 = text
        .parse()
        .map_err(|_| line_error(file, line, format!("field {field} ({name}): {text:?} is not a number")))?;
    if !v.is_finite() {
        return Err(line_error(
            file,
            line,
            format!("field {field} ({name}): {text} is not finite"),
        ));
    }
    Ok(v)
}

/// Heading in [0, 360) or refused.
fn heading(file: &str, line: usize, field: usize, v: f64) -> Result<f64, RaoError> {
    if (0.0..=360.0).contains(&v) {
        Ok(v)
    } else {
        Err(line_error(
            file,
            line,
            format!("field {field} (heading): {v} deg is outside [0, 360]"),
        ))
    }
}

fn read_wamit(text: &str, file: &str, ulen_m: f64, frame: Option<RaoFrame>) -> Result<RaoTable, RaoError> {
    const FIELDS: [&str; 7] = [
        "period",
        "heading",
        "mode",
        "modulus",
        "phase",
        "real part",
        "imaginary part",
    ];
    let mut g = Gathered { cells: BTreeMap::new() };
    for (i, l) in text.lines().enumerate() {
        let n = i + 1;
        let f: Vec<&str> = l.split_whitespace().collect();
        if f.is_empty() {
            continue;
        }
        if f.len() != 7 {
            return Err(line_error(
                file,
                n,
                format!("want 7 fields (PER BETA I |XI| PHA RE IM), found {}", f.len()),
            ));
        }
        let v: Vec<f64> = f
            .iter()
            .enumerate()
            .map(|(k, s)| number(file, n, k + 1, FIELDS[k], s))
            .collect::<Result<_, _>>()?;
        if v[0] <= 0.0 {
            continue; // the zero- and infinite-frequency limits
        }
        let beta = heading(file, n, 2, v[1])?;
        if v[2].fract() != 0.0 || !(1.0..=6.0).contains(&v[2]) {
            return Err(line_error(
                file,
                n,
                format!("field 3 (mode): {} is not a mode 1 to 6", f[2]),
            ));
        }
        let mode = v[2] as usize - 1;
        let scale = if mode >= 3 { 1.0 / ulen_m } else { 1.0 };
        let cell = g.cells.entry((beta.to_bits(), (TAU / v[0]).to_bits())).or_default();
        if cell[mode].is_some() {
            return Err(line_error(
                file,
                n,
                format!("mode {} at this period and heading is given twice", mode + 1),
            ));
        }
        cell[mode] = Some(Complex::new(v[5], v[6]) * scale);
    }
    if g.cells.is_empty() {
        return Err(RaoError::Read {
            file: file.into(),
            reason: "holds no motion RAOs".into(),
        });
    }
    g.grid(file, frame, "mode")
}

/// OrcaFlex's column names, per DOF: amplitude then phase.
const ORCAFLEX_COLUMNS: [(&str, &str); 6] = [
    ("XA", "XP"),
    ("YA", "YP"),
    ("ZA", "ZP"),
    ("RXA", "RXP"),
    ("RYA", "RYP"),
    ("RZA", "RZP"),
];

/// An OrcaFlex block's header: its first column's kind (`WP`, `WFR`, `WFH`),
/// each DOF's amplitude and phase columns, and its width.
type Header = (String, [(usize, usize); 6], usize);

fn read_orcaflex(text: &str, file: &str, frame: Option<RaoFrame>) -> Result<RaoTable, RaoError> {
    let mut g = Gathered { cells: BTreeMap::new() };
    // the block's heading and its header: the first column's kind and where each DOF's columns are
    let mut beta: Option<f64> = None;
    let mut header: Option<Header> = None;
    for (i, l) in text.lines().enumerate() {
        let n = i + 1;
        let t = l.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let f: Vec<&str> = t.split_whitespace().collect();
        let first = f[0].to_ascii_uppercase();
        if first == "HEADING" || first == "DIRECTION" {
            if f.len() != 2 {
                return Err(line_error(file, n, format!("want `{} <deg>`, found {t:?}", f[0])));
            }
            beta = Some(heading(file, n, 2, number(file, n, 2, "heading", f[1])?)?);
            header = None;
            continue;
        }
        if first.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
            let names: Vec<String> = f.iter().map(|s| s.to_ascii_uppercase()).collect();
            if !["WP", "WFR", "WFH"].contains(&names[0].as_str()) {
                return Err(line_error(
                    file,
                    n,
                    format!("field 1: {:?} is not WP, WFR or WFH (period, rad/s or Hz)", f[0]),
                ));
            }
            if beta.is_none() {
                return Err(line_error(file, n, "a header before any `HEADING <deg>` line".into()));
            }
            let find = |c: &str| names.iter().position(|x| x == c);
            let mut cols = [(0, 0); 6];
            for (j, (a, p)) in ORCAFLEX_COLUMNS.iter().enumerate() {
                match (find(a), find(p)) {
                    (Some(ia), Some(ip)) => cols[j] = (ia, ip),
                    _ => return Err(line_error(file, n, format!("the header has no {a} and {p} columns"))),
                }
            }
            header = Some((names[0].clone(), cols, names.len()));
            continue;
        }
        let (Some(b), Some((kind, cols, width))) = (beta, header.as_ref()) else {
            return Err(line_error(
                file,
                n,
                "a row before its `HEADING <deg>` and header lines".into(),
            ));
        };
        if f.len() != *width {
            return Err(line_error(
                file,
                n,
                format!("want {width} fields as the header, found {}", f.len()),
            ));
        }
        let x = number(file, n, 1, kind, f[0])?;
        if x <= 0.0 {
            return Err(line_error(file, n, format!("field 1 ({kind}): {x} must be positive")));
        }
        let omega = match kind.as_str() {
            "WP" => TAU / x,
            "WFH" => TAU * x,
            _ => x,
        };
        let cell = g.cells.entry((b.to_bits(), omega.to_bits())).or_default();
        if cell.iter().any(Option::is_some) {
            return Err(line_error(file, n, "this period at this heading is given twice".into()));
        }
        for (j, (ia, ip)) in cols.iter().enumerate() {
            let (a_name, p_name) = ORCAFLEX_COLUMNS[j];
            let amp = number(file, n, ia + 1, a_name, f[*ia])?;
            if amp < 0.0 {
                return Err(line_error(
                    file,
                    n,
                    format!("field {} ({a_name}): amplitude {amp} is negative", ia + 1),
                ));
            }
            let lag = number(file, n, ip + 1, p_name, f[*ip])?;
            let scale = if j >= 3 { 1f64.to_radians() } else { 1.0 };
            cell[j] = Some(Complex::from_polar(amp * scale, -lag.to_radians()));
        }
    }
    if g.cells.is_empty() {
        return Err(RaoError::Read {
            file: file.into(),
            reason: "holds no RAO rows".into(),
        });
    }
    g.grid(file, frame, "row")
}
