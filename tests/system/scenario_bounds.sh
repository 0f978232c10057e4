#!/usr/bin/env bash
# usv_scenario refuses, at once, a scenario for each bound a run could not carry: the IDL's
# sequence and string bounds, the planner's grid size, absurd physical values, hulls that
# overlap at the start, a boundary margin with no water left, and duplicate keys. Each
# message names the file and the key. Every file is checked in well under a second on an
# idle machine; the assert is a loose 5 s so a loaded machine does not fail it.
source "$(dirname "$0")/lib.sh"

base=$source_dir/deploy/scenarios/default.yaml
"$bin_dir/usv_scenario" --scenario "$base" >/dev/null || fail "the shipped default.yaml does not load"

checked=0
refused() {  # refused NAME SCENARIO EXPECTED_TEXT...
  local name=$1 scenario=$2; shift 2
  local out status=0 start_ns end_ns elapsed_ms
  start_ns=$(date +%s%N)
  out=$("$bin_dir/usv_scenario" --scenario "$scenario" 2>&1) || status=$?
  end_ns=$(date +%s%N)
  elapsed_ms=$(((end_ns - start_ns) / 1000000))
  [[ $status -eq 2 ]] || fail "$name: usv_scenario exited $status, expected 2; output: $out"
  for text in "$scenario" "$@"; do
    grep -qF -- "$text" <<<"$out" || fail "$name: message lacks '$text': $out"
  done
  ((elapsed_ms < 5000)) || fail "$name: refused after $elapsed_ms ms (expected well under a second)"
  echo "refused in $elapsed_ms ms: $name: $out"
  checked=$((checked + 1))
}

# Every offending file is written by one Python run (PyYAML's start-up is the slow part).
python3 - "$base" "$scratch" <<'PY'
import math, sys, yaml
base, out = sys.argv[1], sys.argv[2]
edits = {
    'polygon_257': '''s["map"]["obstacles"][0]["polygon"] = [[round(-20 + 30 * math.cos(2 * math.pi * i / 257), 3),
                                        round(190 + 30 * math.sin(2 * math.pi * i / 257), 3)] for i in range(257)]''',
    'obstacles_513': '''s["map"]["obstacles"] += [{"name": f"buoy_{i}", "circle": {"centre": [5000 + 10 * i, 5000], "radius_m": 1}}
                          for i in range(513 - len(s["map"]["obstacles"]))]''',
    'name_129': '''s["name"] = "n" * 129''',
    'obstacle_name_65': '''s["map"]["obstacles"][0]["name"] = "r" * 65''',
    'fleet_65': '''s["vessels"] = [{"id": i + 1, "start": [-440 + 12 * (i % 13), -440 + 10 * (i // 13)]} for i in range(65)]''',
    'grid_too_large': '''s["map"]["bounds"] = {"min": [-100000, -100000], "max": [100000, 100000]}
s["planner"]["resolution_m"] = 1.0''',
    'hull_1e300': '''s["vessel_model"]["length_m"] = 1e300''',
    'target_beam_1e300': '''s["target"]["limits"]["beam_m"] = 1e300''',
    'speed_1e300': '''s["vessel_model"]["max_surge_mps"] = 1e300''',
    'coordinate_1e300': '''s["target"]["start"] = [1e300, 0]''',
    'margin_over_map': '''s.setdefault("simulation", {})["boundary_margin_m"] = 1000''',
    'target_in_margin': '''s["simulation"]["boundary_margin_m"] = 200''',
    'two_vessels_one_spot': '''s["vessels"][1]["start"] = list(s["vessels"][0]["start"])''',
    'vessel_on_target': '''s["vessels"][0]["start"] = list(s["target"]["start"])''',
    'hull_on_rock': '''s["map"]["expansion_coefficient"] = 0
s["map"]["safety_margin_m"] = 0
s["vessels"][0]["start"] = [-90 + 14, -60]
s["vessels"][0]["heading_deg"] = 0''',
    'inside_expanded': '''s["vessels"][2]["start"] = [-90, -40]''',
}
for name, edit in edits.items():
    s = yaml.safe_load(open(base))
    exec(edit)
    yaml.safe_dump(s, open(f"{out}/{name}.yaml", "w"), sort_keys=False)
PY

# ---- bounds of idl/usv.idl ---------------------------------------------------------------
f=$scratch/polygon_257.yaml
refused "polygon over 256 vertices" "$f" "'map.obstacles[0].polygon'" "has 257 points; allowed 3 .. 256"

f=$scratch/obstacles_513.yaml
refused "over 512 obstacles" "$f" "'map.obstacles'" "has 513 entries; allowed 0 .. 512"

f=$scratch/name_129.yaml
refused "scenario name over 128 bytes" "$f" "'name'" "allowed 1 .. 128 bytes"

f=$scratch/obstacle_name_65.yaml
refused "obstacle name over 64 bytes" "$f" "'map.obstacles[0].name'" "allowed 1 .. 64 bytes"

f=$scratch/fleet_65.yaml
refused "over 64 vessels" "$f" "'vessels'" "has 65 entries; allowed 1 .. 64"

# ---- the planner's grid ------------------------------------------------------------------
f=$scratch/grid_too_large.yaml
refused "planner grid over 2^27 cells" "$f" "'planner.resolution_m'" "allowed at most 134217728"

# ---- absurd values -----------------------------------------------------------------------
f=$scratch/hull_1e300.yaml
refused "hull length 1e300" "$f" "'vessel_model.length_m'" "allowed [0.1, 500]"

f=$scratch/target_beam_1e300.yaml
refused "target beam 1e300" "$f" "'target.limits.beam_m'" "allowed [0.1, 100]"

f=$scratch/speed_1e300.yaml
refused "surge speed 1e300" "$f" "'vessel_model.max_surge_mps'" "allowed (0, 100]"

f=$scratch/coordinate_1e300.yaml
refused "coordinate 1e300" "$f" "'target.start'" "allowed [-1000000, 1000000]"

f=$scratch/margin_over_map.yaml
refused "boundary margin larger than the map" "$f" "'simulation.boundary_margin_m'" "allowed [0, 450)"

f=$scratch/target_in_margin.yaml
refused "target starting within the boundary margin" "$f" "'target.start'" "escaped"

f=$scratch/two_vessels_one_spot.yaml
refused "two vessels on one spot" "$f" "'vessels[1].start'" "overlaps the hull of vessel 1"

f=$scratch/vessel_on_target.yaml
refused "a vessel on the target" "$f" "'target.start'" "overlaps the hull of vessel 1"

f=$scratch/hull_on_rock.yaml
refused "a hull on an obstacle" "$f" "'vessels[0].start'" "touches the obstacle 'mid_rock'"

f=$scratch/inside_expanded.yaml
refused "a start inside an expanded obstacle" "$f" "'vessels[2].start'" "inside the expanded obstacle 'mid_rock'"

# ---- duplicate keys (PyYAML cannot write them: appended as text) ---------------------------
f=$scratch/duplicate_key.yaml
{ cat "$base"; printf 'seed: 8\n'; } >"$f"
line=$(wc -l <"$f")
first=$(grep -n '^seed:' "$base" | head -n 1 | cut -d: -f1)
[[ -n $first ]] || fail "$base has no top-level seed key"
refused "a duplicate top-level key" "$f" "'seed' appears twice" "at lines $first and $line"

f=$scratch/duplicate_nested_key.yaml
sed 's/^  step_s: 0.05$/  step_s: 0.05\n  step_s: 0.1/' "$base" >"$f"
grep -q '^  step_s: 0.1$' "$f" || fail "the duplicate step_s was not inserted"
refused "a duplicate nested key" "$f" "'simulation.step_s' appears twice"

pass "$checked scenarios refused by usv_scenario, each with its key named"
