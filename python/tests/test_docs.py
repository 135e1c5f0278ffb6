"""Every public name of the package has a docstring, and the type stubs and py.typed ship
with it (truth: the installed package itself)."""

import inspect
from pathlib import Path

import hyflight
import hyflight.rocketpy as hrp


def public(obj):
    return [n for n in getattr(obj, "__all__", dir(obj)) if not n.startswith("_")]


def test_every_public_name_has_a_docstring():
    missing = []
    for mod in (hyflight, hrp):
        assert mod.__doc__ and len(mod.__doc__) > 200
        for name in public(mod):
            obj = getattr(mod, name)
            if inspect.isclass(obj) or inspect.isfunction(obj) or inspect.isbuiltin(obj):
                if not (obj.__doc__ or "").strip():
                    missing.append(f"{mod.__name__}.{name}")
                if inspect.isclass(obj):
                    for m, v in vars(obj).items():
                        if m.startswith("_"):
                            continue
                        f = v.fget if isinstance(v, property) else getattr(v, "__func__", v)
                        if callable(f) and not (f.__doc__ or "").strip():
                            missing.append(f"{mod.__name__}.{name}.{m}")
    assert not missing, missing


def test_help_of_scenario_shows_its_methods():
    text = inspect.getdoc(hyflight.Scenario)
    assert "case file" in text
    for m in ["load", "from_toml", "from_dict", "with_values", "fly"]:
        assert inspect.getdoc(getattr(hyflight.Scenario, m))


def test_stubs_and_py_typed_are_installed():
    root = Path(hyflight.__file__).parent
    assert (root / "py.typed").exists()
    assert (root / "_hyflight.pyi").exists()
