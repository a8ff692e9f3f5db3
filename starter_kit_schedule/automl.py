"""`python starter_kit_schedule/automl.py --mode stage --budget-hours 12 --hp-trials 8`: the spelling
competitors already use; the same flags and subcommands as the `automl` console command."""

import sys
from pathlib import Path

if __package__ in (None, ""):  # run as a file: make the project importable
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from starter_kit_schedule.cli import app  # noqa: E402

if __name__ == "__main__":
    app()
