"""The pluggy hook specifications of pdfail (project name ``pdfail``).

Plugin authors decorate their functions with :data:`pdfail.hookimpl`::

    from pdfail import FailureCriterion, hookimpl

    @hookimpl
    def pdfail_register_criteria(register):
        register(MyCriterion)

Hooks are called with keyword arguments only; a hook's signature only ever grows by new arguments,
so an implementation may accept a subset of them (pluggy passes what it asks for).
"""

from __future__ import annotations

from collections.abc import Callable

import pluggy

PROJECT = "pdfail"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


class CriteriaSpec:
    """Registration hooks."""

    @hookspec
    def pdfail_register_criteria(self, register: Callable[[type], None]) -> None:
        """Register failure-criterion classes by calling ``register(CriterionClass)`` once per class.

        ``CriterionClass`` must subclass :class:`pdfail.FailureCriterion` and have a unique ``name``;
        a duplicate name is an error that names both providers.
        """
