-- Search events in seekd's own form (storage/event_payload.hpp, version 1) instead of the
-- API's JSON: the API's lowerCamelCase keys become snake_case and the payload gets "v": 1;
-- values, enum words and numbers are kept as written. The rows were written compactly (no
-- space before a key's colon) and a quote inside a string is escaped, so "key": is matched
-- only where it is a key.
UPDATE search_events
SET payload = '{"v":1' ||
  CASE WHEN trim(substr(p, 2)) = '}' THEN '}' ELSE ',' || substr(p, 2) END
FROM (
  SELECT rowid AS r,
    replace(replace(replace(replace(replace(replace(replace(replace(replace(payload,
      '"searchId":', '"search_id":'),
      '"elapsedS":', '"elapsed_s":'),
      '"robotPose":', '"robot_pose":'),
      '"locationId":', '"location_id":'),
      '"locationName":', '"location_name":'),
      '"photoId":', '"photo_id":'),
      '"locationsDone":', '"locations_done":'),
      '"locationsTotal":', '"locations_total":'),
      '"recoveryS":', '"recovery_s":') AS p
  FROM search_events
) AS old
WHERE search_events.rowid = old.r AND substr(old.p, 1, 1) = '{';
