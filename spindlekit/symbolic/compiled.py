"""Numerical element matrices from generated source: what a derived element runs as (numpy only, no sympy).

:func:`spindlekit.symbolic.numeric` prints an element's matrices as a
Python module; :class:`NumericElement` compiles that text and evaluates it,
vectorised over elements. The text can be written to a file and committed,
and loaded again with :meth:`NumericElement.load`, so that a model
built on a derived element does not need sympy at run time.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

import numpy as np

from spindlekit.errors import ParameterError
from spindlekit.files import atomic_open

#: matrix name -> key the FE builder uses
BUILDER_KEYS = {"stiffness": "K", "mass": "M", "gyroscopic": "G", "geometric": "KG"}


class NumericElement:
    """An element's matrices as vectorised numpy functions.

    Parameters
    ----------
    source
        Text of a module that defines ``NAME``, ``DOFS``, ``ARGUMENTS``,
        ``MATRICES`` and one function per matrix (``stiffness(L, ...)``, ...)
        taking ``ARGUMENTS`` in order; :func:`spindlekit.symbolic.numeric`
        writes it.

    Examples
    --------
    >>> from spindlekit import symbolic
    >>> bar = symbolic.numeric(symbolic.bar())
    >>> bar.arguments
    ('L', 'EA', 'rhoA')
    >>> bar(L=[0.1, 0.2], EA=2.0e8, rhoA=7.8)["stiffness"][1]
    array([[ 1.e+09, -1.e+09],
           [-1.e+09,  1.e+09]])
    """

    def __init__(self, source: str):
        namespace: dict[str, Any] = {}
        exec(compile(source, "<spindlekit derived element>", "exec"), namespace)
        self.source = source
        self.name: str = namespace["NAME"]
        self.dofs: tuple[str, ...] = tuple(namespace["DOFS"])
        self.arguments: tuple[str, ...] = tuple(namespace["ARGUMENTS"])
        self.matrices: tuple[str, ...] = tuple(namespace["MATRICES"])
        self._functions = {m: namespace[m] for m in self.matrices}

    @classmethod
    def load(cls, path: str | Path) -> "NumericElement":
        """The element of a module file written by :meth:`write`."""
        return cls(Path(path).read_text())

    def write(self, path: str | Path) -> Path:
        """Write the module text to ``path`` (to commit it with a model); return the path."""
        path = Path(path)
        with atomic_open(path) as handle:
            handle.write(self.source)
        return path

    def __call__(self, **values: Any) -> dict[str, np.ndarray]:
        """Every matrix at the given argument values (arrays broadcast: shape ``s + (n, n)``)."""
        missing = [a for a in self.arguments if a not in values]
        unknown = sorted(set(values) - set(self.arguments))
        if missing or unknown:
            raise ParameterError(f"NumericElement '{self.name}': the arguments are {', '.join(self.arguments)}"
                                 + (f"; missing {', '.join(missing)}" if missing else "")
                                 + (f"; unknown {', '.join(unknown)}" if unknown else ""))
        args = [np.asarray(values[a], dtype=float) for a in self.arguments]
        for name, value in zip(self.arguments, args):
            if not np.all(np.isfinite(value)):
                raise ParameterError(f"NumericElement '{self.name}': argument '{name}' must be finite, "
                                     f"got {values[name]!r}")
        return {m: self._functions[m](*args) for m in self.matrices}

    def builder_matrices(self, values: Mapping[str, Any]) -> dict[str, np.ndarray]:
        """The matrices keyed as the FE builder names them (``K``, ``M``, ``G``, ``KG``)."""
        return {BUILDER_KEYS[m]: v for m, v in self(**values).items()}

    def __reduce__(self):
        # compiled functions do not pickle; the text does (parallel design studies ship components)
        return (type(self), (self.source,))

    def __repr__(self) -> str:
        return f"<NumericElement {self.name!r}: {', '.join(self.matrices)} of ({', '.join(self.arguments)})>"
