"""Write the type stubs of the native module (pysrc/umbra/_umbra.pyi) from its Rust source.

Every function registered in ``#[pymodule] fn _umbra`` is read from python/src/lib.rs: its
doc comment, its parameters (the ``#[pyo3(signature = ...)]`` order when given) and the Python
types of their Rust types. ``--check`` compares instead of writing and fails when the stubs on
disk are not what the source gives (CI runs it); the tests compare the parameter names with the
built extension's own signatures.

    python3 python/stubgen.py          # rewrite the stubs
    python3 python/stubgen.py --check  # exit 1 if they drifted
"""

import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
SOURCE = HERE / "src" / "lib.rs"
STUBS = HERE / "pysrc" / "umbra" / "_umbra.pyi"

HEADER = """\
# Type stubs of the native module, written by python/stubgen.py from python/src/lib.rs: do not
# edit by hand (CI fails when they drift). Use the wrappers in umbra/__init__.py, which document
# every function and convert arrays to native byte order.
from typing import Any, Dict, List, Optional, Tuple

__version__: str
"""


def split_top(text, sep=","):
    """Split at `sep` outside <>, () and []."""
    parts, depth, cur = [], 0, ""
    for ch in text:
        if ch in "<([":
            depth += 1
        elif ch in ">)]":
            depth -= 1
        if ch == sep and depth == 0:
            parts.append(cur)
            cur = ""
        else:
            cur += ch
    if cur.strip():
        parts.append(cur)
    return [p.strip() for p in parts]


def py_type(rust):
    """The Python type of a Rust parameter or result type of a #[pyfunction]."""
    t = re.sub(r"'\w+\s*,?\s*", "", rust).replace(" ", "")
    t = t.removeprefix("&")
    for wrapper in ("PyResult<", "Result<"):
        if t.startswith(wrapper):
            t = t[len(wrapper) : -1]
    if t.startswith("Option<"):
        return f"Optional[{py_type(t[7:-1])}]"
    if t.startswith("Vec<"):
        return f"List[{py_type(t[4:-1])}]"
    if t.startswith("(") and t.endswith(")"):
        return "Tuple[" + ", ".join(py_type(p) for p in split_top(t[1:-1])) + "]"
    if t in ("Bound<PyAny>", "&Bound<PyAny>"):
        return "Any"
    if t == "Bound<PyList>":
        return "List[Any]"
    if t == "Bound<PyDict>":
        return "Dict[str, Any]"
    simple = {
        "str": "str",
        "String": "str",
        "f64": "float",
        "usize": "int",
        "u64": "int",
        "i64": "int",
        "u32": "int",
        "bool": "bool",
        "std::path::PathBuf": "str",
        "PathBuf": "str",
    }
    if t in simple:
        return simple[t]
    raise SystemExit(f"stubgen: no Python type for the Rust type {rust!r}; add it to py_type")


def functions(src):
    """(name, doc lines, [(param, type)], result type) of every exported function, in order."""
    registered = re.findall(r"wrap_pyfunction!\((\w+),", src)
    out = []
    for name in registered:
        m = re.search(
            r"((?:[ \t]*///[^\n]*\n)*)#\[pyfunction\]\n(?:#\[pyo3\(signature = \(([^)]*)\)\)\]\n)?"
            r"fn " + name + r"\b(?:<[^>]*>)?\((.*?)\)\s*->\s*(.*?)\s*\{",
            src,
            re.S,
        )
        if not m:
            raise SystemExit(f"stubgen: cannot read the #[pyfunction] {name} in {SOURCE}")
        doc = [re.sub(r"^\s*/// ?", "", line) for line in m.group(1).splitlines()]
        params = []
        for p in split_top(m.group(3)):
            pname, ptype = (s.strip() for s in p.split(":", 1))
            if "Python<" in ptype:
                continue
            params.append((pname, py_type(ptype)))
        if m.group(2) is not None:
            order = [s.strip() for s in m.group(2).split(",") if s.strip()]
            by_name = dict(params)
            if sorted(order) != sorted(by_name):
                raise SystemExit(f"stubgen: the signature of {name} names {order}, the fn takes {list(by_name)}")
            params = [(p, by_name[p]) for p in order]
        out.append((name, doc, params, py_type(m.group(4))))
    return out


def render(src):
    lines = [HEADER]
    for name, doc, params, result in functions(src):
        args = ", ".join(f"{p}: {t}" for p, t in params)
        lines.append(f"def {name}({args}) -> {result}:")
        lines.append('    """' + " ".join(d.strip() for d in doc).replace('"""', "'''") + '"""')
        lines.append("")
    return "\n".join(lines)


def main(argv):
    text = render(SOURCE.read_text())
    if "--check" in argv:
        if not STUBS.exists() or STUBS.read_text() != text:
            sys.stderr.write(
                f"{STUBS} is not what python/src/lib.rs gives: run python3 python/stubgen.py\n"
            )
            return 1
        return 0
    STUBS.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
