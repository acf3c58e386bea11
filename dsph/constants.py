"""Constants every pydsph tool shares: particle kinds and type codes, kernel support, domain border.

Sources: bi4-and-tools.md §2.8 (type from Idp, ``Type`` values in VTK/CSV), §3.4 (block order),
solver-numerics.md §1.2 (kernel support 2h), fixtures README (map border 0.05 h).
"""
from __future__ import annotations

#: Particle block kinds in id order (Case.xml ``<particles>`` children, Case.bi4 id ranges).
BLOCK_KINDS: tuple[str, ...] = ("fixed", "moving", "floating", "fluid")

#: ``Type`` value written by the solver and tools (VTK ``Type`` unsigned_char, CSV ``Type``).
TYPE_FIXED = 0
TYPE_MOVING = 1
TYPE_FLOATING = 2
TYPE_FLUID = 3
TYPE_CODE: dict[str, int] = {"fixed": TYPE_FIXED, "moving": TYPE_MOVING, "floating": TYPE_FLOATING,
                             "fluid": TYPE_FLUID}

#: ``ViscoTreatment`` execution parameter (solver-numerics §1.5).
VISCO_ARTIFICIAL = 1
VISCO_LAMINARSPS = 2
VISCO_LAMINAR = 3

#: Kernel support radius in units of h (both kernels): KernelSize = 2 h.
KERNEL_SUPPORT_FACTOR = 2.0

#: The map domain is the particle box grown by this many h on each side (Run.out MapRealPos(border)).
DOMAIN_BORDER_H = 0.05
