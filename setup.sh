#!/usr/bin/env bash
# sphlab's set-up on a fresh Debian 12 machine, in one step each way:
#   ./setup.sh run    install what is missing, build (Release), render the Roche break-up (a minute)
#                     and then the default scene, the giant impact (about ten minutes), to output/
#   ./setup.sh test   install what is missing, build (Release), run the whole test suite (CI)
# Installing is idempotent and quick once everything is there.
set -euo pipefail
cd "$(dirname "$0")"

packages=(
  cmake g++ pkg-config
  libeigen3-dev libosmesa6-dev libpng-dev
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
  libgsl-dev libgtest-dev libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  libfreetype-dev fonts-dejavu-core python3-matplotlib
  libhdf5-dev python3-h5py python3-yt splash
  parallel slurm-wlm munge
)

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$package")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"

case "${1:-run}" in
  run) build/sphlab run scenes/roche.toml && build/sphlab run scenes/giant_impact.toml ;;
  test) ctest --test-dir build -L 'unit|validation|fuzz|robustness' --output-on-failure -j"$(nproc)" ;;
  *) echo "usage: $0 [run|test]" >&2; exit 2 ;;
esac
