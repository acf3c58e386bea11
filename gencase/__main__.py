"""``python -m gencase``."""
from gencase.cli import main

raise SystemExit(main())
