-- API tokens expire: Unix seconds, compared as numbers. Tokens made before
-- this column existed have none (NULL) and last until revoked.
ALTER TABLE api_token ADD COLUMN expires_at INTEGER;
