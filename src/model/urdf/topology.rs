//! The contract's chain in the link tree: the three DOF joints, the tip, one
//! floating joint world → vessel, and vessel ⊃ slew ⊃ luff ⊃ telescope ⊃ tip.

use super::super::{JointKind, Link, ModelError, DOF_NAMES, LUFF, NDOF, SLEW, TELESCOPE};
use super::Builder;
use nalgebra::Isometry3;
use std::collections::HashMap;

/// Where the contract's pieces sit in the link list.
pub(super) struct Chain {
    pub vessel_link: usize,
    /// The child link of slew, luff and telescope.
    pub dof_links: [usize; NDOF],
    pub tip_link: usize,
}

/// The pose of link `link` in the frame of its ancestor `ancestor` (the joint
/// frames composed from `ancestor` down to `link`; identity when they are the same).
pub(super) fn ancestor_from_link(links: &[Link], ancestor: usize, link: usize) -> Isometry3<f64> {
    let mut pose = Isometry3::identity();
    let mut j = link;
    while j != ancestor {
        pose = links[j].parent_from_joint * pose;
        match links[j].parent {
            Some(p) => j = p,
            None => break, // not an ancestor: the pose in the root (checked by the callers)
        }
    }
    pose
}

/// Every ancestor of `link`, nearest first.
pub(super) fn ancestors(links: &[Link], mut link: usize) -> Vec<usize> {
    let mut v = vec![];
    while let Some(p) = links[link].parent {
        v.push(p);
        link = p;
    }
    v
}

impl Builder<'_> {
    pub(super) fn chain(&self, links: &[Link], index_of: &HashMap<&str, usize>) -> Result<Chain, ModelError> {
        let mut dof_links = [0usize; NDOF];
        for (k, name) in DOF_NAMES.iter().enumerate() {
            let j = self.dof_joint(k)?;
            dof_links[k] = index_of[j.child.link.as_str()];
            debug_assert_eq!(links[dof_links[k]].joint_name, *name);
        }
        let tip_link = *index_of
            .get("tip")
            .ok_or_else(|| self.structure("no link named 'tip' (the bumper contact point)"))?;
        // Other moving joints are outside the contract.
        for l in links {
            if matches!(l.joint, JointKind::Revolute { .. } | JointKind::Prismatic { .. }) && l.dof.is_none() {
                return Err(self.invalid(
                    "joint",
                    &l.joint_name,
                    "only slew, luff and telescope may move: make it fixed",
                ));
            }
        }
        // Exactly one floating joint, world → vessel.
        let floating: Vec<&Link> = links.iter().filter(|l| l.joint == JointKind::Floating).collect();
        let vessel_link = match floating.as_slice() {
            [v] if v.parent == Some(0) => index_of[v.name.as_str()],
            [v] => {
                return Err(self.invalid(
                    "joint",
                    &v.joint_name,
                    "the vessel's floating joint must hang off 'world'",
                ))
            }
            _ => {
                return Err(self.structure(format!(
                    "{} floating joints: the contract has exactly one, world → vessel",
                    floating.len()
                )))
            }
        };
        let chain = [
            vessel_link,
            dof_links[SLEW],
            dof_links[LUFF],
            dof_links[TELESCOPE],
            tip_link,
        ];
        let chain_names = ["vessel", "slew", "luff", "telescope", "tip"];
        for w in 1..chain.len() {
            if !ancestors(links, chain[w]).contains(&chain[w - 1]) {
                let (element, name) = if w == 4 {
                    ("link", "tip")
                } else {
                    ("joint", chain_names[w])
                };
                return Err(self.invalid(
                    element,
                    name,
                    format!(
                        "must sit below {} in the tree (vessel → slew → luff → telescope → tip)",
                        chain_names[w - 1]
                    ),
                ));
            }
        }
        Ok(Chain {
            vessel_link,
            dof_links,
            tip_link,
        })
    }
}
