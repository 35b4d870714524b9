//! [`Thinned`]: the samples a plot needs, in bounded memory. It keeps every
//! `stride`-th sample; when it holds twice its capacity it drops every other
//! one and doubles the stride. A run of any length plots from between
//! `capacity` and `2 × capacity` evenly spaced samples, and memory stays flat.

use crate::plant::sim::Sample;

pub struct Thinned {
    capacity: usize,
    stride: u64,
    seen: u64,
    samples: Vec<Sample>,
    last: Option<Sample>,
}

impl Thinned {
    /// At least `capacity` points once the run is long enough (≥ 2).
    pub fn new(capacity: usize) -> Self {
        let capacity = capacity.max(2);
        Self {
            capacity,
            stride: 1,
            seen: 0,
            samples: Vec::with_capacity(2 * capacity),
            last: None,
        }
    }

    pub fn push(&mut self, s: Sample) {
        if self.seen.is_multiple_of(self.stride) {
            self.samples.push(s);
            if self.samples.len() >= 2 * self.capacity {
                let mut k = 0;
                self.samples.retain(|_| {
                    k += 1;
                    (k - 1) % 2 == 0
                });
                self.stride *= 2;
            }
        }
        self.seen += 1;
        self.last = Some(s);
    }

    /// The kept samples, in time order, ending with the last one pushed.
    pub fn samples(&self) -> Vec<Sample> {
        let mut v = self.samples.clone();
        if let Some(l) = self.last {
            if v.last().is_none_or(|k| k.t_s < l.t_s) {
                v.push(l);
            }
        }
        v
    }

    /// Every how many pushed samples one is kept now.
    pub fn stride(&self) -> u64 {
        self.stride
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_at(t_s: f64) -> Sample {
        let scene = crate::plant::scene::Scene::builtin(&crate::plant::vessel::VesselConfig::Still).expect("scene");
        let q = crate::model::kinematics::JointVector::new(0.0, 0.0, 1.5);
        let opts = crate::plant::sim::SimOptions {
            dt_s: 0.002,
            tip_load_kg: 0.0,
            platform_face_x_m: None,
            contact_enabled: false,
        };
        let sim = crate::plant::sim::Simulation::new(scene, q, opts).expect("sim");
        let mut s = sim.sample(Default::default());
        s.t_s = t_s;
        s
    }

    #[test]
    fn memory_stays_bounded_and_the_points_evenly_spaced() {
        let base = sample_at(0.0);
        let mut th = Thinned::new(100);
        for k in 0..100_000u64 {
            let mut s = base;
            s.t_s = k as f64;
            th.push(s);
        }
        let kept = th.samples();
        assert!(kept.len() >= 100 && kept.len() <= 201, "{}", kept.len());
        let stride = th.stride() as f64;
        for w in kept.windows(2).take(kept.len() - 2) {
            assert_eq!(w[1].t_s - w[0].t_s, stride, "even spacing");
        }
        assert_eq!(kept.last().map(|s| s.t_s), Some(99_999.0), "ends with the last sample");
        assert_eq!(kept[0].t_s, 0.0);
    }
}
