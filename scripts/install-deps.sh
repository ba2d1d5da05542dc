#!/usr/bin/env bash
# Installs every Debian 12 package graspd builds, tests and runs with.
# Idempotent: packages already present are skipped without touching apt's lists.
# Run as root (or with sudo available). The list lives in scripts/debian-packages.txt.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# A line is a package name, optionally followed by `unless-command=NAME`: the package is then
# skipped when NAME is already on PATH from elsewhere (NodeSource's nodejs ships its own npm,
# and Debian's npm package conflicts with it).
mapfile -t lines < <(sed -e 's/#.*//' "$here/debian-packages.txt" | awk 'NF')

packages=()
missing=()
for line in "${lines[@]}"; do
  read -r p rule <<<"$line"
  packages+=("$p")
  if [[ "${rule:-}" == unless-command=* ]] && command -v "${rule#unless-command=}" >/dev/null; then
    continue
  fi
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
