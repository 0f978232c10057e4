#!/usr/bin/env bash
# The default hunt goes through the paper's phases, and usv_plot writes its figures: the SVG
# files parse and hold one track per vessel (and the target), the obstacles (true and
# expanded, clipped to the map's frame, the expanded ones outlined), axes with units and a
# legend without phases of one tick; with --at one panel per moment with the U array or the
# circle of that moment; PNGs come along when rsvg-convert is installed. Without run.db the
# figures come from trajectory.csv and the scenario. Bad input is refused with the file or
# flag named, by usv_plot and by usv_viewer (a folder without run.db, a port in use).
source "$(dirname "$0")/lib.sh"

run_dir=$scratch/run
"$run_sh" "$source_dir/deploy/scenarios/default.yaml" --out "$run_dir" --domain 14 >"$scratch/run.log" 2>&1 ||
  fail "run.sh exited $?: $(tail -n 5 "$scratch/run.log")"
# The paper's phases: the U-shaped ambush is laid and held for a while (pre-form), then the
# encircling and the capture circles; not capture from the first tick.
python3 - "$run_dir/result.json" <<'PY' || fail "the default hunt does not go through the paper's phases: $(json "$run_dir/result.json" 'r["phase_changes"]')"
import json, sys
r = json.load(open(sys.argv[1]))
phases = [p["phase"] for p in r["phase_changes"]]
times = [p["sim_time_s"] for p in r["phase_changes"]]
assert r["outcome"] == "captured", r["outcome"]
assert phases[:3] == ["pre_form", "encircle", "capture"], phases
assert times[1] - times[0] >= 10.0, f"pre-form lasted {times[1] - times[0]} s"
assert times[2] - times[1] >= 1.0, f"encircle lasted {times[2] - times[1]} s"
PY
pass "the default hunt: $(json "$run_dir/result.json" '", ".join("%s at %g s" % (p["phase"], p["sim_time_s"]) for p in r["phase_changes"])'), captured at $(json "$run_dir/result.json" 'r["capture_time_s"]') s"

check_figures() {  # check_figures DIR EXPECT_PHASES
  python3 - "$1" "$2" <<'PY'
import sys, xml.etree.ElementTree as ET
folder, expect_phases = sys.argv[1], sys.argv[2] == "1"
ns = {"s": "http://www.w3.org/2000/svg"}
def load(name):
    root = ET.parse(f"{folder}/{name}").getroot()  # raises on malformed XML
    assert root.tag == "{http://www.w3.org/2000/svg}svg", root.tag
    assert root.get("width").endswith("pt") and 240 <= float(root.get("width")[:-2]) <= 260, "not one column wide"
    return root
def group(root, gid):
    g = root.find(f".//s:g[@id='{gid}']", ns)
    assert g is not None, f"no group {gid}"
    return g
def texts(g):
    return [t.text for t in g.iter("{http://www.w3.org/2000/svg}text")]

def clipped(root, gid, clip="map-frame"):
    g = group(root, gid)
    assert g.get("clip-path") == f"url(#{clip})", f"{gid} is not clipped to the frame: {g.get('clip-path')}"
    return g

m = load("trajectory.svg")
assert m.find(".//s:clipPath[@id='map-frame']", ns) is not None, "no clip path for the map frame"
for gid in ("obstacles-true", "obstacles-expanded", "tracks", "circles"):
    clipped(m, gid)
outlines = [p for p in group(m, "obstacles-expanded").iter("{http://www.w3.org/2000/svg}path") if p.get("class") == "outline"]
assert len(outlines) == 6 and all(p.get("stroke-dasharray") for p in outlines), "expanded obstacles are outlined dashed"
titles = [t for t in m.iter("{http://www.w3.org/2000/svg}text") if t.get("class") == "title"]
assert titles, "no title"
width = float(m.get("width")[:-2])
for t in titles:
    # A rough upper bound of DejaVu Sans bold at the title's size: 0.7 em per character.
    assert float(t.get("x")) + 0.7 * float(t.get("font-size")) * len(t.text) <= width * 1.12, f"title too long: {t.text}"
tracks = group(m, "tracks").findall("s:polyline", ns)
ids = sorted(t.get("id") for t in tracks)
assert ids == ["track-target", "track-usv-1", "track-usv-2", "track-usv-3"], ids
for t in tracks:
    assert len(t.get("points").split()) > 100, f"{t.get('id')} has few points"
assert len(list(group(m, "obstacles-true"))) == 6, "true obstacles"
assert len(list(group(m, "obstacles-expanded"))) == 6, "expanded obstacles"
axes = texts(group(m, "axes"))
assert "x (east), m" in axes and "y (north), m" in axes, axes
assert sum(1 for t in group(m, "axes").iter() if t.get("class") == "tick x") >= 4, "x ticks"
legend = texts(group(m, "legend"))
for want in ("USV 1", "USV 2", "USV 3", "target", "obstacle", "expanded (Eq. 4 + margin)"):
    assert want in legend, (want, legend)

for name, title in (("distance.svg", "d = |dx| + |dy|, m"), ("distance_euclidean.svg", "distance, m")):
    c = load(name)
    series = group(c, "series").findall("s:polyline", ns)
    assert sorted(s.get("id") for s in series) == ["distance-usv-1", "distance-usv-2", "distance-usv-3"], name
    axes = texts(group(c, "axes"))
    assert "time, s" in axes and title in axes, (name, axes)
    bands = list(group(c, "bands"))
    assert (len(bands) > 0) == expect_phases, f"{name}: {len(bands)} phase bands"
    legend = texts(group(c, "legend"))
    if expect_phases:
        for want in ("pre-form (U-array)", "encircle", "capture"):
            assert want in legend, (name, want, legend)

if expect_phases:
    p = load("trajectory_at.svg")
    panels = [g for g in p.iter("{http://www.w3.org/2000/svg}g") if g.get("class") == "panel"]
    assert len(panels) == 4, f"{len(panels)} panels for --at 15,30,42,55"
    captions = [" ".join(t.text for t in g.iter("{http://www.w3.org/2000/svg}text") if t.get("class") == "caption") for g in panels]
    for k, (caption, when, phase) in enumerate(zip(captions, ("15", "30", "42", "55"), ("pre-form", "pre-form", "encircle", "encircle"))):
        assert caption.startswith(f"({'abcd'[k]}) {when}") and phase in caption, caption
    for k, g in enumerate(panels, 1):
        assert p.find(f".//s:clipPath[@id='p{k}-map-frame']", ns) is not None, f"panel {k}: no clip path"
        tracks = group(p, f"p{k}-tracks")
        assert tracks.get("clip-path") == f"url(#p{k}-map-frame)", f"panel {k}: tracks not clipped"
        ids = sorted(t.get("id") for t in tracks.findall("s:polyline", ns) if t.get("id"))
        assert ids == [f"p{k}-track-target"] + [f"p{k}-track-usv-{i}" for i in (1, 2, 3)], ids
        dots = [c for c in tracks.iter("{http://www.w3.org/2000/svg}circle") if c.get("class") == "vertex"]
        circles = list(group(p, f"p{k}-circles"))
        if k <= 2:
            assert len(dots) == 3, f"panel {k} (pre-form): {len(dots)} virtual points of the U array"
        else:
            assert len(circles) == 1 and not dots, f"panel {k} (encircle): {len(circles)} circle(s), {len(dots)} points"
    legend = texts(group(p, "legend"))
    for want in ("USV 1", "target", "U array (virtual points)", "formation circle", "expanded (Eq. 4 + margin)"):
        assert legend.count(want) == 1, (want, legend)
print("figures parse and hold their elements")
PY
}

"$bin_dir/usv_plot" "$run_dir" --at 15,30,42,55 >"$scratch/plot.log" 2>&1 || fail "usv_plot exited $?: $(cat "$scratch/plot.log")"
check_figures "$run_dir" 1 || fail "figures of the recorded run"
if command -v rsvg-convert >/dev/null; then
  for f in trajectory trajectory_at distance distance_euclidean; do
    [[ "$(head -c 8 "$run_dir/$f.png" | od -An -tx1 | tr -d ' \n')" == 89504e470d0a1a0a ]] || fail "$f.png is not a PNG"
  done
fi
pass "usv_plot: figures of the recorded run"

# Without the log: trajectory.csv and the scenario.
mkdir -p "$scratch/csv_only"
cp "$run_dir/trajectory.csv" "$run_dir/result.json" "$scratch/csv_only/"
(cd "$source_dir" && "$bin_dir/usv_plot" "$scratch/csv_only" --no-png --out "$scratch/csv_figures") >"$scratch/plot2.log" 2>&1 ||
  fail "usv_plot without run.db exited $?: $(cat "$scratch/plot2.log")"
check_figures "$scratch/csv_figures" 0 || fail "figures from trajectory.csv"
pass "usv_plot: figures from trajectory.csv and the scenario"

status=0
"$bin_dir/usv_plot" "$scratch/nowhere" >/dev/null 2>"$scratch/err" || status=$?
[[ $status -eq 1 ]] && grep -q "nowhere" "$scratch/err" || fail "a missing folder: status $status, $(cat "$scratch/err")"
mkdir -p "$scratch/junk" && echo "not sqlite" >"$scratch/junk/run.db"
status=0
"$bin_dir/usv_plot" "$scratch/junk" >/dev/null 2>"$scratch/err" || status=$?
[[ $status -eq 1 ]] && grep -q "run.db" "$scratch/err" || fail "a junk run.db: status $status, $(cat "$scratch/err")"
status=0
"$bin_dir/usv_plot" "$run_dir" --at soon >/dev/null 2>"$scratch/err" || status=$?
[[ $status -eq 2 ]] && grep -q -- "--at" "$scratch/err" || fail "a bad --at: status $status, $(cat "$scratch/err")"
status=0
"$bin_dir/usv_plot" "$run_dir" --at 10,9999 >/dev/null 2>"$scratch/err" || status=$?
[[ $status -eq 2 ]] && grep -q -- "--at 9999 s is after the end of the run" "$scratch/err" || fail "--at after the end: status $status, $(cat "$scratch/err")"
for crop in "1,2,3" "0,0,-5,10" "west"; do
  status=0
  "$bin_dir/usv_plot" "$run_dir" --at 10 --crop "$crop" >/dev/null 2>"$scratch/err" || status=$?
  [[ $status -eq 2 ]] && grep -q -- "--crop" "$scratch/err" || fail "--crop $crop: status $status, $(cat "$scratch/err")"
done
"$bin_dir/usv_plot" "$run_dir" --at 10 --crop=-100,0,300,400 --no-png --out "$scratch/cropped" >/dev/null 2>&1 ||
  fail "--crop with a box failed"
grep -q 'id="p1-map-frame"' "$scratch/cropped/trajectory_at.svg" || fail "--crop box: no panel"
pass "usv_plot refuses bad input with the file or flag named"

# usv_viewer: a folder without run.db is refused at once (no waiting for a recorder that
# never comes), and a port in use names run.sh's --view-port.
for dir in "$scratch/csv_only" "$scratch/nowhere"; do
  status=0
  timeout 20 "$bin_dir/usv_viewer" --run "$dir" --port 0 >/dev/null 2>"$scratch/err" || status=$?
  [[ $status -eq 1 ]] && grep -q "$dir" "$scratch/err" || fail "usv_viewer --run $dir: status $status, $(cat "$scratch/err")"
done
grep -q -- "--no-record" <("$bin_dir/usv_viewer" --run "$scratch/csv_only" 2>&1) || fail "usv_viewer does not say why a run has no run.db"
python3 -c "
import socket, sys, time
s = socket.socket(); s.bind(('127.0.0.1', 0)); s.listen()
print(s.getsockname()[1], flush=True)
time.sleep(60)" >"$scratch/port" &
holder=$!
kill_at_exit "$holder"
for _ in $(seq 100); do [[ -s "$scratch/port" ]] && break; sleep 0.1; done
status=0
timeout 20 "$bin_dir/usv_viewer" --run "$run_dir" --port "$(cat "$scratch/port")" >/dev/null 2>"$scratch/err" || status=$?
[[ $status -eq 1 ]] && grep -q -- "--view-port" "$scratch/err" || fail "a port in use: status $status, $(cat "$scratch/err")"
kill "$holder"
pass "usv_viewer refuses a folder without run.db at once and names --view-port for a port in use"
