//! `doodle inspect`, `doodle rig` and `doodle motion`: what a sketch holds, the rig inferred
//! from it and the motion read from its doodle.

use crate::out::Failure;
use motion_doodles::doodle::{self, Thresholds};
use motion_doodles::import;
use motion_doodles::report::{FileReport, InspectReport, MotionReport, RigReport};
use motion_doodles::rig::{self, Binding, CharacterOptions, RigOptions};
use std::path::PathBuf;

pub(super) fn inspect(inputs: &[PathBuf], json: bool) -> Result<(), Failure> {
    let opts = import::Options::default();
    let mut files = Vec::with_capacity(inputs.len());
    for path in inputs {
        let sketch = motion_doodles::rig::sorted(import::from_file(path, &opts)?);
        files.push(FileReport::new(&path.display().to_string(), &sketch));
    }
    if json {
        let report = InspectReport { files };
        say!("{}", serde_json::to_string_pretty(&report).expect("reports serialize"));
    } else {
        for f in &files {
            say_on!("{}", f.to_text());
        }
    }
    Ok(())
}

pub(super) fn rig_command(input: &std::path::Path, json: bool, binding: Binding) -> Result<(), Failure> {
    let sketch = motion_doodles::rig::sorted(import::from_file(input, &import::Options::default())?);
    let rig = rig::infer(&sketch, &RigOptions::default())
        .map_err(|e| Failure::new("rig", format!("{}: {e}", input.display())))?;
    let character = rig::build(&sketch, &rig, &CharacterOptions { binding, ..CharacterOptions::default() });
    let report = RigReport::new(&rig, &character);
    if json {
        say!("{}", serde_json::to_string_pretty(&report).expect("reports serialize"));
    } else {
        say_on!("{}", report.to_text(&input.display().to_string()));
    }
    Ok(())
}

pub(super) fn motion_command(
    input: &std::path::Path,
    json: bool,
    thresholds: &Thresholds,
) -> Result<(), Failure> {
    let sketch = motion_doodles::rig::sorted(import::from_file(input, &import::Options::default())?);
    let rig = rig::infer(&sketch, &RigOptions::default())
        .map_err(|e| Failure::new("rig", format!("{}: {e}", input.display())))?;
    let character = rig::build(&sketch, &rig, &CharacterOptions::default());
    let path = doodle::pen_path(&sketch);
    let world = motion_doodles::world::World::new(&sketch, &rig, &path);
    let read = doodle::read(&path, thresholds.params(character.leg_length, world.ground_y), sketch.modes());
    let report = MotionReport::new(&read);
    if json {
        say!("{}", serde_json::to_string_pretty(&report).expect("reports serialize"));
    } else {
        say_on!("{}", report.to_text(&input.display().to_string()));
    }
    Ok(())
}
