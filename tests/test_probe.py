"""The face-away probe: its spawns, its counts, and `automl probe`."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from starter_kit import make_env
from starter_kit_schedule.cli import app
from starter_kit_schedule.trainer.evaluate import collect_episodes, evaluate
from starter_kit_schedule.trainer.probe import probe_cell, probe_overrides
from starter_kit_schedule.trainer.trainer import train

from tiny_runs import tiny


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    return train(tiny(tmp_path_factory.mktemp("ckpt"))).checkpoint


@pytest.mark.parametrize("side, sign", [("left", 1.0), ("right", -1.0)])
def test_every_probe_spawn_faces_away_with_the_target_on_its_side(side, sign):
    overrides = probe_overrides(side, min_error=2.5, episode_seconds=0.05)
    env = make_env("vbot_navigation_section001", num_envs=16, seed=3, **overrides)
    ep = collect_episodes(env, lambda obs: np.zeros((16, 12)), episodes=32)
    signed = sign * ep.spawn_heading_error
    assert (signed >= 2.5 - 1e-6).all() and (signed <= np.pi + 1e-6).all()


def test_a_cell_counts_falls_and_dogs_lying_down_but_not_dogs_standing(checkpoint):
    result = evaluate(checkpoint, episodes=4, seed=0, env_overrides=probe_overrides("left", episode_seconds=0.3))
    assert not result.failures  # 0.3 s: nobody has fallen yet, nobody reached the centre
    stalled = result.missed_centre[0]
    cell = probe_cell(result.model_copy(update={
        "failures": [stalled.model_copy(update={"kind": "fell"})] * 2,
        "missed_centre": [stalled.model_copy(update={"final_base_height": h}) for h in (0.12, 0.19, 0.27, None)]}),
        "left")
    assert (cell.falls, cell.lying, cell.failures) == (2, 2, 4)
    assert (cell.side, cell.seed, cell.episodes) == ("left", 0, 4)


def test_cli_probe_compares_walkers_on_both_sides_of_each_seed(checkpoint, tmp_path):
    runner = CliRunner()
    args = ["probe", "--checkpoint", str(checkpoint), "--checkpoint", str(checkpoint), "--seed", "0", "--seed", "2",
            "--episodes", "2", "--seconds", "1"]
    res = runner.invoke(app, args + ["--json"])
    assert res.exit_code == 0, res.output
    cells = json.loads(res.stdout)["cells"]
    assert [(c["seed"], c["side"]) for c in cells] == [(0, "left"), (0, "right"), (2, "left"), (2, "right")] * 2
    assert cells[:4] == cells[4:]  # the same walker on the same episodes: deterministic
    assert all(c["failures"] == c["falls"] + c["lying"] <= 2 for c in cells)
    res = runner.invoke(app, args)
    assert res.exit_code == 0, res.output
    assert "failures in all" in res.stdout and "0 / right" in res.stdout


def test_cli_probe_refuses_a_bad_checkpoint_or_a_course_env_before_running_any(checkpoint, tmp_path):
    runner = CliRunner()
    bad = tmp_path / "bad.pt"
    bad.write_text("garbage")
    res = runner.invoke(app, ["probe", "--checkpoint", str(checkpoint), "--checkpoint", str(bad), "--episodes", "1"])
    assert res.exit_code == 2 and str(bad) in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert res.stdout == ""  # the good checkpoint was not probed first
    res = runner.invoke(app, ["probe", "--checkpoint", str(checkpoint), "--env", "vbot_navigation_section01"])
    assert res.exit_code == 2 and "vbot_navigation_section01" in res.stderr and "stage-1" in res.stderr


def test_cli_probe_runs_in_the_engine_asked_for(checkpoint, monkeypatch):
    from starter_kit_schedule.trainer import probe as probe_mod

    engines = []
    real = probe_mod.evaluate

    def spy(*args, env_overrides=None, **kwargs):
        engines.append(env_overrides.get("sim", {}).get("backend", "mujoco"))
        return real(*args, env_overrides=env_overrides, **kwargs)

    monkeypatch.setattr(probe_mod, "evaluate", spy)
    args = ["probe", "--checkpoint", str(checkpoint), "--seed", "0", "--episodes", "2", "--seconds", "1", "--json"]
    res = CliRunner().invoke(app, args + ["--sim", "motrixsim"])
    assert res.exit_code == 0, res.output
    assert engines == ["motrixsim", "motrixsim"] and len(json.loads(res.stdout)["cells"]) == 2
    res = CliRunner().invoke(app, args + ["--sim", "bullet"])
    assert res.exit_code == 2 and "--sim 'bullet'" in res.stderr and "motrixsim" in res.stderr


def test_the_probe_table_totals_each_column_apart_even_for_one_walker_twice():
    from rich.console import Console

    from starter_kit_schedule.cli.probe import _probe_table
    from starter_kit_schedule.trainer.probe import ProbeCell

    def cells(falls, times):
        return [ProbeCell(checkpoint="a.pt", seed=7, side=side, episodes=1000, falls=f, lying=1,
                          reach_centre_rate=1.0, time_to_centre_mean=t)
                for side, f, t in zip(("left", "right"), falls, times)]

    console = Console(width=200, record=True)
    console.print(_probe_table([cells((2, 0), (7.0, 7.2)), cells((5, 3), (None, None))], ["a.pt", "a.pt"]))
    text = console.export_text()
    assert "2 + 1" in text and "3 + 1" in text
    totals = next(line for line in text.splitlines() if "failures in all" in line)
    assert "4 of 2000" in totals and "10 of 2000" in totals
    times = next(line for line in text.splitlines() if "time to centre" in line)
    assert "7.10 s" in times and "—" in times
