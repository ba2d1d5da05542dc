#!/usr/bin/env bash
# The README's second command (and what .ci/run calls): install the Debian packages if missing,
# build everything the tests need with the release preset, and run the whole CTest suite.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$repo_root"
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release --parallel "$build_jobs"
ctest --preset release
