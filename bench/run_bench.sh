#!/usr/bin/env bash
# `make bench`: greenpack against LAMMPS, side by side on the same input
# (bench/lammps/fcc_swollen.in; docs/validation.md, "Engine benchmark"), on 1 and 2 cores.
# Prints a table of atom-steps/s, ratios and peak memory per particle.
# Environment: CELLS (default 40 -> N = 256000), STEPS (200), MU (0.05).
set -euo pipefail
BUILD=${1:-build}
HERE=$(cd "$(dirname "$0")" && pwd)
CELLS=${CELLS:-40}; STEPS=${STEPS:-200}; MU=${MU:-0.05}
N=$((4 * CELLS * CELLS * CELLS))
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
TIME=/usr/bin/time

gp() {  # threads -> "rate peak_kb"
  $TIME -v "$BUILD/bench/engine_bench" "$CELLS" "$STEPS" "$1" "$MU" >"$TMP/gp.out" 2>"$TMP/gp.time"
  local rate kb
  rate=$(sed -n 's/.*atom_steps_per_s=\([^ ]*\).*/\1/p' "$TMP/gp.out")
  kb=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$TMP/gp.time")
  echo "$rate $kb"
}
lmp_run() {  # ranks -> "rate peak_kb"
  local launch=()
  [ "$1" -gt 1 ] && launch=(mpirun --allow-run-as-root --oversubscribe -np "$1")
  (cd "$TMP" && $TIME -v "${launch[@]}" lmp -in "$HERE/lammps/fcc_swollen.in" \
      -var n "$CELLS" -var mu "$MU" -var steps "$STEPS" -log none -screen lmp.screen >/dev/null 2>lmp.time)
  local loop kb
  loop=$(sed -n 's/^Loop time of \([^ ]*\) .*/\1/p' "$TMP/lmp.screen" | tail -1)
  # 1 rank: the peak RSS of lmp itself; 2 ranks: peak RSS of the largest process x ranks
  kb=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$TMP/lmp.time")
  awk -v n="$N" -v s="$STEPS" -v t="$loop" -v k="$kb" -v r="$1" 'BEGIN { printf "%.4g %.0f\n", n*s/t, k*r }'
}

echo "greenpack vs LAMMPS: FCC n=$CELLS (N=$N), phi=0.742, mu=$MU, centre swollen 2 % within 3 d, $STEPS steps"
echo "machine: $(nproc) cores, $(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)"
# Best of REPS runs each, interleaved, since timings on a shared machine drift.
REPS=${REPS:-3}
best() { awk 'BEGIN { b = 0 } { if ($1 > b) { b = $1; m = $2 } } END { print b, m }'; }
: >"$TMP/g1"; : >"$TMP/g2"; : >"$TMP/l1"; : >"$TMP/l2"
for _ in $(seq "$REPS"); do
  gp 1 >>"$TMP/g1"; lmp_run 1 >>"$TMP/l1"; gp 2 >>"$TMP/g2"; lmp_run 2 >>"$TMP/l2"
done
read -r g1 g1kb <<<"$(best <"$TMP/g1")"
read -r g2 g2kb <<<"$(best <"$TMP/g2")"
read -r l1 l1kb <<<"$(best <"$TMP/l1")"
read -r l2 l2kb <<<"$(best <"$TMP/l2")"
echo "best of $REPS runs each, interleaved"
grep -h "Setting atom values" -A1 "$TMP/lmp.screen" | tail -1 | sed 's/^/LAMMPS swelling: /' || true
awk -v n="$N" -v g1="$g1" -v g2="$g2" -v l1="$l1" -v l2="$l2" -v g1kb="$g1kb" -v g2kb="$g2kb" -v l1kb="$l1kb" -v l2kb="$l2kb" 'BEGIN {
  printf "%-22s %16s %12s %16s\n", "", "atom-steps/s", "vs LAMMPS", "bytes/particle"
  printf "%-22s %16.4g %12.2f %16.0f\n", "greenpack 1 thread", g1, g1 / l1, g1kb * 1024 / n
  printf "%-22s %16.4g %12.2f %16.0f\n", "greenpack 2 threads", g2, g2 / l2, g2kb * 1024 / n
  printf "%-22s %16.4g %12s %16.0f\n", "LAMMPS 1 rank", l1, "1", l1kb * 1024 / n
  printf "%-22s %16.4g %12s %16.0f\n", "LAMMPS 2 ranks", l2, "1", l2kb * 1024 / n
}'
echo "(memory: peak RSS of the whole process; LAMMPS 2 ranks: largest process x 2)"
b1=$("$BUILD/bench/stream_triad" 1 | sed -n 's/.*GB_per_s=\([^ ]*\).*/\1/p')
b2=$("$BUILD/bench/stream_triad" 2 | sed -n 's/.*GB_per_s=\([^ ]*\).*/\1/p')
bpa=$(sed -n 's/.*bytes_per_atom_step=\([^ ]*\).*/\1/p' "$TMP/gp.out")
awk -v b1="$b1" -v b2="$b2" -v bpa="$bpa" -v g1="$g1" -v g2="$g2" 'BEGIN {
  printf "memory bound: triad %.1f GB/s (1 core), %.1f GB/s (2 cores); greenpack moves ~%.0f bytes per atom-step\n", b1, b2, bpa
  printf "  -> bound %.3g atom-steps/s on 1 core (reached %.0f %%), %.3g on 2 cores (reached %.0f %%)\n",
         b1 * 1e9 / bpa, 100 * g1 / (b1 * 1e9 / bpa), b2 * 1e9 / bpa, 100 * g2 / (b2 * 1e9 / bpa)
}'
# where greenpack's step goes (1 thread, phase clocks on: a separate run)
"$BUILD/bench/engine_bench" "$CELLS" "$STEPS" 1 "$MU" 1 | sed -n 's/^phases_ns_per_atom_step /phase split, ns per atom-step (1 thread): /p'
