"""The shared docstring texts of gearrotor.docstrings: filled everywhere, errors named."""

import importlib
import inspect
import pkgutil
import re

import pytest

import gearrotor
from gearrotor.docstrings import fill_docstrings

PLACEHOLDER = re.compile(r"^\s*\{\w+\}\s*$", re.MULTILINE)


def _public_objects():
    for info in pkgutil.walk_packages(gearrotor.__path__, "gearrotor."):
        if info.name.endswith("__main__"):
            continue
        module = importlib.import_module(info.name)
        for name, obj in vars(module).items():
            if (inspect.isfunction(obj) or inspect.isclass(obj)) and \
                    getattr(obj, "__module__", None) == module.__name__:
                yield f"{module.__name__}.{name}", obj


def test_no_placeholder_left_in_any_docstring():
    """Every ``{name}`` line of every function and class of gearrotor has been filled in."""
    objects = dict(_public_objects())
    assert "gearrotor.geometry.kinematics.sliding_velocity" in objects
    left = [name for name, obj in objects.items()
            if obj.__doc__ and PLACEHOLDER.search(obj.__doc__)]
    assert left == []


def test_filled_text_is_indented_as_the_placeholder():
    """The shared Parameters section of the velocity functions stands at the docstring's indent."""
    from gearrotor.geometry.kinematics import entrainment_velocity, sliding_velocity

    for function in (sliding_velocity, entrainment_velocity):
        lines = function.__doc__.splitlines()
        start = lines.index("    Parameters")
        assert lines[start + 1] == "    ----------"
        assert lines[start + 2] == "    velocity_1, velocity_2 : float or array_like"
        assert lines[start + 3].startswith("        Surface velocities")


def test_placeholder_without_text_and_text_without_placeholder_are_errors():
    def speed_ratio(speed):
        """Ratio.

        {parameters}
        """

    with pytest.raises(ValueError, match=r"speed_ratio: placeholder \{parameters\}"):
        fill_docstrings(speed_ratio, notes="Notes")
    with pytest.raises(ValueError, match=r"\['notes'\] have no placeholder"):
        fill_docstrings(speed_ratio, parameters="Parameters", notes="Notes")
