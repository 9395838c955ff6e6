"""Docstring text written once and shared by the functions that take the same arguments.

A module keeps a text that several of its docstrings would repeat (a Parameters section
of functions with the same arguments, the description of an argument they share) in one
string; each docstring names it by a line ``{name}`` alone, and one call of
:func:`fill_docstrings` after the functions lists who shares what and puts the text there,
indented as the line.  ``help()``, doctests and the rendered API see the whole text; the
source holds it once, so the descriptions cannot drift apart.

Imports nothing of gearrotor, so every layer may use it.
"""

from __future__ import annotations

import re

__all__ = ["fill_docstrings"]

_PLACEHOLDER = re.compile(r"^(?P<indent>[ ]*)\{(?P<name>\w+)\}[ ]*$", re.MULTILINE)


def fill_docstrings(*objects, **blocks: str) -> None:
    """Replace each line ``{name}`` of the objects' docstrings by ``blocks[name]``, in place.

    Parameters
    ----------
    *objects : function or class
        The objects whose docstrings hold the placeholders.
    **blocks : str
        The shared texts, written without indentation (e.g. a numpydoc section: the
        header, its underline, then entries ``name : type`` with the description indented
        by four spaces).  Each block is indented as its placeholder line.

    Raises
    ------
    ValueError
        When the module is imported: an object has a placeholder without a block, or a
        block is used by none of the objects (both named).  A missing docstring
        (``python -OO``) is left as it is.

    Examples
    --------
    >>> def period(speed):
    ...     '''Period of one turn.
    ...
    ...     {parameters}
    ...     '''
    >>> fill_docstrings(period, parameters="Parameters\\n----------\\nspeed : float\\n"
    ...                 "    Angular speed [rad/s].")
    >>> print("\\n".join(period.__doc__.splitlines()[2:6]))
        Parameters
        ----------
        speed : float
            Angular speed [rad/s].
    """
    used: set[str] = set()
    for obj in objects:

        def fill(match: re.Match, obj=obj) -> str:
            name = match["name"]
            if name not in blocks:
                raise ValueError(
                    f"docstring of {obj.__qualname__}: placeholder {{{name}}} has no text; "
                    f"known: {sorted(blocks)}"
                )
            used.add(name)
            indent = match["indent"]
            return "\n".join(indent + line if line else line
                             for line in blocks[name].strip("\n").splitlines())

        if obj.__doc__ is not None:
            obj.__doc__ = _PLACEHOLDER.sub(fill, obj.__doc__)
    unused = sorted(set(blocks) - used)
    if unused and all(obj.__doc__ is not None for obj in objects):
        raise ValueError(f"docstring texts {unused} have no placeholder in "
                         f"{[obj.__qualname__ for obj in objects]}")
