"""The type stub (clshade/_clshade.pyi) names every function, method and argument that
the compiled module has, in the same order: pybind11 writes each signature into the
docstring's first lines, and the stub is read with ast."""
import ast
import os
import re

import clshade
from clshade import _clshade

STUB = os.path.join(os.path.dirname(clshade.__file__), "_clshade.pyi")


def runtime_signatures(obj):
    """The argument names of each overload, from pybind11's docstring."""
    sigs = []
    for line in (obj.__doc__ or "").splitlines():
        m = re.match(r"^(?:\d+\. )?(\w+)\((.*)\) -> ", line.strip())
        if not m:
            continue
        if m.group(2) == "*args, **kwargs":
            continue  # the overloads' summary line
        # pybind11's argument lists (types and defaults) are Python expressions.
        sigs.append(stub_signatures(ast.parse(f"def f({m.group(2)}): pass").body[0]))
    return sigs


def stub_signatures(node):
    args = node.args
    names = [a.arg for a in args.posonlyargs + args.args + args.kwonlyargs]
    if args.kwarg:
        names.append("**" + args.kwarg.arg)
    return [n for n in names if n != "self"]


def stub_members():
    """Signatures by qualified name; a property or attribute maps to []."""
    tree = ast.parse(open(STUB).read())
    found = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            found.setdefault(node.name, []).append(stub_signatures(node))
        elif isinstance(node, ast.ClassDef):
            for item in node.body:
                if isinstance(item, ast.AnnAssign):
                    found[node.name + "." + item.target.id] = []
                elif isinstance(item, ast.FunctionDef) and item.decorator_list:
                    found.setdefault(node.name + "." + item.name, [])
                if isinstance(item, ast.FunctionDef) and not any(
                        isinstance(d, ast.Name) and d.id == "property" for d in item.decorator_list):
                    found.setdefault(node.name + "." + item.name, []).append(stub_signatures(item))
    return found


def test_the_stub_matches_the_module():
    stub = stub_members()
    checked = 0
    for name in dir(_clshade):
        obj = getattr(_clshade, name)
        members = [(name, obj)] if callable(obj) and not isinstance(obj, type) else []
        if isinstance(obj, type) and not issubclass(obj, BaseException):
            members = [(name + "." + k, getattr(obj, k)) for k, v in vars(obj).items()
                       if (not k.startswith("__") or k == "__init__") and callable(v)]
        if isinstance(obj, type):
            for k, v in vars(obj).items():
                if isinstance(v, property):
                    assert name + "." + k in stub, f"property {name}.{k} is not in the stub"
                    checked += 1
        for qualified, member in members:
            runtime = runtime_signatures(member)
            if not runtime:
                continue
            assert qualified in stub, f"{qualified} is not in the stub"
            # Keyword catch-alls (**fields in the stub, **kwargs in pybind11) need not share a name.
            def plain(sigs):
                return sorted(["**" if n.startswith("**") else n for n in s] for s in sigs)
            assert plain(stub[qualified]) == plain(runtime), f"{qualified}: stub {stub[qualified]}, module {runtime}"
            checked += 1
    assert checked >= 50  # 20 functions and methods, 31 properties today
