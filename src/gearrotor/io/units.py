"""Values at the configuration boundary: one Pint registry, strings to SI floats.

Configuration values may carry their unit as a string (``"30 cP"``,
``"20000 rpm"``, ``"40 degC"``); bare numbers are SI (rad for angles, rad/s for
rotational speeds, K for temperatures).  :func:`parse_quantity` converts either
form once, to an SI float (or a NumPy array for a list), and everything past
the io layer works in SI only.

Two Pint traps are handled here:

- Offset temperatures: Pint refuses ``40 * degC`` arithmetic, so a string is
  split into its number and its unit, and the quantity is built from the pair
  (``Quantity(40, "degC")``), which converts to 313.15 K.  Inside compound units
  (``"W/(m degC)"``, ``"1/degC"``) Pint reads degC as a temperature difference,
  which is what those quantities mean.
- Angles are dimensionless to Pint, so ``"1 Hz"`` would silently become 1 rad/s
  and ``"0.2 mm/m"`` an angle.  An angle or a rotational speed with a unit must
  therefore name an angle unit (``deg``, ``rad``, ``rev``, or ``rpm``).

:class:`TableReader` reads the values of one TOML table with their checks
(dimension, bounds, integers, option strings, unknown keys), so that every
message has the same form: ``"<what> must be <allowed>, got <value as written>
(<key path> in <file>)"``.
"""

from __future__ import annotations

import difflib
import functools
import math
import os
import re
import shutil
import tokenize
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pint

__all__ = [
    "DIMENSIONS",
    "Bound",
    "ConfigError",
    "ConfigWarning",
    "Dimension",
    "TableReader",
    "describe_value",
    "nonnegative",
    "parse_quantity",
    "positive",
    "unknown_key_error",
    "ureg",
]

def _registry() -> pint.UnitRegistry:
    """Pint's default registry, its parsed definitions cached on disk when possible.

    Parsing the definition file takes ~0.3 s at every start of the command and of every
    sweep worker process; Pint's cache (``cache_folder``: ``~/.cache/gearrotor/pint``, next
    to the compiled kernels) takes that to ~0.05 s.  A cache
    that cannot be read or written (read-only home, a file half-written by a process
    killed while it wrote) falls back to parsing, with the same registry, and is removed.
    """
    folder = os.path.join(os.path.expanduser("~"), ".cache", "gearrotor", "pint")
    try:
        return pint.UnitRegistry(cache_folder=folder)
    except Exception:  # any failure of the cache: parse the definitions instead
        shutil.rmtree(folder, ignore_errors=True)  # rebuilt by the next start
        return pint.UnitRegistry()


ureg = _registry()
"""The package's one unit registry (Pint); ``rev`` and ``rps`` added."""
ureg.define("rev = revolution")
ureg.define("rps = revolution / second")

_MISSING: Any = object()
_REQUIRED: Any = object()


class ConfigWarning(UserWarning):
    """A configuration is valid but probably not what was meant."""


class ConfigError(ValueError):
    """A configuration value is wrong: says which, where, what is allowed.

    Parameters
    ----------
    problem : str
        What is wrong, the value received and what is allowed, e.g.
        ``"face_width must be > 0 m, got -0.13"``.
    source : str
        The file (or ``"<dict>"``) the configuration came from.
    key : str
        Dotted key path, e.g. ``"gear.face_width"`` or
        ``"rotor1.bearings[0].kxx"`` (list indices count from 0).
    value : object, optional
        The value received, as written in the configuration.

    The message is ``"<problem> (<key> in <source>)"``.
    """

    def __init__(self, problem: str, *, source: str, key: str, value: Any = _MISSING) -> None:
        self.problem = problem
        self.source = source
        self.key = key
        self.value = None if value is _MISSING else value
        where = f"{key} in {source}" if key else f"in {source}"
        super().__init__(f"{problem} ({where})")


@dataclass(frozen=True)
class Dimension:
    """A physical dimension a configuration value may have.

    Attributes
    ----------
    name : str
        Name used in messages ("length").
    si_unit : str
        The SI unit values are converted to; bare numbers are read in it.
    example : str
        A valid value, quoted in error messages ("4.5 mm").
    angular : bool
        True if a value with a unit must name an angle unit (angles and
        rotational speeds: Pint treats the radian as dimensionless).
    """

    name: str
    si_unit: str
    example: str
    angular: bool = False


DIMENSIONS: dict[str, Dimension] = {
    d.name.replace(" ", "_"): d
    for d in (
        Dimension("dimensionless", "", "0.3"),
        Dimension("length", "m", "4.5 mm"),
        Dimension("mass", "kg", "15 kg"),
        Dimension("time", "s", "2e-5 s"),
        Dimension("frequency", "1/s", "0.5 1/s"),
        Dimension("angle", "rad", "13 deg", angular=True),
        Dimension("angular velocity", "rad/s", "20000 rpm", angular=True),
        Dimension("angular acceleration", "rad/s^2", "500 rpm/s", angular=True),
        Dimension("temperature", "K", "40 degC"),
        Dimension("viscosity", "Pa s", "30 cP"),
        Dimension("pressure", "Pa", "206 GPa"),
        Dimension("pressure viscosity coefficient", "m^2/N", "2.2e-8 m^2/N"),
        Dimension("stiffness", "N/m", "1.8e8 N/m"),
        Dimension("damping", "N s/m", "2.38e5 N s/m"),
        Dimension("torsional stiffness", "N m/rad", "1e6 N m/rad"),
        Dimension("torsional damping", "N m s/rad", "50 N m s/rad"),
        Dimension("torque", "N m", "5000 N m"),
        Dimension("moment of inertia", "kg m^2", "0.23 kg m^2"),
        Dimension("density", "kg/m^3", "7850 kg/m^3"),
        Dimension("thermal conductivity", "W/(m K)", "46.47 W/(m K)"),
        Dimension("specific heat", "J/(kg K)", "481.48 J/(kg K)"),
        Dimension("expansion coefficient", "1/K", "1.16e-5 1/K"),
    )
}
"""Named dimensions accepted by :func:`parse_quantity`, keyed by name with
underscores (``"angular_velocity"``)."""

_ANGLE_UNITS = frozenset({"radian", "degree", "turn", "revolution", "arcminute", "arcsecond"})
_NUMBER_THEN_UNIT = re.compile(
    r"^\s*(?P<number>[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)\s*(?P<unit>.*?)\s*$"
)
# Pint raises these (and a few Python errors from its tokenizer) for strings it
# cannot read as units.
_PARSE_ERRORS = (pint.errors.PintError, ValueError, TypeError, SyntaxError, tokenize.TokenError)


def describe_value(value: Any) -> str:
    """The value as written, for messages: strings quoted, long lists cut."""
    if isinstance(value, str):
        return f'"{value}"'
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _dimension(dimension_or_unit: str) -> Dimension:
    key = dimension_or_unit.strip().replace(" ", "_")
    if key in DIMENSIONS:
        return DIMENSIONS[key]
    try:
        ureg.parse_units(dimension_or_unit)
    except _PARSE_ERRORS as err:
        raise ValueError(
            f"parse_quantity: {dimension_or_unit!r} is neither a dimension name "
            f"({', '.join(sorted(DIMENSIONS))}) nor a unit Pint knows: {err}"
        ) from None
    return Dimension(dimension_or_unit, dimension_or_unit, f"1 {dimension_or_unit}")


def _expected(dim: Dimension) -> str:
    if dim.name == "dimensionless":
        return "a dimensionless number, e.g. 0.3"
    if dim.name == dim.si_unit:  # a unit, not a named dimension
        return f'a quantity in {dim.si_unit} or compatible, e.g. "{dim.example}"'
    article = "an" if dim.name[0] in "aeiou" else "a"
    return f'{article} {dim.name}, e.g. "{dim.example}" (a bare number is read in {dim.si_unit})'


@functools.lru_cache(maxsize=512)
def _names_angle(unit: pint.Unit) -> bool:
    """True if the unit is built from an angle unit (deg, rad, rev, rpm, ...)."""
    root = ureg.Quantity(1.0, unit).to_root_units().units
    return any(name in _ANGLE_UNITS for name in root._units)


@functools.lru_cache(maxsize=512)
def _parse_units(text: str) -> pint.Unit:
    """Pint's parse_units, cached: sweeps re-read the same few units many times."""
    return ureg.parse_units(text)


@functools.lru_cache(maxsize=512)
def _conversion(unit: pint.Unit, target: pint.Unit) -> tuple[float, int, bool]:
    """(factor, integer divisor or 0, offset?) converting ``unit`` to ``target``."""
    factor = float(ureg.Quantity(1.0, unit).to(target).magnitude)
    offset = float(ureg.Quantity(0.0, unit).to(target).magnitude) != 0.0
    divisor = round(1.0 / factor) if 0.0 < abs(factor) < 1.0 else 0
    if divisor and abs(1.0 / factor - divisor) > 1e-9 * abs(divisor):
        divisor = 0
    return factor, divisor, offset


def _to_si(number: float, unit: pint.Unit, target: pint.Unit) -> float:
    """``number`` in ``unit`` converted to ``target``.

    A unit that is an integer fraction of the target (mm, um, cP) divides by
    that integer, so that "4.5 mm" gives 0.0045 exactly rather than Pint's
    4.5 * 0.001 = 0.0045000000000000005; offset units (degC, degF) convert
    through Pint.
    """
    factor, divisor, offset = _conversion(unit, target)
    if offset:
        return float(ureg.Quantity(number, unit).to(target).magnitude)
    return number / divisor if divisor else number * factor


def _parse_scalar(value: Any, dim: Dimension, key: str, source: str) -> float:
    def fail(problem: str) -> ConfigError:
        return ConfigError(problem, source=source, key=key, value=value)

    if isinstance(value, bool) or not isinstance(value, int | float | str | np.number):
        raise fail(f"expected {_expected(dim)}, got {describe_value(value)}")
    if not isinstance(value, str):
        number = float(value)
        if not math.isfinite(number):
            raise fail(f"expected a finite number, got {describe_value(value)}")
        return number

    match = _NUMBER_THEN_UNIT.match(value)
    if match is None:
        raise fail(
            f'cannot read {describe_value(value)}: write a number then a unit, '
            f"expected {_expected(dim)}"
        )
    number = float(match["number"])
    unit_text = match["unit"]
    if not unit_text:
        return number  # a number in a string: SI, like a bare number
    try:
        unit = _parse_units(unit_text)
    except _PARSE_ERRORS:
        raise fail(
            f"cannot read the unit {unit_text!r} of {describe_value(value)}: "
            f"expected {_expected(dim)}"
        ) from None
    target = _parse_units(dim.si_unit) if dim.si_unit else ureg.dimensionless
    if unit.dimensionality != target.dimensionality:
        got = str(unit.dimensionality)
        raise fail(
            f"expected {_expected(dim)}, got {describe_value(value)}, "
            f"which has dimension {'[dimensionless]' if got == 'dimensionless' else got}"
        )
    if dim.angular and not _names_angle(unit):
        raise fail(
            f"expected {_expected(dim)}, got {describe_value(value)}: an angle or a "
            'rotational speed must name its angle unit ("deg", "rad", "rev", "rpm"); '
            'for revolutions per second write "rev/s", not "Hz"'
        )
    try:
        si = _to_si(number, unit, target)
    except _PARSE_ERRORS as err:  # e.g. an offset unit Pint cannot convert here
        raise fail(f"cannot convert {describe_value(value)} to {dim.si_unit}: {err}") from None
    if not math.isfinite(si):
        raise fail(f"expected a finite number, got {describe_value(value)}")
    return si


def _parse_nested(value: Any, dim: Dimension, key: str, source: str) -> Any:
    if isinstance(value, Sequence) and not isinstance(value, str):
        return [_parse_nested(v, dim, f"{key}[{i}]", source) for i, v in enumerate(value)]
    return _parse_scalar(value, dim, key, source)


def parse_quantity(
    value: Any, dimension_or_unit: str, *, key: str, source: str
) -> float | np.ndarray:
    """Convert a configuration value to SI.

    Parameters
    ----------
    value : float, int, str or list
        A bare number (already SI: m, kg, rad, rad/s, K, ...), a string with a
        number and a unit (``"4.5 mm"``, ``"40 degC"``, ``"20000 rpm"``), or a
        (nested, rectangular) list of those.
    dimension_or_unit : str
        A name from :data:`DIMENSIONS` (``"length"``, ``"viscosity"``,
        ``"angular_velocity"``, ...) or a unit string (``"N/m"``): the value is
        converted to the dimension's SI unit, or to that unit.
    key : str
        Dotted key path of the value, for messages.
    source : str
        File the value came from, for messages.

    Returns
    -------
    float or numpy.ndarray
        The value in SI units; an array of floats for a list.

    Raises
    ------
    ConfigError
        For an unreadable string, a unit of the wrong dimension, an angle or
        speed without an angle unit, a non-finite number or a non-rectangular
        list; the message names the key, the file, the value received and the
        expected dimension with an example.

    Examples
    --------
    >>> parse_quantity("30 cP", "viscosity", key="lubricant.viscosity", source="caes.toml")
    0.03
    >>> round(parse_quantity("40 degC", "temperature", key="t", source="x.toml"), 2)
    313.15
    >>> round(parse_quantity("20000 rpm", "angular_velocity", key="s", source="x.toml"), 3)
    2094.395
    """
    dim = _dimension(dimension_or_unit)
    if isinstance(value, Sequence) and not isinstance(value, str):
        nested = _parse_nested(value, dim, key, source)
        try:
            return np.array(nested, dtype=float)
        except ValueError:
            raise ConfigError(
                f"expected a rectangular list of {dim.name} values, got {describe_value(value)}",
                source=source,
                key=key,
                value=value,
            ) from None
    return _parse_scalar(value, dim, key, source)


# ------------------------------------------------------------------ tables
@dataclass(frozen=True)
class Bound:
    """An interval of allowed SI values, shown in ``unit`` (``scale`` SI per unit).

    ``None`` leaves a side open-ended; ``*_inclusive`` say whether the end
    values are allowed.  ``Bound(0, 45 * pi / 180, True, False, "deg", pi / 180)``
    reads "in [0, 45) deg".
    """

    low: float | None = None
    high: float | None = None
    low_inclusive: bool = True
    high_inclusive: bool = True
    unit: str = ""
    scale: float = 1.0

    def contains(self, x: float) -> bool:
        if self.low is not None and (x < self.low or (x == self.low and not self.low_inclusive)):
            return False
        return self.high is None or x < self.high or (x == self.high and self.high_inclusive)

    def text(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        lo = None if self.low is None else f"{self.low / self.scale:g}"
        hi = None if self.high is None else f"{self.high / self.scale:g}"
        if hi is None:
            return f"{'>=' if self.low_inclusive else '>'} {lo}{unit}"
        if lo is None:
            return f"{'<=' if self.high_inclusive else '<'} {hi}{unit}"
        left, right = "[(" [not self.low_inclusive], "])"[not self.high_inclusive]
        return f"in {left}{lo}, {hi}{right}{unit}"


def positive(unit: str = "") -> Bound:
    """> 0."""
    return Bound(0.0, low_inclusive=False, unit=unit)


def nonnegative(unit: str = "") -> Bound:
    """>= 0."""
    return Bound(0.0, unit=unit)


def unknown_key_error(name: str, allowed: Sequence[str], path: str, source: str) -> ConfigError:
    """The error for key ``name`` of table ``path``, with the closest allowed key."""
    full = f"{path}.{name}" if path else str(name)
    match = difflib.get_close_matches(str(name), list(allowed), n=1)
    hint = f" — did you mean '{match[0]}'?" if match else ""
    where = f"in [{path}]" if path else "at the top level"
    return ConfigError(
        f"unknown key '{full}'{hint} The keys allowed {where} are: {', '.join(allowed)}",
        source=source,
        key=full,
        value=name,
    )


class TableReader:
    """A TOML table being read: its data, key path, allowed keys and file.

    Construction rejects unknown keys.  The typed getters (``quantity``,
    ``integer``, ``option``, ``boolean``, ``text``) return a default when the
    key is absent and raise ConfigError naming the key path, the file, the
    value received and what is allowed when it is wrong; without a default a
    key is required.  ``tree`` is the table's branch of the schema's key tree
    (leaf None, table dict, array of tables a one-element list).
    """

    def __init__(self, data: Any, tree: Mapping[str, Any], path: str, source: str) -> None:
        self.path, self.source, self.tree = path, source, tree
        if not isinstance(data, Mapping):
            label = f"[{path}]" if path else "a configuration"
            raise ConfigError(
                f"{label} must be a table of keys ({', '.join(tree)}), got {describe_value(data)}",
                source=source,
                key=path,
                value=data,
            )
        for name in data:
            if name not in tree:
                raise unknown_key_error(name, list(tree), path, source)
        self.data = data

    def key(self, name: str) -> str:
        return f"{self.path}.{name}" if self.path else name

    def error(self, name: str, problem: str, value: Any = None) -> ConfigError:
        return ConfigError(problem, source=self.source, key=self.key(name), value=value)

    def has(self, name: str) -> bool:
        return name in self.data

    def get(self, name: str, expect: str) -> Any:
        """The value as written; ConfigError if missing (``expect`` says what to give)."""
        if name not in self.data:
            raise self.error(name, f"missing required key '{self.key(name)}': give {expect}")
        value = self.data[name]
        if value is None:
            raise self.error(name, f"{name} is None: remove the key or give {expect}", value)
        return value

    def parse(self, raw: Any, dimension: str, name: str, index: int | None = None) -> Any:
        """:func:`parse_quantity` of ``raw``, the value of key ``name`` (its item ``index``
        if given), its errors naming that key and this table's file."""
        key = self.key(name) if index is None else f"{self.key(name)}[{index}]"
        return parse_quantity(raw, dimension, key=key, source=self.source)

    def quantity(self, name: str, dimension: str, default: Any = _REQUIRED,
                 bound: Bound | None = None) -> Any:
        if name not in self.data and default is not _REQUIRED:
            return default
        dim = _dimension(dimension)
        raw = self.get(name, _expected(dim))
        value = self.parse(raw, dimension, name)
        if isinstance(value, np.ndarray):
            raise self.error(name, f"{name} must be a single {dim.name}, got a list "
                             f"{describe_value(raw)}", raw)
        if bound is not None:
            self.check(name, value, bound, raw)
        return value

    def check(self, name: str, value: float, bound: Bound, raw: Any, why: str = "") -> None:
        """ConfigError unless ``value`` (read from ``raw``) is within ``bound``."""
        if bound.contains(value):
            return
        got = describe_value(raw)
        shown = f"{value / bound.scale:.6g}{' ' + bound.unit if bound.unit else ''}"
        if isinstance(raw, str) and " ".join(raw.split()) != shown:
            got += f" (= {shown})"
        raise self.error(name, f"{name} must be {bound.text()}, got {got}{why}", raw)

    def integer(self, name: str, default: Any = _REQUIRED, minimum: int = 1,
                maximum: int | None = None) -> int:
        if name not in self.data and default is not _REQUIRED:
            return default
        allowed = f">= {minimum}" if maximum is None else f">= {minimum} and <= {maximum}"
        raw = self.get(name, f"an integer {allowed}")
        if isinstance(raw, bool) or not isinstance(raw, int | np.integer) or raw < minimum or (
                maximum is not None and raw > maximum):
            why = "" if maximum is None or not isinstance(raw, int) or raw <= maximum else (
                ": larger values would need more memory or time than is sensible")
            raise self.error(name, f"{name} must be an integer {allowed}, "
                             f"got {describe_value(raw)}{why}", raw)
        return int(raw)

    def option(self, name: str, choices: Sequence[str], default: str) -> str:
        raw = self.data.get(name, default)
        if isinstance(raw, str) and raw in choices:
            return raw
        listed = ", ".join(f'"{c}"' for c in choices)
        close = difflib.get_close_matches(str(raw), list(choices), n=1)
        hint = f' — did you mean "{close[0]}"?' if close else ""
        raise self.error(name, f"{name} must be one of {listed}, got {describe_value(raw)}{hint}",
                         raw)

    def boolean(self, name: str, default: bool) -> bool:
        raw = self.data.get(name, default)
        if not isinstance(raw, bool):
            raise self.error(name, f"{name} must be true or false, got {describe_value(raw)}", raw)
        return raw

    def text(self, name: str, default: str) -> str:
        raw = self.data.get(name, default)
        if not isinstance(raw, str):
            raise self.error(name, f"{name} must be a string, got {describe_value(raw)}", raw)
        return raw

    def table(self, name: str, required_keys: str | None = None) -> TableReader | None:
        """The sub-table ``name``; None if absent, ConfigError if absent and required."""
        if name not in self.data:
            if required_keys is not None:
                raise self.error(name, f"missing required table [{self.key(name)}] "
                                 f"(required keys: {required_keys})")
            return None
        return TableReader(self.data[name], self.tree[name], self.key(name), self.source)

    def tables(self, name: str) -> list[TableReader]:
        raw = self.data.get(name, [])
        if isinstance(raw, Mapping) or isinstance(raw, str) or not isinstance(raw, Sequence):
            raise self.error(name, f"{name} must be a list of tables, e.g. [{{ node = 3, ... }}],"
                             f" got {describe_value(raw)}", raw)
        item_tree = self.tree[name][0]
        return [TableReader(v, item_tree, f"{self.key(name)}[{i}]", self.source)
                for i, v in enumerate(raw)]
