//! A sweep's shards: the K-th of N deterministic slices of its cases, from
//! the command line or from a cluster's job array.

use super::*;

/// Why a shard's K and N do not name a shard.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub(super) enum ShardRangeError {
    #[error("N must be at least 1")]
    NoShards,
    #[error("K = {index} is out of range: the shards are 0 to {last}")]
    OutOfRange { index: usize, last: usize },
}

/// The K-th of N deterministic slices: the cases whose index is K modulo N.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// `K/N` as written on the command line.
    pub fn parse(s: &str) -> Result<Self, SweepError> {
        let bad = |reason: &str| SweepError::Shard {
            given: s.to_string(),
            reason: reason.to_string(),
        };
        let (k, n) = s.split_once('/').ok_or_else(|| bad("write it as K/N, e.g. 0/4"))?;
        let k: usize = k.trim().parse().map_err(|_| bad("K is not a whole number"))?;
        let n: usize = n.trim().parse().map_err(|_| bad("N is not a whole number"))?;
        Self::new(k, n).map_err(|r| bad(&r.to_string()))
    }

    pub(super) fn new(index: usize, count: usize) -> Result<Self, ShardRangeError> {
        if count == 0 {
            return Err(ShardRangeError::NoShards);
        }
        if index >= count {
            return Err(ShardRangeError::OutOfRange { index, last: count - 1 });
        }
        Ok(Self { index, count })
    }

    /// The shard a cluster gives this task, if any: a Slurm job array
    /// (`SLURM_ARRAY_TASK_ID` − `SLURM_ARRAY_TASK_MIN` of `SLURM_ARRAY_TASK_COUNT`)
    /// or a Kubernetes Indexed Job (`JOB_COMPLETION_INDEX` of `JOB_COMPLETIONS`).
    pub fn from_env(get: impl Fn(&str) -> Option<String>) -> Result<Option<Self>, SweepError> {
        let num = |key: &str| -> Result<Option<usize>, SweepError> {
            match get(key) {
                None => Ok(None),
                Some(v) => v.trim().parse().map(Some).map_err(|_| SweepError::Shard {
                    given: format!("{key}={v}"),
                    reason: "not a whole number".into(),
                }),
            }
        };
        let pair = |k: Option<usize>, n: Option<usize>, what: &str| -> Result<Option<Self>, SweepError> {
            match (k, n) {
                (Some(k), Some(n)) => Self::new(k, n).map(Some).map_err(|reason| SweepError::Shard {
                    given: what.to_string(),
                    reason: reason.to_string(),
                }),
                _ => Ok(None),
            }
        };
        if let Some(id) = num("SLURM_ARRAY_TASK_ID")? {
            let min = num("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let k = id.checked_sub(min);
            return pair(k, num("SLURM_ARRAY_TASK_COUNT")?, "SLURM_ARRAY_TASK_ID");
        }
        if let Some(k) = num("JOB_COMPLETION_INDEX")? {
            return pair(
                Some(k),
                num("JOB_COMPLETIONS")?,
                "JOB_COMPLETION_INDEX (with JOB_COMPLETIONS)",
            );
        }
        Ok(None)
    }

    pub fn holds(&self, case: usize) -> bool {
        case % self.count == self.index
    }
}
