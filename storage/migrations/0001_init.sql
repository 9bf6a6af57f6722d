-- Maps, locations (furniture polygons), objects and priors.
CREATE TABLE maps (
  id              INTEGER PRIMARY KEY AUTOINCREMENT,
  name            TEXT NOT NULL UNIQUE,
  resolution      REAL NOT NULL CHECK (resolution > 0),
  origin_x        REAL NOT NULL,
  origin_y        REAL NOT NULL,
  origin_yaw      REAL NOT NULL,
  width           INTEGER NOT NULL CHECK (width > 0),
  height          INTEGER NOT NULL CHECK (height > 0),
  negate          INTEGER NOT NULL,
  occupied_thresh REAL NOT NULL,
  free_thresh     REAL NOT NULL,
  mode            TEXT NOT NULL,
  free_cells      INTEGER NOT NULL,
  occupied_cells  INTEGER NOT NULL,
  unknown_cells   INTEGER NOT NULL,
  yaml            TEXT NOT NULL,
  image           BLOB NOT NULL,
  grid            BLOB NOT NULL,
  created_at      TEXT NOT NULL
);

CREATE TABLE locations (
  id       INTEGER PRIMARY KEY AUTOINCREMENT,
  map_id   INTEGER NOT NULL REFERENCES maps(id) ON DELETE RESTRICT,
  name     TEXT NOT NULL,
  height_m REAL NOT NULL,
  polygon  TEXT NOT NULL,  -- JSON [[x, y], ...] in metres, not closed
  UNIQUE (map_id, name)
);

CREATE TABLE objects (
  id   INTEGER PRIMARY KEY AUTOINCREMENT,
  name TEXT NOT NULL UNIQUE
);

CREATE TABLE priors (
  location_id INTEGER NOT NULL REFERENCES locations(id) ON DELETE CASCADE,
  object_id   INTEGER NOT NULL REFERENCES objects(id) ON DELETE RESTRICT,
  category    TEXT NOT NULL CHECK (category IN ('guaranteed', 'likely', 'unlikely', 'impossible')),
  PRIMARY KEY (location_id, object_id)
);
CREATE INDEX priors_by_object ON priors(object_id);
