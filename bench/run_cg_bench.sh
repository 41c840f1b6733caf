#!/usr/bin/env bash
# Coarse-graining benchmark (issue 4): the response field on the 0.2 d grid by
# the FFT method (6 components, 2 threads), with peak memory from
# /usr/bin/time, against the direct method and a per-point quadrature timed
# on a subset of nodes and scaled.
#   bench/run_cg_bench.sh [BUILD] [RUN_DIR]
# Without RUN_DIR: the FCC n = 40 lattice (N = 256 000) and it 300 steps after
# swelling its centre (a representative contact network, not an equilibrium).
set -euo pipefail
BUILD=${1:-build}
RUN=${2:-}
SUBSET=${SUBSET:-2000}
THREADS=${THREADS:-2}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
if [ -n "$RUN" ]; then args=("$RUN"); else args=(--lattice "${CELLS:-40}"); fi
/usr/bin/time -v "$BUILD/bench/cg_bench" "${args[@]}" "$SUBSET" "$THREADS" 6 2>"$TMP/time" | tee "$TMP/out"
echo "process peak RSS (/usr/bin/time): $(sed -n 's/.*Maximum resident set size (kbytes): //p' "$TMP/time") kB"
