//! The character's rig: which sketched stroke is which link, and where the joints are.

mod binding;
pub mod character;
mod extent;
pub mod fit;
pub mod infer;
mod joint;
pub mod label;
mod link;
mod marks;
mod mass;
mod reference;
pub mod skeleton;

pub use binding::{Binding, SkinnedStroke, StrokeKind};
pub use character::{build, Character, CharacterOptions};
pub use extent::Extent;
pub use infer::{infer, Facing, RigError, RigOptions, SketchRig};
pub use joint::{Joint, Joints};
pub use link::{Link, LinkRole};
pub use mass::MassPiece;
pub use skeleton::{Influences, NodeId, Part, Pose, Side, Skeleton};
