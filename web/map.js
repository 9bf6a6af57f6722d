// The home's map on a canvas: the occupancy image (PGM or PNG from GetMapImage), the furniture
// polygons with their names, the robot and the route it has driven.

function base64Bytes(b64) {
  const text = atob(b64);
  const bytes = new Uint8Array(text.length);
  for (let i = 0; i < text.length; i++) bytes[i] = text.charCodeAt(i);
  return bytes;
}

// Binary PGM (P5, 8 bits) as ImageData; null for anything else.
function decodePgm(bytes) {
  const header = [];
  let i = 0;
  while (header.length < 4 && i < bytes.length) {
    while (i < bytes.length && /\s/.test(String.fromCharCode(bytes[i]))) i++;
    if (bytes[i] === 35) { while (i < bytes.length && bytes[i] !== 10) i++; continue; }  // '#'
    let word = "";
    while (i < bytes.length && !/\s/.test(String.fromCharCode(bytes[i]))) word += String.fromCharCode(bytes[i++]);
    header.push(word);
  }
  if (header[0] !== "P5" || Number(header[3]) > 255) return null;
  const [w, h] = [Number(header[1]), Number(header[2])];
  const pixels = bytes.subarray(i + 1, i + 1 + w * h);
  const image = new ImageData(w, h);
  for (let p = 0; p < w * h; p++) {
    image.data.set([pixels[p], pixels[p], pixels[p], 255], p * 4);
  }
  return image;
}

export async function loadMapPicture(mapImage) {
  const bytes = base64Bytes(mapImage.imageData);
  const pgm = decodePgm(bytes);
  if (pgm) return createImageBitmap(pgm);
  return createImageBitmap(new Blob([bytes], { type: "image/png" }));
}

// Each robot's colour, in the order the search names them.
export const ROBOT_COLOURS = ["#a4262c", "#6b2fa0", "#b35900", "#0b6e4f"];

// map: a Map message; picture: from loadMapPicture; state: {locations, robots, highlight}, where
// robots is a list of {id, pose, route} (a route: the poses it has driven through); with more
// than one, each is drawn in its own colour with its name.
export function drawMap(canvas, map, picture, state) {
  const scale = Math.max(1, Math.floor(900 / picture.width));
  canvas.width = picture.width * scale;
  canvas.height = picture.height * scale;
  const g = canvas.getContext("2d");
  g.imageSmoothingEnabled = false;
  g.drawImage(picture, 0, 0, canvas.width, canvas.height);
  const ox = map.origin ? map.origin.x : 0, oy = map.origin ? map.origin.y : 0;
  const px = (p) => [((p.x - ox) / map.resolution) * scale,
                     canvas.height - ((p.y - oy) / map.resolution) * scale];
  g.lineWidth = 2 * scale;
  g.font = `${7 * scale}px system-ui, sans-serif`;
  for (const loc of state.locations || []) {
    if (!loc.polygon || !loc.polygon.length) continue;
    g.beginPath();
    loc.polygon.forEach((p, k) => (k ? g.lineTo(...px(p)) : g.moveTo(...px(p))));
    g.closePath();
    const lit = state.highlight === loc.name;
    g.fillStyle = lit ? "rgba(190,230,200,0.92)" : "rgba(214,231,243,0.92)";
    g.strokeStyle = lit ? "#1d7a3a" : "#1f5f8b";
    g.fill();
    g.stroke();
    const c = loc.polygon.reduce((a, p) => ({ x: a.x + p.x / loc.polygon.length, y: a.y + p.y / loc.polygon.length }), { x: 0, y: 0 });
    g.textAlign = "center";
    g.textBaseline = "middle";
    g.strokeStyle = "white";
    g.lineWidth = 3 * scale;
    const [lx, ly] = px(c);
    const half = g.measureText(loc.name).width / 2 + 2 * scale;  // kept inside the canvas
    const x = Math.min(Math.max(lx, half), canvas.width - half);
    g.strokeText(loc.name, x, ly);
    g.fillStyle = "#111";
    g.fillText(loc.name, x, ly);
    g.lineWidth = 2 * scale;
  }
  const robots = (state.robots || []).filter((r) => r.pose);
  robots.forEach((r, i) => drawRoute(g, (r.route || []).map(px), ROBOT_COLOURS[i % ROBOT_COLOURS.length], scale));
  robots.forEach((r, i) => drawRobot(g, px(r.pose), r.pose.yaw || 0, scale,
                                     ROBOT_COLOURS[i % ROBOT_COLOURS.length], robots.length > 1 ? r.id : ""));
  canvas.dataset.robots = robots.map((r) => r.id).join(",");
}

function drawRoute(g, points, colour, scale) {
  if (points.length < 2) return;
  g.beginPath();
  points.forEach((p, k) => (k ? g.lineTo(...p) : g.moveTo(...p)));
  g.strokeStyle = colour;
  g.globalAlpha = 0.7;
  g.setLineDash([4 * scale, 3 * scale]);
  g.stroke();
  g.setLineDash([]);
  g.globalAlpha = 1;
}

function drawRobot(g, [x, y], yaw, scale, colour, name) {
  const r = 5 * scale;
  g.beginPath();
  g.arc(x, y, r, 0, 2 * Math.PI);
  g.fillStyle = colour;
  g.fill();
  g.beginPath();
  g.moveTo(x, y);
  g.lineTo(x + 1.8 * r * Math.cos(yaw), y - 1.8 * r * Math.sin(yaw));
  g.strokeStyle = colour;
  g.lineWidth = 2 * scale;
  g.stroke();
  if (!name) return;
  g.textAlign = "left";
  g.textBaseline = "bottom";
  g.strokeStyle = "white";
  g.lineWidth = 3 * scale;
  g.strokeText(name, x + r, y - r);
  g.fillStyle = colour;
  g.fillText(name, x + r, y - r);
  g.lineWidth = 2 * scale;
}
