//! `doodle`: the command-line glue over the motion-doodles libraries.

/// A conversion makes and drops many small buffers, a parse many small values: mimalloc
/// serves both faster than the system's allocator (a 400 s doodle's parse takes half the time,
/// its conversion four fifths), for some 15 MiB more at the peak.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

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
mod draw;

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
        /// Sketch files (.svg, .json, .ndjson, .inkml).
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
        #[command(flatten)]
        settings: ConvertSettings,
    },
    /// Write the Blender add-on (File > Import > Motion Doodle sketch; Object > Animate Grease
    /// Pencil drawing) as a .zip to install in Blender 3.4 to 5.x.
    BlenderAddon {
        /// The .zip to write.
        #[arg(short, long, default_value = "motion_doodles.zip")]
        output: PathBuf,
    },
    /// Serve the drawing page on 127.0.0.1: draw a character and a motion doodle with a mouse,
    /// pen or finger, save the stroke log, or convert it to a .glb with the preview sheet.
    Draw {
        /// The port to listen on (0: a free one).
        #[arg(long, default_value_t = 0)]
        port: u16,
        /// The folder the conversions are written into (drawing-0001.glb, .png, .json).
        #[arg(short, long, default_value = "doodle-drawings")]
        out: PathBuf,
        /// Write the page as an HTML file to open in a browser (it saves strokes; converting
        /// needs the server), instead of serving it.
        #[arg(long, value_name = "FILE.html")]
        save_page: Option<PathBuf>,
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
        Command::Convert { inputs, output, settings } => {
            (false, convert_command(&inputs, &output, &settings))
        }
        Command::Check { file, json, blender, blender_python } => {
            let blender =
                (blender || blender_python.is_some()).then(|| Blender::find(blender_python.as_deref()));
            (json, check_command(&file, json, blender.as_ref()))
        }
        Command::BlenderAddon { output } => (false, addon_command(&output)),
        Command::Draw { port, out, save_page } => (false, draw_command(port, &out, save_page.as_deref())),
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
            ExitCode::from(if f.code == "usage" { EXIT_USAGE } else { EXIT_FAILURE })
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

/// The options of `doodle convert`.
#[derive(clap::Args)]
struct ConvertSettings {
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
    /// How far, at most, the reduced keys put any joint (and its furthest skinned vertex) from
    /// the motion as synthesized, millimetres: fewer keys the looser. 0 keeps every key, as
    /// floats.
    #[arg(long, value_name = "MM", default_value_t = 0.5, allow_negative_numbers = true)]
    tolerance: f64,
    /// How annotations follow the skeleton.
    #[arg(long, value_enum, default_value = "per-vertex")]
    binding: BindingArg,
    /// A keyframe database to use instead of the built-in one.
    #[arg(long)]
    keyframes: Option<PathBuf>,
    /// Also one animation per recognized segment (`03-jump-forward`), cut on whole
    /// frames, beside the whole `doodle`.
    #[arg(long)]
    clips: bool,
    /// A `root` joint on the ground under `hips` carries the horizontal travel, for
    /// engines that extract root motion.
    #[arg(long)]
    root_motion: bool,
    /// Cores to use at most: inputs converted at once, and a long doodle's work split
    /// over those the inputs leave free (default: every core).
    #[arg(long, value_name = "N", value_parser = parse_jobs)]
    jobs: Option<usize>,
    /// Write one JSON line per input (input, output, segments, warnings, error).
    #[arg(long, value_name = "FILE.jsonl")]
    report: Option<PathBuf>,
    /// Convert only the K-th of N equal shares of the inputs (1-based, in input order,
    /// folders expanded): the same command on N machines converts each input once.
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    shard: Option<(usize, usize)>,
    #[command(flatten)]
    thresholds: ThresholdArgs,
}

/// The loosest `--tolerance`, millimetres: past a centimetre the keys no longer follow the
/// motion an animator drew.
const MAX_TOLERANCE_MM: f64 = 10.0;

/// `--shard K/N`.
fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    let bad = || format!("{text}: expected K/N with 1 <= K <= N, such as 2/8");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if k == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// `--jobs N`.
fn parse_jobs(text: &str) -> Result<usize, String> {
    match text.trim().parse() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!("{text}: expected a number of cores, at least 1")),
    }
}

/// The sketch files of a folder input, sorted by name (not its subfolders); a file input as
/// it is.
fn expand_inputs(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, Failure> {
    const SKETCHES: [&str; 4] = ["json", "svg", "ndjson", "inkml"];
    let mut out = Vec::new();
    for input in inputs {
        if !input.is_dir() {
            out.push(input.clone());
            continue;
        }
        let entries = std::fs::read_dir(input)
            .map_err(|e| Failure::new("io", format!("{}: cannot read the folder: {e}", input.display())))?;
        let mut found: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.is_file()
                    && p.extension()
                        .and_then(|e| e.to_str())
                        .is_some_and(|e| SKETCHES.contains(&e.to_ascii_lowercase().as_str()))
            })
            .collect();
        if found.is_empty() {
            return Err(Failure::new(
                "io",
                format!("{}: no sketch files (.json, .svg, .ndjson, .inkml) in the folder", input.display()),
            ));
        }
        found.sort();
        out.extend(found);
    }
    Ok(out)
}

/// What converting one input gave.
struct Converted {
    segments: usize,
    warnings: Vec<String>,
}

/// A progress bar on stderr, drawn only when stderr is a terminal; the lines printed meanwhile
/// go above it.
struct Progress {
    total: usize,
    done: usize,
    failed: usize,
    tty: bool,
}

impl Progress {
    fn new(total: usize) -> Self {
        use std::io::IsTerminal;
        Self { total, done: 0, failed: 0, tty: total > 1 && std::io::stderr().is_terminal() }
    }

    fn clear(&self) {
        if self.tty {
            eprint!("\r\x1b[K");
        }
    }

    fn draw(&self) {
        if self.tty {
            let width = 30;
            let filled = self.done * width / self.total.max(1);
            let failed = if self.failed > 0 { format!(", {} failed", self.failed) } else { String::new() };
            eprint!(
                "\r[{}{}] {}/{}{failed}",
                "#".repeat(filled),
                ".".repeat(width - filled),
                self.done,
                self.total
            );
        }
    }
}

/// Runs `work` on each of `0..n` on `jobs` threads, and hands each result to `done` on this
/// thread as it comes in; returns the results in order.
fn run_jobs<T: Send>(
    n: usize,
    jobs: usize,
    work: impl Fn(usize) -> T + Sync,
    mut done: impl FnMut(usize, &T),
) -> Vec<T> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut out: Vec<Option<T>> = (0..n).map(|_| None).collect();
    std::thread::scope(|scope| {
        let (send, receive) = std::sync::mpsc::channel();
        for _ in 0..jobs.clamp(1, n.max(1)) {
            let send = send.clone();
            let (next, work) = (&next, &work);
            scope.spawn(move || {
                // A conversion splits its work over the cores no worker holds: once the
                // workers outnumber the inputs left, the last ones get the others' cores.
                let _core = doodle_export::cores::Held::worker();
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    if k >= n || send.send((k, work(k))).is_err() {
                        break;
                    }
                }
            });
        }
        drop(send);
        for (k, result) in receive {
            done(k, &result);
            out[k] = Some(result);
        }
    });
    out.into_iter().map(|r| r.expect("every job ran")).collect()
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

fn draw_command(
    port: u16,
    out: &std::path::Path,
    save_page: Option<&std::path::Path>,
) -> Result<(), Failure> {
    if let Some(page) = save_page {
        doodle_export::write_atomic(page, draw::PAGE.as_bytes())
            .map_err(|e| Failure::new("io", format!("{}: cannot write: {e}", page.display())))?;
        say!("the drawing page -> {}", page.display());
        return Ok(());
    }
    draw::serve(port, out, |url| {
        say!("doodle draw: open {url} in a browser (Ctrl-C stops); conversions go to {}", out.display());
    })
    .map_err(|e| Failure::new("io", format!("doodle draw: {e}")))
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
