//! The keyframe database: every stage's target pose, as data an animator can restyle
//! (`keyframes.json`, compiled in; `--keyframes FILE` for another).

use serde_json::Value;

/// The angle channels of a stage pose (degrees of flexion, see `keyframes.json`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ch {
    /// Lower back.
    Spine,
    /// Upper back.
    Chest,
    /// Neck.
    Neck,
    /// Head.
    Head,
    /// Shoulder on the swing side.
    SwingShoulder,
    /// Elbow on the swing side.
    SwingElbow,
    /// Shoulder on the stance side.
    StanceShoulder,
    /// Elbow on the stance side.
    StanceElbow,
    /// Swing hip.
    SwingHip,
    /// Swing knee.
    SwingKnee,
    /// Swing ankle.
    SwingAnkle,
    /// Stance hip.
    StanceHip,
    /// Stance knee.
    StanceKnee,
    /// Stance ankle.
    StanceAnkle,
    /// Swing foot on the ground: heel raised (negative: toes raised, the foot on its heel).
    SwingHeel,
    /// Stance foot on the ground: heel raised (negative: toes raised, the foot on its heel).
    StanceHeel,
}

impl Ch {
    /// Every channel.
    pub const ALL: [Ch; 16] = [
        Ch::Spine,
        Ch::Chest,
        Ch::Neck,
        Ch::Head,
        Ch::SwingShoulder,
        Ch::SwingElbow,
        Ch::StanceShoulder,
        Ch::StanceElbow,
        Ch::SwingHip,
        Ch::SwingKnee,
        Ch::SwingAnkle,
        Ch::StanceHip,
        Ch::StanceKnee,
        Ch::StanceAnkle,
        Ch::SwingHeel,
        Ch::StanceHeel,
    ];

    fn name(self) -> &'static str {
        match self {
            Ch::Spine => "spine",
            Ch::Chest => "chest",
            Ch::Neck => "neck",
            Ch::Head => "head",
            Ch::SwingShoulder => "swing_shoulder",
            Ch::SwingElbow => "swing_elbow",
            Ch::StanceShoulder => "stance_shoulder",
            Ch::StanceElbow => "stance_elbow",
            Ch::SwingHip => "swing_hip",
            Ch::SwingKnee => "swing_knee",
            Ch::SwingAnkle => "swing_ankle",
            Ch::StanceHip => "stance_hip",
            Ch::StanceKnee => "stance_knee",
            Ch::StanceAnkle => "stance_ankle",
            Ch::SwingHeel => "swing_heel",
            Ch::StanceHeel => "stance_heel",
        }
    }
}

/// One stage's target.
#[derive(Clone, Debug, PartialEq)]
pub struct StagePose {
    /// Hip height change, fraction of the leg.
    pub height: f64,
    /// Extra crouch per leg length of fall.
    pub crouch_per_leg: f64,
    /// Degrees of flexion per channel, in [`Ch::ALL`] order.
    pub angles: [f64; 16],
}

impl StagePose {
    /// The angle of a channel, degrees.
    #[must_use]
    pub fn get(&self, c: Ch) -> f64 {
        self.angles[c as usize]
    }
}

/// The stage names and time shares of one phase of a motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Timing {
    /// Stage names in order with their shares (summing to 1).
    pub stages: Vec<(String, f64)>,
}

impl Timing {
    /// The share of the phase taken by the stages named in `names`.
    #[must_use]
    pub fn share(&self, names: &[&str]) -> f64 {
        self.stages.iter().filter(|(n, _)| names.contains(&n.as_str())).map(|(_, s)| *s).sum()
    }
}

/// The database.
#[derive(Clone, Debug, PartialEq)]
pub struct Keyframes {
    /// Degrees added to the far side's hip and shoulder in jumps and flips.
    pub far_offset: f64,
    timings: Vec<(String, Timing)>,
    poses: Vec<(String, StagePose)>,
}

/// What is wrong with a keyframe file.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct KeyframeError {
    /// JSON path.
    pub path: String,
    /// What is wrong.
    pub message: String,
}

fn err(path: impl Into<String>, message: impl Into<String>) -> KeyframeError {
    KeyframeError { path: path.into(), message: message.into() }
}

/// The timings and poses every database must have.
const TIMINGS: [&str; 6] = ["step", "jump_ascent", "jump_descent", "flip_ascent", "flip_descent", "stand"];

/// The built-in database.
pub const BUILT_IN: &str = include_str!("keyframes.json");

impl Default for Keyframes {
    fn default() -> Self {
        Self::from_json(BUILT_IN).expect("the built-in keyframes are valid")
    }
}

impl Keyframes {
    /// Parses and checks a database.
    pub fn from_json(text: &str) -> Result<Self, KeyframeError> {
        let v: Value =
            serde_json::from_str(text).map_err(|e| err(format!("line {}", e.line()), e.to_string()))?;
        if v.get("format").and_then(Value::as_str) != Some("motion-doodles.keyframes") {
            return Err(err("format", "expected \"motion-doodles.keyframes\""));
        }
        if v.get("version").and_then(Value::as_u64) != Some(1) {
            return Err(err("version", "expected 1"));
        }
        let far_offset = v.get("far_offset").and_then(Value::as_f64).unwrap_or(0.0);
        let timing_obj =
            v.get("timing").and_then(Value::as_object).ok_or_else(|| err("timing", "expected an object"))?;
        let mut timings = Vec::new();
        for name in TIMINGS {
            let t = timing_obj
                .get(name)
                .and_then(Value::as_object)
                .ok_or_else(|| err(format!("timing.{name}"), "missing"))?;
            let mut stages = Vec::new();
            for (stage, share) in t {
                let share = share
                    .as_f64()
                    .filter(|s| *s > 0.0 && s.is_finite())
                    .ok_or_else(|| err(format!("timing.{name}.{stage}"), "expected a positive number"))?;
                stages.push((stage.clone(), share));
            }
            let total: f64 = stages.iter().map(|s| s.1).sum();
            if (total - 1.0).abs() > 1e-6 {
                return Err(err(format!("timing.{name}"), format!("shares add up to {total}, not 1")));
            }
            timings.push((name.to_string(), Timing { stages }));
        }
        let poses_obj =
            v.get("poses").and_then(Value::as_object).ok_or_else(|| err("poses", "expected an object"))?;
        let stand = poses_obj.get("stand").ok_or_else(|| err("poses.stand", "missing"))?;
        let read_pose =
            |name: &str, p: &Value, base: Option<&StagePose>| -> Result<StagePose, KeyframeError> {
                let o = p.as_object().ok_or_else(|| err(format!("poses.{name}"), "expected an object"))?;
                let num = |k: &str, default: f64| -> Result<f64, KeyframeError> {
                    match o.get(k) {
                        None => Ok(default),
                        Some(x) => x
                            .as_f64()
                            .filter(|x| x.is_finite())
                            .ok_or_else(|| err(format!("poses.{name}.{k}"), "expected a number")),
                    }
                };
                let mut angles = [0.0; 16];
                for c in Ch::ALL {
                    angles[c as usize] = num(c.name(), base.map_or(0.0, |b| b.get(c)))?;
                }
                for k in o.keys() {
                    let known =
                        k == "height" || k == "crouch_per_leg" || Ch::ALL.iter().any(|c| c.name() == k);
                    if !known {
                        return Err(err(format!("poses.{name}.{k}"), "unknown channel"));
                    }
                }
                Ok(StagePose {
                    height: num("height", base.map_or(0.0, |b| b.height))?,
                    crouch_per_leg: num("crouch_per_leg", 0.0)?,
                    angles,
                })
            };
        let stand_pose = read_pose("stand", stand, None)?;
        let mut poses = vec![("stand".to_string(), stand_pose.clone())];
        for (name, p) in poses_obj {
            if name != "stand" {
                poses.push((name.clone(), read_pose(name, p, Some(&stand_pose))?));
            }
        }
        let db = Self { far_offset, timings, poses };
        // Every stage a timing names must have a pose.
        for (phase, t) in &db.timings {
            let prefix = match phase.as_str() {
                "jump_ascent" | "jump_descent" => "jump",
                "flip_ascent" | "flip_descent" => "flip",
                "stand" => continue,
                _ => "step",
            };
            let prefixes: &[&str] = if prefix == "step" { &["step", "tiptoe", "stomp"] } else { &[prefix] };
            for (stage, _) in &t.stages {
                for p in prefixes {
                    let key = format!("{p}.{stage}");
                    if db.pose(&key).is_none() {
                        return Err(err(format!("poses.{key}"), "missing"));
                    }
                }
            }
        }
        Ok(db)
    }

    /// A phase's timing.
    #[must_use]
    pub fn timing(&self, phase: &str) -> &Timing {
        &self.timings.iter().find(|t| t.0 == phase).expect("checked on load").1
    }

    /// A pose by name.
    #[must_use]
    pub fn pose(&self, name: &str) -> Option<&StagePose> {
        self.poses.iter().find(|p| p.0 == name).map(|p| &p.1)
    }

    /// A pose by name, or the standing pose.
    #[must_use]
    pub fn pose_or_stand(&self, name: &str) -> &StagePose {
        self.pose(name).unwrap_or_else(|| self.pose("stand").expect("checked on load"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_loads() {
        let k = Keyframes::default();
        assert_eq!(k.timing("step").stages.len(), 4);
        assert!(k.pose("flip.spin").unwrap().get(Ch::SwingKnee) > 100.0);
    }

    #[test]
    fn errors_name_the_place() {
        let bad = BUILT_IN.replace("\"contact\": 0.2", "\"contact\": 0.3");
        let e = Keyframes::from_json(&bad).unwrap_err();
        assert!(e.to_string().starts_with("timing.step: shares add up to"), "{e}");
        let bad = BUILT_IN.replace("\"swing_knee\": 140", "\"swing_kne\": 140");
        let e = Keyframes::from_json(&bad).unwrap_err();
        assert_eq!(e.to_string(), "poses.flip.spin.swing_kne: unknown channel");
    }
}
