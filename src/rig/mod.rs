//! The character's rig: which sketched stroke is which link, and where the joints are.

mod link;

pub use link::LinkRole;
