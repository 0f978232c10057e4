// The hunt viewer page: receives the run from usv_viewer as server-sent events (the map,
// frames of vessel/target states with the hunt's formation, planned-path changes) and
// draws the frame of the time shown: the newest one while following a live run, or the
// playhead's while replaying. Plain JS, no libraries (docs/viewer.md).
'use strict';

const PHASES = ['idle', 'approach', 'pre-form (U-array)', 'encircle', 'capture', 'block', 'done'];
const PHASE_COLOURS = ['#bdc3c7', '#f5cba7', '#d7bde2', '#a9cce3', '#a3e4d7', '#f9e79f', '#d5dbdb'];
const VESSEL_STATUS = ['active', 'collided', 'lost', 'waiting'];
const OUTCOMES = ['running', 'captured', 'escaped', 'timeout', 'failed', 'all_collided'];
const USV_COLOURS = ['#1f77b4', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22'];
const TARGET_COLOUR = '#d62728';

const run = { info: null, map: null, frames: [], pathsByVessel: new Map(), ended: false, vesselIds: [] };
const view = { following: true, playing: false, speed: 10, t: 0, lastNow: null, shown: null, labelBoxes: [] };
const $ = (id) => document.getElementById(id);

function colourOf(id) {
  const index = run.vesselIds.indexOf(id);
  return USV_COLOURS[(index < 0 ? id : index) % USV_COLOURS.length];
}

// ---- receiving the run ---------------------------------------------------------------

function connect() {
  const source = new EventSource('/api/stream');
  source.addEventListener('hello', (e) => onInfo(JSON.parse(e.data)));
  source.addEventListener('run', (e) => onInfo(JSON.parse(e.data)));
  source.addEventListener('map', (e) => { run.map = JSON.parse(e.data); staticLayer.dirty = true; });
  source.addEventListener('frames', (e) => addFrames(JSON.parse(e.data)));
  source.addEventListener('paths', (e) => addPaths(JSON.parse(e.data)));
  source.addEventListener('end', (e) => {
    onInfo(JSON.parse(e.data));
    run.ended = true;
    source.close();  // a finished run does not change; no reconnecting
    updateModeBadge();
  });
  source.onerror = () => {
    if (!run.ended) showError(run.frames.length ? 'connection to the viewer lost; showing what arrived' : 'cannot reach the viewer');
  };
}

function onInfo(info) {
  const first = run.info === null;
  run.info = info;
  if (first && info.mode === 'replay') {
    // ?t=SECONDS opens the replay paused at that sim time (a link to a moment).
    const at = Number(new URLSearchParams(location.search).get('t'));
    view.following = false;
    view.playing = !(at > 0);
    view.t = at > 0 ? at : 0;
  }
  showError(info.error || '');
  $('title').textContent = 'USV hunt' + (info.scenario ? ': ' + info.scenario : '');
  updateModeBadge();
}

function addFrames(frames) {
  for (const f of frames) {
    run.frames.push(f);
    for (const v of f.vessels) {
      if (!run.vesselIds.includes(v.id)) {
        run.vesselIds.push(v.id);
        run.vesselIds.sort((a, b) => a - b);
        buildLegend();
      }
    }
  }
  chart.dirty = true;
  if (frames.length) showError(run.info && run.info.error ? run.info.error : '');
}

function addPaths(paths) {
  for (const p of paths) {
    if (!run.pathsByVessel.has(p.id)) run.pathsByVessel.set(p.id, []);
    run.pathsByVessel.get(p.id).push(p);
  }
}

function showError(text) {
  const box = $('error');
  box.textContent = text;
  box.hidden = !text;
}

function updateModeBadge() {
  const badge = $('mode');
  let mode = 'connecting';
  if (run.info) mode = run.info.mode === 'replay' ? 'replay' : (run.ended ? 'finished' : 'live');
  badge.textContent = mode === 'live' ? 'LIVE' : mode === 'replay' ? 'REPLAY' : mode === 'finished' ? 'FINISHED' : mode;
  badge.className = 'badge ' + mode;
}

// ---- time --------------------------------------------------------------------------------

function lastTime() { return run.frames.length ? run.frames[run.frames.length - 1].t : 0; }

// Index of the last frame at or before t.
function frameIndexAt(t) {
  const frames = run.frames;
  let lo = 0, hi = frames.length - 1;
  if (hi < 0) return -1;
  if (t >= frames[hi].t) return hi;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (frames[mid].t <= t) lo = mid; else hi = mid - 1;
  }
  return lo;
}

function pathAt(id, t) {
  const list = run.pathsByVessel.get(id);
  if (!list) return null;
  let found = null;
  for (const p of list) { if (p.t <= t) found = p; else break; }
  return found;
}

function advance(now) {
  const dt = view.lastNow === null ? 0 : (now - view.lastNow) / 1000;
  view.lastNow = now;
  if (view.following) {
    view.t = lastTime();
    return;
  }
  if (view.playing) {
    view.t += dt * view.speed;
    if (view.t >= lastTime()) {
      view.t = lastTime();
      // At the edge of what has arrived: a live run is followed again; a replay whose log
      // is still loading waits there for the rest; a finished one stops.
      if (!run.ended) {
        if (run.info && run.info.mode !== 'replay') view.following = true;
      } else {
        view.playing = false;
      }
    }
  }
}

// Sim seconds per wall second over the last ~2 s of wall time before frame i.
function speedUpAt(i) {
  const frames = run.frames;
  if (i <= 0) return null;
  const now = frames[i];
  let j = i;
  while (j > 0 && now.wall - frames[j].wall < 2.0) --j;
  const dw = now.wall - frames[j].wall;
  return dw > 0.05 ? (now.t - frames[j].t) / dw : null;
}

function distance(v, target, kind) {
  const dx = v.x - target.x, dy = v.y - target.y;
  return kind === 'euclidean' ? Math.hypot(dx, dy) : Math.abs(dx) + Math.abs(dy);
}

// ---- the map -------------------------------------------------------------------------------

const mapCanvas = $('map');
const staticLayer = { canvas: document.createElement('canvas'), dirty: true };
let transform = null;

// The view: `k` times the scale that fits the whole map, with the world point (cx, cy) at
// the canvas centre (null: the map's centre). Wheel zooms about the pointer, a drag pans,
// "Fit hunt" frames the vessels, the target and the formation, "Whole map" goes back.
const zoom = { k: 1, cx: null, cy: null };
const ZOOM_MIN = 0.5, ZOOM_MAX = 400;

function makeTransform(width, height) {
  const [x0, y0, x1, y1] = run.map ? run.map.bounds : [-500, -500, 500, 500];
  const margin = 34 * (window.devicePixelRatio || 1);
  const fit = Math.min((width - 2 * margin) / (x1 - x0), (height - 2 * margin) / (y1 - y0));
  const scale = fit * zoom.k;
  const cx = zoom.cx === null ? (x0 + x1) / 2 : zoom.cx, cy = zoom.cy === null ? (y0 + y1) / 2 : zoom.cy;
  return {
    scale, fit, width, height,
    x: (wx) => width / 2 + (wx - cx) * scale,
    y: (wy) => height / 2 - (wy - cy) * scale,  // north up
    toWorld: (px, py) => [cx + (px - width / 2) / scale, cy - (py - height / 2) / scale],
    bounds: [x0, y0, x1, y1],
  };
}

function setZoom(k, cx, cy) {
  zoom.k = Math.max(ZOOM_MIN, Math.min(ZOOM_MAX, k));
  zoom.cx = cx;
  zoom.cy = cy;
  staticLayer.dirty = true;
}

function fitMap() { setZoom(1, null, null); }

// Frames what matters in the frame shown: every vessel, the target, the virtual points and
// the circle, with room around them.
function fitHunt() {
  const frame = view.shown;
  if (!frame || !transform) return;
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  const add = (x, y, r = 0) => { x0 = Math.min(x0, x - r); y0 = Math.min(y0, y - r); x1 = Math.max(x1, x + r); y1 = Math.max(y1, y + r); };
  for (const v of frame.vessels) add(v.x, v.y);
  if (frame.target) add(frame.target.x, frame.target.y);
  for (const p of frame.points) add(p.x, p.y);
  if (frame.hunt && frame.hunt.r > 0) add(frame.hunt.cx, frame.hunt.cy, frame.hunt.r);
  if (!(x1 >= x0)) return;
  const pad = 0.15 * Math.max(x1 - x0, y1 - y0) + 30;
  x0 -= pad; y0 -= pad; x1 += pad; y1 += pad;
  const margin = 34 * (window.devicePixelRatio || 1);
  const scale = Math.min((transform.width - 2 * margin) / (x1 - x0), (transform.height - 2 * margin) / (y1 - y0));
  setZoom(scale / transform.fit, (x0 + x1) / 2, (y0 + y1) / 2);
}

function resizeCanvas(canvas) {
  const ratio = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.round(canvas.clientWidth * ratio)), h = Math.max(1, Math.round(canvas.clientHeight * ratio));
  if (canvas.width !== w || canvas.height !== h) {
    canvas.width = w;
    canvas.height = h;
    return true;
  }
  return false;
}

function shapePath(ctx, tf, s) {
  ctx.beginPath();
  if (s.circle) {
    ctx.arc(tf.x(s.c[0]), tf.y(s.c[1]), (s.r + s.infl) * tf.scale, 0, 2 * Math.PI);
  } else {
    s.v.forEach((p, i) => (i ? ctx.lineTo(tf.x(p[0]), tf.y(p[1])) : ctx.moveTo(tf.x(p[0]), tf.y(p[1]))));
    ctx.closePath();
  }
}

// An inflated polygon (core + disc) is its core filled and stroked 2 r wide with round
// joins: exactly the Minkowski sum.
function drawShape(ctx, tf, s, fill, stroke, dashed) {
  shapePath(ctx, tf, s);
  ctx.fillStyle = fill;
  ctx.fill();
  if (!s.circle && s.infl > 0) {
    ctx.lineJoin = 'round';
    ctx.lineWidth = 2 * s.infl * tf.scale;
    ctx.strokeStyle = fill;
    ctx.stroke();
  }
  ctx.setLineDash(dashed ? [5, 4] : []);
  ctx.lineWidth = 1;
  ctx.strokeStyle = stroke;
  if (s.circle || s.infl === 0) ctx.stroke();
  ctx.setLineDash([]);
}

function niceStep(span, count) {
  const raw = span / count, power = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 5, 10]) if (m * power >= raw) return m * power;
  return 10 * power;
}

function drawStatic(tf, width, height) {
  const canvas = staticLayer.canvas;
  canvas.width = width;
  canvas.height = height;
  const ctx = canvas.getContext('2d');
  const ratio = window.devicePixelRatio || 1;
  ctx.fillStyle = '#f4f6f7';
  ctx.fillRect(0, 0, width, height);
  const [x0, y0, x1, y1] = tf.bounds;
  ctx.fillStyle = '#d6eaf8';
  ctx.fillRect(tf.x(x0), tf.y(y1), (x1 - x0) * tf.scale, (y1 - y0) * tf.scale);
  // The part of the map on the canvas: grid every "nice" number of metres over it,
  // labelled along its left and bottom edges.
  const [cx0, cy1] = tf.toWorld(0, 0), [cx1, cy0] = tf.toWorld(width, height);
  const vx0 = Math.max(x0, cx0), vx1 = Math.min(x1, cx1), vy0 = Math.max(y0, cy0), vy1 = Math.min(y1, cy1);
  if (vx1 > vx0 && vy1 > vy0) {
    const step = niceStep(Math.max(vx1 - vx0, vy1 - vy0), 8);
    const digits = step < 1 ? Math.ceil(-Math.log10(step)) : 0;
    ctx.font = `${11 * ratio}px system-ui, sans-serif`;
    ctx.fillStyle = '#34495e';
    ctx.strokeStyle = 'rgba(52, 73, 94, 0.18)';
    ctx.lineWidth = 1;
    const labelY = Math.min(tf.y(vy0) + 3 * ratio, height - 14 * ratio);
    const labelX = Math.max(tf.x(vx0) - 3 * ratio, 30 * ratio);
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    for (let k = Math.ceil(vx0 / step); k * step <= vx1; ++k) {
      const gx = k * step;
      ctx.beginPath(); ctx.moveTo(tf.x(gx), tf.y(vy0)); ctx.lineTo(tf.x(gx), tf.y(vy1)); ctx.stroke();
      ctx.fillText(gx.toFixed(digits), tf.x(gx), labelY);
    }
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    for (let k = Math.ceil(vy0 / step); k * step <= vy1; ++k) {
      const gy = k * step;
      ctx.beginPath(); ctx.moveTo(tf.x(vx0), tf.y(gy)); ctx.lineTo(tf.x(vx1), tf.y(gy)); ctx.stroke();
      ctx.fillText(gy.toFixed(digits), labelX, tf.y(gy));
    }
  }
  ctx.textAlign = 'left';
  ctx.textBaseline = 'bottom';
  ctx.fillStyle = '#34495e';
  ctx.fillText('x east, y north, m' + (zoom.k !== 1 ? `  (zoom x${zoom.k.toFixed(1)})` : ''),
    Math.max(tf.x(x0), 4 * ratio), Math.max(tf.y(y1) - 2 * ratio, 14 * ratio));
  ctx.strokeStyle = '#34495e';
  ctx.strokeRect(tf.x(x0), tf.y(y1), (x1 - x0) * tf.scale, (y1 - y0) * tf.scale);
  if (!run.map) return;
  if ($('showExpanded').checked) {
    for (const s of run.map.planning) drawShape(ctx, tf, s, 'rgba(245, 176, 65, 0.45)', '#ca6f1e', true);
  }
  for (const s of run.map.true) drawShape(ctx, tf, s, '#6e4b3a', '#3e2723', false);
}

function drawBoat(ctx, x, y, heading, length, fill) {
  ctx.save();
  ctx.translate(x, y);
  ctx.rotate(-heading);  // heading counter-clockwise from east; canvas y points down
  ctx.beginPath();
  ctx.moveTo(length * 0.6, 0);
  ctx.lineTo(-length * 0.4, length * 0.32);
  ctx.lineTo(-length * 0.25, 0);
  ctx.lineTo(-length * 0.4, -length * 0.32);
  ctx.closePath();
  ctx.fillStyle = fill;
  ctx.fill();
  ctx.lineWidth = 1.2;
  ctx.strokeStyle = '#17202a';
  ctx.stroke();
  ctx.restore();
}

function drawMap(index) {
  const ctx = mapCanvas.getContext('2d');
  const resized = resizeCanvas(mapCanvas);
  const width = mapCanvas.width, height = mapCanvas.height;
  if (resized || staticLayer.dirty || !transform) {
    transform = makeTransform(width, height);
    drawStatic(transform, width, height);
    staticLayer.dirty = false;
  }
  const tf = transform;
  const ratio = window.devicePixelRatio || 1;
  ctx.drawImage(staticLayer.canvas, 0, 0);
  if (index < 0) {
    ctx.fillStyle = '#34495e';
    ctx.font = `${15 * ratio}px system-ui, sans-serif`;
    ctx.textAlign = 'center';
    ctx.fillText('waiting for the run to start…', width / 2, height / 2);
    return;
  }
  const frame = run.frames[index];
  const t = frame.t;

  if ($('showTrails').checked) {
    // At most ~1500 points per trail, whatever the run's length.
    const stride = Math.max(1, Math.floor(index / 1500));
    const trail = (pick, colour, widthPx) => {
      ctx.beginPath();
      let started = false;
      for (let i = 0; i <= index; i += (i + stride > index && i !== index ? index - i : stride)) {
        const p = pick(run.frames[i]);
        if (!p) continue;
        if (started) ctx.lineTo(tf.x(p.x), tf.y(p.y)); else { ctx.moveTo(tf.x(p.x), tf.y(p.y)); started = true; }
      }
      ctx.strokeStyle = colour;
      ctx.lineWidth = widthPx * ratio;
      ctx.stroke();
    };
    trail((f) => f.target, TARGET_COLOUR, 1.6);
    for (const id of run.vesselIds) trail((f) => f.vessels.find((v) => v.id === id), colourOf(id), 1.6);
  }

  if ($('showPaths').checked) {
    ctx.setLineDash([6 * ratio, 4 * ratio]);
    for (const id of run.vesselIds) {
      const path = pathAt(id, t);
      if (!path || path.pts.length < 2) continue;
      ctx.beginPath();
      path.pts.forEach((p, i) => (i ? ctx.lineTo(tf.x(p[0]), tf.y(p[1])) : ctx.moveTo(tf.x(p[0]), tf.y(p[1]))));
      ctx.strokeStyle = colourOf(id);
      ctx.globalAlpha = 0.8;
      ctx.lineWidth = 1.3 * ratio;
      ctx.stroke();
      ctx.globalAlpha = 1;
    }
    ctx.setLineDash([]);
  }

  const hunt = frame.hunt;
  const textBoxes = [];  // texts drawn before the labels, which the labels keep clear of
  if ($('showFormation').checked && hunt) {
    ctx.strokeStyle = '#7d3c98';
    ctx.lineWidth = 1.5 * ratio;
    ctx.setLineDash([4 * ratio, 3 * ratio]);
    if (hunt.r > 0) {
      ctx.beginPath();
      ctx.arc(tf.x(hunt.cx), tf.y(hunt.cy), hunt.r * tf.scale, 0, 2 * Math.PI);
      ctx.stroke();
      ctx.fillStyle = '#7d3c98';
      ctx.font = `${11 * ratio}px system-ui, sans-serif`;
      ctx.textAlign = 'left';
      const text = `R = ${hunt.r.toFixed(1)} m`, tx = tf.x(hunt.cx + hunt.r) + 4 * ratio, ty = tf.y(hunt.cy);
      ctx.textBaseline = 'alphabetic';
      ctx.fillText(text, tx, ty);
      textBoxes.push({ x: tx, y: ty - 11 * ratio, w: ctx.measureText(text).width, h: 13 * ratio });
    }
    if (hunt.phase === 2 && frame.points.length > 1) {
      // The U-shaped array: the virtual points in slot order.
      const pts = [...frame.points].sort((a, b) => a.slot - b.slot);
      ctx.beginPath();
      pts.forEach((p, i) => (i ? ctx.lineTo(tf.x(p.x), tf.y(p.y)) : ctx.moveTo(tf.x(p.x), tf.y(p.y))));
      ctx.stroke();
    }
    ctx.setLineDash([]);
  }

  if ($('showPoints').checked) {
    for (const p of frame.points) {
      const v = frame.vessels.find((w) => w.id === p.id);
      const px = tf.x(p.x), py = tf.y(p.y), r = 5 * ratio;
      if (v) {
        ctx.beginPath();
        ctx.moveTo(tf.x(v.x), tf.y(v.y));
        ctx.lineTo(px, py);
        ctx.strokeStyle = colourOf(p.id);
        ctx.globalAlpha = 0.5;
        ctx.lineWidth = 1 * ratio;
        ctx.stroke();
        ctx.globalAlpha = 1;
      }
      ctx.beginPath();
      ctx.moveTo(px, py - r); ctx.lineTo(px + r, py); ctx.lineTo(px, py + r); ctx.lineTo(px - r, py); ctx.closePath();
      ctx.fillStyle = 'white';
      ctx.fill();
      ctx.lineWidth = 2 * ratio;
      ctx.strokeStyle = colourOf(p.id);
      ctx.stroke();
    }
  }

  const boat = 16 * ratio;
  const labels = new LabelPlacer(ctx, ratio);
  const boats = [];
  if (frame.target) boats.push({ x: tf.x(frame.target.x), y: tf.y(frame.target.y), text: 'target' });
  for (const v of frame.vessels) {
    boats.push({ x: tf.x(v.x), y: tf.y(v.y), text: `USV ${v.id}` + (v.s === 1 ? ' (collided)' : v.s === 2 ? ' (lost)' : '') });
  }
  for (const b of boats) labels.avoid(b.x - boat * 0.6, b.y - boat * 0.6, boat * 1.2, boat * 1.2);
  for (const t of textBoxes) labels.avoid(t.x, t.y, t.w, t.h);
  if (frame.target) {
    const tg = frame.target;
    if (tg.ev) {
      ctx.beginPath();
      ctx.arc(tf.x(tg.x), tf.y(tg.y), boat * 0.9, 0, 2 * Math.PI);
      ctx.strokeStyle = TARGET_COLOUR;
      ctx.lineWidth = 1.5 * ratio;
      ctx.stroke();
    }
    drawBoat(ctx, tf.x(tg.x), tf.y(tg.y), tg.h, boat * 1.1, TARGET_COLOUR);
  }
  for (const v of frame.vessels) {
    const fill = v.s === 0 || v.s === 3 ? colourOf(v.id) : '#95a5a6';  // collided / lost: grey
    drawBoat(ctx, tf.x(v.x), tf.y(v.y), v.h, boat, fill);
  }
  for (const b of boats) labels.place(b.text, b.x, b.y);
  view.labelBoxes = labels.placed.map((p) => ({ text: p.text, x: p.x, y: p.y, w: p.w, h: p.h }));
}

// Labels beside their boats, each at the first of a ring of places round the boat that
// overlaps no label or boat placed before (else the least covered one), with a thin line
// back to the boat when it sits further out.
class LabelPlacer {
  constructor(ctx, ratio) {
    this.ctx = ctx;
    this.ratio = ratio;
    this.placed = [];
    this.obstacles = [];
    ctx.font = `600 ${11 * ratio}px system-ui, sans-serif`;
  }

  avoid(x, y, w, h) { this.obstacles.push({ x, y, w, h }); }

  static overlap(a, b) {
    const w = Math.min(a.x + a.w, b.x + b.w) - Math.max(a.x, b.x);
    const h = Math.min(a.y + a.h, b.y + b.h) - Math.max(a.y, b.y);
    return w > 0 && h > 0 ? w * h : 0;
  }

  place(text, bx, by) {
    const r = this.ratio, ctx = this.ctx;
    ctx.font = `600 ${11 * r}px system-ui, sans-serif`;
    const w = ctx.measureText(text).width + 4 * r, h = 14 * r;
    const near = 10 * r, far = 24 * r;  // just off the boat (its box reaches 9.6 px), and further out
    const spots = [];
    for (const d of [near, far, far + h]) {
      spots.push([bx + d, by - d / 2 - h], [bx + d, by + d / 2], [bx - d - w, by - d / 2 - h], [bx - d - w, by + d / 2],
        [bx - w / 2, by - d - h], [bx - w / 2, by + d]);
    }
    let best = null;
    spots.forEach(([x, y], ring) => {
      if (best && best.covered === 0) return;
      const box = { x, y, w, h };
      let covered = 0;
      for (const o of this.placed) covered += LabelPlacer.overlap(box, o);
      for (const o of this.obstacles) covered += LabelPlacer.overlap(box, o);
      if (!best || covered < best.covered) best = { box, covered, far: ring >= 6 };
    });
    const { x, y } = best.box;
    if (best.far) {
      ctx.beginPath();
      ctx.moveTo(bx, by);
      ctx.lineTo(Math.max(x, Math.min(bx, x + w)), Math.max(y, Math.min(by, y + h)));
      ctx.strokeStyle = 'rgba(23, 32, 42, 0.6)';
      ctx.lineWidth = 1 * r;
      ctx.stroke();
    }
    ctx.textAlign = 'left';
    ctx.textBaseline = 'middle';
    ctx.lineWidth = 3 * r;
    ctx.strokeStyle = 'rgba(255, 255, 255, 0.85)';
    ctx.strokeText(text, x + 2 * r, y + h / 2);
    ctx.fillStyle = '#17202a';
    ctx.fillText(text, x + 2 * r, y + h / 2);
    this.placed.push({ text, x, y, w, h });
  }
}

// ---- the distance chart ---------------------------------------------------------------------

const chartCanvas = $('chart');
const chart = { dirty: true };

function drawChart(index) {
  resizeCanvas(chartCanvas);
  const ctx = chartCanvas.getContext('2d');
  const ratio = window.devicePixelRatio || 1;
  const W = chartCanvas.width, H = chartCanvas.height;
  const left = 46 * ratio, right = 10 * ratio, top = 18 * ratio, bottom = 30 * ratio;
  ctx.fillStyle = 'white';
  ctx.fillRect(0, 0, W, H);
  const frames = run.frames;
  const kind = $('distanceKind').value;
  const tMax = Math.max(1, lastTime());
  let dMax = 1;
  for (const f of frames) {
    if (!f.target) continue;
    for (const v of f.vessels) dMax = Math.max(dMax, distance(v, f.target, kind));
  }
  const yStep = niceStep(dMax, 5);
  dMax = Math.ceil(dMax / yStep) * yStep;
  const xStep = niceStep(tMax, 6);
  const X = (t) => left + (t / tMax) * (W - left - right);
  const Y = (d) => H - bottom - (d / dMax) * (H - top - bottom);

  // Phase bands along the top, so that distances read against the hunt's phases.
  let start = 0;
  for (let i = 1; i <= frames.length; ++i) {
    const phase = (f) => (f && f.hunt ? f.hunt.phase : 0);
    if (i === frames.length || phase(frames[i]) !== phase(frames[start])) {
      ctx.fillStyle = PHASE_COLOURS[phase(frames[start])] || '#eee';
      ctx.globalAlpha = 0.35;
      ctx.fillRect(X(frames[start].t), top, X(frames[i - 1].t) - X(frames[start].t) + 1, H - top - bottom);
      ctx.globalAlpha = 1;
      start = i;
    }
  }
  ctx.strokeStyle = '#d5d8dc';
  ctx.fillStyle = '#34495e';
  ctx.font = `${10 * ratio}px system-ui, sans-serif`;
  ctx.lineWidth = 1;
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  for (let d = 0; d <= dMax + 1e-9; d += yStep) {
    ctx.beginPath(); ctx.moveTo(left, Y(d)); ctx.lineTo(W - right, Y(d)); ctx.stroke();
    ctx.fillText(String(Math.round(d)), left - 4 * ratio, Y(d));
  }
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  for (let t = 0; t <= tMax + 1e-9; t += xStep) ctx.fillText(String(Math.round(t)), X(t), H - bottom + 3 * ratio);
  ctx.fillText('sim time, s', (left + W - right) / 2, H - bottom + 15 * ratio);
  ctx.save();
  ctx.translate(11 * ratio, (top + H - bottom) / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.fillText(kind === 'euclidean' ? 'distance, m' : 'd (Eq. 25), m', 0, -6 * ratio);
  ctx.restore();

  const stride = Math.max(1, Math.floor(frames.length / (W - left - right)));
  for (const id of run.vesselIds) {
    ctx.beginPath();
    let started = false;
    for (let i = 0; i < frames.length; i += stride) {
      const f = frames[i], v = f.vessels.find((w) => w.id === id);
      if (!v || !f.target) continue;
      const x = X(f.t), y = Y(distance(v, f.target, kind));
      if (started) ctx.lineTo(x, y); else { ctx.moveTo(x, y); started = true; }
    }
    ctx.strokeStyle = colourOf(id);
    ctx.lineWidth = 1.5 * ratio;
    ctx.stroke();
  }
  if (index >= 0) {
    ctx.strokeStyle = '#17202a';
    ctx.setLineDash([3 * ratio, 3 * ratio]);
    ctx.beginPath(); ctx.moveTo(X(frames[index].t), top); ctx.lineTo(X(frames[index].t), H - bottom); ctx.stroke();
    ctx.setLineDash([]);
  }
  ctx.strokeStyle = '#34495e';
  ctx.strokeRect(left, top, W - left - right, H - top - bottom);
}

// ---- panels and controls ----------------------------------------------------------------------

function buildLegend() {
  const items = run.vesselIds.map((id) => `<div><span class="swatch" style="background:${colourOf(id)}"></span> USV ${id} (trail, dashed: planned path, ◇ virtual point)</div>`);
  items.push(`<div><span class="swatch" style="background:${TARGET_COLOUR}"></span> target (ring: evading)</div>`);
  items.push('<div><span class="swatch" style="background:#6e4b3a"></span> true obstacle</div>');
  items.push('<div><span class="swatch" style="background:rgba(245,176,65,0.6);outline:1px dashed #ca6f1e"></span> expanded obstacle (Eq. 4 + margin)</div>');
  items.push('<div><span class="swatch" style="border:2px dashed #7d3c98"></span> U-array / encircling or capture circle</div>');
  $('legend').innerHTML = items.join('');
}

function updatePanels(index) {
  const frame = index >= 0 ? run.frames[index] : null;
  $('simTime').textContent = frame ? `${frame.t.toFixed(1)} s` : '-';
  const speedUp = index >= 0 ? speedUpAt(index) : null;
  let speedText = speedUp === null ? '-' : `x${speedUp.toFixed(1)}`;
  if (!view.following && run.frames.length) speedText += ` (playback ${view.playing ? 'x' + view.speed : 'paused'})`;
  $('speedUp').textContent = speedText;
  $('phase').textContent = frame && frame.hunt ? PHASES[frame.hunt.phase] || String(frame.hunt.phase) : '-';
  if (frame && frame.status) {
    const s = frame.status;
    let outcome = OUTCOMES[s.outcome] || String(s.outcome);
    if (s.capture !== null && s.capture >= 0) outcome += ` at ${s.capture.toFixed(1)} s`;
    if (s.collisions) outcome += `, ${s.collisions} collision(s)`;
    $('outcome').textContent = outcome;
    $('nearest').textContent = s.dmin === null ? '-' : `${s.dmin.toFixed(1)} m`;
  }
  const kind = $('distanceKind').value;
  $('distanceHead').textContent = kind === 'euclidean' ? 'distance (Euclidean)' : 'distance (Eq. 25, Manhattan)';
  const rows = frame ? frame.vessels.map((v) => {
    const d = frame.target ? distance(v, frame.target, kind).toFixed(1) + ' m' : '-';
    return `<tr><td><span class="swatch" style="background:${colourOf(v.id)}"></span></td><td>USV ${v.id}</td>` +
      `<td>${VESSEL_STATUS[v.s] || v.s}</td><td>${v.u.toFixed(1)} m/s</td><td>${d}</td></tr>`;
  }) : [];
  const body = rows.join('');
  const tbody = $('vessels').tBodies[0];
  if (tbody.innerHTML !== body) tbody.innerHTML = body;

  const slider = $('slider');
  slider.max = lastTime().toFixed(1);
  if (document.activeElement !== slider || view.following) slider.value = (frame ? frame.t : 0).toFixed(1);
  $('sliderTime').textContent = `${(frame ? frame.t : 0).toFixed(1)} / ${lastTime().toFixed(1)} s`;
  $('playPause').textContent = view.playing && !view.following ? 'Pause' : 'Play';
  const live = $('live');
  live.classList.toggle('following', view.following);
  live.disabled = run.info !== null && run.info.mode === 'replay';
}

function play() {
  if (view.following) view.t = lastTime();
  if (view.t >= lastTime()) view.t = 0;  // replay from the start
  view.following = false;
  view.playing = true;
}

function pause() {
  if (view.following) view.t = lastTime();
  view.following = false;
  view.playing = false;
}

function seek(t) {
  view.following = false;
  view.t = Math.max(0, Math.min(lastTime(), t));
}

$('playPause').addEventListener('click', () => (view.playing && !view.following ? pause() : play()));
$('live').addEventListener('click', () => { view.following = true; view.playing = false; });
$('speed').addEventListener('change', (e) => { view.speed = Number(e.target.value); });
$('slider').addEventListener('input', (e) => seek(Number(e.target.value)));
$('distanceKind').addEventListener('change', () => { chart.dirty = true; });
for (const id of ['showExpanded']) $(id).addEventListener('change', () => { staticLayer.dirty = true; });
document.addEventListener('keydown', (e) => {
  if (e.code === 'Space' && e.target.tagName !== 'SELECT') { e.preventDefault(); $('playPause').click(); }
});
window.addEventListener('resize', () => { staticLayer.dirty = true; });
$('fitHunt').addEventListener('click', fitHunt);
$('fitMap').addEventListener('click', fitMap);

// Zoom about the pointer: the world point under it stays put.
mapCanvas.addEventListener('wheel', (e) => {
  e.preventDefault();
  if (!transform) return;
  const ratio = window.devicePixelRatio || 1;
  const rect = mapCanvas.getBoundingClientRect();
  const px = (e.clientX - rect.left) * ratio, py = (e.clientY - rect.top) * ratio;
  const [wx, wy] = transform.toWorld(px, py);
  const k = Math.max(ZOOM_MIN, Math.min(ZOOM_MAX, zoom.k * Math.exp(-e.deltaY * 0.0015)));
  const scale = transform.fit * k;
  setZoom(k, wx - (px - transform.width / 2) / scale, wy + (py - transform.height / 2) / scale);
}, { passive: false });

// Drag to pan.
let drag = null;
mapCanvas.addEventListener('pointerdown', (e) => {
  if (!transform) return;
  const [cx, cy] = transform.toWorld(transform.width / 2, transform.height / 2);
  drag = { x: e.clientX, y: e.clientY, cx, cy };
  mapCanvas.setPointerCapture(e.pointerId);
  mapCanvas.classList.add('dragging');
});
mapCanvas.addEventListener('pointermove', (e) => {
  if (!drag || !transform) return;
  const ratio = window.devicePixelRatio || 1;
  setZoom(zoom.k, drag.cx - ((e.clientX - drag.x) * ratio) / transform.scale, drag.cy + ((e.clientY - drag.y) * ratio) / transform.scale);
});
const endDrag = () => { drag = null; mapCanvas.classList.remove('dragging'); };
mapCanvas.addEventListener('pointerup', endDrag);
mapCanvas.addEventListener('pointercancel', endDrag);
mapCanvas.addEventListener('dblclick', fitMap);
view.speed = Number($('speed').value);

function render(now) {
  advance(now);
  const index = view.following ? run.frames.length - 1 : frameIndexAt(view.t);
  view.shown = index >= 0 ? run.frames[index] : null;
  drawMap(index);
  drawChart(index);
  updatePanels(index);
  requestAnimationFrame(render);
}

// For tests and the console: what is shown, and the controls.
window.usvViewer = {
  info: () => run.info,
  mapLoaded: () => run.map !== null,
  frameCount: () => run.frames.length,
  latest: () => (run.frames.length ? run.frames[run.frames.length - 1] : null),
  shown: () => view.shown,
  ended: () => run.ended,
  following: () => view.following,
  playing: () => view.playing,
  pathCount: () => [...run.pathsByVessel.values()].reduce((n, list) => n + list.length, 0),
  play, pause, seek,
  setSpeed: (s) => { view.speed = s; },
  // The view: zoom factor over the whole map, the world point at the centre, where a
  // world point is drawn (CSS pixels of the map canvas), and the labels' boxes (canvas px).
  zoom: () => ({ k: zoom.k, centre: transform ? transform.toWorld(transform.width / 2, transform.height / 2) : null }),
  toCanvas: (x, y) => {
    const ratio = window.devicePixelRatio || 1;
    return transform ? [transform.x(x) / ratio, transform.y(y) / ratio] : null;
  },
  labelBoxes: () => view.labelBoxes || [],
  fitHunt, fitMap,
};

buildLegend();
connect();
requestAnimationFrame(render);
