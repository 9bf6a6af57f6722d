-- Reference images of objects for the image-based detector, and the photos that accepted
-- detections keep as evidence. Both go with what owns them.
CREATE TABLE object_images (
  id         INTEGER PRIMARY KEY AUTOINCREMENT,
  object_id  INTEGER NOT NULL REFERENCES objects(id) ON DELETE CASCADE,
  media_type TEXT NOT NULL CHECK (media_type IN ('image/png', 'image/jpeg')),
  width      INTEGER NOT NULL,
  height     INTEGER NOT NULL,
  data       BLOB NOT NULL,
  created_at TEXT NOT NULL
);
CREATE INDEX object_images_by_object ON object_images(object_id);

CREATE TABLE detection_photos (
  id         INTEGER PRIMARY KEY AUTOINCREMENT,
  search_id  INTEGER NOT NULL REFERENCES searches(id) ON DELETE CASCADE,
  object     TEXT NOT NULL,
  jpeg       BLOB NOT NULL,
  created_at TEXT NOT NULL
);
CREATE INDEX detection_photos_by_search ON detection_photos(search_id);
