//! The character's rig: which sketched stroke is which link, and where the joints are.

pub mod character;
mod extent;
pub mod fit;
pub mod infer;
mod joint;
pub mod label;
mod link;
mod marks;
pub mod skeleton;

pub use character::{build, Binding, Character, CharacterOptions, SkinnedStroke, StrokeKind};
pub use extent::Extent;
pub use infer::{infer, Facing, RigError, RigOptions, SketchRig};
pub use joint::{Joint, Joints};
pub use link::{Link, LinkRole};
pub use skeleton::{Influences, NodeId, Part, Pose, Side, Skeleton};
