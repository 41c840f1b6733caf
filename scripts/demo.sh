#!/usr/bin/env bash
# `make demo`: the main job on its built-in default. For now that is one point of the
# Green-function protocol: FCC N = 32000 at phi = 0.742, mu = 0.05, the central 87 particles
# (0.3 % of N, complete shells) swollen by 1 %, relaxed by the paper's damped dynamics to
# 1e-5 of the initial unbalanced force, F_app measured.
set -euo pipefail
BUILD=${1:-build}
OUT=${DEMO_OUT:-out/demo}
"$BUILD/greenpack" run -o "$OUT" --overwrite --progress
echo "demo report: $(cd "$OUT" && pwd)/run.json (particles for ParaView: initial.vtu, final.vtu)"
