-- How often a job was put back in the queue because the server stopped while
-- it ran (issue 15): past a fixed number it fails instead of coming back forever.
ALTER TABLE job ADD COLUMN restarts INTEGER NOT NULL DEFAULT 0;
