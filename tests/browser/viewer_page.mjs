// End-to-end check of the viewer page in Debian's chromium, driven by playwright-core.
//   node viewer_page.mjs --mode live|replay --url http://127.0.0.1:PORT/ --out DIR [--ready FILE]
// live:   waits for the page (the viewer may not be up yet), then watches the hunt as it
//         happens: the vessels' positions must change while the run is live; screenshots
//         DIR/live.png (mid-run) and DIR/live-finished.png.
// replay: the finished run plays: pause, slider, speed; the distances are named; wheel zoom,
//         drag, "Fit hunt" and "Whole map"; labels do not overlap; screenshots
//         DIR/replay.png, DIR/replay-end.png and DIR/replay-fit-hunt.png.
// Only pages of 127.0.0.1 are loaded; any other request is refused.
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

const args = Object.fromEntries(
  process.argv.slice(2).reduce((pairs, a, i, all) => (a.startsWith('--') ? [...pairs, [a.slice(2), all[i + 1]]] : pairs), []));
const mode = args.mode;
const url = args.url;
const outDir = args.out;
if (!['live', 'replay'].includes(mode) || !url || !outDir) {
  console.error('usage: node viewer_page.mjs --mode live|replay --url http://127.0.0.1:PORT/ --out DIR [--ready FILE]');
  process.exit(2);
}
if (new URL(url).hostname !== '127.0.0.1') {
  console.error(`refusing ${url}: the viewer is only ever loaded from 127.0.0.1`);
  process.exit(2);
}
fs.mkdirSync(outDir, { recursive: true });

const executablePath = process.env.CHROMIUM || '/usr/lib/chromium/chromium';
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
let failures = 0;
let checks = 0;
function check(ok, what) {
  ++checks;
  if (ok) console.log(`ok: ${what}`);
  else { ++failures; console.error(`FAIL: ${what}`); }
}

const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'usv-chromium-'));
const context = await chromium.launchPersistentContext(profile, {
  executablePath,
  headless: true,
  viewport: { width: 1400, height: 860 },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
try {
  await context.route('**/*', (route) => {
    const host = new URL(route.request().url()).hostname;
    return host === '127.0.0.1' ? route.continue() : route.abort();
  });
  const page = context.pages()[0] || await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  if (args.ready) fs.writeFileSync(args.ready, 'browser up\n');

  // The viewer may still be starting: retry until the page loads.
  const deadline = Date.now() + 60000;
  for (;;) {
    try {
      await page.goto(url, { timeout: 5000 });
      break;
    } catch (e) {
      if (Date.now() > deadline) throw new Error(`the page at ${url} did not load: ${e.message}`);
      await sleep(200);
    }
  }
  await page.waitForFunction(() => window.usvViewer && window.usvViewer.info() !== null, null, { timeout: 30000 });
  const state = () => page.evaluate(() => {
    const v = window.usvViewer, f = v.latest(), s = v.shown();
    return {
      info: v.info(), map: v.mapLoaded(), frames: v.frameCount(), ended: v.ended(), following: v.following(),
      playing: v.playing(), paths: v.pathCount(),
      latest: f && { t: f.t, vessels: f.vessels.map((x) => [x.id, x.x, x.y]), target: f.target && [f.target.x, f.target.y] },
      shown: s && { t: s.t, vessels: s.vessels.map((x) => [x.id, x.x, x.y]) },
      phase: document.getElementById('phase').textContent, simTime: document.getElementById('simTime').textContent,
      mode: document.getElementById('mode').textContent,
    };
  });

  if (mode === 'live') {
    // Watch while the run is live: distinct positions of every vessel.
    const seen = new Map();
    let liveShot = false;
    let liveSamples = 0;
    let s = await state();
    check(s.info.mode === 'live', `the page opened in live mode (${s.info.mode})`);
    const watchUntil = Date.now() + 120000;
    while (!s.ended && Date.now() < watchUntil) {
      if (s.latest) {
        ++liveSamples;
        for (const [id, x, y] of s.latest.vessels) {
          if (!seen.has(id)) seen.set(id, new Set());
          seen.get(id).add(`${x},${y}`);
        }
        // The screenshot (slow on a loaded machine) once every vessel has been seen moving,
        // so that it does not eat the short live window before the movement is sampled.
        const allMoved = seen.size >= 3 && [...seen.values()].every((p) => p.size >= 3);
        if (!liveShot && allMoved && s.frames > 150 && s.paths > 0) {
          await page.screenshot({ path: path.join(outDir, 'live.png') });
          liveShot = true;
          console.log(`live screenshot at sim time ${s.latest.t} s: ${path.join(outDir, 'live.png')}`);
        }
      }
      await sleep(150);
      s = await state();
    }
    check(s.ended, 'the live run ended and the page saw its end');
    // The last frames can arrive together with the end; the page draws them on its next
    // animation frame, so give it a moment before comparing what is shown with the newest.
    const settleUntil = Date.now() + 10000;
    while (!(s.following && s.shown && s.latest && s.shown.t === s.latest.t) && Date.now() < settleUntil) {
      await sleep(100);
      s = await state();
    }
    check(liveSamples >= 3, `sampled the page ${liveSamples} times while the run was live`);
    check(seen.size >= 3, `saw ${seen.size} vessels`);
    for (const [id, positions] of seen) check(positions.size >= 3, `vessel ${id} moved while live: ${positions.size} distinct positions`);
    check(liveShot, 'took a screenshot mid-run');
    check(s.map, 'the map (obstacles) arrived');
    check(s.following && s.shown && s.shown.t === s.latest.t, 'following: the newest frame is drawn');
    check(s.phase !== '-' && s.simTime !== '-', `phase '${s.phase}' and sim time '${s.simTime}' shown`);
    check(s.mode === 'FINISHED', `badge says ${s.mode}`);
    await page.screenshot({ path: path.join(outDir, 'live-finished.png') });
  } else {
    await page.waitForFunction(() => window.usvViewer.ended(), null, { timeout: 30000 });
    // Playback starts once the log is loaded; on a loaded machine that can come a little
    // after the end of the log is known.
    await page.waitForFunction(() => window.usvViewer.playing(), null, { timeout: 10000 }).catch(() => {});
    let s = await state();
    check(s.info.mode === 'replay' && s.mode === 'REPLAY', `replay mode (${s.info.mode}, badge ${s.mode})`);
    check(s.playing && !s.following, 'a replay starts playing');
    // Pause, then move the slider as a user would.
    await page.click('#playPause');
    s = await state();
    check(!s.playing, 'Pause pauses');
    await page.locator('#slider').fill('30');
    await sleep(200);
    s = await state();
    const wanted = await page.evaluate(async () => {
      const frames = await (await fetch('/api/frames')).json();
      let best = frames[0];
      for (const f of frames) if (f.t <= 30) best = f;
      return { t: best.t, vessels: best.vessels.map((x) => [x.id, x.x, x.y]) };
    });
    check(s.shown && Math.abs(s.shown.t - 30) <= 0.11, `the slider moved the replay to t=${s.shown && s.shown.t}`);
    check(JSON.stringify(s.shown.vessels) === JSON.stringify(wanted.vessels), 'the frame shown at t=30 is the recorded one');
    const t0 = s.shown.t;
    await page.selectOption('#speed', '20');
    await page.click('#playPause');
    await sleep(1000);
    s = await state();
    const advanced = s.shown.t - t0;
    check(s.playing && advanced > 8 && advanced < 40, `at 20x it played ${advanced.toFixed(1)} s of sim time in 1 s`);
    await page.click('#playPause');
    await page.screenshot({ path: path.join(outDir, 'replay.png') });

    // The two distances are named: the table's (Eq. 25, Manhattan, by default) and the
    // header's nearest distance (Euclidean).
    const names = await page.evaluate(() => ({
      column: document.getElementById('distanceHead').textContent,
      header: document.querySelector('header').textContent,
    }));
    check(/Eq\. 25/.test(names.column) && /Manhattan/.test(names.column), `the table names its distance: '${names.column}'`);
    check(/nearest USV-target \(Euclidean\)/.test(names.header), 'the header names its distance Euclidean');
    await page.selectOption('#distanceKind', 'euclidean');
    await sleep(100);
    const column = await page.evaluate(() => document.getElementById('distanceHead').textContent);
    check(/Euclidean/.test(column), `the table's column follows the chart's measure: '${column}'`);

    // Zoom and pan: the wheel zooms about the pointer, a drag moves the view.
    const zoomState = () => page.evaluate(() => window.usvViewer.zoom());
    const box = await page.locator('#map').boundingBox();
    const z0 = await zoomState();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.wheel(0, -600);
    await sleep(300);
    const z1 = await zoomState();
    check(z1.k > 1.5 * z0.k, `the wheel zooms in: x${z0.k.toFixed(2)} to x${z1.k.toFixed(2)}`);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2 + 60, { steps: 6 });
    await page.mouse.up();
    await sleep(200);
    const z2 = await zoomState();
    check(z2.centre[0] < z1.centre[0] - 1 && z2.centre[1] > z1.centre[1] + 1,
      `dragging right and down shows what lies west and north: centre (${z1.centre.map(Math.round)}) to (${z2.centre.map(Math.round)})`);

    // "Fit hunt" at the end of the run: every vessel and the target on the canvas, closer
    // than the whole map.
    await page.evaluate(() => window.usvViewer.seek(1e9));
    await page.click('#fitMap');
    await sleep(300);
    // At the whole map the captured vessels sit close together: their labels must not overlap.
    const labels = await page.evaluate(() => window.usvViewer.labelBoxes());
    const overlapping = [];
    for (let i = 0; i < labels.length; ++i) {
      for (let j = i + 1; j < labels.length; ++j) {
        const a = labels[i], b = labels[j];
        if (a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h) overlapping.push(`${a.text}/${b.text}`);
      }
    }
    const shownVessels = (await state()).shown.vessels.length;
    check(labels.length === shownVessels + 1, `a label for every vessel and the target (${labels.length})`);
    check(overlapping.length === 0, `labels do not pile up at the whole map${overlapping.length ? ': ' + overlapping.join(', ') : ''}`);
    await page.screenshot({ path: path.join(outDir, 'replay-end.png') });
    await page.click('#fitHunt');
    await sleep(300);
    const fit = await page.evaluate(() => {
      const v = window.usvViewer, f = v.shown(), c = document.getElementById('map');
      const points = f.vessels.concat(f.target ? [f.target] : []);
      return {
        k: v.zoom().k,
        inside: points.every((p) => {
          const [x, y] = v.toCanvas(p.x, p.y);
          return x >= 0 && y >= 0 && x <= c.clientWidth && y <= c.clientHeight;
        }),
      };
    });
    check(fit.k > 1.5 && fit.inside, `Fit hunt zooms in (x${fit.k.toFixed(1)}) and keeps every vessel and the target in view`);
    await page.screenshot({ path: path.join(outDir, 'replay-fit-hunt.png') });
  }
  check(errors.length === 0, `no script errors on the page${errors.length ? ': ' + errors.join('; ') : ''}`);
} finally {
  await context.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
console.log(`${checks - failures} passed, ${failures} failed`);
process.exit(failures ? 1 : 0);
