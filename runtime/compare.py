"""``netspec compare RUN_DIR... -o report.html``: runs side by side in one self-contained page.

Each run folder is one ``netspec simulate`` output (``summary.json``, ``trajectories.npz``); its
scenario (named in the summary) gives the plant (body weight and mass) and the effort measure.
The page overlays, per % of the right leg's gait cycle (first cycle dropped, as the report),
the joint angles and pelvis tilt and the vertical ground force on the Schwartz 2008 normative
bands, the right muscles' activations on the EMG on-windows, and the inputs to the right
motoneurons (the paper's figure 8: CPG, reflex and balance, one row each); and a table of gait
figures (:func:`gait_figures`) with each run's difference from the first. A run without a full
gait cycle (none of at least :data:`MIN_STRIDE` after the first) is in the table, its fall time
saying why, but not in the per-cycle plots.
"""

from __future__ import annotations

import html
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from netspec.errors import Diagnostic, Location, SpecError
from netspec.fileio import atomic_write_text
from runtime.recorder import load_trajectory
from runtime.report import ANGLES, EMG, NORMS, _fmt, _png, average_over

#: antagonist pairs of the right leg whose co-contraction the table reports
PAIRS = (("tib_ant", "soleus"), ("tib_ant", "gastroc"), ("vasti", "hamstrings"), ("iliopsoas", "glut_max"))
COLORS = ("#222222", "#B23A48", "#4C9BE8", "#5DAE6B", "#E8A33D", "#7D6BA8", "#8C564B", "#17BECF")
#: for more runs than COLORS: matplotlib's tab20, the first run still black
MANY = ("#222222", "#1f77b4", "#aec7e8", "#ff7f0e", "#ffbb78", "#2ca02c", "#98df8a", "#d62728", "#ff9896", "#9467bd",
        "#c5b0d5", "#8c564b", "#c49c94", "#e377c2", "#f7b6d2", "#7f7f7f", "#c7c7c7", "#bcbd22", "#dbdb8d", "#17becf",
        "#9edae5")


def _color(i: int, n: int) -> str:
    """Run ``i`` of ``n``'s colour (distinct for up to 21 runs)."""
    palette = COLORS if n <= len(COLORS) else MANY
    return palette[i % len(palette)]
#: the figures of the table: key -> (label, unit)
FIGURES = {
    "speed": ("speed", "m/s"), "step_length": ("step length", "m"), "step_duration": ("step duration", "s"),
    "cadence": ("cadence", "steps/min"), "stance_right": ("stance fraction, right", ""),
    "stance_left": ("stance fraction, left", ""), "stance_asymmetry": ("stance asymmetry |L-R| / mean", "%"),
    "swing_knee_flexion": ("peak swing knee flexion, right", "deg"),
    "swing_knee_asymmetry": ("peak swing knee flexion, left - right", "deg"),
    "ankle_range": ("ankle range over the cycle, right", "deg"),
    **{f"cci_{a}_{b}": (f"co-contraction {a} / {b}, right", "%") for a, b in PAIRS},
    "cost_of_transport": ("metabolic cost of transport (Uchida 2016)", "J/(kg m)"),
    "fall_time": ("fall time", "s"), "cycles": ("gait cycles measured (right)", ""),
}


@dataclass
class Run:
    name: str
    folder: Path
    summary: dict
    data: dict
    weight: float
    mass: float
    uchida_terms: tuple[str, ...]


def _bad(msg: str, where: str, allowed: str = "", code: str = "bad-value") -> SpecError:
    return SpecError([Diagnostic(code, msg, Location(where), allowed)])


def load_run(folder: str | Path) -> Run:
    """A ``netspec simulate`` folder: its summary, trajectories and scenario's plant.

    Raises
    ------
    SpecError
        A folder without ``summary.json`` or ``trajectories.npz``, an unreadable one, or a summary
        whose scenario cannot be loaded (located at the summary).
    """
    from netspec.plant import load_plant
    from netspec.scenario import load_scenario, scenario_file

    f = Path(folder)
    spath = f / "summary.json"
    if not spath.is_file():
        raise _bad("no summary.json here", str(f), "a folder written by `netspec simulate --out`", "io-error")
    try:
        summary = json.loads(spath.read_text())
    except (OSError, ValueError) as exc:
        raise _bad(f"not a readable summary ({exc})", str(spath), "summary.json as `netspec simulate` writes it",
                   "io-error") from None
    if "scenario" not in summary or "heel_strikes" not in summary:
        raise _bad("the summary lacks its scenario or heel strikes", str(spath), "summary.json as `netspec simulate` "
                   "writes it", "missing-key")
    data, _ = load_trajectory(f, ("time", "q", "grf", "activation", "coordinates", "plant_muscles", "probes",
                                  "probe_names", "com"))
    scenario = Path(summary["scenario"])
    if not scenario.is_file():
        raise _bad(f"its scenario {summary['scenario']} does not exist (relative to this folder: "
                   f"{Path.cwd()})", str(spath), "run `netspec compare` from where the runs were simulated", "io-error")
    spec, base = load_scenario(scenario)
    plant = load_plant(scenario_file(spec, base, "plant"))
    uchida = tuple(m.name for m in spec.measures if getattr(m, "measure_type", None) == "uchida2016")
    return Run(f.name or str(f), f, summary, data, plant.weight, plant.mass, uchida)


#: the shortest stride taken as a gait cycle (s): a falling model's contact chatter makes
#: "heel strikes" tens of milliseconds apart; a human stride lasts about 1 s
MIN_STRIDE = 0.4


def _cycles(run: Run, side: str = "right") -> list[tuple[float, float]]:
    """The side's gait cycles, heel strike to heel strike, the first dropped (as the report and the
    gait summary do), and none shorter than :data:`MIN_STRIDE`."""
    s = run.summary["heel_strikes"].get(side, [])
    return [(a, b) for a, b in zip(s[1:-1], s[2:], strict=False) if b - a >= MIN_STRIDE]


def _average(run: Run, y: np.ndarray) -> np.ndarray:
    """``y`` averaged over the right leg's cycles, on 51 points of 0..100 %."""
    return average_over(run.data["time"], y, _cycles(run))


def _swing_knee(run: Run, side: str) -> float | None:
    """Peak knee flexion in swing (deg, positive flexion), mean over the side's cycles."""
    t, q, grf = run.data["time"], run.data["q"], run.data["grf"]
    names = list(run.data["coordinates"])
    suffix, col = ("_r", 1) if side == "right" else ("_l", 3)
    knee = -np.degrees(q[:, names.index(f"knee_angle{suffix}")])
    peaks = []
    for a, b in _cycles(run, side):
        m = (t >= a) & (t < b) & (grf[:, col] < 0.1 * run.weight)
        if m.any():
            peaks.append(float(knee[m].max()))
    return float(np.mean(peaks)) if peaks else None


def _stance(run: Run, side: str) -> float | None:
    t, grf = run.data["time"], run.data["grf"]
    col = 1 if side == "right" else 3
    fr = [float((grf[(t >= a) & (t < b), col] > 0.1 * run.weight).mean()) for a, b in _cycles(run, side)]
    return float(np.mean(fr)) if fr else None


def gait_figures(run: Run) -> dict[str, float | None]:
    """The table's figures for one run (:data:`FIGURES`); ``None`` where the run has no full
    gait cycle to measure them on. Cycles are the right leg's (left for its own figures), the
    first dropped and none shorter than :data:`MIN_STRIDE`; co-contraction is Falconer and Winter's ``2 sum(min(a, b)) / sum(a + b)`` of the
    right muscles' activations over those cycles (the whole run without them)."""
    s, d = run.summary, run.data
    t, q, act = d["time"], d["q"], d["activation"]
    names, muscles = list(d["coordinates"]), list(d["plant_muscles"])
    out: dict[str, float | None] = {k: None for k in FIGURES}
    out["speed"] = s.get("speed")
    cyc = _cycles(run)
    if cyc:  # from the cycles kept (the gait summary's count every heel strike)
        ia = np.searchsorted(t, [a for a, _ in cyc])
        ib = np.searchsorted(t, [b for _, b in cyc])
        com_x = d["com"][:, 0]
        out["step_length"] = float(np.mean(com_x[np.minimum(ib, len(t) - 1)] - com_x[ia])) / 2
        out["step_duration"] = float(np.mean([b - a for a, b in cyc])) / 2
        out["cadence"] = 60.0 / out["step_duration"]
    out["stance_right"], out["stance_left"] = _stance(run, "right"), _stance(run, "left")
    if out["stance_right"] is not None and out["stance_left"] is not None:
        mean = 0.5 * (out["stance_right"] + out["stance_left"])
        out["stance_asymmetry"] = 100.0 * abs(out["stance_left"] - out["stance_right"]) / mean
    kr, kl = _swing_knee(run, "right"), _swing_knee(run, "left")
    out["swing_knee_flexion"] = kr
    out["swing_knee_asymmetry"] = kl - kr if kr is not None and kl is not None else None
    if cyc:
        ankle = np.degrees(q[:, names.index("ankle_angle_r")])
        out["ankle_range"] = float(np.mean([np.ptp(ankle[(t >= a) & (t < b)]) for a, b in cyc]))
        window = (t >= cyc[0][0]) & (t < cyc[-1][1])
    else:
        window = np.ones(len(t), bool)
    for a, b in PAIRS:
        x, y = act[window, muscles.index(f"{a}_r")], act[window, muscles.index(f"{b}_r")]
        total = float(np.sum(x + y))
        out[f"cci_{a}_{b}"] = 200.0 * float(np.sum(np.minimum(x, y))) / total if total > 0 else None
    terms = (s.get("measures") or {}).get("terms", {})
    for name in run.uchida_terms:
        term = terms.get(name, {})
        if term.get("distance"):
            out["cost_of_transport"] = float(term["total"]) / (run.mass * float(term["distance"]))
    out["fall_time"] = s.get("fall_time")
    out["cycles"] = len(cyc)
    return out


def _label(run: Run) -> str:
    return html.escape(run.name)


def _plots(runs: list[Run]) -> list[tuple[str, str]]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    norms = json.loads((NORMS / "schwartz2008_normative_gait.json").read_text())["schwartz2008_free_speed"]
    emg = json.loads((NORMS / "emg_on_off_ong2019.json").read_text())["emg_on"]
    grid = np.linspace(0, 100, 51)
    cyc = [(i, r) for i, r in enumerate(runs) if _cycles(r)]
    images = []
    avg = _average

    fig, axes = plt.subplots(1, 5, figsize=(20, 3.4))
    for ax, (coord, (key, sign)) in zip(axes, ANGLES.items(), strict=False):
        band = norms[key]
        ax.fill_between(grid, band["norm_min"], band["norm_max"], color="#cccccc", alpha=0.6, label="Schwartz 2008")
        for i, r in cyc:
            y = sign * np.degrees(r.data["q"][:, list(r.data["coordinates"]).index(coord)])
            ax.plot(grid, avg(r, y), color=_color(i, len(runs)), lw=1.8, label=r.name)
        ax.set_title(f"{key.replace('_', ' ')} (deg)")
        ax.set_xlabel("% gait cycle (right)")
    ax = axes[4]
    band = norms["grf_norm_y"]
    ax.fill_between(grid, band["norm_min"], band["norm_max"], color="#cccccc", alpha=0.6)
    for i, r in cyc:
        ax.plot(grid, avg(r, r.data["grf"][:, 1] / r.weight), color=_color(i, len(runs)), lw=1.8)
    ax.set_title("vertical GRF, right (BW)")
    ax.set_xlabel("% gait cycle (right)")
    axes[0].legend(fontsize=8)
    images.append(("Joint angles, pelvis tilt and vertical ground force on the normative bands", _png(fig)))

    fig, axes = plt.subplots(1, 9, figsize=(20, 2.8), sharey=True)
    for ax, (m, key) in zip(axes, EMG.items(), strict=True):
        for a, b in emg.get(key, []):
            ax.axvspan(100 * a, 100 * b, color="#5DAE6B", alpha=0.2)
        for i, r in cyc:
            y = r.data["activation"][:, list(r.data["plant_muscles"]).index(f"{m}_r")]
            ax.plot(grid, avg(r, y), color=_color(i, len(runs)), lw=1.6)
        ax.set_title(m, fontsize=9)
        ax.set_ylim(0, 1)
    axes[0].set_ylabel("activation (right)")
    images.append(("Muscle activations, right (shaded: EMG on, Ong 2019 / Perry)", _png(fig)))

    fig, axes = plt.subplots(3, 9, figsize=(20, 7), sharex=True)
    for row, kind in enumerate(("cpg", "reflex", "balance")):
        for ax, m in zip(axes[row], EMG, strict=True):
            for i, r in cyc:
                pn = list(r.data["probe_names"])
                name = f"{m}_r.MN.{kind}"
                if name in pn:
                    ax.plot(grid, avg(r, r.data["probes"][:, pn.index(name)]), color=_color(i, len(runs)), lw=1.4)
            ax.axhline(0, color="k", lw=0.5)
            if row == 0:
                ax.set_title(m, fontsize=9)
        axes[row][0].set_ylabel(kind)
    images.append(("Inputs to the right motoneurons: CPG, reflexes, balance (the paper's figure 8)", _png(fig)))
    return images


def compare_html(runs: list[Run]) -> tuple[str, list[dict[str, float | None]]]:
    """The page's HTML and each run's gait figures."""
    figs = [gait_figures(r) for r in runs]
    head = "".join(f"<th style='color:{_color(i, len(runs))}'>{_label(r)}</th>" + ("<th>difference</th>" if i else "")
                   for i, r in enumerate(runs))
    rows = []
    for key, (label, unit) in FIGURES.items():
        cells = []
        for i, f in enumerate(figs):
            v, v0 = f[key], figs[0][key]
            cells.append(f"<td>{'-' if v is None else _fmt(float(v))}</td>")
            if i:
                cells.append(f"<td>{'-' if v is None or v0 is None else _fmt(float(v) - float(v0))}</td>")
        rows.append(f"<tr><th>{html.escape(label)}{f' ({unit})' if unit else ''}</th>{''.join(cells)}</tr>")
    missing = [r for r in runs if not _cycles(r)]
    note = ("<p>No full gait cycle, so not in the plots: " + ", ".join(
        f"{_label(r)} (fell at {_fmt(r.summary.get('fall_time'))} s)" if r.summary.get("fell") else _label(r)
        for r in missing) + ".</p>") if missing else ""
    sources = "".join(f"<li><b>{_label(r)}</b>: {html.escape(str(r.summary.get('scenario')))}, parameters "
                      f"{html.escape(str(r.summary.get('params')))}, network {html.escape(str(r.summary.get('network')))}, "
                      f"backend {html.escape(str(r.summary.get('backend')))}</li>" for r in runs)
    body = "".join(f"<h2>{html.escape(title)}</h2><img alt='{html.escape(title)}' src='{src}'>" for title, src in _plots(runs))
    page = f"""<!doctype html><html><head><meta charset="utf-8"><title>netspec comparison</title>
<style>body{{font-family:Helvetica,Arial,sans-serif;margin:24px;max-width:1500px}} img{{max-width:100%}}
table{{border-collapse:collapse}} th,td{{border-bottom:1px solid #ddd;padding:3px 10px;text-align:left;font-size:14px}}</style>
</head><body><h1>Comparison of {len(runs)} runs</h1><ul>{sources}</ul>
<h2>Gait figures (differences from {_label(runs[0])})</h2><table><tr><th></th>{head}</tr>{''.join(rows)}</table>{note}
{body}</body></html>
"""
    return page, figs


def compare(folders: list[str | Path], out: str | Path, names: list[str] | None = None,
            stamp: str | None = None) -> list[dict[str, float | None]]:
    """Load the runs, write the page to ``out`` (atomically, after everything loaded), return
    each run's gait figures. ``names`` label the runs (default: their folders' names); ``stamp``,
    a caller's fingerprint of the inputs, goes into the page as a comment (:func:`page_stamp`)."""
    if len(folders) < 1:
        raise _bad("no run folders given", "<command line>", "one or more `netspec simulate` folders")
    runs = [load_run(f) for f in folders]
    if names is not None:
        for r, name in zip(runs, names, strict=True):
            r.name = name
    names = [r.name for r in runs]
    for i, r in enumerate(runs):  # the same folder name twice: tell the columns apart
        if names.count(r.name) > 1:
            r.name = f"{r.name} ({i + 1})"
    page, figs = compare_html(runs)
    if stamp is not None:
        page = page.replace("</body></html>", f"<!-- {STAMP} {stamp} -->\n</body></html>")
    atomic_write_text(Path(out), page)
    return figs


STAMP = "netspec-inputs:"


def page_stamp(path: str | Path) -> str | None:
    """The ``stamp`` a page was written with by :func:`compare` (None: none, or no page)."""
    try:
        text = Path(path).read_text()
    except OSError:
        return None
    at = text.rfind(f"<!-- {STAMP} ")
    return text[at + len(STAMP) + 6:].split(" -->", 1)[0] if at >= 0 else None
