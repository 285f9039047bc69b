-- The whole domain model of ARCHITECTURE.md. Times are RFC 3339 text (UTC),
-- media times are integer milliseconds, JSON columns hold serde_json text.

CREATE TABLE project (
    id          TEXT PRIMARY KEY,
    name        TEXT NOT NULL CHECK (length(name) > 0),
    description TEXT NOT NULL DEFAULT '',
    revision    INTEGER NOT NULL DEFAULT 1,
    created_at  TEXT NOT NULL,
    updated_at  TEXT NOT NULL,
    deleted_at  TEXT
);

-- Media files, stored once by content hash under <data-dir>/blobs/.
CREATE TABLE blob (
    sha256      TEXT PRIMARY KEY CHECK (length(sha256) = 64),
    size_bytes  INTEGER NOT NULL CHECK (size_bytes >= 0),
    created_at  TEXT NOT NULL
);

CREATE TABLE demonstration (
    id              TEXT PRIMARY KEY,
    project_id      TEXT NOT NULL REFERENCES project(id) ON DELETE CASCADE,
    name            TEXT NOT NULL CHECK (length(name) > 0),
    teacher         TEXT NOT NULL DEFAULT '',
    notes           TEXT NOT NULL DEFAULT '',
    video_sha256    TEXT REFERENCES blob(sha256),
    video_type      TEXT,
    audio_sha256    TEXT REFERENCES blob(sha256),
    audio_type      TEXT,
    revision        INTEGER NOT NULL DEFAULT 1,
    created_at      TEXT NOT NULL,
    updated_at      TEXT NOT NULL,
    deleted_at      TEXT
);
CREATE INDEX demonstration_by_project ON demonstration(project_id, id);

-- A numeric sequence: n samples of dim f32 values, with i64 times in ms.
-- t_ms and samples are little-endian packed arrays (8·n and 4·n·dim bytes).
CREATE TABLE stream (
    demonstration_id TEXT NOT NULL REFERENCES demonstration(id) ON DELETE CASCADE,
    name             TEXT NOT NULL CHECK (length(name) > 0),
    kind             TEXT NOT NULL,
    dim              INTEGER NOT NULL CHECK (dim > 0),
    n_samples        INTEGER NOT NULL CHECK (n_samples >= 0),
    schema           TEXT,
    t_ms             BLOB NOT NULL,
    samples          BLOB NOT NULL,
    start_ms         INTEGER,
    end_ms           INTEGER,
    updated_at       TEXT NOT NULL,
    PRIMARY KEY (demonstration_id, name),
    CHECK (length(t_ms) = 8 * n_samples),
    CHECK (length(samples) = 4 * n_samples * dim)
);

CREATE TABLE utterance (
    id               TEXT PRIMARY KEY,
    demonstration_id TEXT NOT NULL REFERENCES demonstration(id) ON DELETE CASCADE,
    start_ms         INTEGER NOT NULL CHECK (start_ms >= 0),
    end_ms           INTEGER NOT NULL,
    text             TEXT NOT NULL,
    speaker          TEXT NOT NULL DEFAULT '',
    source           TEXT NOT NULL CHECK (source IN ('typed', 'imported', 'speech_detector', 'recogniser')),
    verb_frame       TEXT,
    revision         INTEGER NOT NULL DEFAULT 1,
    created_at       TEXT NOT NULL,
    updated_at       TEXT NOT NULL,
    CHECK (end_ms >= start_ms)
);
CREATE INDEX utterance_by_time ON utterance(demonstration_id, start_ms, id);

-- The Δ function of the AoG paper: an utterance covers the states i..=j of a stream.
CREATE TABLE alignment (
    id               TEXT PRIMARY KEY,
    demonstration_id TEXT NOT NULL REFERENCES demonstration(id) ON DELETE CASCADE,
    utterance_id     TEXT NOT NULL REFERENCES utterance(id) ON DELETE CASCADE,
    stream           TEXT NOT NULL DEFAULT 'states',
    start_index      INTEGER NOT NULL CHECK (start_index >= 0),
    end_index        INTEGER NOT NULL,
    source           TEXT NOT NULL,
    revision         INTEGER NOT NULL DEFAULT 1,
    created_at       TEXT NOT NULL,
    updated_at       TEXT NOT NULL,
    CHECK (end_index >= start_index)
);
CREATE INDEX alignment_by_demonstration ON alignment(demonstration_id, start_index, id);

-- Label tiers over time (unit 'ms') or over state indices (unit 'state').
CREATE TABLE label (
    id               TEXT PRIMARY KEY,
    demonstration_id TEXT NOT NULL REFERENCES demonstration(id) ON DELETE CASCADE,
    tier             TEXT NOT NULL CHECK (length(tier) > 0),
    unit             TEXT NOT NULL CHECK (unit IN ('ms', 'state')),
    start            INTEGER NOT NULL CHECK (start >= 0),
    end              INTEGER NOT NULL,
    value            TEXT NOT NULL,
    source           TEXT NOT NULL,
    revision         INTEGER NOT NULL DEFAULT 1,
    created_at       TEXT NOT NULL,
    updated_at       TEXT NOT NULL,
    CHECK (end >= start)
);
CREATE INDEX label_by_tier ON label(demonstration_id, tier, start, id);

-- Learned models are immutable: a new version is a new row.
CREATE TABLE model (
    id            TEXT PRIMARY KEY,
    project_id    TEXT NOT NULL REFERENCES project(id) ON DELETE CASCADE,
    kind          TEXT NOT NULL,
    version       INTEGER NOT NULL,
    parent_id     TEXT REFERENCES model(id),
    config        TEXT NOT NULL,
    body          TEXT NOT NULL,
    metrics       TEXT NOT NULL DEFAULT '{}',
    -- the exact training data: [{"demonstration_id", "revision"}, ...]
    training_data TEXT NOT NULL DEFAULT '[]',
    created_at    TEXT NOT NULL,
    deleted_at    TEXT,
    UNIQUE (project_id, kind, version)
);

CREATE TABLE job (
    id          TEXT PRIMARY KEY,
    project_id  TEXT REFERENCES project(id) ON DELETE CASCADE,
    kind        TEXT NOT NULL,
    status      TEXT NOT NULL CHECK (status IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
    config      TEXT NOT NULL DEFAULT '{}',
    progress    REAL NOT NULL DEFAULT 0 CHECK (progress >= 0 AND progress <= 1),
    message     TEXT NOT NULL DEFAULT '',
    log         TEXT NOT NULL DEFAULT '',
    error       TEXT,
    model_id    TEXT REFERENCES model(id),
    created_at  TEXT NOT NULL,
    started_at  TEXT,
    finished_at TEXT
);
CREATE INDEX job_by_status ON job(status, created_at);

-- The history: every mutation writes one row here in its own transaction.
CREATE TABLE event (
    seq              INTEGER PRIMARY KEY AUTOINCREMENT,
    at               TEXT NOT NULL,
    actor            TEXT NOT NULL,
    project_id       TEXT,
    demonstration_id TEXT,
    entity           TEXT NOT NULL,
    entity_id        TEXT NOT NULL,
    action           TEXT NOT NULL CHECK (action IN ('create', 'update', 'delete')),
    before           TEXT,
    after            TEXT
);
CREATE INDEX event_by_demonstration ON event(demonstration_id, seq);
CREATE INDEX event_by_entity ON event(entity, entity_id, seq);

-- A dialogue between the studio and a teacher about one parse of one demonstration.
CREATE TABLE dialogue (
    id               TEXT PRIMARY KEY,
    demonstration_id TEXT NOT NULL REFERENCES demonstration(id) ON DELETE CASCADE,
    model_id         TEXT NOT NULL REFERENCES model(id),
    status           TEXT NOT NULL CHECK (status IN ('open', 'closed')),
    created_at       TEXT NOT NULL,
    updated_at       TEXT NOT NULL
);

CREATE TABLE dialogue_turn (
    dialogue_id TEXT NOT NULL REFERENCES dialogue(id) ON DELETE CASCADE,
    seq         INTEGER NOT NULL,
    speaker     TEXT NOT NULL CHECK (speaker IN ('studio', 'teacher')),
    text        TEXT NOT NULL,
    -- the labelled edits this turn applied, with their event seqs (provenance)
    edits       TEXT NOT NULL DEFAULT '[]',
    created_at  TEXT NOT NULL,
    PRIMARY KEY (dialogue_id, seq)
);
