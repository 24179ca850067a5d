"""Loading a case file and applying ``--set`` overrides.

A case file is a Python module with ``PARAMETERS`` (dict: name -> default) and
``build(p) -> Scene``.  ``p`` gives the parameters as attributes.  ``--set NAME=VALUE`` replaces
a declared parameter before ``build`` runs (the value is converted to the type of the default);
a name that is not a parameter but one of the scene's numerical or run-control settings
(``Scene.RUN_CONTROL``: cfl, h_over_dx, output_every, ...) is set on the scene after ``build``.
An optional ``STUDY`` dict (name -> list of values) is what ``python -m parsph study`` runs.
"""
import ast
import importlib.util
import os
import traceback
from types import SimpleNamespace

from .errors import InputError
from .scene import Scene


def load_module(path):
    if not os.path.isfile(path):
        raise InputError("case", "a readable case file", repr(path))
    name = "parsph_case_" + os.path.splitext(os.path.basename(path))[0]
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(mod)
    except InputError:
        raise
    except Exception as exc:  # noqa: BLE001 - a broken case file is bad input
        tb = traceback.format_exception_only(type(exc), exc)[-1].strip()
        raise InputError(f"case {path}", "a case file that imports", tb) from exc
    if not callable(getattr(mod, "build", None)):
        raise InputError(f"case {path}", "a function build(p) returning a parsph.Scene", "none")
    return mod


def _convert(name, text, default):
    try:
        val = ast.literal_eval(text)
    except (ValueError, SyntaxError):
        try:
            val = float(text)     # "inf", "-inf": Python's float reads them, literal_eval not
        except ValueError:
            val = text
    if isinstance(default, str):
        # a text setting takes the text as given ("4.41", "ppe"), or a quoted Python string
        return val if isinstance(val, str) else str(text)
    if default is None or isinstance(val, type(default)):
        return val
    if isinstance(default, bool):
        if str(text).lower() in ("1", "true", "yes", "on"):
            return True
        if str(text).lower() in ("0", "false", "no", "off"):
            return False
    elif isinstance(default, float) and isinstance(val, int):
        return float(val)
    elif isinstance(default, (tuple, list)) and isinstance(val, (tuple, list)):
        return type(default)(val)
    raise InputError(f"--set {name}", f"a value of type {type(default).__name__}", repr(text))


# scene settings that may be None: the type a ``--set`` value must have while they are None
_SETTING_TYPES = {"max_steps": int, "slab_axis": int, "output_every": float, "dt": float}


def _convert_setting(name, text, current):
    if current is None and name in _SETTING_TYPES:
        if str(text).strip() == "None":
            return None
        return _convert(name, text, _SETTING_TYPES[name]())
    return _convert(name, text, current)


def parse_sets(items):
    out = {}
    for item in items or ():
        if "=" not in item:
            raise InputError("--set", "NAME=VALUE", repr(item))
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()
    return out


def build_scene(mod, sets=None, path="case"):
    """The scene of case module ``mod`` with ``sets`` (name -> text) applied; also the params."""
    params = dict(getattr(mod, "PARAMETERS", {}))
    sets = dict(sets or {})
    post = {}
    for k, text in sets.items():
        if k in params:
            params[k] = _convert(k, text, params[k])
        elif k in Scene.RUN_CONTROL:
            post[k] = text
        else:
            raise InputError(f"--set {k}", f"a parameter of this case ({', '.join(sorted(params))}) "
                             f"or a scene setting ({', '.join(Scene.RUN_CONTROL)})", "an unknown name")
    if "dx" in params and not (isinstance(params["dx"], (int, float)) and params["dx"] > 0):
        raise InputError("dx", "a particle spacing > 0", params["dx"])
    try:
        scene = mod.build(SimpleNamespace(**params))
    except InputError:
        raise
    except Exception as exc:  # noqa: BLE001
        tb = traceback.format_exception_only(type(exc), exc)[-1].strip()
        raise InputError(f"case {path}: build(p)", "a function that returns a Scene", tb) from exc
    if not isinstance(scene, Scene):
        raise InputError(f"case {path}: build(p)", "a parsph.Scene", type(scene).__name__)
    for k, text in post.items():
        setattr(scene, k, _convert_setting(k, text, getattr(scene, k)))
    return scene, params


def case_name_from_path(path):
    return os.path.splitext(os.path.basename(path))[0]

