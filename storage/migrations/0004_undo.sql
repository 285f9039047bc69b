-- An event made by undo or redo names the event it reverses.
ALTER TABLE event ADD COLUMN undoes INTEGER REFERENCES event(seq);
