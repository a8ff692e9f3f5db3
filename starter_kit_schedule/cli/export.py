"""`automl export`: a checkpoint as a file other tools load — this project's weights-only copy, an
ONNX actor, the organisers' kit's skrl checkpoint, or a motrix-deploy artifact."""

from __future__ import annotations

from pathlib import Path

import typer

from starter_kit_schedule.cli.common import app, console, user_errors

FORMAT_HELP = ("pt: weights and metadata only (this project's own loaders); onnx: the actor, normaliser "
               "inside, on raw observations; skrl: the kit's skrl 2.1 best_agent.pt (actor, critic, scalers); "
               "motrix-deploy: a motrix-deploy/v1 artifact folder (manifest + ONNX)")


@app.command("export")
@user_errors
def export_cmd(
    checkpoint: Path = typer.Option(..., help="checkpoint file (.pt)"),
    out: Path = typer.Option(..., help="the file to write (a folder for motrix-deploy)"),
    fmt: str = typer.Option("pt", "--format", help=FORMAT_HELP),
    force: bool = typer.Option(False, "--force", help="replace --out if it exists (an artifact folder only by "
                                                      "an artifact)"),
    worlds: int = typer.Option(4, min=1, max=64, help="worlds recorded to check the export against the checkpoint"),
    steps: int = typer.Option(250, min=1, max=10000, help="control steps recorded in each world"),
) -> None:
    """Export a checkpoint. Every format but pt is loaded back with the other side's own library
    (onnxruntime, skrl, motrix-deploy) and its actions compared with the checkpoint's on
    observations recorded by running the policy in its env; the file is renamed into place only
    when they agree. Bad input is refused before anything is run or written."""
    from starter_kit_schedule.export import VerificationError, check_export, run_export

    plan = check_export(checkpoint, fmt, out, force)
    try:
        report = run_export(plan, worlds=worlds, steps=steps)
    except VerificationError as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(1) from None
    groups = " + ".join(f"{g} {n}" for g, n in report.inputs)
    console.print(f"wrote {report.path} ({report.size_bytes / 1024:.0f} KB, {report.fmt}): inputs {groups} = "
                  f"{sum(n for _, n in report.inputs)} numbers")
    if report.max_action_error is not None:
        value = ("" if report.max_value_error is None
                 else f", values {report.max_value_error:.2g}")
        console.print(f"checked against the checkpoint on {report.samples} recorded observations ({report.worlds} "
                      f"worlds × {report.steps} steps): max |Δ| actions {report.max_action_error:.2g}{value}")
    for note in report.notes:
        console.print(note)
