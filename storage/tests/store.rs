//! The repository layer on a real SQLite file: transactions, revisions, events.

use taskstudio_storage::*;

async fn open() -> (tempfile::TempDir, Store) {
    let dir = tempfile::tempdir().unwrap();
    let store = Store::open(dir.path(), None).await.unwrap();
    (dir, store)
}

fn project(name: &str) -> NewProject {
    NewProject {
        name: name.into(),
        description: String::new(),
    }
}

#[tokio::test]
async fn an_uncommitted_transaction_leaves_nothing() {
    let (_dir, store) = open().await;
    let mut tx = store.write("ana").await.unwrap();
    tx.create_project(project("gone")).await.unwrap();
    drop(tx);
    assert!(
        store
            .projects(None, &PageRequest::default())
            .await
            .unwrap()
            .items
            .is_empty()
    );
    assert_eq!(store.event_count().await.unwrap(), 0);
}

#[tokio::test]
async fn every_change_writes_its_event_with_the_actor() {
    let (_dir, store) = open().await;
    let mut tx = store.write("ana").await.unwrap();
    let p = tx.create_project(project("P")).await.unwrap();
    let d = tx
        .create_demonstration(
            &p.id,
            NewDemonstration {
                name: "d".into(),
                teacher: "Ana".into(),
                notes: String::new(),
            },
        )
        .await
        .unwrap();
    let u = tx
        .create_utterance(
            &d.id,
            NewUtterance {
                start_ms: 0,
                end_ms: 10,
                text: "fold".into(),
                speaker: String::new(),
                source: UtteranceSource::Recogniser,
                verb_frame: None,
                proposed: false,
            },
        )
        .await
        .unwrap();
    tx.commit().await.unwrap();
    let mut tx = store.write("ben").await.unwrap();
    let stale = tx
        .update_utterance(&u.id, 7, UtterancePatch::default())
        .await
        .unwrap_err();
    assert!(
        matches!(
            stale,
            StorageError::StaleRevision {
                current: 1,
                expected: 7,
                ..
            }
        ),
        "{stale}"
    );
    tx.update_utterance(
        &u.id,
        1,
        UtterancePatch {
            text: Some("fold it".into()),
            ..Default::default()
        },
    )
    .await
    .unwrap();
    tx.commit().await.unwrap();
    let events = store
        .demonstration_events(&d.id, false, &PageRequest::default())
        .await
        .unwrap()
        .items;
    let summary: Vec<(&str, &str, EventAction)> = events
        .iter()
        .map(|e| (e.actor.as_str(), e.entity.as_str(), e.action))
        .collect();
    assert_eq!(
        summary,
        [
            ("ana", "demonstration", EventAction::Create),
            ("ana", "utterance", EventAction::Create),
            ("ben", "utterance", EventAction::Update)
        ]
    );
    assert_eq!(events[2].before.as_ref().unwrap()["text"], "fold");
    assert_eq!(events[2].after.as_ref().unwrap()["source"], "recogniser");
    store.integrity_check().await.unwrap();
    assert_eq!(
        store.applied_migrations().await.unwrap().len(),
        Store::known_migrations().len()
    );
}

#[tokio::test]
async fn deleting_a_project_hides_its_demonstrations() {
    let (_dir, store) = open().await;
    let mut tx = store.write("ana").await.unwrap();
    let p = tx.create_project(project("P")).await.unwrap();
    let d = tx
        .create_demonstration(
            &p.id,
            NewDemonstration {
                name: "d".into(),
                teacher: String::new(),
                notes: String::new(),
            },
        )
        .await
        .unwrap();
    tx.delete_project(&p.id, 1).await.unwrap();
    tx.commit().await.unwrap();
    assert!(matches!(
        store.demonstration(&d.id).await,
        Err(StorageError::NotFound { .. })
    ));
    assert!(matches!(
        store
            .utterances(&d.id, &UtteranceFilter::default(), &PageRequest::default())
            .await,
        Err(StorageError::NotFound { .. })
    ));
}

/// The name filter takes `%` and `_` literally (before, `q=%` matched every
/// project and `q=_` any name), and names may not carry control characters.
#[tokio::test]
async fn name_filters_are_literal_and_names_have_no_control_characters() {
    let (_dir, store) = open().await;
    let mut tx = store.write("ana").await.unwrap();
    for name in ["100% cotton", "fold_shirt", "fold shirt", "plain"] {
        tx.create_project(project(name)).await.unwrap();
    }
    for bad in ["nul\0name", "two\nlines", "bell\u{7}"] {
        let e = tx
            .create_project(project(bad))
            .await
            .unwrap_err()
            .to_string();
        assert!(e.contains("control character"), "{bad:?}: {e}");
    }
    tx.commit().await.unwrap();
    let names = |q: &'static str| {
        let store = store.clone();
        async move {
            let mut n: Vec<String> = store
                .projects(Some(q), &PageRequest::default())
                .await
                .unwrap()
                .items
                .into_iter()
                .map(|p| p.name)
                .collect();
            n.sort();
            n
        }
    };
    assert_eq!(names("%").await, ["100% cotton"]);
    assert_eq!(names("_").await, ["fold_shirt"]);
    assert_eq!(names("FOLD").await, ["fold shirt", "fold_shirt"]);
    assert_eq!(names("\\").await, Vec::<String>::new());
}
