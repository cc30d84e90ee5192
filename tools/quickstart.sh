#!/usr/bin/env bash
# Quick start on a fresh Debian 12 machine, run as root from the repository:
#
#     bash tools/quickstart.sh [sph run arguments, e.g. --steps 2000]
#
# installs the build dependencies (apt), builds libsph and pysph_front into a
# virtual environment .venv (pip install .), and runs the default case, the
# 2D drop formation (sph run).  Re-running it is safe: a run already in the
# output folder is kept (pass --force to replace it, --out DIR to run beside it).
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/setup_env.sh

sph_install_debs
sph_make_venv .venv
echo "== building and installing libsph + pysph_front (pip install .)"
.venv/bin/python -m pip install --quiet .
out=runs/drop2d
prev=""
asked=""     # --force or a restart: the user chose what happens to the folder
for a in "$@"; do
    [ "$prev" = "--out" ] && out=$a
    case $a in --force|--restart|--restart-in-place) asked=1 ;; esac
    prev=$a
done
held=no      # whether $out holds a run (pysph_front.run.run_folder decides, as sph run does)
[ -n "$asked" ] || held=$(.venv/bin/python -P -c 'import sys
from pysph_front.run.run_folder import run_files
print("yes" if run_files(sys.argv[1]) else "no")' "$out")
if [ "$held" = yes ]; then
    echo "== $out already holds a run (kept): bash tools/quickstart.sh --force runs it again,"
    echo "   replacing it; --out DIR runs beside it"
else
    echo "== running the default case: sph run $*"
    .venv/bin/sph run "$@"
fi
cat <<MSG

Done.  Outputs are in $out/:
  particles.png     the drop, coloured by density and temperature
  history.png       energies and mean temperature against time
  summary.json      radius, bulk density vs the binodal, timing
  drop2d.xdmf       open in ParaView (File > Open, Xdmf3ReaderS) for the time series
Use the command line and Python with:  source .venv/bin/activate; sph --help
MSG
