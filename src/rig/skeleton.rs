//! The articulated skeleton in the reference pose: one node per joint, named as the glTF
//! contract names them (`docs/formats.md` §6), with a 2D forward kinematics in the sagittal
//! plane.
//!
//! Convention (stated once): the character frame is 2D, x forward, y up, in canvas px, with
//! the ground at y = 0 and the hips above the origin. Rest frames are all axis-aligned, so a
//! node's rest transform is a translation.

use glam::{DAffine2, DMat2, DVec2};
use std::fmt;

/// Up to two skinning influences: (node index, weight), weights summing to one.
pub type Influences = [(usize, f64); 2];

/// The side of a limb.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Side {
    /// The drawn side, toward the viewer: suffix `_R`.
    Near,
    /// The duplicated far side: suffix `_L`.
    Far,
}

impl Side {
    /// `_R` or `_L` ([`doodle_export::names`]).
    #[must_use]
    pub fn suffix(self) -> &'static str {
        match self {
            Side::Near => doodle_export::names::NEAR,
            Side::Far => doodle_export::names::FAR,
        }
    }
}

/// A body part with a node.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Part {
    /// Root, at the hip joint.
    Hips,
    /// At the waist.
    Spine,
    /// At the upper back.
    Chest,
    /// At the neck joint.
    Neck,
    /// The head's pivot, a little above the neck.
    Head,
    /// The head top (a leaf).
    HeadEnd,
    /// At the shoulder.
    UpperArm,
    /// At the elbow.
    LowerArm,
    /// At the wrist (a leaf).
    Hand,
    /// At the hip joint.
    UpperLeg,
    /// At the knee.
    LowerLeg,
    /// At the ankle.
    Foot,
    /// At the ball of the foot.
    Toes,
    /// At the toe tip (a leaf).
    ToesEnd,
}

impl Part {
    /// Whether the part comes in a near and a far copy.
    #[must_use]
    pub fn is_limb(self) -> bool {
        matches!(
            self,
            Part::UpperArm
                | Part::LowerArm
                | Part::Hand
                | Part::UpperLeg
                | Part::LowerLeg
                | Part::Foot
                | Part::Toes
                | Part::ToesEnd
        )
    }

    fn base_name(self) -> &'static str {
        match self {
            Part::Hips => "hips",
            Part::Spine => "spine",
            Part::Chest => "chest",
            Part::Neck => "neck",
            Part::Head => "head",
            Part::HeadEnd => "head_end",
            Part::UpperArm => "upper_arm",
            Part::LowerArm => "lower_arm",
            Part::Hand => "hand",
            Part::UpperLeg => "upper_leg",
            Part::LowerLeg => "lower_leg",
            Part::Foot => "foot",
            Part::Toes => "toes",
            Part::ToesEnd => "toes_end",
        }
    }
}

/// A node of the skeleton.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId {
    /// Which part.
    pub part: Part,
    /// Which side, for limbs.
    pub side: Option<Side>,
}

impl NodeId {
    /// A trunk node.
    #[must_use]
    pub const fn trunk(part: Part) -> Self {
        Self { part, side: None }
    }

    /// A limb node.
    #[must_use]
    pub const fn limb(part: Part, side: Side) -> Self {
        Self { part, side: Some(side) }
    }
}

impl fmt::Display for NodeId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.part.base_name())?;
        if let Some(s) = self.side {
            f.write_str(s.suffix())?;
        }
        Ok(())
    }
}

/// One node: its parent and its rest position.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// Its id.
    pub id: NodeId,
    /// Index of its parent in [`Skeleton::nodes`]; none for the root.
    pub parent: Option<usize>,
    /// Rest position in the character frame.
    pub rest: DVec2,
}

/// The skeleton: nodes ordered so that every parent comes before its children.
#[derive(Clone, Debug, PartialEq)]
pub struct Skeleton {
    /// All 22 nodes.
    pub nodes: Vec<Node>,
}

/// A pose: the root's position and every node's rotation (radians, counterclockwise in the
/// character frame) relative to its rest orientation.
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    /// Where the root (hips) is.
    pub root: DVec2,
    /// Per node, in [`Skeleton::nodes`] order.
    pub angles: Vec<f64>,
}

impl Pose {
    /// Every number in it is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.root.is_finite() && self.angles.iter().all(|a| a.is_finite())
    }
}

impl Skeleton {
    /// Index of a node.
    #[must_use]
    pub fn index(&self, id: NodeId) -> usize {
        self.nodes.iter().position(|n| n.id == id).expect("every skeleton has all 22 nodes")
    }

    /// The rest pose.
    #[must_use]
    pub fn rest_pose(&self) -> Pose {
        Pose { root: self.nodes[0].rest, angles: vec![0.0; self.nodes.len()] }
    }

    /// World transforms of every node in `pose`, by forward kinematics: rotation about the
    /// node, offsets fixed, so bone lengths never change.
    #[must_use]
    pub fn world(&self, pose: &Pose) -> Vec<DAffine2> {
        let mut out: Vec<DAffine2> = Vec::with_capacity(self.nodes.len());
        for i in 0..self.nodes.len() {
            let m = self.node_world(pose, i, &out);
            out.push(m);
        }
        out
    }

    /// Node `i`'s world transform in `pose`, given its parent's in `world`. Always inlined: the
    /// baking calls `world` millions of times, and a call here costs it 2% more instructions.
    #[inline(always)]
    fn node_world(&self, pose: &Pose, i: usize, world: &[DAffine2]) -> DAffine2 {
        let n = &self.nodes[i];
        // Many nodes are never turned (hands, ends, a hip that does not flip).
        let a = pose.angles[i];
        let turn = if a == 0.0 { DMat2::IDENTITY } else { DMat2::from_angle(a) };
        // The offset from the parent, then the turn, as one transform: composing the two with
        // the parent's would cost a product more for the same numbers.
        match n.parent {
            None => DAffine2::from_mat2_translation(turn, pose.root),
            Some(p) => world[p] * DAffine2::from_mat2_translation(turn, n.rest - self.nodes[p].rest),
        }
    }

    /// [`Skeleton::world`] of the nodes `wanted` holds only, the others left as the identity:
    /// for a look at part of the body. Each wanted node's parent must be wanted too; the
    /// wanted nodes' transforms are those `world` gives.
    #[must_use]
    pub fn world_of(&self, pose: &Pose, wanted: &[bool]) -> Vec<DAffine2> {
        let mut out = vec![DAffine2::IDENTITY; self.nodes.len()];
        for i in 0..self.nodes.len() {
            if wanted.get(i).copied().unwrap_or(false) {
                out[i] = self.node_world(pose, i, &out);
            }
        }
        out
    }

    /// Skinning matrices: world transform times the inverse rest transform.
    #[must_use]
    pub fn skinning(&self, pose: &Pose) -> Vec<DAffine2> {
        self.world(pose)
            .into_iter()
            .zip(&self.nodes)
            .map(|(m, n)| m * DAffine2::from_translation(-n.rest))
            .collect()
    }

    /// The index of the node a bone segment runs to from `i` (its chain child), if any.
    #[must_use]
    pub fn chain_child(&self, i: usize) -> Option<usize> {
        let id = self.nodes[i].id;
        let next = match id.part {
            Part::Hips => Part::Spine,
            Part::Spine => Part::Chest,
            Part::Chest => Part::Neck,
            Part::Neck => Part::Head,
            Part::Head => Part::HeadEnd,
            Part::UpperArm => Part::LowerArm,
            Part::LowerArm => Part::Hand,
            Part::UpperLeg => Part::LowerLeg,
            Part::LowerLeg => Part::Foot,
            Part::Foot => Part::Toes,
            Part::Toes => Part::ToesEnd,
            Part::HeadEnd | Part::Hand | Part::ToesEnd => return None,
        };
        let child = NodeId { part: next, side: id.side };
        self.nodes.iter().position(|n| n.id == child)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_the_contract() {
        assert_eq!(NodeId::limb(Part::UpperArm, Side::Near).to_string(), "upper_arm_R");
        assert_eq!(NodeId::limb(Part::ToesEnd, Side::Far).to_string(), "toes_end_L");
        assert_eq!(NodeId::trunk(Part::HeadEnd).to_string(), "head_end");
    }

    /// The wanted nodes' transforms are exactly `world`'s; the others are the identity.
    #[test]
    fn world_of_some_nodes_is_world_there() {
        let node =
            |part, parent, x: f64, y: f64| Node { id: NodeId::trunk(part), parent, rest: DVec2::new(x, y) };
        let sk = Skeleton {
            nodes: vec![
                node(Part::Hips, None, 0.0, 1.0),
                node(Part::Spine, Some(0), 0.0, 1.2),
                node(Part::Chest, Some(1), 0.1, 1.4),
                node(Part::UpperLeg, Some(0), 0.0, 0.6),
            ],
        };
        let pose = Pose { root: DVec2::new(0.3, 0.9), angles: vec![0.2, -0.7, 0.0, 1.1] };
        let all = sk.world(&pose);
        let some = sk.world_of(&pose, &[true, true, true, false]);
        assert_eq!(some[..3], all[..3]);
        assert_eq!(some[3], DAffine2::IDENTITY);
        assert_ne!(all[3], DAffine2::IDENTITY);
    }
}
