//! The logging thread: the only code that talks to the Rerun SDK.

use super::mode::Mode;
use super::scene::{self, SceneInfo};
use super::{Msg, RerunParams, layout, view};
use crate::engine::Engine;
use rerun::RecordingStream;
use rerun::log::LogMsg;
use rerun::sink::{GrpcSink, LogSink, SinkFlushError};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, TrySendError, sync_channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Frames the simulation may run ahead of the logger.
const QUEUE: usize = 4096;
/// How long a network viewer may take to answer before the mirror gives up on it.
const CONNECT_GRACE: Duration = Duration::from_secs(3);
/// How long `finish` waits for the logger to drain and close.
const FINISH_WAIT: Duration = Duration::from_secs(5);

/// A gRPC client sink whose connection state stays readable after the stream owns it.
struct Watched(Arc<GrpcSink>);

impl LogSink for Watched {
    fn send(&self, msg: LogMsg) {
        self.0.send(msg);
    }
    fn flush_blocking(&self, timeout: Duration) -> Result<(), SinkFlushError> {
        self.0.flush_blocking(timeout)
    }
    fn default_batcher_config(&self) -> rerun::log::ChunkBatcherConfig {
        self.0.default_batcher_config()
    }
}

type Encoder = rerun::external::re_log_encoding::Encoder<std::io::BufWriter<std::fs::File>>;

/// A recording file that keeps its first write error to report it. The SDK's own file sink
/// only logs one (to no one here), so a full disk used to end the run with exit 0 and a
/// recording cut at a few kB. Messages are encoded on the SDK's batcher thread.
struct RrdFile {
    path: PathBuf,
    /// The encoder until the file fails or is closed, and the first error.
    state: Mutex<(Option<Encoder>, Option<String>)>,
    /// Set with the error: read without the lock, which the encoder may hold for a while.
    failed: AtomicBool,
}

impl RrdFile {
    fn create(path: &Path) -> Result<Arc<RrdFile>, String> {
        use rerun::external::re_build_info::CrateVersion;
        use rerun::external::re_log_encoding::EncodingOptions;
        let what = |e: &dyn std::fmt::Display| format!("--rerun save={}: {e}", path.display());
        let file = std::fs::File::create(path).map_err(|e| what(&e))?;
        let enc = Encoder::new_eager(
            CrateVersion::LOCAL,
            EncodingOptions::PROTOBUF_COMPRESSED,
            std::io::BufWriter::with_capacity(1 << 16, file),
        )
        .map_err(|e| what(&e))?;
        Ok(Arc::new(RrdFile {
            path: path.to_path_buf(),
            state: Mutex::new((Some(enc), None)),
            failed: AtomicBool::new(false),
        }))
    }

    fn state(&self) -> std::sync::MutexGuard<'_, (Option<Encoder>, Option<String>)> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Remember the first error; the file takes nothing more.
    fn fail(&self, st: &mut (Option<Encoder>, Option<String>), e: &dyn std::fmt::Display) {
        if st.1.is_none() {
            st.1 = Some(format!(
                "--rerun save={}: {e}; the recording is cut short",
                self.path.display()
            ));
            self.failed.store(true, Ordering::Relaxed);
        }
        if let Some(mut enc) = st.0.take() {
            // Dropped as it is: no end marker, no footer (they would fail too); the buffer's
            // own write on drop may fail quietly, the error is already kept.
            enc.do_not_emit_footer();
        }
    }

    /// The first error so far.
    fn error(&self) -> Option<String> {
        if self.failed.load(Ordering::Relaxed) {
            self.state().1.clone()
        } else {
            None
        }
    }

    /// Write the end of the recording, flush it and wait for the disk: the first error on
    /// the way, or none. Idempotent.
    fn close(&self) -> Result<(), String> {
        let mut st = self.state();
        if let Some(mut enc) = st.0.take() {
            let r = enc
                .finish()
                .map_err(|e| e.to_string())
                .and_then(|()| enc.into_inner().map_err(|e| e.to_string()))
                .and_then(|w| w.into_inner().map_err(|e| e.error().to_string()))
                // A disk that fills when the cache is written back says so only here.
                .and_then(|f| f.sync_all().map_err(|e| e.to_string()));
            if let Err(e) = r {
                self.fail(&mut st, &e);
            }
        }
        match &st.1 {
            Some(e) => Err(e.clone()),
            None => Ok(()),
        }
    }
}

/// The stream's handle on the file (the mirror keeps another, to close it and read its error).
struct FileSinkChecked(Arc<RrdFile>);

impl LogSink for FileSinkChecked {
    fn send(&self, msg: LogMsg) {
        let mut st = self.0.state();
        if let Some(enc) = st.0.as_mut()
            && let Err(e) = enc.append(&msg)
        {
            self.0.fail(&mut st, &e);
        }
    }
    fn flush_blocking(&self, _timeout: Duration) -> Result<(), SinkFlushError> {
        let mut st = self.0.state();
        if let Some(enc) = st.0.as_mut()
            && let Err(e) = enc.flush_blocking()
        {
            self.0.fail(&mut st, &e);
        }
        match &st.1 {
            Some(e) => Err(SinkFlushError::failed(e.clone())),
            None => Ok(()),
        }
    }
    fn defers_finalization_to_shutdown(&self) -> bool {
        true
    }
}

enum Ctl {
    Msg(Msg),
    Finish,
}

/// The simulation's end of the logging thread.
pub(super) struct Link {
    tx: SyncSender<Ctl>,
    /// Network viewers drop frames rather than slow the simulation; a file waits for the disk.
    lossy: bool,
    dropped: u64,
    warned_drop: bool,
    warn_rx: Receiver<String>,
    done_rx: Receiver<()>,
    thread: Option<JoinHandle<()>>,
    /// Cleared by the logging thread when it stops sending.
    on: Arc<AtomicBool>,
    /// Set by the logging thread once a network viewer has answered: frames dropped before
    /// are the absent viewer's (said as such), not a slow one's.
    connected: Arc<AtomicBool>,
    /// A recording that could not be written whole (a full disk): the run's error.
    err_rx: Receiver<String>,
}

/// A mode's stream (none when the viewer cannot be reached), its gRPC client or its file
/// when it has one, and warnings.
struct Opened {
    rec: Option<RecordingStream>,
    grpc: Option<Arc<GrpcSink>>,
    file: Option<Arc<RrdFile>>,
    warnings: Vec<String>,
}

impl Opened {
    fn off(warning: String) -> Opened {
        Opened {
            rec: None,
            grpc: None,
            file: None,
            warnings: vec![warning],
        }
    }

    fn stream(rec: RecordingStream) -> Opened {
        Opened {
            rec: Some(rec),
            grpc: None,
            file: None,
            warnings: Vec::new(),
        }
    }
}

/// Whether anything listens where a viewer URL points: a refused or unanswered connection
/// is said at once (the gRPC client would retry in silence while the queue fills).
fn reachable(uri: &rerun::external::re_uri::ProxyUri) -> Result<(), String> {
    use std::net::{TcpStream, ToSocketAddrs};
    let host = uri.origin.format_host();
    let host = host.trim_start_matches('[').trim_end_matches(']');
    let addrs: Vec<_> = (host, uri.origin.port)
        .to_socket_addrs()
        .map_err(|e| format!("cannot resolve {host}: {e}"))?
        .collect();
    let mut last = String::from("no address");
    for a in addrs {
        match TcpStream::connect_timeout(&a, Duration::from_secs(1)) {
            Ok(_) => return Ok(()),
            Err(e) => last = e.to_string(),
        }
    }
    Err(last)
}

/// Open the recording stream for a mode. A file that cannot be written is an error; a viewer
/// that cannot be reached is a warning (the stream is then `None`).
fn open(mode: &Mode) -> Result<Opened, String> {
    let builder = || rerun::RecordingStreamBuilder::new("cabin");
    let grpc = |url: &str| -> Result<Opened, String> {
        let uri: rerun::external::re_uri::ProxyUri =
            url.parse().map_err(|e| format!("{url}: {e}; mirror off"))?;
        reachable(&uri).map_err(|e| {
            format!("no viewer answered at {url} ({e}); mirror off (the run goes on)")
        })?;
        let sink = Arc::new(GrpcSink::new(uri));
        // Built with its sink (not swapped in later: a swap flushes, and would wait for a
        // viewer that may not be there).
        let sinks: Vec<Box<dyn LogSink>> = vec![Box::new(Watched(sink.clone()))];
        let rec = builder()
            .set_sinks(sinks)
            .map_err(|e| format!("{e}; mirror off"))?;
        Ok(Opened {
            grpc: Some(sink),
            ..Opened::stream(rec)
        })
    };
    match mode {
        Mode::Off => Ok(Opened {
            rec: None,
            grpc: None,
            file: None,
            warnings: Vec::new(),
        }),
        Mode::Save(path) => {
            let file = RrdFile::create(path)?;
            let sinks: Vec<Box<dyn LogSink>> = vec![Box::new(FileSinkChecked(file.clone()))];
            let rec = builder()
                .set_sinks(sinks)
                .map_err(|e| format!("--rerun save={}: {e}", path.display()))?;
            Ok(Opened {
                file: Some(file),
                ..Opened::stream(rec)
            })
        }
        Mode::Serve(addr) => {
            // Bind first so a taken port is reported here, not lost in the server's thread.
            if let Err(e) = std::net::TcpListener::bind(addr) {
                return Ok(Opened::off(format!(
                    "Rerun: cannot serve on {addr}: {e}; mirror off"
                )));
            }
            let opts = rerun::ServerOptions {
                memory_limit: rerun::MemoryLimit::from_fraction_of_total(0.25),
                ..Default::default()
            };
            let rec = builder()
                .serve_grpc_opts(addr.ip().to_string(), addr.port(), opts)
                .map_err(|e| format!("--rerun serve={addr}: {e}"))?;
            Ok(Opened::stream(rec))
        }
        Mode::Connect(url) => Ok(grpc(url).unwrap_or_else(|e| Opened::off(format!("Rerun: {e}")))),
        Mode::Spawn => {
            let port = super::mode::DEFAULT_PORT;
            if let Err(e) = spawn_viewer(port) {
                return Ok(Opened::off(format!("Rerun: {e}; mirror off")));
            }
            let url = format!("rerun+http://127.0.0.1:{port}/proxy");
            Ok(grpc(&url).unwrap_or_else(|e| Opened::off(format!("Rerun: {e}"))))
        }
    }
}

/// Start `rerun` from PATH listening on `port` on loopback only (the viewer's own default
/// binds every interface), unless a viewer already listens there. Its output goes nowhere (it would draw over the workbench) and it runs in its own
/// process group, so it outlives the run and a Ctrl-C meant for cabin.
fn spawn_viewer(port: u16) -> Result<(), String> {
    use std::net::{SocketAddr, TcpStream};
    use std::process::{Command, Stdio};
    let addr = SocketAddr::from(([127, 0, 0, 1], port));
    let up = || TcpStream::connect_timeout(&addr, Duration::from_millis(100)).is_ok();
    if up() {
        return Ok(());
    }
    let mut cmd = Command::new("rerun");
    cmd.args(["--bind", "127.0.0.1", "--port", &port.to_string()])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    #[cfg(unix)]
    {
        use std::os::unix::process::CommandExt;
        cmd.process_group(0);
    }
    cmd.spawn().map_err(|e| {
        format!("could not start a viewer (`rerun` from PATH: {e}; `pip install rerun-sdk==0.36.3` brings it)")
    })?;
    let start = Instant::now();
    while !up() {
        if start.elapsed() > Duration::from_secs(10) {
            return Err(format!("the viewer started but does not listen on {addr}"));
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    Ok(())
}

impl Link {
    pub(super) fn start(mode: Mode, params: &RerunParams, engine: &Engine) -> Result<Link, String> {
        let Opened {
            rec,
            grpc,
            file,
            warnings: early,
        } = open(&mode)?;
        let (tx, rx) = sync_channel(QUEUE);
        let (warn_tx, warn_rx) = std::sync::mpsc::channel();
        let (err_tx, err_rx) = std::sync::mpsc::channel();
        let (done_tx, done_rx) = sync_channel(1);
        for w in early {
            warn_tx.send(w).ok();
        }
        let info = SceneInfo::of(engine, params);
        let window = view::Window::of(&mode, engine.end_s());
        let lossy = !matches!(mode, Mode::Save(_));
        let serving = matches!(mode, Mode::Serve(_));
        let target = match &mode {
            Mode::Connect(url) => url.clone(),
            Mode::Spawn => "the spawned viewer".into(),
            m => m.describe(),
        };
        let on = Arc::new(AtomicBool::new(rec.is_some()));
        let connected = Arc::new(AtomicBool::new(false));
        let flags = Flags {
            on: on.clone(),
            connected: connected.clone(),
        };
        let thread = std::thread::Builder::new()
            .name("rerun-mirror".into())
            .spawn(move || {
                if let Some(rec) = rec {
                    let plan = Plan {
                        info,
                        window,
                        serving,
                    };
                    let out = Out {
                        grpc,
                        file: file.clone(),
                        target,
                        warn: warn_tx,
                    };
                    run(rec, &out, plan, rx, &flags);
                } else {
                    // No stream: take messages until told to finish, log nothing.
                    while let Ok(Ctl::Msg(_)) = rx.recv() {}
                }
                // The stream is gone (every message delivered): end the file and wait for
                // the disk.
                if let Some(f) = file
                    && let Err(e) = f.close()
                {
                    err_tx.send(e).ok();
                }
                done_tx.send(()).ok();
            })
            .map_err(|e| format!("Rerun: cannot start the logging thread: {e}"))?;
        Ok(Link {
            tx,
            lossy,
            dropped: 0,
            warned_drop: false,
            warn_rx,
            done_rx,
            thread: Some(thread),
            on,
            connected,
            err_rx,
        })
    }

    pub(super) fn active(&self) -> bool {
        self.on.load(Ordering::Relaxed)
    }

    pub(super) fn send(&mut self, msg: Msg) {
        if self.lossy {
            match self.tx.try_send(Ctl::Msg(msg)) {
                Ok(()) => {}
                Err(TrySendError::Full(_)) => self.dropped += 1,
                Err(TrySendError::Disconnected(_)) => {}
            }
        } else {
            self.tx.send(Ctl::Msg(msg)).ok();
        }
    }

    pub(super) fn warnings(&mut self) -> Vec<String> {
        let mut w: Vec<String> = self.warn_rx.try_iter().collect();
        // Until a viewer answers, a full queue is the viewer's absence, which the logging
        // thread reports itself.
        if self.dropped > 0 && !self.warned_drop && self.connected.load(Ordering::Relaxed) {
            self.warned_drop = true;
            w.push(format!(
                "Rerun: the viewer is not keeping up; {} frames dropped so far (the run goes on)",
                self.dropped
            ));
        }
        w
    }

    /// Close the recording: the warnings not yet taken, and the error when the recording
    /// file could not be written whole.
    pub(super) fn finish(mut self) -> (Vec<String>, Option<String>) {
        let w = self.close();
        (w, self.err_rx.try_iter().next())
    }

    /// Tell the logger to finish and wait for it: without limit for a file (it is written
    /// completely), a few seconds for a viewer. Idempotent.
    fn close(&mut self) -> Vec<String> {
        let Some(thread) = self.thread.take() else {
            return Vec::new();
        };
        let start = Instant::now();
        let mut req = Ctl::Finish;
        if self.lossy {
            // The request itself may wait for room; never longer than the grace period.
            loop {
                match self.tx.try_send(req) {
                    Ok(()) => break,
                    Err(TrySendError::Full(r)) if start.elapsed() < FINISH_WAIT => {
                        req = r;
                        std::thread::sleep(Duration::from_millis(5));
                    }
                    Err(_) => break,
                }
            }
        } else {
            self.tx.send(req).ok();
        }
        let mut w = Vec::new();
        let done = if self.lossy {
            self.done_rx
                .recv_timeout(FINISH_WAIT.saturating_sub(start.elapsed()))
                .is_ok()
        } else {
            self.done_rx.recv().is_ok()
        };
        if done {
            thread.join().ok();
        } else {
            w.push(format!(
                "Rerun: the viewer did not take the rest of the recording within {} s; left behind",
                FINISH_WAIT.as_secs()
            ));
        }
        self.warned_drop = false;
        w.extend(self.warnings());
        w
    }
}

/// A mirror dropped without `finish` (an error ended the run early) still closes its
/// recording, so a file keeps what was logged.
impl Drop for Link {
    fn drop(&mut self) {
        for w in self.close() {
            eprintln!("warning: {w}");
        }
        for e in self.err_rx.try_iter() {
            eprintln!("warning: {e}");
        }
    }
}

/// What the logging thread draws: the scene, the plots' time window, and whether the
/// recording is served from here.
struct Plan {
    info: SceneInfo,
    window: view::Window,
    serving: bool,
}

/// What the logging thread shares with the simulation's side.
struct Flags {
    on: Arc<AtomicBool>,
    connected: Arc<AtomicBool>,
}

/// Where the logging thread's stream goes, and where its warnings go.
struct Out {
    grpc: Option<Arc<GrpcSink>>,
    file: Option<Arc<RrdFile>>,
    target: String,
    warn: std::sync::mpsc::Sender<String>,
}

/// The logging loop: static scene and layout first, then frames and events until told to
/// finish. A network viewer that does not answer, or goes away, ends the logging; so does a
/// recording file that fails (its error is the run's, reported when the mirror closes).
fn run(rec: RecordingStream, out: &Out, plan: Plan, rx: Receiver<Ctl>, flags: &Flags) {
    let (grpc, target, warn) = (&out.grpc, out.target.as_str(), &out.warn);
    let on = &*flags.on;
    use rerun::external::re_grpc_client::write::ClientConnectionState as S;
    let Plan {
        info,
        mut window,
        serving,
    } = plan;
    let started = Instant::now();
    // Simulated time only: no wall-clock column, so the same inputs give the same data.
    rec.set_log_time_enabled(false);
    let mut scene = scene::Scene::new(&info);
    // The static scene (series names and colours, the car's meshes, the road) is pushed out
    // of the batcher at once, ahead of the first frames: the batcher holds small rows until
    // its tick (5 s for a file), so a headless run shorter than that wrote them after every
    // frame, and a viewer opening the file showed raw entity names, default colours and no
    // car until the file had loaded to its end (userpass10 #30). Only the batcher is flushed
    // here (no wait for the sink: a viewer still connecting does not hold the run).
    if let Err(e) = scene
        .log_static(&rec, &info)
        .and_then(|()| layout::send(&rec, window, &info.road))
        .and_then(|()| rec.flush_async().map_err(|e| e.to_string()))
    {
        warn.send(format!("Rerun: {e}; mirror off")).ok();
        on.store(false, Ordering::Relaxed);
        return;
    }
    let mut alive = true;
    let mut connected_once = false;
    let mut pending_since: Option<Instant> = None;
    // A viewer sees batches every 200 ms; a file takes them every 5 s (each chunk carries its
    // schema: small batches would multiply the file's size when a run is paced).
    let every = if grpc.is_some() || serving {
        Duration::from_millis(200)
    } else {
        Duration::from_secs(5)
    };
    let msg_is_idle_or_late = |t0: Instant| t0.elapsed() >= every;
    loop {
        // A quiet queue sends the batch, so a live viewer is at most one wait behind.
        let msg = match rx.recv_timeout(Duration::from_millis(50)) {
            Ok(Ctl::Msg(m)) => Some(m),
            Ok(Ctl::Finish) | Err(RecvTimeoutError::Disconnected) => break,
            Err(RecvTimeoutError::Timeout) => None,
        };
        if let Some(g) = &grpc
            && alive
        {
            match g.status() {
                S::Connected => {
                    connected_once = true;
                    flags.connected.store(true, Ordering::Relaxed);
                }
                S::Connecting { .. } if !connected_once && started.elapsed() > CONNECT_GRACE => {
                    warn.send(format!(
                        "Rerun: no viewer answered at {target} within {} s; mirror off (the run goes on)",
                        CONNECT_GRACE.as_secs()
                    ))
                    .ok();
                    alive = false;
                }
                S::Disconnected(_) => {
                    warn.send(format!(
                        "Rerun: the viewer at {target} went away; mirror off (the run goes on)"
                    ))
                    .ok();
                    alive = false;
                }
                S::Connecting { .. } => {}
            }
        }
        if !alive {
            on.store(false, Ordering::Relaxed);
            continue;
        }
        let r = match msg {
            Some(Msg::Frame(f)) => {
                pending_since.get_or_insert_with(Instant::now);
                let r = scene.log_frame(&rec, &f);
                // A live window that changes as the run ages goes out as a new layout.
                match window.after(f.t_s) {
                    Some(w) => {
                        window = w;
                        r.and_then(|()| layout::send(&rec, w, &info.road))
                    }
                    None => r,
                }
            }
            Some(Msg::Event(t, text)) => scene.log_event(&rec, t, &text),
            None => Ok(()),
        };
        // Batches go out on that clock (or when full): big chunks when the run is fast, a
        // live view when it is paced.
        let r = r.and_then(|()| match pending_since {
            Some(t0) if msg_is_idle_or_late(t0) => {
                pending_since = None;
                scene.flush(&rec)
            }
            _ => Ok(()),
        });
        if let Err(e) = r {
            warn.send(format!("Rerun: {e}; mirror off")).ok();
            alive = false;
            on.store(false, Ordering::Relaxed);
        }
        if let Some(f) = &out.file
            && let Some(e) = f.error()
        {
            // Said now, while the run goes on; the run ends with it as its error.
            warn.send(format!("Rerun: {e}; mirror off")).ok();
            alive = false;
            on.store(false, Ordering::Relaxed);
        }
    }
    if !alive {
        if grpc.is_some() {
            // Dropping a client that lost its viewer waits on its flush; leave it to the OS.
            std::mem::forget(rec);
        }
        return;
    }
    if let Err(e) = scene.finish(&rec) {
        warn.send(format!("Rerun: {e}")).ok();
    }
    match &grpc {
        Some(g) if !matches!(g.status(), S::Connected) => {
            warn.send(format!(
                "Rerun: no viewer answered at {target}; the recording was not delivered (the run's other outputs are complete)"
            ))
            .ok();
            std::mem::forget(rec);
        }
        Some(_) => {
            if let Err(e) = rec.flush_with_timeout(Duration::from_secs(3)) {
                warn.send(format!("Rerun: sending the rest to the viewer: {e}"))
                    .ok();
            }
        }
        None => {
            // A file (or the server's buffer) takes everything. A file's failure is the
            // run's error, reported when it is closed.
            if let Err(e) = rec.flush_with_timeout(Duration::from_secs(600))
                && out.file.is_none()
            {
                warn.send(format!("Rerun: flushing the recording: {e}"))
                    .ok();
            }
        }
    }
}
