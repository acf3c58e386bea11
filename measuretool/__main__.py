"""``python -m measuretool``: same as the ``measuretool`` console script
(``python -m measuretool.computeforces`` runs ``computeforces``)."""
import sys

from measuretool.cli import main

sys.exit(main())
