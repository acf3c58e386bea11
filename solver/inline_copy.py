"""Compile-time fix: numba's inliner copies a function's whole variable scope once per IR block.

numba (0.68 and earlier) inlines an ``inline="always"`` callee by deep-copying its IR block by
block, twice per call site (``InlineWorker.inline_ir``). Every block points at the function's one
scope, which holds every variable of the function, so each block copy copies the whole scope
again: blocks x variables per copy. The interaction passes inline three levels deep
(``fluid_particle`` -> ``neighbour_sums`` -> ``_pair_sums``), and that copying was about 40 % of
their compile time (2-D dam break, one thread: fluid pass 15.6 s -> 9.5 s, bound pass
5.0 s -> 2.6 s). numba's issues 8989 and 9204 describe the copies.

A copied block gets the caller's scope right after the copy (``inline_ir``, step 7) and the names
the inliner adds are unique, so letting the copies share the scope object changes no result (the
fixture tests check the passes bit for bit). Applied once, at import, unless numba defines its own
``Scope.__deepcopy__``.
"""
from numba.core import ir


def _shared_scope(scope, memo):
    """``copy.deepcopy`` of a scope: the scope itself."""
    return scope


if "__deepcopy__" not in vars(ir.Scope):
    ir.Scope.__deepcopy__ = _shared_scope
