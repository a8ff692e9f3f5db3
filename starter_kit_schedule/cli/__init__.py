"""The `automl` command line: the package that owns typer. One module per command group."""

from starter_kit_schedule.cli.common import app
from starter_kit_schedule.cli import campaign, lineage, probe, rewards, share, sim, training  # noqa: F401  (register their commands)

__all__ = ["app"]
