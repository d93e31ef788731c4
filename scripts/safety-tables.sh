#!/bin/sh
# Prints the safety tables of issue 10 (markdown) for the current navigator:
#   1. static runs of every paper built-in: driven min_wall_gap_m vs the planned gap
#      (improved A*'s DNO minus the radius) and the target min(margin, planned gap) - 5 mm;
#   2. every paper built-in x seeds 1..SEEDS with one random moving obstacle (fusion, safenav):
#      reached / moving_into / hit_at_rest / stuck / timeout, near misses;
#   3. `bench soak --runs SOAK_RUNS --seed 1`: outcomes by collision kind, near misses, cycle times;
#   4. the safe-driving built-ins (fixed moving obstacles, both directions) for fusion (safenav
#      and paper) and A*-DWA (safenav).
# Runs in a few minutes on 2 cores (release build; JOBS simulations at a time).
#
#   scripts/safety-tables.sh >tables.md       # or: SEEDS=20 SOAK_RUNS=200 JOBS=2 scripts/safety-tables.sh
set -eu
cd "$(dirname "$0")/.."
SEEDS=${SEEDS:-100}
SOAK_RUNS=${SOAK_RUNS:-1000}
JOBS=${JOBS:-2}
MARGIN_M=${MARGIN_M:-0.05} # the safenav profile's clearance_margin_m, for the static target
if [ -n "${SAFENAV_BIN:-}" ]; then
    bin=$SAFENAV_BIN # a prebuilt binary (skips the build)
else
    cargo build --release -q -p safenav-cli
    bin=$PWD/target/release/safenav
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

safety="corridor-head-on doorway-patrol overtaking two-crossers"
all=$("$bin" scenarios | sed -n 's/^builtin:\([^ ]*\).*/\1/p')
paper=""
for n in $all; do
    case " $safety " in *" ${n%-reverse} "*) ;; *) paper="$paper $n" ;; esac
done
new=""
for n in $safety; do new="$new $n $n-reverse"; done

# One job per line: "ARGS..." -> one JSON line (or an error line) per job. Each job writes its
# own file, so parallel jobs never interleave.
run_jobs() {
    d=$(mktemp -d -p "$tmp")
    xargs -P "$JOBS" -L 1 sh -c 'f=$(mktemp -p "$1"); shift 2; "$0" simulate --json "$@" >"$f" 2>&1 || true' "$bin" "$d" --
    cat "$d"/*
}

for n in $paper; do
    echo "--scenario builtin:$n --static-only --algorithm fusion --profile safenav"
    echo "--scenario builtin:$n --static-only --algorithm fusion --profile paper"
    echo "--scenario builtin:$n --static-only --algorithm astar-dwa --profile safenav"
done | run_jobs >"$tmp/static.jsonl"

for n in $paper; do
    s=1
    while [ "$s" -le "$SEEDS" ]; do
        echo "--scenario builtin:$n --seed $s --algorithm fusion --profile safenav"
        s=$((s + 1))
    done
done | run_jobs >"$tmp/moving.jsonl"

for n in $new; do
    echo "--scenario builtin:$n --algorithm fusion --profile safenav"
    echo "--scenario builtin:$n --algorithm fusion --profile paper"
    echo "--scenario builtin:$n --algorithm astar-dwa --profile safenav"
done | run_jobs >"$tmp/new.jsonl"

"$bin" bench soak --runs "$SOAK_RUNS" --seed 1 --threads "$JOBS" --json >"$tmp/soak.json"

python3 - "$tmp" "$SEEDS" "$SOAK_RUNS" "$MARGIN_M" "$paper" "$new" <<'PY'
import json, sys, collections
tmp, seeds, soak_runs, margin = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
paper, new = sys.argv[5].split(), sys.argv[6].split()

def load(name):
    out = []
    for line in open(f"{tmp}/{name}"):
        line = line.strip()
        if line.startswith("{"):
            out.append(json.loads(line))
        elif line:
            print(f"<!-- error: {line} -->")
    return out

def f3(v):
    return "-" if v is None else f"{v:.3f}"

def name(r):
    return r["scenario"].removeprefix("builtin:")

def kind(r):
    return r["collision_kind"] or r["outcome"]

print("### Static runs (no moving obstacle)\n")
print(f"Target: fusion (safenav) reaches the goal with min_wall_gap_m >= min({margin}, planned gap) - 0.005 m.\n")
print("| scenario | planned gap (improved A*) | target | fusion safenav: outcome, min_wall_gap_m, time | meets target | fusion paper: min_wall_gap_m | A*-DWA safenav: outcome, min_wall_gap_m |")
print("|---|---|---|---|---|---|---|")
st = {(name(r), r["algorithm"], r["profile"]): r for r in load("static.jsonl")}
for n in paper:
    fs = st.get((n, "fusion", "safenav"))
    fp = st.get((n, "fusion", "paper"))
    ad = st.get((n, "astar-dwa", "safenav"))
    if fs is None:
        print(f"| {n} | run failed | | | | | |")
        continue
    planned = fs["planned_wall_gap_m"]
    target = None if planned is None else min(margin, planned) - 0.005
    ok = fs["outcome"] == "reached" and target is not None and fs["min_wall_gap_m"] >= target
    print(f"| {n} | {f3(planned)} | {f3(target)} | {fs['outcome']}, {f3(fs['min_wall_gap_m'])}, {fs['travel_time_s']:.2f} s | {'yes' if ok else 'NO'} "
          f"| {f3(fp and fp['min_wall_gap_m'])} | {ad['outcome'] if ad else '-'}, {f3(ad and ad['min_wall_gap_m'])} |")

print(f"\n### One random moving obstacle, seeds 1-{seeds} (fusion, safenav)\n")
print("Targets: >= 97% reached, 0 moving_into, hit_at_rest < 2%.\n")
print("| scenario | runs | reached | moving_into | of which approach >= 0.1 m/s | hit_at_rest | stuck | timeout | runs with near misses | min wall gap (no collision) | min moving gap (no collision) |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
mv = load("moving.jsonl")
tot = collections.Counter()
bad = []
for n in paper + ["all"]:
    rs = [r for r in mv if n == "all" or name(r) == n]
    c = collections.Counter(kind(r) for r in rs)
    ok = [r for r in rs if r["collision"] is None]
    wall = min((r["min_wall_gap_m"] for r in ok), default=None)
    dyn = min((r["min_dynamic_gap_m"] for r in ok if r["min_dynamic_gap_m"] is not None), default=None)
    nm = sum(1 for r in rs if r["near_misses"] > 0)
    fast = sum(1 for r in rs if r["collision_kind"] == "moving_into" and r["collision"]["robot_approach_speed_m_s"] >= 0.1)
    pct = lambda k: f"{c[k]} ({100 * c[k] / len(rs):.1f}%)" if n == "all" and rs else str(c[k])
    label = "**all**" if n == "all" else n
    print(f"| {label} | {len(rs)} | {pct('reached')} | {pct('moving_into')} | {fast} | {pct('hit_at_rest')} | {pct('stuck')} | {pct('timeout')} | {nm} | {f3(wall)} | {f3(dyn)} |")
for r in sorted(mv, key=lambda r: (paper.index(name(r)) if name(r) in paper else 99, r["seed"])):
    if r["collision_kind"] == "moving_into":
        c = r["collision"]
        bad.append(f"{name(r)} seed {r['seed']}: robot {c['robot_speed_m_s']:.2f} m/s ({c['robot_approach_speed_m_s']:.2f} toward), obstacle {c['obstacle_speed_m_s']:.2f} m/s at {c['t_s']:.1f} s")
if bad:
    print("\nmoving_into collisions: " + "; ".join(bad))

print(f"\n### bench soak --runs {soak_runs} --seed 1\n")
s = json.load(open(f"{tmp}/soak.json"))
print("| profile | reached | moving_into | hit_at_rest | stuck | timeout | aborted/error | near-miss cycles | runs with near misses | min wall gap | min moving gap | cycle p99 max (ms) | cycle max (ms) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for p in ("safenav", "paper"):
    c = s[p]
    print(f"| {p} | {c['reached']} ({100 * c['reached'] / s['runs']:.1f}%) | {c['moving_into']} | {c['hit_at_rest']} | {c['stuck']} | {c['timeout']} | {c['aborted'] + c['error']} "
          f"| {c['near_misses']} | {c['runs_with_near_misses']} | {f3(c['min_wall_gap_m'])} | {f3(c['min_dynamic_gap_m'])} | {c['cycle_ms_p99_max']:.3f} | {c['cycle_ms_max']:.3f} |")
print(f"\ninvariant violations: {s['invariant_violations']['count']}")
for p in ("safenav", "paper"):
    for m in s[p]["first_moving_into"]:
        print(f"- moving_into ({p}): {m}")

print("\n### Safe-driving scenarios (fixed moving obstacles)\n")
print("Target: reached without collision (fusion, safenav), both directions.\n")
print("| scenario | fusion safenav | fusion paper | A*-DWA safenav |")
print("|---|---|---|---|")
nw = load("new.jsonl")
by = {(name(r), r["algorithm"], r["profile"]): r for r in nw}
for n in new:
    cells = []
    for key in (("fusion", "safenav"), ("fusion", "paper"), ("astar-dwa", "safenav")):
        r = by.get((n,) + key)
        if r is None:
            cells.append("-")
            continue
        txt = f"{kind(r)} {r['outcome_time_s']:.1f} s, wall {f3(r['min_wall_gap_m'])}, moving {f3(r['min_dynamic_gap_m'])}"
        if r["collision"]:
            txt += f", robot {r['collision']['robot_speed_m_s']:.2f} m/s"
        cells.append(txt)
    print(f"| {n} | " + " | ".join(cells) + " |")
PY
