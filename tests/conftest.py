import importlib
import sys
import tomllib
from importlib import metadata
from pathlib import Path

import pytest

import starter_kit  # noqa: F401  (registers gym ids, sets MUJOCO_GL)
from starter_kit import make_env

from helpers import FLAT


@pytest.fixture
def flat_env():
    return make_env(FLAT, num_envs=8, seed=0)


@pytest.fixture(scope="session")
def task_plugin(tmp_path_factory):
    """motrix-deploy finds tasks through entry points, which an editable install of the project
    declares (pyproject.toml). Where the installed metadata predates it, the same declaration is put
    on the import path as a stand-in distribution."""
    declared = tomllib.loads((Path(__file__).resolve().parents[1] / "pyproject.toml").read_text())["project"]["entry-points"]["motrix_deploy.tasks"]
    assert declared == {"motrix_s1_navigation/v1": "starter_kit_schedule.export.deploy_export:S1NavigationTask"}
    if any(e.name in declared for e in metadata.entry_points(group="motrix_deploy.tasks")):
        yield
        return
    folder = tmp_path_factory.mktemp("plugin")
    info = folder / "motrix_automl_task_plugin-0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: motrix-automl-task-plugin\nVersion: 0\n")
    lines = "".join(f"{name} = {target}\n" for name, target in declared.items())
    (info / "entry_points.txt").write_text(f"[motrix_deploy.tasks]\n{lines}")
    sys.path.insert(0, str(folder))
    importlib.invalidate_caches()
    yield
    sys.path.remove(str(folder))
    importlib.invalidate_caches()
