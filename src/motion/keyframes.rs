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

/// A movement with a timing of its own: a step, a jump's or a flip's way up or down, a stand.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Movement {
    /// A step, in any style.
    Step,
    /// A jump, from the ground to its apex.
    JumpAscent,
    /// A jump, from its apex to the ground.
    JumpDescent,
    /// A flip, from the ground to its apex.
    FlipAscent,
    /// A flip, from its apex to the ground.
    FlipDescent,
    /// Standing still, the feet brought together.
    Stand,
}

impl Movement {
    /// Every movement, in the order [`Keyframes`] keeps their timings.
    pub const ALL: [Movement; 6] = [
        Movement::Step,
        Movement::JumpAscent,
        Movement::JumpDescent,
        Movement::FlipAscent,
        Movement::FlipDescent,
        Movement::Stand,
    ];

    /// Its name in a database's `timing`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Movement::Step => "step",
            Movement::JumpAscent => "jump_ascent",
            Movement::JumpDescent => "jump_descent",
            Movement::FlipAscent => "flip_ascent",
            Movement::FlipDescent => "flip_descent",
            Movement::Stand => "stand",
        }
    }

    /// The families whose poses its stages key (none for a stand, which keys the standing
    /// pose whatever its stages).
    fn families(self) -> &'static [Family] {
        match self {
            Movement::Step => &[Family::Step, Family::Tiptoe, Family::Stomp],
            Movement::JumpAscent | Movement::JumpDescent => &[Family::Jump],
            Movement::FlipAscent | Movement::FlipDescent => &[Family::Flip],
            Movement::Stand => &[],
        }
    }
}

/// A family of stage poses: a step in each of its styles, a jump, a flip.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// A plain step.
    Step,
    /// A step on the toes.
    Tiptoe,
    /// A stamping step.
    Stomp,
    /// A jump or a leap.
    Jump,
    /// A front or back flip.
    Flip,
}

impl Family {
    /// Every family.
    pub const ALL: [Family; 5] = [Family::Step, Family::Tiptoe, Family::Stomp, Family::Jump, Family::Flip];

    /// Its name, before the stage's in a pose's (`step.contact`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Family::Step => "step",
            Family::Tiptoe => "tiptoe",
            Family::Stomp => "stomp",
            Family::Jump => "jump",
            Family::Flip => "flip",
        }
    }
}

/// A stage of a movement: a share of its timing, and in each family the movement keys the
/// pose keyed at the stage's end (at its start for a step's stages). The built-in stages are
/// the ones the planning knows by name (a flip's launch and landing, say); a database may add
/// stages of its own to a timing, with their poses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// A step's foot strike.
    Contact,
    /// A step's weight taken on the front leg.
    Down,
    /// A step's swing foot passing the other.
    Passing,
    /// A step's push up off the back foot.
    Up,
    /// A jump's wind-up.
    Anticipate,
    /// A flip's crouch before it leaves the ground.
    Crouch,
    /// The push off the ground.
    Launch,
    /// Rising.
    Ascent,
    /// A flip tucking in.
    Curl,
    /// A flip turning over.
    Spin,
    /// A flip opening out.
    Uncurl,
    /// A jump falling.
    Descent,
    /// The touch-down.
    Landing,
    /// Settling after the landing.
    FollowThrough,
    /// The built-in stand's first stage, in which the feet come together (whatever a stand's
    /// first stage is called, they come together in it).
    Gather,
    /// The built-in stand's stillness.
    Rest,
    /// A stage a database adds: the `n`th name of its own, in the order its timings name them
    /// ([`Keyframes::stage_name`]).
    Added(usize),
}

impl Stage {
    /// Every built-in stage.
    pub const ALL: [Stage; 16] = [
        Stage::Contact,
        Stage::Down,
        Stage::Passing,
        Stage::Up,
        Stage::Anticipate,
        Stage::Crouch,
        Stage::Launch,
        Stage::Ascent,
        Stage::Curl,
        Stage::Spin,
        Stage::Uncurl,
        Stage::Descent,
        Stage::Landing,
        Stage::FollowThrough,
        Stage::Gather,
        Stage::Rest,
    ];

    /// Its name in a database, for a built-in stage.
    #[must_use]
    pub fn name(self) -> Option<&'static str> {
        Some(match self {
            Stage::Contact => "contact",
            Stage::Down => "down",
            Stage::Passing => "passing",
            Stage::Up => "up",
            Stage::Anticipate => "anticipate",
            Stage::Crouch => "crouch",
            Stage::Launch => "launch",
            Stage::Ascent => "ascent",
            Stage::Curl => "curl",
            Stage::Spin => "spin",
            Stage::Uncurl => "uncurl",
            Stage::Descent => "descent",
            Stage::Landing => "landing",
            Stage::FollowThrough => "follow_through",
            Stage::Gather => "gather",
            Stage::Rest => "rest",
            Stage::Added(_) => return None,
        })
    }

    /// The built-in stage of that name.
    fn named(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == Some(name))
    }
}

/// The stages and time shares of one movement.
#[derive(Clone, Debug, PartialEq)]
pub struct Timing {
    /// The stages in order with their shares (summing to 1).
    pub stages: Vec<(Stage, f64)>,
}

impl Timing {
    /// The share of the movement taken by the stages in `stages`.
    #[must_use]
    pub fn share(&self, stages: &[Stage]) -> f64 {
        self.stages.iter().filter(|(n, _)| stages.contains(n)).map(|(_, s)| *s).sum()
    }
}

/// The database.
#[derive(Clone, Debug, PartialEq)]
pub struct Keyframes {
    /// Degrees added to the far side's hip and shoulder in jumps and flips.
    pub far_offset: f64,
    /// In [`Movement::ALL`] order.
    timings: Vec<Timing>,
    /// The names of the stages it adds ([`Stage::Added`]).
    added: Vec<String>,
    stand: StagePose,
    poses: Vec<((Family, Stage), StagePose)>,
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
        let mut added: Vec<String> = Vec::new();
        for movement in Movement::ALL {
            let name = movement.name();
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
                let stage = Stage::named(stage).unwrap_or_else(|| {
                    let k = added.iter().position(|a| a == stage).unwrap_or_else(|| {
                        added.push(stage.clone());
                        added.len() - 1
                    });
                    Stage::Added(k)
                });
                stages.push((stage, share));
            }
            let total: f64 = stages.iter().map(|s| s.1).sum();
            if (total - 1.0).abs() > 1e-6 {
                return Err(err(format!("timing.{name}"), format!("shares add up to {total}, not 1")));
            }
            timings.push(Timing { stages });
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
        let stand = read_pose("stand", stand, None)?;
        let mut poses = Vec::new();
        for (name, p) in poses_obj {
            if name == "stand" {
                continue;
            }
            let key = name.split_once('.').and_then(|(family, stage)| {
                let family = Family::ALL.into_iter().find(|f| f.name() == family)?;
                let stage = Stage::named(stage)
                    .or_else(|| added.iter().position(|a| a == stage).map(Stage::Added))?;
                Some((family, stage))
            });
            let key = key.ok_or_else(|| {
                let families: Vec<&str> = Family::ALL.iter().map(|f| f.name()).collect();
                err(
                    format!("poses.{name}"),
                    format!(
                        "unknown pose: a pose is \"stand\" or a family ({}) and a stage of a timing, as \"step.contact\"",
                        families.join(", ")
                    ),
                )
            })?;
            poses.push((key, read_pose(name, p, Some(&stand))?));
        }
        let db = Self { far_offset, timings, added, stand, poses };
        // Every stage a timing names must have a pose in each family it keys.
        for movement in Movement::ALL {
            for (stage, _) in &db.timing(movement).stages {
                for &family in movement.families() {
                    if db.pose(family, *stage).is_none() {
                        let place = format!("poses.{}.{}", family.name(), db.stage_name(*stage));
                        return Err(err(place, "missing"));
                    }
                }
            }
        }
        Ok(db)
    }

    /// A movement's timing.
    #[must_use]
    pub fn timing(&self, movement: Movement) -> &Timing {
        &self.timings[movement as usize]
    }

    /// A family's pose for a stage.
    #[must_use]
    pub fn pose(&self, family: Family, stage: Stage) -> Option<&StagePose> {
        self.poses.iter().find(|p| p.0 == (family, stage)).map(|p| &p.1)
    }

    /// A stage's name: a built-in one's, or the one the database gave the stage it adds.
    #[must_use]
    pub fn stage_name(&self, stage: Stage) -> &str {
        match stage {
            Stage::Added(k) => self.added.get(k).map_or("?", String::as_str),
            built_in => built_in.name().unwrap_or("?"),
        }
    }

    /// The standing pose.
    #[must_use]
    pub fn stand(&self) -> &StagePose {
        &self.stand
    }

    /// A family's pose for a stage, or the standing pose.
    #[must_use]
    pub fn pose_or_stand(&self, family: Family, stage: Stage) -> &StagePose {
        self.pose(family, stage).unwrap_or(&self.stand)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_loads() {
        let k = Keyframes::default();
        assert_eq!(k.timing(Movement::Step).stages.len(), 4);
        assert!(k.pose(Family::Flip, Stage::Spin).unwrap().get(Ch::SwingKnee) > 100.0);
    }

    #[test]
    fn errors_name_the_place() {
        let bad = BUILT_IN.replace("\"contact\": 0.2", "\"contact\": 0.3");
        let e = Keyframes::from_json(&bad).unwrap_err();
        assert!(e.to_string().starts_with("timing.step: shares add up to"), "{e}");
        let bad = BUILT_IN.replace("\"swing_knee\": 140", "\"swing_kne\": 140");
        let e = Keyframes::from_json(&bad).unwrap_err();
        assert_eq!(e.to_string(), "poses.flip.spin.swing_kne: unknown channel");
        // A misspelt stage is one the database adds, and its poses are missing.
        let bad = BUILT_IN.replace("\"passing\": 0.25", "\"pasing\": 0.25");
        let e = Keyframes::from_json(&bad).unwrap_err();
        assert_eq!(e.to_string(), "poses.step.pasing: missing");
        let bad = BUILT_IN.replace("\"step.up\"", "\"step.upp\"");
        let e = Keyframes::from_json(&bad).unwrap_err();
        assert!(e.to_string().starts_with("poses.step.upp: unknown pose"), "{e}");
        // A stage a timing names needs its pose in every family that movement keys.
        let bad = BUILT_IN.replace("\"stomp.up\"", "\"jump.up\"");
        let e = Keyframes::from_json(&bad).unwrap_err();
        assert_eq!(e.to_string(), "poses.stomp.up: missing");
    }

    /// The built-in names are one each, and each enum's list is in the order the database
    /// and its lookups rely on.
    #[test]
    fn names_and_orders_are_one_to_one() {
        for (k, m) in Movement::ALL.into_iter().enumerate() {
            assert_eq!(m as usize, k, "{}", m.name());
        }
        for (k, c) in Ch::ALL.into_iter().enumerate() {
            assert_eq!(c as usize, k, "{}", c.name());
        }
        for s in Stage::ALL {
            let name = s.name().expect("a built-in stage has a name");
            assert_eq!(Stage::named(name), Some(s));
        }
        let mut names: Vec<&str> = Stage::ALL.iter().filter_map(|s| s.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), Stage::ALL.len());
    }

    /// A database may add a stage to a timing, with its pose in every family the movement
    /// keys; the steps then key it, and a pose of a stage no timing has is refused.
    #[test]
    fn a_database_adds_stages_of_its_own() {
        let mut v: Value = serde_json::from_str(BUILT_IN).unwrap();
        v["timing"]["step"] =
            serde_json::json!({ "contact": 0.2, "hold": 0.1, "down": 0.15, "passing": 0.25, "up": 0.3 });
        for family in ["step", "tiptoe", "stomp"] {
            v["poses"][format!("{family}.hold")] = serde_json::json!({ "spine": 20 });
        }
        let k = Keyframes::from_json(&v.to_string()).unwrap();
        let step = &k.timing(Movement::Step).stages;
        assert_eq!(
            step.iter().map(|s| k.stage_name(s.0)).collect::<Vec<_>>(),
            ["contact", "hold", "down", "passing", "up"]
        );
        assert_eq!(step[1].0, Stage::Added(0));
        assert_eq!(k.pose(Family::Tiptoe, Stage::Added(0)).unwrap().get(Ch::Spine), 20.0);
        // Its pose missing in one family.
        let mut w = v.clone();
        w["poses"].as_object_mut().unwrap().remove("stomp.hold");
        let e = Keyframes::from_json(&w.to_string()).unwrap_err();
        assert_eq!(e.to_string(), "poses.stomp.hold: missing");
        // A pose of a stage no timing names (a misspelt one, say).
        v["poses"]["jump.hodl"] = serde_json::json!({});
        let e = Keyframes::from_json(&v.to_string()).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("poses.jump.hodl: unknown pose: a pose is \"stand\" or a family (step, "),
            "{e}"
        );
    }
}
