-- What the home remembers of its objects: where each was seen, and what each search
-- for it found or did not find. Both go with their map and with their object. Locations are
-- named, not referenced: the memory outlives a re-import of the furniture.
CREATE TABLE sightings (
  id            INTEGER PRIMARY KEY AUTOINCREMENT,
  object_id     INTEGER NOT NULL REFERENCES objects(id) ON DELETE CASCADE,
  map_id        INTEGER NOT NULL REFERENCES maps(id) ON DELETE CASCADE,
  location_name TEXT NOT NULL,
  x             REAL NOT NULL,
  y             REAL NOT NULL,
  seen_at       REAL NOT NULL,  -- Unix seconds
  search_id     INTEGER NOT NULL,
  confidence    REAL NOT NULL,
  photo_id      TEXT NOT NULL DEFAULT ''
);
CREATE INDEX sightings_by_object ON sightings(object_id, map_id, seen_at);

CREATE TABLE search_outcomes (
  search_id  INTEGER NOT NULL,
  object_id  INTEGER NOT NULL REFERENCES objects(id) ON DELETE CASCADE,
  map_id     INTEGER NOT NULL REFERENCES maps(id) ON DELETE CASCADE,
  ended_at   REAL NOT NULL,  -- Unix seconds
  found_at   TEXT,           -- the location's name; NULL when the search did not find it
  searched   TEXT NOT NULL,  -- JSON array of the names of the locations searched
  PRIMARY KEY (search_id, object_id)
);
CREATE INDEX search_outcomes_by_object ON search_outcomes(object_id, map_id, ended_at);
