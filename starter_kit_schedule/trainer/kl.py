"""The KL divergence of each PPO mini-batch, read where rsl-rl's adaptive schedule computes it.

Why: rsl-rl logs the learning rate its KL-bounded schedule sets, not the KL that set it. A run whose LR
sits on the 1e-5 floor (course-10's section 2 with a 0.11 action std) cannot tell "every update past
the bound" from "the bound reached once"; these two numbers can.
"""

from __future__ import annotations

import torch


class KlRecorder:
    """Wraps an actor's `get_kl_divergence` (PPO calls it once per mini-batch under the adaptive
    schedule) and keeps each call's mean until `flush`."""

    def __init__(self, actor: torch.nn.Module, desired_kl: float | None):
        self.desired_kl = desired_kl
        self._means: list[float] = []
        compute = actor.get_kl_divergence

        def recorded(old_params, new_params):
            kl = compute(old_params, new_params)
            self._means.append(float(kl.mean()))
            return kl

        actor.get_kl_divergence = recorded  # the instance's attribute: nothing in the model's state changes

    def flush(self) -> dict[str, float]:
        """The last update's mean KL and the share of its mini-batches past twice desired_kl (where the
        schedule cuts the LR by 1.5); empty when nothing was computed (a fixed schedule)."""
        means, self._means = self._means, []
        if not means:
            return {}
        out = {"kl_mean": sum(means) / len(means)}
        if self.desired_kl is not None:
            out["kl_over_bound"] = sum(m > 2.0 * self.desired_kl for m in means) / len(means)
        return out
