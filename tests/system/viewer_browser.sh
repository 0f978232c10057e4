#!/usr/bin/env bash
# End to end in a browser: Debian's chromium (headless, driven by playwright-core) loads the
# live page of a run started with `run.sh --view`, sees the vessels move while the hunt is
# on, then replays the finished run from its log (pause, slider, speed). Screenshots go to
# $BUILD_DIR/test-output/viewer_browser/. Runs inside the test's loopback-only namespace.
source "$(dirname "$0")/lib.sh"

browser_dir=$source_dir/tests/browser
[[ -f "$browser_dir/node_modules/playwright-core/package.json" ]] ||
  fail "playwright-core is not installed: run tests/browser/setup.sh (deploy/test.sh does)"
chromium=${CHROMIUM:-/usr/lib/chromium/chromium}
[[ -x "$chromium" ]] || fail "Debian's chromium not found at $chromium (deploy/setup.sh installs it)"
out=${BUILD_DIR:-$source_dir/build}/test-output/viewer_browser
rm -rf "$out"
mkdir -p "$out"
port=8790

# The browser first, so that it is on the page before the hunt starts moving.
node "$browser_dir/viewer_page.mjs" --mode live --url "http://127.0.0.1:$port/" --out "$out" \
  --ready "$scratch/browser-ready" >"$scratch/live.log" 2>&1 &
browser=$!
kill_at_exit "$browser"
for _ in $(seq 300); do [[ -f "$scratch/browser-ready" ]] && break; kill -0 "$browser" 2>/dev/null || break; sleep 0.1; done
[[ -f "$scratch/browser-ready" ]] || fail "chromium did not start: $(cat "$scratch/live.log")"

run_dir=$scratch/live
"$run_sh" "$source_dir/deploy/scenarios/default.yaml" --out "$run_dir" --domain 13 --view --view-port "$port" --view-linger 3 \
  >"$scratch/run.log" 2>&1 || fail "run.sh --view exited $?: $(tail -n 5 "$scratch/run.log")"
grep -q "view: http://127.0.0.1:$port/" "$scratch/run.log" || fail "run.sh --view printed no address"
grep -q "the viewer stays at http://127.0.0.1:$port/ for 3 s" "$scratch/run.log" || fail "run.sh --view-linger 3 did not keep the viewer up after the run"
all_exited_zero "$run_dir"
expect_json "$run_dir/processes.json" '"viewer" in r' True
status=0
wait "$browser" || status=$?
sed 's/^/  live page: /' "$scratch/live.log"
((status == 0)) || fail "the live page check failed (exit $status)"
[[ -s "$out/live.png" && -s "$out/live-finished.png" ]] || fail "no live screenshots in $out"

"$bin_dir/usv_viewer" --run "$run_dir" --port 0 >"$scratch/viewer.log" 2>&1 &
viewer=$!
kill_at_exit "$viewer"
for _ in $(seq 50); do grep -q "http://127.0.0.1:" "$scratch/viewer.log" && break; sleep 0.1; done
url=$(grep -o "http://127.0.0.1:[0-9]*/" "$scratch/viewer.log") || fail "viewer printed no address"
status=0
node "$browser_dir/viewer_page.mjs" --mode replay --url "$url" --out "$out" >"$scratch/replay.log" 2>&1 || status=$?
sed 's/^/  replay page: /' "$scratch/replay.log"
((status == 0)) || fail "the replay page check failed (exit $status)"
kill "$viewer"
[[ -s "$out/replay.png" ]] || fail "no replay screenshot in $out"
pass "live and replay pages checked in chromium; screenshots in $out"
