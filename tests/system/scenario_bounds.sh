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

variant() {  # variant NAME PYTHON_EDIT: prints the path of a copy of default.yaml so edited
  scenario_variant "$base" "$scratch/$1.yaml" "$2"
  echo "$scratch/$1.yaml"
}

# ---- bounds of idl/usv.idl ---------------------------------------------------------------
f=$(variant polygon_257 '
import math
s["map"]["obstacles"][0]["polygon"] = [[round(-20 + 30 * math.cos(2 * math.pi * i / 257), 3),
                                        round(190 + 30 * math.sin(2 * math.pi * i / 257), 3)] for i in range(257)]')
refused "polygon over 256 vertices" "$f" "'map.obstacles[0].polygon'" "has 257 points; allowed 3 .. 256"

f=$(variant obstacles_513 '
s["map"]["obstacles"] += [{"name": f"buoy_{i}", "circle": {"centre": [5000 + 10 * i, 5000], "radius_m": 1}}
                          for i in range(513 - len(s["map"]["obstacles"]))]')
refused "over 512 obstacles" "$f" "'map.obstacles'" "has 513 entries; allowed 0 .. 512"

f=$(variant name_129 's["name"] = "n" * 129')
refused "scenario name over 128 bytes" "$f" "'name'" "allowed 1 .. 128 bytes"

f=$(variant obstacle_name_65 's["map"]["obstacles"][0]["name"] = "r" * 65')
refused "obstacle name over 64 bytes" "$f" "'map.obstacles[0].name'" "allowed 1 .. 64 bytes"

f=$(variant fleet_65 '
s["vessels"] = [{"id": i + 1, "start": [-440 + 12 * (i % 13), -440 + 10 * (i // 13)]} for i in range(65)]')
refused "over 64 vessels" "$f" "'vessels'" "has 65 entries; allowed 1 .. 64"

# ---- the planner's grid ------------------------------------------------------------------
f=$(variant grid_too_large '
s["map"]["bounds"] = {"min": [-100000, -100000], "max": [100000, 100000]}
s["planner"]["resolution_m"] = 1.0')
refused "planner grid over 2^24 cells" "$f" "'planner.resolution_m'" "allowed at most 16777216"

# ---- absurd values -----------------------------------------------------------------------
f=$(variant hull_1e300 's["vessel_model"]["length_m"] = 1e300')
refused "hull length 1e300" "$f" "'vessel_model.length_m'" "allowed (0, 500]"

f=$(variant target_beam_1e300 's["target"]["limits"]["beam_m"] = 1e300')
refused "target beam 1e300" "$f" "'target.limits.beam_m'" "allowed (0, 100]"

f=$(variant speed_1e300 's["vessel_model"]["max_surge_mps"] = 1e300')
refused "surge speed 1e300" "$f" "'vessel_model.max_surge_mps'" "allowed (0, 100]"

f=$(variant coordinate_1e300 's["target"]["start"] = [1e300, 0]')
refused "coordinate 1e300" "$f" "'target.start'" "allowed [-1000000, 1000000]"

f=$(variant margin_over_map 's.setdefault("simulation", {})["boundary_margin_m"] = 1000')
refused "boundary margin larger than the map" "$f" "'simulation.boundary_margin_m'" "allowed [0, 450)"

f=$(variant target_in_margin 's["simulation"]["boundary_margin_m"] = 200')
refused "target starting within the boundary margin" "$f" "'target.start'" "escaped"

f=$(variant two_vessels_one_spot 's["vessels"][1]["start"] = list(s["vessels"][0]["start"])')
refused "two vessels on one spot" "$f" "'vessels[1].start'" "overlaps the hull of vessel 1"

f=$(variant vessel_on_target 's["vessels"][0]["start"] = list(s["target"]["start"])')
refused "a vessel on the target" "$f" "'target.start'" "overlaps the hull of vessel 1"

f=$(variant hull_on_rock '
s["map"]["expansion_coefficient"] = 0
s["map"]["safety_margin_m"] = 0
s["vessels"][0]["start"] = [-90 + 14, -60]
s["vessels"][0]["heading_deg"] = 0')
refused "a hull on an obstacle" "$f" "'vessels[0].start'" "touches the obstacle 'mid_rock'"

f=$(variant inside_expanded 's["vessels"][2]["start"] = [-90, -40]')
refused "a start inside an expanded obstacle" "$f" "'vessels[2].start'" "inside the expanded obstacle 'mid_rock'"

# ---- duplicate keys (PyYAML cannot write them: appended as text) ---------------------------
f=$scratch/duplicate_key.yaml
{ cat "$base"; printf 'seed: 8\n'; } >"$f"
line=$(wc -l <"$f")
refused "a duplicate top-level key" "$f" "'seed' appears twice" "at lines 7 and $line"

f=$scratch/duplicate_nested_key.yaml
sed 's/^  step_s: 0.05$/  step_s: 0.05\n  step_s: 0.1/' "$base" >"$f"
grep -q '^  step_s: 0.1$' "$f" || fail "the duplicate step_s was not inserted"
refused "a duplicate nested key" "$f" "'simulation.step_s' appears twice"

pass "$checked scenarios refused by usv_scenario, each with its key named"
