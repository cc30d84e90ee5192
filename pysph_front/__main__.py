"""python -m pysph_front: the sph command."""
import sys

from .cli import main

sys.exit(main())
