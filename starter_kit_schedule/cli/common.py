"""The root typer app, the console, and the one-line handling of bad input (exit code 2)."""

from __future__ import annotations

import functools
import sys
from typing import Callable

import typer
from rich.console import Console

import starter_kit  # noqa: F401  (sets MUJOCO_GL before mujoco loads, registers env ids)

app = typer.Typer(help="MotrixArena S1: simulate, train, evaluate and run AutoML campaigns.", no_args_is_help=True,
                  pretty_exceptions_enable=False)
console = Console(width=None if sys.stdout.isatty() else 140)


class UserError(Exception):
    """Bad input from the user: printed as one line, exit code 2."""


def user_errors(fn: Callable) -> Callable:
    """Turn known bad-input errors into a one-line message on stderr and exit code 2."""
    from reward_library.config import RewardConfigError
    from starter_kit.registry import EnvConfigError, UnknownEnvError
    from starter_kit_schedule.trainer.checkpoint import CheckpointError

    known = (UserError, UnknownEnvError, EnvConfigError, RewardConfigError, CheckpointError, FileNotFoundError)

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except known as err:
            typer.echo(f"error: {err}", err=True)
            raise typer.Exit(2)

    return wrapper
