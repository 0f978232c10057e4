#!/usr/bin/env bash
# usv_plot writes the paper's figures of a finished run: the SVG files parse and hold one
# track per vessel (and the target), the obstacles (true and expanded), axes with units and
# a legend; PNGs come along when rsvg-convert is installed. Without run.db the figures come
# from trajectory.csv and the scenario. Bad input is refused with the file named.
source "$(dirname "$0")/lib.sh"

run_dir=$scratch/run
"$run_sh" "$source_dir/deploy/scenarios/default.yaml" --out "$run_dir" --domain 14 >"$scratch/run.log" 2>&1 ||
  fail "run.sh exited $?: $(tail -n 5 "$scratch/run.log")"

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

m = load("trajectory.svg")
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
print("figures parse and hold their elements")
PY
}

"$bin_dir/usv_plot" "$run_dir" --at 20,40 >"$scratch/plot.log" 2>&1 || fail "usv_plot exited $?: $(cat "$scratch/plot.log")"
check_figures "$run_dir" 1 || fail "figures of the recorded run"
if command -v rsvg-convert >/dev/null; then
  for f in trajectory distance distance_euclidean; do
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
pass "usv_plot refuses bad input with the file or flag named"
