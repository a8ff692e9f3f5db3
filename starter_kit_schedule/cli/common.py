"""The root typer app, the console, and the one-line handling of bad input (exit code 2)."""

from __future__ import annotations

import contextlib
import functools
import signal
import sys
import threading
from typing import Callable

import typer
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

import starter_kit  # noqa: F401  (sets MUJOCO_GL before mujoco loads, registers env ids)

app = typer.Typer(help="MotrixArena S1: simulate, train, evaluate and run AutoML campaigns.", no_args_is_help=True,
                  pretty_exceptions_enable=False)
console = Console(width=None if sys.stdout.isatty() else 140)


def progress_bar() -> Progress:
    """Tasks need the fields `rate` (the unit counted) and `extra` (a live figure, or "")."""
    return Progress(
        TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
        TextColumn("{task.fields[rate]}"), TextColumn("{task.fields[extra]}"), TimeElapsedColumn(),
        TextColumn("ETA"), TimeRemainingColumn(), console=console, transient=False,
    )


def fmt_seconds(seconds: float | None) -> str:
    """A duration for tables: minutes, hours past one hour, a dash where it was not measured."""
    if seconds is None:
        return "—"
    return f"{seconds / 3600:.2f} h" if seconds >= 3600 else f"{seconds / 60:.1f} min"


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


class StopRequest:
    """Set by the first SIGINT or SIGTERM while a long command runs; see stop_on_signals."""

    def __init__(self) -> None:
        self.signum: int | None = None

    @property
    def requested(self) -> bool:
        return self.signum is not None


@contextlib.contextmanager
def stop_on_signals():
    """Turn the first Ctrl-C or SIGTERM into a stop request that the command answers at its next
    callback (it saves and exits 128 + signal); a second one acts as usual. Why: a kill between
    checkpoints used to lose up to save_every iterations of training."""
    stop = StopRequest()
    if threading.current_thread() is not threading.main_thread():  # signals reach the main thread only
        yield stop
        return
    previous = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}

    def request(signum, frame):
        stop.signum = signum
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        typer.echo(f"{signal.Signals(signum).name}: stopping at the next callback, saving a checkpoint "
                   "(send it again to stop at once)", err=True)

    for sig in previous:
        signal.signal(sig, request)
    try:
        yield stop
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
