#!/usr/bin/env bash
# deps.sh PKG...: make sure every Debian package named is installed.
# Idempotent: checks each with dpkg-query; if some are missing and we are root, runs
# `apt-get update` once and `apt-get install -y` the missing ones; as non-root prints the exact
# sudo line and exits 1. Called by `make deps` with the Makefile's DEB_PACKAGES list.
set -euo pipefail
missing=()
for p in "$@"; do
  st=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$st" == "install ok installed" ]] || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "deps: all ${#} Debian packages present"
  exit 0
fi
echo "deps: missing: ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  echo "deps: not root; run:" >&2
  echo "  sudo apt-get update && sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "deps: installed ${#missing[@]} package(s)"
