"""The technical-document draft (Markdown, figures beside it), built from the campaign record: the
curriculum, each stage's reward and its diff from the stage before, the hyperparameters found and
their importances, learning curves, evaluation tables, and each policy's lineage."""

from __future__ import annotations

from pathlib import Path

from reward_library.diff import diff
from reward_library.library import load_variant
from starter_kit_schedule import report as figures
from starter_kit_schedule import history, search
from starter_kit_schedule.db import repo
from starter_kit_schedule.plan import plan_from_json
from starter_kit_schedule.status import report as status_report
from starter_kit_schedule.trainer.lineage import lineage

SECTIONS = ("Summary", "Curriculum", "Rewards", "Hyperparameters", "Learning curves", "Evaluations",
            "Policies and lineage", "Video")


def _fmt(v, spec=".3g") -> str:
    return "—" if v is None else format(v, spec) if isinstance(v, (int, float)) else str(v)


def _table(headers: list[str], rows: list[list]) -> list[str]:
    cell = lambda v: str(v).replace("|", "\\|").replace("\n", " ")  # noqa: E731
    return ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers),
            *("| " + " | ".join(cell(c) for c in row) + " |" for row in rows), ""]


def _evaluation_row(e) -> list:
    m = e.metrics or {}
    official = m.get("official") or {}
    course = m.get("course") or {}
    points = (f"{official['mean']:.2f} / {official['max_points']}" if official
              else f"{course['mean']:.1f} / {course['max_points']}" if course else "—")
    return [e.kind, e.env_id, e.episodes, f"{e.metric} {e.score:.3g}", points, _fmt(m.get("fall_rate")),
            m.get("simulator", "mujoco (not recorded)")]


def write_document(store, campaign_id: str, out_dir: Path, exports: dict[str, dict], clips: list) -> Path:
    """Write technical_document.md and figures/*.png into out_dir; return the document's path."""
    r = status_report(store, campaign_id)
    fig_dir = out_dir / "figures"
    fig_dir.mkdir(parents=True, exist_ok=True)

    def figure(name: str, png: bytes, alt: str) -> str:
        (fig_dir / f"{name}.png").write_bytes(png)
        return f"![{alt}](figures/{name}.png)"

    with store.session() as s:
        camp = repo.campaign(s, campaign_id)
        plan = plan_from_json(camp.plan)
        curves = figures.trial_curves(s, camp)
        histories = {st.name: history.finished_trials(s, st) for st in camp.stages}
        evaluations = {st.name: [_evaluation_row(e) for e in repo.checkpoint(s, st.champion_checkpoint_id).evaluations]
                       for st in camp.stages if st.champion_checkpoint_id}
    champions = {st["name"]: st["champion"] for st in r["stages"] if st["champion"]}
    md = [f"# Technical document (draft): campaign {campaign_id}", "",
          f"Plan `{plan.name}`, mode {r['mode']}, budget {r['budget_s'] / 3600:.2f} h, spent {r['spent_s'] / 3600:.2f} h; "
          f"status {r['status']}. Generated from the campaign record (`automl status {campaign_id} --json`).", ""]

    md += ["## Summary", ""] + _table(["stage", "env", "status", "champion (trial)", "held-out score", "simulator"], [
        [st["name"], st["env_id"], st["status"], _fmt(st["champion"] and st["champion"]["trial"]),
         _fmt(((st["champion"] or {}).get("evaluation") or {}).get("score")),
         (evaluations.get(st["name"]) or [["—"] * 7])[-1][6]] for st in r["stages"]])

    md += ["## Curriculum", "", figure("timeline", figures.timeline_png(r["stages"]), "curriculum timeline"), ""]
    md += _table(["#", "stage", "env", "difficulty", "steps / trial", "trials", "budget share", "warm start",
                  "promotion"], [
        [i + 1, st.name, st.env_id, _fmt(st.difficulty), f"{st.steps_per_trial:,}", st.trials, _fmt(st.budget_share),
         "—" if st.warm_start is None else f"× {st.warm_start.lr_multiplier:g} LR, {st.warm_start.schedule}",
         f"{st.promotion.metric} ≥ {st.promotion.threshold:g}, falls ≤ {st.promotion.max_fall_rate:g}"
         + (f", in {st.promotion.sim}" if st.promotion.sim else "")] for i, st in enumerate(plan.stages)])

    md += ["## Rewards", ""]
    previous = None
    for st in plan.stages:
        variant = load_variant(st.reward)
        md += [f"### {st.name}: `{variant.reward_id}`", "", variant.hypothesis or "(no hypothesis recorded)", ""]
        if previous is not None and previous.name != variant.name:
            changed = diff(previous, variant).changed
            md += [f"Changed from `{previous.name}`:", ""] + _table(["term", "change", "weight", "per step"], [
                [row.key, row.change, f"{_fmt(row.a_weight, 'g')} → {_fmt(row.b_weight, 'g')}",
                 f"{_fmt(row.a_effective)} → {_fmt(row.b_effective)}"] for row in changed])
        elif previous is not None:
            md += ["The same variant as the stage before.", ""]
        previous = variant

    md += ["## Hyperparameters", ""]
    for st in plan.stages:
        space = ", ".join(f"{k}: {p.kind}" + (f" [{p.low:g}, {p.high:g}]" if p.low is not None else "")
                          for k, p in st.search.items()) or "none searched (the plan's PPO settings)"
        champ = champions.get(st.name)
        found = next((t["params"] for t in r["trials"] if champ and t["id"] == champ["trial"]), None)
        importances = search.param_importances(st.search, histories[st.name])
        md += [f"### {st.name}", "", f"Search space: {space}.", "",
               f"Champion's parameters: {found if found else '—'}.", "",
               "Importances (Optuna, PED-ANOVA): " + (", ".join(f"{k} {v:.2f}" for k, v in importances.items()) if importances
                                           else "not available (fewer than two complete trials, or nothing varied)")
               + ".", ""]
        for key, fig in search.study_figures(st.search, histories[st.name]).items():
            md += [figure(f"optuna_{st.name}_{key}", figures.figure_png(fig), f"{key} of {st.name}"), ""]

    md += ["## Learning curves", ""]
    for st in plan.stages:
        if curves.get(st.name):
            champ = champions.get(st.name)
            md += [figure(f"curves_{st.name}", figures.curves_png(st.name, curves[st.name], champ and champ["trial"],
                                                                   st.promotion.metric), f"learning curves of {st.name}"), ""]
        else:
            md += [f"{st.name}: no held-out evaluations recorded.", ""]

    md += ["## Evaluations", ""]
    for name, rows in evaluations.items():
        md += [f"### {name}: the champion's evaluations", ""] + _table(
            ["kind", "env", "episodes", "score", "official points", "fall rate", "simulator"], rows)
    if not evaluations:
        md += ["No stage has a champion.", ""]

    md += ["## Policies and lineage", ""]
    for name, champ in champions.items():
        chain = lineage(champ["checkpoint"])
        md += [f"### {name}", "", f"Checkpoint `{champ['checkpoint']}` (trial {champ['trial']}, "
               f"{champ['env_steps']:,} env steps)" + (f"; the chain starts from: {chain.gap}" if chain.gap else
                                                        "; the chain starts from scratch") + ".", ""]
        md += _table(["leg", "reward", "seed", "env steps", "git"], [
            [i + 1, leg.reward_id, leg.seed, f"{leg.env_steps:,}", leg.git_revision] for i, leg in enumerate(chain.legs)])
        md += ["Exports (each loaded back with its own library and compared with the checkpoint):", ""] + _table(
            ["format", "file", "max abs action error"], [[fmt, info["file"], _fmt(info["max_action_error"], ".2g")]
                                                        for fmt, info in exports.get(name, {}).items()])

    md += ["## Video", "", "`video.mp4`: one clip per champion, captioned with the points the official scorer "
           "counts so far.", ""] + _table(["stage", "env", "simulator", "seconds", "points", "scored as"], [
        [c.stage, c.env_id, c.simulator, f"{c.seconds:.1f}", f"{c.points} / {c.max_points}", c.scored_as]
        for c in clips])
    path = out_dir / "technical_document.md"
    path.write_text("\n".join(md))
    return path
