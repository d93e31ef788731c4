#!/bin/sh
# Times the PythonRobotics peers (../shared/peers/pythonrobotics, unchanged) against the matching
# safenav cases in one run, on this machine, and prints a Markdown table of times and ratios to
# paste into docs/performance.md (also written to out/bench-peers/peers.md).
#
# - A*: PythonRobotics' `AStarPlanner` on its own default map (main(): 2 m cells, robot radius
#   1 m, start (10, 10), goal (50, 50)). Its obstacle grid is exported as a Moving AI map, and
#   `safenav plan --planner astar --corner-cutting --heuristic euclidean` (the peer's model: 8
#   moves with corner cutting, Euclidean heuristic) solves the same problem; the path lengths are
#   compared. safenav's time is `search_time_ms` (the peer's `planning` is its search) and, apart,
#   `setup_ms`.
# - DWA: `dwa_control` of the peer's default Config from its initial state, against criterion's
#   median of safenav's `dwa_cycle/samples_20x20/*` cycles (400 samples, 3 s horizon) from
#   `cargo bench -p safenav --bench local_planning` (run here unless SKIP_DWA_BENCH=1).
#
# Creates its own virtualenv (numpy, matplotlib from PyPI) in out/bench-peers/venv.
#
#   scripts/bench-peers.sh            # REPEATS=20 SKIP_DWA_BENCH=1 scripts/bench-peers.sh
set -eu
cd "$(dirname "$0")/.."
root=$(pwd)
peers="$root/../shared/peers/pythonrobotics"
out="$root/out/bench-peers"
repeats=${REPEATS:-10}
mkdir -p "$out"

if [ ! -x "$out/venv/bin/python" ]; then
    python3 -m venv "$out/venv"
    "$out/venv/bin/pip" install --quiet numpy matplotlib
fi
py="$out/venv/bin/python"

cargo build --release -p safenav-cli
safenav="$root/target/release/safenav"

# --- the peers, timed in Python -------------------------------------------------------------
MPLBACKEND=Agg PYTHONPATH="$peers" "$py" - "$out" "$repeats" <<'EOF'
import json, math, sys, time
import numpy as np
import a_star
import dynamic_window_approach as dwa

a_star.show_animation = False
dwa.show_animation = False
out, repeats = sys.argv[1], int(sys.argv[2])

# A*: the default map of a_star.main().
sx, sy, gx, gy, grid_size, robot_radius = 10.0, 10.0, 50.0, 50.0, 2.0, 1.0
ox, oy = [], []
for i in range(-10, 60): ox.append(i); oy.append(-10.0)
for i in range(-10, 60): ox.append(60.0); oy.append(i)
for i in range(-10, 61): ox.append(i); oy.append(60.0)
for i in range(-10, 61): ox.append(-10.0); oy.append(i)
for i in range(-10, 40): ox.append(20.0); oy.append(i)
for i in range(0, 40): ox.append(40.0); oy.append(60.0 - i)
times = []
for _ in range(repeats):
    planner = a_star.AStarPlanner(ox, oy, grid_size, robot_radius)
    t = time.perf_counter()
    rx, ry = planner.planning(sx, sy, gx, gy)
    times.append(time.perf_counter() - t)
length = sum(math.hypot(rx[i + 1] - rx[i], ry[i + 1] - ry[i]) for i in range(len(rx) - 1))
# Its obstacle grid as a Moving AI map (row 0 = top line), and the start / goal cells.
w, h = planner.x_width, planner.y_width
rows = []
for r in range(h):
    iy = h - 1 - r
    rows.append("".join("@" if planner.obstacle_map[ix][iy] else "." for ix in range(w)))
with open(f"{out}/pythonrobotics_astar.map", "w") as f:
    f.write(f"type octile\nheight {h}\nwidth {w}\nmap\n" + "\n".join(rows) + "\n")
cell = lambda x, y: (planner.calc_xy_index(x, planner.min_x), h - 1 - planner.calc_xy_index(y, planner.min_y))

# DWA: one control cycle of the default Config from main()'s initial state.
config = dwa.config
x = np.array([0.0, 0.0, math.pi / 8.0, 0.0, 0.0])
goal = np.array([10.0, 10.0])
dwa_times = []
for _ in range(repeats):
    t = time.perf_counter()
    dwa.dwa_control(x, config, goal, config.ob)
    dwa_times.append(time.perf_counter() - t)
v_samples = int(round((config.max_accel * config.dt * 2) / config.v_resolution)) + 1
json.dump({
    "astar_ms": sorted(times)[len(times) // 2] * 1e3,
    "astar_min_ms": min(times) * 1e3,
    "astar_length_m": length,
    "start_cell": cell(sx, sy), "goal_cell": cell(gx, gy), "grid_size": grid_size,
    "dwa_ms": sorted(dwa_times)[len(dwa_times) // 2] * 1e3,
    "dwa_min_ms": min(dwa_times) * 1e3,
}, open(f"{out}/python.json", "w"))
EOF

# --- the matching safenav A* case -------------------------------------------------------------
start=$("$py" -c "import json; c = json.load(open('$out/python.json'))['start_cell']; print(f'{c[0]},{c[1]}')")
goal=$("$py" -c "import json; c = json.load(open('$out/python.json'))['goal_cell']; print(f'{c[0]},{c[1]}')")
i=0
: >"$out/safenav_astar.jsonl"
while [ "$i" -lt "$repeats" ]; do
    "$safenav" plan --map "$out/pythonrobotics_astar.map" --resolution 2 --start-cell "$start" \
        --goal-cell "$goal" --planner astar --profile paper --corner-cutting \
        --heuristic euclidean --json >>"$out/safenav_astar.jsonl"
    i=$((i + 1))
done

# --- the DWA cycles (criterion) -------------------------------------------------------------
if [ "${SKIP_DWA_BENCH:-0}" != 1 ]; then
    cargo bench -p safenav --bench local_planning -- samples_20x20 --warm-up-time 1 \
        --measurement-time 3 >"$out/local_planning.txt" 2>&1
fi

# --- the table ------------------------------------------------------------------------------
"$py" - "$out" "$root" <<'EOF'
import glob, json, os, subprocess, sys
out, root = sys.argv[1], sys.argv[2]
p = json.load(open(f"{out}/python.json"))
runs = [json.loads(l) for l in open(f"{out}/safenav_astar.jsonl")]
search = sorted(r["search_time_ms"] for r in runs)[len(runs) // 2]
setup = sorted(r["setup_ms"] for r in runs)[len(runs) // 2]
ours_len = runs[0]["path_length_m"]
load = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
lines = [
    f"Machine: {os.cpu_count()} cores, {cpu}; load at the end of the run: `{load}`",
    "",
    "| case | PythonRobotics (ms, median) | safenav (ms, median) | ratio |",
    "|---|---|---|---|",
    f"| A* on a_star.py's default map (search; path {p['astar_length_m']:.3f} m vs {ours_len:.3f} m) "
    f"| {p['astar_ms']:.2f} | {search:.4f} (setup {setup:.4f}) | {p['astar_ms'] / search:.0f}x |",
]
crit = sorted(glob.glob(f"{root}/target/criterion/dwa_cycle_samples_20x20_*/new/estimates.json"))
crit += sorted(glob.glob(f"{root}/target/criterion/dwa_cycle/samples_20x20/*/*/new/estimates.json"))
for path in crit:
    median_ns = json.load(open(path))["median"]["point_estimate"]
    name = os.path.relpath(os.path.dirname(os.path.dirname(path)), f"{root}/target/criterion")
    lines.append(
        f"| DWA cycle, `dwa_control` default Config vs `{name}` (400 samples, 3 s) "
        f"| {p['dwa_ms']:.2f} | {median_ns / 1e6:.4f} | {p['dwa_ms'] * 1e6 / median_ns:.0f}x |"
    )
text = "\n".join(lines) + "\n"
open(f"{out}/peers.md", "w").write(text)
print(text)
EOF
