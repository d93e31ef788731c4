#!/usr/bin/env bash
# One-script fake-robot demo: roscore (unless one answers), safenav-ros, and the fake robot on
# paper-20 (or MAP_YAML START GOAL), then a picture of the driven path. Every process started
# here is stopped by its id on exit.
#
#   scripts/ros/demo.sh                       # paper-20, a walker crossing the path
#   scripts/ros/demo.sh MAP.yaml X,Y,YAW X,Y  # your map_server map
set -euo pipefail
cd "$(dirname "$0")/../.."
export ROS_MASTER_URI=${ROS_MASTER_URI:-http://localhost:11311} ROS_HOSTNAME=${ROS_HOSTNAME:-localhost}
OUT=${OUT:-target/ros-demo}
mkdir -p "$OUT"

cargo build --release -p safenav-ros -p safenav-cli

PIDS=()
cleanup() {
  for pid in "${PIDS[@]}"; do kill -INT -- "-$pid" 2>/dev/null || true; done
  for pid in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -KILL -- "-$pid" 2>/dev/null || true
  done
}
trap cleanup EXIT

if ! rostopic list >/dev/null 2>&1; then
  setsid roscore >"$OUT/roscore.log" 2>&1 &
  PIDS+=($!)
  until rostopic list >/dev/null 2>&1; do sleep 0.2; done
fi

if [ $# -ge 3 ]; then
  MAP_YAML=$1 START=$2 GOAL=$3 RADIUS=${RADIUS:-0.1} MOVING=()
else
  target/release/safenav export-map --map builtin:paper-20 --out "$OUT" >/dev/null
  MAP_YAML=$OUT/paper-20.yaml
  read -r START GOAL RADIUS < <(/usr/bin/python3 -c "
import json; t = json.load(open('$OUT/paper-20-task.json'))
print(','.join(map(str, t['start'])), ','.join(map(str, t['goal'])), t['robot_radius_m'])")
  MOVING=(--moving 0.8,1.8,3.2,1.8,0.15,0.1)
fi
printf 'radius_m = %s\n' "$RADIUS" >"$OUT/node.toml"

setsid target/release/safenav-ros --config "$OUT/node.toml" 2>"$OUT/node.log" &
PIDS+=($!)
sleep 1
echo "map $MAP_YAML, start $START, goal $GOAL; watch: rostopic echo /safenav/status"
set +e
/usr/bin/python3 scripts/ros/fake_robot.py --map "$MAP_YAML" --start="$START" --goal="$GOAL" \
  --radius "$RADIUS" "${MOVING[@]}" --trace "$OUT/trace.csv" | tee "$OUT/result.json"
code=${PIPESTATUS[0]}
set -e
/usr/bin/python3 scripts/ros/plot_run.py --map "$MAP_YAML" --trace "$OUT/trace.csv" \
  --goal="$GOAL" --radius "$RADIUS" "${MOVING[@]}" --out "$OUT/run.svg"
echo "driven path: $OUT/run.svg; node log: $OUT/node.log"
exit "$code"
