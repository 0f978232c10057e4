"""Shared machinery of the run benchmarks (swarm_bench, load_bench).

A benchmark drives the system only as a user does: deploy/run.sh of a worktree (with
BUILD_DIR pointing at that worktree's build), a scenario file, and the run folder it writes
(result.json, trajectory.csv, the process logs). Nothing here links against project code,
so the same benchmark runs against any commit that has deploy/run.sh.

Measurements taken from outside the run:
  * per-tick wall time: from the run folder's tick_timing.csv (column `tick_wall_s`, the
    wall seconds of each tick, written by the world; source "tick_timing.csv"). For builds
    that do not write it, run_once(tick_lines=True) asks the world for a progress line per
    tick (run.sh --progress-interval 0), each stamped with this process's monotonic clock on
    arrival. That costs the run a log write and a wake-up of this process per tick, which
    at 3 vessels (half a millisecond a tick) slowed the ticks by a third: it is off unless
    asked for.
  * CPU seconds and PSS per process: run.sh isolates the run in private namespaces, but its
    processes are still visible in this host's /proc. They are found by command line: the
    binary's name and the run's own scenario path (unique per run).
"""

import json
import os
import re
import signal
import statistics
import subprocess
import threading
import time

KINDS = ("world", "coordinator", "agent", "recorder")
BINARY_KIND = {"usv_world": "world", "usv_coordinator": "coordinator", "usv_agent": "agent",
               "usv_recorder": "recorder"}
CLK_TCK = os.sysconf("SC_CLK_TCK")
TICK_LINE = re.compile(r"^\s*t=\s*([0-9.]+) s\s+tick=\s*([0-9]+)\s")
STATS_LINE = re.compile(r"usv-stats: samples_received=([0-9]+)")


class Build:
    """A worktree and its build directory, with a label for the tables."""

    def __init__(self, label, worktree, build_dir=None):
        self.label = label
        self.worktree = os.path.abspath(worktree)
        self.build_dir = os.path.abspath(build_dir or os.path.join(self.worktree, "build"))
        self.run_sh = os.path.join(self.worktree, "deploy", "run.sh")

    def check(self):
        problems = []
        if not os.access(self.run_sh, os.X_OK):
            problems.append(f"{self.run_sh} not found or not executable")
        for b in ("usv_world", "usv_coordinator", "usv_agent", "usv_scenario", "usv_recorder", "usv_viewer"):
            if not os.access(os.path.join(self.build_dir, "bin", b), os.X_OK):
                problems.append(f"{self.build_dir}/bin/{b} not built")
        if problems:
            raise SystemExit(f"build '{self.label}': " + "; ".join(problems))

    def commit(self):
        try:
            return subprocess.run(["git", "-C", self.worktree, "log", "-1", "--format=%h %s"], capture_output=True,
                                  text=True, timeout=10).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return None

    def as_json(self):
        return {"label": self.label, "worktree": self.worktree, "build_dir": self.build_dir, "commit": self.commit()}


def parse_builds(specs, baseline_worktree, default_worktree):
    """Builds from --build LABEL=WORKTREE[:BUILD_DIR] and --baseline-worktree; baseline first."""
    builds = []
    if baseline_worktree:
        builds.append(Build("baseline", baseline_worktree))
    for spec in specs or []:
        if "=" not in spec:
            raise SystemExit(f"--build {spec}: expected LABEL=WORKTREE or LABEL=WORKTREE:BUILD_DIR")
        label, rest = spec.split("=", 1)
        worktree, _, build_dir = rest.partition(":")
        builds.append(Build(label, worktree, build_dir or None))
    if not specs:
        builds.append(Build("current", default_worktree, os.environ.get("BUILD_DIR")))
    labels = [b.label for b in builds]
    if len(set(labels)) != len(labels):
        raise SystemExit(f"build labels must differ, got {labels}")
    for b in builds:
        b.check()
    return builds


def percentile(values, q):
    """q-th percentile (0..100), linear between order statistics; None for no values."""
    if not values:
        return None
    v = sorted(values)
    pos = (len(v) - 1) * q / 100.0
    lo = int(pos)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (pos - lo)


def read_cpu(pid):
    """(CPU seconds, times scheduled in) of a whole process, or None if it is gone.

    Sums /proc/PID/task/*/schedstat (ns on CPU, timeslices) over its threads: /proc/PID/schedstat
    alone is the main thread's. Falls back to utime + stime of /proc/PID/stat (whole
    process, clock-tick resolution; no switch count) where schedstat is missing.
    """
    try:
        tasks = os.listdir(f"/proc/{pid}/task")
    except OSError:
        return None
    cpu_ns = switches = 0
    counted = 0
    for tid in tasks:
        try:
            with open(f"/proc/{pid}/task/{tid}/schedstat") as f:
                fields = f.read().split()
            cpu_ns += int(fields[0])
            switches += int(fields[2])
            counted += 1
        except (OSError, ValueError, IndexError):
            continue
    if counted:
        return cpu_ns / 1e9, switches
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / CLK_TCK, None  # utime, stime (fields 14 and 15)
    except (OSError, ValueError, IndexError):
        return None


def read_pss_kb(pid):
    try:
        with open(f"/proc/{pid}/smaps_rollup") as f:
            for line in f:
                if line.startswith("Pss:"):
                    return int(line.split()[1])
    except (OSError, ValueError):
        pass
    return None


def find_run_processes(marker):
    """{pid: (kind, label)} of the run's processes: binaries of the project whose command line holds marker."""
    found = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                argv = f.read().split(b"\0")
        except OSError:
            continue
        if not argv or not argv[0]:
            continue
        kind = BINARY_KIND.get(os.path.basename(argv[0].decode(errors="replace")))
        if kind is None or marker.encode() not in argv:
            continue
        label = kind
        if kind == "agent" and b"--id" in argv:
            i = argv.index(b"--id")
            if i + 1 < len(argv):
                label = "agent_" + argv[i + 1].decode(errors="replace")
        found[int(entry)] = (kind, label)
    return found


class ProcessSampler:
    """Samples CPU and PSS of a run's processes from /proc while it runs.

    The processes are found by `marker` (the run's scenario path). snapshot() takes a
    synchronous reading (used at the first and the last tick); the thread keeps the last
    reading of every process and its peak PSS, so processes that exit keep their figures.
    """

    def __init__(self, marker, expected_processes=None, interval_s=0.5, pss_interval_s=2.0):
        self.marker = marker
        self.expected_processes = expected_processes
        self.interval_s = interval_s
        self.pss_interval_s = pss_interval_s
        self.procs = {}      # pid -> (kind, label)
        self.last_cpu = {}   # pid -> (cpu seconds, times scheduled in) at the last reading
        self.peak_pss = {}   # pid -> kB
        self.snapshots = {}  # name -> {pid: (cpu seconds, times scheduled in)}
        self.rescan = True
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, daemon=True)

    def start(self):
        self._thread.start()

    def stop(self):
        self._stop.set()
        self._thread.join()

    def _read(self, with_pss):
        if self.rescan:
            for pid, info in find_run_processes(self.marker).items():
                self.procs.setdefault(pid, info)
            # Once every process of the run is known, reading /proc/*/cmdline can stop.
            if self.expected_processes is not None and len(self.procs) >= self.expected_processes:
                self.rescan = False
        reading = {}
        for pid in list(self.procs):
            cpu = read_cpu(pid)
            if cpu is None:
                continue
            reading[pid] = cpu
            self.last_cpu[pid] = cpu
            if with_pss:
                pss = read_pss_kb(pid)
                if pss is not None:
                    self.peak_pss[pid] = max(pss, self.peak_pss.get(pid, 0))
        return reading

    def snapshot(self, name, with_pss=False):
        with self._lock:
            self.snapshots[name] = self._read(with_pss)

    def _loop(self):
        next_pss = 0.0
        while not self._stop.wait(self.interval_s):
            now = time.monotonic()
            with self._lock:
                self._read(now >= next_pss)
            if now >= next_pss:
                next_pss = now + self.pss_interval_s

    def per_kind(self, ticks):
        """CPU per process kind: over the tick window (per 1,000 ticks) and in total; PSS peaks."""
        start = self.snapshots.get("first_tick", {})
        end = self.snapshots.get("last_tick", {})
        out = {}
        for kind in KINDS:
            pids = [p for p, (k, _) in self.procs.items() if k == kind]
            if not pids:
                out[kind] = None
                continue
            # A process that started after the first tick (real time does not wait) counts from 0.
            window = [end[p][0] - start.get(p, (0.0, 0))[0] for p in pids if p in end]
            switches = [end[p][1] - start.get(p, (0.0, 0))[1] for p in pids
                        if p in end and end[p][1] is not None and start.get(p, (0.0, 0))[1] is not None]
            total = [self.last_cpu[p][0] for p in pids if p in self.last_cpu]
            pss = [self.peak_pss[p] / 1024.0 for p in pids if p in self.peak_pss]
            entry = {
                "processes": len(pids),
                "cpu_s_total_mean": statistics.mean(total) if total else None,
                "cpu_s_total_sum": sum(total) if total else None,
                "cpu_s_per_1000_ticks_mean": (statistics.mean(window) * 1000.0 / ticks) if window and ticks else None,
                "cpu_s_per_1000_ticks_max": (max(window) * 1000.0 / ticks) if window and ticks else None,
                # Times a thread of the process was scheduled in, per tick: wake-ups (polls show here).
                "wakeups_per_tick_mean": (statistics.mean(switches) / ticks) if switches and ticks else None,
                "pss_mb_peak_mean": statistics.mean(pss) if pss else None,
                "pss_mb_peak_max": max(pss) if pss else None,
            }
            out[kind] = entry
        return out


def samples_per_tick(run_dir, ticks):
    """From each process log's `usv-stats: samples_received=N` line: samples per tick per kind; None if absent."""
    per_kind = {}
    try:
        names = os.listdir(run_dir)
    except OSError:
        return None
    for name in names:
        if not name.endswith(".log"):
            continue
        kind = name[:-4].split("_")[0]
        if kind not in KINDS:
            continue
        count = None
        try:
            with open(os.path.join(run_dir, name), errors="replace") as f:
                for line in f:
                    m = STATS_LINE.search(line)
                    if m:
                        count = int(m.group(1))
        except OSError:
            continue
        if count is not None:
            per_kind.setdefault(kind, []).append(count)
    if not per_kind or not ticks:
        return None
    return {kind: statistics.mean(v) / ticks for kind, v in per_kind.items()} | {
        "all_processes": sum(sum(v) for v in per_kind.values()) / ticks}


def tick_timing_from_file(run_dir):
    """The world's own per-tick wall times (tick_timing.csv, column tick_wall_s), or None."""
    path = os.path.join(run_dir, "tick_timing.csv")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        header = f.readline().strip().split(",")
        if "tick_wall_s" not in header:
            return None
        col = header.index("tick_wall_s")
        values = []
        for line in f:
            parts = line.strip().split(",")
            if len(parts) > col:
                try:
                    values.append(float(parts[col]))
                except ValueError:
                    pass
    return values or None


def lateness_p99(result):
    """p99 of result.json's tick_lateness_s (a list of seconds, an object with p99, or one number); or None."""
    if not isinstance(result, dict):
        return None
    # The world writes its wall-clock figures under "timing".
    value = result.get("tick_lateness_s", result.get("timing", {}).get("tick_lateness_s"))
    if value is None:
        return None
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, list):
        return percentile([float(x) for x in value], 99)
    if isinstance(value, dict):
        for key in ("p99", "p99_s"):
            if key in value:
                return float(value[key])
    return None


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


class LogFollower:
    """Follows a log file as it grows (inotify, no polling) and hands each line to a callback
    with this process's monotonic time of arrival.

    Reading the world's log directly (rather than run.sh's copy through tail and sed) keeps
    the arrival times close to the world's writes; they still include this process's wake-up
    latency, which a loaded machine makes large (lines then arrive in batches).
    """

    IN_MODIFY, IN_CREATE, IN_CLOSE_WRITE, IN_CLOEXEC = 0x2, 0x100, 0x8, 0o2000000

    def __init__(self, directory, name, on_line):
        import ctypes
        import ctypes.util
        self._libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        self.directory, self.name, self.on_line = directory, name, on_line
        self._fd = self._libc.inotify_init1(self.IN_CLOEXEC)
        if self._fd < 0:
            raise OSError(ctypes.get_errno(), "inotify_init1")
        self._dir_watch = self._libc.inotify_add_watch(self._fd, directory.encode(), self.IN_CREATE)
        self._stop_r, self._stop_w = os.pipe()
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._file = None
        self._partial = ""

    def start(self):
        self._thread.start()

    def stop(self):
        os.write(self._stop_w, b"x")
        self._thread.join()
        os.close(self._fd)
        os.close(self._stop_r)
        os.close(self._stop_w)
        if self._file:
            self._file.close()

    def _open(self):
        if self._file is None:
            path = os.path.join(self.directory, self.name)
            if os.path.exists(path):
                self._libc.inotify_add_watch(self._fd, path.encode(), self.IN_MODIFY | self.IN_CLOSE_WRITE)
                self._file = open(path, errors="replace")

    def _drain(self):
        self._open()
        if self._file is None:
            return
        data = self._file.read()
        if not data:
            return
        now = time.monotonic()
        data = self._partial + data
        lines = data.split("\n")
        self._partial = lines.pop()
        for line in lines:
            self.on_line(now, line)

    def _loop(self):
        import select
        while True:
            self._drain()
            ready, _, _ = select.select([self._fd, self._stop_r], [], [])
            if self._fd in ready:
                os.read(self._fd, 65536)
            if self._stop_r in ready:
                self._drain()
                if self._partial:
                    self.on_line(time.monotonic(), self._partial)
                return


def run_once(build, scenario, run_dir, extra_args=(), timeout_s=300, step_s=0.05, sampler_interval_s=0.5,
             sample_processes=True, expected_processes=None, log=print, tick_lines=False):
    """Runs deploy/run.sh once; returns a dict of measurements (see swarm_bench's --help)."""
    run_dir = os.path.abspath(run_dir)
    # A fresh, empty folder: an older run's lines must not be read as this one's, and run.sh
    # may refuse a folder that holds another run.
    if os.path.isdir(run_dir) and os.listdir(run_dir):
        raise SystemExit(f"bench: run folder {run_dir} exists and is not empty; choose another --out")
    os.makedirs(run_dir, exist_ok=True)
    scenario = os.path.abspath(scenario)
    # One progress line a second (the first at tick 1) still marks the tick loop for the CPU window.
    cmd = [build.run_sh, scenario, "--out", run_dir, "--timeout", str(int(timeout_s)), "--progress-interval",
           "0" if tick_lines else "1", *extra_args]
    env = dict(os.environ, BUILD_DIR=build.build_dir)
    sampler = ProcessSampler(scenario, expected_processes, sampler_interval_s) if sample_processes else None
    ticks_seen = []  # (monotonic time, tick)
    marks = {}       # event name -> monotonic time
    started = time.monotonic()

    def on_world_line(now, line):
        m = TICK_LINE.match(line)
        if m:
            tick = int(m.group(2))
            if "first_tick" not in marks and tick >= 1:
                marks["first_tick"] = now
                if sampler:
                    sampler.snapshot("first_tick")
            ticks_seen.append((now, tick))
        elif "lock-step run starts" in line:
            marks.setdefault("loop_start", now)
        elif line.startswith("world: scenario") and "realtime mode" in line:
            marks.setdefault("loop_start", now)
        elif line.startswith("world: outcome") and "outcome" not in marks:
            marks["outcome"] = now
            if sampler:
                sampler.snapshot("last_tick", with_pss=True)

    follower = LogFollower(run_dir, "world.log", on_world_line)
    follower.start()
    # run.sh's own output stays beside the run folder, which is run.sh's alone.
    with open(run_dir + ".run_sh.stderr", "w") as err, open(run_dir + ".run_sh.stdout", "w") as out_copy:
        proc = subprocess.Popen(cmd, stdout=out_copy, stderr=err, env=env, start_new_session=True)
        if sampler:
            sampler.start()
        try:
            # run.sh's own --timeout ends the run; this covers its teardown going wrong.
            rc = proc.wait(timeout=timeout_s + 120)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            rc = proc.wait()
        finally:
            follower.stop()
            if sampler:
                sampler.stop()
    wall_total = time.monotonic() - started
    with open(run_dir + ".tick_arrivals.csv", "w") as f:
        f.write("tick,arrival_s\n")
        for t, k in ticks_seen:
            f.write(f"{k},{t - started:.6f}\n")

    result = read_json(os.path.join(run_dir, "result.json")) or {}
    ticks = int(result.get("ticks") or (ticks_seen[-1][1] if ticks_seen else 0))

    # Per-tick wall from the progress lines: consecutive distinct ticks. Lines that came in
    # one read share one arrival time; when many do, the spread of arrival times says more
    # about this process's wake-ups than about the ticks, so no median / p99 is derived.
    per_tick = []
    batched = 0
    last_t, last_k = None, None
    for t, k in ticks_seen:
        if last_k is not None and k > last_k:
            per_tick.append((t - last_t) / (k - last_k))
            batched += t == last_t
        if last_k is None or k > last_k:
            last_t, last_k = t, k
    batched_fraction = batched / len(per_tick) if per_tick else None
    source = "progress lines"
    if batched_fraction is not None and batched_fraction > 0.05:
        per_tick = []
        source = "progress lines (batched: no per-tick spread)"
    from_file = tick_timing_from_file(run_dir)
    if from_file:
        per_tick, source = from_file, "tick_timing.csv"
    # The CPU window opens when the first tick line is read; lines read with it were already
    # written by then, so the window starts at the last tick of that read.
    window_start_tick = max((k for t, k in ticks_seen if t == marks.get("first_tick")), default=None)
    window_ticks = (ticks - window_start_tick) if window_start_tick is not None and ticks > window_start_tick else 0
    window_wall = (marks["outcome"] - marks["first_tick"]) if "outcome" in marks and "first_tick" in marks else None
    loop_wall = (marks["outcome"] - marks["loop_start"]) if "outcome" in marks and "loop_start" in marks else None
    speedup_ticks = (ticks * step_s / loop_wall) if loop_wall and ticks else None
    if source == "tick_timing.csv" and per_tick and sum(per_tick) > 0:
        speedup_ticks = len(per_tick) * step_s / sum(per_tick)

    record = {
        "run_dir": run_dir,
        "exit_code": rc,
        "outcome": result.get("outcome"),
        "failure": result.get("failure"),
        "ticks": ticks,
        "sim_time_s": result.get("sim_time_s"),
        "world_wall_time_s": result.get("wall_time_s"),
        "run_sh_wall_s": wall_total,
        "startup_wall_s": (marks["loop_start"] - started) if "loop_start" in marks else None,
        "tick_loop_wall_s": loop_wall,
        "lost_vessels": len(result.get("lost_vessels") or []),
        "collisions": result.get("collisions"),
        "tick_wall_source": source,
        "tick_wall_s_median": statistics.median(per_tick) if per_tick else None,
        "tick_wall_s_p99": percentile(per_tick, 99),
        "tick_wall_s_mean": (loop_wall / ticks) if loop_wall and ticks else None,
        "tick_wall_batched_fraction": batched_fraction,
        "speedup_tick_loop": speedup_ticks,
        "speedup_run": (result["sim_time_s"] / result["wall_time_s"])
        if result.get("sim_time_s") and result.get("wall_time_s") else None,
        "tick_lateness_s_p99": lateness_p99(result),
        "samples_per_tick": samples_per_tick(run_dir, ticks),
        "cpu_window_ticks": window_ticks,
        "cpu_window_wall_s": window_wall,
        "processes": sampler.per_kind(window_ticks) if sampler else None,
    }
    log(f"    -> exit {rc}, {record['outcome']}, {ticks} ticks, "
        f"mean tick {fmt_ms(record['tick_wall_s_mean'])} ms, median {fmt_ms(record['tick_wall_s_median'])} ms, "
        f"speed-up x{fmt(record['speedup_tick_loop'], 1)}, "
        f"{record['lost_vessels']} lost, {wall_total:.1f} s")
    return record


def fmt(value, digits=1):
    return "-" if value is None else f"{value:.{digits}f}"


def fmt_ms(seconds, digits=2):
    return "-" if seconds is None else f"{seconds * 1000.0:.{digits}f}"


def machine_info():
    info = {"cores": os.cpu_count()}
    try:
        info["load_average_at_start"] = list(os.getloadavg())
    except OSError:
        pass
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    info["cpu"] = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return info
