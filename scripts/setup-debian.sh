#!/usr/bin/env bash
# Installs every Debian 12 package that cdem's build, tests, benchmarks, report and CI need.
# The one list of packages of the project: scripts/main.sh, scripts/test.sh and .ci/run all call
# this script. It is idempotent and quick when everything is already installed.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config git
  # core and command line
  libeigen3-dev libboost-dev libboost-random-dev libboost-math-dev
  libhdf5-dev hdf5-tools libtomlplusplus-dev libcli11-dev nlohmann-json3-dev zlib1g-dev
  xtensor-dev xtl-dev
  libomp-dev libopenmpi-dev openmpi-bin
  # tests and benchmarks
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  # formatting and static checks
  clang-format cppcheck
  # report figures and test fixtures (Debian's python3, not another interpreter on PATH)
  python3 python3-numpy python3-h5py python3-scipy python3-matplotlib python3-mpmath
)

# Options, in any order and together:
# --fuzz   fuzzing (scripts/fuzz.sh and the README's test command ask for it): clang 14 and its
#          libFuzzer and sanitizer runtimes; not needed by the build itself
# --peers  peer yardstick (bench/peers/lammps_ratio.sh asks for it): LAMMPS, to time a
#          harmonic-bond lattice beside cdem's step in the same run; not needed by the build,
#          the tests or CI
for option in "$@"; do
  case "$option" in
    --fuzz) packages+=(clang libclang-rt-14-dev) ;;
    --peers) packages+=(lammps) ;;
    *) echo "setup-debian.sh: unknown option '$option' (accepted: --fuzz, --peers)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} Debian packages present"
  exit 0
fi

echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
else
  SUDO=
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
