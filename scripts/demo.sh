#!/usr/bin/env bash
# `make demo`: the main job on its built-in default. For now that is the engine:
# FCC N = 32000 at phi = 0.742, mu = 0.05, the central 87 particles (0.3 % of N,
# complete shells) swollen by 1 %, 1000 steps of damped dynamics.
set -euo pipefail
BUILD=${1:-build}
OUT=${DEMO_OUT:-out/demo}
"$BUILD/greenpack" simulate -o "$OUT" --progress
echo "demo report: $(cd "$OUT" && pwd)/simulate.json"
