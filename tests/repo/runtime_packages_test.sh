#!/usr/bin/env bash
# Fails if docker/runtime-packages.txt misses a Debian package that the built graspd, graspctl
# or a plugin loads: `ldd` lists the shared libraries, `dpkg -S` names their packages.
# Usage: runtime_packages_test.sh REPO_ROOT BINARY...
set -euo pipefail
root=$1
shift
list="$root/docker/runtime-packages.txt"
# A lookup table, not `printf | grep -q`: under pipefail grep's early exit can SIGPIPE printf
# and make a listed package look missing.
declare -A declared=()
while read -r name; do
  [ -n "$name" ] && declared["$name"]=1
done < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' "$list")
missing=()
checked=0
for binary in "$@"; do
  [ -e "$binary" ] || { echo "missing binary $binary (build it first)"; exit 1; }
  while read -r library; do
    [ -n "$library" ] || continue
    real=$(readlink -f "$library")
    package=$(dpkg -S "$library" 2>/dev/null || dpkg -S "$real" 2>/dev/null || true)
    package=${package%%:*}
    package=${package%%,*}
    if [ -z "$package" ]; then
      echo "no Debian package owns $library (needed by $binary)"
      missing+=("?$library")
      continue
    fi
    checked=$((checked + 1))
    if [ -z "${declared[$package]:-}" ]; then
      missing+=("$package (for $(basename "$library"), needed by $(basename "$binary"))")
    fi
  done < <(ldd "$binary" | awk '/=> \// {print $3} /^\t\/lib/ {print $1}')
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "docker/runtime-packages.txt lacks:"
  printf '  %s\n' "${missing[@]}" | sort -u
  exit 1
fi
echo "runtime packages: $checked library references covered by docker/runtime-packages.txt"
