"""The pydantic conventions all three packages share: frozen models that forbid unknown keys, and
the first validation error in the parts our one-line messages are made of.

It lives in starter_kit, the bottom layer, so that reward_library and starter_kit_schedule can
import it (nothing imports upwards).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel, ConfigDict, ValidationError


class Frozen(BaseModel):
    """Immutable; an unknown key is an error."""

    model_config = ConfigDict(frozen=True, extra="forbid")


class FrozenFinite(Frozen):
    """Frozen, and NaN or infinity is refused: both pass most bounds and would fail only deep inside
    training (a NaN weight makes every reward NaN)."""

    model_config = ConfigDict(allow_inf_nan=False)


@dataclass(frozen=True)
class FirstError:
    """The first problem pydantic found."""

    loc: tuple[int | str, ...]
    key: str  # loc, dotted ('' for the model as a whole)
    msg: str  # without the "Value error, " pydantic puts before a validator's own words
    type: str  # pydantic's error type, e.g. "extra_forbidden"
    input: Any

    def got(self, limit: int | None = None) -> str:
        """' (got <value>)', the value's repr cut to `limit` characters."""
        shown = repr(self.input)
        if limit is not None and len(shown) > limit:
            shown = shown[:limit - 3] + "..."
        return f" (got {shown})"

    def line(self, prefix: str = "", limit: int | None = None) -> str:
        """"key 'prefix.a.b': message (got value)"."""
        key = ".".join(p for p in (prefix, self.key) if p)
        return f"key {key!r}: {self.msg}{self.got(limit)}"


def first_error(err: ValidationError) -> FirstError:
    e = err.errors()[0]
    return FirstError(tuple(e["loc"]), ".".join(str(p) for p in e["loc"]), e["msg"].removeprefix("Value error, "),
                      e["type"], e.get("input"))
