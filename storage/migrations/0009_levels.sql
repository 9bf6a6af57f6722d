-- A location's levels (its shelves), as geojson.hpp's WriteLevelsJson writes them: a JSON list
-- of {height_m, polygon, open_sides, priors}, the lowest first; '[]': one level, at height_m.
ALTER TABLE locations ADD COLUMN levels TEXT NOT NULL DEFAULT '[]';
