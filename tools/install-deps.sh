#!/usr/bin/env bash
# Installs the Debian 12 packages TritonZ needs, by what a machine does with it:
#   --runtime  run a built tree or the Debian package's binaries (the vehicle's Pi)
#   --build    compile it and make the Debian package (CMake with -DTRITONZ_BUILD_TESTS=OFF)
#   --test     build and run the test suites and benchmarks (tests/, tools/bench, the package test)
# Several may be given; none means all three (README's two commands). --list prints the chosen
# packages, one a line, and installs nothing (the package test checks the .deb's Depends with it).
# Idempotent and non-interactive; uses sudo when not run as root.
set -euo pipefail

# The shared libraries the binaries link (tests/system/install_deps_test.sh checks the list
# against `ldd` of a build), systemd for the units, nftables for the firewall unit.
RUNTIME=(
  libfastrtps2.9 libfastcdr1 libtinyxml2-9 libspdlog1.10 libfmt9 libyaml-cpp0.7
  libgpiod2 libsystemd0 libssl3 libzstd1 zlib1g libc6 libstdc++6 libgcc-s1
  libopencv-core406 libopencv-imgcodecs406 libopencv-imgproc406 libopencv-videoio406 libopencv-highgui406
  libopencv-contrib406 libcpp-httplib0.11 libsdl2-2.0-0
  systemd nftables
)
BUILD=(
  build-essential cmake pkg-config
  libfastrtps-dev libfastcdr-dev libtinyxml2-dev fastddsgen fastdds-tools
  default-jre-headless
  libeigen3-dev libspdlog-dev libyaml-cpp-dev libcli11-dev
  libgpiod-dev libsystemd-dev libssl-dev libzstd-dev zlib1g-dev
  libopencv-imgcodecs-dev libopencv-imgproc-dev libopencv-videoio-dev libopencv-highgui-dev libopencv-contrib-dev
  libcpp-httplib-dev libsdl2-dev
  # file: CPack's shlibdeps for the Debian package. Not on a minimal Debian 12.
  file
)
TEST=(
  libgtest-dev libgmock-dev
  cyclonedds-tools
  clang libclang-rt-14-dev
  nftables iproute2
  chromium
  procps tmux faketime curl
  # The package test: debootstrap for its root; openssl's command line for the security test.
  # Neither is on a minimal Debian 12 (tools/fresh-check.sh).
  debootstrap openssl
)

runtime=0 build=0 test=0 list=0
for a in "$@"; do
  case $a in
    --runtime) runtime=1 ;;
    --build) build=1 ;;
    --test) test=1 ;;
    --list) list=1 ;;
    *) echo "install-deps: unknown option '$a' (--runtime, --build, --test, --list)" >&2; exit 2 ;;
  esac
done
[ $runtime$build$test = 000 ] && runtime=1 build=1 test=1

PACKAGES=()
[ $runtime = 1 ] && PACKAGES+=("${RUNTIME[@]}")
[ $build = 1 ] && PACKAGES+=("${BUILD[@]}")
[ $test = 1 ] && PACKAGES+=("${TEST[@]}")
mapfile -t PACKAGES < <(printf '%s\n' "${PACKAGES[@]}" | sort -u)

if [ $list = 1 ]; then
  printf '%s\n' "${PACKAGES[@]}"
  [ $test = 1 ] && printf '%s\n' nodejs npm
  exit 0
fi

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
[ $test = 1 ] && ! command -v npm >/dev/null && missing+=(nodejs npm)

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
if [ $test = 1 ] && { [ ! -f "$mcap_check/node_modules/@mcap/core/package.json" ] || [ "$mcap_check/package-lock.json" -nt "$mcap_check/node_modules" ]; }; then
  echo "install-deps: npm ci in $mcap_check"
  npm ci --prefix "$mcap_check" --no-audit --no-fund --loglevel=error
fi
