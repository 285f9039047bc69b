//! The job queue on a real SQLite file: order, atomic claims, progress,
//! endings, cancellation, and re-queueing after a crash.

use serde_json::json;
mod common;

use taskstudio_storage::*;

#[tokio::test]
async fn jobs_move_through_their_life_in_order() {
    let (dir, store, p, d) = common::store_with_demonstration("ana").await;

    let first = store
        .create_job(NewJob {
            kind: "detect-speech".into(),
            demonstration_id: Some(d.id.clone()),
            config: json!({"margin_db": 10}),
            ..NewJob::default()
        })
        .await
        .unwrap();
    assert_eq!(first.status, JobStatus::Queued);
    assert_eq!(
        first.project_id.as_deref(),
        Some(p.id.as_str()),
        "filled in from the demonstration"
    );
    let second = store
        .create_job(NewJob {
            kind: "learn-aog".into(),
            project_id: Some(p.id.clone()),
            ..NewJob::default()
        })
        .await
        .unwrap();
    let third = store
        .create_job(NewJob {
            kind: "learn-aog".into(),
            project_id: Some(p.id.clone()),
            ..NewJob::default()
        })
        .await
        .unwrap();
    assert!(matches!(
        store
            .create_job(NewJob {
                kind: "x".into(),
                project_id: Some("nope".into()),
                ..NewJob::default()
            })
            .await,
        Err(StorageError::NotFound { .. })
    ));
    assert!(
        store.create_job(NewJob::default()).await.is_err(),
        "a kind is needed"
    );

    // Oldest first; a claimed job is not claimed again.
    let claimed = store.claim_next_job().await.unwrap().unwrap();
    assert_eq!(
        (claimed.id.as_str(), claimed.status),
        (first.id.as_str(), JobStatus::Running)
    );
    assert!(claimed.started_at.is_some());
    store
        .set_job_progress(&claimed.id, 1.7, "halfway")
        .await
        .unwrap();
    let j = store.job(&claimed.id).await.unwrap();
    assert_eq!(
        (j.progress, j.message.as_str()),
        (1.0, "halfway"),
        "clamped"
    );
    let done = store
        .finish_job(
            &claimed.id,
            JobOutcome::Succeeded {
                result: json!({"regions": 3}),
                model_id: None,
                message: "3 regions".into(),
            },
        )
        .await
        .unwrap();
    assert_eq!(
        (done.status, done.result["regions"].as_i64()),
        (JobStatus::Succeeded, Some(3))
    );
    assert!(done.finished_at.is_some() && done.log.contains("3 regions"));
    // Finishing twice changes nothing.
    let again = store
        .finish_job(&claimed.id, JobOutcome::Cancelled)
        .await
        .unwrap();
    assert_eq!(again.status, JobStatus::Succeeded);

    // Cancelling a queued job ends it; the next claim skips it.
    assert_eq!(
        store.cancel_queued_job(&second.id).await.unwrap().status,
        JobStatus::Cancelled
    );
    let running = store.claim_next_job().await.unwrap().unwrap();
    assert_eq!(running.id, third.id);
    assert!(store.claim_next_job().await.unwrap().is_none());
    assert_eq!(
        store.cancel_queued_job(&third.id).await.unwrap().status,
        JobStatus::Running,
        "running jobs are the runner's to cancel"
    );

    // A crash leaves it running; the next start puts it back in the queue.
    store.close().await;
    let store = Store::open(dir.path(), None).await.unwrap();
    assert_eq!(
        store.requeue_interrupted_jobs().await.unwrap().requeued,
        vec![third.id.clone()]
    );
    let j = store.job(&third.id).await.unwrap();
    assert_eq!((j.status, j.progress), (JobStatus::Queued, 0.0));
    assert!(j.log.contains("re-queued"));
    let failed = {
        let j = store.claim_next_job().await.unwrap().unwrap();
        store
            .finish_job(
                &j.id,
                JobOutcome::Failed {
                    error: "no audio".into(),
                },
            )
            .await
            .unwrap()
    };
    assert_eq!(
        (failed.status, failed.error.as_deref()),
        (JobStatus::Failed, Some("no audio"))
    );

    let listed = store
        .jobs(
            &JobFilter {
                project_id: Some(p.id.clone()),
                ..JobFilter::default()
            },
            10,
        )
        .await
        .unwrap();
    assert_eq!(listed.len(), 3);
    let by_demo = store
        .jobs(
            &JobFilter {
                demonstration_id: Some(d.id.clone()),
                ..JobFilter::default()
            },
            10,
        )
        .await
        .unwrap();
    assert_eq!(
        by_demo.iter().map(|j| j.id.as_str()).collect::<Vec<_>>(),
        [first.id.as_str()]
    );
    let cancelled = store
        .jobs(
            &JobFilter {
                status: Some(JobStatus::Cancelled),
                ..JobFilter::default()
            },
            10,
        )
        .await
        .unwrap();
    assert_eq!(cancelled.len(), 1);
}

/// A job that is running at every crash comes back MAX_JOB_RESTARTS times,
/// then fails with the reason instead of being re-queued forever.
#[tokio::test]
async fn a_job_interrupted_too_often_fails() {
    let (dir, mut store, p, _) = common::store_with_demonstration("ana").await;
    let job = store
        .create_job(NewJob {
            kind: "learn-aog".into(),
            project_id: Some(p.id.clone()),
            ..NewJob::default()
        })
        .await
        .unwrap();
    for restart in 0..=MAX_JOB_RESTARTS {
        let claimed = store.claim_next_job().await.unwrap().unwrap();
        assert_eq!(claimed.id, job.id);
        store.close().await;
        store = Store::open(dir.path(), None).await.unwrap();
        let done = store.requeue_interrupted_jobs().await.unwrap();
        if restart < MAX_JOB_RESTARTS {
            assert_eq!(done.requeued, vec![job.id.clone()], "restart {restart}");
            assert!(done.failed.is_empty());
        } else {
            assert!(done.requeued.is_empty());
            assert_eq!(done.failed, vec![job.id.clone()]);
        }
    }
    let j = store.job(&job.id).await.unwrap();
    assert_eq!(j.status, JobStatus::Failed);
    assert!(
        j.error.as_deref().unwrap().contains("not re-queued again"),
        "{j:?}"
    );
    assert!(j.finished_at.is_some());
    assert!(store.claim_next_job().await.unwrap().is_none());
}
