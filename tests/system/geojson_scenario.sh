#!/usr/bin/env bash
# A scenario whose islands come from a GeoJSON file of (lon, lat) polygons (issue 12 item 2)
# plays to a capture like the default one; its islands reach the run log through
# usv/obstacle_map; a malformed GeoJSON file is refused at load naming the feature.
source "$(dirname "$0")/lib.sh"

scenarios=$source_dir/deploy/scenarios
run_dir=$scratch/archipelago
"$run_sh" "$scenarios/archipelago.yaml" --out "$run_dir" --domain 12 || fail "run.sh exited $?"
result=$run_dir/result.json
expect_json "$result" 'r["outcome"]' captured
expect_json "$result" 'r["collisions"]' 0
expect_json "$result" 'len(r["lost_vessels"])' 0
all_exited_zero "$run_dir"
islands=$(python3 - "$run_dir/run.db" <<'PY'
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
print(" ".join(sorted(n for (n,) in db.execute("SELECT DISTINCT name FROM obstacle WHERE list = 'true'"))))
PY
)
[[ $islands == "east_reef mid_rock north_island south_rock southwest_isle west_island" ]] ||
  fail "run.db holds the islands '$islands', not those of archipelago_islands.geojson"

# A feature with a vertex far outside the map: refused before anything starts.
bad_dir=$scratch/bad_geojson
mkdir -p "$bad_dir"
python3 - "$scenarios/archipelago_islands.geojson" "$bad_dir/islands.geojson" <<'PY'
import json, sys
fc = json.load(open(sys.argv[1]))
fc["features"][2]["geometry"]["coordinates"][0][1] = [19.5, 59.33]
json.dump(fc, open(sys.argv[2], "w"))
PY
scenario_variant "$scenarios/archipelago.yaml" "$bad_dir/bad.yaml" 's["map"]["obstacles_geojson"] = "islands.geojson"'
set +e
"$run_sh" "$bad_dir/bad.yaml" --out "$bad_dir/run" --domain 12 >"$bad_dir/out.txt" 2>&1
status=$?
set -e
[[ $status -eq 2 ]] || fail "run.sh on a bad GeoJSON exited $status, expected 2: $(cat "$bad_dir/out.txt")"
grep -q "key 'map.obstacles_geojson'.*islands.geojson: feature 2 (id \"east_reef\"): polygon: position 1 .*outside map.bounds" \
  "$bad_dir/out.txt" || fail "the error does not name the key, file and feature: $(cat "$bad_dir/out.txt")"
pass "archipelago (GeoJSON islands) captured at $(json "$result" 'r["capture_time_s"]') s sim time; a bad feature is refused by name"
