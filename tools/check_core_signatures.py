"""Compare python/eigrot/_core.pyi's parameters with the built extension's.

mypy.stubtest checks that the stub and ``eigrot._core`` have the same names, but
it cannot see the parameters of pybind11 functions: pybind11 sets no
``__text_signature__`` (pybind/pybind11#945), so ``inspect.signature`` fails and
stubtest skips them. pybind11 writes each signature as the first line of the
docstring instead (``quat_norm(q: object, out: object = None) -> object``); this
script checks every function's parameter names, order and default values
against the stub (types are the stub's business: the docstring says ``object``).

Run: python tools/check_core_signatures.py  (exit status 1 on any mismatch)
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

STUB = Path(__file__).resolve().parent.parent / "python" / "eigrot" / "_core.pyi"

Params = list[tuple[str, object]]  # (name, default or _NO_DEFAULT)
_NO_DEFAULT = "<no default>"


def _params(fn: ast.FunctionDef) -> Params:
    a = fn.args
    if a.posonlyargs or a.vararg or a.kwonlyargs or a.kwarg:
        raise SystemExit(f"{STUB.name}: {fn.name}: only plain parameters are supported here")
    defaults: list[object] = [_NO_DEFAULT] * (len(a.args) - len(a.defaults))
    defaults += [ast.literal_eval(d) for d in a.defaults]
    return [(p.arg, d) for p, d in zip(a.args, defaults)]


def stub_signatures() -> dict[str, Params]:
    tree = ast.parse(STUB.read_text(), str(STUB))
    return {n.name: _params(n) for n in tree.body if isinstance(n, ast.FunctionDef)}


def runtime_signatures() -> dict[str, Params]:
    from eigrot import _core

    out = {}
    for name in dir(_core):
        obj = getattr(_core, name)
        if not callable(obj) or name.startswith("__") or isinstance(obj, type):
            continue
        first = (obj.__doc__ or "").split("\n", 1)[0]
        if not first.startswith(f"{name}("):
            raise SystemExit(
                f"_core.{name}: no pybind11 signature line in its docstring: {first!r}"
            )
        # "name(a: T, b: T = default) -> R" is valid Python once prefixed by "def"
        # (an overloaded function, "name(*args, **kwargs)", fails _params on purpose).
        tree = ast.parse(f"def {first}: ...")
        fn = tree.body[0]
        assert isinstance(fn, ast.FunctionDef)
        out[name] = _params(fn)
    return out


def main() -> int:
    stub, runtime = stub_signatures(), runtime_signatures()
    errors = []
    for name in sorted(set(stub) | set(runtime)):
        if name not in runtime:
            errors.append(f"{name}: in the stub, not in _core")
        elif name not in stub:
            errors.append(f"{name}: in _core, not in the stub")
        elif stub[name] != runtime[name]:
            errors.append(f"{name}: stub {stub[name]} != _core {runtime[name]}")
    for e in errors:
        print(f"check_core_signatures: {e}", file=sys.stderr)
    if not errors:
        print(f"check_core_signatures: {len(stub)} functions agree with {STUB.name}")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
