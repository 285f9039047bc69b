//! Accounts on a real SQLite file: users, sessions and tokens stored as
//! hashes, expiry, roles, and the project a path id belongs to.

mod common;

use taskstudio_storage::*;

#[tokio::test]
async fn users_sessions_tokens_and_roles() {
    let (dir, store, p, d) = common::store_with_demonstration("ana").await;
    assert!(!store.has_users().await.unwrap());
    let ana = store.create_user("ana", "hash-a", true).await.unwrap();
    let ben = store.create_user("ben", "hash-b", false).await.unwrap();
    assert!(store.has_users().await.unwrap());
    let taken = store.create_user("ANA", "x", false).await.unwrap_err();
    assert!(taken.to_string().contains("taken"), "{taken}");
    assert!(store.create_user("two words", "x", false).await.is_err());
    let (found, hash) = store.user_with_hash("Ana").await.unwrap();
    assert_eq!(
        (found.id.as_str(), hash.as_str()),
        (ana.id.as_str(), "hash-a")
    );

    // Sessions: the secret is not stored, only its hash; expired ones do not count.
    store.create_session(&ben.id, "s3cret", 60).await.unwrap();
    assert_eq!(
        store.session_user("s3cret").await.unwrap().unwrap().id,
        ben.id
    );
    assert!(store.session_user("other").await.unwrap().is_none());
    store.create_session(&ben.id, "old", -1).await.unwrap();
    assert!(store.session_user("old").await.unwrap().is_none());
    store.delete_session("s3cret").await.unwrap();
    assert!(store.session_user("s3cret").await.unwrap().is_none());
    // A new password ends the sessions.
    store.create_session(&ben.id, "again", 60).await.unwrap();
    store.set_password_hash("ben", "hash-b2").await.unwrap();
    assert!(store.session_user("again").await.unwrap().is_none());

    store
        .create_token(&ben.id, "old", "tok-0", 30)
        .await
        .unwrap();
    store.set_password_hash("ben", "hash-b3").await.unwrap();
    assert!(
        store.token_user("tok-0").await.unwrap().is_none(),
        "tokens end with the password"
    );
    let ci = store
        .create_token(&ben.id, "ci", "tok-1", 30)
        .await
        .unwrap();
    let lifetime = ci.expires_at.unwrap() - ci.created_at;
    assert!(
        (lifetime.num_seconds() - 30 * 86_400).abs() <= 1,
        "{lifetime}"
    );
    assert!(
        store
            .create_token(&ben.id, "never", "tok-x", 0)
            .await
            .is_err()
    );
    assert!(
        store
            .create_token(&ben.id, "forever", "tok-x", MAX_TOKEN_DAYS + 1)
            .await
            .is_err()
    );
    // A token past its expiry is refused (its expiry moved back by hand).
    store
        .create_token(&ben.id, "short", "tok-2", 1)
        .await
        .unwrap();
    assert!(store.token_user("tok-2").await.unwrap().is_some());
    let db = sqlx::SqlitePool::connect(&format!(
        "sqlite://{}",
        dir.path().join("taskstudio.db").display()
    ))
    .await
    .unwrap();
    sqlx::query("UPDATE api_token SET expires_at = expires_at - 2 * 86400 WHERE name = 'short'")
        .execute(&db)
        .await
        .unwrap();
    db.close().await;
    assert!(
        store.token_user("tok-2").await.unwrap().is_none(),
        "an expired token is refused"
    );
    assert_eq!(
        store.token_user("tok-1").await.unwrap().unwrap().username,
        "ben"
    );
    assert!(
        store
            .token_user(&secret_hash("tok-1"))
            .await
            .unwrap()
            .is_none()
    );

    // Roles.
    assert_eq!(store.member_role(&p.id, &ben.id).await.unwrap(), None);
    store.set_member(&p.id, "ben", Role::Viewer).await.unwrap();
    store.set_member(&p.id, "ben", Role::Teacher).await.unwrap();
    assert_eq!(
        store.member_role(&p.id, &ben.id).await.unwrap(),
        Some(Role::Teacher)
    );
    assert_eq!(
        store.members(&p.id).await.unwrap(),
        vec![Member {
            username: "ben".into(),
            role: Role::Teacher
        }]
    );
    assert_eq!(
        store.member_projects(&ben.id).await.unwrap(),
        vec![p.id.clone()]
    );
    assert!(Role::Viewer < Role::Reviewer && Role::Teacher < Role::Owner);
    assert!(
        store
            .set_member(&p.id, "nobody", Role::Viewer)
            .await
            .is_err()
    );
    store.remove_member(&p.id, "ben").await.unwrap();
    assert!(store.members(&p.id).await.unwrap().is_empty());

    assert_eq!(
        store.project_of(Owned::Demonstration, &d.id).await.unwrap(),
        Some(p.id.clone())
    );
    assert_eq!(store.project_of(Owned::Label, "nope").await.unwrap(), None);

    store.delete_user("ben").await.unwrap();
    assert!(
        store.token_user("tok-1").await.unwrap().is_none(),
        "tokens go with their user"
    );
    assert_eq!(store.users().await.unwrap().len(), 1);
}
