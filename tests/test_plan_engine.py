"""Plans: a promotion rule names the engine its held-out evaluations run in; warm-start rules reach the trial."""

from pathlib import Path

import pytest

from starter_kit_schedule.plan import Plan, Promotion, Stage


def stage(**kw):
    return Stage(name="flat", env_id="vbot_navigation_section01", reward="course_s1_v1", steps_per_trial=1000,
                 budget_share=1.0, difficulty=0.4, env_overrides={"sim": {"substeps": 2}}, **kw)


def test_promotion_sim_moves_every_held_out_evaluation_to_that_engine():
    judged = stage(promotion=Promotion(sim="motrixsim"))
    plan = Plan(name="p", stages=(judged,))
    assert plan.eval_env_overrides(judged) == {"sim": {"substeps": 2, "backend": "motrixsim"},
                                               "terrain": {"difficulty": 0.4}}
    assert plan.stage_env_overrides(judged) == {"sim": {"substeps": 2}, "terrain": {"difficulty": 0.4}}  # training
    plain = stage()
    assert Plan(name="p", stages=(plain,)).eval_env_overrides(plain) == {"sim": {"substeps": 2},
                                                                          "terrain": {"difficulty": 0.4}}


def test_a_warm_start_rule_warms_the_critic_and_resets_noise_but_a_retrain_does_not(tmp_path):
    from starter_kit_schedule.plan import WarmStartRule
    from starter_kit_schedule.trials import train_config
    rule = WarmStartRule(lr_multiplier=0.1, schedule="adaptive", critic_warmup_iterations=30, noise_std=0.2)
    st = stage(warm_start=rule)
    plan = Plan(name="p", stages=(st,))
    common = dict(seed=0, steps=1000, run_dir=tmp_path, deadline_s=None, warm_checkpoint=tmp_path / "c.pt",
                  warm_base_lr=1e-3)
    fresh = train_config(plan, st, {}, **common).warm_start
    assert (fresh.critic_warmup_iterations, fresh.noise_std, fresh.learning_rate) == (30, 0.2, 1e-4)
    again = train_config(plan, st, {}, retrain=True, **common).warm_start
    assert (again.critic_warmup_iterations, again.noise_std, again.learning_rate) == (0, None, 1e-3)


def test_a_leg_resets_the_action_std_in_its_own_round_only(tmp_path):
    from starter_kit_schedule.plan import LEG_KEY, ON_LEG_KEY, Leg
    from starter_kit_schedule.trials import train_config
    st = stage(legs=(Leg(steps=500), Leg(steps=500, noise_std=0.25)), promotion=Promotion(patience=2))
    plan = Plan(name="p", stages=(st,))
    common = dict(seed=0, steps=500, run_dir=tmp_path, deadline_s=None, warm_checkpoint=tmp_path / "c.pt",
                  warm_base_lr=1e-5, retrain=True)
    assert train_config(plan, st, {LEG_KEY: 1}, **common).warm_start.noise_std == 0.25
    assert train_config(plan, st, {LEG_KEY: 0}, **common).warm_start.noise_std is None
    assert train_config(plan, st, {ON_LEG_KEY: 1}, **common).warm_start.noise_std is None  # goes on, no reset


def test_a_leg_can_keep_its_champions_terrain_levels_and_a_leg_without_levels_may_not(tmp_path):
    from starter_kit_schedule.plan import LEG_KEY, ON_LEG_KEY, Leg, PlanError, check_train_configs
    from starter_kit_schedule.trials import train_config
    levels = {"terrain": {"levels": {"count": 3}}}
    st = stage(legs=(Leg(steps=500), Leg(steps=500, keep_levels=True)), promotion=Promotion(patience=2),
               train_overrides=levels)
    plan = Plan(name="p", stages=(st,))
    common = dict(seed=0, steps=500, run_dir=tmp_path, deadline_s=None, warm_checkpoint=tmp_path / "c.pt",
                  warm_base_lr=1e-5, retrain=True)
    assert train_config(plan, st, {LEG_KEY: 1}, **common).warm_start.keep_levels
    assert train_config(plan, st, {ON_LEG_KEY: 1}, **common).warm_start.keep_levels  # its retrains on too
    assert not train_config(plan, st, {LEG_KEY: 0}, **common).warm_start.keep_levels
    check_train_configs(plan, "p")
    flat = st.model_copy(update={"legs": (Leg(steps=500), Leg(steps=500, keep_levels=True,
                                                              train_overrides={"terrain": {"levels": None}}))})
    with pytest.raises(PlanError, match=r"stages.0.legs.1.keep_levels'.*without terrain levels"):
        check_train_configs(Plan(name="p", stages=(flat,)), "p")


@pytest.mark.parametrize("name", sorted(p.stem for p in (Path(__file__).parents[1] / "starter_kit_schedule" /
                                                          "plans").glob("*.yaml")))
def test_every_shipped_plan_passes_the_checks_a_campaign_runs(name):
    from starter_kit_schedule.plan import check_plan, load_plan
    check_plan(load_plan(name), name)  # references (initial checkpoints, rewards, envs) and every train config


def test_lr_at_is_the_saved_lr_and_a_distilled_students_is_its_teachers():
    """What a continuation goes on at: the checkpoint's saved optimizer LR; a distilled student's LR
    is its copying's, so PPO on from it goes on at its teacher's."""
    import json
    from types import SimpleNamespace as Row

    from starter_kit_schedule.trials import lr_at

    def ck(lr, trial, distill=None):
        return Row(meta={"learning_rate": lr, "train_config_json": json.dumps({"distill": distill})}, trial=trial)

    teacher = ck(2e-5, Row(warm_start_checkpoint=None, effective_lr=3e-4, params={}))
    student = ck(1e-3, Row(warm_start_checkpoint=teacher, effective_lr=1e-3, params={}), distill={"teacher": "t.pt"})
    assert lr_at(teacher) == 2e-5 and lr_at(student) == 2e-5
    assert lr_at(Row(meta={}, trial=Row(warm_start_checkpoint=None, effective_lr=None, params={"learning_rate": 4e-4}))) == 4e-4


def test_a_leg_restarts_the_lr_once_and_its_schedule_holds_for_the_retrains_on(tmp_path):
    """What legs 0-6 of course-6 lacked: they went on at the 1e-5 their champion was saved at, fixed."""
    from starter_kit_schedule.plan import LEG_KEY, ON_LEG_KEY, Leg
    from starter_kit_schedule.trials import train_config
    st = stage(legs=(Leg(steps=500), Leg(steps=500, learning_rate=1e-4, schedule="adaptive")),
               promotion=Promotion(patience=2))
    plan = Plan(name="p", stages=(st,))
    common = dict(seed=0, steps=500, run_dir=tmp_path, deadline_s=None, warm_checkpoint=tmp_path / "c.pt",
                  warm_base_lr=1e-5, retrain=True)
    first = train_config(plan, st, {LEG_KEY: 1, "learning_rate": 1e-5}, **common).warm_start
    assert (first.learning_rate, first.schedule) == (1e-4, "adaptive")
    on = train_config(plan, st, {ON_LEG_KEY: 1, "learning_rate": 3e-5}, **common).warm_start
    assert (on.learning_rate, on.schedule) == (3e-5, "adaptive")  # goes on where the leg's LR ended
    plain = train_config(plan, st, {LEG_KEY: 0, "learning_rate": 1e-5}, **common).warm_start
    assert (plain.learning_rate, plain.schedule) == (1e-5, "fixed")  # the stage's warm-start rule


@pytest.mark.parametrize("extra", [{"lr_multiplier": 0.5}, {"distill": True}])
def test_a_leg_learning_rate_refuses_a_second_way_to_set_it(extra):
    from pydantic import ValidationError

    from starter_kit_schedule.plan import Leg
    with pytest.raises(ValidationError, match="learning_rate"):
        Leg(learning_rate=1e-4, **extra)


def test_the_course_plan_climbs_the_right_hand_stairs_with_the_wider_clip_from_the_stairs_on():
    """The stairs stage's evaluations walk its own route under its control law, and every later
    stage keeps that law, so each warm start goes on under the actions it was trained with."""
    from starter_kit.registry import env_config
    from starter_kit_schedule.plan import load_plan

    plan = load_plan(Path(__file__).parents[1] / "starter_kit_schedule" / "plans" / "course.yaml")
    stairs = plan.stage("stairs")
    judged = env_config(stairs.env_id, **plan.eval_env_overrides(stairs))
    assert judged.control.action_clip == 2.0 and judged.sim.backend == "motrixsim"
    assert {w.x for w in judged.task.waypoints[:-1]} == {2.0}  # the right half, x in [-1, 5]
    names = [s.name for s in plan.stages]
    later = names[names.index("stairs"):]
    assert [env_config(plan.stage(n).env_id, **plan.stage_env_overrides(plan.stage(n))).control.action_clip
            for n in later] == [2.0] * len(later)
    assert env_config("vbot_navigation_section01", **plan.stage_env_overrides(plan.stage("section1"))
                      ).control.action_clip == 1.0


def test_the_long_course_follows_the_section_stages_routes_end_to_end():
    """One policy for the whole course walks the route each section's stage trained on."""
    from starter_kit.registry import env_config
    from starter_kit_schedule.plan import load_plan

    plan = load_plan(Path(__file__).parents[1] / "starter_kit_schedule" / "plans" / "course.yaml")
    route = lambda name: [(w.name, w.x, w.y, w.radius) for w in env_config(  # noqa: E731
        plan.stage(name).env_id, **plan.stage_env_overrides(plan.stage(name))).task.waypoints]
    assert route("long") == route("section1") + route("section2") + route("section3")
