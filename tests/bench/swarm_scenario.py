#!/usr/bin/env python3
"""Writes a scenario with N vessels in free water, derived from a shipped scenario.

usage: tests/bench/swarm_scenario.py --vessels N --out FILE [--from SCENARIO]
                                     [--time-limit S] [--mode lockstep|realtime]
                                     [--spacing M] [--clearance M] [--check BUILD_DIR]

Keeps the shipped scenario's map, target, planner, vessel model and hunt, and replaces its
vessel list: the shipped vessels first (so N = 3 from default.yaml is the default hunt's
start), then more vessels chosen from a grid of free-water points by farthest-point
sampling, so the fleet is spread over the map and the layout is the same every time.
Every start lies inside map.bounds, at least --clearance metres outside every expanded
obstacle (the loader's free-water rule: shapes scaled by 1 + E about their centroid plus
the safety margin), at least --spacing metres from every other vessel and from the target;
the added vessels head towards the target. With --check the file is also loaded by that build's
usv_scenario, which is the final judge of validity.

Used by tests/bench/swarm_bench; the system tests can import make_swarm_scenario().
"""

import argparse
import math
import os
import subprocess
import sys

import yaml

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_SCENARIO = os.path.join(SOURCE_DIR, "deploy", "scenarios", "default.yaml")
MAX_FLEET = 64  # the loader's limit on vessels[]


class LayoutError(Exception):
    pass


def _polygon_centroid(points):
    """Area centroid (what the loader scales about); the vertex mean for a degenerate polygon."""
    area2 = 0.0
    cx = cy = 0.0
    n = len(points)
    for i in range(n):
        x0, y0 = points[i]
        x1, y1 = points[(i + 1) % n]
        cross = x0 * y1 - x1 * y0
        area2 += cross
        cx += (x0 + x1) * cross
        cy += (y0 + y1) * cross
    if abs(area2) < 1e-12:
        return (sum(p[0] for p in points) / n, sum(p[1] for p in points) / n)
    return (cx / (3.0 * area2), cy / (3.0 * area2))


def _point_in_polygon(p, points):
    inside = False
    n = len(points)
    for i in range(n):
        (x0, y0), (x1, y1) = points[i], points[(i + 1) % n]
        if (y0 > p[1]) != (y1 > p[1]):
            x_cross = x0 + (p[1] - y0) * (x1 - x0) / (y1 - y0)
            if p[0] < x_cross:
                inside = not inside
    return inside


def _segment_distance(p, a, b):
    ax, ay = a
    bx, by = b
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / length2))
    return math.hypot(p[0] - (ax + t * dx), p[1] - (ay + t * dy))


def expanded_obstacles(scenario):
    """(kind, shape, inflation) of every planning obstacle, as the loader builds them."""
    m = scenario["map"]
    factor = 1.0 + float(m.get("expansion_coefficient", 1.5))
    margin = float(m.get("safety_margin_m", 2.0))
    shapes = []
    for o in m.get("obstacles", []) or []:
        if "circle" in o:
            c = o["circle"]
            shapes.append(("circle", (tuple(c["centre"]), float(c["radius_m"]) * factor), margin))
        else:
            pts = [tuple(map(float, p)) for p in o["polygon"]]
            cx, cy = _polygon_centroid(pts)
            scaled = [(cx + factor * (x - cx), cy + factor * (y - cy)) for x, y in pts]
            shapes.append(("polygon", scaled, margin))
    return shapes


def distance_to_obstacles(p, shapes):
    """Distance from p to the nearest expanded obstacle (0 inside one)."""
    best = math.inf
    for kind, shape, inflation in shapes:
        if kind == "circle":
            (cx, cy), r = shape
            d = max(0.0, math.hypot(p[0] - cx, p[1] - cy) - r)
        else:
            if _point_in_polygon(p, shape):
                d = 0.0
            else:
                d = min(_segment_distance(p, shape[i], shape[(i + 1) % len(shape)]) for i in range(len(shape)))
        best = min(best, max(0.0, d - inflation))
    return best


def make_swarm_scenario(base, vessels, time_limit_s=20.0, mode=None, spacing_m=40.0, clearance_m=15.0,
                        edge_margin_m=40.0, name=None):
    """Returns a scenario dict: `base` (a loaded scenario dict) with `vessels` vessels in free water."""
    if not 1 <= vessels <= MAX_FLEET:
        raise LayoutError(f"--vessels {vessels}: allowed 1..{MAX_FLEET} (the loader's fleet limit)")
    s = dict(base)
    bounds = s["map"]["bounds"]
    (x_min, y_min), (x_max, y_max) = bounds["min"], bounds["max"]
    shapes = expanded_obstacles(s)
    target = tuple(map(float, s["target"]["start"]))

    def usable(p, placed):
        if not (x_min + edge_margin_m <= p[0] <= x_max - edge_margin_m and
                y_min + edge_margin_m <= p[1] <= y_max - edge_margin_m):
            return False
        if distance_to_obstacles(p, shapes) < clearance_m:
            return False
        if math.hypot(p[0] - target[0], p[1] - target[1]) < spacing_m:
            return False
        return all(math.hypot(p[0] - q[0], p[1] - q[1]) >= spacing_m for q in placed)

    placed = []
    headings = {}  # the shipped vessels keep their headings
    for v in (base.get("vessels") or [])[:vessels]:
        p = tuple(map(float, v["start"]))
        if usable(p, placed):
            placed.append(p)
            headings[p] = float(v.get("heading_deg", 0.0))

    # Candidates on a grid at half the spacing; farthest-point sampling spreads the fleet.
    step = spacing_m / 2.0
    candidates = []
    y = y_min + edge_margin_m
    while y <= y_max - edge_margin_m + 1e-9:
        x = x_min + edge_margin_m
        while x <= x_max - edge_margin_m + 1e-9:
            if usable((x, y), []):
                candidates.append((round(x, 3), round(y, 3)))
            x += step
        y += step
    nearest = [min((math.hypot(c[0] - q[0], c[1] - q[1]) for q in placed), default=math.inf) for c in candidates]
    while len(placed) < vessels:
        best = max(range(len(candidates)), key=lambda i: (nearest[i], -i), default=None)
        if best is None or nearest[best] < spacing_m:
            raise LayoutError(f"only {len(placed)} of {vessels} vessels fit at {spacing_m} m spacing in the free "
                              f"water of this map; use a smaller --spacing")
        p = candidates[best]
        placed.append(p)
        for i, c in enumerate(candidates):
            nearest[i] = min(nearest[i], math.hypot(c[0] - p[0], c[1] - p[1]))

    s["vessels"] = [
        {"id": i + 1, "start": [float(p[0]), float(p[1])],
         "heading_deg": headings.get(p, round(math.degrees(math.atan2(target[1] - p[1], target[0] - p[0])), 1))}
        for i, p in enumerate(placed)
    ]
    s["name"] = name or f"{base['name']}_swarm{vessels}"
    sim = dict(s.get("simulation") or {})
    sim["time_limit_s"] = float(time_limit_s)
    if mode is not None:
        sim["mode"] = mode
    s["simulation"] = sim
    return s


def load_yaml(path):
    with open(path, encoding="utf-8") as f:
        return yaml.safe_load(f)


def write_scenario(scenario, path, header=""):
    text = yaml.safe_dump(scenario, sort_keys=False, default_flow_style=None, width=1000)
    with open(path, "w", encoding="utf-8") as f:
        if header:
            f.write("".join(f"# {line}\n" for line in header.splitlines()))
        f.write(text)


def check_with_loader(path, build_dir):
    """Loads `path` with build_dir's usv_scenario; raises LayoutError with its message if refused."""
    tool = os.path.join(build_dir, "bin", "usv_scenario")
    if not os.access(tool, os.X_OK):
        raise LayoutError(f"{tool} not found (build the usv_scenario target)")
    done = subprocess.run([tool, "--scenario", path, "--vessel-ids"], capture_output=True, text=True, timeout=60)
    if done.returncode != 0:
        raise LayoutError(f"{tool} refused {path}: {done.stderr.strip() or done.stdout.strip()}")
    return done.stdout.split()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("--vessels", type=int, required=True, help="number of vessels, 1..64")
    ap.add_argument("--out", required=True, help="scenario file to write")
    ap.add_argument("--from", dest="base", default=DEFAULT_SCENARIO, help="shipped scenario to start from")
    ap.add_argument("--time-limit", type=float, default=20.0, help="simulation.time_limit_s (default 20)")
    ap.add_argument("--mode", choices=["lockstep", "realtime"], help="simulation.mode (default: the base's)")
    ap.add_argument("--spacing", type=float, default=40.0, help="least distance between starts, m (default 40)")
    ap.add_argument("--clearance", type=float, default=15.0,
                    help="least distance from an expanded obstacle, m (default 15)")
    ap.add_argument("--check", metavar="BUILD_DIR", help="also load the file with BUILD_DIR/bin/usv_scenario")
    args = ap.parse_args()
    try:
        s = make_swarm_scenario(load_yaml(args.base), args.vessels, args.time_limit, args.mode,
                                args.spacing, args.clearance)
        write_scenario(s, args.out, f"Generated by tests/bench/swarm_scenario.py from {args.base}:\n"
                                    f"{args.vessels} vessel(s) in free water, time limit {args.time_limit} s.")
        if args.check:
            check_with_loader(args.out, args.check)
    except (LayoutError, OSError, yaml.YAMLError, KeyError) as e:
        print(f"swarm_scenario: {e}", file=sys.stderr)
        return 2
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
