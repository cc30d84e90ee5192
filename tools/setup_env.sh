# Shared by tools/quickstart.sh and tools/run_tests.sh (source it):
#   sph_install_debs     the Debian 12 packages the build needs, if missing
#   sph_make_venv DIR    a virtual environment with an up-to-date pip
#   sph_install_mpi4py DIR   (SPH_MPI=1 only) mpi4py built against Debian's OpenMPI
# With SPH_MPI=1 in the environment (e.g. `SPH_MPI=1 bash tools/run_tests.sh`)
# sph_install_debs also installs the MPI build's packages (MPI_DEBIAN_PACKAGES);
# without it nothing of MPI is installed and the serial build needs none of it.
DEBIAN_PACKAGES=(build-essential pkg-config libgsl-dev libhdf5-dev
                 python3-dev python3-venv python3-pip git)
# optional Python packages the tests exercise when present (pyproject's
# extras): dask[distributed] for `sph sweep --scheduler` (test_sweep's
# LocalCluster test skips, saying so, without it)
PYTHON_OPTIONAL=("dask[distributed]")
# OpenMPI 4.1, Zoltan (the partitioner), parallel HDF5: meson -Dmpi=enabled;
# valgrind for tools/bench_mpi_work.py (the decomposition's instructions
# under callgrind, and the mpi suite's test of it)
MPI_DEBIAN_PACKAGES=(libopenmpi-dev openmpi-bin libtrilinos-zoltan-dev libhdf5-openmpi-dev
                     valgrind)
HDF5_SERIAL_PC=/usr/lib/x86_64-linux-gnu/pkgconfig/hdf5-serial.pc

sph_mpi_wanted() { [ "${SPH_MPI:-0}" = 1 ]; }

sph_install_debs() {
    local missing=() p wanted=("${DEBIAN_PACKAGES[@]}")
    sph_mpi_wanted && wanted+=("${MPI_DEBIAN_PACKAGES[@]}")
    for p in "${wanted[@]}"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" \
            || missing+=("$p")
    done
    if [ ${#missing[@]} -eq 0 ]; then
        echo "== Debian packages: all present"
        return 0
    fi
    echo "== installing Debian packages: ${missing[*]}"
    local sudo=()
    if [ "$(id -u)" -ne 0 ]; then
        command -v sudo >/dev/null || {
            echo "error: need root (or sudo) to install: ${missing[*]}" >&2; return 1; }
        sudo=(sudo)
    fi
    "${sudo[@]}" apt-get update
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y --no-install-recommends \
        "${missing[@]}"
    # libhdf5-openmpi-dev takes over the hdf5.pc alternative (priority 30
    # against serial's 20); keep plain `pkg-config hdf5` the serial library
    # the rest of the system was built against (libsph itself asks for
    # hdf5-serial or hdf5-openmpi by name).
    if sph_mpi_wanted && [ -e "$HDF5_SERIAL_PC" ]; then
        "${sudo[@]}" update-alternatives --set hdf5.pc "$HDF5_SERIAL_PC" >/dev/null
    fi
}

sph_install_mpi4py() {
    local dir=$1
    sph_mpi_wanted || return 0
    if "$dir/bin/python" -c "import mpi4py" 2>/dev/null; then
        echo "== mpi4py: present"
        return 0
    fi
    echo "== building mpi4py against $(command -v mpicc)"
    # from source, so that it links the system OpenMPI libsph links
    MPICC=mpicc "$dir/bin/python" -m pip install --quiet --no-binary mpi4py mpi4py
}

sph_python() {
    # Debian's python3 (the one python3-dev and python3-venv belong to)
    if [ -x /usr/bin/python3 ]; then echo /usr/bin/python3; else command -v python3; fi
}

sph_make_venv() {
    local dir=$1
    if [ ! -x "$dir/bin/python" ]; then
        echo "== creating the virtual environment $dir"
        "$(sph_python)" -m venv "$dir"
    fi
    "$dir/bin/python" -m pip install --quiet --upgrade pip
}

sph_install_optional() {
    # the optional Python packages into the environment DIR (a failure,
    # e.g. offline, is a warning: their tests skip)
    local dir=$1
    "$dir/bin/python" -m pip install --quiet "${PYTHON_OPTIONAL[@]}" \
        || echo "warning: could not install ${PYTHON_OPTIONAL[*]}: their tests skip" >&2
}
