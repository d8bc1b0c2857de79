//! The vocabulary of the reduction: a reduced channel and its keys, the chord between
//! rotations, and the limits every part keeps.

use glam::{Quat, Vec3};

pub use crate::spans::MAX_SPAN;

/// Neighbouring rotation keys stay within this angle: importers that interpolate quaternions
/// component by component (Blender's) then stay within a tenth of a milliradian of a true
/// slerp, and the measured error counts what they add.
pub(super) const MAX_KEY_TURN: f32 = 20.0 * std::f32::consts::PI / 180.0;

/// A channel's keys.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// Rotations, neighbours in one hemisphere.
    Rotation(Vec<Quat>),
    /// Translations.
    Translation(Vec<Vec3>),
}

/// One reduced channel: its own key times and values.
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    /// The joint it moves.
    pub joint: usize,
    /// Key times, seconds, strictly increasing, the first and last of the animation's.
    pub times: Vec<f32>,
    /// Key values.
    pub values: Values,
    /// The rotations lie on the grid of normalized 16-bit integers (`round(x * 32767)` is
    /// exact) and are to be written so.
    pub quantized: bool,
}

/// The chord between two unit quaternions, of the nearer sign: a turn of `θ` between them is
/// a chord of `2 sin(θ / 4)`. Unlike the dot product (whose cosine is flat near one, and in
/// `f32` cannot tell turns under a milliradian apart) it is exact for small turns.
pub(super) fn between(a: Quat, b: Quat) -> f32 {
    (a - b).length().min((a + b).length())
}

/// The chord of a turn of `angle` radians (see [`between`]).
pub(super) fn chord_of(angle: f32) -> f32 {
    2.0 * (angle / 4.0).sin()
}

/// The component tolerance of glTF-Transform's `resample`.
pub(super) const RESAMPLE: f32 = 1e-4;

/// How much tighter the bounds are on what moves a joint that stands still: the errors of a
/// planted foot's chain would otherwise wobble it by tenths of a millimetre from frame to
/// frame, which adds up over a long contact to a visible slide.
pub(super) const TIGHT: f32 = 0.05;

/// How many samples a block of [`reduce_animation`](super::reduce_animation) spans at most: at 60 fps, 8.5 s.
pub const BLOCK: usize = 512;
