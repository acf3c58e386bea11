"""``python -m floatinginfo``: same as the ``floatinginfo`` console script."""
import sys

from floatinginfo.cli import main

sys.exit(main())
