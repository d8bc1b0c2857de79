//! `doodle check`: reload an output and report what it holds and what is wrong; with Blender,
//! import it headless and compare its posed bones with the file's own animation.

use doodle_export::check::{check, load, sample, world_matrices, Report};
use glam::Vec3;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The Blender script: run by `blender -b --python-expr`, or by a Python that has the `bpy`
/// module with `-c`.
pub const BLENDER_SCRIPT: &str = include_str!("blender.py");

/// Which Blender imports the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Blender {
    /// A Python interpreter with the `bpy` module (PyPI's `bpy`).
    Python(PathBuf),
    /// A Blender executable, run in the background.
    Executable(PathBuf),
}

impl Blender {
    /// `python` when given (a Python with `bpy`), else `blender` found on the PATH.
    #[must_use]
    pub fn find(python: Option<&Path>) -> Self {
        match python {
            Some(p) => Self::Python(p.to_path_buf()),
            None => Self::Executable(PathBuf::from("blender")),
        }
    }

    fn command(&self) -> Command {
        match self {
            Self::Python(python) => {
                let mut cmd = Command::new(python);
                cmd.args(["-c", BLENDER_SCRIPT, "--"]);
                cmd
            }
            Self::Executable(blender) => {
                let mut cmd = Command::new(blender);
                cmd.args(["-b", "--factory-startup", "--python-expr", BLENDER_SCRIPT, "--"]);
                cmd
            }
        }
    }
}

impl std::fmt::Display for Blender {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Python(p) => write!(f, "{} (bpy)", p.display()),
            Self::Executable(p) => write!(f, "{}", p.display()),
        }
    }
}

/// What Blender saw.
#[derive(Clone, Debug, Default)]
pub struct BlenderReport {
    /// Blender's version, as `bpy.app.version_string` gives it.
    pub version: String,
    /// Bone names.
    pub bones: Vec<String>,
    /// The action's name.
    pub action: Option<String>,
    /// Its frame range.
    pub frame_range: Option<(f64, f64)>,
    /// The largest distance between a Blender bone head and the file's own joint, metres.
    pub worst_mm: f64,
    /// The times compared.
    pub times: Vec<f64>,
}

/// Checks a file; with `blender`, also in that Blender. Returns the report and Blender's, or
/// the reason the file could not be read at all or Blender could not be run.
pub fn run(path: &Path, blender: Option<&Blender>) -> Result<(Report, Option<BlenderReport>), String> {
    let loaded = load(path).map_err(|e| e.to_string())?;
    let mut report = check(&loaded);
    let Some(blender) = blender else {
        return Ok((report, None));
    };
    let fps = 30.0;
    let times: Vec<f64> = (0..5).map(|k| report.duration * f64::from(k) / 4.0).collect();
    let mut cmd = blender.command();
    cmd.arg(path).arg(fps.to_string());
    for t in &times {
        cmd.arg(t.to_string());
    }
    let out = cmd.output().map_err(|e| format!("cannot run {blender}: {e}"))?;
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().find_map(|l| l.strip_prefix("DOODLE-CHECK ")).ok_or_else(|| {
        let err = String::from_utf8_lossy(&out.stderr);
        let last = err.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("");
        format!("{blender} printed no report (exit {:?}): {last}", out.status.code())
    })?;
    let v: serde_json::Value = serde_json::from_str(line).map_err(|e| format!("blender's report: {e}"))?;
    let mut b = BlenderReport {
        version: v["version"].as_str().unwrap_or("unknown").to_string(),
        bones: v["bones"]
            .as_array()
            .map(|a| a.iter().filter_map(|x| x.as_str().map(str::to_string)).collect())
            .unwrap_or_default(),
        action: v["action"].as_str().map(str::to_string),
        frame_range: v["frame_range"]
            .as_array()
            .and_then(|a| Some((a.first()?.as_f64()?, a.get(1)?.as_f64()?))),
        worst_mm: 0.0,
        times: times.clone(),
    };
    for (name, _) in doodle_export::check::contract_hierarchy() {
        if !b.bones.contains(&name) {
            report.problems.push(format!("blender: no bone named {name}"));
        }
    }
    // Each side's bone mirrors to the other side's by Blender's rule, and the middle ones to
    // themselves.
    for (name, _) in doodle_export::check::contract_hierarchy() {
        let Some(flipped) = v["flipped"].get(&name).and_then(|f| f.as_str()) else { continue };
        let want = [
            (doodle_export::names::NEAR, doodle_export::names::FAR),
            (doodle_export::names::FAR, doodle_export::names::NEAR),
        ]
        .iter()
        .find_map(|(a, b)| name.strip_suffix(a).map(|base| format!("{base}{b}")))
        .unwrap_or_else(|| name.clone());
        if flipped != want {
            report.problems.push(format!("blender: {name} mirrors to {flipped}, not {want}"));
        }
    }
    if report.animation.is_some() {
        match &b.action {
            None => report.problems.push("blender: no action".into()),
            Some(_) => {
                let want_end = report.duration * fps;
                if let Some((_, end)) = b.frame_range {
                    if (end - want_end).abs() > 1.01 {
                        report
                            .problems
                            .push(format!("blender: the action ends at frame {end}, expected {want_end:.1}"));
                    }
                }
            }
        }
    }
    // Compare bone heads with the file's own forward kinematics (Blender maps glTF (x, y, z)
    // to (x, −z, y)).
    let names: BTreeMap<String, usize> =
        loaded.doc.nodes().filter_map(|n| n.name().map(|s| (s.to_string(), n.index()))).collect();
    for (k, pose) in v["poses"].as_array().cloned().unwrap_or_default().iter().enumerate() {
        let t = times[k] as f32;
        let world = world_matrices(&loaded.doc, &sample(&loaded, t));
        let Some(heads) = pose["heads"].as_object() else { continue };
        for (name, xyz) in heads {
            let Some(&i) = names.get(name) else { continue };
            let a = xyz
                .as_array()
                .map(|a| a.iter().filter_map(serde_json::Value::as_f64).collect::<Vec<_>>())
                .unwrap_or_default();
            if a.len() != 3 {
                continue;
            }
            let ours = world[i].transform_point3(Vec3::ZERO);
            let theirs = Vec3::new(a[0] as f32, a[2] as f32, -a[1] as f32);
            let d = f64::from(ours.distance(theirs)) * 1000.0;
            b.worst_mm = b.worst_mm.max(d);
        }
    }
    if b.worst_mm > 1.0 {
        report
            .problems
            .push(format!("blender: a posed bone is {:.2} mm from the file's own pose", b.worst_mm));
    }
    Ok((report, Some(b)))
}
