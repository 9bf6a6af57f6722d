-- A search that ends with locations it did not search is INCOMPLETE, and keeps which and why
-- (`unsearched`, a JSON array of {location_id, location_name, reason, attempts}). SQLite cannot
-- change a CHECK constraint, so the table is rebuilt (the migration runs with foreign keys off
-- and is checked with foreign_key_check before it commits; see Database::Migrate).
CREATE TABLE searches_new (
  id            INTEGER PRIMARY KEY AUTOINCREMENT,
  map_id        INTEGER NOT NULL REFERENCES maps(id) ON DELETE RESTRICT,
  robot_id      TEXT NOT NULL,
  targets       TEXT NOT NULL,
  strategy      TEXT NOT NULL,
  cost_function TEXT NOT NULL,
  request       TEXT NOT NULL,
  state         TEXT NOT NULL CHECK (state IN ('PENDING', 'PLANNING', 'RUNNING', 'SUCCEEDED',
                                               'EXHAUSTED', 'CANCELLED', 'FAILED', 'INTERRUPTED',
                                               'INCOMPLETE')),
  found         TEXT NOT NULL DEFAULT '[]',
  message       TEXT NOT NULL DEFAULT '',
  created_at    TEXT NOT NULL,
  finished_at   TEXT,
  unsearched    TEXT NOT NULL DEFAULT '[]'
);
INSERT INTO searches_new (id, map_id, robot_id, targets, strategy, cost_function, request, state,
                          found, message, created_at, finished_at)
  SELECT id, map_id, robot_id, targets, strategy, cost_function, request, state, found, message,
         created_at, finished_at FROM searches;
-- Keep the id counter: ids are never reused.
CREATE TEMP TABLE kept_sequence AS SELECT seq FROM sqlite_sequence WHERE name = 'searches';
DROP TABLE searches;
ALTER TABLE searches_new RENAME TO searches;
UPDATE sqlite_sequence SET seq = MAX(seq, COALESCE((SELECT seq FROM kept_sequence), 0))
  WHERE name = 'searches';
DROP TABLE kept_sequence;
CREATE INDEX searches_by_state ON searches(state);
CREATE INDEX searches_by_robot ON searches(robot_id);
