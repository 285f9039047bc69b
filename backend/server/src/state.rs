//! The state every handler shares.

use crate::jobs::{JobRunner, RunnerConfig};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;
use taskstudio_storage::Store;

/// What the server was started with.
#[derive(Debug, Clone)]
pub struct ServerConfig {
    /// Largest media upload accepted, in bytes (413 past it).
    pub max_upload_bytes: u64,
    /// Largest JSON or stream body, in bytes.
    pub max_body_bytes: usize,
    /// Time limit for every request except media transfers.
    pub request_timeout: Duration,
    /// The built UI (web/dist); `None` or missing serves a hint instead.
    pub web_dir: Option<PathBuf>,
    /// The Rerun web viewer (0.36.3) served under `/rerun/`; `make
    /// rerun-viewer` unpacks it. `None` or missing: `/rerun/` answers 404.
    pub rerun_viewer_dir: Option<PathBuf>,
    /// The URL people reach the studio by when it is not localhost (e.g.
    /// behind a reverse proxy); its host is accepted in `Host` and `Origin`.
    pub public_url: Option<String>,
    /// The address the server listens on (set by `serve`), for the Host check.
    pub bound_addr: Option<std::net::SocketAddr>,
    /// How long a client may take to send a request's headers, counted from
    /// the connection's start or the previous response's end: idle and slow
    /// connections are closed after it.
    pub header_read_timeout: Duration,
    /// Connections served at once; more wait in the listen backlog.
    pub max_connections: usize,
    /// meshcat's viewer (from PyPI's meshcat 0.3.2) served under `/meshcat/`;
    /// `make meshcat-viewer` unpacks it. `None` or missing: 404 there.
    pub meshcat_viewer_dir: Option<PathBuf>,
    /// The ZeroMQ endpoint meshcat clients connect to, when `serve` bound one.
    pub meshcat_zmq: Option<String>,
    /// The project meshcat clients always draw into (else the one viewed last).
    pub meshcat_project: Option<String>,
}

impl Default for ServerConfig {
    fn default() -> Self {
        ServerConfig {
            max_upload_bytes: 2 << 30,
            max_body_bytes: 64 << 20,
            request_timeout: Duration::from_secs(30),
            web_dir: None,
            rerun_viewer_dir: None,
            public_url: None,
            bound_addr: None,
            header_read_timeout: Duration::from_secs(30),
            max_connections: 1024,
            meshcat_viewer_dir: None,
            meshcat_zmq: None,
            meshcat_project: None,
        }
    }
}

#[derive(Debug, Clone)]
pub struct AppState {
    pub store: Store,
    pub config: Arc<ServerConfig>,
    pub jobs: JobRunner,
    pub login_throttle: Arc<crate::auth::throttle::LoginThrottle>,
    /// Set once the studio has seen a user, and never cleared while it runs:
    /// removing the last user must not turn a networked studio open.
    pub accounts_seen: Arc<std::sync::atomic::AtomicBool>,
    /// Every project's live 3D scene (meshcat's protocol).
    pub meshcat: Arc<crate::meshcat::MeshcatHub>,
}

impl AppState {
    /// The state of a server over `store`; the job workers start with
    /// [`JobRunner::start`].
    pub fn new(store: Store, config: ServerConfig, runner: RunnerConfig) -> AppState {
        AppState {
            meshcat: Arc::new(crate::meshcat::MeshcatHub::new(
                config.meshcat_project.clone(),
            )),
            jobs: JobRunner::new(store.clone(), runner),
            store,
            config: Arc::new(config),
            login_throttle: Arc::default(),
            accounts_seen: Arc::default(),
        }
    }
}
