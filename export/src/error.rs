//! Why `doodle-export` could not read a glTF file back or draw a picture. Writing a scene
//! cannot fail: the scene is already checked.

use std::path::PathBuf;

/// What went wrong, with the message a user reads.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The file could not be read.
    #[error("cannot read the file: {0}")]
    Read(#[source] std::io::Error),
    /// The bytes are not glTF the `gltf` crate reads.
    #[error("not valid glTF: {0}")]
    NotGltf(#[source] gltf::Error),
    /// A `.gltf` document without a buffer.
    #[error("the document has no buffer")]
    NoBuffer,
    /// A `.gltf` document's buffer file could not be read.
    #[error("cannot read the buffer {}: {source}", path.display())]
    ReadBuffer {
        /// Where it was looked for.
        path: PathBuf,
        /// Why it could not be read.
        #[source]
        source: std::io::Error,
    },
    /// A `.gltf` document's buffer is not a file beside it (a `data:` URI, a path elsewhere).
    #[error("the buffer is not a file beside the document")]
    BufferNotBeside,
    /// A picture that has no pixels (a side of 0 px).
    #[error("the picture has no pixels")]
    NoPixels,
    /// A picture the renderer could not read, or pixels the PNG codec could not encode or
    /// decode.
    #[error("{0}")]
    Picture(String),
}
