-- A project's verb-frame grammar (Phoenix-style text); NULL = the default grammar.
ALTER TABLE project ADD COLUMN frame_grammar TEXT;
