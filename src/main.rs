//! `doodle`: the command-line glue over the motion-doodles libraries.

use clap::{Parser, Subcommand};
use motion_doodles::check::Blender;
use motion_doodles::doodle::{self, Thresholds};
use motion_doodles::import::{self, FileError};
use motion_doodles::report::{FileReport, InspectReport, MotionReport, RigReport};
use motion_doodles::rig::{self, Binding, CharacterOptions, RigOptions};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// Writes to standard output. When the reader has gone (`doodle … | head`), there is nobody
/// left to tell: the tool stops quietly instead of panicking on the broken pipe.
fn emit(args: std::fmt::Arguments<'_>, newline: bool) {
    let mut out = std::io::stdout().lock();
    let written = out.write_fmt(args).and_then(|()| if newline { out.write_all(b"\n") } else { Ok(()) });
    if let Err(e) = written.and_then(|()| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
    }
}

/// `println!` to [`emit`].
macro_rules! say {
    ($($arg:tt)*) => { emit(format_args!($($arg)*), true) };
}

/// `print!` to [`emit`].
macro_rules! say_on {
    ($($arg:tt)*) => { emit(format_args!($($arg)*), false) };
}

/// Exit status when the input cannot be used or a check fails.
const EXIT_FAILURE: u8 = 1;
/// Exit status for bad usage.
const EXIT_USAGE: u8 = 2;

#[derive(Parser)]
#[command(name = "doodle", version, about = "Sketch a character and a motion doodle; get an animated glTF.")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Report what sketch files hold: format, strokes per layer, timing, ground, warnings.
    Inspect {
        /// Sketch files (.svg, .json, .ndjson).
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
        /// Print one JSON document on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Infer the skeleton: which stroke is which link, the joints, the facing, and which link
    /// each annotation is bound to.
    Rig {
        /// A sketch file.
        input: PathBuf,
        /// Print one JSON document on stdout.
        #[arg(long)]
        json: bool,
        /// How annotations follow the skeleton.
        #[arg(long, value_enum, default_value = "per-vertex")]
        binding: BindingArg,
    },
    /// Read the motion doodle: steps, tip-toes, stomps, jumps, leaps, flips and stands, with
    /// their times and take-off, peak and landing points.
    Motion {
        /// A sketch file.
        input: PathBuf,
        /// Print one JSON document on stdout.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        thresholds: ThresholdArgs,
    },
    /// Convert sketches into skinned, animated glTF 2.0 (.glb by default, .gltf + .bin when the
    /// output name says so). With several inputs, -o names a folder.
    Convert {
        /// Sketch files.
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
        /// Output file (one input) or folder (several).
        #[arg(short, long)]
        output: PathBuf,
        /// Output format in a folder (a single output file's extension decides otherwise).
        #[arg(long, value_enum, default_value = "glb")]
        format: OutFormat,
        /// Animation frames a second.
        #[arg(long, default_value_t = motion_doodles::pipeline::DEFAULT_FPS)]
        fps: f64,
        /// The character's height, sole to head top, metres.
        #[arg(long, default_value_t = 1.75)]
        height: f64,
        /// Where the animation's keys fall: on the whole frames of --fps only (the clip a
        /// whole number of frames long), or also on stage boundaries and between frames
        /// where the body turns fast.
        #[arg(long, value_enum, default_value = "frames")]
        keys: KeysArg,
        /// How annotations follow the skeleton.
        #[arg(long, value_enum, default_value = "per-vertex")]
        binding: BindingArg,
        /// A keyframe database to use instead of the built-in one.
        #[arg(long)]
        keyframes: Option<PathBuf>,
        #[command(flatten)]
        thresholds: ThresholdArgs,
    },
    /// Write the Blender add-on (File > Import > Motion Doodle sketch; Object > Animate Grease
    /// Pencil drawing) as a .zip to install in Blender 3.4 to 5.x.
    BlenderAddon {
        /// The .zip to write.
        #[arg(short, long, default_value = "motion_doodles.zip")]
        output: PathBuf,
    },
    /// Draw a preview sheet: the inferred rig on the sketch, the reference pose, the read
    /// doodle, and a filmstrip of the motion — from the same rig and clip `convert` exports.
    Preview {
        /// A sketch file.
        input: PathBuf,
        /// The sheet, a .png file.
        #[arg(short, long)]
        output: PathBuf,
        /// Also write one PNG per frame of the clip into this folder (frame_0001.png, …).
        #[arg(long)]
        frames: Option<PathBuf>,
        /// Time between filmstrip poses, ms.
        #[arg(long, default_value_t = 250.0)]
        every: f64,
        /// Sheet width, px.
        #[arg(long, default_value_t = 1600)]
        width: u32,
        /// Frames a second of the clip.
        #[arg(long, default_value_t = motion_doodles::pipeline::DEFAULT_FPS)]
        fps: f64,
    },
    /// Reload an output and check it: names and hierarchy, inverse bind matrices, weights, key
    /// times, quaternions, duration; with --blender, import it in Blender headless too.
    Check {
        /// A .glb or .gltf file.
        file: PathBuf,
        /// Print one JSON document on stdout.
        #[arg(long)]
        json: bool,
        /// Also import the file in Blender headless and compare its posed bones with the
        /// file's own animation (`blender` on the PATH, or --blender-python).
        #[arg(long)]
        blender: bool,
        /// Import it in the Blender of a Python that has the `bpy` module (PyPI's Blender)
        /// instead of `blender` on the PATH; implies --blender.
        #[arg(long, value_name = "PATH")]
        blender_python: Option<PathBuf>,
    },
}

/// Output format of `convert`.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum OutFormat {
    /// Binary glTF, one file.
    Glb,
    /// JSON glTF with its `.bin` beside it.
    Gltf,
}

/// The doodle thresholds of `docs/formats.md` §4, as fractions of the leg length.
#[derive(clap::Args, Clone)]
struct ThresholdArgs {
    /// Walk height: arcs lower than this are steps.
    #[arg(long, default_value_t = 0.5)]
    walk_height: f64,
    /// Longest step: longer low arcs are jumps.
    #[arg(long, default_value_t = 1.0)]
    max_step: f64,
    /// Stand: the pen moving less than this…
    #[arg(long, default_value_t = 0.05)]
    stand_radius: f64,
    /// …for this many ms.
    #[arg(long, default_value_t = 500.0)]
    stand_ms: f64,
    /// Steps peaking before this fraction of their travel are tip-toes.
    #[arg(long, default_value_t = 0.35)]
    tiptoe_below: f64,
    /// Steps peaking after this fraction are stomps.
    #[arg(long, default_value_t = 0.65)]
    stomp_above: f64,
    /// Arcs travelling less than this times their height are in place.
    #[arg(long, default_value_t = 0.15)]
    in_place_ratio: f64,
}

impl From<ThresholdArgs> for Thresholds {
    fn from(a: ThresholdArgs) -> Self {
        Thresholds {
            walk_height: a.walk_height,
            max_step: a.max_step,
            stand_radius: a.stand_radius,
            stand_ms: a.stand_ms,
            tiptoe_below: a.tiptoe_below,
            stomp_above: a.stomp_above,
            in_place_ratio: a.in_place_ratio,
        }
    }
}

/// `--binding`.
#[derive(Clone, Copy, clap::ValueEnum)]
enum BindingArg {
    /// Each annotation moves with its closest link.
    Rigid,
    /// Each vertex follows its closest bone, blended across joints.
    PerVertex,
}

impl From<BindingArg> for Binding {
    fn from(b: BindingArg) -> Self {
        match b {
            BindingArg::Rigid => Binding::Rigid,
            BindingArg::PerVertex => Binding::PerVertex,
        }
    }
}

/// `--keys`.
#[derive(Clone, Copy, clap::ValueEnum)]
enum KeysArg {
    /// On the whole frames of --fps only.
    Frames,
    /// Also on stage boundaries and between frames where the body turns fast.
    Adaptive,
}

impl From<KeysArg> for motion_doodles::scene::Keys {
    fn from(k: KeysArg) -> Self {
        match k {
            KeysArg::Frames => Self::Frames,
            KeysArg::Adaptive => Self::Adaptive,
        }
    }
}

/// A failure with the code for `--json` output.
struct Failure {
    code: &'static str,
    message: String,
    /// The command has already printed its one JSON document, with this failure in it.
    printed: bool,
}

impl Failure {
    fn new(code: &'static str, message: String) -> Self {
        Failure { code, message, printed: false }
    }
}

impl From<FileError> for Failure {
    fn from(e: FileError) -> Self {
        Failure::new(e.error.code(), e.to_string())
    }
}

fn main() -> ExitCode {
    let wants_json = std::env::args().any(|a| a == "--json");
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let usage = e.use_stderr();
            if usage && wants_json {
                let text = e.to_string();
                let first = text.lines().next().unwrap_or_default();
                print_json_error("usage", first.trim_start_matches("error: "));
            }
            let _ = e.print();
            return ExitCode::from(if usage { EXIT_USAGE } else { 0 });
        }
    };
    let (json, result) = match cli.command {
        Command::Inspect { inputs, json } => (json, inspect(&inputs, json)),
        Command::Rig { input, json, binding } => (json, rig_command(&input, json, binding.into())),
        Command::Motion { input, json, thresholds } => {
            (json, motion_command(&input, json, &thresholds.into()))
        }
        Command::Convert { inputs, output, format, fps, height, keys, binding, keyframes, thresholds } => {
            let settings = ConvertSettings {
                format,
                fps,
                height,
                keys: keys.into(),
                binding: binding.into(),
                keyframes,
                thresholds: thresholds.into(),
            };
            (false, convert_command(&inputs, &output, &settings))
        }
        Command::Check { file, json, blender, blender_python } => {
            let blender =
                (blender || blender_python.is_some()).then(|| Blender::find(blender_python.as_deref()));
            (json, check_command(&file, json, blender.as_ref()))
        }
        Command::BlenderAddon { output } => (false, addon_command(&output)),
        Command::Preview { input, output, frames, every, width, fps } => {
            (false, preview_command(&input, &output, frames.as_deref(), every, width, fps))
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            if json && !f.printed {
                print_json_error(f.code, &f.message);
            }
            eprintln!("error: {}", f.message);
            ExitCode::from(EXIT_FAILURE)
        }
    }
}

fn print_json_error(code: &str, message: &str) {
    let doc = serde_json::json!({ "error": { "code": code, "message": message } });
    say!("{doc}");
}

fn inspect(inputs: &[PathBuf], json: bool) -> Result<(), Failure> {
    let opts = import::Options::default();
    let mut files = Vec::with_capacity(inputs.len());
    for path in inputs {
        let sketch = import::from_file(path, &opts)?;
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

fn rig_command(input: &std::path::Path, json: bool, binding: Binding) -> Result<(), Failure> {
    let sketch = import::from_file(input, &import::Options::default())?;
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

fn motion_command(input: &std::path::Path, json: bool, thresholds: &Thresholds) -> Result<(), Failure> {
    let sketch = import::from_file(input, &import::Options::default())?;
    let rig = rig::infer(&sketch, &RigOptions::default())
        .map_err(|e| Failure::new("rig", format!("{}: {e}", input.display())))?;
    let character = rig::build(&sketch, &rig, &CharacterOptions::default());
    let path = doodle::pen_path(&sketch);
    let lowest =
        rig.links.iter().flat_map(|l| l.fit.samples.iter().map(|p| p.y)).fold(f64::NEG_INFINITY, f64::max);
    let ground = doodle::ground_y(&sketch, &path, lowest);
    let read = doodle::read(&path, thresholds.params(character.leg_length, ground));
    let report = MotionReport::new(&read);
    if json {
        say!("{}", serde_json::to_string_pretty(&report).expect("reports serialize"));
    } else {
        say_on!("{}", report.to_text(&input.display().to_string()));
    }
    Ok(())
}

struct ConvertSettings {
    format: OutFormat,
    fps: f64,
    height: f64,
    keys: motion_doodles::scene::Keys,
    binding: Binding,
    keyframes: Option<PathBuf>,
    thresholds: Thresholds,
}

fn convert_command(inputs: &[PathBuf], output: &std::path::Path, s: &ConvertSettings) -> Result<(), Failure> {
    use motion_doodles::motion::{Keyframes, MotionOptions};
    use motion_doodles::pipeline::{convert, ConvertOptions};
    use motion_doodles::scene::SceneOptions;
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
    let keyframes = match &s.keyframes {
        None => Keyframes::default(),
        Some(p) => {
            let text =
                std::fs::read_to_string(p).map_err(|e| fail("keyframes", format!("{}: {e}", p.display())))?;
            Keyframes::from_json(&text).map_err(|e| fail("keyframes", format!("{}: {e}", p.display())))?
        }
    };
    let opts = ConvertOptions {
        character: CharacterOptions { binding: s.binding, ..CharacterOptions::default() },
        thresholds: s.thresholds.clone(),
        motion: MotionOptions { keyframes },
        scene: SceneOptions { height: s.height, keys: s.keys, ..SceneOptions::default() },
        fps: s.fps,
        ..ConvertOptions::default()
    };
    let several = inputs.len() > 1;
    if several {
        std::fs::create_dir_all(output)
            .map_err(|e| fail("io", format!("{}: cannot create the folder: {e}", output.display())))?;
    }
    let stem_of =
        |p: &PathBuf| p.file_stem().map_or_else(|| "out".into(), |x| x.to_string_lossy().into_owned());
    let targets: Vec<(PathBuf, bool)> = inputs
        .iter()
        .map(|input| {
            if several {
                // Inputs that share a stem (walker.json, walker.svg) keep their extension apart.
                let mut stem = stem_of(input);
                if inputs.iter().filter(|i| stem_of(i) == stem).count() > 1 {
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
    // Two inputs to one output would lose the first; an output over any input, the input.
    let resolved = Inputs::new(inputs);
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
    for (input, (out, gltf)) in inputs.iter().zip(&targets) {
        if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .map_err(|e| fail("io", format!("{}: cannot create the folder: {e}", dir.display())))?;
        }
        let sketch = import::from_file(input, &import::Options::default())?;
        let done =
            convert(&sketch, &opts).map_err(|e| fail(e.code(), format!("{}: {e}", input.display())))?;
        let cannot = |e: std::io::Error| fail("io", format!("{}: cannot write: {e}", out.display()));
        if *gltf {
            let (doc, data) = doodle_export::to_gltf(&done.scene);
            doodle_export::write_gltf(out, &data, doc).map_err(cannot)?;
        } else {
            doodle_export::write_atomic(out, &doodle_export::to_glb(&done.scene)).map_err(cannot)?;
        }
        for w in sketch.warnings().iter().chain(&done.warnings) {
            eprintln!("warning: {}: {w}", input.display());
        }
        let what = done.doodle.as_ref().map_or(0, |d| d.segments.len());
        say!("{} -> {} ({what} segments)", input.display(), out.display());
    }
    Ok(())
}

fn addon_command(output: &std::path::Path) -> Result<(), Failure> {
    doodle_export::write_atomic(output, &motion_doodles::addon::zip())
        .map_err(|e| Failure::new("io", format!("{}: cannot write: {e}", output.display())))?;
    say!(
        "{}: the Motion Doodles add-on for Blender 3.4 to 5.x (Edit > Preferences > Add-ons > Install from Disk)",
        output.display()
    );
    Ok(())
}

fn check_command(file: &std::path::Path, json: bool, blender: Option<&Blender>) -> Result<(), Failure> {
    let (report, b) = motion_doodles::check::run(file, blender)
        .map_err(|e| Failure::new("check", format!("{}: {e}", file.display())))?;
    let shown = file.display().to_string();
    let failure = (!report.problems.is_empty()).then(|| {
        let message =
            format!("{shown}: {} problem(s), the first: {}", report.problems.len(), report.problems[0]);
        Failure { code: "check", message, printed: json }
    });
    if json {
        let mut doc = report.to_json(&shown);
        if let Some(b) = &b {
            doc["blender"] = serde_json::json!({
                "version": b.version,
                "bones": b.bones.len(),
                "action": b.action,
                "frame_range": b.frame_range.map(|r| [r.0, r.1]),
                "times": b.times,
                "worst_mm": b.worst_mm,
            });
        }
        // A failed check is still one document: the report, with the contract's `error`.
        if let Some(f) = &failure {
            doc["error"] = serde_json::json!({ "code": f.code, "message": f.message });
        }
        say!("{}", serde_json::to_string_pretty(&doc).expect("reports serialize"));
    } else {
        say!(
            "{shown}: {} joints, {} triangles, animation {:?} {:.3} s, {} channels, {} keys, {} segments",
            report.joints,
            report.triangles,
            report.animation,
            report.duration,
            report.channels,
            report.keys,
            report.segments
        );
        if let Some(b) = &b {
            say!(
                "  blender {}: {} bones, action {:?}, frames {:?}, posed joints within {:.3} mm at {} times",
                b.version,
                b.bones.len(),
                b.action,
                b.frame_range,
                b.worst_mm,
                b.times.len()
            );
        }
        for p in &report.problems {
            say!("  problem: {p}");
        }
    }
    failure.map_or(Ok(()), Err)
}

fn preview_command(
    input: &std::path::Path,
    output: &std::path::Path,
    frames: Option<&std::path::Path>,
    every: f64,
    width: u32,
    fps: f64,
) -> Result<(), Failure> {
    use motion_doodles::pipeline::{convert, ConvertOptions};
    use motion_doodles::preview::{frame, frame_view, sheet, PreviewOptions};
    let fail = Failure::new;
    let rates_ok = every.is_finite() && every > 0.0 && fps.is_finite() && fps > 0.0 && fps <= 1000.0;
    if !rates_ok || !(64..=16384).contains(&width) {
        return Err(fail("usage", "--every and --fps must be positive, --width between 64 and 16384".into()));
    }
    let inputs = Inputs::new(&[input.to_path_buf()]);
    inputs.refuse(output)?;
    let sketch = import::from_file(input, &import::Options::default())?;
    let opts = ConvertOptions { fps, ..ConvertOptions::default() };
    let done = convert(&sketch, &opts).map_err(|e| fail(e.code(), format!("{}: {e}", input.display())))?;
    let (pic, _) = sheet(&sketch, &done, &PreviewOptions { width, every_ms: every, labels: true });
    let png = pic.to_png().map_err(|e| fail("preview", format!("{}: {e}", output.display())))?;
    doodle_export::write_atomic(output, &png)
        .map_err(|e| fail("io", format!("{}: cannot write: {e}", output.display())))?;
    say!("{} -> {}", input.display(), output.display());
    if let Some(dir) = frames {
        std::fs::create_dir_all(dir).map_err(|e| fail("io", format!("{}: {e}", dir.display())))?;
        let view = frame_view(&sketch, &done);
        let duration = done.clip.as_ref().map_or(0.0, motion_doodles::motion::Clip::duration);
        let n = (duration * fps).floor() as usize + 1;
        for k in 0..n {
            let pic = frame(&sketch, &done, k as f64 / fps, width.min(1280), view);
            let png = pic.to_png().map_err(|e| fail("preview", e))?;
            let p = dir.join(format!("frame_{:04}.png", k + 1));
            inputs.refuse(&p)?;
            doodle_export::write_atomic(&p, &png)
                .map_err(|e| fail("io", format!("{}: cannot write: {e}", p.display())))?;
        }
        say!("{n} frames -> {}", dir.display());
    }
    Ok(())
}

/// The inputs of a command, resolved once, so that every output can be refused when it is
/// one of them (the same file through any symlink; a hard link is replaced, never written
/// through) without resolving every input again for every output.
struct Inputs(std::collections::BTreeMap<PathBuf, PathBuf>);

impl Inputs {
    fn new(inputs: &[PathBuf]) -> Self {
        Self(inputs.iter().filter_map(|i| Some((std::fs::canonicalize(i).ok()?, i.clone()))).collect())
    }

    fn refuse(&self, output: &std::path::Path) -> Result<(), Failure> {
        match std::fs::canonicalize(output).ok().and_then(|o| self.0.get(&o)) {
            Some(i) => Err(Failure::new(
                "io",
                format!("{}: the output would overwrite the input {}", output.display(), i.display()),
            )),
            None => Ok(()),
        }
    }
}
