-- Searches and their append-only event logs.
CREATE TABLE searches (
  id            INTEGER PRIMARY KEY AUTOINCREMENT,
  map_id        INTEGER NOT NULL REFERENCES maps(id) ON DELETE RESTRICT,
  robot_id      TEXT NOT NULL,
  targets       TEXT NOT NULL,  -- JSON array of object names
  strategy      TEXT NOT NULL,
  cost_function TEXT NOT NULL,
  request       TEXT NOT NULL,  -- JSON: the parameters as given
  state         TEXT NOT NULL CHECK (state IN ('PENDING', 'PLANNING', 'RUNNING', 'SUCCEEDED',
                                               'EXHAUSTED', 'CANCELLED', 'FAILED', 'INTERRUPTED')),
  found         TEXT NOT NULL DEFAULT '[]',  -- JSON array of object names found
  message       TEXT NOT NULL DEFAULT '',
  created_at    TEXT NOT NULL,
  finished_at   TEXT
);
CREATE INDEX searches_by_state ON searches(state);
CREATE INDEX searches_by_robot ON searches(robot_id);

CREATE TABLE search_events (
  search_id INTEGER NOT NULL REFERENCES searches(id) ON DELETE CASCADE,
  sequence  INTEGER NOT NULL,  -- 1, 2, ... per search
  kind      TEXT NOT NULL,
  payload   TEXT NOT NULL,     -- JSON
  created_at TEXT NOT NULL,
  PRIMARY KEY (search_id, sequence)
);
