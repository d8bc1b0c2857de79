//! The joints of the sketched side, by name.

use glam::DVec2;
use std::fmt;
use std::ops::{Index, IndexMut};

/// A joint of the sketched (near) side.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Joint {
    /// Head meets torso.
    Neck,
    /// Upper arm meets torso.
    Shoulder,
    /// Upper arm meets lower arm.
    Elbow,
    /// Free end of the lower arm.
    Wrist,
    /// Upper leg meets torso.
    Hip,
    /// Upper leg meets lower leg.
    Knee,
    /// Lower leg meets foot.
    Ankle,
    /// Free end of the foot.
    Toe,
    /// Free end of the head.
    HeadTop,
    /// Along the torso, above the hip.
    Waist,
    /// Along the torso, below the neck.
    UpperBack,
    /// Along the foot, before the toe.
    Ball,
}

impl Joint {
    /// All twelve, in the contract's order.
    pub const ALL: [Joint; 12] = [
        Joint::Neck,
        Joint::Shoulder,
        Joint::Elbow,
        Joint::Wrist,
        Joint::Hip,
        Joint::Knee,
        Joint::Ankle,
        Joint::Toe,
        Joint::HeadTop,
        Joint::Waist,
        Joint::UpperBack,
        Joint::Ball,
    ];

    /// The contract's name (`rig --json`).
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Joint::Neck => "neck",
            Joint::Shoulder => "shoulder",
            Joint::Elbow => "elbow",
            Joint::Wrist => "wrist",
            Joint::Hip => "hip",
            Joint::Knee => "knee",
            Joint::Ankle => "ankle",
            Joint::Toe => "toe",
            Joint::HeadTop => "head_top",
            Joint::Waist => "waist",
            Joint::UpperBack => "upper_back",
            Joint::Ball => "ball",
        }
    }

    /// Parses a contract name.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|j| j.as_str() == name)
    }
}

impl fmt::Display for Joint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A position per joint.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Joints(pub [DVec2; 12]);

impl Index<Joint> for Joints {
    type Output = DVec2;
    fn index(&self, j: Joint) -> &DVec2 {
        &self.0[j as usize]
    }
}

impl IndexMut<Joint> for Joints {
    fn index_mut(&mut self, j: Joint) -> &mut DVec2 {
        &mut self.0[j as usize]
    }
}

impl Joints {
    /// Every joint with its position.
    pub fn iter(&self) -> impl Iterator<Item = (Joint, DVec2)> + '_ {
        Joint::ALL.into_iter().map(|j| (j, self[j]))
    }

    /// The same joints under a map of positions.
    #[must_use]
    pub fn map(&self, f: impl Fn(DVec2) -> DVec2) -> Joints {
        Joints(self.0.map(f))
    }
}
