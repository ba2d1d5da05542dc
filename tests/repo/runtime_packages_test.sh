#!/usr/bin/env bash
# Fails if docker/runtime-packages.txt misses a Debian package that the built graspd, graspctl
# or a plugin loads: `ldd` lists the shared libraries, `dpkg -S` names their packages.
# Usage: runtime_packages_test.sh REPO_ROOT BINARY...
set -euo pipefail
root=$1
shift
list="$root/docker/runtime-packages.txt"
# Lookup tables, not `printf | grep -q`: under pipefail grep's early exit can SIGPIPE printf
# and make a listed package look missing.
declare -A declared=()
while read -r name; do
  [ -n "$name" ] && declared["$name"]=1
done < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' "$list")

# Every library once, with the first binary that needs it (dpkg -S is slow: ask it once).
declare -A needed_by=()
for binary in "$@"; do
  [ -e "$binary" ] || { echo "missing binary $binary (build it first)"; exit 1; }
  while read -r library; do
    [ -n "$library" ] && [ -z "${needed_by[$library]:-}" ] && needed_by["$library"]=$(basename "$binary")
  done < <(ldd "$binary" | awk '/=> \// {print $3} /^\t\/lib/ {print $1}')
done

# dpkg knows a library by the path its package installed, which on a merged-/usr system may be
# the /lib or the /usr/lib spelling: ask for both, and for the resolved symlink target.
declare -A candidates=()
for library in "${!needed_by[@]}"; do
  real=$(readlink -f "$library")
  for path in "$library" "$real" "/usr${library#/usr}" "${library#/usr}" "/usr${real#/usr}" "${real#/usr}"; do
    candidates["$path"]=1
  done
done
declare -A owner=()
while IFS= read -r line; do
  package=${line%%: /*}
  path=${line#*: }
  package=${package%%:*}
  package=${package%%,*}
  owner["$path"]=$package
done < <(dpkg -S "${!candidates[@]}" 2>/dev/null || true)

missing=()
for library in "${!needed_by[@]}"; do
  real=$(readlink -f "$library")
  package=""
  for path in "$library" "$real" "/usr${library#/usr}" "${library#/usr}" "/usr${real#/usr}" "${real#/usr}"; do
    if [ -n "${owner[$path]:-}" ]; then package=${owner[$path]}; break; fi
  done
  if [ -z "$package" ]; then
    missing+=("?$library (no Debian package owns it; needed by ${needed_by[$library]})")
  elif [ -z "${declared[$package]:-}" ]; then
    missing+=("$package (for $(basename "$library"), needed by ${needed_by[$library]})")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "docker/runtime-packages.txt lacks:"
  printf '  %s\n' "${missing[@]}" | sort -u
  exit 1
fi
echo "runtime packages: ${#needed_by[@]} libraries covered by docker/runtime-packages.txt"
