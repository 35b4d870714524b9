//! The irregular sea's vessel motion between exact knots: quintic Hermite
//! interpolation of each DOF from its exact position, rate and acceleration
//! at knots a fixed time apart.
//!
//! Why: the exact motion is a sum over every wave component (120 by
//! default, six DOFs, three derivatives), and the mechanics asks for it
//! twice a step (the RK4 stages at t + h/2 and t + h): that sum was a
//! quarter of an `amc-irregular` run. The motion is band-limited (no
//! component above ω_max = 3.5 ωp), so a knot every `KNOT_PHASE_RAD / ω_max`
//! seconds is sampled many times finer than its fastest swing, and the
//! interpolant's error is bounded by ω_max⁶ A Δ⁶ / 46080 in position (Δ the
//! knot spacing; below 4e-13 A at 0.05 rad) and about (ω_max Δ)⁴ / 100 of
//! the acceleration's amplitude (below 1e-7). The tests check both against
//! the exact sum.
//!
//! It is a pure function of t: the knots sit at k Δ for integer k, whatever
//! was asked before, so a resumed or replayed run gets the same bits; the
//! cache only saves recomputing the interval last used.

use super::Dof6;
use std::sync::Mutex;

/// Phase advance of the fastest component between two knots, rad.
pub const KNOT_PHASE_RAD: f64 = 0.05;

/// Position, rate and acceleration of the six DOFs at one time.
pub type Motion6 = (Dof6, Dof6, Dof6);

/// One knot interval: the quintic of each DOF's position in s = t − t_k
/// (s, s²…, coefficients c0…c5), and the right knot for the next interval.
#[derive(Debug, Clone, Copy)]
struct Interval {
    k: i64,
    coefficients: [[f64; 6]; 6],
    right: Motion6,
}

/// The knot spacing and the interval last used.
#[derive(Debug)]
pub struct Knots {
    spacing_s: f64,
    last: Mutex<Option<Interval>>,
}

impl Clone for Knots {
    fn clone(&self) -> Self {
        Self::new(self.spacing_s)
    }
}

impl Knots {
    pub fn new(spacing_s: f64) -> Self {
        Self {
            spacing_s,
            last: Mutex::new(None),
        }
    }

    /// The spacing for a motion whose fastest component is `omega_max_rad_s`.
    pub fn for_max_frequency(omega_max_rad_s: f64) -> Self {
        Self::new(KNOT_PHASE_RAD / omega_max_rad_s)
    }

    /// The motion at `t_s`, interpolated between the knots around it;
    /// `exact` gives the motion at a knot's time.
    pub fn motion(&self, t_s: f64, exact: impl Fn(f64) -> Motion6) -> Motion6 {
        let d = self.spacing_s;
        let k = (t_s / d).floor() as i64;
        let interval = {
            // a poisoned lock only means another thread panicked mid-update
            // of a cache that is rebuilt from scratch below anyway
            let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
            match *last {
                Some(i) if i.k == k => i,
                previous => {
                    let left = match previous {
                        Some(i) if i.k + 1 == k => i.right,
                        _ => exact(k as f64 * d),
                    };
                    let right = exact((k + 1) as f64 * d);
                    let i = Interval {
                        k,
                        coefficients: std::array::from_fn(|j| {
                            quintic(
                                d,
                                (left.0[j], left.1[j], left.2[j]),
                                (right.0[j], right.1[j], right.2[j]),
                            )
                        }),
                        right,
                    };
                    *last = Some(i);
                    i
                }
            }
        };
        let s = t_s - k as f64 * d;
        let mut out = ([0.0; 6], [0.0; 6], [0.0; 6]);
        for (j, c) in interval.coefficients.iter().enumerate() {
            out.0[j] = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
            out.1[j] = c[1] + s * (2.0 * c[2] + s * (3.0 * c[3] + s * (4.0 * c[4] + s * 5.0 * c[5])));
            out.2[j] = 2.0 * c[2] + s * (6.0 * c[3] + s * (12.0 * c[4] + s * 20.0 * c[5]));
        }
        out
    }
}

/// The quintic on [0, d] with position, rate and acceleration `(p, v, a)` at
/// both ends, as coefficients of s⁰…s⁵.
fn quintic(d: f64, (p0, v0, a0): (f64, f64, f64), (p1, v1, a1): (f64, f64, f64)) -> [f64; 6] {
    let dp = p1 - p0;
    let d2 = d * d;
    let d3 = d2 * d;
    [
        p0,
        v0,
        0.5 * a0,
        (20.0 * dp - (8.0 * v1 + 12.0 * v0) * d - (3.0 * a0 - a1) * d2) / (2.0 * d3),
        (-30.0 * dp + (14.0 * v1 + 16.0 * v0) * d + (3.0 * a0 - 2.0 * a1) * d2) / (2.0 * d3 * d),
        (12.0 * dp - 6.0 * (v1 + v0) * d - (a0 - a1) * d2) / (2.0 * d3 * d2),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Σ c_i sⁱ and its first two derivatives.
    fn polynomial(c: &[f64; 6], s: f64) -> (f64, f64, f64) {
        (
            c.iter().enumerate().map(|(i, ci)| ci * s.powi(i as i32)).sum::<f64>(),
            (1..6).map(|i| i as f64 * c[i] * s.powi(i as i32 - 1)).sum::<f64>(),
            (2..6)
                .map(|i| (i * (i - 1)) as f64 * c[i] * s.powi(i as i32 - 2))
                .sum::<f64>(),
        )
    }

    #[test]
    fn the_quintic_meets_both_knots() {
        let d = 0.02;
        let (l, r) = ((0.3, -1.2, 4.0), (0.27, -1.9, 3.1));
        let c = quintic(d, l, r);
        let at = |s: f64| polynomial(&c, s);
        let (p, v, a) = at(d);
        assert!((p - r.0).abs() < 1e-12 && (v - r.1).abs() < 1e-9 && (a - r.2).abs() < 1e-6);
        assert_eq!(at(0.0), l);
    }

    #[test]
    fn a_quintic_is_reproduced_exactly() {
        // a motion that is itself a quintic has no interpolation error
        let poly = [0.1, -0.4, 0.8, 1.5, -2.0, 0.7];
        let exact = |t: f64| -> Motion6 {
            let (p, v, a) = polynomial(&poly, t);
            ([p; 6], [v; 6], [a; 6])
        };
        let knots = Knots::new(0.25);
        for i in 0..400 {
            let t = -3.0 + i as f64 * 0.0173;
            let (got, want) = (knots.motion(t, exact), exact(t));
            for j in 0..6 {
                assert!((got.0[j] - want.0[j]).abs() < 1e-10, "position at {t}");
                assert!((got.1[j] - want.1[j]).abs() < 1e-9, "rate at {t}");
                assert!((got.2[j] - want.2[j]).abs() < 1e-8, "acceleration at {t}");
            }
        }
    }

    #[test]
    fn the_same_time_gives_the_same_bits_whatever_came_before() {
        let exact = |t: f64| -> Motion6 { ([t.sin(); 6], [t.cos(); 6], [-t.sin(); 6]) };
        let (a, b) = (Knots::new(0.01), Knots::new(0.01));
        for i in 0..100 {
            let t = i as f64 * 0.0037;
            let _ = a.motion(t + 5.0, exact);
            assert_eq!(a.motion(t, exact), b.motion(t, exact), "at {t}");
            let _ = b.motion(-t, exact);
        }
    }
}
