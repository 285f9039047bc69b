-- Accounts (issue 15): users with Argon2id password hashes, sessions and API
-- tokens stored as SHA-256 hashes of the secrets a client holds, and each
-- user's role in each project. With no rows in user_account the studio runs
-- in open single-user mode (loopback only).
CREATE TABLE user_account (
    id            TEXT PRIMARY KEY,
    username      TEXT NOT NULL UNIQUE COLLATE NOCASE CHECK (length(username) > 0),
    password_hash TEXT NOT NULL,
    is_admin      INTEGER NOT NULL DEFAULT 0,
    created_at    TEXT NOT NULL
);

CREATE TABLE session (
    token_hash  TEXT PRIMARY KEY,
    user_id     TEXT NOT NULL REFERENCES user_account(id) ON DELETE CASCADE,
    created_at  TEXT NOT NULL,
    -- Unix seconds, compared as numbers.
    expires_at  INTEGER NOT NULL
);
CREATE INDEX session_by_user ON session(user_id);

CREATE TABLE api_token (
    id           TEXT PRIMARY KEY,
    user_id      TEXT NOT NULL REFERENCES user_account(id) ON DELETE CASCADE,
    name         TEXT NOT NULL,
    token_hash   TEXT NOT NULL UNIQUE,
    created_at   TEXT NOT NULL
);

CREATE TABLE membership (
    project_id  TEXT NOT NULL REFERENCES project(id) ON DELETE CASCADE,
    user_id     TEXT NOT NULL REFERENCES user_account(id) ON DELETE CASCADE,
    role        TEXT NOT NULL CHECK (role IN ('owner', 'teacher', 'reviewer', 'viewer')),
    PRIMARY KEY (project_id, user_id)
);
CREATE INDEX membership_by_user ON membership(user_id);
