//! The vessel model of the FMU: a scenario's sea, or a JONSWAP sea from the
//! parameters, through the RAO table in the package's resources, to the
//! 6-DOF motion of the vessel's origin with its rates and accelerations.

use super::gangway::scenario_of;
use super::instance::Instance;
use super::message::FmuError;
use super::variables::{self, VariableRole};
use crate::plant::vessel::{IrregularConfig, IrregularSea, RaoTable, VesselConfig, VesselMotion, VesselState};
use std::sync::Arc;

#[derive(Clone)]
pub(super) struct VesselRun {
    motion: Arc<dyn VesselMotion>,
    /// Communication steps taken are whole multiples of nothing: the
    /// motion is a pure function of time, so the time is the state.
    t_s: f64,
    now: VesselState,
}

impl VesselRun {
    pub(super) fn start(inst: &Instance) -> Result<Self, FmuError> {
        let vars = variables::vessel();
        let at = |role| variables::index_of(vars, role);
        let v = &inst.values;
        let config = match variables::VESSEL_MOTION.item(v.ints[at(VariableRole::SeaMotion)]) {
            Some("irregular") => {
                let seed = v.ints[at(VariableRole::SeaSeed)];
                let mut c = IrregularConfig::new(v.reals[at(VariableRole::SeaHs)], v.reals[at(VariableRole::SeaTp)]);
                c.heading_deg = v.reals[at(VariableRole::SeaHeading)];
                c.gamma = v.reals[at(VariableRole::SeaGamma)];
                c.seed = u64::try_from(seed).map_err(|_| FmuError::new(format!("sea.seed: {seed} is negative")))?;
                c.validate().map_err(|e| FmuError::new(e.to_string()))?;
                VesselConfig::Irregular(c)
            }
            _ => scenario_of(inst, &v.strings[at(VariableRole::SeaScenario)], "scenario")?.vessel,
        };
        let motion: Arc<dyn VesselMotion> = match &config {
            VesselConfig::Irregular(c) => {
                let path = inst.resources.join("rao.toml");
                let text =
                    std::fs::read_to_string(&path).map_err(|e| FmuError::new(format!("{}: {e}", path.display())))?;
                let rao =
                    RaoTable::from_toml(&text, &path.to_string_lossy()).map_err(|e| FmuError::new(e.to_string()))?;
                Arc::new(IrregularSea::new(c, &rao).map_err(|e| FmuError::new(e.to_string()))?)
            }
            other => Arc::from(other.build().map_err(|e| FmuError::new(e.to_string()))?),
        };
        let now = motion.state(0.0);
        Ok(Self { motion, t_s: 0.0, now })
    }

    pub(super) fn t_s(&self) -> f64 {
        self.t_s
    }

    pub(super) fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<(), FmuError> {
        if !(h_s.is_finite() && h_s > 0.0) {
            return Err(FmuError::new(format!(
                "communicationStepSize {h_s} s is not a positive step"
            )));
        }
        if !t_s.is_finite() {
            return Err(FmuError::new(format!(
                "currentCommunicationPoint {t_s} s is not a time"
            )));
        }
        self.t_s = t_s + h_s;
        self.now = self.motion.state(self.t_s);
        Ok(())
    }

    pub(super) fn real(&self, role: VariableRole) -> f64 {
        match role {
            VariableRole::OutDof(k) => self.now.dof[k],
            VariableRole::OutRate(k) => self.now.dof_rate[k],
            VariableRole::OutAcc(k) => self.now.dof_acc[k],
            VariableRole::WaveElevation => self.motion.wave_elevation_m(self.t_s, self.now.dof[0], self.now.dof[1]),
            _ => f64::NAN,
        }
    }

    pub(super) fn state_bytes(&self) -> Vec<u8> {
        self.t_s.to_le_bytes().to_vec()
    }

    pub(super) fn restore(&mut self, bytes: &[u8]) -> Result<(), FmuError> {
        let b: [u8; 8] = bytes
            .try_into()
            .map_err(|_| FmuError::new("the serialised vessel state is not one time"))?;
        let t = f64::from_le_bytes(b);
        if !t.is_finite() {
            return Err(FmuError::new("the serialised vessel state's time is not finite"));
        }
        self.t_s = t;
        self.now = self.motion.state(t);
        Ok(())
    }
}
