//! Any bytes as one connection to the drawing server (`doodle draw`): hyper's parsing, the
//! `Host`/`Origin` checks, the body limit and every route, the live answers and conversions
//! among them. Whatever arrives, the server answers with HTTP or closes, never panics, and
//! writes nothing but its own `drawing-NNNN` files into its folder.
#![no_main]

use libfuzzer_sys::fuzz_target;
use motion_doodles::draw::Server;
use std::sync::{Arc, OnceLock};
use tokio::io::{AsyncReadExt, AsyncWriteExt};

/// The port the requests name in `Host` (nothing listens there: the bytes go in directly).
const PORT: u16 = 8000;

fn runtime() -> &'static tokio::runtime::Runtime {
    static RT: OnceLock<tokio::runtime::Runtime> = OnceLock::new();
    RT.get_or_init(|| tokio::runtime::Builder::new_current_thread().enable_all().build().expect("a runtime"))
}

fuzz_target!(|data: &[u8]| {
    let out = std::env::temp_dir().join(format!("doodle-fuzz-server-{}", std::process::id()));
    let server = Arc::new(Server::new(PORT, &out));
    let answer = runtime().block_on(async {
        let (peer, ours) = tokio::io::duplex(64 * 1024);
        let serving = tokio::spawn(server.connection(ours, ([127, 0, 0, 1], 50_000).into()));
        let (mut read, mut write) = tokio::io::split(peer);
        let data = data.to_vec();
        let sending = tokio::spawn(async move {
            let _ = write.write_all(&data).await;
            let _ = write.shutdown().await;
        });
        let mut answer = Vec::new();
        let _ = read.read_to_end(&mut answer).await;
        sending.await.expect("the sender ends");
        serving.await.expect("the connection task ends");
        answer
    });
    if !answer.is_empty() {
        // HTTP/1.1, or 1.0 to a 1.0 request.
        assert!(answer.starts_with(b"HTTP/1.1 ") || answer.starts_with(b"HTTP/1.0 "), "not an HTTP answer: {:?}", String::from_utf8_lossy(&answer[..answer.len().min(80)]));
    }
    if let Ok(listed) = std::fs::read_dir(&out) {
        for entry in listed.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            assert!(name.starts_with("drawing-"), "wrote {name}");
            let _ = std::fs::remove_file(entry.path());
        }
    }
});
