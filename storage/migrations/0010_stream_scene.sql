-- A stream recorded from a meshcat client keeps the scene its numbers pose:
-- the client's commands (each a u32 little-endian length, then its msgpack
-- bytes) that drew the objects. Replacing the stream's samples clears it.
ALTER TABLE stream ADD COLUMN scene BLOB;
