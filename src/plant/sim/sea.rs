//! The sea's changes on the fly: a ramp of its scale (a new Hs) and a fade
//! into another sea (a new Tp or heading), each smooth in the motion's rate.

use super::Simulation;
use crate::plant::vessel::VesselState;

/// A smooth ramp (smoothstep: no jump in the motion's rate) of the sea's
/// scale from `from` at `t0_s` to `to` at `t1_s` (a linear sea: motions scale
/// with the wave height, so Hs × s is the sea).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SeaScale {
    pub from: f64,
    pub to: f64,
    pub t0_s: f64,
    pub t1_s: f64,
}

impl SeaScale {
    pub const ONE: SeaScale = SeaScale {
        from: 1.0,
        to: 1.0,
        t0_s: 0.0,
        t1_s: 0.0,
    };
    /// Scale, its rate and its second derivative at `t_s`.
    pub fn at(&self, t_s: f64) -> (f64, f64, f64) {
        if t_s >= self.t1_s || self.t1_s <= self.t0_s {
            (self.to, 0.0, 0.0)
        } else if t_s <= self.t0_s {
            (self.from, 0.0, 0.0)
        } else {
            let span = self.t1_s - self.t0_s;
            let d = self.to - self.from;
            let u = (t_s - self.t0_s) / span;
            // s(u) = 3u² − 2u³: s'(0) = s'(1) = 0
            let s = u * u * (3.0 - 2.0 * u);
            let s1 = 6.0 * u * (1.0 - u) / span;
            let s2 = (6.0 - 12.0 * u) / (span * span);
            (self.from + d * s, d * s1, d * s2)
        }
    }
}

/// Another sea fading in over the current one (a new Tp or heading on the
/// fly): motion = (1 − w) old + w new, w from 0 to 1 over the ramp. Both are
/// linear responses, so the blend is a valid motion; its Hs dips mid-ramp to
/// √((1 − w)² + w²) of the two (0.71 at the middle), which a 1-minute fade hides.
#[derive(Clone)]
pub struct SeaFade {
    pub next: std::sync::Arc<dyn crate::plant::vessel::VesselMotion>,
    pub t0_s: f64,
    pub t1_s: f64,
}

impl SeaFade {
    /// The weight of the new sea and its two derivatives at `t_s`.
    pub(super) fn weight(&self, t_s: f64) -> (f64, f64, f64) {
        SeaScale {
            from: 0.0,
            to: 1.0,
            t0_s: self.t0_s,
            t1_s: self.t1_s,
        }
        .at(t_s)
    }
}

impl Simulation {
    /// The sea's scale now (1 = the scenario's sea).
    pub fn sea_scale(&self) -> f64 {
        self.sea.at(self.t_s).0
    }

    /// Ramps the sea's scale to `to` over `ramp_s` from now.
    pub fn ramp_sea(&mut self, to: f64, ramp_s: f64) {
        let from = self.sea_scale();
        self.sea = SeaScale {
            from,
            to,
            t0_s: self.t_s,
            t1_s: self.t_s + ramp_s.max(0.0),
        };
        self.vessel_now = self.vessel_at(self.t_s);
    }

    /// Fades the sea into `next` over `ramp_s` from now; the current scale
    /// holds for the old sea meanwhile, and `next` is taken at scale 1.
    pub fn fade_sea(&mut self, next: Box<dyn crate::plant::vessel::VesselMotion>, ramp_s: f64) {
        self.finish_fade();
        let k = self.sea_scale();
        self.sea = SeaScale {
            from: k,
            to: k,
            t0_s: self.t_s,
            t1_s: self.t_s,
        };
        self.fade = Some(SeaFade {
            next: std::sync::Arc::from(next),
            t0_s: self.t_s,
            t1_s: self.t_s + ramp_s.max(self.options.dt_s),
        });
        self.vessel_now = self.vessel_at(self.t_s);
    }

    /// Once a fade has run its ramp, the new sea is the sea.
    pub(super) fn finish_fade(&mut self) {
        if self.fade.as_ref().is_some_and(|f| self.t_s >= f.t1_s) {
            if let Some(f) = self.fade.take() {
                self.scene.vessel = f.next;
                self.sea = SeaScale::ONE;
            }
        }
    }

    /// From now on the vessel moves as another model says (a co-simulation
    /// master's inputs, held over its communication step): any ramp or fade
    /// of the sea ends.
    pub fn drive_vessel(&mut self, motion: crate::plant::vessel::HeldMotion) {
        self.scene.vessel = std::sync::Arc::new(motion);
        self.fade = None;
        self.sea = SeaScale::ONE;
        self.vessel_now = self.vessel_at(self.t_s);
    }

    /// Whether a sea fade is running.
    pub fn fading(&self) -> bool {
        self.fade.is_some()
    }
}

/// (1 − w) a + w b with w(t): the rates gain ẇ (b − a), the accelerations
/// 2 ẇ (ḃ − ȧ) + ẅ (b − a).
pub(super) fn blend(a: &VesselState, b: &VesselState, w: f64, wd: f64, wdd: f64) -> VesselState {
    let mut dof = [0.0; 6];
    let mut rate = [0.0; 6];
    let mut acc = [0.0; 6];
    for i in 0..6 {
        dof[i] = (1.0 - w) * a.dof[i] + w * b.dof[i];
        rate[i] = (1.0 - w) * a.dof_rate[i] + w * b.dof_rate[i] + wd * (b.dof[i] - a.dof[i]);
        acc[i] = (1.0 - w) * a.dof_acc[i]
            + w * b.dof_acc[i]
            + 2.0 * wd * (b.dof_rate[i] - a.dof_rate[i])
            + wdd * (b.dof[i] - a.dof[i]);
    }
    VesselState::from_dofs(dof, rate, acc)
}
