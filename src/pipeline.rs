//! The whole conversion, sketch to scene, as one call: rig, character, doodle, motion, scene.

use crate::doodle::{self, Doodle, Thresholds};
use crate::error::{Error, SegmentLimit, MAX_PEN_PATH_LEGS};
use crate::motion::{Clip, Motion, MotionOptions};
use crate::rig::{self, Character, CharacterOptions, RigOptions, SketchRig};
use crate::scene::{self, SceneOptions};
use crate::world::World;
use doodle_export::Scene;
use doodle_import::{Layer, Sketch};

/// Every setting of the conversion.
#[derive(Clone, Debug, Default)]
pub struct ConvertOptions {
    /// Rig inference.
    pub rig: RigOptions,
    /// The character (binding).
    pub character: CharacterOptions,
    /// Doodle thresholds.
    pub thresholds: Thresholds,
    /// Motion synthesis (keyframes).
    pub motion: MotionOptions,
    /// Export (height, key reduction).
    pub scene: SceneOptions,
    /// Frames a second of the baked animation. Default (when 0): [`DEFAULT_FPS`].
    pub fps: f64,
}

/// The frames a second a clip is baked at unless told: the keys fall on its whole frames, and
/// at 60 a player that interpolates between them (a game engine, a reader sampling at 60 fps)
/// sees the motion as baked; at 30 the limbs' arcs between keys cut up to 11 mm under the floor.
pub const DEFAULT_FPS: f64 = 60.0;

/// What a conversion made, for reports and previews.
#[derive(Clone, Debug)]
pub struct Converted {
    /// The rig as sketched.
    pub rig: SketchRig,
    /// The character.
    pub character: Character,
    /// The read doodle (none without a motion layer).
    pub doodle: Option<Doodle>,
    /// The baked clip.
    pub clip: Option<Clip>,
    /// The export scene.
    pub scene: Scene,
    /// Where the character stands in the sketch: the ground and the start.
    pub world: World,
    /// The motion doodle's pen path, as [`doodle::pen_path`] joins its strokes (canvas px,
    /// ms); empty without one.
    pub pen_path: Vec<(glam::DVec2, f64)>,
    /// What the user should know of how the sketch was taken (the sketch's own warnings are
    /// its own): flips given more time than drawn.
    pub warnings: Vec<String>,
}

/// Converts a sketch. Its work is bounded by the sketch's limits (`doodle_import`'s), by
/// [`MAX_PEN_PATH_LEGS`] and by each segment's [`SegmentLimit`]; a scene with a value that is
/// not finite is an error, never a result.
pub fn convert(sketch: &Sketch, opts: &ConvertOptions) -> Result<Converted, Error> {
    // A sketch whose file names no layers has them read from its strokes first.
    let sorted;
    let sketch = if sketch.layer_source() == doodle_import::LayerSource::OrderRule {
        sorted = rig::sorted(sketch.clone());
        &sorted
    } else {
        sketch
    };
    let rig = rig::infer(sketch, &opts.rig)?;
    let character = rig::build(sketch, &rig, &opts.character);
    let path = doodle::pen_path(sketch);
    let legs = path.windows(2).map(|w| w[0].0.distance(w[1].0)).sum::<f64>() / character.leg_length;
    if legs.is_nan() || legs > MAX_PEN_PATH_LEGS {
        return Err(Error::PenPathTooLong { legs });
    }
    let world = World::new(sketch, &rig, &path);
    let (ground_y, start_x) = (world.ground_y, world.start_x);
    let fps = if opts.fps > 0.0 { opts.fps } else { DEFAULT_FPS };
    let mut warnings = Vec::new();
    let (doodle, clip) = if sketch.layer(Layer::Motion).next().is_some() && !path.is_empty() {
        let d = doodle::read(&path, opts.thresholds.params(character.leg_length, ground_y), sketch.modes());
        let passed =
            d.segments.iter().enumerate().find_map(|(k, s)| {
                SegmentLimit::of(s, character.leg_length, ground_y).map(|past| (k, s, past))
            });
        if let Some((segment, s, past)) = passed {
            return Err(Error::Segment {
                segment,
                what: s.kind.as_str().replace('_', " "),
                start_ms: s.start_ms,
                end_ms: s.end_ms,
                past,
            });
        }
        if d.segments.is_empty() {
            (Some(d), None)
        } else {
            let m = Motion::new(&character, &d, start_x, &opts.motion);
            for &(k, drawn, given) in m.slowed() {
                let s = &d.segments[k];
                warnings.push(format!(
                    "segment {k} ({} ×{} at {:.0} ms) is drawn in {drawn:.0} ms, quicker than a body turns it: the motion gives it {given:.0} ms, and what follows comes {:.0} ms later",
                    s.kind.as_str().replace('_', " "),
                    s.rotations,
                    s.start_ms,
                    given - drawn
                ));
            }
            for &(k, reach) in m.shortened() {
                let s = &d.segments[k];
                warnings.push(format!(
                    "segment {k} ({} at {:.0} ms) lands {reach:.1} leg lengths from the standing foot, farther than legs stride: the step lands {} leg lengths ahead",
                    s.kind.as_str().replace('_', " "),
                    s.start_ms,
                    crate::motion::MAX_STRIDE
                ));
            }
            let clip = m.bake(fps);
            (Some(d), Some(clip))
        }
    } else {
        (None, None)
    };
    if let Some(c) = &clip {
        if c.duration() < 1e-3 {
            return Err(Error::TooShort { ms: c.duration() * 1000.0 });
        }
        if let Some(k) = c.poses.iter().position(|p| !p.is_finite()) {
            return Err(Error::NonFinite { place: format!("the motion's pose at {:.3} s", c.times[k]) });
        }
    }
    let scene = scene::build(&character, clip.as_ref(), &world, &opts.scene);
    if let Some(place) = scene.first_non_finite() {
        return Err(Error::NonFinite { place });
    }
    Ok(Converted { rig, character, doodle, clip, scene, world, pen_path: path, warnings })
}
