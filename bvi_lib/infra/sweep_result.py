"""What a sweep returns: its rows (:class:`SweepResult`, lookup by parameters and a table view)
and the error naming the points that failed (:class:`SweepError`).  Knows no physics."""
from __future__ import annotations


class SweepError(RuntimeError):
    """Some points of a sweep failed twice; ``failures`` lists ``(params, error)``."""

    def __init__(self, message, failures):
        super().__init__(message)
        self.failures = failures


class SweepResult(list):
    """The rows of a :func:`sweep`: a list of ``{**params, "result": ...}``.

    Besides list access it finds a result by its parameters and turns the
    rows into a table, so that a notebook does not rebuild a dict keyed by
    parameter tuples for every study.

    Parameters
    ----------
    names : sequence of str
        The grid's parameter names, in order.
    """

    def __init__(self, names, rows=()):
        super().__init__(rows)
        self.names = tuple(names)

    def result(self, **params):
        """The result of the combination given by every parameter (by keyword).

        Raises
        ------
        KeyError
            If no row has these parameter values (the grid's values are listed).
        """
        if set(params) != set(self.names):
            raise TypeError(f"give every parameter of the sweep, {list(self.names)}; got {sorted(params)}")
        for row in self:
            if all(row[k] == v for k, v in params.items()):
                return row["result"]
        raise KeyError(f"no sweep row with {params}; values: "
                       + ", ".join(f"{n} in {self.values(n)}" for n in self.names))

    def values(self, name: str) -> list:
        """The distinct values of parameter `name`, in grid order."""
        if name not in self.names:
            raise KeyError(f"{name!r} is not a parameter of the sweep {list(self.names)}")
        return list(dict.fromkeys(row[name] for row in self))

    def frame(self, **fields):
        """The rows as a ``pandas.DataFrame``: one column per parameter and per field.

        Parameters
        ----------
        **fields : str or callable
            Column name -> attribute or key of each result (a ``str``), or a
            function of the result.

        Returns
        -------
        pandas.DataFrame
            ``len(self)`` rows; parameter columns first, in grid order.
        """
        def get(result, how):
            if callable(how):
                return how(result)
            return result[how] if isinstance(result, dict) else getattr(result, how)

        import pandas as pd              # imported when asked for: a sweep, a panel, a posterior need no pandas

        return pd.DataFrame([{**{n: row[n] for n in self.names},
                              **{col: get(row["result"], how) for col, how in fields.items()}} for row in self])
