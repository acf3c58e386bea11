"""``python -m solver`` runs the ``dualsphysics`` command line."""
import sys

from solver.cli import main

sys.exit(main())
