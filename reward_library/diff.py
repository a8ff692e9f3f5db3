"""Differences between two reward variants: terms added, removed and changed, flags, phases."""

from __future__ import annotations

from dataclasses import asdict, dataclass

from reward_library.config import RewardConfig

CONTROL_DT = 0.01  # the competition's control period; effective weights are per control step


@dataclass
class TermRow:
    key: str
    change: str  # added | removed | changed | same
    a_weight: float | None
    b_weight: float | None
    a_effective: float | None  # per control step: × dt for rate terms when scaled by dt
    b_effective: float | None
    a_params: dict | None
    b_params: dict | None
    a_term: str | None
    b_term: str | None


@dataclass
class FlagRow:
    flag: str
    a: object
    b: object


@dataclass
class RewardDiff:
    a: str
    b: str
    terms: list[TermRow]
    flags: list[FlagRow]

    @property
    def changed(self) -> list[TermRow]:
        return [r for r in self.terms if r.change != "same"]

    def to_json(self) -> dict:
        return {"a": self.a, "b": self.b, "terms": [asdict(r) for r in self.changed],
                "unchanged_terms": [r.key for r in self.terms if r.change == "same"],
                "flags": [asdict(f) for f in self.flags]}


def diff(a: RewardConfig, b: RewardConfig, dt: float = CONTROL_DT) -> RewardDiff:
    rows = []
    for key in list(a.terms) + [k for k in b.terms if k not in a.terms]:
        ta, tb = a.terms.get(key), b.terms.get(key)
        change = "added" if ta is None else "removed" if tb is None else (
            "same" if ta == tb and a.scale_by_dt == b.scale_by_dt else "changed")
        rows.append(TermRow(
            key=key, change=change,
            a_weight=None if ta is None else ta.weight, b_weight=None if tb is None else tb.weight,
            a_effective=None if ta is None else a.effective_weight(key, dt),
            b_effective=None if tb is None else b.effective_weight(key, dt),
            a_params=None if ta is None else dict(ta.params), b_params=None if tb is None else dict(tb.params),
            a_term=None if ta is None else ta.term_of(key), b_term=None if tb is None else tb.term_of(key),
        ))
    flags = [FlagRow(f, getattr(a, f), getattr(b, f)) for f in ("scale_by_dt", "clip_negative")
             if getattr(a, f) != getattr(b, f)]
    pa = [p.model_dump() for p in a.phases]
    pb = [p.model_dump() for p in b.phases]
    if pa != pb:
        flags.append(FlagRow("phases", pa, pb))
    return RewardDiff(a.name, b.name, rows, flags)
