//! The flags' value types and the argument groups commands share, and how they become the
//! libraries' options.

use motion_doodles::doodle::Thresholds;
use motion_doodles::rig::Binding;

/// Output format of `convert`.
#[derive(Clone, Copy, Default, PartialEq, Eq, clap::ValueEnum)]
pub(super) enum OutFormat {
    /// Binary glTF, one file.
    #[default]
    Glb,
    /// JSON glTF with its `.bin` beside it.
    Gltf,
}

/// The doodle thresholds of `docs/formats.md` §4, as fractions of the leg length; the
/// defaults are [`Thresholds`]'.
#[derive(clap::Args, Clone)]
pub(super) struct ThresholdArgs {
    /// Walk height: arcs lower than this are steps.
    #[arg(long, default_value_t = Thresholds::default().walk_height)]
    pub(super) walk_height: f64,
    /// Longest step: longer low arcs are jumps.
    #[arg(long, default_value_t = Thresholds::default().max_step)]
    pub(super) max_step: f64,
    /// Stand: the pen moving less than this…
    #[arg(long, default_value_t = Thresholds::default().stand_radius)]
    pub(super) stand_radius: f64,
    /// …for this many ms.
    #[arg(long, default_value_t = Thresholds::default().stand_ms)]
    pub(super) stand_ms: f64,
    /// Steps peaking before this fraction of their travel are tip-toes.
    #[arg(long, default_value_t = Thresholds::default().tiptoe_below)]
    pub(super) tiptoe_below: f64,
    /// Steps peaking after this fraction are stomps.
    #[arg(long, default_value_t = Thresholds::default().stomp_above)]
    pub(super) stomp_above: f64,
    /// Arcs travelling less than this times their height are in place.
    #[arg(long, default_value_t = Thresholds::default().in_place_ratio)]
    pub(super) in_place_ratio: f64,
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
pub(super) enum BindingArg {
    /// Each annotation moves with its closest link.
    Rigid,
    /// Each vertex follows its closest bone, blended across joints.
    PerVertex,
}

impl From<Binding> for BindingArg {
    fn from(b: Binding) -> Self {
        match b {
            Binding::Rigid => BindingArg::Rigid,
            Binding::PerVertex => BindingArg::PerVertex,
        }
    }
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
pub(super) enum KeysArg {
    /// On the whole frames of --fps only.
    Frames,
    /// Also on stage boundaries and between frames where the body turns fast.
    Adaptive,
}

impl From<motion_doodles::scene::Keys> for KeysArg {
    fn from(k: motion_doodles::scene::Keys) -> Self {
        match k {
            motion_doodles::scene::Keys::Frames => Self::Frames,
            motion_doodles::scene::Keys::Adaptive => Self::Adaptive,
        }
    }
}

impl From<KeysArg> for motion_doodles::scene::Keys {
    fn from(k: KeysArg) -> Self {
        match k {
            KeysArg::Frames => Self::Frames,
            KeysArg::Adaptive => Self::Adaptive,
        }
    }
}
