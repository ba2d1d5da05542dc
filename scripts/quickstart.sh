#!/usr/bin/env bash
# The README's first command: install the Debian packages, build graspd (release preset) and run
# the main job.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$repo_root"
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release --parallel "$build_jobs" --target graspd_cga_tour
./build/release/examples/cga_tour/graspd_cga_tour
