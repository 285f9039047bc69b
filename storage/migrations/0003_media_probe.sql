-- What ffprobe read from a media file at upload (duration, frame rate, size,
-- which tracks it has), as JSON; NULL until probed.
ALTER TABLE blob ADD COLUMN probe TEXT;
