"""A worker forked from the warm forkserver behaves as the subprocess it replaces: its own folder,
log and exit code. (How much sooner it starts is `automl bench cluster`'s to measure.)"""

import os

from starter_kit_schedule.warm_workers import WarmWorker


def test_a_forked_worker_runs_in_its_folder_writes_its_log_and_exits_with_its_code(tmp_path):
    usage = WarmWorker(["--bogus"], tmp_path / "a.log", dict(os.environ), cwd=tmp_path)
    assert usage.wait() == 2 and "usage:" in (tmp_path / "a.log").read_text()  # argparse's code and words
    run = tmp_path / "run"
    run.mkdir()
    worker = WarmWorker(["--db", "sqlite:///here.db", "--trial", "1"], run / "b.log", dict(os.environ), cwd=run)
    code = worker.wait()
    assert code == 1 and (run / "here.db").is_file()  # a relative path resolved in its own folder
    assert worker.poll() == 1
