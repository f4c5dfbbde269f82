#!/usr/bin/env bash
# Installs the Debian 12 packages pmbc needs to build and test; only those missing.
# Harmless to run again: it runs `apt-get update` once (only when something is
# missing) and installs only what is not installed yet.
# `install-deps.sh fuzz` adds clang and its runtime (libFuzzer, ASan, UBSan) for `make fuzz`.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libsundials-dev libceres-dev libeigen3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  python3 python3-matplotlib
  libsqlite3-dev
)
if [ "${1:-}" = "fuzz" ]; then
  packages+=(clang libclang-rt-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "pmbc: installing missing Debian packages: ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
