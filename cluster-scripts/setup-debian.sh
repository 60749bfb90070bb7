#!/usr/bin/env bash
# Installs the Debian 12 packages geospar needs to build, test and plot, and the extra
# packages named as arguments (e.g. `setup-debian.sh lammps` for the speed comparison;
# `setup-debian.sh python3-paraview`, about 550 MB with ParaView, for test_xdmf_readers,
# which opens the XDMF in ParaView 5.11's three XDMF readers and is skipped without it).
# `setup-debian.sh slurm` installs a SLURM of one node's parts (slurm-wlm: slurmctld,
# slurmd and the commands; munge, its authentication) for the tests labelled "slurm",
# which start it themselves (tests/drivers/slurm_cluster.sh) and are skipped without it.
# Idempotent: a no-op (no apt call at all) when every package is already there.
set -euo pipefail

packages=(
  build-essential cmake git pkg-config
  libopenmpi-dev openmpi-bin          # MPI ranks
  libeigen3-dev                       # small vectors
  libhdf5-openmpi-dev hdf5-tools      # parallel HDF5 output, h5ls/h5dump
  libmetis-dev                        # cell-graph partitioning
  catch2                              # Catch2 v2 tests
  clang-format                        # the source format, checked by run-tests.sh
  libtomlplusplus-dev                 # TOML decks
  libcli11-dev                        # command line
  python3-matplotlib python3-h5py python3-numpy   # plots (/usr/bin/python3)
)
for extra in "$@"; do
  case $extra in
    slurm) packages+=(slurm-wlm munge) ;;  # Debian's "slurm" is a network monitor
    *) packages+=("$extra") ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
