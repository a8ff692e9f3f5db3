"""The root typer app, the console, and the one-line handling of bad input (exit code 2)."""

from __future__ import annotations

import contextlib
import functools
import json
import math
import signal
import sys
import threading
from pathlib import Path
from typing import Callable

import typer
from typer._click.exceptions import ClickException, NoArgsIsHelpError
from typer.exceptions import Abort
from typer.core import TyperGroup
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

import starter_kit  # noqa: F401  (sets MUJOCO_GL before mujoco loads, registers env ids)
from starter_kit.threads import owned_cpus

class _OneLineUsageErrors(TyperGroup):
    """The root group: typer's own refusals (a missing or out-of-range option, an unknown command)
    as one line on stderr, exit code 2, like the project's bad-input errors; help stays help."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        try:
            rv = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except NoArgsIsHelpError as err:
            err.show()
            sys.exit(err.exit_code)
        except ClickException as err:
            ctx = getattr(err, "ctx", None)
            where = f"{ctx.command_path}: " if ctx is not None else ""
            hint = f" (see {ctx.command_path} --help)" if ctx is not None else ""
            typer.echo(f"error: {where}{one_line(err.format_message())}{hint}", err=True)
            sys.exit(err.exit_code)
        except Abort:
            typer.echo("aborted", err=True)
            sys.exit(1)
        sys.exit(rv if isinstance(rv, int) else 0)  # typer.Exit(n) comes back as n


app = typer.Typer(help="MotrixArena S1: simulate, train, evaluate and run AutoML campaigns.", no_args_is_help=True,
                  pretty_exceptions_enable=False, cls=_OneLineUsageErrors)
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


def fmt_levels(levels: list[tuple[int, list[int]]]) -> str:
    """A trial's latest terrain-level distribution: mean level of the top, worlds per level."""
    if not levels:
        return "—"
    from starter_kit_schedule.status import mean_level

    counts = levels[-1][1]
    return f"{mean_level(counts):.1f} / {len(counts) - 1} [{' '.join(map(str, counts))}]"


class UserError(Exception):
    """Bad input from the user: printed as one line, exit code 2."""


def bad_input_errors() -> tuple[type[Exception], ...]:
    """The project's documented error types, each meaning bad input: the one list user_errors maps.
    Imported when an error is met, so that loading the CLI does not import the scheduler's Optuna."""
    from reward_library.config import RewardConfigError
    from reward_library.yaml_files import YamlFileError
    from starter_kit.physics import PhysicsError
    from starter_kit.registry import EnvConfigError, UnknownEnvError
    from starter_kit.threads import CpuConfigError
    from starter_kit_schedule.archive import ArchiveError
    from starter_kit_schedule.db.store import StoreError
    from starter_kit_schedule.export import ExportError
    from starter_kit_schedule.plan import PlanError
    from starter_kit_schedule.campaign_setup import CampaignError
    from starter_kit_schedule.trainer.checkpoint import CheckpointError

    return (UserError, UnknownEnvError, EnvConfigError, RewardConfigError, YamlFileError, CheckpointError, PlanError,
            CampaignError, StoreError, PhysicsError, CpuConfigError, ExportError, ArchiveError, FileNotFoundError)


def one_line(err: BaseException) -> str:
    """An error's message on one line (a wrapped library message may span several)."""
    lines = [line.strip() for line in str(err).splitlines() if line.strip()]
    return "; ".join(lines) or type(err).__name__


def _refuse_non_finite(kwargs: dict) -> None:
    # click's float ranges let NaN through (every comparison with it is false), and inf reaches the work
    for name, value in kwargs.items():
        if isinstance(value, float) and not math.isfinite(value):
            raise UserError(f"--{name.rstrip('_').replace('_', '-')}: expected a finite number, got {value}")


def user_errors(fn: Callable) -> Callable:
    """Turn known bad-input errors into a one-line message on stderr and exit code 2; float options
    must be finite. Wraps every command that reads user input."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            _refuse_non_finite(kwargs)
            owned_cpus()  # a bad MOTRIX_CPUS is refused before any work, not where a pool is sized
            return fn(*args, **kwargs)
        except Exception as err:
            if not isinstance(err, bad_input_errors()):
                raise
            typer.echo(f"error: {one_line(err)}", err=True)
            raise typer.Exit(2) from None

    return wrapper


def read_json_object(path: Path, what: str) -> dict:
    """A JSON object from a file (a run folder's resolved_config.json); a missing, non-UTF-8, malformed
    or non-object file is a UserError that names it and `what` asked for it."""
    try:
        data = json.loads(Path(path).read_bytes().decode("utf-8"))
    except FileNotFoundError:
        raise UserError(f"{what}: no {Path(path).name} there ({path})") from None
    except OSError as err:
        raise UserError(f"{what}: cannot read {path} ({err.strerror or err})") from None
    except UnicodeDecodeError:
        raise UserError(f"{what}: {path} is not UTF-8 text") from None
    except ValueError as err:
        raise UserError(f"{what}: {path} is not valid JSON ({err})") from None
    if not isinstance(data, dict):
        raise UserError(f"{what}: {path} holds a JSON {type(data).__name__}, expected an object")
    return data


class StopRequest:
    """Set by the first SIGINT or SIGTERM while a long command runs; see stop_on_signals."""

    def __init__(self) -> None:
        self.signum: int | None = None

    @property
    def requested(self) -> bool:
        return self.signum is not None


@contextlib.contextmanager
def stop_on_signals(answer: str = "stopping at the next callback, saving a checkpoint"):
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
        typer.echo(f"{signal.Signals(signum).name}: {answer} (send it again to stop at once)", err=True)

    for sig in previous:
        signal.signal(sig, request)
    try:
        yield stop
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


DB_HELP = "campaign database URL (default: sqlite:///runs/automl.db, or $MOTRIX_DB)"


def open_store(db: str | None, readonly: bool = False, create: bool = False, campaign: str | None = None,
               none: str = "no campaign"):
    """The campaign database, opened only once the rest of the input is checked: read-only for
    commands that only look; only starting a campaign may create it. Where there is no database
    file, the campaign asked for (or `none`) is what the message leads with."""
    from starter_kit_schedule.db.store import NoDatabase, Store

    try:
        return Store(db, readonly=readonly, create=create)
    except NoDatabase as err:
        raise NoDatabase(f"{f'unknown campaign {campaign!r}' if campaign else none}: {err}") from None
