"""The layering docs/architecture.md states, checked on the source: imports run one way, and each
third-party library with one job is imported by its owner only."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).parents[1]
PACKAGES = ("starter_kit", "reward_library", "starter_kit_schedule")
MAY_IMPORT = {"starter_kit": set(), "reward_library": {"starter_kit"},
              "starter_kit_schedule": {"starter_kit", "reward_library"}}  # besides itself
# library → the modules (paths under the root, or folders ending in /) that may import it
OWNERS = {
    "mujoco": ("starter_kit/",),
    "motrixsim": ("starter_kit/physics/motrix.py",),
    "optuna": ("starter_kit_schedule/search.py",),
    "ray": ("starter_kit_schedule/cluster.py",),
    "rsl_rl": ("starter_kit_schedule/trainer/trainer.py",),
    "sqlalchemy": ("starter_kit_schedule/db/",),
    "alembic": ("starter_kit_schedule/db/",),
    "onnx": ("starter_kit_schedule/export/onnx_export.py",),
    "onnxruntime": ("starter_kit_schedule/export/onnx_export.py",),
    "skrl": ("starter_kit_schedule/export/skrl_export.py",),
    "motrix_deploy": ("starter_kit_schedule/export/deploy_export.py",),
    "pymupdf": ("starter_kit_schedule/submission/pdf.py",),
    "markdown": ("starter_kit_schedule/submission/pdf.py",),
    "matplotlib": ("starter_kit_schedule/report.py",),
    "imageio": ("starter_kit/render.py",),
    "PIL": ("starter_kit/render.py",),
    "tensorboard": ("starter_kit_schedule/trainer/metrics.py",),
    "typer": ("starter_kit_schedule/cli/",),
    "rich": ("starter_kit_schedule/cli/",),
}


def _imports() -> list[tuple[str, str]]:
    """(module path, top-level name imported), for every import anywhere in the three packages."""
    out = []
    for package in PACKAGES:
        for path in (ROOT / package).rglob("*.py"):
            rel = path.relative_to(ROOT).as_posix()
            for node in ast.walk(ast.parse(path.read_text(), rel)):
                if isinstance(node, ast.Import):
                    out += [(rel, a.name.split(".")[0]) for a in node.names]
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    out.append((rel, node.module.split(".")[0]))
    return out


IMPORTS = _imports()


def test_imports_run_one_way():
    upward = [(path, name) for path, name in IMPORTS if name in PACKAGES
              and name != path.split("/")[0] and name not in MAY_IMPORT[path.split("/")[0]]]
    assert not upward, upward


def test_each_single_job_library_is_imported_by_its_owner_only():
    strays = [(path, name) for path, name in IMPORTS if name in OWNERS
              and not any(path == o or (o.endswith("/") and path.startswith(o)) for o in OWNERS[name])]
    assert not strays, strays


def test_the_check_sees_the_imports_it_guards():
    """A scan that found nothing would pass the two tests above for nothing."""
    seen = {name for _, name in IMPORTS}
    assert set(OWNERS) <= seen, set(OWNERS) - seen
    assert ("starter_kit_schedule/search.py", "optuna") in IMPORTS
