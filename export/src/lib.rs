//! `doodle-export`: a neutral animated scene in — joints, skinned meshes, clips, already in glTF
//! conventions (metres, +Y up, right-handed) — and skinned glTF 2.0 bytes, reload checks and
//! helpers to write files safely out.
//!
//! It depends on glam and its own small models only, never on the core crate: [`Scene`] is the
//! whole contract between synthesis and files.

pub mod check;
pub mod preview;
pub mod reduce;
pub mod ribbon;
pub mod scene;
pub mod write;

pub use scene::{Animation, Joint, Material, MeshNode, OrthoCamera, Primitive, Scene};
pub use write::{to_glb, to_gltf};

use std::io::Write as _;
use std::path::Path;

/// Writes `bytes` to `path` atomically: a temporary file beside it, then a rename, so a reader
/// never sees half a file and a failure never leaves one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().ok_or_else(|| std::io::Error::other("no file name"))?;
    let tmp = dir.join(format!(".{}.tmp{}", name.to_string_lossy(), std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
