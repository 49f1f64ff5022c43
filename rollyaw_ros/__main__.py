"""``python -m rollyaw_ros``: the same command line as ``rollyaw``."""
import sys

from rollyaw_ros.cli import main

sys.exit(main())
