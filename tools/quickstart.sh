#!/usr/bin/env bash
# Quick start on a fresh Debian 12 machine, run as root from the repository:
#
#     bash tools/quickstart.sh [sph run arguments, e.g. --steps 2000]
#
# installs the build dependencies (apt), builds libsph and pysph_front into a
# virtual environment .venv (pip install .), and runs the default case, the
# 2D drop formation (sph run).  Re-running it is safe.
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/setup_env.sh

sph_install_debs
sph_make_venv .venv
echo "== building and installing libsph + pysph_front (pip install .)"
.venv/bin/python -m pip install --quiet .
echo "== running the default case: sph run $*"
.venv/bin/sph run "$@"

out=runs/drop2d
prev=""
for a in "$@"; do [ "$prev" = "--out" ] && out=$a; prev=$a; done
cat <<MSG

Done.  Outputs are in $out/:
  particles.png     the drop, coloured by density and temperature
  history.png       energies and mean temperature against time
  summary.json      radius, bulk density vs the binodal, timing
  drop2d.xdmf       open in ParaView (File > Open, Xdmf3ReaderS) for the time series
Use the command line and Python with:  source .venv/bin/activate; sph --help
MSG
