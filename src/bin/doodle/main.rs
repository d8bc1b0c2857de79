//! `doodle`: the command-line glue over the motion-doodles libraries.

/// A conversion makes and drops many small buffers, a parse many small values: mimalloc
/// serves both faster than the system's allocator (a 400 s doodle's parse takes half the time,
/// its conversion four fifths), for some 15 MiB more at the peak.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use clap::{Parser, Subcommand};
use motion_doodles::check::Blender;
use motion_doodles::preview::PreviewOptions;
use motion_doodles::rig::CharacterOptions;
use std::path::PathBuf;
use std::process::ExitCode;

/// `println!` to [`out::emit`].
macro_rules! say {
    ($($arg:tt)*) => { $crate::out::emit(format_args!($($arg)*), true) };
}

/// `print!` to [`out::emit`].
macro_rules! say_on {
    ($($arg:tt)*) => { $crate::out::emit(format_args!($($arg)*), false) };
}

mod args;
mod batch;
mod check;
mod convert;
mod draw;
mod out;
mod preview;
mod report;

use args::{BindingArg, ThresholdArgs};
use check::{addon_command, check_command};
use convert::{convert_command, ConvertSettings};
use draw::draw_command;
use out::print_json_error;
use preview::preview_command;
use report::{inspect, motion_command, rig_command};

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
        #[arg(long, value_enum, default_value_t = CharacterOptions::default().binding.into())]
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
        #[arg(long, default_value_t = PreviewOptions::default().every_ms)]
        every: f64,
        /// Sheet width, px.
        #[arg(long, default_value_t = PreviewOptions::default().width)]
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
