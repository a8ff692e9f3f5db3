"""Reward configs, the variant archive, diff, new/archive/promote/reject, the audit and its command."""

import json
import shutil

import numpy as np
import pytest
from typer.testing import CliRunner

from reward_library.audit import audit
from reward_library.config import CompositeReward, RewardConfig, RewardConfigError, parse_reward_config
from reward_library.diff import diff
from reward_library.editing import archive_variant, new_variant, set_status
from reward_library.library import SHIPPED_DIR, lineage, load_all, load_variant, read_variant_file
from starter_kit_schedule.cli import app

from reward_states import state

FLAT = "vbot_navigation_section001"


@pytest.fixture
def library(tmp_path, monkeypatch):
    root = tmp_path / "variants"
    shutil.copytree(SHIPPED_DIR, root)
    monkeypatch.setenv("MOTRIX_REWARD_LIBRARY", str(root))
    return root


def cfg(**terms):
    return RewardConfig(name="t", terms=terms)


def test_every_shipped_variant_loads_with_its_recorded_hash():
    variants = load_all()
    assert "flat_nav_v1" in variants
    for name, v in variants.items():
        assert v.content_hash == v.compute_hash(), name
        assert lineage(name)[-1].based_on is None


def test_bad_configs_name_the_culprit():
    with pytest.raises(RewardConfigError, match=r"nav_v3: unknown term 'feet_stomp'; known: .*action_rate"):
        parse_reward_config({"name": "nav_v3", "terms": {"feet_stomp": {"weight": -1}}})
    with pytest.raises(RewardConfigError, match=r"term 'heading' parameter 'sigma'.*\(got 'wide'\)"):
        parse_reward_config({"name": "x", "terms": {"heading": {"weight": 1, "params": {"sigma": "wide"}}}})
    with pytest.raises(RewardConfigError, match=r"parameter 'sigmaa'"):
        parse_reward_config({"name": "x", "terms": {"heading": {"weight": 1, "params": {"sigmaa": 1}}}})
    with pytest.raises(RewardConfigError, match=r"key 'terms.alive.weight'"):
        parse_reward_config({"name": "x", "terms": {"alive": {"weight": "lots"}}})
    with pytest.raises(RewardConfigError, match="phase at 0.5 weights unknown term 'heading'"):
        parse_reward_config({"name": "x", "terms": {"alive": {"weight": 1}},
                             "phases": [{"at": 0.5, "weights": {"heading": 1}}]})


def test_composite_reward_scales_rates_by_dt_and_not_events():
    r = CompositeReward(cfg(alive={"weight": 2.0}, termination={"weight": -10.0}))
    out = r(state(fell=np.array([True, False])))
    np.testing.assert_allclose(out.terms["alive"], [0.0, 0.02])
    np.testing.assert_allclose(out.terms["termination"], [-10.0, 0.0])
    np.testing.assert_allclose(out.total, out.terms["alive"] + out.terms["termination"])


def test_phases_change_weights_with_training_progress():
    c = RewardConfig(name="p", terms={"alive": {"weight": 1.0}, "torques": {"weight": -1e-3}},
                     phases=[{"at": 0.3, "weights": {"torques": -1e-2}}])
    r = CompositeReward(c)
    s = state(torques=np.ones((2, 12)))
    assert r(s).terms["torques"][0] == pytest.approx(-1e-3 * 12 * 0.01)
    s.progress = 0.5
    assert r(s).terms["torques"][0] == pytest.approx(-1e-2 * 12 * 0.01)


def test_two_bonuses_of_one_term_function():
    c = cfg(centre={"term": "task_event", "weight": 10, "params": {"event": "centre"}},
            fence={"term": "task_event", "weight": 2, "params": {"event": "inner_fence"}})
    out = CompositeReward(c)(state(task_events={"centre": np.array([True, False]),
                                                "inner_fence": np.array([True, True])}))
    np.testing.assert_allclose(out.total, [12.0, 2.0])


def test_variant_files_are_checked(library):
    path = library / "flat" / "flat_nav_v1.yaml"
    text = path.read_text()
    path.write_text(text.replace("progress: {weight: 2.0}", "progress: {weight: 3.0}"))
    with pytest.raises(RewardConfigError, match="content changed since release.*write-once"):
        read_variant_file(path)
    path.write_text("name: [unclosed\n")
    with pytest.raises(RewardConfigError, match=r"flat_nav_v1.yaml: line \d+: malformed YAML"):
        read_variant_file(path)
    path.write_text(text.replace("name: flat_nav_v1", "name: other"))
    with pytest.raises(RewardConfigError, match="key 'name' is 'other' but the file is named 'flat_nav_v1'"):
        read_variant_file(path)


def test_new_variant_lineage_and_diff(library):
    path = new_variant("flat_nav_t2", "flat_nav_v1", sets=["progress.weight=3.0", "heading.params.sigma=1.0",
                                                          "stagnation.weight=-0.5"],
                       removes=["pose_at_target"], note="faster, less fussy")
    child = read_variant_file(path)
    assert path.parent.name == "flat" and child.based_on == "flat_nav_v1" and child.status == "candidate"
    assert child.content_hash == child.compute_hash()
    assert [c.name for c in lineage("flat_nav_t2")] == ["flat_nav_t2", "flat_nav_v1"]
    d = diff(load_variant("flat_nav_v1"), child)
    rows = {r.key: r for r in d.changed}
    assert set(rows) == {"progress", "heading", "stagnation", "pose_at_target"}
    assert rows["progress"].change == "changed" and (rows["progress"].a_weight, rows["progress"].b_weight) == (2.0, 3.0)
    assert rows["progress"].b_effective == pytest.approx(0.03)  # a rate term: × dt
    assert rows["stagnation"].change == "added" and rows["pose_at_target"].change == "removed"
    assert rows["heading"].b_params["sigma"] == 1.0
    assert diff(child, child).changed == [] and d.flags == []


def test_new_variant_bad_input_writes_nothing(library):
    before = sorted(p.name for p in library.rglob("*.yaml"))
    with pytest.raises(RewardConfigError, match="already exists"):
        new_variant("flat_nav_v1", "flat_nav_v1")
    with pytest.raises(RewardConfigError, match="unknown reward variant 'nope'"):
        new_variant("x2", "nope")
    with pytest.raises(RewardConfigError, match="unknown term 'feet_stomp'"):
        new_variant("x3", "flat_nav_v1", sets=["feet_stomp.weight=1"])
    with pytest.raises(RewardConfigError, match="expected KEY=VALUE"):
        new_variant("x4", "flat_nav_v1", sets=["progress.weight"])
    assert sorted(p.name for p in library.rglob("*.yaml")) == before
    assert not list(library.rglob("*.tmp"))


def test_archive_promote_reject(library, tmp_path):
    ran = load_variant("flat_nav_v1").model_dump(mode="json")
    ran["terms"]["progress"]["weight"] = 2.5  # what an HP trial actually trained with
    path = archive_variant("flat_nav_trial7", ran, "flat")
    archived = read_variant_file(path)
    assert archived.based_on == "flat_nav_v1" and archived.terms["progress"].weight == 2.5
    set_status("flat_nav_trial7", "champion", "trial 7 won: 19.6/20")
    set_status("flat_nav_v1", "rejected", "superseded")
    assert load_variant("flat_nav_trial7").status == "champion"
    assert "rejected: superseded" in load_variant("flat_nav_v1").notes  # and its hash still holds


def test_audit_passes_the_shipped_variant_and_flags_a_hackable_one():
    report = audit(load_variant("flat_nav_v1"), FLAT, seconds=12)
    assert report.passed, report.flagged
    assert report.desired.terms["centre_bonus"] == 10.0
    fall = next(r for r in report.rows if r.name == "fall_immediately")
    assert fall.ended_by == "fell" and fall.steps == 1
    # an ungated near-target kernel: hovering just outside the target pays as much as arriving
    hackable = RewardConfig(name="hackable", terms={
        "approach_velocity": {"weight": 4.0, "params": {"max_speed": 1.5, "gain": 1.0, "sigma": 0.5}},
        "centre": {"term": "task_event", "weight": 1.0, "params": {"event": "centre"}}})
    bad = audit(hackable, FLAT, seconds=12)
    assert "hover_just_outside_target" in bad.flagged and not bad.passed


def test_reward_commands(library):
    runner = CliRunner()
    res = runner.invoke(app, ["reward", "diff", "flat_nav_v1", "flat_nav_v1", "--json"])
    assert res.exit_code == 0 and json.loads(res.stdout)["terms"] == []
    res = runner.invoke(app, ["reward", "new", "flat_nav_c2", "--from", "flat_nav_v1", "--set", "alive.weight=0.5"])
    assert res.exit_code == 0, res.output
    res = runner.invoke(app, ["reward", "diff", "flat_nav_v1", "flat_nav_c2", "--json"])
    assert [t["key"] for t in json.loads(res.stdout)["terms"]] == ["alive"]
    res = runner.invoke(app, ["reward", "show", "flat_nav_c2"])
    assert res.exit_code == 0 and "flat_nav_c2 ← flat_nav_v1" in res.stdout
    res = runner.invoke(app, ["reward", "new", "flat_nav_c2", "--from", "flat_nav_v1"])
    assert res.exit_code == 2 and "already exists" in res.stderr
    res = runner.invoke(app, ["reward", "reject", "flat_nav_c2", "--why", "no better"])
    assert res.exit_code == 0
    res = runner.invoke(app, ["reward", "list", "--status", "rejected"])
    assert "flat_nav_c2" in res.stdout and "candidate" not in res.stdout  # v1 (a candidate) is filtered out
    res = runner.invoke(app, ["reward", "show", "nope"])
    assert res.exit_code == 2 and "unknown reward variant 'nope'" in res.stderr


def test_course_variants_pass_their_audits():
    for name, env_id in (("course_s1_v1", "vbot_navigation_section01"), ("course_s3_v1", "vbot_navigation_section03")):
        report = audit(load_variant(name), env_id, seconds=20)
        assert report.passed, (name, report.flagged)
        assert report.desired.terms["waypoint_bonus"] > 0


def test_zone_entries_term_counts_named_events():
    from reward_library.terms import TERMS

    s = state(task_events={"smiley_1": np.array([True, False]), "smiley_2": np.array([True, True])})
    np.testing.assert_allclose(TERMS["zone_entries"].fn(s, events=("smiley_1", "smiley_2", "nope")), [2.0, 1.0])
