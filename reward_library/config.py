"""RewardConfig: a named, versioned set of weighted terms, and the reward function it builds."""

from __future__ import annotations

import hashlib
import json
from typing import Any, Literal

import numpy as np
from pydantic import Field, ValidationError, model_validator

from reward_library.terms import TERMS, known_terms
from starter_kit.state import RewardOutput, StepState
from starter_kit.validation import FrozenFinite, first_error

Status = Literal["candidate", "champion", "rejected"]


class TermWeight(FrozenFinite):
    """One configured term. The key names it; `term` picks the function when the key differs
    (e.g. two bonuses `centre_bonus` and `fence_bonus`, both `task_event`)."""

    weight: float
    term: str | None = None
    params: dict[str, Any] = {}

    def term_of(self, key: str) -> str:
        return self.term or key


class Phase(FrozenFinite):
    """From training progress `at` on, these weights replace the base ones (e.g. stand → walk)."""

    at: float = Field(ge=0, le=1)
    weights: dict[str, float]


class RewardConfigError(ValueError):
    """A reward config that does not fit the term table; the message names the culprit."""


class RewardConfig(FrozenFinite):
    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_.-]+$")
    based_on: str | None = None
    status: Status = "candidate"
    hypothesis: str = ""
    notes: str = ""
    tags: tuple[str, ...] = ()
    envs: tuple[str, ...] = ()
    scale_by_dt: bool = Field(True, description="rate terms pay weight × value × dt")
    clip_negative: bool = Field(False, description="floor the per-step total at 0")
    terms: dict[str, TermWeight]
    phases: tuple[Phase, ...] = ()
    content_hash: str | None = Field(None, description="recorded hash of the reward-defining content")

    @model_validator(mode="after")
    def _check_terms(self) -> "RewardConfig":
        for key, tw in self.terms.items():
            term_name = tw.term_of(key)
            if term_name not in TERMS:
                raise ValueError(f"{self.name}: unknown term {term_name!r}; known: {', '.join(known_terms())}")
            try:
                TERMS[term_name].params.model_validate(tw.params)
            except ValidationError as err:
                e = first_error(err)
                raise ValueError(f"{self.name}: term {key!r} parameter {e.key!r}: {e.msg}{e.got()}") from None
        for phase in self.phases:
            for term_name in phase.weights:
                if term_name not in self.terms:
                    raise ValueError(f"{self.name}: phase at {phase.at} weights unknown term {term_name!r}; "
                                     f"configured: {', '.join(self.terms)}")
        ats = [p.at for p in self.phases]
        if ats != sorted(ats):
            raise ValueError(f"{self.name}: phases must be in increasing 'at' order, got {ats}")
        return self

    def defining_content(self) -> dict:
        """What the reward *is*: everything but status, notes, tags and the hash itself."""
        return self.model_dump(mode="json", exclude={"status", "notes", "hypothesis", "tags", "content_hash"})

    def compute_hash(self) -> str:
        blob = json.dumps(self.defining_content(), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]

    @property
    def reward_id(self) -> str:
        """name@hash: what checkpoints and trials record."""
        return f"{self.name}@{self.compute_hash()}"

    def weights_at(self, progress: float) -> dict[str, float]:
        weights = {k: tw.weight for k, tw in self.terms.items()}
        for phase in self.phases:
            if progress >= phase.at:
                weights.update(phase.weights)
        return weights

    def effective_weight(self, term_name: str, dt: float, progress: float = 0.0) -> float:
        """Weight per control step: × dt for rate terms when scale_by_dt."""
        w = self.weights_at(progress)[term_name]
        kind = TERMS[self.terms[term_name].term_of(term_name)].kind
        return w * dt if (self.scale_by_dt and kind == "rate") else w


def parse_reward_config(data: dict, source: str = "<dict>") -> RewardConfig:
    """Validate data as a RewardConfig; errors become one line naming the source and key."""
    try:
        return RewardConfig.model_validate(data)
    except ValidationError as err:
        e = first_error(err)
        raise RewardConfigError(f"{source}: {e.line()}" if e.key else f"{source}: {e.msg}") from None


class CompositeReward:
    """The RewardFn of a RewardConfig: Σ weight × term, with the per-term breakdown."""

    def __init__(self, cfg: RewardConfig):
        self.cfg = cfg
        self._terms = []
        for key, tw in cfg.terms.items():
            term = TERMS[tw.term_of(key)]
            self._terms.append((key, term, term.params.model_validate(tw.params).model_dump()))

    @property
    def reward_id(self) -> str:
        return self.cfg.reward_id

    def __call__(self, s: StepState) -> RewardOutput:
        weights = self.cfg.weights_at(s.progress)
        contributions = {}
        for name, term, params in self._terms:
            scale = s.dt if (self.cfg.scale_by_dt and term.kind == "rate") else 1.0
            contributions[name] = (weights[name] * scale) * term.fn(s, **params)
        total = np.sum(list(contributions.values()), axis=0) if contributions else np.zeros(s.num_envs)
        if self.cfg.clip_negative:
            total = np.maximum(total, 0.0)
        return RewardOutput(total, contributions)
