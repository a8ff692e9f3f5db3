"""The `automl` command line: the package that owns typer. One module per command group."""

from starter_kit_schedule.cli.common import app
from starter_kit_schedule.cli import archive, calibrate, campaign, export, lineage, probe, rewards, share, sim, training  # noqa: F401  (register their commands)
from starter_kit_schedule.cli import reliability  # noqa: F401  (automl bench reliability)

# `automl --help` lists the commands by what a user does with them
PANELS = {
    "Campaigns (start one with --mode)": ("resume", "status", "promote", "checkpoints", "archive", "restore", "submit", "db"),
    "Train, evaluate, watch": ("train", "eval", "rank", "play", "probe"),
    "Policy tools": ("export", "lineage", "average", "symmetrize"),
    "The simulation and the rewards": ("env", "reward"),
    "Benchmarks": ("bench",),
}
_PANEL_OF = {name: panel for panel, names in PANELS.items() for name in names}
for _info in [*app.registered_commands, *app.registered_groups]:
    _info.rich_help_panel = _PANEL_OF[_info.name or _info.callback.__name__]

__all__ = ["app"]
