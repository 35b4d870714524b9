//! A loaded scene: model, parameters and the derived physics objects, plus the
//! passive (braked) evaluation the binary runs until the hydraulics exist.

use crate::config::params::{Params, ParamsError};
use crate::model::kinematics::{link_poses_in_world, tip_jacobian_in_base, ActuatorMap, JointVector};
use crate::model::{load_urdf_file, load_urdf_str, Model, ModelError};
use crate::physics::dynamics::Dynamics;
use crate::plant::contact::{BumperContact, ContactFace, ContactForce};
use crate::plant::vessel::{RaoError, VesselConfig, VesselMotion, VesselState};
use nalgebra::{Isometry3, Point3, Vector3};
use std::path::Path;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum SceneError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Params(#[from] ParamsError),
    #[error(transparent)]
    Rao(#[from] RaoError),
    #[error("vessel motion: {0}")]
    Vessel(#[from] crate::config::validate::Invalid),
    /// A parameter that contradicts the model (URDF) it is used with.
    #[error("{file}: key {source}")]
    Mismatch {
        file: String,
        #[source]
        source: crate::config::validate::Invalid,
    },
}

/// The stiffest mechanical mode of a scene and the longest step that resolves it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepLimit {
    /// What the mode is: `telescope oil column`, `luff end stop`, `bumper contact`, …
    pub mode: &'static str,
    /// The parameter that sets its stiffness (the one to look at first).
    pub key: &'static str,
    /// The mode's stiffness (an upper bound: oil columns with both chambers at
    /// their smallest), N/m.
    pub stiffness_n_m: f64,
    /// The moving mass it acts on (the joint's inertia through the
    /// transmission at q = 0), kg.
    pub mass_kg: f64,
    /// ω = √(k/m), rad/s.
    pub omega_rad_s: f64,
    /// The longest stable step: ω·dt < 2 for the staggered step (sim module), s.
    pub dt_max_s: f64,
}

/// A fixed step a scene cannot run at, and the limit it breaks.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("a step of {} s: {}", self.dt_s(), self.reason())]
pub enum StepError {
    Range {
        dt_s: f64,
        max_s: f64,
    },
    Stiff {
        dt_s: f64,
        limit: StepLimit,
    },
    Friction {
        dt_s: f64,
        name: &'static str,
        rate_per_s: f64,
        dt_max_s: f64,
    },
}

impl StepError {
    /// The step refused, s.
    pub fn dt_s(&self) -> f64 {
        match self {
            StepError::Range { dt_s, .. } | StepError::Stiff { dt_s, .. } | StepError::Friction { dt_s, .. } => *dt_s,
        }
    }

    /// What the step breaks, without the step itself (a file's checker
    /// names the key and the value).
    pub fn reason(&self) -> String {
        match self {
            StepError::Range { max_s, .. } => format!("a step is a positive number of seconds, at most {max_s} s"),
            StepError::Stiff { limit: l, .. } => format!(
                "must resolve the stiffest mode: the {}, k = {:.3e} N/m ({}) on {:.0} kg, ω = {:.0} rad/s, needs dt < 2/ω = {:.5} s",
                l.mode, l.stiffness_n_m, l.key, l.mass_kg, l.omega_rad_s, l.dt_max_s
            ),
            StepError::Friction {
                name,
                rate_per_s,
                dt_max_s,
                ..
            } => format!(
                "must resolve the {name} cylinder's friction band at a stop under the pump's pressure \
                 (a damping rate of {rate_per_s:.0} 1/s) within {} substeps: dt <= {dt_max_s:.5} s",
                crate::plant::sim::MECH_SUBSTEPS_MAX
            ),
        }
    }
}

/// Model, parameters and physics of one scene.
#[derive(Clone)]
pub struct Scene {
    pub model: Model,
    pub params: Params,
    pub dynamics: Dynamics,
    pub actuators: ActuatorMap,
    pub contact: BumperContact,
    pub vessel: std::sync::Arc<dyn VesselMotion>,
}

/// What the braked gangway feels at one instant.
#[derive(Debug, Clone, Copy)]
pub struct BrakedSample {
    pub t_s: f64,
    pub vessel: VesselState,
    pub tip_in_world: Point3<f64>,
    pub contact: ContactForce,
    /// Joint torques/forces that hold the joints still (N·m, N·m, N).
    pub holding_joint_forces: JointVector,
    /// The same as actuator forces: motor torque (N·m), luffing and telescopic
    /// cylinder forces (N).
    pub holding_actuator_forces: Vector3<f64>,
}

/// Where a scene's files come from: a URDF and a parameter file, each the
/// built-in one when `None`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SceneSource {
    pub urdf: Option<std::path::PathBuf>,
    pub params: Option<std::path::PathBuf>,
}

impl SceneSource {
    pub fn load(&self, vessel: &VesselConfig) -> Result<Scene, SceneError> {
        Scene::load(self.urdf.as_deref(), self.params.as_deref(), vessel)
    }
}

impl Scene {
    /// The built-in scene: `assets/gangway.urdf`, `assets/params.toml`.
    pub fn builtin(vessel: &VesselConfig) -> Result<Self, SceneError> {
        Self::load(None, None, vessel)
    }

    /// Loads a scene; `None` paths take the built-in files.
    pub fn load(urdf: Option<&Path>, params: Option<&Path>, vessel: &VesselConfig) -> Result<Self, SceneError> {
        let model = match urdf {
            Some(p) => load_urdf_file(p)?,
            None => load_urdf_str(crate::model::DEFAULT_URDF, "assets/gangway.urdf")?,
        };
        let params_file = params.map(|p| p.display().to_string());
        let params = match params {
            Some(p) => Params::from_file(p)?,
            None => Params::builtin(),
        };
        vessel.validate()?;
        let dynamics = Dynamics::new(&model, params.environment.gravity_m_s2);
        let actuators = ActuatorMap::new(&model, &params.actuators)?;
        let contact = BumperContact::new(&params.contact);
        let vessel = std::sync::Arc::from(vessel.build()?);
        let scene = Self {
            model,
            params,
            dynamics,
            actuators,
            contact,
            vessel,
        };
        let file = params_file.unwrap_or_else(|| "assets/params.toml".into());
        scene
            .check_against_model()
            .map_err(|source| SceneError::Mismatch { file, source })?;
        Ok(scene)
    }

    /// The parameters that only make sense with the model: the end-stop
    /// margin against the strokes, and the step against the stiffest mode.
    fn check_against_model(&self) -> Result<(), crate::config::validate::Invalid> {
        use crate::model::{LUFF, TELESCOPE};
        let mut c = crate::config::validate::Checker::new("");
        let lim = &self.model.limits;
        let stroke = (lim.upper[LUFF] - lim.lower[LUFF]).min(lim.upper[TELESCOPE] - lim.lower[TELESCOPE]);
        let margin = self.params.control.alarms.end_stop_margin;
        c.check(
            "control.alarms.end_stop_margin",
            margin,
            margin < 0.25 * stroke,
            format!("must be below a quarter of the model's shortest joint range ({stroke:.4} rad or m)"),
        );
        let dt = self.params.simulation.dt_s;
        if let Err(e) = self.check_step(dt) {
            c.check("simulation.dt_s", dt, false, e.reason());
        }
        c.finish()
    }

    /// The damping rate, 1/s, of each cylinder's friction band (and its end
    /// stop's damper) pressed into a stop under the pump's full pressure on
    /// the piston side, on the smallest mass it drives: the stiffest real
    /// mode of the mechanics ([`crate::plant::hydraulics::Cylinder::damping_n_s_m`]).
    pub fn friction_rates_per_s(&self) -> [(&'static str, f64); 2] {
        let h = &self.params.hydraulics;
        let net = crate::plant::hydraulics::Network::new(h, 1.0, 1.0);
        let bar = crate::math::units::BAR;
        let p_full = (h.pump.p_set_bar + h.fluid.tank_pressure_bar) * bar;
        let tank = h.fluid.tank_pressure_bar * bar;
        let m = self.cylinder_masses_min_kg();
        [
            ("luffing", net.luff.cylinder.damping_n_s_m(p_full, tank, -1.0) / m[0]),
            ("telescopic", net.tele.cylinder.damping_n_s_m(p_full, tank, -1.0) / m[1]),
        ]
    }

    /// The step a session on this scene takes: `asked`, else the parameter
    /// file's ([`Params::step_s`]), checked once against every limit
    /// ([`Self::check_step`]). Every front end's step comes from here.
    pub fn resolve_step(&self, asked: Option<f64>) -> Result<f64, StepError> {
        let dt_s = self.params.step_s(asked);
        self.check_step(dt_s)?;
        Ok(dt_s)
    }

    /// Every limit a fixed step keeps on this scene, the first it breaks: a
    /// positive step of at most [`DT_MAX_S`](crate::config::params::DT_MAX_S);
    /// below the stiffest mode's stability limit ([`Self::step_limit`]); and
    /// the cylinders' friction bands at a stop resolved within the mechanics'
    /// substep cap.
    pub fn check_step(&self, dt_s: f64) -> Result<(), StepError> {
        let max_s = crate::config::params::DT_MAX_S;
        if !(dt_s.is_finite() && dt_s > 0.0 && dt_s <= max_s) {
            return Err(StepError::Range { dt_s, max_s });
        }
        let limit = self.step_limit();
        if dt_s >= limit.dt_max_s {
            return Err(StepError::Stiff { dt_s, limit });
        }
        let sub_max = crate::plant::sim::MECH_SUBSTEPS_MAX as f64;
        for (name, rate_per_s) in self.friction_rates_per_s() {
            let dt_max_s = sub_max * crate::plant::sim::MECH_RATE_STEP_MAX / rate_per_s;
            if dt_s > dt_max_s {
                return Err(StepError::Friction {
                    dt_s,
                    name,
                    rate_per_s,
                    dt_max_s,
                });
            }
        }
        Ok(())
    }

    /// The stiffest mechanical mode of the scene, each on the joint's inertia
    /// through its cylinder's transmission at q = 0:
    /// - the oil columns of the luffing and telescopic cylinders,
    ///   k = β (A_p²/V_A + A_r²/V_B) with each chamber at its dead and hose
    ///   volume (its smallest, so k is an upper bound);
    /// - their end stops (the spring; the damper pushes only, so it cannot
    ///   overshoot: 1e9 N/m diverges at 2 ms, 3e8 N/m does not);
    /// - the bumper contact, on the telescope (the contact pushes along the boom).
    pub fn step_limit(&self) -> StepLimit {
        let mut modes = self.step_modes().into_iter();
        let first = modes.next().expect("five modes");
        modes.fold(
            first,
            |worst, m| if m.omega_rad_s > worst.omega_rad_s { m } else { worst },
        )
    }

    /// Each of the modes [`Scene::step_limit`] weighs, with its own limit.
    pub fn step_modes(&self) -> Vec<StepLimit> {
        use crate::model::{LUFF, TELESCOPE};
        let h = &self.params.hydraulics;
        let beta = h.fluid.bulk_modulus_pa;
        let q = JointVector::zeros();
        let d = self.dynamics.mass_matrix(&q);
        let t = self.actuators.transmission(&q);
        let mass = |k: usize| d[(k, k)] / (t[(k, k)] * t[(k, k)]);
        let mut modes = Vec::with_capacity(5);
        for (k, c, column, stop, column_key, stop_key) in [
            (
                LUFF,
                &h.luff,
                "luff oil column",
                "luff end stop",
                "hydraulics.fluid.bulk_modulus_pa (and the luff cylinder's volumes)",
                "hydraulics.luff.end_stop_stiffness_n_m",
            ),
            (
                TELESCOPE,
                &h.telescope,
                "telescope oil column",
                "telescope end stop",
                "hydraulics.fluid.bulk_modulus_pa (and the telescope cylinder's volumes)",
                "hydraulics.telescope.end_stop_stiffness_n_m",
            ),
        ] {
            let (ap, ar) =
                crate::plant::hydraulics::Cylinder::areas_from_diameters(c.piston_diameter_m, c.rod_diameter_m);
            let v = (c.dead_volume_l + c.hose_volume_l) * crate::math::units::LITRE;
            modes.push((column, column_key, beta * (ap * ap + ar * ar) / v, mass(k)));
            modes.push((stop, stop_key, c.end_stop_stiffness_n_m, mass(k)));
        }
        modes.push((
            "bumper contact",
            "contact.stiffness_n_m",
            self.params.contact.stiffness_n_m,
            mass(TELESCOPE),
        ));
        let limit = |(mode, key, stiffness_n_m, mass_kg): (&'static str, &'static str, f64, f64)| {
            let omega_rad_s = (stiffness_n_m / mass_kg).sqrt();
            StepLimit {
                mode,
                key,
                stiffness_n_m,
                mass_kg,
                omega_rad_s,
                dt_max_s: 2.0 / omega_rad_s,
            }
        };
        modes.into_iter().map(limit).collect()
    }

    /// The smallest mass the luffing and the telescopic cylinder each drive,
    /// kg: 1/(t² (D⁻¹)_kk) at the cylinder (t its transmission, D the mass
    /// matrix), the least over a 5 × 5 grid of luff angles and telescope
    /// extensions across their ranges. A damping rate c/m on it is an upper
    /// bound of the rate in any pose of the grid.
    pub fn cylinder_masses_min_kg(&self) -> [f64; 2] {
        use crate::model::{LUFF, TELESCOPE};
        let lim = &self.model.limits;
        let at = |k: usize, i: usize| lim.lower[k] + (lim.upper[k] - lim.lower[k]) * i as f64 / 4.0;
        let mut min = [f64::INFINITY; 2];
        for i in 0..5 {
            for j in 0..5 {
                let q = JointVector::new(0.0, at(LUFF, i), at(TELESCOPE, j));
                let Some(inv) = self.dynamics.mass_matrix(&q).try_inverse() else {
                    continue;
                };
                let t = self.actuators.transmission(&q);
                for (slot, k) in [(0, LUFF), (1, TELESCOPE)] {
                    let m = 1.0 / (t[(k, k)] * t[(k, k)] * inv[(k, k)]);
                    if m.is_finite() && m > 0.0 {
                        min[slot] = min[slot].min(m);
                    }
                }
            }
        }
        min
    }

    /// The platform face pose in the world, if the scene has one.
    pub fn world_from_face(&self, world_from_vessel: &Isometry3<f64>, q: &JointVector) -> Option<Isometry3<f64>> {
        let link = self.model.platform_face_link?;
        Some(link_poses_in_world(&self.model, world_from_vessel, q)[link])
    }

    /// The gangway held still on its brakes at joint values `q`, at time `t_s`.
    pub fn braked_sample(&self, t_s: f64, q: &JointVector) -> BrakedSample {
        let vessel = self.vessel.state(t_s);
        let pose = vessel.world_from_vessel;
        let (tip_in_base, jac_in_base) = tip_jacobian_in_base(&self.model, q);
        let tip_in_world = pose * tip_in_base;
        let face = self.world_from_face(&pose, q).map(ContactFace::new);
        let contact = self
            .contact
            .tip_force(face.as_ref(), &vessel, &tip_in_base, &Vector3::zeros());
        let base = vessel.base_motion(self.params.environment.gravity_m_s2);
        let zero = JointVector::zeros();
        let f_tip_in_base = pose.rotation.inverse() * contact.force_on_tip_in_world;
        let holding = self.dynamics.inverse_dynamics(q, &zero, &zero, &base) - jac_in_base.transpose() * f_tip_in_base;
        let t = self.actuators.transmission(q);
        let holding_actuator_forces =
            Vector3::new(holding[0] / t[(0, 0)], holding[1] / t[(1, 1)], holding[2] / t[(2, 2)]);
        BrakedSample {
            t_s,
            vessel,
            tip_in_world,
            contact,
            holding_joint_forces: holding,
            holding_actuator_forces,
        }
    }
}
