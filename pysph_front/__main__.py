"""python -m pysph_front: the sph command."""
import sys

from .cli.main import main

sys.exit(main())
