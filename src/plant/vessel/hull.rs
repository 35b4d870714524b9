//! The hull's wetted surface, read from a WAMIT GDF file, and its
//! hydrostatics.
//!
//! A GDF file holds a title line, `ULEN GRAV`, `ISX ISY` (1: the file holds one
//! half and the other is its mirror image in x = 0 or y = 0), the panel count,
//! then four vertices a panel (x y z, three numbers each, as many to a line as
//! the writer likes). Vertices run anticlockwise seen from the water, so each
//! panel's normal points out of the hull. Ship axes: x forward, y to port, z
//! up, origin on the still waterline.

use thiserror::Error;

#[derive(Debug, Error, PartialEq)]
pub enum HullError {
    #[error("{file}: line {line}: {reason}")]
    Line { file: String, line: usize, reason: String },
    #[error("{file}: {reason}")]
    Shape { file: String, reason: String },
}

/// A panel's four vertices, m.
pub type Panel = [[f64; 3]; 4];

/// The wetted surface: every panel, both halves.
#[derive(Debug, Clone, PartialEq)]
pub struct Hull {
    pub panels: Vec<Panel>,
}

/// Hydrostatics of the wetted surface in still water, ship axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hydrostatics {
    /// Displaced volume, m³.
    pub volume_m3: f64,
    /// Centre of buoyancy, m.
    pub centre_of_buoyancy_m: [f64; 3],
    /// Waterplane area, m², and its centre (x, y), m.
    pub waterplane_area_m2: f64,
    pub centre_of_flotation_m: [f64; 2],
    /// Second moments of the waterplane about its centre: about the x axis
    /// (transverse, I_T) and the y axis (longitudinal, I_L), m⁴.
    pub waterplane_inertia_t_m4: f64,
    pub waterplane_inertia_l_m4: f64,
}

impl Hydrostatics {
    /// Transverse and longitudinal metacentric heights, m, for a centre of
    /// gravity `z_g_m` above the waterline: z_B + I / V − z_G.
    pub fn metacentric_heights_m(&self, z_g_m: f64) -> (f64, f64) {
        let zb = self.centre_of_buoyancy_m[2];
        (
            zb + self.waterplane_inertia_t_m4 / self.volume_m3 - z_g_m,
            zb + self.waterplane_inertia_l_m4 / self.volume_m3 - z_g_m,
        )
    }
}

impl Hull {
    /// Parses a GDF file's text; `file` names it in errors.
    pub fn from_gdf(text: &str, file: &str) -> Result<Self, HullError> {
        let err = |line: usize, reason: String| HullError::Line {
            file: file.into(),
            line,
            reason,
        };
        let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
        lines
            .next()
            .ok_or_else(|| err(1, "the file is empty (want a title line)".into()))?;
        let mut header = |what: &str, count: usize| -> Result<(usize, Vec<f64>), HullError> {
            let (n, l) = lines
                .next()
                .ok_or_else(|| err(0, format!("ends before the {what} line")))?;
            let fields: Vec<&str> = l.split_whitespace().take(count).collect();
            if fields.len() < count {
                return Err(err(n, format!("want {what}, found {l:?}")));
            }
            let values = fields
                .iter()
                .map(|f| {
                    f.parse::<f64>()
                        .map_err(|_| err(n, format!("{what}: {f:?} is not a number")))
                })
                .collect::<Result<Vec<_>, _>>()?;
            Ok((n, values))
        };
        let (n, ulen_grav) = header("ULEN GRAV", 2)?;
        if !(ulen_grav[0] > 0.0 && ulen_grav[1] > 0.0) {
            return Err(err(n, "ULEN and GRAV must be positive".into()));
        }
        let (n, sym) = header("ISX ISY", 2)?;
        let flag = |v: f64, name: &str| match v {
            0.0 => Ok(false),
            1.0 => Ok(true),
            _ => Err(err(n, format!("{name} must be 0 or 1, found {v}"))),
        };
        let (isx, isy) = (flag(sym[0], "ISX")?, flag(sym[1], "ISY")?);
        let (n, count) = header("panel count", 1)?;
        if count[0] < 1.0 || count[0].fract() != 0.0 || count[0] > 1e6 {
            return Err(err(
                n,
                format!("panel count must be a whole number in [1, 1e6], found {}", count[0]),
            ));
        }
        let count = count[0] as usize;
        let mut numbers = Vec::with_capacity(count * 12);
        for (n, l) in lines {
            for f in l.split_whitespace() {
                let v: f64 = f
                    .parse()
                    .map_err(|_| err(n, format!("vertex coordinate {f:?} is not a number")))?;
                if !v.is_finite() {
                    return Err(err(n, format!("vertex coordinate {f} is not finite")));
                }
                numbers.push((n, v));
            }
        }
        if numbers.len() != count * 12 {
            return Err(HullError::Shape {
                file: file.into(),
                reason: format!(
                    "{count} panels need {} coordinates (four vertices of three), found {}",
                    count * 12,
                    numbers.len()
                ),
            });
        }
        let mut panels: Vec<Panel> = numbers
            .chunks(12)
            .map(|c| std::array::from_fn(|v| std::array::from_fn(|k| c[3 * v + k].1)))
            .collect();
        for (i, p) in panels.iter().enumerate() {
            if p.iter().any(|v| v[2] > 1e-6) {
                return Err(err(
                    numbers[12 * i].0,
                    format!(
                        "panel {} rises above the waterline (z > 0): a GDF file holds the wetted surface",
                        i + 1
                    ),
                ));
            }
        }
        // the mirror images: reflected, with the vertex order reversed so the
        // normal still points out of the hull
        let mirror = |panels: &[Panel], axis: usize| -> Vec<Panel> {
            panels
                .iter()
                .map(|p| {
                    let mut q = [p[0], p[3], p[2], p[1]];
                    q.iter_mut().for_each(|v| v[axis] = -v[axis]);
                    q
                })
                .collect()
        };
        if isy {
            let m = mirror(&panels, 1);
            panels.extend(m);
        }
        if isx {
            let m = mirror(&panels, 0);
            panels.extend(m);
        }
        let hull = Hull { panels };
        let h = hull.hydrostatics();
        if h.volume_m3.is_nan() || h.volume_m3 <= 0.0 {
            return Err(HullError::Shape {
                file: file.into(),
                reason: format!(
                    "the panels enclose a volume of {:.3} m³: their normals must point out of the hull \
                     (vertices anticlockwise seen from the water)",
                    h.volume_m3
                ),
            });
        }
        Ok(hull)
    }

    /// The triangles of every panel (a quad whose two last vertices meet is
    /// one triangle).
    fn triangles(&self) -> impl Iterator<Item = [[f64; 3]; 3]> + '_ {
        self.panels
            .iter()
            .flat_map(|p| [[p[0], p[1], p[2]], [p[0], p[2], p[3]]])
    }

    /// Volume, centre of buoyancy and waterplane by the divergence theorem on
    /// the triangles (exact for a surface of plane triangles closed by the
    /// waterplane z = 0, which adds nothing to ∮ z n_z and whose own moments are
    /// minus the wetted surface's ∫ n_z, ∫ x n_z, …).
    pub fn hydrostatics(&self) -> Hydrostatics {
        let (mut v, mut mx, mut my, mut mz) = (0.0, 0.0, 0.0, 0.0);
        let (mut awp, mut ax, mut ay, mut axx, mut ayy) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for [a, b, c] in self.triangles() {
            let e1 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let e2 = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
            // area-weighted normal, 2 A n
            let n2 = [
                e1[1] * e2[2] - e1[2] * e2[1],
                e1[2] * e2[0] - e1[0] * e2[2],
                e1[0] * e2[1] - e1[1] * e2[0],
            ];
            let mean = |k: usize| (a[k] + b[k] + c[k]) / 3.0;
            // ∫ u² dA over the triangle = A/6 (u1² + u2² + u3² + u1u2 + u2u3 + u3u1)
            let sq =
                |k: usize| (a[k] * a[k] + b[k] * b[k] + c[k] * c[k] + a[k] * b[k] + b[k] * c[k] + c[k] * a[k]) / 6.0;
            let half = 0.5;
            v += half * n2[2] * mean(2);
            mx += half * n2[0] * sq(0) / 2.0;
            my += half * n2[1] * sq(1) / 2.0;
            mz += half * n2[2] * sq(2) / 2.0;
            awp -= half * n2[2];
            ax -= half * n2[2] * mean(0);
            ay -= half * n2[2] * mean(1);
            axx -= half * n2[2] * sq(0);
            ayy -= half * n2[2] * sq(1);
        }
        let (xf, yf) = (ax / awp, ay / awp);
        Hydrostatics {
            volume_m3: v,
            centre_of_buoyancy_m: [mx / v, my / v, mz / v],
            waterplane_area_m2: awp,
            centre_of_flotation_m: [xf, yf],
            waterplane_inertia_t_m4: ayy - awp * yf * yf,
            waterplane_inertia_l_m4: axx - awp * xf * xf,
        }
    }

    /// The waterline: every panel edge that lies on z = 0, as segments.
    pub fn waterline(&self) -> Vec<[[f64; 3]; 2]> {
        let on = |v: &[f64; 3]| v[2].abs() < 1e-6;
        self.panels
            .iter()
            .flat_map(|p| (0..4).map(move |i| [p[i], p[(i + 1) % 4]]))
            .filter(|[a, b]| on(a) && on(b) && (a[0] - b[0]).hypot(a[1] - b[1]) > 1e-9)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A box L × B × T as a GDF text, port half (ISY = 1), 2 × 1 × 1 panels a face.
    fn half_box(l: f64, b: f64, t: f64) -> String {
        let (x0, x1, y1) = (-l / 2.0, l / 2.0, b / 2.0);
        let panels = [
            // side y = B/2
            [[x0, y1, 0.0], [x0, y1, -t], [x1, y1, -t], [x1, y1, 0.0]],
            // bottom
            [[x0, 0.0, -t], [x1, 0.0, -t], [x1, y1, -t], [x0, y1, -t]],
            // bow x = L/2
            [[x1, 0.0, 0.0], [x1, y1, 0.0], [x1, y1, -t], [x1, 0.0, -t]],
            // stern x = −L/2
            [[x0, 0.0, 0.0], [x0, 0.0, -t], [x0, y1, -t], [x0, y1, 0.0]],
        ];
        let mut s = format!("box\n 1.0 9.81\n 0 1\n {}\n", panels.len());
        // listed clockwise seen from the water above: written in reverse
        for p in panels {
            for v in [p[0], p[3], p[2], p[1]] {
                s += &format!("{} {} {}\n", v[0], v[1], v[2]);
            }
        }
        s
    }

    #[test]
    fn a_box_has_the_closed_form_hydrostatics() {
        let (l, b, t) = (80.0, 18.0, 5.0);
        let h = Hull::from_gdf(&half_box(l, b, t), "box.gdf").unwrap().hydrostatics();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        assert!(close(h.volume_m3, l * b * t), "{h:?}");
        assert!(close(h.centre_of_buoyancy_m[2], -t / 2.0), "{h:?}");
        assert!(h.centre_of_buoyancy_m[0].abs() < 1e-9 && h.centre_of_buoyancy_m[1].abs() < 1e-9);
        assert!(close(h.waterplane_area_m2, l * b));
        assert!(close(h.waterplane_inertia_t_m4, l * b.powi(3) / 12.0));
        assert!(close(h.waterplane_inertia_l_m4, b * l.powi(3) / 12.0));
        // GM_T = −T/2 + B²/(12 T) − z_G
        let (gm_t, _) = h.metacentric_heights_m(1.0);
        assert!(close(gm_t, -t / 2.0 + b * b / (12.0 * t) - 1.0));
    }

    #[test]
    fn bad_files_name_the_line_and_what_is_wrong() {
        let good = half_box(80.0, 18.0, 5.0);
        let cases = [
            (good.replacen(" 0 1\n", " 0 2\n", 1), "line 3: ISY must be 0 or 1"),
            (good.replacen(" 4\n", " 5\n", 1), "5 panels need 60 coordinates"),
            (
                good.replacen("-40 9 0\n", "-40 nine 0\n", 1),
                "line 5: vertex coordinate \"nine\"",
            ),
            (good.replacen("-40 9 -5\n", "-40 9 5\n", 1), "rises above the waterline"),
        ];
        for (text, want) in cases {
            let e = Hull::from_gdf(&text, "hull.gdf").unwrap_err().to_string();
            assert!(e.starts_with("hull.gdf: ") && e.contains(want), "{e}");
        }
        // every panel turned inside out
        let turned: String = {
            let h = Hull::from_gdf(&good, "x").unwrap();
            let mut s = format!("box\n 1.0 9.81\n 0 0\n {}\n", h.panels.len());
            for p in &h.panels {
                for v in [p[0], p[3], p[2], p[1]] {
                    s += &format!("{} {} {}\n", v[0], v[1], v[2]);
                }
            }
            s
        };
        let e = Hull::from_gdf(&turned, "hull.gdf").unwrap_err().to_string();
        assert!(e.contains("normals must point out of the hull"), "{e}");
    }
}
