#!/usr/bin/env bash
# Installs exactly the Debian 12 packages TritonZ needs to build, run and test.
# Idempotent and non-interactive; uses sudo when not run as root.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libfastrtps-dev libfastcdr-dev libtinyxml2-dev fastddsgen fastdds-tools
  default-jre-headless
  libeigen3-dev libspdlog-dev libyaml-cpp-dev libcli11-dev
  libgpiod-dev libsystemd-dev libssl-dev libzstd-dev zlib1g-dev
  libgtest-dev libgmock-dev
  cyclonedds-tools
  clang libclang-rt-14-dev
  nftables iproute2
  libopencv-imgcodecs-dev libopencv-imgproc-dev libopencv-videoio-dev libopencv-highgui-dev libopencv-contrib-dev
  libcpp-httplib-dev chromium
  libsdl2-dev
  procps tmux faketime
  # The package test: debootstrap for its root, file for CPack's shlibdeps; openssl's command
  # line for the security test. None of them is on a minimal Debian 12 (tools/fresh-check.sh).
  debootstrap file openssl
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: run as root or install sudo" >&2; exit 1; }
  SUDO="sudo"
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

# Node.js and npm for tools/mcap-check (the recording test's reader that is not ours). A machine
# with Node.js from elsewhere (NodeSource's package carries its own npm) keeps it.
command -v npm >/dev/null || missing+=(nodejs npm)

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# The MCAP project's own readers, at the versions package-lock.json pins, from the npm registry.
mcap_check="$(cd "$(dirname "$0")" && pwd)/mcap-check"
if [ ! -f "$mcap_check/node_modules/@mcap/core/package.json" ] || [ "$mcap_check/package-lock.json" -nt "$mcap_check/node_modules" ]; then
  echo "install-deps: npm ci in $mcap_check"
  npm ci --prefix "$mcap_check" --no-audit --no-fund --loglevel=error
fi
