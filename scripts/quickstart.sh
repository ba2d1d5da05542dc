#!/usr/bin/env bash
# The README's first command: install the Debian packages, build graspd, graspctl and the
# grasp-style plugins (release preset), then run the quickstart campaign through a graspd that
# graspctl starts on a free loopback port and stops afterwards. Prints the campaign's summary;
# results go to build/quickstart.sqlite and build/quickstart.csv.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$repo_root"
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release --parallel "$build_jobs" --target graspd graspctl graspd_all_plugins
rm -f build/quickstart.sqlite build/quickstart.sqlite-wal build/quickstart.sqlite-shm
./build/release/client/graspctl campaign examples/campaigns/quickstart.yaml \
  --graspd ./build/release/server/graspd --db build/quickstart.sqlite --csv build/quickstart.csv \
  --progress lines
