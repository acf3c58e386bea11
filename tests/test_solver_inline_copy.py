"""solver.inline_copy: numba's inliner copies IR blocks without copying the function's scope."""
import copy

from numba.core import ir

import solver.interaction  # noqa: F401  (the passes' module applies it at import)


def test_a_copied_block_keeps_its_scope_and_copies_its_statements():
    loc = ir.Loc("f.py", 1)
    scope = ir.Scope(None, loc)
    x = scope.define("x", loc)
    block = ir.Block(scope, loc)
    block.append(ir.Assign(ir.Const(1.0, loc), x, loc))
    dup = copy.deepcopy(block)
    assert dup.scope is scope
    assert dup.body[0] is not block.body[0] and dup.body[0].target.name == "x"
