"""dsph: what every pydsph tool shares -- the bi4 container and file models, the Case.xml model,
the execution-parameter table, SPH kernels, cell lists and constants. Tools import dsph, never
each other."""
from dsph.errors import DsphError

__all__ = ["DsphError"]
