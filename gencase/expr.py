"""GenCase's variable engine: numeric/text variables and ``#`` expressions (spec §1.4).

Expressions are parsed with Python's :mod:`ast` after mapping GenCase's ``&& || !`` to
``and or not``, and evaluated by walking a whitelist of node types: no ``eval``.
"""
from __future__ import annotations

import ast
import math
import operator
import re

from dsph.errors import DsphError


def _roundpos(pos: float, posmin: float, dp: float) -> float:
    return posmin + round((pos - posmin) / dp) * dp


_FUNCS = {
    "eval": lambda c, a, b: a if c else b,
    "pi": lambda: math.pi, "e": lambda: math.e,
    "float": float, "int": lambda x: float(int(x)), "floor": math.floor, "ceil": math.ceil,
    "round": lambda x: math.copysign(math.floor(abs(x) + 0.5), x),
    "min": min, "max": max, "abs": abs, "fmod": math.fmod,
    "fmodr": lambda a, b: a - math.floor(a / b) * b,
    "sqrt": math.sqrt, "exp": math.exp, "log": math.log, "log10": math.log10, "pow": math.pow,
    "sin": math.sin, "cos": math.cos, "tan": math.tan,
    "sindg": lambda a: math.sin(math.radians(a)), "cosdg": lambda a: math.cos(math.radians(a)),
    "tandg": lambda a: math.tan(math.radians(a)),
    "sinh": math.sinh, "cosh": math.cosh, "tanh": math.tanh,
    "asin": math.asin, "acos": math.acos, "atan": math.atan, "atan2": math.atan2,
    "roundpos": _roundpos,
}

_BIN = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
        ast.Div: operator.truediv, ast.Mod: math.fmod}
_CMP = {ast.Eq: operator.eq, ast.NotEq: operator.ne, ast.Lt: operator.lt, ast.Gt: operator.gt,
        ast.LtE: operator.le, ast.GtE: operator.ge}


def _to_python(text: str) -> str:
    s = text.replace("&&", " and ").replace("||", " or ")
    return re.sub(r"!(?!=)", " not ", s)


class Variables:
    """Named numeric and text variables with the predefined ones of spec §1.4."""

    def __init__(self) -> None:
        self.values: dict[str, float | str] = {}
        self.user: list[str] = []  # user-defined numeric names, in definition order
        self.exported: list[str] | None = None  # patterns of <exportvar>, None = none given

    def define(self, name: str, value: float | str, user: bool = True) -> None:
        self.values[name] = value
        if user and not isinstance(value, str) and name not in self.user:
            self.user.append(name)

    def evaluate(self, text: str) -> float | str:
        """Evaluate one expression; DsphError for syntax errors and unknown names."""
        try:
            tree = ast.parse(_to_python(text.strip()), mode="eval")
        except SyntaxError:
            raise DsphError(f"invalid expression '{text}'") from None
        try:
            return self._eval(tree.body, text)
        except (ZeroDivisionError, ValueError, OverflowError, TypeError) as e:
            raise DsphError(f"expression '{text}' cannot be evaluated ({e})") from None

    def _eval(self, node: ast.AST, text: str):
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float, str)):
            return float(node.value) if not isinstance(node.value, str) else node.value
        if isinstance(node, ast.Name):
            if node.id not in self.values:
                raise DsphError(f"unknown variable '{node.id}' in '{text}'")
            return self.values[node.id]
        if isinstance(node, ast.BinOp) and type(node.op) in _BIN:
            return _BIN[type(node.op)](self._eval(node.left, text), self._eval(node.right, text))
        if isinstance(node, ast.UnaryOp):
            v = self._eval(node.operand, text)
            if isinstance(node.op, ast.USub):
                return -v
            if isinstance(node.op, ast.UAdd):
                return v
            if isinstance(node.op, ast.Not):
                return float(not v)
        if isinstance(node, ast.BoolOp):
            vals = [bool(self._eval(v, text)) for v in node.values]
            return float(all(vals) if isinstance(node.op, ast.And) else any(vals))
        if isinstance(node, ast.Compare):
            left = self._eval(node.left, text)
            for op, right_node in zip(node.ops, node.comparators):
                right = self._eval(right_node, text)
                if type(op) not in _CMP or not _CMP[type(op)](left, right):
                    return 0.0
                left = right
            return 1.0
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and not node.keywords:
            f = _FUNCS.get(node.func.id)
            if f is None:
                raise DsphError(f"unknown function '{node.func.id}' in '{text}'")
            return float(f(*[self._eval(a, text) for a in node.args]))
        raise DsphError(f"invalid expression '{text}'")

    def interpolate(self, text: str) -> str:
        """Replace every ``[expr]`` of a text (printf, newvarstr) by its value (``%g``)."""
        def one(m: re.Match) -> str:
            v = self.evaluate(m.group(1))
            return v if isinstance(v, str) else f"{v:g}"
        return re.sub(r"\[([^\[\]]*)\]", one, text)
