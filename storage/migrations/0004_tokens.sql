-- Access tokens: only a SHA-256 of each token's secret is kept. A token is never
-- deleted, only revoked, so that the audit trail keeps its name.
CREATE TABLE tokens (
  id            INTEGER PRIMARY KEY AUTOINCREMENT,
  name          TEXT NOT NULL UNIQUE,
  role          TEXT NOT NULL CHECK (role IN ('viewer', 'operator', 'admin')),
  secret_sha256 BLOB NOT NULL,
  created_at    TEXT NOT NULL,
  last_used_at  TEXT,
  revoked_at    TEXT
);
-- Which token (by name) started and cancelled each search; empty for anonymous callers and for
-- searches from before this migration.
ALTER TABLE searches ADD COLUMN started_by TEXT NOT NULL DEFAULT '';
ALTER TABLE searches ADD COLUMN cancelled_by TEXT NOT NULL DEFAULT '';
