"""Exceptions raised by phfast.

``InvalidInputError`` is also a ``ValueError`` so that callers who already
catch ``ValueError`` keep working; every message names the offending value.
"""

from __future__ import annotations

__all__ = ["PhFastError", "InvalidInputError"]


class PhFastError(Exception):
    """Base class of every phfast exception."""


class InvalidInputError(PhFastError, ValueError):
    """An argument violates a precondition (NaN, wrong shape, coincident points...)."""
