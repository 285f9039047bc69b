-- Jobs say which demonstration they work on and keep their result;
-- utterances proposed by the speech jobs wait for the teacher to accept them.
ALTER TABLE job ADD COLUMN demonstration_id TEXT REFERENCES demonstration(id) ON DELETE CASCADE;
ALTER TABLE job ADD COLUMN result TEXT NOT NULL DEFAULT '{}';
CREATE INDEX job_by_demonstration ON job(demonstration_id, created_at);
ALTER TABLE utterance ADD COLUMN proposed INTEGER NOT NULL DEFAULT 0;
