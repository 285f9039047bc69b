//! `learn-aog`: an And-Or graph learned from a project's demonstrations (or a
//! selection of them), stored as the project's next immutable `aog` model.

use crate::jobs::settings::{self, Settings, range};
use crate::jobs::{JobContext, JobError, JobSuccess};
use crate::methods::aog::learning::{LearnInput, learn_aog, store_aog_model};
use serde::{Deserialize, Serialize};
use taskstudio_learn::aog::{AogConfig, InductionConfig, SimilarityConfig, SimilarityKind};
use utoipa::ToSchema;

/// The settings of `learn-aog` and `cross-validate`; every field has the
/// learner's default.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(default, deny_unknown_fields)]
#[schema(as = LearnAogConfig)]
pub(crate) struct LearnConfig {
    /// λ of h(A): 0.5 "tight", 0 "loose".
    #[schema(minimum = 0, maximum = 1)]
    lambda: f64,
    /// Stop when no candidate's h(A) reaches this.
    #[schema(minimum = 0, maximum = 1)]
    threshold: f64,
    /// The fewest instances a new node needs.
    #[schema(minimum = 1, maximum = 1000)]
    min_support: usize,
    /// Candidates kept per step (1: greedy).
    #[schema(minimum = 1, maximum = 16)]
    beam: usize,
    /// States more similar than this share a cluster.
    #[schema(minimum = 0, maximum = 1)]
    cluster_threshold: f64,
    /// Distance similarity's bandwidth (z units).
    #[schema(minimum = 0.001, maximum = 1000)]
    bandwidth: f64,
    /// Learn the "same status?" model from this project's `status` labels
    /// (the paper's separate set) instead of using a plain distance.
    similarity_project_id: Option<String>,
    /// Only these demonstrations (default: all of the project's).
    demonstration_ids: Option<Vec<String>>,
    /// The model this one refines (e.g. after corrections).
    parent_model_id: Option<String>,
    /// cross-validate only: how many folds.
    #[schema(minimum = 2, maximum = 20)]
    folds: usize,
    /// cross-validate only: hypotheses per observation when parsing.
    #[schema(minimum = 1, maximum = 50)]
    k: usize,
}

impl Default for LearnConfig {
    fn default() -> Self {
        let a = AogConfig::default();
        LearnConfig {
            lambda: a.induction.lambda,
            threshold: a.induction.threshold,
            min_support: a.induction.min_support,
            beam: a.induction.beam_width,
            cluster_threshold: a.cluster_threshold,
            bandwidth: SimilarityConfig::default().bandwidth,
            similarity_project_id: None,
            demonstration_ids: None,
            parent_model_id: None,
            folds: 5,
            k: taskstudio_learn::parse::ParseConfig::default().k,
        }
    }
}

/// The documented ranges (h(A) lies in 0..=1, so does its threshold).
impl Settings for LearnConfig {
    fn check(&self) -> Result<(), String> {
        range("lambda", Some(self.lambda), 0.0, 1.0)?;
        range("threshold", Some(self.threshold), 0.0, 1.0)?;
        range("min_support", Some(self.min_support), 1, 1_000)?;
        range("beam", Some(self.beam), 1, 16)?;
        range("cluster_threshold", Some(self.cluster_threshold), 0.0, 1.0)?;
        range("bandwidth", Some(self.bandwidth), 1e-3, 1e3)?;
        range("folds", Some(self.folds), 2, 20)?;
        range("k", Some(self.k), 1, 50)?;
        settings::selection(&self.demonstration_ids)
    }
}

pub(crate) fn check(config: &serde_json::Value) -> Result<(), String> {
    settings::read::<LearnConfig>(config).map(drop)
}

fn read_config(ctx: &JobContext) -> Result<LearnConfig, JobError> {
    settings::read(&ctx.job.config).map_err(JobError::Failed)
}

/// The similarity and learner settings of a config; the learner stops when the job should.
fn settings(
    c: &LearnConfig,
    learned_similarity: bool,
    ctx: &JobContext,
) -> (SimilarityConfig, AogConfig) {
    let similarity = SimilarityConfig {
        kind: if learned_similarity {
            SimilarityKind::Learned
        } else {
            SimilarityKind::Distance
        },
        bandwidth: c.bandwidth,
        ..SimilarityConfig::default()
    };
    let config = AogConfig {
        cluster_threshold: c.cluster_threshold,
        induction: InductionConfig {
            lambda: c.lambda,
            threshold: c.threshold,
            min_support: c.min_support,
            beam_width: c.beam,
            interrupt: ctx.interrupt(),
            ..InductionConfig::default()
        },
    };
    (similarity, config)
}

pub async fn learn(ctx: &JobContext) -> Result<JobSuccess, JobError> {
    let c = read_config(ctx)?;
    let project = ctx
        .job
        .project_id
        .clone()
        .ok_or_else(|| JobError::Failed("a learn-aog job needs a project_id".into()))?;
    ctx.progress(0.05, "reading the demonstrations").await;
    let mut training = LearnInput::from_project(&ctx.store, &project).await?;
    if let Some(ids) = &c.demonstration_ids {
        training.retain(|id| ids.iter().any(|x| x == id));
        if training.demonstrations.is_empty() {
            return Err(JobError::Failed(
                "none of demonstration_ids is a usable demonstration of the project".into(),
            ));
        }
    }
    let similarity_set = match &c.similarity_project_id {
        Some(p) => Some(LearnInput::from_project(&ctx.store, p).await?),
        None => None,
    };
    ctx.check()?;
    let (similarity, config) = settings(&c, similarity_set.is_some(), ctx);
    ctx.progress(0.2, "clustering states and inducing the graph")
        .await;
    let (training, g) = tokio::task::spawn_blocking(move || {
        let g = learn_aog(&training, similarity_set.as_ref(), &similarity, &config);
        (training, g.map(|g| (g, similarity, config)))
    })
    .await
    .map_err(|e| JobError::Failed(format!("learning crashed: {e}")))?;
    let (g, similarity, config) = g?;
    ctx.check()?;
    ctx.progress(0.9, "storing the model").await;
    let summary = g.describe();
    let stored = store_aog_model(
        &ctx.store,
        &format!("job:{}", ctx.job.id),
        &project,
        &training,
        serde_json::json!({"similarity": similarity, "aog": config}),
        &g,
        c.parent_model_id,
    )
    .await?;
    JobSuccess::new(
        format!("learned aog v{}: {summary}", stored.version),
        &LearnAogResult {
            model_id: stored.id.clone(),
            version: stored.version,
            summary,
        },
        Some(stored.id),
    )
}

/// What `learn-aog` stored.
#[derive(Debug, Serialize, ToSchema)]
pub(crate) struct LearnAogResult {
    model_id: String,
    version: i64,
    /// The graph in a line: states, nodes, labelled non-terminals.
    summary: String,
}

/// Precision, recall and F of the complex actions.
#[derive(Debug, Serialize, ToSchema)]
pub(crate) struct ComplexScores {
    p: f64,
    r: f64,
    f: f64,
}

/// One fold of `cross-validate`.
#[derive(Debug, Serialize, ToSchema)]
pub(crate) struct Fold {
    /// 1-based.
    fold: usize,
    /// The demonstrations parsed (the rest trained).
    test: Vec<String>,
    /// The learned graph's states.
    states: usize,
    /// The normalised edit distance of the primitive labels.
    primitive_med: f64,
    complex: ComplexScores,
    /// How many of `test` parsed whole.
    full_parses: usize,
}

/// What `cross-validate` measured.
#[derive(Debug, Serialize, ToSchema)]
pub(crate) struct CrossValidation {
    folds: Vec<Fold>,
    primitive_med: f64,
    complex: ComplexScores,
    /// The share of demonstrations that parsed whole.
    full_parse_fraction: f64,
}

/// `cross-validate`: the project's demonstrations in `folds` folds; each
/// fold's AoG is learned from the others and parses the fold's
/// demonstrations. Their aligned utterances and `action` labels are the
/// truth: frames over one change are primitive actions, over more complex ones.
pub async fn cross_validate(ctx: &JobContext) -> Result<JobSuccess, JobError> {
    use taskstudio_learn::aog::evaluate::{Prf, complex_labels, normalised_med, primitive_labels};
    use taskstudio_learn::parse::{Lattice, ParseConfig, parse};
    let c = read_config(ctx)?;
    let project = ctx.job.project_id.clone().unwrap_or_default();
    ctx.progress(0.02, "reading the demonstrations").await;
    let mut data = LearnInput::from_project(&ctx.store, &project).await?;
    if let Some(ids) = &c.demonstration_ids {
        data.retain(|id| ids.iter().any(|x| x == id));
    }
    let n = data.demonstrations.len();
    let folds = c.folds.clamp(2, n.max(2));
    if n < 2 {
        return Err(JobError::Failed(
            "cross-validation needs at least two demonstrations with a `states` stream".into(),
        ));
    }
    let similarity_set = match &c.similarity_project_id {
        Some(p) => Some(LearnInput::from_project(&ctx.store, p).await?),
        None => None,
    };
    let (similarity, config) = settings(&c, similarity_set.is_some(), ctx);
    let mut rows = Vec::new();
    let (mut med_sum, mut med_n, mut total, mut full) = (0.0, 0usize, Prf::default(), 0usize);
    for fold in 0..folds {
        ctx.check()?;
        ctx.progress(
            0.05 + 0.9 * fold as f64 / folds as f64,
            &format!("fold {} of {folds}", fold + 1),
        )
        .await;
        let in_test = |i: usize| i % folds == fold;
        let mut train = data.clone();
        let test: Vec<usize> = (0..n).filter(|&i| in_test(i)).collect();
        let test_ids: Vec<String> = test.iter().map(|&i| data.provenance[i].0.clone()).collect();
        train.retain(|id| !test_ids.iter().any(|t| t == id));
        let held: Vec<taskstudio_learn::aog::Demonstration> = test
            .iter()
            .map(|&i| data.demonstrations[i].clone())
            .collect();
        let (sim, cfg, set, k) = (
            similarity.clone(),
            config.clone(),
            similarity_set.clone(),
            c.k,
        );
        let fold_result = tokio::task::spawn_blocking(move || -> anyhow::Result<_> {
            let g = learn_aog(&train, set.as_ref(), &sim, &cfg)?;
            let pc = ParseConfig {
                k,
                ..ParseConfig::default()
            };
            let mut prf = Prf::default();
            let (mut med, mut full) = (0.0, 0usize);
            for d in &held {
                let lattice = Lattice::from_states(&g.states, &d.states, pc.k, pc.temperature);
                let p = parse(&g, &lattice, &pc);
                let mut prim: Vec<_> = d
                    .utterances
                    .iter()
                    .filter(|u| u.span.1 == u.span.0 + 1)
                    .collect();
                prim.sort_by_key(|u| u.span);
                let truth_prim: Vec<_> = prim.iter().map(|u| u.frame.clone()).collect();
                let truth_complex: Vec<_> = d
                    .utterances
                    .iter()
                    .filter(|u| u.span.1 >= u.span.0 + 2)
                    .map(|u| (u.frame.clone(), u.span))
                    .collect();
                med += normalised_med(&truth_prim, &primitive_labels(&g, &p));
                prf.add(&truth_complex, &complex_labels(&g, &p));
                full += usize::from(!p.partial);
            }
            Ok((prf, med, full, g.states.len()))
        })
        .await
        .map_err(|e| JobError::Failed(format!("learning crashed: {e}")))??;
        let (prf, med, f, states) = fold_result;
        rows.push(Fold {
            fold: fold + 1,
            test: test_ids,
            states,
            primitive_med: med / test.len().max(1) as f64,
            complex: ComplexScores {
                p: prf.precision(),
                r: prf.recall(),
                f: prf.f(),
            },
            full_parses: f,
        });
        med_sum += med;
        med_n += test.len();
        total.true_positives += prf.true_positives;
        total.false_positives += prf.false_positives;
        total.false_negatives += prf.false_negatives;
        full += f;
    }
    let med = med_sum / med_n.max(1) as f64;
    JobSuccess::new(
        format!(
            "{folds} folds: primitive MED {med:.3}, complex F {:.3}, {full} of {n} parsed whole",
            total.f()
        ),
        &CrossValidation {
            folds: rows,
            primitive_med: med,
            complex: ComplexScores {
                p: total.precision(),
                r: total.recall(),
                f: total.f(),
            },
            full_parse_fraction: full as f64 / n as f64,
        },
        None,
    )
}
