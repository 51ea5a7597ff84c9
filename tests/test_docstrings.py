"""Every public function, method and class of flexloads has a numpydoc docstring."""

import importlib
import inspect
import pkgutil

import pytest
from numpydoc.docscrape import FunctionDoc

import flexloads


def _public_objects():
    for info in pkgutil.walk_packages(flexloads.__path__, prefix="flexloads."):
        module = importlib.import_module(info.name)
        for name, obj in vars(module).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != module.__name__:
                continue
            if inspect.isfunction(obj):
                yield f"{module.__name__}.{name}", obj
            elif inspect.isclass(obj):
                yield f"{module.__name__}.{name}", obj
                for attr, member in vars(obj).items():
                    if attr.startswith("_"):
                        continue
                    if inspect.isfunction(member):
                        yield f"{module.__name__}.{name}.{attr}", member
                    elif isinstance(member, property):
                        yield f"{module.__name__}.{name}.{attr}", member


OBJECTS = dict(_public_objects())


def test_the_package_has_public_objects_to_check():
    assert len(OBJECTS) > 20


@pytest.mark.parametrize("name", sorted(OBJECTS))
def test_public_object_has_a_numpydoc_docstring(name):
    obj = OBJECTS[name]
    doc = inspect.getdoc(obj.fget if isinstance(obj, property) else obj)
    assert doc and doc.strip(), f"{name} has no docstring"
    if inspect.isclass(obj) or isinstance(obj, property):
        return  # classes and properties: a summary is enough
    parsed = FunctionDoc(obj)
    assert parsed["Summary"], f"{name}: no summary line"
    signature = inspect.signature(obj)
    params = [p for p in signature.parameters if p not in ("self", "cls")]
    documented = {n.strip().lstrip("*") for p in parsed["Parameters"] for n in p.name.split(",")}
    missing = [p for p in params if p not in documented]
    assert not missing, f"{name}: parameters not documented: {missing}"
    returns = signature.return_annotation
    if returns not in (None, "None", "NoReturn", inspect.Signature.empty):
        assert parsed["Returns"] or parsed["Yields"], f"{name}: no Returns section"
