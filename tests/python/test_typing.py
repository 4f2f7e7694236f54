"""The type stubs of cipg._core describe the module as built (every public name, class member and
parameter name), the package is marked typed (py.typed), and every public function, class and
method of the package has a docstring."""

import ast
import inspect
import pathlib
import re

import pytest

import cipg
from cipg import _core

PACKAGE = pathlib.Path(cipg.__file__).parent
MODULES = ["cipg", "cipg.envs", "cipg.vector", "cipg.critics", "cipg.features", "cipg.names", "cipg.registration",
           "cipg.spaces"]


def stub_tree():
    """The parsed _core.pyi."""
    return ast.parse((PACKAGE / "_core.pyi").read_text())


def public(names):
    """Names that do not start with an underscore (the stub's own aliases are private)."""
    names = list(names)
    return {n for n in names if not n.startswith("_")} | ({"__version__"} & set(names))


def stub_members():
    """{top-level name: set of member names, or None for a function or constant} of the stub."""
    out = {}
    for node in stub_tree().body:
        if isinstance(node, ast.ClassDef):
            out[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        elif isinstance(node, ast.FunctionDef):
            out[node.name] = None
        elif isinstance(node, ast.AnnAssign):
            out[node.target.id] = None
    return {k: v for k, v in out.items() if k in public(out)}


def pybind_parameters(function):
    """Parameter names of a pybind11 function from its generated signature line."""
    match = re.match(r"\w+\((.*?)\) ->", (function.__doc__ or "").splitlines()[0])
    if not match or not match.group(1):
        return []
    return [p.split(":")[0].strip() for p in re.split(r",\s*(?![^\[]*\])", match.group(1))]


def test_package_is_marked_typed():
    assert (PACKAGE / "py.typed").exists() and (PACKAGE / "_core.pyi").exists()


def test_stub_names_equal_the_module():
    stub = stub_members()
    module = public(n for n in dir(_core) if not n.startswith("__") or n == "__version__")
    assert set(stub) == module
    for name, members in stub.items():
        if members is None:
            continue
        cls = getattr(_core, name)
        actual = {n for n in vars(cls) if not n.startswith("_")}
        assert {m for m in members if not m.startswith("_")} == actual, name


def test_stub_parameters_equal_the_module():
    for node in stub_tree().body:
        functions = [(node.name, None, node)] if isinstance(node, ast.FunctionDef) else []
        if isinstance(node, ast.ClassDef):
            functions = [(node.name, f.name, f) for f in node.body if isinstance(f, ast.FunctionDef)]
        for owner, member, f in functions:
            if member is not None and member.startswith("__") and member != "__init__" and member != "__call__":
                continue
            target = getattr(_core, owner) if member is None else getattr(getattr(_core, owner), member)
            if isinstance(target, property):
                continue
            names = [a.arg for a in f.args.args if a.arg != "self"]
            actual = [p for p in pybind_parameters(target) if p != "self"]
            assert names == actual, (owner, member, names, actual)


@pytest.mark.parametrize("module_name", MODULES)
def test_every_public_function_has_a_docstring(module_name):
    module = __import__(module_name, fromlist=["_"])
    missing = []
    for name, value in vars(module).items():
        if name.startswith("_") or getattr(value, "__module__", module_name) != module_name:
            continue
        if inspect.isfunction(value) and not inspect.getdoc(value):
            missing.append(name)
        if inspect.isclass(value):
            if not value.__doc__:
                missing.append(name)
            for member, attribute in vars(value).items():
                if member.startswith("_"):
                    continue
                if (inspect.isfunction(attribute) or isinstance(attribute, property)) and not attribute.__doc__:
                    missing.append(f"{name}.{member}")
    assert not missing, f"{module_name}: no docstring on {missing}"
