"""Argument checks the chaos indicators share (the estimators take plain numbers)."""


def check_integer(name: str, value, *, minimum: int = 1) -> int:
    """``value`` as an int, if it is a whole number >= ``minimum`` (not a bool).

    Raises
    ------
    ValueError
        ``"<name> must be an integer >= <minimum>, got <value>"``.

    Examples
    --------
    >>> check_integer("n_batches", 10.0, minimum=2)
    10
    """
    if isinstance(value, bool) or int(value) != value or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)
