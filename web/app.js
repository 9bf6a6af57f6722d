// The caregiver app: the home's map, "Find", the live search and its result, the history.
// Views by the URL's hash: #/ (home), #/find, #/search/<id>, #/token.
import { ApiError, call, setToken, token, watch } from "./api.js";
import { drawMap, loadMapPicture } from "./map.js";
import { describe, isFound, lastSeen, what } from "./words.js";

const app = document.getElementById("app");
let home = null;   // {map, picture, locations}
let live = null;   // the AbortController of the open search view

function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "onclick") node.addEventListener("click", v);
    else if (k === "text") node.textContent = v;
    else node.setAttribute(k, v);
  }
  node.append(...children.filter((c) => c !== null && c !== undefined));
  return node;
}

function show(...nodes) { app.replaceChildren(...nodes); }

// A failure said plainly; a missing or refused token leads to the token form.
function problem(e) {
  if (e instanceof ApiError && e.code === "unauthenticated") {
    location.hash = "#/token";
    return el("div", { class: "message error", text: "Please enter your access token." });
  }
  const words = {
    permission_denied: "This token may watch searches but not start or stop them.",
    unavailable: e.message,
    resource_exhausted: "seekd is busy; please try again in a minute.",
  };
  return el("div", { class: "message error", role: "alert", text: words[e.code] || e.message });
}

async function loadHome() {
  if (home) return home;
  const { maps } = await call("MapService/ListMaps", { pageSize: 100 });
  if (!maps.length) throw new ApiError("failed_precondition", "No home map yet: import one with seekctl map import.");
  const map = maps[0];
  const [image, { locations }] = await Promise.all([
    call("MapService/GetMapImage", { map: map.id }),
    call("LocationService/ListLocations", { map: map.id, pageSize: 1000 }),
  ]);
  home = { map, picture: await loadMapPicture(image), locations };
  return home;
}

function mapCanvas(state) {
  const canvas = el("canvas", { class: "map", role: "img", "aria-label": "map of the home" });
  drawMap(canvas, home.map, home.picture, { locations: home.locations, ...state });
  return canvas;
}

async function viewHome() {
  await loadHome();
  const [{ robots }, { searches }] = await Promise.all([
    call("RobotService/ListRobots"), call("SearchService/ListSearches", { pageSize: 10 }),
  ]);
  const history = el("ul", { class: "history feed" }, ...searches.map((s) =>
    el("li", {}, el("a", { href: "#/search/" + s.id, text: s.targets.join(", ") }),
       " " + stateWords(s))));
  const canvas = mapCanvas({ robots });
  show(canvas,
       el("button", { id: "find", onclick: () => (location.hash = "#/find"), text: "Find something" }),
       el("h2", { text: "Earlier searches" }),
       searches.length ? history : el("p", { class: "quiet", text: "None yet." }));
  live = new AbortController();
  followRobots(canvas, live.signal);
}

// Redraws the robots where they are every two seconds while the home view is shown.
async function followRobots(canvas, signal) {
  while (!signal.aborted) {
    await new Promise((r) => setTimeout(r, 2000));
    if (signal.aborted) return;
    const reply = await call("RobotService/ListRobots").catch(() => null);
    if (reply && !signal.aborted) {
      drawMap(canvas, home.map, home.picture, { locations: home.locations, robots: reply.robots });
    }
  }
}

function stateWords(s) {
  const found = s.found && s.found.length ? ": found " + s.found.join(", ") : "";
  return "(" + s.state.toLowerCase() + found + ")";
}

async function viewFind() {
  await loadHome();
  const [{ objects }, { robots }] = await Promise.all([
    call("ObjectService/ListObjects", { pageSize: 1000 }), call("RobotService/ListRobots"),
  ]);
  const boxes = objects.map((o) => el("label", {}, el("input", { type: "checkbox", value: o.name }),
    el("span", {}, o.name, el("small", { class: "seen", id: "seen-" + o.name }))));
  // Where each was last seen, from seekd's memory (no robot moves); a refusal leaves it blank.
  objects.forEach((o, i) => call("ObjectService/WhereIs", { object: o.name, map: home.map.id })
    .then((w) => { boxes[i].querySelector(".seen").textContent = lastSeen(w); }).catch(() => {}));
  // Every idle robot is ticked: they search together unless some are unticked.
  const idle = robots.filter((r) => r.state === "IDLE");
  const picks = robots.map((r) => el("label", {}, el("input", { type: "checkbox", value: r.id, id: "robot-" + r.id }),
    el("span", {}, r.id, el("small", { class: "seen", text: r.state === "IDLE" ? "ready" : r.state.toLowerCase() }))));
  picks.forEach((p) => { p.firstChild.checked = idle.some((r) => r.id === p.firstChild.value) || idle.length === 0; });
  const status = el("div");
  const start = async () => {
    const targets = boxes.map((b) => b.firstChild).filter((c) => c.checked).map((c) => c.value);
    const chosen = picks.map((p) => p.firstChild).filter((c) => c.checked).map((c) => c.value);
    if (!targets.length) return status.replaceChildren(el("div", { class: "message error", text: "Choose what to find first." }));
    if (!chosen.length) return status.replaceChildren(el("div", { class: "message error", text: "Choose a robot first." }));
    const who = chosen.length === 1 ? { robot: chosen[0] } : { robots: chosen };
    try {
      const search = await call("SearchService/StartSearch", { map: home.map.id, targets, ...who, stopWhenFound: true });
      location.hash = "#/search/" + search.id;
    } catch (e) { status.replaceChildren(problem(e)); }
  };
  show(el("h2", { text: "What should the robot find?" }), el("div", { class: "objects" }, ...boxes),
       el("h2", { text: robots.length > 1 ? "Which robots?" : "Which robot?" }),
       el("div", { class: "objects", id: "robots" }, ...picks), status,
       el("button", { id: "start", onclick: start, text: "Start" }),
       el("button", { class: "secondary", onclick: () => (location.hash = "#/"), text: "Back" }));
}

async function viewSearch(id) {
  await loadHome();
  const search = await call("SearchService/GetSearch", { id });
  const bar = el("div", { style: "width: 0%" });
  const progress = el("p", { id: "progress", class: "quiet", text: "Starting..." });
  const feed = el("ul", { id: "feed", class: "feed" });
  const result = el("section", { id: "result" });
  const stop = el("button", { class: "secondary", id: "stop", text: "Stop the search" });
  // Each robot of the search, in its order: where it is and the route it has driven.
  const ids = search.robots && search.robots.length ? search.robots : [search.robotId || ""];
  const state = { robots: ids.map((r) => ({ id: r, pose: null, route: [] })), highlight: null, team: ids.length > 1 };
  const canvas = mapCanvas(state);
  stop.addEventListener("click", () => call("SearchService/CancelSearch", { id }).catch((e) => result.append(problem(e))));
  show(el("h2", { text: "Looking for " + search.targets.map((t) => "the " + t).join(" and ") }),
       el("div", { class: "progress" }, bar), progress, result, canvas, stop, feed,
       el("button", { class: "secondary", onclick: () => (location.hash = "#/"), text: "Home" }));
  live = new AbortController();
  const onEvent = (e) => {
    render(e, { bar, progress, feed, result, stop, state, id });
    drawMap(canvas, home.map, home.picture, { locations: home.locations, ...state });
  };
  await watch(id, 0, onEvent, live.signal);
}

function render(e, v) {
  if (e.locationsTotal) {
    v.bar.style.width = Math.round((100 * e.locationsDone) / e.locationsTotal) + "%";
    v.progress.textContent = `${e.locationsDone} of ${e.locationsTotal} places searched · robot time ${Math.round(e.elapsedS || 0)} s`;
  }
  const robot = v.state.robots.find((r) => r.id === e.robot) || (!e.robot && !v.state.team && v.state.robots[0]);
  if (robot && e.robotPose && (e.robotPose.x || e.robotPose.y)) {
    robot.pose = e.robotPose;
    robot.route.push(e.robotPose);
  }
  if (e.locationName) v.state.highlight = e.locationName;
  const said = describe(e);
  const words = said && v.state.team && e.robot ? e.robot + ": " + said : said;
  if (words) {
    const item = el("li", { "data-sequence": e.sequence, class: isFound(e) ? "found" : "", text: words });
    item.dataset.renderedAt = String(Date.now());
    v.feed.prepend(item);
  }
  if (isFound(e)) showFound(e, v);
  if (e.kind === "FINISHED") {
    v.stop.remove();
    v.result.prepend(el("div", { class: "message " + (e.state === "SUCCEEDED" ? "good" : "error"), id: "finished", text: describe(e) }));
  }
}

async function showFound(e, v) {
  for (const d of e.detections.filter((x) => x.accepted)) {
    const where = el("p", { class: "message good", text: `Found ${what(d)} on the ${e.locationName}.` });
    v.result.append(where);
    if (!d.photoId) continue;
    try {
      const photo = await call("SearchService/GetDetectionImage", { searchId: v.id, sequence: e.sequence, object: d.object });
      v.result.append(el("img", { class: "photo", id: "photo-" + d.object, alt: "photo of the " + d.object,
                                  src: `data:${photo.mediaType};base64,${photo.data}` }));
    } catch (err) { v.result.append(problem(err)); }
  }
}

function viewToken() {
  const input = el("input", { type: "password", id: "token", autocomplete: "off", "aria-label": "access token" });
  const save = () => { setToken(input.value.trim()); location.hash = "#/"; };
  show(el("h2", { text: "Access token" }),
       el("p", { text: "Ask whoever set up the robot for a token (seekctl token create). It is kept in this browser." }),
       input, el("button", { id: "save-token", onclick: save, text: "Save" }),
       token() ? el("button", { class: "secondary", onclick: () => { setToken(""); location.hash = "#/token"; }, text: "Forget the saved token" }) : null);
}

async function route() {
  if (live) live.abort();
  live = null;
  const [, view, arg] = location.hash.split("/");
  try {
    if (view === "token") return viewToken();
    if (view === "find") return await viewFind();
    if (view === "search" && arg) return await viewSearch(decodeURIComponent(arg));
    return await viewHome();
  } catch (e) {
    show(problem(e), el("button", { class: "secondary", onclick: () => route(), text: "Try again" }));
  }
}

window.addEventListener("hashchange", route);
route();
