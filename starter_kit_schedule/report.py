"""The campaign report as one self-contained HTML page (plus PNGs): the module that owns matplotlib.

Everything is read from the database and the run folders; images are embedded as data URIs, so
the page opens offline from disk, with no CDN. A campaign with no trials yet, or a stage whose
trials all failed, still renders, saying plainly what is missing.
"""

from __future__ import annotations

import base64
import html
import io
from datetime import datetime, timezone
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402

from starter_kit_schedule import history, search  # noqa: E402
from starter_kit_schedule.db import repo  # noqa: E402
from starter_kit_schedule.db.store import Store  # noqa: E402
from starter_kit_schedule.plan import plan_from_json  # noqa: E402
from starter_kit_schedule.states import StageStatus, TrialKind, TrialStatus  # noqa: E402
from starter_kit_schedule.status import mean_level, shown_status  # noqa: E402
from starter_kit_schedule.status import report as status_report  # noqa: E402

STYLE = """
body{font-family:system-ui,sans-serif;margin:24px;color:#222;max-width:1200px}
h1{margin-bottom:4px}h2{border-bottom:1px solid #ccc;padding-bottom:4px;margin-top:32px}
table{border-collapse:collapse;margin:8px 0;font-size:13px}td,th{border:1px solid #ddd;padding:4px 8px;text-align:left}
th{background:#f4f4f4}.missing{color:#a55;font-style:italic}.warn{color:#a60}img{max-width:100%;margin:6px 0}
.grid{display:flex;flex-wrap:wrap;gap:12px}.grid img{max-width:560px}.muted{color:#777}
"""


def figure_png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90, bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()


def _img(png: bytes, alt: str, section: str) -> str:
    b64 = base64.b64encode(png).decode()
    return f'<img src="data:image/png;base64,{b64}" alt="{html.escape(alt)}" data-section="{section}">'


def _table(headers: list[str], rows: list[list], cls: str = "") -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in headers)
    body = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in row) + "</tr>" for row in rows)
    return f'<table class="{cls}"><tr>{head}</tr>{body}</table>'


def _missing(text: str) -> str:
    return f'<p class="missing">{html.escape(text)}</p>'


def _fmt(v, spec=".3g") -> str:
    return "—" if v is None else format(v, spec)


def timeline_png(stages: list[dict]) -> bytes:
    fig, ax = plt.subplots(figsize=(8, 0.5 + 0.45 * len(stages)))
    colours = {StageStatus.PROMOTED: "#3a7", StageStatus.STOPPED: "#c55", StageStatus.ADVANCED: "#d93",
               StageStatus.RUNNING: "#58c", StageStatus.PENDING: "#bbb", StageStatus.SKIPPED: "#eee"}
    left = 0.0
    for i, s in enumerate(stages):
        width = s["spent_s"] / 60
        ax.barh(i, max(width, 0.05), left=left, color=colours.get(s["status"], "#999"))
        ax.text(left + max(width, 0.05) + 0.1, i, f"{s['name']}: {s['status']} ({width:.1f} min)", va="center",
                fontsize=8)
        left += width
    ax.set_yticks([])
    ax.set_xlabel("campaign time spent, min")
    ax.set_title("curriculum timeline")
    return figure_png(fig)


def curves_png(stage_name: str, curves: dict[int, list[tuple[int, float]]], champion_trial: int | None,
               metric: str) -> bytes:
    fig, ax = plt.subplots(figsize=(6, 3.2))
    for trial_id, pts in curves.items():
        xs, ys = zip(*pts)
        best = trial_id == champion_trial
        ax.plot(xs, ys, marker="o", lw=2.5 if best else 1, color="#d62" if best else None,
                label=f"trial {trial_id}" + (" (champion)" if best else ""), zorder=3 if best else 2)
    ax.set_xlabel("env steps")
    ax.set_ylabel(f"held-out {metric}")
    ax.set_title(f"{stage_name}: learning curves")
    ax.legend(fontsize=7)
    return figure_png(fig)


def levels_png(stage_name: str, trials: list[dict]) -> bytes:
    """Terrain levels over training: each trial's mean level and its share of worlds on the top
    (official) level, at each checkpoint."""
    fig, (ax, top) = plt.subplots(1, 2, figsize=(9, 3.2))
    for t in trials:
        steps = [s for s, _ in t["levels"]]
        ax.plot(steps, [mean_level(c) for _, c in t["levels"]], marker="o", label=f"trial {t['id']}")
        top.plot(steps, [c[-1] / max(sum(c), 1) for _, c in t["levels"]], marker="o", label=f"trial {t['id']}")
    count = len(trials[0]["levels"][0][1])
    ax.set_ylim(-0.2, count - 0.8)
    ax.set_xlabel("env steps")
    ax.set_ylabel(f"mean level (0 … {count - 1})")
    top.set_ylim(0, 1)
    top.set_xlabel("env steps")
    top.set_ylabel("share on the top level")
    ax.set_title(f"{stage_name}: terrain levels")
    ax.legend(fontsize=7)
    return figure_png(fig)


def budget_png(budget_s: float, points: list[tuple[float, float]]) -> bytes:
    fig, ax = plt.subplots(figsize=(6, 3))
    if points:
        xs, ys = zip(*points)
        ax.step([0, *xs], [budget_s / 60, *[(budget_s - y) / 60 for y in ys]], where="post")
    ax.axhline(0, color="#c55", lw=0.8)
    ax.set_xlabel("trials finished")
    ax.set_ylabel("budget left, min")
    ax.set_title("budget burn-down")
    return figure_png(fig)


def trial_curves(s, camp) -> dict[str, dict[int, list[tuple[int, float]]]]:
    """Per stage, per trial: its held-out evaluations during training as (env steps, score)."""
    curves = {}
    for st in camp.stages:
        per_trial = {}
        for t in st.trials:
            if pts := [(e.checkpoint.env_steps, e.score) for e in repo.trial_evaluations(s, t.id)]:
                per_trial[t.id] = pts
        curves[st.name] = per_trial
    return curves


def build(store: Store, campaign_id: str | None, png_dir: Path | None = None,
          videos: dict[str, Path] | None = None) -> str:
    """The HTML page (a string); PNGs are also written to png_dir when given."""
    from reward_library.diff import diff
    from reward_library.library import load_variant

    r = status_report(store, campaign_id)
    campaign_id = r["campaign"]
    with store.session() as s:
        camp = repo.campaign(s, campaign_id)
        plan = plan_from_json(camp.plan)
        curves = trial_curves(s, camp)
        histories = {st.name: history.finished_trials(s, st) for st in camp.stages}
    pngs: dict[str, bytes] = {"timeline": timeline_png(r["stages"])}
    spent_by_trial, acc = [], 0.0
    for t in sorted((t for t in r["trials"] if t["wall_s"]), key=lambda t: t["id"]):
        acc += t["wall_s"]
        spent_by_trial.append((len(spent_by_trial) + 1, acc))
    pngs["budget"] = budget_png(r["budget_s"], spent_by_trial)
    parts = [f"<h1>Campaign {html.escape(campaign_id)}</h1>",
             f'<p class="muted">{html.escape(r["status"])} · mode {html.escape(r["mode"])} · budget '
             f'{r["budget_s"] / 3600:.2f} h, spent {r["spent_s"] / 60:.1f} min, left {r["left_s"] / 60:.1f} min · '
             f'generated {datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC</p>']
    parts.append('<section id="timeline"><h2>Curriculum timeline</h2>' + _img(pngs["timeline"], "timeline", "timeline")
                 + "</section>")
    parts.append('<section id="budget"><h2>Budget</h2>' + _img(pngs["budget"], "budget burn-down", "budget")
                 + "</section>")
    if r["warnings"]:
        parts.append('<section id="warnings"><h2>Warnings</h2><ul>' + "".join(
            f'<li class="warn">{html.escape(w)}</li>' for w in r["warnings"]) + "</ul></section>")
    previous_reward = None
    for st in r["stages"]:
        cfg = plan.stage(st["name"])
        sec = [f'<section class="stage" id="stage-{st["name"]}"><h2>Stage {html.escape(st["name"])} — '
               f'{html.escape(st["env_id"])} ({html.escape(st["status"])})</h2>']
        if st["decision"]:
            sec.append(f"<p>Decision: {html.escape(st['decision'])}</p>")
        trials = [t for t in r["trials"] if t["stage"] == st["name"]]
        champ = st["champion"]
        if not trials:
            sec.append(_missing("No trials yet." if st["status"] in (StageStatus.PENDING, StageStatus.RUNNING)
                                else "No trials ran."))
        else:
            sec.append(_table(["trial", "kind", "status", "score", "peak", "env steps", "time", "effective LR",
                               "params", "error"], [[
                t["id"], t["kind"], shown_status(t), _fmt(t["score"]), _fmt(t["peak"]) + (" ↘" if t["peak_then_decline"]
                                                                                      else ""),
                f"{(t['env_steps'] or 0):,}", "—" if not t["wall_s"] else f"{t['wall_s'] / 60:.1f} min",
                _fmt(t["effective_lr"], ".2e"), html.escape(", ".join(f"{k}={v:.3g}" if isinstance(v, float) else
                                                                      f"{k}={v}" for k, v in t["params"].items())),
                html.escape(t["error"] or "")] for t in trials]))
            if all(t["status"] == TrialStatus.FAILED for t in trials if t["kind"] != TrialKind.EXTERNAL):
                sec.append(_missing("Every trial of this stage failed: no learning curves and no champion."))
        if curves[st["name"]]:
            key = f"curves_{st['name']}"
            pngs[key] = curves_png(st["name"], curves[st["name"]], champ and champ["trial"], cfg.promotion.metric)
            sec.append(_img(pngs[key], f"learning curves of {st['name']}", "curves"))
        elif trials:
            sec.append(_missing("No held-out evaluations recorded yet."))
        if leveled := [t for t in trials if t["levels"]]:
            pngs[f"levels_{st['name']}"] = levels_png(st["name"], leveled)
            sec.append(_img(pngs[f"levels_{st['name']}"], f"terrain levels of {st['name']}", "levels"))
        study_pngs = {k: figure_png(f) for k, f in search.study_figures(cfg.search, histories[st["name"]]).items()}
        if study_pngs:
            sec.append('<div class="grid">' + "".join(
                _img(png, f"{name} of {st['name']}", "optuna") for name, png in study_pngs.items()) + "</div>")
            pngs.update({f"optuna_{st['name']}_{k}": v for k, v in study_pngs.items()})
        elif trials:
            sec.append(_missing("Optuna plots need at least two complete trials."))
        if champ:
            ev = champ["evaluation"] or {}
            rows = [["checkpoint", f'<a href="file://{html.escape(str(Path(champ["checkpoint"]).resolve()))}">'
                                   f'{html.escape(champ["checkpoint"])}</a>'],
                    ["trial", champ["trial"]], ["env steps", f"{champ['env_steps']:,}"],
                    [f"{ev.get('metric', 'score')} ({ev.get('kind', '')}, {ev.get('episodes', '?')} episodes)",
                     _fmt(ev.get("score"))], ["fall rate", _fmt(ev.get("fall_rate"))]]
            if ev.get("official"):
                o = ev["official"]
                rows.append(["official stage-1 score", f"mean {o['mean']:.2f} / {o['max_points']}, worst {o['worst']}"])
            if ev.get("course"):
                c = ev["course"]
                rows.append(["stage-2 points", f"mean {c['mean']:.1f} / {c['max_points']}, finish {c['finish_rate']:.0%}"])
                if c.get("item_rates"):
                    rows.append(["items earned (before voiding)", html.escape(", ".join(
                        f"{k.replace('_', ' ')} {v:.0%}" for k, v in c["item_rates"].items()))])
                if c.get("falls_by_element"):
                    rows.append(["falls and exits by where", html.escape(", ".join(
                        f"{k.replace('_', ' ')} {n}" for k, n in c["falls_by_element"].items()))])
            sec.append("<h3>Champion</h3>" + _table(["", ""], rows, "champion"))
            if videos and st["name"] in videos:
                b64 = base64.b64encode(Path(videos[st["name"]]).read_bytes()).decode()
                sec.append(f'<video controls width="480" data-section="video" src="data:video/mp4;base64,{b64}">'
                           "</video>")
        else:
            sec.append(_missing("No champion."))
        variant = load_variant(cfg.reward)
        if previous_reward is not None and previous_reward.name != variant.name:
            d = diff(previous_reward, variant)
            sec.append(f"<h3>Reward {html.escape(variant.reward_id)} vs {html.escape(previous_reward.name)}</h3>"
                       + _table(["term", "change", "weight", "effective / step"], [[
                           html.escape(row.key), row.change, f"{_fmt(row.a_weight, 'g')} → {_fmt(row.b_weight, 'g')}",
                           f"{_fmt(row.a_effective, '.3g')} → {_fmt(row.b_effective, '.3g')}"] for row in d.changed]))
        else:
            sec.append(f"<h3>Reward</h3><p>{html.escape(variant.reward_id)}</p>")
        previous_reward = variant
        parts.append("".join(sec) + "</section>")
    if png_dir is not None:
        png_dir.mkdir(parents=True, exist_ok=True)
        for name, png in pngs.items():
            (png_dir / f"{name}.png").write_bytes(png)
    return (f"<!doctype html><html><head><meta charset='utf-8'><title>Campaign {html.escape(campaign_id)}</title>"
            f"<style>{STYLE}</style></head><body>{''.join(parts)}</body></html>")
