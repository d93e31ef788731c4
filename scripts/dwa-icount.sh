#!/bin/sh
# Instructions per DWA cycle of the `dwa_loop` example's cases, load-independent (valgrind's
# cachegrind; the difference of a 600- and a 200-cycle run over 400 cycles, so that setup drops
# out). The measure docs/performance.md compares builds by on this shared, noisy machine.
#
#   scripts/dwa-icount.sh                       # every case, this tree's release build
#   scripts/dwa-icount.sh safenav_cruise clutter
#   DWA_LOOP=/path/to/dwa_loop scripts/dwa-icount.sh   # another build
#
# Cases: {safenav,paper}_{approach,cruise} (samples_20x20), pp_{safenav,paper}_{approach,cruise}
# (paper_parameters), clutter (the eight gap cycles, per cycle).
set -eu
cd "$(dirname "$0")/.."
if [ -z "${DWA_LOOP:-}" ]; then
    cargo build --release -q -p safenav --example dwa_loop
    DWA_LOOP=target/release/examples/dwa_loop
fi
command -v valgrind >/dev/null || { echo "dwa-icount: valgrind is not installed" >&2; exit 1; }
ic() { valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file=/dev/null "$@" 2>&1 |
    sed -n 's/.*I *refs: *//p' | tr -d ,; }
cases=${*:-"safenav_approach safenav_cruise paper_approach paper_cruise pp_safenav_approach pp_safenav_cruise pp_paper_approach pp_paper_cruise clutter"}
for c in $cases; do
    case $c in
    clutter)
        a=$(ic "$DWA_LOOP" clutter 20x); b=$(ic "$DWA_LOOP" clutter 60x)
        echo "clutter $(((b - a) / 320))" ;;
    pp_*)
        s=${c#pp_}; p=${s%_*}; st=${s#*_}
        a=$(ic "$DWA_LOOP" loop paper_parameters "$p" "$st" 200x)
        b=$(ic "$DWA_LOOP" loop paper_parameters "$p" "$st" 600x)
        echo "$c $(((b - a) / 400))" ;;
    *)
        p=${c%_*}; st=${c#*_}
        a=$(ic "$DWA_LOOP" loop samples_20x20 "$p" "$st" 200x)
        b=$(ic "$DWA_LOOP" loop samples_20x20 "$p" "$st" 600x)
        echo "$c $(((b - a) / 400))" ;;
    esac
done
