//! `doodle convert`: sketches to `.glb` or `.gltf` files, one or a folder of them at a time.

use crate::args::{BindingArg, KeysArg, OutFormat, ThresholdArgs};
use crate::batch::Inputs;
use crate::batch::{expand_inputs, run_jobs, Progress};
use crate::out::Failure;
use motion_doodles::import;
use motion_doodles::rig::CharacterOptions;
use motion_doodles::scene::SceneOptions;
use std::path::PathBuf;

/// The options of `doodle convert`.
#[derive(clap::Args)]
pub(super) struct ConvertSettings {
    /// Output format in a folder (a single output file's extension decides otherwise).
    #[arg(long, value_enum, default_value_t)]
    pub(super) format: OutFormat,
    /// Animation frames a second.
    #[arg(long, default_value_t = motion_doodles::pipeline::DEFAULT_FPS)]
    pub(super) fps: f64,
    /// The character's height, sole to head top, metres.
    #[arg(long, default_value_t = SceneOptions::default().height)]
    pub(super) height: f64,
    /// Where the animation's keys fall: on the whole frames of --fps only (the clip a
    /// whole number of frames long), or also on stage boundaries and between frames
    /// where the body turns fast.
    #[arg(long, value_enum, default_value_t = SceneOptions::default().keys.into())]
    pub(super) keys: KeysArg,
    /// How far, at most, the reduced keys put any joint (and its furthest skinned vertex) from
    /// the motion as synthesized, millimetres: fewer keys the looser. 0 keeps every key, as
    /// floats.
    #[arg(long, value_name = "MM", default_value_t = default_tolerance_mm(), allow_negative_numbers = true)]
    pub(super) tolerance: f64,
    /// How annotations follow the skeleton.
    #[arg(long, value_enum, default_value_t = CharacterOptions::default().binding.into())]
    pub(super) binding: BindingArg,
    /// A keyframe database to use instead of the built-in one.
    #[arg(long)]
    pub(super) keyframes: Option<PathBuf>,
    /// Also one animation per recognized segment (`03-jump-forward`), cut on whole
    /// frames, beside the whole `doodle`.
    #[arg(long)]
    pub(super) clips: bool,
    /// Also one walk cycle per run of steps (`03-step-forward-loop`): two steps that end
    /// exactly as they start, to loop in place (with `--root-motion`, moving on each time).
    #[arg(long)]
    pub(super) loops: bool,
    /// A `root` joint on the ground under `hips` carries the horizontal travel, for
    /// engines that extract root motion.
    #[arg(long)]
    pub(super) root_motion: bool,
    /// Cores to use at most: inputs converted at once, and a long doodle's work split
    /// over those the inputs leave free (default: every core).
    #[arg(long, value_name = "N", value_parser = parse_jobs)]
    pub(super) jobs: Option<usize>,
    /// Write one JSON line per input (input, output, segments, warnings, error).
    #[arg(long, value_name = "FILE.jsonl")]
    pub(super) report: Option<PathBuf>,
    /// Convert only the K-th of N equal shares of the inputs (1-based, in input order,
    /// folders expanded): the same command on N machines converts each input once.
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub(super) shard: Option<(usize, usize)>,
    #[command(flatten)]
    pub(super) thresholds: ThresholdArgs,
}

/// The default `--tolerance`, millimetres: the scene's, to the micrometre (it is an `f32` of
/// metres).
fn default_tolerance_mm() -> f64 {
    (f64::from(SceneOptions::default().tolerance.distance) * 1e6).round() / 1e3
}

/// The loosest `--tolerance`, millimetres: past a centimetre the keys no longer follow the
/// motion an animator drew.
pub(super) const MAX_TOLERANCE_MM: f64 = 10.0;

/// `--shard K/N`.
pub(super) fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    let bad = || format!("{text}: expected K/N with 1 <= K <= N, such as 2/8");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if k == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// `--jobs N`.
pub(super) fn parse_jobs(text: &str) -> Result<usize, String> {
    match text.trim().parse() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!("{text}: expected a number of cores, at least 1")),
    }
}

/// What converting one input gave.
pub(super) struct Converted {
    pub(super) segments: usize,
    pub(super) warnings: Vec<String>,
}

pub(super) fn convert_command(
    inputs: &[PathBuf],
    output: &std::path::Path,
    s: &ConvertSettings,
) -> Result<(), Failure> {
    use motion_doodles::motion::{Keyframes, MotionOptions};
    use motion_doodles::pipeline::{convert, ConvertOptions};
    let fail = Failure::new;
    if !(s.fps.is_finite() && s.fps > 0.0 && s.fps <= 1000.0) {
        return Err(fail(
            "usage",
            format!("--fps {}: expected a number of frames a second in (0, 1000]", s.fps),
        ));
    }
    if !(s.height.is_finite() && s.height > 0.0) {
        return Err(fail("usage", format!("--height {}: expected a positive number of metres", s.height)));
    }
    if !(s.tolerance.is_finite() && (0.0..=MAX_TOLERANCE_MM).contains(&s.tolerance)) {
        return Err(fail(
            "usage",
            format!("--tolerance {}: expected millimetres in [0, {MAX_TOLERANCE_MM}]", s.tolerance),
        ));
    }
    let keyframes = match &s.keyframes {
        None => Keyframes::default(),
        Some(p) => {
            let text =
                std::fs::read_to_string(p).map_err(|e| fail("keyframes", format!("{}: {e}", p.display())))?;
            Keyframes::from_json(&text).map_err(|e| fail("keyframes", format!("{}: {e}", p.display())))?
        }
    };
    let opts = ConvertOptions {
        character: CharacterOptions { binding: s.binding.into(), ..CharacterOptions::default() },
        thresholds: s.thresholds.clone().into(),
        motion: MotionOptions { keyframes },
        scene: SceneOptions {
            height: s.height,
            keys: s.keys.into(),
            clips: s.clips,
            loops: s.loops,
            root_motion: s.root_motion,
            tolerance: doodle_export::scene::Tolerance {
                distance: (s.tolerance / 1000.0) as f32,
                quantize: s.tolerance > 0.0,
            },
        },
        fps: s.fps,
        ..ConvertOptions::default()
    };
    let folder_given = inputs.iter().any(|i| i.is_dir());
    let listed = expand_inputs(inputs)?;
    let several = listed.len() > 1 || folder_given || s.shard.is_some();
    if several {
        std::fs::create_dir_all(output)
            .map_err(|e| fail("io", format!("{}: cannot create the folder: {e}", output.display())))?;
    }
    let stem_of =
        |p: &PathBuf| p.file_stem().map_or_else(|| "out".into(), |x| x.to_string_lossy().into_owned());
    let targets: Vec<(PathBuf, bool)> = listed
        .iter()
        .map(|input| {
            if several {
                // Inputs that share a stem (walker.json, walker.svg) keep their extension apart,
                // over all the inputs, so that every shard names them alike.
                let mut stem = stem_of(input);
                if listed.iter().filter(|i| stem_of(i) == stem).count() > 1 {
                    let ext =
                        input.extension().map_or_else(String::new, |e| e.to_string_lossy().into_owned());
                    stem = format!("{stem}-{ext}");
                }
                let ext = if s.format == OutFormat::Gltf { "gltf" } else { "glb" };
                (output.join(format!("{stem}.{ext}")), s.format == OutFormat::Gltf)
            } else {
                let gltf = output.extension().is_some_and(|e| e.eq_ignore_ascii_case("gltf"));
                (output.to_path_buf(), gltf)
            }
        })
        .collect();
    // This shard's share: every N-th input from the K-th, named as among all of them.
    let (inputs, targets): (Vec<PathBuf>, Vec<(PathBuf, bool)>) = listed
        .iter()
        .cloned()
        .zip(targets)
        .enumerate()
        .filter(|(i, _)| s.shard.is_none_or(|(k, n)| i % n == k - 1))
        .map(|(_, pair)| pair)
        .unzip();
    let inputs = &inputs[..];
    // Two inputs to one output would lose the first; an output over any input, the input.
    let resolved = Inputs::new(&listed);
    let mut first_to: std::collections::BTreeMap<&PathBuf, usize> = std::collections::BTreeMap::new();
    for (k, (out, _)) in targets.iter().enumerate() {
        if let Some(&j) = first_to.get(out) {
            return Err(fail(
                "io",
                format!(
                    "{} and {} would both be written to {}: convert them into different folders",
                    inputs[j].display(),
                    inputs[k].display(),
                    out.display()
                ),
            ));
        }
        first_to.insert(out, k);
        resolved.refuse(out)?;
    }
    if let Some(r) = &s.report {
        resolved.refuse(r)?;
    }
    let convert_one = |k: usize| -> Result<Converted, Failure> {
        let (input, (out, gltf)) = (&inputs[k], &targets[k]);
        if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .map_err(|e| fail("io", format!("{}: cannot create the folder: {e}", dir.display())))?;
        }
        let sketch = motion_doodles::rig::sorted(import::from_file(input, &import::Options::default())?);
        let done =
            convert(&sketch, &opts).map_err(|e| fail(e.code(), format!("{}: {e}", input.display())))?;
        let cannot = |e: std::io::Error| fail("io", format!("{}: cannot write: {e}", out.display()));
        if *gltf {
            let (doc, data) = doodle_export::to_gltf(&done.scene);
            doodle_export::write_gltf(out, &data, doc).map_err(cannot)?;
        } else {
            doodle_export::write_atomic(out, &doodle_export::to_glb(&done.scene)).map_err(cannot)?;
        }
        Ok(Converted {
            segments: done.doodle.as_ref().map_or(0, |d| d.segments.len()),
            warnings: sketch
                .warnings()
                .iter()
                .map(ToString::to_string)
                .chain(done.warnings.iter().map(ToString::to_string))
                .collect(),
        })
    };
    // Each input's lines as it finishes, above the progress bar; a bad input does not stop the
    // others when there are several.
    let jobs = s.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
    if let Some(jobs) = s.jobs {
        doodle_export::cores::limit(jobs);
    }
    let mut progress = Progress::new(inputs.len());
    progress.draw();
    let results = run_jobs(inputs.len(), jobs, convert_one, |k, r| {
        progress.clear();
        match r {
            Ok(c) => {
                for w in &c.warnings {
                    eprintln!("warning: {}: {w}", inputs[k].display());
                }
                say!("{} -> {} ({} segments)", inputs[k].display(), targets[k].0.display(), c.segments);
            }
            Err(f) if several => {
                eprintln!("error: {}", f.message);
                progress.failed += 1;
            }
            Err(_) => {}
        }
        progress.done += 1;
        progress.draw();
    });
    progress.clear();
    if let Some(path) = &s.report {
        let mut lines = String::new();
        for (k, r) in results.iter().enumerate() {
            let line = match r {
                Ok(c) => serde_json::json!({
                    "input": inputs[k].display().to_string(),
                    "output": targets[k].0.display().to_string(),
                    "segments": c.segments,
                    "warnings": c.warnings,
                    "error": null,
                }),
                Err(f) => serde_json::json!({
                    "input": inputs[k].display().to_string(),
                    "output": null,
                    "segments": null,
                    "warnings": [],
                    "error": f.message,
                }),
            };
            lines.push_str(&line.to_string());
            lines.push('\n');
        }
        doodle_export::write_atomic(path, lines.as_bytes())
            .map_err(|e| fail("io", format!("{}: cannot write: {e}", path.display())))?;
    }
    let failed = results.iter().filter(|r| r.is_err()).count();
    match results.into_iter().find_map(Result::err) {
        Some(f) if !several => Err(f),
        Some(_) => Err(fail(
            "batch",
            format!("{failed} of {} inputs could not be converted (each named above)", inputs.len()),
        )),
        None => Ok(()),
    }
}
