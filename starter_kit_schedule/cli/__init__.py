"""The `automl` command line: the package that owns typer. One module per command group."""

from starter_kit_schedule.cli.common import app
from starter_kit_schedule.cli import calibrate, campaign, export, lineage, probe, rewards, share, sim, training  # noqa: F401  (register their commands)
from starter_kit_schedule.cli import reliability  # noqa: F401  (automl bench reliability)

__all__ = ["app"]
