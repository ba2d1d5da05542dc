#!/usr/bin/env bash
# The runtime install works on its own: `cmake --install --component runtime` into a fresh
# prefix (what docker/Dockerfile does), then the installed graspctl starts the installed graspd
# (found beside it), which loads the plugins from <prefix>/lib/graspd/plugins by default.
# Nothing from the build tree may be used: GRASPD_BINARY is unset and the prefix is new.
# Usage: install_test.sh BUILD_DIR
set -euo pipefail
build=$1
prefix=$(mktemp -d "${TMPDIR:-/tmp}/graspd-install-XXXXXX")
trap 'rm -rf "$prefix"' EXIT
unset GRASPD_BINARY GRASPCTL_SERVER

cmake --install "$build" --prefix "$prefix" --component runtime > "$prefix.log" 2>&1 ||
  { cat "$prefix.log"; rm -f "$prefix.log"; exit 1; }
rm -f "$prefix.log"
fail() { echo "FAIL: $*"; exit 1; }
for file in bin/graspd bin/graspctl share/graspd/campaigns/quickstart.yaml; do
  [ -e "$prefix/$file" ] || fail "the runtime install lacks $file"
done
for style in three_point base_plane parallel; do
  [ -e "$prefix/lib/graspd/plugins/graspd_style_$style.so" ] ||
    fail "the runtime install lacks the plugin graspd_style_$style.so"
done
# The installed binaries must not point back into the build tree.
if readelf -d "$prefix/bin/graspd" | grep -E 'R(UN)?PATH' | grep -q "$build"; then
  fail "installed graspd keeps an RPATH into the build tree"
fi

cd "$prefix"  # no relative path may lead back to the build either
health=$("$prefix/bin/graspctl" health 2>&1) || fail "graspctl health: $health"
grep -q SERVING <<< "$health" || fail "graspctl health did not report SERVING: $health"

plugins=$("$prefix/bin/graspctl" plugins 2>&1) || fail "graspctl plugins: $plugins"
for style in graspd.style.three_point graspd.style.base_plane graspd.style.parallel; do
  grep -q "$style" <<< "$plugins" || fail "installed graspd did not load $style: $plugins"
done

plan=$("$prefix/bin/graspctl" plan --primitive cylinder:radius_m=0.035,height_m=0.15 \
         --style graspd.style.three_point:max_candidates=1 --json 2> "$prefix/plan.err") ||
  fail "graspctl plan: $plan $(cat "$prefix/plan.err")"
/usr/bin/python3 -c '
import json, sys
plan = json.loads(sys.stdin.read())
plans = plan["plans"]
assert [p["plugin"] for p in plans] == ["graspd.style.three_point"], plans
assert len(plans[0].get("candidates", [])) == 1, plans[0]
' <<< "$plan" || fail "unexpected plan: $plan"
echo "installed graspd and graspctl serve from $prefix: health, plugins, plan"
