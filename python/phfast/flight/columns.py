"""Column tables: a frozen dataclass of equal-length, read-only 1-D arrays
(float64, ``vehicle`` int64), the base of :class:`phfast.flight.setpoints.Setpoints`
and :class:`phfast.flight.spatial.Setpoints3`."""

from __future__ import annotations

from dataclasses import fields
from typing import ClassVar

import numpy as np
import numpy.typing as npt

from ..errors import InvalidInputError

__all__ = ["ColumnTable"]


class ColumnTable:
    """Mixin of a frozen dataclass whose fields are columns; ``COLUMN_ORDER``
    is the order of :meth:`columns` and :meth:`as_array`."""

    COLUMN_ORDER: ClassVar[tuple[str, ...]] = ()

    def __post_init__(self) -> None:
        n = None
        for f in fields(self):  # type: ignore[arg-type]
            dtype = np.int64 if f.name == "vehicle" else np.float64
            a = np.ascontiguousarray(getattr(self, f.name), dtype=dtype)
            if a.ndim != 1 or (n is not None and len(a) != n):
                raise InvalidInputError(f"{type(self).__name__}.{f.name} must be 1-D of the same length as t")
            n = len(a)
            a.setflags(write=False)
            object.__setattr__(self, f.name, a)

    def __len__(self) -> int:
        return len(getattr(self, "t"))

    def columns(self) -> dict[str, np.ndarray]:
        """The columns by name, in ``COLUMN_ORDER``."""
        return {c: getattr(self, c) for c in self.COLUMN_ORDER}

    def as_array(self) -> npt.NDArray[np.float64]:
        """``(n, len(COLUMN_ORDER))`` float64, columns in ``COLUMN_ORDER``."""
        return np.column_stack([getattr(self, c).astype(np.float64) for c in self.COLUMN_ORDER])
