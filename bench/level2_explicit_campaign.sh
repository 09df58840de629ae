#!/bin/bash
# The level-2 explicit reference of issue 7's benchmark (docs/fast_paths.md, "The level-2
# explicit reference"): one harmonic-pitch period (M 1.89, k 0.1, 1°) by SSP-RK2 at Courant
# 0.8 from the time-spectral (N = 3) solution, about 26 CPU h on the 2-core machine, so it
# runs over several sessions. bench_implicit --campaign keeps the steady state, the
# time-spectral solution and a checkpoint of the explicit run (every 10 minutes) in
# CAMPAIGN_ROOT/level2_pitch/ (46 MB each, not in the repository); run this again to
# continue, it appends to CAMPAIGN_ROOT/level2_pitch.log. When it has finished, a rerun
# prints the table at once.
#   bench/level2_explicit_campaign.sh BUILD_DIR [CAMPAIGN_ROOT (default BUILD_DIR/campaign)]
# The campaign's files are tied to the command line below (less --threads, --verbose and
# --checkpoint-minutes): keep it as it is, and the folder name relative to CAMPAIGN_ROOT.
set -euo pipefail
build=$(cd "${1:?usage: bench/level2_explicit_campaign.sh BUILD_DIR [CAMPAIGN_ROOT]}" && pwd)
root=${2:-$build/campaign}
mkdir -p "$root"
cd "$root"
echo "=== $(date -u +%FT%TZ) $(uname -n), $(nproc) cores" >> level2_pitch.log
exec stdbuf -oL "$build/bench/bench_implicit" --level 2 --threads 2 --only pitch --spp "" --instances 3 \
  --residual-drop 1e-5 --max-iterations 300 --watch-own-loads \
  --explicit-from-time-spectral 1 --scheme ssp_rk2 --cfl 0.8 \
  --campaign level2_pitch --checkpoint-minutes 10 --verbose >> level2_pitch.log 2>&1
