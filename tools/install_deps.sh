#!/usr/bin/env bash
# Installs every Debian package the build, the tests and the tools need.
# Idempotent: when everything is present it returns in well under a second.
set -euo pipefail

PKGS=(
  build-essential cmake pkg-config git
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools default-jdk-headless
  libeigen3-dev libopencv-dev libyaml-cpp-dev
  librosbag-storage-dev libsensor-msgs-dev
  libgtest-dev googletest libbenchmark-dev
  clang-format clang-tidy
  clang libfuzzer-14-dev libclang-rt-14-dev
  iproute2 gnuplot-nox
  cyclonedds-dev cyclonedds-tools libssl-dev
)

missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PKGS[@]} packages present"
  exit 0
fi

echo "install_deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
