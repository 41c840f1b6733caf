#!/usr/bin/env bash
# Time to a converged point (issue 3): the paper's relaxation of a swollen FCC packing,
# greenpack (damped protocol and FIRE) against LAMMPS running the same protocol
# (bench/lammps/relax.in: same swelling, damped dynamics, residual <= 1e-5 F0 checked every
# 100 steps) on the same cores. Usage: run_protocol_bench.sh BUILD CELLS "MU:S MU:S ..."
# e.g. bench/run_protocol_bench.sh build 20 "0.05:0.0151 1:0.0125"
set -euo pipefail
BUILD=${1:-build}; CELLS=${2:-20}; POINTS=${3:-"0.05:0.01"}
THREADS=${THREADS:-2}
HERE=$(cd "$(dirname "$0")" && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
printf "%-8s %-6s %-10s %-9s | %-16s %-16s | %-16s | %-8s %-8s\n" "N" "mu" "s" "F_app" "greenpack damped" "greenpack FIRE" "LAMMPS" "damped" "FIRE"
printf "%-8s %-6s %-10s %-9s | %-16s %-16s | %-16s | %-8s %-8s\n" "" "" "" "(damped)" "steps / s" "steps / s" "steps / s" "speedup" "speedup"
for pt in $POINTS; do
  mu=${pt%%:*}; s=${pt##*:}
  "$BUILD/bench/protocol_bench" "$CELLS" "$mu" "$s" "$THREADS" "$TMP/state.data" >"$TMP/gp.out"
  n=$(sed -n 's/.*method=damped N=\([0-9]*\).*/\1/p' "$TMP/gp.out")
  gd=$(sed -n 's/.*method=damped.*steps=\([0-9]*\) seconds=\([0-9.]*\).*/\1 \2/p' "$TMP/gp.out")
  fa=$(sed -n 's/.*method=damped.*apparent_force=\([^ ]*\).*/\1/p' "$TMP/gp.out")
  gf=$(sed -n 's/.*method=fire.*steps=\([0-9]*\) seconds=\([0-9.]*\).*/\1 \2/p' "$TMP/gp.out")
  (cd "$TMP" && mpirun --allow-run-as-root --oversubscribe -np "$THREADS" lmp -in "$HERE/lammps/relax.in" \
      -var data state.data -var mu "$mu" -log none -screen lmp.screen >/dev/null)
  lsteps=$(sed -n 's/.*halt condition .* met on step \([0-9]*\) .*/\1/p' "$TMP/lmp.screen" | tail -1)
  [ -n "$lsteps" ] || lsteps="no-halt"
  lsec=$(sed -n 's/^Loop time of \([^ ]*\) .*/\1/p' "$TMP/lmp.screen" | tail -1)
  read -r ds dt <<<"$gd"; read -r fs ft <<<"$gf"
  awk -v n="$n" -v mu="$mu" -v s="$s" -v fa="$fa" -v ds="$ds" -v dt="$dt" -v fs="$fs" -v ft="$ft" -v ls="$lsteps" -v lt="$lsec" 'BEGIN {
    printf "%-8s %-6s %-10s %-9.4g | %6s / %-7.1f %6s / %-7.1f | %6s / %-7.1f | %-8.1f %-8.1f\n", n, mu, s, fa, ds, dt, fs, ft, ls, lt, lt / dt, lt / ft }'
done
echo "(greenpack and LAMMPS on $THREADS threads / MPI ranks; times are the relaxation loop only)"
