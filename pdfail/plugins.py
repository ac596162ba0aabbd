"""Builds the plugin manager: hook specs, built-in criteria (by module name), then entry points.

Set ``PDFAIL_DISABLE_PLUGINS=name1,name2`` to block plugins by their registered name (the module name
for built-ins, e.g. ``pdfail_plugins.mnsc``; the entry-point name for third-party plugins).
"""
from __future__ import annotations

import importlib
import os

import pluggy

from . import hookspecs
from .criteria import FailureCriterion, collect_criteria, lookup
from .errors import PdfailError

ENTRY_POINT_GROUP = "pdfail"

#: Built-in plugin modules, registered explicitly in this order.
BUILTIN_PLUGINS = (
    "pdfail_plugins.critical_stretch",
    "pdfail_plugins.energy",
    "pdfail_plugins.mnsc",
    "pdfail_plugins.tresca",
    "pdfail_plugins.mises",
)


def get_plugin_manager(*, builtins: bool = True, entry_points: bool = True) -> pluggy.PluginManager:
    """A fresh plugin manager (no global singleton, so tests can build their own)."""
    pm = pluggy.PluginManager(hookspecs.PROJECT)
    pm.add_hookspecs(hookspecs.CriteriaSpec)
    for name in filter(None, os.environ.get("PDFAIL_DISABLE_PLUGINS", "").split(",")):
        pm.set_blocked(name.strip())
    if builtins:
        for modname in BUILTIN_PLUGINS:
            try:
                mod = importlib.import_module(modname)
            except ModuleNotFoundError as exc:
                if exc.name == modname:
                    continue  # a built-in not shipped in this build
                raise
            if not pm.is_blocked(modname):
                pm.register(mod, name=modname)
    if entry_points:
        try:
            pm.load_setuptools_entrypoints(ENTRY_POINT_GROUP)
        except Exception as exc:  # a broken third-party plugin must not give a traceback
            raise PdfailError(f"failed to load a plugin of entry-point group {ENTRY_POINT_GROUP!r}: {exc}") from exc
    pm.check_pending()
    return pm


def load_criteria(pm: pluggy.PluginManager | None = None) -> dict[str, type[FailureCriterion]]:
    """{name: criterion class} from every registered plugin."""
    return collect_criteria(pm or get_plugin_manager())


def get_criterion(name: str, pm: pluggy.PluginManager | None = None) -> type[FailureCriterion]:
    """The criterion class called ``name``; UnknownCriterion lists the known ones."""
    return lookup(load_criteria(pm), name)
