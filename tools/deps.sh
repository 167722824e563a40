#!/usr/bin/env bash
# Installs the Debian packages the build and tests need, only those that are missing.
# Sourced or run by tools/play and tools/test; needs root (or sudo) only when something is missing.
set -euo pipefail

DODGE_PACKAGES=(cmake make g++ clang clang-format libclang-rt-14-dev
    libeigen3-dev libfmt-dev doctest-dev libcli11-dev libbenchmark-dev liblbfgspp-dev
    libncurses-dev nlohmann-json3-dev zlib1g-dev tmux ncurses-term python3)

missing=()
for p in "${DODGE_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done
if ((${#missing[@]})); then
    echo "tools/deps.sh: installing ${missing[*]}" >&2
    SUDO=""
    if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
