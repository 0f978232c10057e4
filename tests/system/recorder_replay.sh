#!/usr/bin/env bash
# The recorder logs a real run completely, and the log replays to the states it recorded:
# run.db holds every tick of every vessel and the target exactly as the world wrote them
# to trajectory.csv; the CSV export holds the same rows; the viewer's replay of the log
# serves frames with those same states; the recorder is in processes.json and exited 0.
source "$(dirname "$0")/lib.sh"

run_dir=$scratch/recorded
"$run_sh" "$source_dir/deploy/scenarios/default.yaml" --out "$run_dir" --domain 12 || fail "run.sh exited $?"
all_exited_zero "$run_dir"
expect_json "$run_dir/processes.json" '"recorder" in r' True
[[ -f "$run_dir/run.db" ]] || fail "no run.db in $run_dir"
for f in run.db-wal run.db-shm; do [[ ! -e "$run_dir/$f" ]] || fail "$f left behind: the log was not closed"; done

# 1. The log against the world's own trajectory.csv, tick by tick.
python3 - "$run_dir" <<'PY' || fail "run.db does not match trajectory.csv"
import csv, sqlite3, sys
run = sys.argv[1]
db = sqlite3.connect(f"file:{run}/run.db?mode=ro", uri=True)
meta = dict(db.execute("SELECT key, value FROM meta"))
assert meta["schema_version"] == "1", meta
assert meta["reader_losses"] == "none", meta["reader_losses"]
assert "finished_wall_ns" in meta and meta["scenario_name"] == "default", meta
logged = {}
for tick, vid, x, y, h, u in db.execute("SELECT tick, vessel_id, x_m, y_m, heading_rad, surge_mps FROM vessel_state"):
    assert (tick, vid) not in logged, f"duplicate state of vessel {vid} at tick {tick}"
    logged[(tick, vid)] = (x, y, h, u)
for tick, x, y, h, u in db.execute("SELECT tick, x_m, y_m, heading_rad, surge_mps FROM target_state"):
    assert (tick, 0) not in logged, f"duplicate target state at tick {tick}"
    logged[(tick, 0)] = (x, y, h, u)
rows = 0
for row in csv.DictReader(open(f"{run}/trajectory.csv")):
    key = (int(row["tick"]), int(row["id"]))
    assert key in logged, f"run.db lacks tick {key[0]} of id {key[1]}"
    x, y, h, u = logged.pop(key)
    # trajectory.csv rounds to 4-5 decimals; the log keeps the doubles as published.
    for name, got, tol in (("x_m", x, 1e-4), ("y_m", y, 1e-4), ("heading_rad", h, 1e-5), ("surge_mps", u, 1e-4)):
        want = float(row[name])
        assert abs(got - want) <= tol, f"tick {key[0]} id {key[1]} {name}: log {got}, trajectory.csv {want}"
    rows += 1
assert not logged, f"run.db has {len(logged)} state(s) the world did not write, e.g. {next(iter(logged))}"
ticks = db.execute("SELECT COUNT(*) FROM run_status").fetchone()[0]
finished = db.execute("SELECT COUNT(*) FROM run_status WHERE finished = 1").fetchone()[0]
assert finished == 1, f"{finished} final run status(es)"
counts = dict(db.execute("SELECT table_name, samples FROM topics"))
for table, n in counts.items():
    assert db.execute(f"SELECT COUNT(*) FROM {table}").fetchone()[0] == n, f"topics.samples of {table} is wrong"
for table in ("vessel_command", "assignment", "hunt_status", "planned_path", "obstacle_map"):
    assert counts[table] > 0, f"nothing recorded on {table}"
nulls = db.execute("SELECT COUNT(*) FROM vessel_command WHERE sim_time_ns IS NULL").fetchone()[0]
assert nulls == 0, f"{nulls} command(s) without sim time"
points = db.execute("SELECT SUM(waypoint_count) FROM planned_path").fetchone()[0]
assert points == db.execute("SELECT COUNT(*) FROM planned_path_point").fetchone()[0], "path points missing"
print(f"log matches trajectory.csv: {rows} states over {ticks} ticks; samples per topic {counts}")
PY
pass "run.db holds every state of trajectory.csv"

# 2. The CSV export holds the same rows.
"$bin_dir/usv_record_csv" --db "$run_dir/run.db" --out "$scratch/csv" >/dev/null || fail "usv_record_csv exited $?"
for t in vessel_state target_state run_status vessel_command planned_path planned_path_point assignment hunt_status \
         obstacle_map obstacle obstacle_vertex meta topics enum_names; do
  [[ -s "$scratch/csv/$t.csv" ]] || fail "export lacks $t.csv"
done
exported=$(($(wc -l <"$scratch/csv/vessel_state.csv") - 1))
logged=$(python3 -c 'import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute("SELECT COUNT(*) FROM vessel_state").fetchone()[0])' "$run_dir/run.db")
[[ $exported -eq $logged ]] || fail "vessel_state.csv has $exported rows, the log $logged"
status=0
"$bin_dir/usv_record_csv" --db "$run_dir/trajectory.csv" --out "$scratch/bad" 2>"$scratch/bad.err" || status=$?
[[ $status -eq 1 ]] && grep -q "trajectory.csv" "$scratch/bad.err" || fail "a CSV file taken for a log: status $status, $(cat "$scratch/bad.err")"
pass "CSV export: $exported vessel states"

# 3. The viewer's replay serves the recorded states.
"$bin_dir/usv_viewer" --run "$run_dir" --port 0 --frame-period 0 >"$scratch/viewer.log" 2>&1 &
viewer=$!
kill_at_exit "$viewer"
for _ in $(seq 50); do grep -q "http://127.0.0.1:" "$scratch/viewer.log" && break; sleep 0.1; done
url=$(grep -o "http://127.0.0.1:[0-9]*/" "$scratch/viewer.log") || fail "viewer printed no address: $(cat "$scratch/viewer.log")"
python3 - "$url" "$run_dir" <<'PY' || fail "the replay does not play the recorded states"
import csv, json, sys, time, urllib.request
url, run = sys.argv[1], sys.argv[2]
get = lambda path: json.load(urllib.request.urlopen(url + path, timeout=10))
for _ in range(100):
    info = get("api/run")
    if info["run"]["finished"]:
        break
    time.sleep(0.1)
assert info["run"]["mode"] == "replay" and info["run"]["finished"], info["run"]
assert info["map"] and len(info["map"]["true"]) == 6 and len(info["map"]["planning"]) == 6, info["map"]
frames = get("api/frames")
want = {}
for row in csv.DictReader(open(f"{run}/trajectory.csv")):
    want[(int(row["tick"]), int(row["id"]))] = (float(row["x_m"]), float(row["y_m"]))
ticks = sorted({k[0] for k in want})
assert [f["tick"] for f in frames] == ticks, f"frames of ticks {frames[0]['tick']}..{frames[-1]['tick']} ({len(frames)}), trajectory {len(ticks)} ticks"
for f in frames:
    for v in f["vessels"] + [dict(f["target"], id=0)]:
        x, y = want[(f["tick"], v["id"])]
        assert abs(v["x"] - x) <= 0.006 and abs(v["y"] - y) <= 0.006, f"tick {f['tick']} id {v['id']}: replay {v['x']},{v['y']} recorded {x},{y}"
assert frames[-1]["status"]["finished"], frames[-1]["status"]
assert all(f["hunt"] is not None for f in frames[10:]), "frames without hunt status"
paths = get("api/paths")
import sqlite3
logged_paths = sqlite3.connect(f"file:{run}/run.db?mode=ro", uri=True).execute("SELECT COUNT(*) FROM planned_path").fetchone()[0]
assert len(paths) == logged_paths, f"{len(paths)} path changes served, {logged_paths} logged"
assert sum(len(p["pts"]) >= 2 for p in paths) > 0, "no planned path with points"
print(f"replay: {len(frames)} frames equal the recorded states; {len(paths)} path changes")
PY
kill $viewer; wait $viewer || fail "viewer exited $? on SIGTERM"
pass "the replay plays the recorded states"
