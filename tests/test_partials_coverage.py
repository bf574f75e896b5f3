"""Every component class in the package has a complex-step partials test."""

import importlib
import inspect
import pkgutil
from pathlib import Path

import openmdao.api as om

import launchtraj.components
from launchtraj.components.kernel_component import KernelComponent


def _package_components():
    found = set()
    for mod in pkgutil.walk_packages(launchtraj.components.__path__, "launchtraj.components."):
        module = importlib.import_module(mod.name)
        for _, obj in inspect.getmembers(module, inspect.isclass):
            if (issubclass(obj, (om.ExplicitComponent, om.ImplicitComponent))
                    and obj.__module__ == module.__name__ and obj is not KernelComponent):
                found.add(obj)
    return found


def _tested_components():
    tested = set()
    for path in Path(__file__).parent.rglob("test_*.py"):
        rel = path.relative_to(Path(__file__).parent).with_suffix("")
        module = importlib.import_module(".".join(rel.parts))
        tested.update(case.comp for case in getattr(module, "PARTIALS_CASES", ()))
    return tested


def test_every_component_has_a_partials_case():
    components = _package_components()
    assert len(components) >= 3
    missing = sorted(c.__module__ + "." + c.__name__ for c in components - _tested_components())
    assert not missing, f"components without a check_partials case: {missing}"
