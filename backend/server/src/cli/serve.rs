//! `taskstudio serve`: the studio, API and UI, until a signal stops it.

use super::*;

#[derive(Debug, Args)]
pub(super) struct ServeArgs {
    /// Address to listen on.
    #[arg(long, env = "TASKSTUDIO_ADDR", default_value = "127.0.0.1:8080")]
    addr: String,
    /// The built web UI.
    #[arg(long, env = "TASKSTUDIO_WEB_DIR", default_value = "web/dist")]
    web_dir: PathBuf,
    /// The Rerun web viewer, served under /rerun/ (`make rerun-viewer` unpacks it).
    #[arg(
        long,
        env = "TASKSTUDIO_RERUN_VIEWER_DIR",
        default_value = "build/rerun-viewer"
    )]
    rerun_viewer_dir: PathBuf,
    /// meshcat's viewer, served under /meshcat/ (`make meshcat-viewer` unpacks it).
    #[arg(
        long,
        env = "TASKSTUDIO_MESHCAT_VIEWER_DIR",
        default_value = "build/meshcat-viewer"
    )]
    meshcat_viewer_dir: PathBuf,
    /// A ZeroMQ endpoint for meshcat clients (meshcat-python's
    /// `Visualizer(zmq_url=…)`, Drake, Pinocchio), e.g. tcp://127.0.0.1:6000.
    #[arg(long, env = "TASKSTUDIO_MESHCAT_ZMQ")]
    meshcat_zmq: Option<String>,
    /// The project meshcat clients draw into (default: the one whose robot
    /// page a teacher opened last).
    #[arg(long, env = "TASKSTUDIO_MESHCAT_PROJECT")]
    meshcat_project: Option<String>,
    /// Largest media upload, in bytes.
    #[arg(long, env = "TASKSTUDIO_MAX_UPLOAD_BYTES", default_value_t = 2 << 30)]
    max_upload_bytes: u64,
    /// Time limit for API requests other than media transfers, in seconds.
    #[arg(long, env = "TASKSTUDIO_REQUEST_TIMEOUT_S", default_value_t = 30)]
    request_timeout_s: u64,
    /// The URL people use to reach the studio when it is not localhost
    /// (e.g. https://studio.lab.example behind a reverse proxy); requests
    /// naming another host are refused.
    #[arg(long, env = "TASKSTUDIO_PUBLIC_URL")]
    public_url: Option<String>,
    /// Do not load the sample project on first start.
    #[arg(long, env = "TASKSTUDIO_NO_SAMPLE")]
    no_sample: bool,
    /// Jobs that run at once.
    #[arg(long, env = "TASKSTUDIO_JOB_WORKERS", default_value_t = 2)]
    job_workers: usize,
    /// A job that runs longer than this, in seconds, is stopped and fails.
    #[arg(long, env = "TASKSTUDIO_JOB_MAX_SECONDS", default_value_t = 3600.0)]
    job_max_seconds: f64,
    /// A job is stopped and fails once the server's resident memory passes
    /// this many MiB while it runs.
    #[arg(long, env = "TASKSTUDIO_JOB_MAX_MEMORY_MIB", default_value_t = 4096)]
    job_max_memory_mib: u64,
    /// A Python with PocketSphinx 5.1.1, for speech recognition jobs
    /// (`make run` creates one; without it recognition jobs fail and say so).
    #[arg(long, env = "TASKSTUDIO_SPEECH_PYTHON")]
    speech_python: Option<PathBuf>,
    #[command(flatten)]
    store: StoreArgs,
}

pub(super) async fn run(args: ServeArgs) -> anyhow::Result<()> {
    let ServeArgs {
        addr,
        web_dir,
        rerun_viewer_dir,
        meshcat_viewer_dir,
        meshcat_zmq,
        meshcat_project,
        max_upload_bytes,
        request_timeout_s,
        public_url,
        no_sample,
        job_workers,
        job_max_seconds,
        job_max_memory_mib,
        speech_python,
        store,
    } = args;
    let db = open(&store).await?;
    refuse_open_network(&addr, db.has_users().await?).await?;
    let (scratch, left) = crate::io::housekeeping::prepare_scratch(&store.data_dir)
        .context("preparing the scratch folder")?;
    if left > 0 {
        tracing::info!("removed {left} scratch folder(s) a previous run left");
    }
    crate::io::housekeeping::sweep(&db, &scratch).await?;
    crate::io::housekeeping::spawn(db.clone(), scratch);
    if !no_sample {
        sample::load_if_first_start(&db)
            .await
            .context("loading the sample project")?;
    }
    // Media stored by an older version has no probe yet.
    let probing = db.clone();
    tokio::spawn(async move { crate::io::media_probe::probe_unprobed(&probing).await });
    if !web_dir.join("index.html").is_file() {
        tracing::warn!("no UI at {} (build it with `make web`)", web_dir.display());
    }
    let listener = tokio::net::TcpListener::bind(&addr)
        .await
        .with_context(|| format!("cannot listen on {addr}"))?;
    let bound = listener.local_addr()?;
    let config = ServerConfig {
        max_upload_bytes,
        request_timeout: Duration::from_secs(request_timeout_s),
        web_dir: Some(web_dir),
        rerun_viewer_dir: Some(rerun_viewer_dir),
        meshcat_viewer_dir: Some(meshcat_viewer_dir),
        meshcat_zmq: meshcat_zmq.clone(),
        meshcat_project,
        public_url,
        bound_addr: Some(bound),
        ..ServerConfig::default()
    };
    tracing::info!("taskstudio listening on http://{}", listener.local_addr()?);
    let runner = crate::jobs::RunnerConfig {
        workers: job_workers,
        speech_python,
        budget: crate::jobs::JobBudget {
            max_seconds: job_max_seconds,
            max_memory_bytes: job_max_memory_mib << 20,
        },
    };
    let state = AppState::new(db.clone(), config, runner);
    state.jobs.start().await?;
    if let Some(endpoint) = &meshcat_zmq {
        // The address a meshcat client is told: the public one, or this machine's.
        let base = match &state.config.public_url {
            Some(url) => url.trim_end_matches('/').to_string(),
            None if bound.ip().is_unspecified() => format!("http://localhost:{}", bound.port()),
            None => format!("http://{bound}"),
        };
        crate::meshcat::zmq::bind(endpoint, state.meshcat.clone(), base).await?;
    }
    app::serve(listener, state).await?;
    db.close().await;
    Ok(())
}
