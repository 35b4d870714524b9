//! The mechanical step: RK4 over the forces that change within a step, the
//! pose's geometry held at the step's midpoint, and the geometry of the
//! pose now that the sample, the sensors and the next step read.

use super::{SimError, Simulation};
use crate::model::kinematics::{Frames, JointGeometry, JointVector};
use crate::model::TELESCOPE;
use crate::physics::dynamics::{Cholesky3, SingularMassMatrix};
use crate::physics::integrator::{rk4_step, MechState};
use crate::plant::scene::Scene;
use crate::plant::vessel::VesselState;
use std::borrow::Cow;

/// The chain's geometry at one pose: its frames, the tip and its Jacobian,
/// the actuators' positions and transmissions.
#[derive(Debug, Clone)]
pub(super) struct Pose {
    /// The joint values the pose is at.
    pub q: JointVector,
    pub frames: Frames,
    pub geometry: JointGeometry,
}

impl Pose {
    /// The geometry of `scene`'s chain at joint values `q`.
    pub fn at(scene: &Scene, q: &JointVector) -> Self {
        let chain = scene.dynamics.chain();
        let frames = chain.frames(q);
        let geometry = JointGeometry::in_frames(chain, &scene.actuators, &frames, q);
        Self {
            q: *q,
            frames,
            geometry,
        }
    }
}

/// The geometry the plant keeps for its joint values now: the last step's
/// held geometry carried to the step's end, as its last stage carried it.
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
pub struct PoseNow {
    /// The joint values it is for.
    pub q: JointVector,
    pub geometry: JointGeometry,
}

impl PoseNow {
    /// The exact geometry at `q`, from its frames.
    pub fn exact(scene: &Scene, q: &JointVector) -> Self {
        Self {
            q: *q,
            geometry: Pose::at(scene, q).geometry,
        }
    }

    /// `pose`'s geometry carried to `q` to first order: the tip and the
    /// actuators' positions moved along the tip Jacobian and the
    /// transmission, which are held. Within a step's |q − pose.q| ≤ |q̇| h/2
    /// (0.1 mrad at 2 ms on a 20 m boom) the tip is 1e-7 m from the exact
    /// one and the held matrices 1e-4 of themselves.
    pub fn carried(pose: &Pose, q: &JointVector) -> Self {
        let dq = q - pose.q;
        let g = &pose.geometry;
        Self {
            q: *q,
            geometry: JointGeometry {
                tip_in_base: g.tip_in_base + g.tip_jacobian * dq,
                tip_jacobian: g.tip_jacobian,
                actuator_positions: g.actuator_positions + g.transmission.component_mul(&dq),
                transmission: g.transmission,
            },
        }
    }
}

/// Bitwise equality of two runs of numbers: a cached result is the result
/// only at the very same bits (0.0 and −0.0 give different signs of zero
/// downstream).
pub(super) fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

impl Simulation {
    /// The geometry at joint values `q`: the one kept for the state now
    /// where `q` is its joint values (the sample, the sensors and the next
    /// step all read it), computed otherwise.
    pub fn geometry_at(&self, q: &JointVector) -> JointGeometry {
        if same_bits(self.pose_now.q.as_slice(), q.as_slice()) {
            self.pose_now.geometry
        } else {
            Pose::at(&self.scene, q).geometry
        }
    }

    /// One RK4 step of the mechanics from `mech` at `t0` over `h`, the
    /// pressures held (`stages`: the vessel's state at the step's own stage
    /// times, computed once); the end state and the geometry kept for it
    /// (the held geometry carried to the end state's joints).
    ///
    /// The pose's geometry (frames, mass matrix, tip Jacobian,
    /// transmissions) is held over the stages at the step's predicted
    /// midpoint q₀ + q̇₀ h/2: the stages' joint values lie within |q̇| h/2 of
    /// it (0.1 mrad at the 2 ms step), over which the matrices barely move,
    /// and holding them at the midpoint, not the start, makes their
    /// first-order error cancel between the first and the last stage (RK4's
    /// weights are symmetric about it). The positions the forces depend on
    /// (the tip, the cylinders' strokes) are carried from it to each stage's
    /// q to first order. The bias forces (gravity, the base's motion, the
    /// velocity terms) are evaluated at the first two stages and carried on
    /// as a line from them, exact to first order at every stage as well.
    /// Every stage evaluates the forces that change fast within a step:
    /// friction, the motor's and cylinders' laws, end stops and contact.
    pub(super) fn mech_step(
        &self,
        mech: &MechState,
        t0: f64,
        h: f64,
        stages: &[(f64, &VesselState); 3],
    ) -> Result<(MechState, PoseNow), SimError> {
        let mid = mech.q + mech.qd * (0.5 * h);
        let pose = Pose::at(&self.scene, &mid);
        let g = self.gravity();
        let dynamics = &self.scene.dynamics;
        // the vessel at a stage's time: computed once a step, or here for a substep's
        let vessel = |t: f64| match stages.iter().find(|(ts, _)| *ts == t) {
            Some((_, v)) => Cow::Borrowed(*v),
            None => Cow::Owned(self.vessel_at(t)),
        };
        // D and the first stage's bias
        let (d, bias_start) =
            dynamics.mass_matrix_and_bias_at(&pose.frames, &mid, &mech.qd, &vessel(t0).base_motion(g));
        let mass = Cholesky3::new(&d).ok_or_else(|| {
            self.diverged(
                SingularMassMatrix {
                    q: [mid[0], mid[1], mid[2]],
                }
                .into(),
            )
        })?;
        let mut bias_mid = JointVector::zeros();
        let mut stage = 0;
        let next = rk4_step(mech, t0, h, |t, q, qd| {
            let v = vessel(t);
            let bias = match stage {
                0 => bias_start,
                1 => {
                    bias_mid = dynamics.bias_in(&pose.frames, qd, &v.base_motion(g));
                    bias_mid
                }
                2 => bias_mid,
                _ => bias_mid * 2.0 - bias_start,
            };
            stage += 1;
            Ok::<_, SingularMassMatrix>(self.joint_accel_held(&pose, &mass, &bias, &v, q, qd))
        });
        match next {
            Ok(next) => Ok((next, PoseNow::carried(&pose, &next.q))),
            Err(e) => Err(self.diverged(e.into())),
        }
    }

    /// The joints' accelerations at (q, q̇) with the geometry of `pose`, its
    /// factorised mass matrix `mass`, the bias forces `bias`, the vessel at
    /// `v` and the pressures now held.
    fn joint_accel_held(
        &self,
        pose: &Pose,
        mass: &Cholesky3,
        bias: &JointVector,
        v: &VesselState,
        q: &JointVector,
        qd: &JointVector,
    ) -> JointVector {
        let g = PoseNow::carried(pose, q).geometry;
        let tau = self.actuator_joint_forces_at(&g.actuator_positions, &g.transmission, qd)
            + self.external_joint_forces_with(v, (g.tip_in_base, g.tip_jacobian), qd);
        let free = mass.solve(&(tau - bias));
        if !self.faults.telescope_locked {
            return free;
        }
        // a locked joint: the constraint force along it that makes its
        // acceleration zero, from D⁻¹ e (the response to a unit force there)
        let mut unit = JointVector::zeros();
        unit[TELESCOPE] = 1.0;
        let col = mass.solve(&unit);
        free - col * (free[TELESCOPE] / col[TELESCOPE])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::sim::SimOptions;
    use crate::plant::vessel::{RegularConfig, VesselConfig};

    /// A gangway moving on all three axes in the reference sea, 300 kg at
    /// the tip; with `contact`, the bumper pressed 10 mm into the platform
    /// at the start and the telescope driven out against it.
    fn moving(contact: bool) -> Simulation {
        let vessel = VesselConfig::Regular(RegularConfig::reference());
        let q0 = JointVector::new(0.0, 0.1, 1.5);
        let scene = Scene::builtin(&vessel).expect("scene");
        let mut opts = SimOptions {
            dt_s: scene.params.simulation.dt_s,
            tip_load_kg: 300.0,
            platform_face_x_m: None,
            contact_enabled: contact,
        };
        if contact {
            let probe = Simulation::new(scene.clone(), q0, opts.clone()).expect("sim");
            let tip_x = (probe.vessel_state().world_from_vessel * probe.geometry_at(&q0).tip_in_base).x;
            opts.platform_face_x_m = Some(tip_x - 0.01);
        }
        let mut sim = Simulation::new(scene, q0, opts).expect("sim");
        sim.u = if contact { [0.3, -0.2, 0.4] } else { [0.6, -0.5, 0.4] };
        for _ in 0..400 {
            sim.step().expect("steps");
        }
        let (q, qd) = (sim.mech.q, sim.mech.qd);
        let force = sim.contact(&sim.vessel_state(), &q, &qd).force_n;
        assert_eq!(force > 0.0, contact, "contact {contact}: {force} N");
        sim
    }

    /// One step of `h` from the state now: the held-geometry step and RK4
    /// with every stage's exact right-hand side; their difference in q̇
    /// (rad/s, m/s) and in q (rad, m), and how much the exact step changes q̇.
    fn difference(sim: &Simulation, h: f64) -> (f64, f64, f64) {
        let t0 = sim.t_s;
        let v = [t0, t0 + h / 2.0, t0 + h].map(|t| sim.vessel_at(t));
        let stages = [(t0, &v[0]), (t0 + h / 2.0, &v[1]), (t0 + h, &v[2])];
        let held = sim.mech_step(&sim.mech, t0, h, &stages).expect("held step").0;
        let exact = rk4_step(&sim.mech, t0, h, |t, q, qd| sim.joint_accel(&sim.vessel_at(t), q, qd)).expect("rk4");
        (
            (held.qd - exact.qd).amax(),
            (held.q - exact.q).amax(),
            (exact.qd - sim.mech.qd).amax(),
        )
    }

    /// The held geometry is second order: a step differs from RK4 with the
    /// exact right-hand side by O(h³) (the first-order errors of the held
    /// terms cancel between the first and the last stage), so halving the
    /// step divides the difference by about 8, where a first-order hold
    /// would divide it by 4. At the default step the difference is under
    /// 0.1 % of what the step changes the joints' rates by, with and without
    /// the bumper's 1 MN/m spring in the loop.
    #[test]
    fn the_held_geometry_differs_from_exact_rk4_at_third_order() {
        for contact in [false, true] {
            let sim = moving(contact);
            assert!(
                sim.mech.qd.iter().all(|v| v.abs() > 1e-3),
                "every joint moves: {:?}",
                sim.mech.qd
            );
            let h0 = sim.options.dt_s;
            let d: Vec<(f64, f64, f64)> = (0..4).map(|k| difference(&sim, h0 / f64::powi(2.0, k))).collect();
            for w in d.windows(2) {
                let (rate, pos) = (w[0].0 / w[1].0, w[0].1 / w[1].1);
                assert!(
                    rate > 6.0 && pos > 6.0,
                    "contact {contact}: ratios {rate:.2} {pos:.2} ({d:?})"
                );
            }
            let (diff, _, change) = d[0];
            assert!(
                diff < 1e-3 * change,
                "contact {contact}: {diff:e} against a change of {change:e} at {h0} s"
            );
        }
    }

    /// The geometry kept for the state after a step (the held geometry
    /// carried to the step's end) against the exact geometry there: the tip
    /// and the cylinders' lengths within a micrometre at the default step,
    /// and second order in the step (halving it quarters the gap), as a
    /// first-order carry over |q̇| h/2 is.
    #[test]
    fn the_kept_geometry_is_the_exact_one_to_second_order() {
        let sim = moving(false);
        let gap = |h: f64| {
            let t0 = sim.t_s;
            let v = [t0, t0 + h / 2.0, t0 + h].map(|t| sim.vessel_at(t));
            let stages = [(t0, &v[0]), (t0 + h / 2.0, &v[1]), (t0 + h, &v[2])];
            let (next, kept) = sim.mech_step(&sim.mech, t0, h, &stages).expect("held step");
            assert!(same_bits(kept.q.as_slice(), next.q.as_slice()));
            let kept = kept.geometry;
            let exact = PoseNow::exact(&sim.scene, &next.q).geometry;
            (
                (kept.tip_in_base - exact.tip_in_base).norm(),
                (kept.actuator_positions - exact.actuator_positions).amax(),
            )
        };
        let h0 = sim.options.dt_s;
        let (tip, cylinders) = gap(h0);
        assert!(tip < 1e-6 && cylinders < 1e-6, "{tip:e} m, {cylinders:e} m at {h0} s");
        assert!(tip > 0.0, "the carried tip is not the exact one");
        let (tip_half, _) = gap(h0 / 2.0);
        let ratio = tip / tip_half;
        assert!((3.5..4.5).contains(&ratio), "halving the step: ratio {ratio:.2}");
    }
}
