"""``python -m partvtk``: same as the ``partvtk`` console script."""
import sys

from partvtk.cli import main

sys.exit(main())
