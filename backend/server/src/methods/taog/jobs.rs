//! The tactile-glove jobs (a project's glove demonstrations):
//!
//! - `segment-glove`: unsupervised segmentation and labelling (Ward → ACA
//!   per demonstration, then kernel k-means over all segments' DTAK), written
//!   as the `events` tier (values `e0` … `e{k-1}`). Config: `features`
//!   (`force_vectors`, `pose`, `force`; default `force_vectors`), `k` (5),
//!   `n_max` (200 frames of the recording), `rate_hz` (10: frames are
//!   averaged to about this rate), `z_score` (false), `seed`,
//!   `demonstration_ids`.
//! - `learn-taog`: a T-AOG induced from the `events` tier's label strings
//!   (so a teacher's corrections there are learned from), stored as a
//!   `taog` model; then, unless `refine` is false, each demonstration's
//!   labels annealed under it and written as the `events_taog` tier. Config:
//!   `features`, `rate_hz`, `z_score` (as segmentation had them, for the
//!   Gaussians), `seed`, `alpha`, `restarts`, `refine`, `demonstration_ids`.
//!
//! Where a demonstration has a `primitive` tier (the simulator's truth),
//! the result reports frame-wise accuracy with labels matched to
//! primitives one-to-one, as Table I does.

use crate::io::export::project_demonstrations;
use crate::jobs::settings::{self, Settings, range};
use crate::jobs::{JobContext, JobError, JobSuccess};
use crate::methods::taog::studio::{
    EVENTS_TIER, REFINED_TIER, Recording, TRUTH_TIER, read_recording, replace_tier, save_taog,
    tier_labels, window_classes,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use taskstudio_datasets::glove::FeatureSet;
use taskstudio_learn::taog::induce::{InductionConfig, induce};
use taskstudio_learn::taog::infer::AnnealConfig;
use taskstudio_learn::taog::pipeline::{
    EventConfig, event_name, frame_labels, label_strings, matched_accuracy, prepare, refine,
    segment_events,
};
use utoipa::ToSchema;

fn failed(e: impl std::fmt::Display) -> JobError {
    JobError::Failed(e.to_string())
}

const DEFAULT_SEED: u64 = 2018;

/// The job's config; none at all means every default.
fn config<T: Settings>(ctx: &JobContext) -> Result<T, JobError> {
    settings::read(&ctx.job.config).map_err(failed)
}

/// The settings both glove jobs share.
fn check_common(features: Option<&str>, rate_hz: Option<f64>) -> Result<(), String> {
    feature_set(features).map_err(|e| e.to_string())?;
    range("rate_hz", rate_hz, 0.5, 100.0)
}

pub(crate) fn check_segment(config: &serde_json::Value) -> Result<(), String> {
    settings::read::<SegmentConfig>(config).map(drop)
}

pub(crate) fn check_learn(config: &serde_json::Value) -> Result<(), String> {
    settings::read::<LearnConfig>(config).map(drop)
}

fn feature_set(name: Option<&str>) -> Result<FeatureSet, JobError> {
    let name = name.unwrap_or("force_vectors");
    FeatureSet::from_name(name).ok_or_else(|| {
        failed(format!(
            "unknown features {name:?}; known: pose, force, force_vectors"
        ))
    })
}

/// A glove demonstration a job works on.
struct GloveInput {
    id: String,
    name: String,
    recording: Recording,
    window: usize,
}

/// The project's (or the selected) demonstrations that have a glove recording.
async fn glove_inputs(
    ctx: &JobContext,
    only: Option<&[String]>,
    rate_hz: f64,
) -> Result<Vec<GloveInput>, JobError> {
    let project = ctx.job.project_id.as_deref().unwrap_or_default();
    let refs = project_demonstrations(&ctx.store, project, only)
        .await
        .map_err(failed)?;
    let mut out = Vec::new();
    for d in refs {
        ctx.check()?;
        if let Some(recording) = read_recording(&ctx.store, &d.id)
            .await
            .map_err(|e| failed(e.message()))?
        {
            let window = recording.window(rate_hz);
            out.push(GloveInput {
                id: d.id,
                name: d.name,
                recording,
                window,
            });
        }
    }
    if out.is_empty() {
        return Err(failed(
            "no demonstration has a glove_pose stream (import a glove bundle: taskstudio simulate glove)",
        ));
    }
    Ok(out)
}

/// The inputs' features, window-averaged (and z-scored together when asked).
fn sequences(inputs: &[GloveInput], set: FeatureSet, z_score: bool) -> Vec<Vec<Vec<f64>>> {
    let raw: Vec<Vec<Vec<f64>>> = inputs.iter().map(|g| g.recording.features(set)).collect();
    let windows: Vec<usize> = inputs.iter().map(|g| g.window).collect();
    prepare(&raw, &windows, z_score)
}

/// Segments in windows → label spans in ms.
fn spans(input: &GloveInput, segments: &[(usize, usize, usize)]) -> Vec<(i64, i64, String)> {
    segments
        .iter()
        .map(|&(a, b, l)| {
            (
                input.recording.window_start_ms(a, input.window),
                input.recording.window_start_ms(b, input.window),
                event_name(l),
            )
        })
        .collect()
}

/// The `primitive` tier per window of each input (`None` where a
/// demonstration has none), read once so several labellings can be scored.
struct Truth {
    windows: Vec<Option<Vec<usize>>>,
    classes: usize,
}

impl Truth {
    async fn read(
        ctx: &JobContext,
        inputs: &[GloveInput],
        lengths: &[usize],
    ) -> Result<Truth, JobError> {
        let mut names = Vec::new();
        let mut windows = Vec::with_capacity(inputs.len());
        for (input, &n) in inputs.iter().zip(lengths) {
            let tier = tier_labels(&ctx.store, &input.id, TRUTH_TIER).await?;
            windows.push(window_classes(
                &input.recording,
                input.window,
                n,
                &tier,
                &mut names,
            ));
        }
        Ok(Truth {
            windows,
            classes: names.len(),
        })
    }

    /// Frame-wise accuracy of `labels` (per input, per window) with labels
    /// matched to primitives one-to-one; `None` when no input has the tier.
    fn accuracy(&self, labels: &[Vec<usize>], k: usize) -> Option<f64> {
        let (mine, truth): (Vec<Vec<usize>>, Vec<Vec<usize>>) = labels
            .iter()
            .zip(&self.windows)
            .filter_map(|(l, t)| Some((l.clone(), t.clone()?)))
            .unzip();
        (!truth.is_empty()).then(|| matched_accuracy(&mine, &truth, k, self.classes))
    }
}

/// Runs `work` on a blocking thread, relaying its `(done, total)` reports
/// as progress between `from` and `to`.
async fn blocking_with_progress<T: Send + 'static>(
    ctx: &JobContext,
    (from, to): (f64, f64),
    what: &'static str,
    work: impl FnOnce(&mut dyn FnMut(usize, usize) -> bool) -> T + Send + 'static,
) -> Result<T, JobError> {
    let (tx, mut rx) = tokio::sync::mpsc::unbounded_channel();
    let cancelled = ctx.clone();
    let handle = tokio::task::spawn_blocking(move || {
        work(&mut |done, total| {
            let _ = tx.send((done, total));
            !cancelled.should_stop()
        })
    });
    while let Some((done, total)) = rx.recv().await {
        ctx.progress(
            from + (to - from) * done as f64 / total.max(1) as f64,
            &format!("{what}: {done} of {total}"),
        )
        .await;
    }
    let out = handle
        .await
        .map_err(|e| failed(format!("{what} crashed: {e}")))?;
    ctx.check()?;
    Ok(out)
}

/// The settings of `segment-glove`.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct SegmentConfig {
    /// The features segmented (default `force_vectors`).
    #[schema(pattern = "^(pose|force|force_vectors)$")]
    features: Option<String>,
    /// How many kinds of event (default 5).
    #[schema(minimum = 2, maximum = 12)]
    k: Option<usize>,
    /// The longest segment, in frames (default 200).
    #[schema(minimum = 2, maximum = 1000)]
    n_max: Option<usize>,
    /// The frame rate the streams are resampled to (default 10 Hz).
    #[schema(minimum = 0.5, maximum = 100)]
    rate_hz: Option<f64>,
    /// Standardise each feature first (default false).
    z_score: Option<bool>,
    /// The random seed (default 2018).
    seed: Option<u64>,
    /// Only these demonstrations (default: all of the project's).
    #[schema(max_items = 10000)]
    demonstration_ids: Option<Vec<String>>,
}

impl Settings for SegmentConfig {
    fn check(&self) -> Result<(), String> {
        check_common(self.features.as_deref(), self.rate_hz)?;
        range("k", self.k, 2, 12)?;
        range("n_max", self.n_max, 2, 1000)?;
        settings::selection(&self.demonstration_ids)
    }
}

pub async fn segment_glove(ctx: &JobContext) -> Result<JobSuccess, JobError> {
    let c: SegmentConfig = config(ctx)?;
    let set = feature_set(c.features.as_deref())?;
    let rate_hz = c.rate_hz.unwrap_or(10.0);
    let config = EventConfig {
        k: c.k.unwrap_or(5),
        n_max: c.n_max.unwrap_or(200),
        interrupt: ctx.interrupt(),
        ..EventConfig::default()
    };
    let seed = c.seed.unwrap_or(DEFAULT_SEED);
    ctx.progress(0.0, "reading the glove streams").await;
    let inputs = glove_inputs(ctx, c.demonstration_ids.as_deref(), rate_hz).await?;
    let data = sequences(&inputs, set, c.z_score.unwrap_or(false));
    let lengths: Vec<usize> = data.iter().map(Vec::len).collect();
    let k = config.k;
    let windows: Vec<usize> = inputs.iter().map(|g| g.window).collect();
    let events = blocking_with_progress(ctx, (0.05, 0.9), "aligned cluster analysis", move |p| {
        segment_events(
            &data,
            &windows,
            &config,
            &mut ChaCha8Rng::seed_from_u64(seed),
            p,
        )
    })
    .await?
    .ok_or(JobError::Cancelled)?;
    ctx.progress(0.9, "writing the events tier").await;
    let actor = format!("job:{}", ctx.job.id);
    for (input, segs) in inputs.iter().zip(&events.segments) {
        replace_tier(
            &ctx.store,
            &actor,
            &input.id,
            EVENTS_TIER,
            "aca",
            &spans(input, segs),
        )
        .await?;
    }
    let accuracy = Truth::read(ctx, &inputs, &lengths)
        .await?
        .accuracy(&frame_labels(&events.segments, &lengths), k);
    let segments: usize = events.segments.iter().map(Vec::len).sum();
    JobSuccess::new(
        format!(
            "{segments} segments in {} demonstrations{}",
            inputs.len(),
            accuracy.map_or(String::new(), |a| format!(
                "; {:.1} % of frames agree with the primitive tier",
                100.0 * a
            ))
        ),
        &SegmentResult {
            demonstrations: inputs.len(),
            segments,
            features: set.name().into(),
            k,
            sigma: events.sigma,
            accuracy,
            demonstration_names: inputs.iter().map(|g| g.name.clone()).collect(),
        },
        None,
    )
}

/// What `segment-glove` wrote (the `events` tier).
#[derive(Debug, Serialize, ToSchema)]
pub(crate) struct SegmentResult {
    demonstrations: usize,
    segments: usize,
    features: String,
    k: usize,
    /// The kernel bandwidth the segmentation used.
    sigma: f64,
    /// The share of frames that agree with the `primitive` tier, where there is one.
    #[schema(required)]
    accuracy: Option<f64>,
    demonstration_names: Vec<String>,
}

/// What `learn-taog` stored; the annealing's figures when it ran (`refine`).
#[derive(Debug, Serialize, ToSchema)]
pub(crate) struct LearnTaogResult {
    model_id: String,
    fragments: usize,
    rules: usize,
    /// The event strings it was induced from.
    strings: usize,
    /// Segments the annealing relabelled.
    #[serde(skip_serializing_if = "Option::is_none")]
    relabelled: Option<usize>,
    /// Segments after annealing.
    #[serde(skip_serializing_if = "Option::is_none")]
    segments: Option<usize>,
    /// Agreement with the `primitive` tier before and after (where there is one).
    #[serde(skip_serializing_if = "Option::is_none")]
    accuracy_before: Option<Option<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    accuracy_after: Option<Option<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    single_moves_without_parse: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    single_moves: Option<usize>,
}

/// The settings of `learn-taog`.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(as = LearnTaogConfig)]
pub(crate) struct LearnConfig {
    /// The features of the event tier (default `force_vectors`).
    #[schema(pattern = "^(pose|force|force_vectors)$")]
    features: Option<String>,
    /// The frame rate the streams are resampled to (default 10 Hz).
    #[schema(minimum = 0.5, maximum = 100)]
    rate_hz: Option<f64>,
    /// Standardise each feature first (default false).
    z_score: Option<bool>,
    /// The random seed (default 2018).
    seed: Option<u64>,
    /// The induction's prior weight α (default 0.5).
    #[schema(minimum = 0.001, maximum = 100)]
    alpha: Option<f64>,
    /// Induction restarts (default 1).
    #[schema(minimum = 1, maximum = 50)]
    restarts: Option<usize>,
    /// Anneal the event labels under the grammar (default true).
    refine: Option<bool>,
    /// Only these demonstrations (default: all of the project's).
    #[schema(max_items = 10000)]
    demonstration_ids: Option<Vec<String>>,
}

impl Settings for LearnConfig {
    fn check(&self) -> Result<(), String> {
        check_common(self.features.as_deref(), self.rate_hz)?;
        range("alpha", self.alpha, 1e-3, 100.0)?;
        range("restarts", self.restarts, 1, 50)?;
        settings::selection(&self.demonstration_ids)
    }
}

/// A demonstration's `events` labels as segments in windows (start, end,
/// label index), skipping labels that are not `e<n>` with n < k.
fn window_segments(
    input: &GloveInput,
    labels: &[taskstudio_storage::Label],
    windows: usize,
) -> Vec<(usize, usize, usize)> {
    let to_window = |ms: i64| {
        (0..windows)
            .find(|&w| input.recording.window_start_ms(w, input.window) >= ms)
            .unwrap_or(windows)
    };
    labels
        .iter()
        .filter_map(|l| {
            let index: usize = l.value.strip_prefix('e')?.parse().ok()?;
            let (a, b) = (to_window(l.start), to_window(l.end));
            (b > a).then_some((a, b, index))
        })
        .collect()
}

pub async fn learn_taog(ctx: &JobContext) -> Result<JobSuccess, JobError> {
    let c: LearnConfig = config(ctx)?;
    let set = feature_set(c.features.as_deref())?;
    let rate_hz = c.rate_hz.unwrap_or(10.0);
    let seed = c.seed.unwrap_or(DEFAULT_SEED);
    let induction = InductionConfig {
        alpha: c.alpha.unwrap_or(InductionConfig::default().alpha),
        restarts: c.restarts.unwrap_or(1),
        interrupt: ctx.interrupt(),
        ..InductionConfig::default()
    };
    ctx.progress(0.0, "reading the events tier").await;
    let inputs = glove_inputs(ctx, c.demonstration_ids.as_deref(), rate_hz).await?;
    let data = sequences(&inputs, set, c.z_score.unwrap_or(false));
    // Only the demonstrations the events tier covers take part.
    let (mut used, mut frames, mut segments) = (Vec::new(), Vec::new(), Vec::new());
    for (input, f) in inputs.into_iter().zip(data) {
        let labels = tier_labels(&ctx.store, &input.id, EVENTS_TIER).await?;
        let segs = window_segments(&input, &labels, f.len());
        if !segs.is_empty() {
            used.push(input);
            frames.push(f);
            segments.push(segs);
        }
    }
    if used.is_empty() {
        return Err(failed(
            "no demonstration has an events tier to learn from: run segment-glove first",
        ));
    }
    let k = segments
        .iter()
        .flatten()
        .map(|s| s.2 + 1)
        .max()
        .unwrap_or(1);
    let strings = label_strings(&segments);
    ctx.progress(
        0.1,
        &format!("inducing a grammar from {} label strings", strings.len()),
    )
    .await;
    let corpus = strings.clone();
    let (alpha, restarts) = (induction.alpha, induction.restarts);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (induced, mut rng) = tokio::task::spawn_blocking(move || {
        let induced = induce(&corpus, &induction, &mut rng);
        (induced, rng)
    })
    .await
    .map_err(|e| failed(format!("induction crashed: {e}")))?;
    ctx.check()?;
    let grammar = induced.to_scfg();
    let actor = format!("job:{}", ctx.job.id);
    let project = ctx.job.project_id.clone().unwrap_or_default();
    let model = save_taog(
        &ctx.store,
        &actor,
        &project,
        &grammar,
        &strings,
        serde_json::json!({
            "features": set.name(), "rate_hz": rate_hz, "seed": seed,
            "alpha": alpha, "restarts": restarts, "source": "induced",
        }),
        serde_json::json!({
            "demonstration_ids": used.iter().map(|g| g.id.clone()).collect::<Vec<_>>(),
            "tier": EVENTS_TIER,
            "fragments": induced.fragments.len(),
            "gain": induced.gain,
        }),
    )
    .await
    .map_err(|e| failed(e.message()))?;
    let mut result = LearnTaogResult {
        model_id: model.id.clone(),
        fragments: induced.fragments.len(),
        rules: grammar.rules.len(),
        strings: strings.len(),
        relabelled: None,
        segments: None,
        accuracy_before: None,
        accuracy_after: None,
        single_moves_without_parse: None,
        single_moves: None,
    };
    if c.refine != Some(false) {
        ctx.progress(0.4, "annealing the labels under the grammar")
            .await;
        let lengths: Vec<usize> = frames.iter().map(Vec::len).collect();
        let truth = Truth::read(ctx, &used, &lengths).await?;
        let before = truth.accuracy(&frame_labels(&segments, &lengths), k);
        let g = grammar.clone();
        let anneal = AnnealConfig {
            interrupt: ctx.interrupt(),
            ..AnnealConfig::default()
        };
        let refined = tokio::task::spawn_blocking(move || {
            refine(&frames, &segments, k, &g, &anneal, &mut rng)
        })
        .await
        .map_err(|e| failed(format!("annealing crashed: {e}")))?
        .map_err(failed)?;
        ctx.check()?;
        ctx.progress(0.9, "writing the events_taog tier").await;
        for (input, segs) in used.iter().zip(&refined.segments) {
            replace_tier(
                &ctx.store,
                &actor,
                &input.id,
                REFINED_TIER,
                "taog",
                &spans(input, segs),
            )
            .await?;
        }
        let after = truth.accuracy(&frame_labels(&refined.segments, &lengths), k);
        result.relabelled = Some(refined.changed);
        result.segments = Some(refined.segments.iter().map(Vec::len).sum());
        result.accuracy_before = Some(before);
        result.accuracy_after = Some(after);
        result.single_moves_without_parse = Some(refined.single_moves.0);
        result.single_moves = Some(refined.single_moves.1);
    }
    JobSuccess::new(
        format!(
            "a T-AOG of {} rules from {} demonstrations{}",
            grammar.rules.len(),
            strings.len(),
            result.relabelled.map_or(String::new(), |n| format!(
                "; annealing relabelled {n} segments"
            ))
        ),
        &result,
        Some(model.id),
    )
}
