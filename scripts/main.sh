#!/usr/bin/env bash
# The main job: sets everything up, then on the bundled reconstructed curves (configs/curves/: NOT measured data)
#   1. calibrates the model on 5 g/L (step 1: bond modulus; step 2: Nelder-Mead over eps_y, beta, alpha),
#   2. fits Eq. 1 (ln E = a + b ln rho) to the (density, modulus) data and predicts 0.5 and 1 g/L,
#   3. writes results/main/report.md with the parameters, costs and figures.
# About 16.5 minutes from a fresh clone on two cores with the packages installed (2026-12-24: the build 3 min, the
# calibration 9.3 min with its posterior, the prediction with its bands 3 min; README.md); on a bare machine add the
# packages.
#   scripts/main.sh                       the main job: 1,000-particle specimens at 2 m/s (the coarse model)
#   scripts/main.sh --fidelity material   the same at the material's fidelity: three 2,000-particle specimens at
#                                         0.5 m/s, searched by space mapping on the coarse model (docs/fidelity.md;
#                                         hours, resumable: run it again after an interruption)
# Results go to results/main/ or results/material/ (override: AEROBPM_RESULTS).
set -euo pipefail
fidelity=main
case "${1:-}" in
  "") ;;
  --fidelity)
    fidelity=${2:-}
    [[ $fidelity == main || $fidelity == material ]] || { echo "main.sh: --fidelity takes main or material, not '$fidelity'" >&2; exit 2; } ;;
  *) echo "usage: scripts/main.sh [--fidelity main|material]" >&2; exit 2 ;;
esac
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
"$root/scripts/setup.sh" "$root/build" aerobpm  # the tests and benchmarks are not needed here
aerobpm="$root/build/app/aerobpm"
if [[ $fidelity == main ]]; then
  calibration=configs/calibration/alginate_5gL_cg1k.toml prediction=configs/prediction/alginate_cg1k.toml
else
  calibration=configs/calibration/alginate_5gL_material.toml prediction=configs/prediction/alginate_material.toml
fi
out=${AEROBPM_RESULTS:-results/$fidelity}
"$aerobpm" calibrate "$calibration" -o "$out/calibration"
"$aerobpm" predict "$prediction" --model "$out/calibration/fitted.toml" -o "$out/prediction"
/usr/bin/python3 "$root/scripts/main_report.py" "$out"
echo "main job done: $out/report.md"
