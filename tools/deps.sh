#!/bin/sh
# Installs, with apt-get, whichever of heliotrope's Debian 12 build and test packages are
# missing; does nothing (and needs no network) when all are there. Run as root.
# OpenMPI is optional for the build (`mpirun -np K heliotrope campaign`); the tests use it.
# clang-14 and libclang-rt-14-dev build the libFuzzer targets (the fuzz preset).
# python3-dev, pybind11-dev, python3-numpy and python3-pytest build and test the Python module.
# libjs-three is inlined into the replay pages; chromium (headless) and firefox-esr (in a
# virtual X display: xvfb, xauth) run their browser tests.
set -eu
packages="cmake g++ make libeigen3-dev libcli11-dev libtomlplusplus-dev libfmt-dev \
nlohmann-json3-dev liberfa-dev libgtest-dev libgmock-dev librapidcheck-dev libbenchmark-dev libopenmpi-dev openmpi-bin python3-matplotlib \
python3-dev pybind11-dev python3-numpy python3-pytest \
clang-14 libclang-rt-14-dev \
libjs-three chromium firefox-esr xvfb xauth"
missing=""
for p in $packages; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "heliotrope: installing:$missing" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  # shellcheck disable=SC2086
  apt-get install -y -q --no-install-recommends $missing
fi
