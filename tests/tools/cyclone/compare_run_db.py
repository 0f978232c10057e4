#!/usr/bin/env python3
"""compare_run_db.py SAMPLES.jsonl RUN_DB [--json OUT]

Checks what usv_cyclone_reader received (SAMPLES.jsonl, one {"topic", "sample"} per line)
against the recorder's run log (run.db, docs/recording.md): every topic the recorder stores,
sample by sample, every field; doubles compared by their bit patterns (IEEE 754), integers,
enumerations, booleans and strings exactly. usv/fleet_state (not recorded) is checked
against the per-vessel, target and run status rows of its tick.

Both are compared as multisets of whole samples, so every sample must be on both sides as
often (repeated commands included). Two differences are allowed and reported:
  - usv/vessel_command is volatile: a reader gets a command writer's samples only once it
    has matched that writer, and the agents wait for the world's reader, not for ours or
    the recorder's. Per vessel, the commands before the first tick that both sides hold
    are left out (counted in "before_both_matched"), and that tick's repeats count once;
    from then on, both must be equal.
  - The recorder stops 0.3 s after the world's final run status, so samples the
    coordinator writes for that final tick (assignment, hunt_status) may be missing from
    run.db.
Nothing else may differ.

Prints one JSON line (per topic: samples on each side, matched, missing on either side,
the first differences) and exits 0 when everything matches, 1 otherwise, 2 on bad input.
"""
import argparse
import collections
import json
import math
import sqlite3
import struct
import sys


def bits(value):
    """A double as its bit pattern; NaNs (which JSON cannot carry exactly) as one value."""
    value = float(value)
    if math.isnan(value):
        return "nan"
    return struct.unpack("<Q", struct.pack("<d", value))[0]


def json_double(value):
    if isinstance(value, str):  # the reader writes non-finite doubles as strings
        return bits({"nan": math.nan, "inf": math.inf, "-inf": -math.inf}[value])
    return bits(value)


# Per recorded topic: its run.db table, the key fields (to name a difference), and the
# fields compared, as (sample field, run.db column, kind); kind 'd' is a double.
TOPICS = {
    "usv/vessel_state": ("vessel_state", ["vessel_id", "tick"], [
        ("vessel_id", "vessel_id", "i"), ("tick", "tick", "i"), ("sim_time_ns", "sim_time_ns", "i"),
        ("x_m", "x_m", "d"), ("y_m", "y_m", "d"), ("heading_rad", "heading_rad", "d"),
        ("surge_mps", "surge_mps", "d"), ("sway_mps", "sway_mps", "d"),
        ("yaw_rate_radps", "yaw_rate_radps", "d"), ("status", "status", "i")]),
    "usv/target_state": ("target_state", ["tick"], [
        ("tick", "tick", "i"), ("sim_time_ns", "sim_time_ns", "i"), ("x_m", "x_m", "d"), ("y_m", "y_m", "d"),
        ("heading_rad", "heading_rad", "d"), ("surge_mps", "surge_mps", "d"), ("sway_mps", "sway_mps", "d"),
        ("yaw_rate_radps", "yaw_rate_radps", "d"), ("behaviour", "behaviour", "i"), ("evading", "evading", "b")]),
    "usv/run_status": ("run_status", ["tick"], [
        ("tick", "tick", "i"), ("sim_time_ns", "sim_time_ns", "i"), ("outcome", "outcome", "i"),
        ("capture_time_s", "capture_time_s", "d"), ("collisions", "collisions", "i"),
        ("active_vessels", "active_vessels", "i"), ("lost_vessels", "lost_vessels", "i"),
        ("rejected_commands", "rejected_commands", "i"),
        ("min_vessel_target_distance_m", "min_vessel_target_distance_m", "d"), ("finished", "finished", "b")]),
    "usv/vessel_command": ("vessel_command", ["vessel_id", "tick"], [
        ("vessel_id", "vessel_id", "i"), ("tick", "tick", "i"), ("mode", "mode", "i"),
        ("surge_mps", "surge_mps", "d"), ("yaw_rate_radps", "yaw_rate_radps", "d"),
        ("heading_rad", "heading_rad", "d")]),
    "usv/assignment": ("assignment", ["vessel_id", "tick"], [
        ("vessel_id", "vessel_id", "i"), ("tick", "tick", "i"), ("epoch", "epoch", "i"), ("phase", "phase", "i"),
        ("slot", "slot", "i"), ("point.x_m", "point_x_m", "d"), ("point.y_m", "point_y_m", "d"),
        ("point_vx_mps", "point_vx_mps", "d"), ("point_vy_mps", "point_vy_mps", "d"),
        ("arrival_speed_mps", "arrival_speed_mps", "d")]),
    "usv/hunt_status": ("hunt_status", ["tick"], [
        ("tick", "tick", "i"), ("phase", "phase", "i"), ("epoch", "epoch", "i"), ("strategy", "strategy", "s"),
        ("formation_radius_m", "formation_radius_m", "d"),
        ("formation_centre.x_m", "formation_centre_x_m", "d"),
        ("formation_centre.y_m", "formation_centre_y_m", "d"), ("assigned_vessels", "assigned_vessels", "i")]),
}
# Written by the coordinator after it saw the world's final status: may miss the run log.
AFTER_FINAL_TICK_TOPICS = {"usv/assignment", "usv/hunt_status"}
# The coordinator's topics: compared from the first tick both sides hold (a late match).
LATE_MATCH_TOPICS = {"usv/assignment", "usv/hunt_status"}


def field(sample, path):
    for part in path.split("."):
        sample = sample[part]
    return sample


def convert(value, kind, from_json):
    if kind == "d":
        return json_double(value) if from_json else bits(value)
    if kind == "b":
        return bool(value)
    if kind == "s":
        return str(value)
    return int(value)


def sample_tuple(sample, fields):
    return tuple(convert(field(sample, f), kind, True) for f, _, kind in fields)


def row_tuple(row, fields):
    return tuple(convert(row[col], kind, False) for _, col, kind in fields)


def path_tuple_from_sample(s):
    points = tuple((bits(x), bits(y)) for x, y in s["waypoints"])
    return (s["vessel_id"], s["tick"], s["assignment_epoch"], s["status"], json_double(s["length_m"]), points)


def shape_tuple_from_sample(o):
    vertices = tuple((bits(x), bits(y)) for x, y in o["vertices"])
    return (o["name"], bool(o["is_circle"]), vertices, json_double(o["centre"]["x_m"]),
            json_double(o["centre"]["y_m"]), json_double(o["radius_m"]), json_double(o["inflation_m"]))


def map_tuple_from_sample(m):
    return (m["scenario_name"], json_double(m["bounds_min"]["x_m"]), json_double(m["bounds_min"]["y_m"]),
            json_double(m["bounds_max"]["x_m"]), json_double(m["bounds_max"]["y_m"]),
            json_double(m["expansion_coefficient"]), json_double(m["safety_margin_m"]),
            tuple(shape_tuple_from_sample(o) for o in m["true_obstacles"]),
            tuple(shape_tuple_from_sample(o) for o in m["planning_obstacles"]))


def paths_from_db(db):
    points = collections.defaultdict(list)
    for r in db.execute("SELECT path_seq, point_index, x_m, y_m FROM planned_path_point ORDER BY path_seq, point_index"):
        points[r["path_seq"]].append((bits(r["x_m"]), bits(r["y_m"])))
    out = []
    for r in db.execute("SELECT * FROM planned_path ORDER BY seq"):
        p = tuple(points.get(r["seq"], []))
        if len(p) != r["waypoint_count"]:
            raise ValueError(f"run.db planned_path seq {r['seq']}: waypoint_count {r['waypoint_count']} but {len(p)} points")
        out.append((r["vessel_id"], r["tick"], r["assignment_epoch"], r["status"], bits(r["length_m"]), p))
    return out


def maps_from_db(db):
    vertices = collections.defaultdict(list)
    for r in db.execute("SELECT * FROM obstacle_vertex ORDER BY map_seq, list, obstacle_index, vertex_index"):
        vertices[(r["map_seq"], r["list"], r["obstacle_index"])].append((bits(r["x_m"]), bits(r["y_m"])))
    shapes = collections.defaultdict(list)
    for r in db.execute("SELECT * FROM obstacle ORDER BY map_seq, list, obstacle_index"):
        shapes[(r["map_seq"], r["list"])].append(
            (r["name"], bool(r["is_circle"]), tuple(vertices.get((r["map_seq"], r["list"], r["obstacle_index"]), [])),
             bits(r["centre_x_m"]), bits(r["centre_y_m"]), bits(r["radius_m"]), bits(r["inflation_m"])))
    out = []
    for r in db.execute("SELECT * FROM obstacle_map ORDER BY seq"):
        out.append((r["scenario_name"], bits(r["bounds_min_x_m"]), bits(r["bounds_min_y_m"]), bits(r["bounds_max_x_m"]),
                    bits(r["bounds_max_y_m"]), bits(r["expansion_coefficient"]), bits(r["safety_margin_m"]),
                    tuple(shapes.get((r["seq"], "true"), [])), tuple(shapes.get((r["seq"], "planning"), []))))
    return out


def from_first_common_tick(samples, rows, tick_index, keyed=True):
    """Samples (keyed: field 0 is the vessel id) from each key's first tick held on both
    sides on; returns them and, per key, that tick and how many were left out on each side."""
    key_of = (lambda t: t[0]) if keyed else (lambda t: "all")

    def first_ticks(items):
        first = {}
        for t in items:
            first[key_of(t)] = min(first.get(key_of(t), t[tick_index]), t[tick_index])
        return first
    got, want = first_ticks(samples), first_ticks(rows)
    start = {v: max(got[v], want[v]) for v in got.keys() & want.keys()}
    keep = lambda t: key_of(t) in start and t[tick_index] >= start[key_of(t)]

    def kept(items):
        # At the first common tick one side may hold a repeat of that tick's command sent
        # before the other side had matched: that tick counts once per distinct sample.
        seen_at_start, out = set(), []
        for t in items:
            if not keep(t):
                continue
            if t[tick_index] == start[key_of(t)]:
                if t in seen_at_start:
                    continue
                seen_at_start.add(t)
            out.append(t)
        return out
    got_kept, want_kept = kept(samples), kept(rows)
    skipped = {str(v): {"from_tick": start.get(v),
                        "received_left_out": sum(1 for t in samples if key_of(t) == v) - sum(1 for t in got_kept if key_of(t) == v),
                        "recorded_left_out": sum(1 for t in rows if key_of(t) == v) - sum(1 for t in want_kept if key_of(t) == v)}
               for v in sorted(got.keys() | want.keys())}
    return got_kept, want_kept, skipped


def compare(name, received, recorded, final_tick=None, tick_of=None):
    """Multiset comparison; returns the topic's report."""
    got, want = collections.Counter(received), collections.Counter(recorded)
    only_received = got - want
    only_recorded = want - got
    # The coordinator answers the final tick while both readers stop at the run's final
    # status: its last sample may reach either one, both or neither.
    allowed = collections.Counter()
    allowed_recorded = collections.Counter()
    if final_tick is not None and name in AFTER_FINAL_TICK_TOPICS:
        for t, n in only_received.items():
            if tick_of(t) == final_tick:
                allowed[t] = n
        only_received -= allowed
        for t, n in only_recorded.items():
            if tick_of(t) == final_tick:
                allowed_recorded[t] = n
        only_recorded -= allowed_recorded
    report = {
        "received": sum(got.values()), "recorded": sum(want.values()),
        "matched": sum((got & want).values()),
        "only_received": sum(only_received.values()), "only_recorded": sum(only_recorded.values()),
        "final_tick_not_recorded": sum(allowed.values()),
        "final_tick_not_received": sum(allowed_recorded.values()),
    }
    if only_received or only_recorded:
        report["examples_only_received"] = [repr(t)[:300] for t in list(only_received)[:3]]
        report["examples_only_recorded"] = [repr(t)[:300] for t in list(only_recorded)[:3]]
    report["ok"] = not only_received and not only_recorded and report["matched"] > 0
    return report


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[1], formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("samples", help="usv_cyclone_reader --out file (JSON lines)")
    parser.add_argument("run_db", help="the run's run.db")
    parser.add_argument("--json", help="also write the report to this file")
    args = parser.parse_args()

    received = collections.defaultdict(list)
    try:
        with open(args.samples) as f:
            for number, line in enumerate(f, 1):
                try:
                    record = json.loads(line)
                    received[record["topic"]].append(record["sample"])
                except (ValueError, KeyError) as e:
                    print(f"compare_run_db.py: {args.samples} line {number}: not a sample line ({e})", file=sys.stderr)
                    return 2
        db = sqlite3.connect(f"file:{args.run_db}?mode=ro", uri=True)
        db.row_factory = sqlite3.Row
        db.execute("SELECT 1 FROM vessel_state LIMIT 1")
    except (OSError, sqlite3.Error) as e:
        print(f"compare_run_db.py: {e}", file=sys.stderr)
        return 2

    final = [s["tick"] for s in received.get("usv/run_status", []) if s["finished"]]
    final_tick = max(final) if final else None
    reports = {}
    for topic, (table, key, fields) in TOPICS.items():
        tick_index = [f for f, _, _ in fields].index("tick")
        rows = [row_tuple(r, fields) for r in db.execute(f"SELECT * FROM {table} ORDER BY seq")]
        samples = [sample_tuple(s, fields) for s in received.get(topic, [])]
        skipped = None
        if topic == "usv/vessel_command":
            samples, rows, skipped = from_first_common_tick(samples, rows, tick_index)
        elif topic in LATE_MATCH_TOPICS:
            # A reader started before the run still discovers each process on its own: the
            # coordinator's writers keep the last losslessDepth samples for a late match,
            # and at x30 the first ticks can be older than that when the match comes (one
            # lock-step announcement period, 1 s). From the match on, every sample counts.
            samples, rows, skipped = from_first_common_tick(samples, rows, tick_index, keyed="vessel_id" in key)
        reports[topic] = compare(topic, samples, rows, final_tick, lambda t, i=tick_index: t[i])
        if skipped is not None:
            reports[topic]["before_both_matched"] = skipped
            # A vessel whose commands only one side holds is a difference, not a late match.
            if any(v["from_tick"] is None for v in skipped.values()):
                reports[topic]["ok"] = False
    reports["usv/planned_path"] = compare(
        "usv/planned_path", [path_tuple_from_sample(s) for s in received.get("usv/planned_path", [])], paths_from_db(db))
    reports["usv/obstacle_map"] = compare(
        "usv/obstacle_map", [map_tuple_from_sample(s) for s in received.get("usv/obstacle_map", [])], maps_from_db(db))

    # usv/fleet_state: each part equals the recorded row of its topic at that tick.
    by_tick = {}
    for topic in ("usv/vessel_state", "usv/target_state", "usv/run_status"):
        table, key, fields = TOPICS[topic]
        by_tick[topic] = collections.defaultdict(set)
        for r in db.execute(f"SELECT * FROM {table}"):
            by_tick[topic][(r["tick"], r["vessel_id"] if "vessel_id" in key else None)].add(row_tuple(r, fields))
    fleet = {"received": 0, "parts_matched": 0, "parts_differing": 0, "examples": []}
    for s in received.get("usv/fleet_state", []):
        fleet["received"] += 1
        parts = [("usv/vessel_state", v, v["vessel_id"]) for v in s["vessels"]]
        parts += [("usv/target_state", s["target"], None), ("usv/run_status", s["status"], None)]
        for topic, part, vessel in parts:
            if part["tick"] != s["tick"]:
                ok = False
            else:
                ok = sample_tuple(part, TOPICS[topic][2]) in by_tick[topic].get((s["tick"], vessel), set())
            fleet["parts_matched" if ok else "parts_differing"] += 1
            if not ok and len(fleet["examples"]) < 3:
                fleet["examples"].append(f"tick {s['tick']} {topic} vessel {vessel}")
    fleet["ok"] = fleet["received"] > 0 and fleet["parts_differing"] == 0
    reports["usv/fleet_state"] = fleet

    result = {"ok": all(r["ok"] for r in reports.values()), "final_tick": final_tick, "topics": reports}
    text = json.dumps(result, sort_keys=True)
    print(text)
    if args.json:
        with open(args.json, "w") as f:
            f.write(text + "\n")
    return 0 if result["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
