//! `doodle`: the command-line glue over the motion-doodles libraries.

use clap::{Parser, Subcommand};
use motion_doodles::doodle::{self, Thresholds};
use motion_doodles::import::{self, FileError};
use motion_doodles::report::{FileReport, InspectReport, MotionReport, RigReport};
use motion_doodles::rig::{self, Binding, CharacterOptions, RigOptions};
use std::path::PathBuf;
use std::process::ExitCode;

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

/// A failure with the code for `--json` output.
struct Failure {
    code: &'static str,
    message: String,
}

impl From<FileError> for Failure {
    fn from(e: FileError) -> Self {
        Failure { code: e.error.code(), message: e.to_string() }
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
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            if json {
                print_json_error(f.code, &f.message);
            }
            eprintln!("error: {}", f.message);
            ExitCode::from(EXIT_FAILURE)
        }
    }
}

fn print_json_error(code: &str, message: &str) {
    let doc = serde_json::json!({ "error": { "code": code, "message": message } });
    println!("{doc}");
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
        println!("{}", serde_json::to_string_pretty(&report).expect("reports serialize"));
    } else {
        for f in &files {
            print!("{}", f.to_text());
        }
    }
    Ok(())
}

fn rig_command(input: &std::path::Path, json: bool, binding: Binding) -> Result<(), Failure> {
    let sketch = import::from_file(input, &import::Options::default())?;
    let rig = rig::infer(&sketch, &RigOptions::default())
        .map_err(|e| Failure { code: "rig", message: format!("{}: {e}", input.display()) })?;
    let character = rig::build(&sketch, &rig, &CharacterOptions { binding, ..CharacterOptions::default() });
    let report = RigReport::new(&rig, &character);
    if json {
        println!("{}", serde_json::to_string_pretty(&report).expect("reports serialize"));
    } else {
        print!("{}", report.to_text(&input.display().to_string()));
    }
    Ok(())
}

fn motion_command(input: &std::path::Path, json: bool, thresholds: &Thresholds) -> Result<(), Failure> {
    let sketch = import::from_file(input, &import::Options::default())?;
    let rig = rig::infer(&sketch, &RigOptions::default())
        .map_err(|e| Failure { code: "rig", message: format!("{}: {e}", input.display()) })?;
    let character = rig::build(&sketch, &rig, &CharacterOptions::default());
    let path = doodle::pen_path(&sketch);
    let lowest =
        rig.links.iter().flat_map(|l| l.fit.samples.iter().map(|p| p.y)).fold(f64::NEG_INFINITY, f64::max);
    let ground = doodle::ground_y(&sketch, &path, lowest);
    let read = doodle::read(&path, thresholds.params(character.leg_length, ground));
    let report = MotionReport::new(&read);
    if json {
        println!("{}", serde_json::to_string_pretty(&report).expect("reports serialize"));
    } else {
        print!("{}", report.to_text(&input.display().to_string()));
    }
    Ok(())
}
