//! What the tool says: standard output that stops quietly when its reader has gone, and the
//! one failure a command reports (with its code for `--json`).

use motion_doodles::import::FileError;
use std::io::Write;

/// Writes to standard output. When the reader has gone (`doodle … | head`), there is nobody
/// left to tell: the tool stops quietly instead of panicking on the broken pipe.
pub(super) fn emit(args: std::fmt::Arguments<'_>, newline: bool) {
    let mut out = std::io::stdout().lock();
    let written = out.write_fmt(args).and_then(|()| if newline { out.write_all(b"\n") } else { Ok(()) });
    if let Err(e) = written.and_then(|()| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
    }
}

/// A failure with the code for `--json` output.
pub(super) struct Failure {
    pub(super) code: &'static str,
    pub(super) message: String,
    /// The command has already printed its one JSON document, with this failure in it.
    pub(super) printed: bool,
}

impl Failure {
    pub(super) fn new(code: &'static str, message: String) -> Self {
        Failure { code, message, printed: false }
    }
}

impl From<FileError> for Failure {
    fn from(e: FileError) -> Self {
        Failure::new(e.error.code(), e.to_string())
    }
}

/// The failure as the one JSON document `--json` prints.
pub(super) fn print_json_error(code: &str, message: &str) {
    let doc = serde_json::json!({ "error": { "code": code, "message": message } });
    say!("{doc}");
}
