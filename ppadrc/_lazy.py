"""PEP 562 lazy attributes for packages whose submodules have heavy imports.

``lazy_getattr(package, names)`` returns a module ``__getattr__`` that imports the submodule
defining a public name on first access and caches the value in the package's namespace, so
``import ppadrc.<package>`` (and building the CLI parser, which imports every subcommand's
``cli`` module) stays cheap.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable
from typing import Any


def lazy_getattr(package: str, names: dict[str, str]) -> Callable[[str], Any]:
    """``__getattr__`` for ``package``: ``names`` maps a public name to the relative submodule
    (e.g. ``".run"``) that defines it."""

    def __getattr__(name: str) -> Any:
        if name in names:
            value = getattr(importlib.import_module(names[name], package), name)
            setattr(sys.modules[package], name, value)  # later lookups skip this hook
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    return __getattr__
