// A search event in plain words, for the caregiver's feed.

const the = (name) => (name ? "the " + name : "the next place");

const FINISHED = {
  SUCCEEDED: "Done: everything was found.",
  EXHAUSTED: "Done: the robot looked everywhere it could, and did not find everything.",
  CANCELLED: "The search was stopped.",
  FAILED: "The search could not go on.",
  INTERRUPTED: "The search stopped because seekd was restarted.",
  INCOMPLETE: "Done, but some places could not be searched.",
};

export function describe(e) {
  const place = e.locationName;
  switch (e.kind) {
    case "PLAN_MADE": return e.order && e.order.length
      ? "Plan: " + e.order.join(", ") + "." : "Planning where to look.";
    case "NAVIGATING": return "Going to " + the(place) + ".";
    case "ARRIVED": return "At " + the(place) + ".";
    case "LOOKED": return "Looking at " + the(place) + ": nothing there.";
    case "DETECTION": return detections(e);
    case "LOCATION_DONE": return "Finished looking at " + the(place) + ".";
    case "REPLANNED": return "Changed the plan" + (e.order && e.order.length ? ": " + e.order.join(", ") : "") + ".";
    case "VIEWPOINT_SKIPPED": return "Could not reach one spot near " + the(place) + ".";
    case "RECOVERY": return "The robot is freeing itself" + (e.message ? ": " + e.message : "") + ".";
    case "FINISHED": return FINISHED[e.state] || "The search ended" + (e.message ? ": " + e.message : ".");
    case "STATE_CHANGED": return e.state === "RUNNING" ? "The robot is on its way." : null;
    default: return e.message || null;
  }
}

// What was found: "someone" for anyone the detector took for a person (the photo says who),
// "the glasses" otherwise.
export function what(d) {
  return d.category === "person" ? "someone" : the(d.object);
}

// "on the bed", "on the lower shelf of the TV cabinet", "on top of the bookcase".
export function onLevel(level, place) {
  if (!level) return 'on ' + the(place);
  if (level === 'top') return 'on top of ' + the(place);
  return 'on the ' + level + ' of ' + the(place);
}

function detections(e) {
  const accepted = (e.detections || []).filter((d) => d.accepted);
  const seen = accepted.map(what);
  const levels = [...new Set(accepted.map((d) => d.level || ''))];
  const where = levels.length === 1 ?
      onLevel(levels[0], e.locationName) :
      accepted.map((d) => what(d) + ' ' + onLevel(d.level, e.locationName)).join(', ');
  if (seen.length && levels.length === 1) return 'Found ' + seen.join(' and ') + ' ' + where + '.';
  if (seen.length) return 'Found ' + where + '.';
  return "Looking at " + the(e.locationName) + ": something, but not sure enough.";
}

export function isFound(e) {
  return e.kind === "DETECTION" && (e.detections || []).some((d) => d.accepted);
}

// "just now", "5 min ago", "2 h ago", "3 days ago" (as seekctl where says it).
export function ago(seconds) {
  if (seconds < 60) return "just now";
  if (seconds < 3600) return Math.floor(seconds / 60) + " min ago";
  if (seconds < 2 * 86400) return Math.floor(seconds / 3600) + " h ago";
  return Math.floor(seconds / 86400) + " days ago";
}

// What seekd remembers of an object (ObjectService/WhereIs), in a line.
export function lastSeen(where) {
  const s = where && where.lastSeen;
  if (!s) return "Not seen yet.";
  return "Last seen on " + the(s.locationName) + " " + ago(s.ageS || 0) + ".";
}
