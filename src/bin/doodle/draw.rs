//! `doodle draw`: the drawing page saved as a file, or served on loopback
//! ([`motion_doodles::draw`]) until the process is stopped.

use crate::out::Failure;
use motion_doodles::draw::{serve, PAGE};
use std::path::Path;

/// `doodle draw`: the page saved, or served until Ctrl-C.
pub(super) fn draw_command(port: u16, out: &Path, save_page: Option<&Path>) -> Result<(), Failure> {
    if let Some(page) = save_page {
        doodle_export::write_atomic(page, PAGE.as_bytes())
            .map_err(|e| Failure::new("io", format!("{}: cannot write: {e}", page.display())))?;
        say!("the drawing page -> {}", page.display());
        return Ok(());
    }
    serve(port, out, |url| {
        say!("doodle draw: open {url} in a browser (Ctrl-C stops); conversions go to {}", out.display());
    })
    .map_err(|e| Failure::new("io", format!("doodle draw: {e}")))
}
