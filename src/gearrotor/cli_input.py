"""Input handling of the `gearrotor` command line: errors, option values, output paths.

Every bad input ends the same way: one line naming the option (or the
configuration key and file), the value as typed and what is allowed, exit code
2, and nothing written.  Under ``--json`` that line is a JSON object on stdout,
``{"error": ..., "key": ..., "value": ...}`` (``key``/``value`` null when not
applicable).  The pieces:

- :class:`UsageError`: raised by the commands for a bad option or combination.
- :class:`Number`: the click type of every numeric option: finite, within its
  bounds, the typed text kept for the message.
- :func:`check_grid_size`: refuses grids whose estimated memory or run time is
  not sensible, with the estimate.
- :func:`check_output` / :class:`OutputDir`: an ``-o`` path is checked before any
  work and created only after all input is checked; a run that fails removes
  the empty directories it created.
- :func:`collect_warnings`: Python warnings raised while a command runs (the
  configuration's plausibility checks, a regression used out of its range) are
  gathered for the ``warnings`` list of the command's JSON output.
- :func:`format_quantity` / :func:`format_counts`: every number a command prints
  for a person, rounded to meaningful digits with its unit (JSON keeps full
  precision).
- :class:`MainGroup`: the click group that renders every error this way,
  including click's own (an unknown option, a missing argument).
"""

from __future__ import annotations

import contextlib
import contextvars
import json
import math
import numbers
import os
import sys
import warnings
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import click

__all__ = [
    "GridTooLarge",
    "MainGroup",
    "Number",
    "OutputDir",
    "UsageError",
    "check_grid_size",
    "check_output",
    "collect_warnings",
    "current_warnings",
    "format_bytes",
    "format_counts",
    "format_duration",
    "format_quantity",
    "over_limit",
]


class UsageError(click.ClickException):
    """Bad command-line input: one message, exit code 2.

    Parameters
    ----------
    message : str
        What is wrong, the value as typed, what is allowed.
    key : str, optional
        The option (``"--speeds"``) or configuration key (``"gear.face_width"``).
    value : object, optional
        The value as typed.
    """

    exit_code = 2

    def __init__(self, message: str, *, key: str | None = None, value: Any = None) -> None:
        super().__init__(message)
        self.key = key
        self.value = value

    def show(self, file=None) -> None:  # noqa: D102 - click API
        click.echo(f"error: {self.format_message()}", err=True)


GridTooLarge = UsageError
"""A grid refused for its size (an alias: same exit code and rendering)."""


def _typed(value: Any) -> str | None:
    """The value as a string for the JSON error (None stays None)."""
    if value is None:
        return None
    return value if isinstance(value, str) else json.dumps(value) if isinstance(
        value, (int, float, bool, list, dict)) else str(value)


class _BadValue(click.BadParameter):
    """A BadParameter that keeps the value as typed."""

    def __init__(self, message: str, *, ctx, param, value: str) -> None:
        super().__init__(message, ctx=ctx, param=param)
        self.typed = value


class Number(click.ParamType):
    """A finite number (or whole number) within bounds, in a stated unit.

    Parameters
    ----------
    unit : str
        Shown in messages (``"rpm"``, ``"cP"``, ``"N m"``).
    low, high : float, optional
        Bounds; ``low_open``/``high_open`` exclude the end values.
    integer : bool
        Accept whole numbers only (``int`` returned).
    """

    def __init__(self, unit: str = "", *, low: float | None = None, high: float | None = None,
                 low_open: bool = False, high_open: bool = False,
                 integer: bool = False) -> None:
        self.unit, self.low, self.high = unit, low, high
        self.low_open, self.high_open, self.integer = low_open, high_open, integer
        self.name = "integer" if integer else "number"

    def allowed(self) -> str:
        """The allowed values in words, e.g. ``"a number > 0 rpm"``."""
        kind = "a whole number" if self.integer else "a finite number"
        unit = f" {self.unit}" if self.unit else ""
        parts = []
        if self.low is not None:
            parts.append(f"{'>' if self.low_open else '>='} {self.low:g}{unit}")
        if self.high is not None:
            parts.append(f"{'<' if self.high_open else '<='} {self.high:g}{unit}")
        return f"{kind} {' and '.join(parts)}" if parts else f"{kind}{unit}"

    def convert(self, value, param, ctx):
        if isinstance(value, int | float) and not isinstance(value, bool):
            text = repr(value)
        else:
            text = str(value).strip()
        try:
            number: float | int = int(text) if self.integer else float(text)
        except ValueError:
            raise _BadValue(f"must be {self.allowed()}, got {text!r}", ctx=ctx, param=param,
                            value=text) from None
        if not math.isfinite(number) or (
                self.low is not None and (number < self.low
                                          or (self.low_open and number == self.low))) or (
                self.high is not None and (number > self.high
                                           or (self.high_open and number == self.high))):
            raise _BadValue(f"must be {self.allowed()}, got {text!r}", ctx=ctx, param=param,
                            value=text)
        return number


def format_quantity(value: Any, unit: str = "", *, digits: int = 4) -> str:
    """A number for a person: ``digits`` significant digits (never fewer than the
    integer part has) and its unit, e.g. ``15326.83373950375, "rpm"`` -> ``"15327 rpm"``.

    Plain decimals between 1e-3 and 1e6, scientific notation outside
    (``"1.235e-07 m"``); trailing zeros after the decimal point are dropped;
    whole numbers (``int``, NumPy integers) are printed as they are; None
    prints ``"n/a"``; NaN and infinities as ``"nan"``, ``"inf"``, ``"-inf"``.
    The unit is appended after a space (none when ``unit`` is empty).

    >>> format_quantity(15326.83373950375, "rpm"), format_quantity(0.0123456)
    ('15327 rpm', '0.01235')
    """
    if value is None:
        return "n/a"
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        text = str(value)
    elif isinstance(value, numbers.Integral):
        text = str(int(value))
    else:
        x = float(value)
        if not math.isfinite(x):
            text = str(x)
        elif x == 0.0:
            text = "0"
        else:
            exponent = math.floor(math.log10(abs(float(f"{x:.{digits - 1}e}"))))
            if -3 <= exponent < 6:
                text = f"{x:.{max(digits - 1 - exponent, 0)}f}"
            else:
                mantissa, power = f"{x:.{digits - 1}e}".split("e")
                text = f"{mantissa}e{power}"
                if "." in mantissa:
                    text = f"{mantissa.rstrip('0').rstrip('.')}e{power}"
            if "." in text and "e" not in text:
                text = text.rstrip("0").rstrip(".")
    return f"{text} {unit}" if unit else text


def format_counts(counts: Mapping[str, int]) -> str:
    """Counts per label in words, largest first: ``{"periodic": 40, "chaotic": 2}`` ->
    ``"40 periodic, 2 chaotic"`` (``"none"`` when empty).

    >>> format_counts({"chaotic": 2, "periodic": 40})
    '40 periodic, 2 chaotic'
    """
    items = sorted(counts.items(), key=lambda item: (-item[1], str(item[0])))
    return ", ".join(f"{int(n)} {label}" for label, n in items) if items else "none"


def format_duration(seconds: float) -> str:
    """A duration in the largest sensible unit, e.g. ``"3.2 h"``."""
    for unit, size in (("days", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if seconds >= 2 * size:
            return f"{seconds / size:.3g} {unit}"
    return f"{seconds:.3g} s"


def format_bytes(n: float) -> str:
    """A size in bytes in the largest sensible binary unit, e.g. ``"1.2 GiB"``."""
    for unit, size in (("TiB", 2.0 ** 40), ("GiB", 2.0 ** 30), ("MiB", 2.0 ** 20)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n / 1024:.3g} KiB"


def check_grid_size(option: str, text: str, count: int, *, limit: int,
                    bytes_per_point: float | None, seconds_per_point: float,
                    what: str) -> None:
    """Refuse a grid of more than ``limit`` points, with its memory and time estimate.

    ``bytes_per_point`` (None: not estimated) and ``seconds_per_point`` are the
    estimate's inputs (the caller says where they come from in ``what``).
    """
    if count <= limit:
        return
    size = "" if bytes_per_point is None else f"{format_bytes(count * bytes_per_point)} and "
    raise over_limit(option, text, f"asks for {count} {what}: about {size}"
                     f"{format_duration(count * seconds_per_point)}", limit=str(limit),
                     fix="use a coarser grid")


def over_limit(option: str, value: Any, asks: str, *, limit: str, fix: str) -> UsageError:
    """The refusal of an option's value that asks for more than a limit accepts.

    One message for every such limit: ``{option} {value} {asks}; at most {limit} are
    accepted: {fix}`` (``value`` quoted when it is text as typed, a number as it is;
    ``asks``: what the value amounts to, with the estimate; ``limit``: the largest amount,
    with its unit).  Returned, for the caller to raise.

    >>> over_limit("--periods", 5, "is 5e+09 steps", limit="2e+09 steps",
    ...            fix="give fewer --periods").format_message()
    '--periods 5 is 5e+09 steps; at most 2e+09 steps are accepted: give fewer --periods'
    """
    shown = repr(value) if isinstance(value, str) else str(value)
    return UsageError(f"{option} {shown} {asks}; at most {limit} are accepted: {fix}",
                      key=option, value=str(value))


# ------------------------------------------------------------------ output paths
def check_output(path: str | None, option: str = "-o") -> Path | None:
    """Check that ``path`` can be created (or written) as a directory; create nothing.

    Refuses a path that is a file, that sits under a file, or whose first
    existing ancestor is not a writable directory.
    """
    if path is None:
        return None
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise UsageError(f"{option} {path!r} is a file, not a directory: give a directory "
                         "path (it is created if missing)", key=option, value=path)
    ancestor = out if out.exists() else next(
        (p for p in out.absolute().parents if p.exists()), None)
    if ancestor is None or not ancestor.is_dir():
        raise UsageError(f"{option} {path!r} cannot be created: {ancestor} is a file, not a "
                         "directory; give a path outside it", key=option, value=path)
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise UsageError(f"{option} {path!r} cannot be written: no write permission in "
                         f"{ancestor}; give a directory you can write to", key=option,
                         value=path)
    return out


class OutputDir:
    """Create an output directory after the input is checked; undo it if the run fails.

    ``with OutputDir(path) as out:`` creates ``path`` (and missing parents); if
    the block raises, the directories it created are removed when they are still
    empty (a failed run leaves no empty directory behind; one that wrote results
    to resume keeps them).  An error creating it is a :class:`UsageError`.
    """

    def __init__(self, path: str | Path | None, option: str = "-o") -> None:
        self.path = None if path is None else Path(path)
        self.option = option
        self._created: list[Path] = []

    def __enter__(self) -> Path | None:
        if self.path is None:
            return None
        missing = [p for p in (self.path, *self.path.absolute().parents) if not p.exists()]
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise UsageError(f"{self.option} {str(self.path)!r} cannot be created: "
                             f"{err.strerror or err}; give a directory you can write to",
                             key=self.option, value=str(self.path)) from None
        self._created = missing  # deepest first
        return self.path

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            return
        for p in self._created:
            try:
                p.rmdir()  # only if empty
            except OSError:
                break


# ------------------------------------------------------------------ warnings
_WARNINGS: contextvars.ContextVar[list[str] | None] = contextvars.ContextVar(
    "gearrotor_cli_warnings", default=None)


@contextlib.contextmanager
def collect_warnings() -> Iterator[list[str]]:
    """Gather the UserWarnings raised in the block (messages, each once).

    Other warning categories (deprecations of libraries) are shown as usual.
    """
    collected: list[str] = []
    token = _WARNINGS.set(collected)
    shown = warnings.showwarning

    def record(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, UserWarning):
            text = str(message)
            if text not in collected:
                collected.append(text)
        else:
            shown(message, category, filename, lineno, file, line)

    with warnings.catch_warnings():
        warnings.simplefilter("always", UserWarning)
        warnings.showwarning = record
        try:
            yield collected
        finally:
            warnings.showwarning = shown
            _WARNINGS.reset(token)


def current_warnings() -> list[str]:
    """The warnings gathered so far by the running command ([] outside one)."""
    collected = _WARNINGS.get()
    return list(collected) if collected is not None else []


# ------------------------------------------------------------------ the group
def _option_value(argv: Sequence[str], opts: Sequence[str]) -> str | None:
    """The token typed after one of ``opts`` (``--x V`` or ``--x=V``) in ``argv``."""
    for i, token in enumerate(argv):
        for opt in opts:
            if token == opt and i + 1 < len(argv):
                return argv[i + 1]
            if token.startswith(opt + "=") and opt.startswith("--"):
                return token[len(opt) + 1:]
    return None


def _describe(exc: click.ClickException, argv: Sequence[str]) -> tuple[str, Any, Any]:
    """(message, key, value) of an error of the command line."""
    message = exc.format_message()
    if isinstance(exc, UsageError):
        return message, exc.key, exc.value
    key = value = None
    param = getattr(exc, "param", None)
    if param is not None:
        if isinstance(param, click.Option):
            key = max(param.opts, key=len)
            value = getattr(exc, "typed", None) or _option_value(argv, param.opts)
        else:
            key = (param.name or "").upper()
            value = getattr(exc, "typed", None)
    elif isinstance(exc, click.NoSuchOption):
        key = exc.option_name
    if isinstance(exc, click.UsageError) and exc.ctx is not None:
        message += f" (see '{exc.ctx.command_path} --help')"
    return message, key, value


class MainGroup(click.Group):
    """The `gearrotor` group: every error is one line (JSON under ``--json``), exit 2."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True,
             **extra):
        argv = list(sys.argv[1:] if args is None else args)
        try:
            result = super().main(argv, prog_name, complete_var, standalone_mode=False,
                                  **extra)
        except click.ClickException as exc:
            if type(exc).__name__ == "NoArgsIsHelpError":  # bare `gearrotor`: the help
                click.echo(exc.format_message(), err=True)
                sys.exit(exc.exit_code)
            message, key, value = _describe(exc, argv)
            if "--json" in argv:
                click.echo(json.dumps({"error": message, "key": key, "value": _typed(value)}))
            else:
                click.echo(f"error: {message}", err=True)
            sys.exit(exc.exit_code)
        except click.Abort:
            click.echo("Aborted!", err=True)
            sys.exit(1)
        if not standalone_mode:
            return result
        sys.exit(result if isinstance(result, int) else 0)
