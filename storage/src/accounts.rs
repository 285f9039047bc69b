//! Accounts: users, their sessions and API tokens, and their roles in
//! projects. Secrets are never stored: a session or token is kept as the
//! SHA-256 of the random string the client holds (long random strings need
//! no slow hash), a password as the Argon2id hash the server computed.
//! Like jobs, account changes are operational state and write no events.

use crate::columns::Table;
use crate::db::{new_id, now, require_name};
use crate::{Result, StorageError, Store};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use utoipa::ToSchema;

/// What a member may do in a project, weakest first (roles compare by it).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, ToSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Reads everything.
    Viewer,
    /// Also labels and answers dialogues.
    Reviewer,
    /// Also edits demonstrations, utterances, media and streams, and runs jobs.
    Teacher,
    /// Also manages members and deletes the project.
    Owner,
}

impl Role {
    pub fn as_str(self) -> &'static str {
        match self {
            Role::Viewer => "viewer",
            Role::Reviewer => "reviewer",
            Role::Teacher => "teacher",
            Role::Owner => "owner",
        }
    }

    pub fn parse(s: &str) -> Option<Role> {
        [Role::Viewer, Role::Reviewer, Role::Teacher, Role::Owner]
            .into_iter()
            .find(|r| r.as_str() == s)
    }
}

/// A user as others see it (never the password hash).
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema, sqlx::FromRow)]
pub struct User {
    pub id: String,
    pub username: String,
    pub is_admin: bool,
    pub created_at: chrono::DateTime<chrono::Utc>,
}

/// An API token as its owner sees it: never the secret.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct TokenInfo {
    pub id: String,
    pub name: String,
    pub created_at: chrono::DateTime<chrono::Utc>,
    /// After this the token is refused (401); none for tokens made before
    /// tokens expired.
    pub expires_at: Option<chrono::DateTime<chrono::Utc>>,
}

#[derive(sqlx::FromRow)]
struct TokenRow {
    id: String,
    name: String,
    created_at: chrono::DateTime<chrono::Utc>,
    expires_at: Option<i64>,
}

impl From<TokenRow> for TokenInfo {
    fn from(r: TokenRow) -> Self {
        TokenInfo {
            id: r.id,
            name: r.name,
            created_at: r.created_at,
            expires_at: r
                .expires_at
                .and_then(|s| chrono::DateTime::from_timestamp(s, 0)),
        }
    }
}

/// The longest a token may live, and how long it lives unless told.
pub const MAX_TOKEN_DAYS: u32 = 365;
pub const DEFAULT_TOKEN_DAYS: u32 = 90;

/// A project member.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct Member {
    pub username: String,
    pub role: Role,
}

/// The SHA-256 of a session or token secret, as stored.
pub fn secret_hash(secret: &str) -> String {
    hex::encode(Sha256::digest(secret.as_bytes()))
}

const USER: Table = Table {
    name: "user_account",
    columns: &["id", "username", "is_admin", "created_at"],
};

impl Store {
    /// Whether any user exists: accounts are on.
    pub async fn has_users(&self) -> Result<bool> {
        let (n,): (i64,) = sqlx::query_as("SELECT EXISTS (SELECT 1 FROM user_account)")
            .fetch_one(&self.read)
            .await?;
        Ok(n != 0)
    }

    pub async fn create_user(
        &self,
        username: &str,
        password_hash: &str,
        is_admin: bool,
    ) -> Result<User> {
        let name = require_name("username", username)?;
        if name.chars().any(char::is_whitespace) || name.chars().count() > 64 {
            return Err(StorageError::invalid(
                "username",
                "must be at most 64 characters, without spaces",
            ));
        }
        let row = sqlx::query_as(&format!(
            "INSERT INTO user_account (id, username, password_hash, is_admin, created_at)
             VALUES (?1, ?2, ?3, ?4, ?5) RETURNING {}",
            USER.columns()
        ))
        .bind(new_id())
        .bind(&name)
        .bind(password_hash)
        .bind(is_admin)
        .bind(now())
        .fetch_one(&self.write)
        .await;
        match row {
            Err(sqlx::Error::Database(e)) if e.is_unique_violation() => Err(StorageError::invalid(
                "username",
                format!("{name:?} is taken"),
            )),
            other => Ok(other?),
        }
    }

    pub async fn users(&self) -> Result<Vec<User>> {
        Ok(sqlx::query_as(&format!(
            "SELECT {} FROM user_account ORDER BY username",
            USER.columns()
        ))
        .fetch_all(&self.read)
        .await?)
    }

    /// A user and their password hash, by name (any case).
    pub async fn user_with_hash(&self, username: &str) -> Result<(User, String)> {
        #[derive(sqlx::FromRow)]
        struct Row {
            #[sqlx(flatten)]
            user: User,
            password_hash: String,
        }
        let row: Option<Row> = sqlx::query_as(&format!(
            "SELECT {}, password_hash FROM user_account WHERE username = ?",
            USER.columns()
        ))
        .bind(username)
        .fetch_optional(&self.read)
        .await?;
        row.map(|r| (r.user, r.password_hash))
            .ok_or_else(|| StorageError::not_found("user", username))
    }

    pub async fn user_by_name(&self, username: &str) -> Result<User> {
        Ok(self.user_with_hash(username).await?.0)
    }

    pub async fn set_password_hash(&self, username: &str, password_hash: &str) -> Result<()> {
        let done = sqlx::query("UPDATE user_account SET password_hash = ? WHERE username = ?")
            .bind(password_hash)
            .bind(username)
            .execute(&self.write)
            .await?;
        if done.rows_affected() == 0 {
            return Err(StorageError::not_found("user", username));
        }
        // A new password ends every session and token made under the old one.
        for table in ["session", "api_token"] {
            sqlx::query(&format!(
                "DELETE FROM {table} WHERE user_id = (SELECT id FROM user_account WHERE username = ?)"
            ))
            .bind(username)
            .execute(&self.write)
            .await?;
        }
        Ok(())
    }

    pub async fn delete_user(&self, username: &str) -> Result<()> {
        let done = sqlx::query("DELETE FROM user_account WHERE username = ?")
            .bind(username)
            .execute(&self.write)
            .await?;
        if done.rows_affected() == 0 {
            return Err(StorageError::not_found("user", username));
        }
        Ok(())
    }

    /// Stores a session for `secret` that ends `lifetime_s` seconds from now.
    pub async fn create_session(&self, user_id: &str, secret: &str, lifetime_s: i64) -> Result<()> {
        let expires = now().timestamp() + lifetime_s;
        sqlx::query("DELETE FROM session WHERE expires_at < ?")
            .bind(now().timestamp())
            .execute(&self.write)
            .await?;
        sqlx::query(
            "INSERT INTO session (token_hash, user_id, created_at, expires_at) VALUES (?, ?, ?, ?)",
        )
        .bind(secret_hash(secret))
        .bind(user_id)
        .bind(now())
        .bind(expires)
        .execute(&self.write)
        .await?;
        Ok(())
    }

    /// The user of a live session, if `secret` is one.
    pub async fn session_user(&self, secret: &str) -> Result<Option<User>> {
        Ok(sqlx::query_as(&format!(
            "SELECT {} FROM session s JOIN user_account u ON u.id = s.user_id
             WHERE s.token_hash = ? AND s.expires_at >= ?",
            USER.columns_of("u")
        ))
        .bind(secret_hash(secret))
        .bind(now().timestamp())
        .fetch_optional(&self.read)
        .await?)
    }

    pub async fn delete_session(&self, secret: &str) -> Result<()> {
        sqlx::query("DELETE FROM session WHERE token_hash = ?")
            .bind(secret_hash(secret))
            .execute(&self.write)
            .await?;
        Ok(())
    }

    /// Stores an API token for `secret`, named `name`, living `days` days
    /// (1 to [`MAX_TOKEN_DAYS`]); the token as its owner sees it.
    pub async fn create_token(
        &self,
        user_id: &str,
        name: &str,
        secret: &str,
        days: u32,
    ) -> Result<TokenInfo> {
        let name = require_name("name", name)?;
        if !(1..=MAX_TOKEN_DAYS).contains(&days) {
            return Err(StorageError::invalid(
                "expires_in_days",
                format!("must be from 1 to {MAX_TOKEN_DAYS}"),
            ));
        }
        let id = new_id();
        let created = now();
        let expires = created.timestamp() + i64::from(days) * 86_400;
        sqlx::query(
            "INSERT INTO api_token (id, user_id, name, token_hash, created_at, expires_at) VALUES (?, ?, ?, ?, ?, ?)",
        )
        .bind(&id)
        .bind(user_id)
        .bind(&name)
        .bind(secret_hash(secret))
        .bind(created)
        .bind(expires)
        .execute(&self.write)
        .await?;
        Ok(TokenInfo {
            id,
            name,
            created_at: created,
            expires_at: chrono::DateTime::from_timestamp(expires, 0),
        })
    }

    /// A user's API tokens (never their secrets), oldest first.
    pub async fn tokens(&self, user_id: &str) -> Result<Vec<TokenInfo>> {
        let rows: Vec<TokenRow> = sqlx::query_as(
            "SELECT id, name, created_at, expires_at FROM api_token WHERE user_id = ? ORDER BY created_at, id",
        )
        .bind(user_id)
        .fetch_all(&self.read)
        .await?;
        Ok(rows.into_iter().map(TokenInfo::from).collect())
    }

    /// Revokes one of a user's tokens; NotFound when it is not theirs.
    pub async fn delete_token(&self, user_id: &str, id: &str) -> Result<()> {
        let done = sqlx::query("DELETE FROM api_token WHERE id = ? AND user_id = ?")
            .bind(id)
            .bind(user_id)
            .execute(&self.write)
            .await?;
        if done.rows_affected() == 0 {
            return Err(StorageError::not_found("token", id));
        }
        Ok(())
    }

    /// The user an API token belongs to, if `secret` is one that has not expired.
    pub async fn token_user(&self, secret: &str) -> Result<Option<User>> {
        Ok(sqlx::query_as(&format!(
            "SELECT {} FROM api_token t JOIN user_account u ON u.id = t.user_id
             WHERE t.token_hash = ? AND (t.expires_at IS NULL OR t.expires_at > ?)",
            USER.columns_of("u")
        ))
        .bind(secret_hash(secret))
        .bind(now().timestamp())
        .fetch_optional(&self.read)
        .await?)
    }

    /// Gives `username` `role` in the project (replacing any role they had).
    pub async fn set_member(&self, project_id: &str, username: &str, role: Role) -> Result<()> {
        let user = self.user_by_name(username).await?;
        self.project(project_id).await?;
        sqlx::query(
            "INSERT INTO membership (project_id, user_id, role) VALUES (?, ?, ?)
             ON CONFLICT (project_id, user_id) DO UPDATE SET role = excluded.role",
        )
        .bind(project_id)
        .bind(&user.id)
        .bind(role.as_str())
        .execute(&self.write)
        .await?;
        Ok(())
    }

    pub async fn remove_member(&self, project_id: &str, username: &str) -> Result<()> {
        let user = self.user_by_name(username).await?;
        sqlx::query("DELETE FROM membership WHERE project_id = ? AND user_id = ?")
            .bind(project_id)
            .bind(&user.id)
            .execute(&self.write)
            .await?;
        Ok(())
    }

    pub async fn members(&self, project_id: &str) -> Result<Vec<Member>> {
        let rows: Vec<(String, String)> = sqlx::query_as(
            "SELECT u.username, m.role FROM membership m JOIN user_account u ON u.id = m.user_id
             WHERE m.project_id = ? ORDER BY u.username",
        )
        .bind(project_id)
        .fetch_all(&self.read)
        .await?;
        Ok(rows
            .into_iter()
            .filter_map(|(username, role)| Role::parse(&role).map(|role| Member { username, role }))
            .collect())
    }

    /// The user's role in a project, if they are a member.
    pub async fn member_role(&self, project_id: &str, user_id: &str) -> Result<Option<Role>> {
        let row: Option<(String,)> =
            sqlx::query_as("SELECT role FROM membership WHERE project_id = ? AND user_id = ?")
                .bind(project_id)
                .bind(user_id)
                .fetch_optional(&self.read)
                .await?;
        Ok(row.and_then(|(r,)| Role::parse(&r)))
    }

    /// The ids of the projects a user is a member of.
    pub async fn member_projects(&self, user_id: &str) -> Result<Vec<String>> {
        let rows: Vec<(String,)> =
            sqlx::query_as("SELECT project_id FROM membership WHERE user_id = ?")
                .bind(user_id)
                .fetch_all(&self.read)
                .await?;
        Ok(rows.into_iter().map(|(p,)| p).collect())
    }
}

/// What a path id names, for finding the project it belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Owned {
    Project,
    Demonstration,
    Utterance,
    Alignment,
    Label,
    Model,
    Job,
    Dialogue,
    Parse,
}

impl Store {
    /// The project `id` (a `kind`) belongs to, deleted or not; `None` when
    /// there is no such row (or, for a job, when it belongs to no project).
    pub async fn project_of(&self, kind: Owned, id: &str) -> Result<Option<String>> {
        let via_demo = |table: &str| {
            format!(
                "SELECT d.project_id FROM {table} x JOIN demonstration d ON d.id = x.demonstration_id WHERE x.id = ?"
            )
        };
        let sql = match kind {
            Owned::Project => "SELECT id FROM project WHERE id = ?".to_string(),
            Owned::Demonstration => "SELECT project_id FROM demonstration WHERE id = ?".to_string(),
            Owned::Model => "SELECT project_id FROM model WHERE id = ?".to_string(),
            Owned::Job => "SELECT project_id FROM job WHERE id = ?".to_string(),
            Owned::Utterance => via_demo("utterance"),
            Owned::Alignment => via_demo("alignment"),
            Owned::Label => via_demo("label"),
            Owned::Dialogue => via_demo("dialogue"),
            Owned::Parse => via_demo("parse"),
        };
        let row: Option<(Option<String>,)> = sqlx::query_as(&sql)
            .bind(id)
            .fetch_optional(&self.read)
            .await?;
        Ok(row.and_then(|(p,)| p))
    }
}
