"""A stage's promotion rule names the engine its held-out evaluations run in."""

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
