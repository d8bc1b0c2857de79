//! `doodle draw`'s server: the drawing page on loopback, what the page asks for live, and the
//! conversion behind its Convert button.
//!
//! `GET /` is the page; `POST /rig` takes the strokes drawn so far and answers with the rig
//! they read as (the report of `doodle rig --json`, with the layers as read and the doodle's
//! guides for this character) or the error naming its strokes; `POST /motion` answers with the
//! doodle drawn so far as the online reader has it; `POST /play` with the motion's frames, the
//! character's own strokes posed in canvas px; `POST /convert` converts as `doodle convert`
//! does and answers with the names of the `.glb`, the preview sheet and the log it wrote into
//! the output folder; `GET /out/NAME` serves those files ([`answer`]).
//!
//! HTTP/1.1 is hyper's, on tokio. The server listens on 127.0.0.1 only and answers only peers
//! on loopback whose `Host` (and `Origin`, when sent) is this server, so that a web page
//! elsewhere cannot reach it through the browser. Every connection is its own task, so an
//! idle or slow one holds no other back: a request head must arrive within
//! [`HEAD_DEADLINE`] (an idle kept-alive connection is closed then too), a request's body and
//! its work within [`REQUEST_DEADLINE`], bodies are bounded by the importer's file size
//! limit, and the work runs on blocking threads, at most [`MAX_WORK`] at once, so that
//! reading requests never waits on a conversion. It writes only into its output folder, under
//! names it chooses (`drawing-0001.glb`, …), never over a file that is there.

pub mod answer;

pub use answer::{Answer, Request, Site, PAGE};

use bytes::Bytes;
use http_body_util::{BodyExt, Full, Limited};
use hyper::body::Incoming;
use hyper::header::{HeaderValue, CONTENT_LENGTH, CONTENT_TYPE, HOST, ORIGIN};
use hyper::server::conn::http1;
use hyper::service::service_fn;
use hyper_util::rt::{TokioIo, TokioTimer};
use std::net::SocketAddr;
use std::path::Path;
use std::sync::Arc;
use std::time::Duration;
use tokio::io::{AsyncRead, AsyncWrite};
use tokio::sync::Semaphore;

/// How long a peer may take to send a request's head, and how long a kept-alive connection
/// may stay idle.
pub const HEAD_DEADLINE: Duration = Duration::from_secs(10);

/// How long a request's body and the work on it may take.
pub const REQUEST_DEADLINE: Duration = Duration::from_secs(30);

/// How long a connection may stay open in all: a reader that takes the answer a byte at a
/// time is dropped then.
pub const CONNECTION_DEADLINE: Duration = Duration::from_secs(120);

/// Connections open at once; a connection past these is closed at once.
pub const MAX_CONNECTIONS: usize = 512;

/// Requests worked on at once (rig, reading, conversion); more wait, within their deadline.
pub const MAX_WORK: usize = 8;

/// The longest request head (request line and headers), bytes.
const MAX_HEAD: usize = 16 * 1024;

/// The server: the site it answers for and the limits on what it takes on.
#[derive(Debug)]
pub struct Server {
    site: Arc<Site>,
    work: Semaphore,
    connections: Arc<Semaphore>,
}

impl Server {
    /// A server on `port` that writes into `out`.
    #[must_use]
    pub fn new(port: u16, out: &Path) -> Self {
        Self {
            site: Arc::new(Site::new(port, out.to_path_buf())),
            work: Semaphore::new(MAX_WORK),
            connections: Arc::new(Semaphore::new(MAX_CONNECTIONS)),
        }
    }

    /// Serves one connection from `peer` until it closes, its head or idle deadline passes,
    /// or [`CONNECTION_DEADLINE`].
    pub async fn connection<I>(self: Arc<Self>, io: I, peer: SocketAddr)
    where
        I: AsyncRead + AsyncWrite + Unpin + Send + 'static,
    {
        let service = service_fn(move |request| {
            let server = Arc::clone(&self);
            async move { Ok::<_, std::convert::Infallible>(server.respond(request, peer).await) }
        });
        let connection = http1::Builder::new()
            .timer(TokioTimer::new())
            .header_read_timeout(HEAD_DEADLINE)
            .max_buf_size(MAX_HEAD)
            .serve_connection(TokioIo::new(io), service);
        let _ = tokio::time::timeout(CONNECTION_DEADLINE, connection).await;
    }

    async fn respond(
        &self,
        request: hyper::Request<Incoming>,
        peer: SocketAddr,
    ) -> hyper::Response<Full<Bytes>> {
        let answer = if peer.ip().is_loopback() {
            match tokio::time::timeout(REQUEST_DEADLINE, self.work_on(request)).await {
                Ok(a) => a,
                Err(_) => Answer::error(408, "deadline", "the request took too long to arrive or to answer"),
            }
        } else {
            Answer::error(403, "forbidden", "only this machine may use the drawing server")
        };
        response(answer)
    }

    async fn work_on(&self, request: hyper::Request<Incoming>) -> Answer {
        let (head, body) = request.into_parts();
        let header =
            |name| head.headers.get(name).and_then(|v: &HeaderValue| v.to_str().ok()).map(str::to_owned);
        let (host, origin) = (header(HOST), header(ORIGIN));
        if !self.site.same_site(host.as_deref(), origin.as_deref()) {
            return Answer::error(403, "forbidden", "this server answers only its own page");
        }
        let limit = self.site.max_body();
        if let Some(length) = header(CONTENT_LENGTH).and_then(|l| l.trim().parse::<u64>().ok()) {
            if length > limit {
                return answer::too_large(length, limit);
            }
        }
        let body = match Limited::new(body, usize::try_from(limit).unwrap_or(usize::MAX)).collect().await {
            Ok(b) => b.to_bytes(),
            Err(e) if e.is::<http_body_util::LengthLimitError>() => {
                return answer::too_large(limit.saturating_add(1), limit);
            }
            Err(_) => return Answer::error(400, "truncated", "the request did not arrive whole"),
        };
        let Ok(_permit) = self.work.acquire().await else {
            return Answer::error(503, "busy", "the server is stopping");
        };
        let site = Arc::clone(&self.site);
        let (method, path) = (head.method.as_str().to_owned(), head.uri.path().to_owned());
        let work = move || {
            site.answer(&Request {
                method: &method,
                path: &path,
                host: host.as_deref(),
                origin: origin.as_deref(),
                body: &body,
            })
        };
        tokio::task::spawn_blocking(work)
            .await
            .unwrap_or_else(|_| Answer::error(500, "internal", "the server failed on this request"))
    }
}

/// The answer as hyper sends it.
fn response(a: Answer) -> hyper::Response<Full<Bytes>> {
    let mut r = hyper::Response::new(Full::new(Bytes::from(a.body)));
    *r.status_mut() =
        hyper::StatusCode::from_u16(a.status).unwrap_or(hyper::StatusCode::INTERNAL_SERVER_ERROR);
    let h = r.headers_mut();
    h.insert(CONTENT_TYPE, HeaderValue::from_static(a.kind));
    h.insert("x-content-type-options", HeaderValue::from_static("nosniff"));
    for (k, v) in a.headers {
        if let Ok(v) = HeaderValue::from_str(&v) {
            h.insert(k, v);
        }
    }
    r
}

/// Serves the page on 127.0.0.1:`port` (0: any free port) until the process is stopped,
/// writing conversions into `out`. `ready` gets the URL once the port is bound.
///
/// # Errors
/// When the folder cannot be made or the port cannot be bound.
pub fn serve(port: u16, out: &Path, ready: impl FnOnce(&str)) -> std::io::Result<()> {
    std::fs::create_dir_all(out)?;
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .max_blocking_threads(MAX_WORK + 2)
        .enable_all()
        .build()?;
    runtime.block_on(async {
        let listener = tokio::net::TcpListener::bind(("127.0.0.1", port)).await?;
        let port = listener.local_addr()?.port();
        let server = Arc::new(Server::new(port, out));
        ready(&format!("http://127.0.0.1:{port}/"));
        loop {
            let Ok((stream, peer)) = listener.accept().await else {
                // Out of file descriptors or the like: wait a little rather than spin.
                tokio::time::sleep(Duration::from_millis(20)).await;
                continue;
            };
            // Past the limit the connection is closed at once: the ones open keep being served.
            let Ok(permit) = Arc::clone(&server.connections).try_acquire_owned() else { continue };
            let _ = stream.set_nodelay(true);
            let server = Arc::clone(&server);
            tokio::spawn(async move {
                server.connection(stream, peer).await;
                drop(permit);
            });
        }
    })
}
