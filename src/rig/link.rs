//! The seven links of the human template.

use std::fmt;

/// One of the seven sketched links.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum LinkRole {
    /// Head.
    Head,
    /// Torso.
    Torso,
    /// Upper arm.
    UpperArm,
    /// Lower arm (forearm and hand).
    LowerArm,
    /// Upper leg (thigh).
    UpperLeg,
    /// Lower leg (shin).
    LowerLeg,
    /// Foot.
    Foot,
}

impl LinkRole {
    /// All seven, in the contract's order.
    pub const ALL: [LinkRole; 7] = [
        LinkRole::Head,
        LinkRole::Torso,
        LinkRole::UpperArm,
        LinkRole::LowerArm,
        LinkRole::UpperLeg,
        LinkRole::LowerLeg,
        LinkRole::Foot,
    ];

    /// The contract's label (`rig --json`).
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            LinkRole::Head => "head",
            LinkRole::Torso => "torso",
            LinkRole::UpperArm => "upper_arm",
            LinkRole::LowerArm => "lower_arm",
            LinkRole::UpperLeg => "upper_leg",
            LinkRole::LowerLeg => "lower_leg",
            LinkRole::Foot => "foot",
        }
    }

    /// Parses a contract label.
    #[must_use]
    pub fn from_label(label: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.as_str() == label)
    }
}

impl fmt::Display for LinkRole {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}
