"""A self-contained HTML report of one simulation (images embedded).

Joint angles and pelvis tilt against the Schwartz 2008 normative bands (free speed), vertical
ground force in body weights, muscle activations against the EMG on-windows used by the paper's
repository (Ong 2019 style, after Perry), the CPG, reflex and balance inputs of every
motoneuron (the paper's figure 8), and a stick-figure animation. Averages are per % gait cycle
(right leg, first cycle dropped) when the run has full cycles, and over time otherwise.
"""

from __future__ import annotations

import base64
import html
import io
import json
from pathlib import Path

import numpy as np

NORMS = Path(__file__).resolve().parent.parent / "specs" / "norms"
#: OpenSim coordinate -> (Schwartz 2008 key, sign into the norms' convention: the pelvis is already in SCONE's sign)
ANGLES = {"pelvis_tilt": ("pelvis_tilt", 1.0), "hip_flexion_r": ("hip_flexion", 1.0),
          "knee_angle_r": ("knee_angle", -1.0), "ankle_angle_r": ("ankle_angle", 1.0)}
EMG = {"glut_max": "glut_max", "iliopsoas": "psoas", "hamstrings": "hamstrings", "bifemsh": "bifemsh", "vasti": "vast",
       "rect_fem": "rect_fem", "tib_ant": "tib_ant", "gastroc": "gas", "soleus": "sol"}


def _png(fig) -> str:  # noqa: ANN001 - a matplotlib figure
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90, bbox_inches="tight")
    import matplotlib.pyplot as plt

    plt.close(fig)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode()


def cycle_average(t: np.ndarray, y: np.ndarray, strikes: list[float], n: int = 51) -> np.ndarray | None:
    """Mean of ``y`` over gait cycles (first dropped), resampled to ``n`` points of 0..100 %."""
    return average_over(t, y, list(zip(strikes[1:-1], strikes[2:], strict=False)), n)


def average_over(t: np.ndarray, y: np.ndarray, cycles: list[tuple[float, float]], n: int = 51) -> np.ndarray | None:
    """Mean of ``y`` (one column or several) over the ``cycles`` (start, end), each resampled to
    ``n`` points of 0..100 %; ``None`` without cycles."""
    if not cycles:
        return None
    grid = np.linspace(0, 1, n)
    cols = y.reshape(len(t), -1)
    rows = []
    for a, b in cycles:
        mask = (t >= a) & (t <= b)
        rows.append(np.stack([np.interp(a + grid * (b - a), t[mask], c[mask]) for c in cols.T], 1))
    mean = np.mean(rows, axis=0)
    return mean[:, 0] if y.ndim == 1 else mean


def make_report(summary: dict, data: dict, plant, frames: int = 120) -> str:  # noqa: ANN001 - a PlantSpec
    """The report's HTML text."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t, q, grf = data["time"], data["q"], data["grf"]
    names = list(data["coordinates"])
    weight = plant.weight
    strikes = summary.get("heel_strikes", {}).get("right", [])
    per_cycle = len(strikes) >= 3
    norms = json.loads((NORMS / "schwartz2008_normative_gait.json").read_text())["schwartz2008_free_speed"]
    emg = json.loads((NORMS / "emg_on_off_ong2019.json").read_text())["emg_on"]
    x_label = "% gait cycle (right)" if per_cycle else "time (s)"
    grid = np.linspace(0, 100, 51)
    images: list[tuple[str, str]] = []

    # joint angles
    fig, axes = plt.subplots(1, 4, figsize=(16, 3.4))
    for ax, (coord, (key, sign)) in zip(axes, ANGLES.items(), strict=True):
        y = sign * np.degrees(q[:, names.index(coord)])
        if per_cycle:
            band = norms[key]
            ax.fill_between(grid, band["norm_min"], band["norm_max"], color="#bbbbbb", alpha=0.6, label="Schwartz 2008")
            ax.plot(grid, cycle_average(t, y, strikes), color="#B23A48", lw=2, label="simulation")
        else:
            ax.plot(t, y, color="#B23A48", lw=1.5, label="simulation")
        ax.set_title(f"{key.replace('_', ' ')} (deg)")
        ax.set_xlabel(x_label)
    axes[0].legend(fontsize=8)
    images.append(("Joint angles and pelvis tilt" + ("" if per_cycle else " (no full gait cycle: over time, without norms)"), _png(fig)))

    # ground forces
    fig, ax = plt.subplots(figsize=(8, 3.2))
    if per_cycle:
        band = norms["grf_norm_y"]
        ax.fill_between(grid, band["norm_min"], band["norm_max"], color="#bbbbbb", alpha=0.6, label="Schwartz 2008")
        ax.plot(grid, cycle_average(t, grf[:, 1] / weight, strikes), color="#B23A48", lw=2, label="right")
    else:
        ax.plot(t, grf[:, 1] / weight, label="right", color="#B23A48")
        ax.plot(t, grf[:, 3] / weight, label="left", color="#4C9BE8")
    ax.axhline(0.1, color="k", ls=":", lw=0.8, label="stance threshold")
    ax.set_ylabel("vertical GRF (BW)")
    ax.set_xlabel(x_label)
    ax.legend(fontsize=8)
    images.append(("Vertical ground reaction force", _png(fig)))

    # activations
    plant_muscles = list(data["plant_muscles"])
    act = data["activation"]
    fig, axes = plt.subplots(1, 9, figsize=(20, 2.8), sharey=True)
    for ax, (m, key) in zip(axes, EMG.items(), strict=True):
        y = act[:, plant_muscles.index(f"{m}_r")]
        if per_cycle:
            for a, b in emg.get(key, []):
                ax.axvspan(100 * a, 100 * b, color="#5DAE6B", alpha=0.25)
            ax.plot(grid, cycle_average(t, y, strikes), color="#B23A48", lw=2)
        else:
            ax.plot(t, y, color="#B23A48")
        ax.set_title(m, fontsize=9)
        ax.set_ylim(0, 1)
    axes[0].set_ylabel("activation (right)")
    images.append(("Muscle activations (shaded: EMG on, Ong 2019 / Perry)" if per_cycle else "Muscle activations", _png(fig)))

    # CPG, reflex and balance inputs (figure 8)
    probes, pnames = data["probes"], list(data["probe_names"])
    fig, axes = plt.subplots(1, 9, figsize=(20, 2.8), sharey=True)
    for ax, m in zip(axes, EMG, strict=True):
        for kind, color in (("cpg", "#5DAE6B"), ("reflex", "#C0392B"), ("balance", "#7D6BA8")):
            y = probes[:, pnames.index(f"{m}_r.MN.{kind}")]
            if per_cycle:
                ax.plot(grid, cycle_average(t, y, strikes), color=color, label=kind)
            else:
                ax.plot(t, y, color=color, label=kind)
        ax.set_title(m, fontsize=9)
        ax.axhline(0, color="k", lw=0.5)
    axes[0].legend(fontsize=7)
    images.append(("Inputs to the right motoneurons: CPG, reflexes, balance (the paper's figure 8)", _png(fig)))

    # drives: their time courses and the walk stride by stride (a command changed mid-run)
    names = list(data["drive_names"]) if "drive_names" in data else []
    if names:
        fig, axes = plt.subplots(1, 3, figsize=(16, 3.2))
        for j, n in enumerate(names):
            axes[0].plot(t, data["drives"][:, j], lw=1.5, label=n)
        axes[0].set_title("drives")
        axes[0].legend(fontsize=8)
        if len(strikes) >= 2:
            com_x = np.interp(strikes, t, data["com"][:, 0])
            mid = 0.5 * (np.array(strikes[1:]) + np.array(strikes[:-1]))
            dur = np.diff(strikes)
            axes[1].plot(mid, np.diff(com_x) / dur, "o-", color="#B23A48")
            axes[2].plot(mid, np.diff(com_x), "o-", color="#B23A48", label="stride length (m)")
            axes[2].plot(mid, dur, "s-", color="#4C9BE8", label="stride duration (s)")
            axes[2].legend(fontsize=8)
        axes[1].set_title("speed per right stride (m/s)")
        axes[2].set_title("stride length and duration")
        for ax in axes:
            ax.set_xlabel("time (s)")
            ax.set_xlim(0, float(t[-1]) if len(t) else 1)
        images.append(("Drives, and the walk stride by stride", _png(fig)))

    # stick figure
    anim = _stick_figure(plant, q, t, frames)
    rows = "".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(_fmt(v))}</td></tr>" for k, v in summary.items()
                   if k not in ("heel_strikes", "measures"))
    if summary.get("measures"):
        m = summary["measures"]
        terms = "".join(f"<tr><td>{html.escape(name)}</td><td>{html.escape(t['kind'])}</td><td>{_fmt(t['result'])}</td>"
                        f"<td>{_fmt(t['weighted'])}</td></tr>" for name, t in m["terms"].items())
        rows += (f"<tr><th>objective</th><td>{_fmt(m['objective'])} (scored to {_fmt(m['scored_until'])} s)"
                 f"<table><tr><th>measure</th><th>kind</th><th>result</th><th>weighted</th></tr>{terms}</table></td></tr>")
    body = "".join(f"<h2>{html.escape(title)}</h2><img alt='{html.escape(title)}' src='{src}'>" for title, src in images)
    return f"""<!doctype html><html><head><meta charset="utf-8"><title>netspec run</title>
<style>body{{font-family:Helvetica,Arial,sans-serif;margin:24px;max-width:1400px}} img{{max-width:100%}}
table{{border-collapse:collapse}} th,td{{border-bottom:1px solid #ddd;padding:3px 10px;text-align:left;font-size:14px}}</style>
</head><body><h1>Simulation report</h1><table>{rows}</table>{body}
<h2>Stick figure (sagittal plane)</h2><img alt="stick figure animation" src="{anim}"></body></html>
"""


def _fmt(v: object) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def _stick_figure(plant, q: np.ndarray, t: np.ndarray, frames: int) -> str:  # noqa: ANN001 - a PlantSpec
    """An animated GIF (data URL) of the sagittal stick figure, 2 m of ground around the pelvis,
    20 frames per second, drawn straight onto Pillow images (matplotlib's animation took 10 s of a
    10 s run's report; this takes well under one)."""
    import casadi as ca
    from PIL import Image, ImageDraw

    from compiler.plant.geometry import Kinematics

    qs = ca.SX.sym("q", len(plant.coordinates))
    kin = Kinematics(plant, qs)  # the model's own knee (a pinned run's figure is off by 1 mm at most)
    chains = [["torso", "pelvis", "femur_r", "tibia_r", "talus_r", "calcn_r", "toes_r"],
              ["pelvis", "femur_l", "tibia_l", "talus_l", "calcn_l", "toes_l"]]
    bodies = sorted({b for c in chains for b in c if b in kin.frames})
    f = ca.Function("o", [qs], [ca.horzcat(*[kin.frames[b].o for b in bodies]).T])
    idx = np.linspace(0, len(t) - 1, min(frames, len(t))).astype(int)
    scale = 235.0  # px per m, both axes: 2 m around the pelvis, the ground at 0.1 m up to 1.6 m
    width, height = int(2.0 * scale), int(1.7 * scale)
    colors = ("#B23A48", "#4C9BE8")
    images = []
    for i in idx:
        p = np.array(f(q[i]))
        x0 = p[bodies.index("pelvis"), 0] - 1.0

        def px(x: float, y: float, x0: float = x0) -> tuple[float, float]:
            return (x - x0) * scale, height - (y + 0.1) * scale

        im = Image.new("RGB", (width, height), "white")
        d = ImageDraw.Draw(im)
        d.line([px(x0, 0.0), px(x0 + 2.0, 0.0)], fill="#777777", width=1)
        for chain, color in zip(chains, colors, strict=True):
            pts = [px(*p[bodies.index(b), :2]) for b in chain if b in bodies]
            d.line(pts, fill=color, width=3, joint="curve")
            for u, v in pts:
                d.ellipse([u - 3, v - 3, u + 3, v + 3], fill=color)
        d.text((8, 8), f"t = {t[i]:.2f} s", fill="black")
        images.append(im.convert("P", palette=Image.Palette.ADAPTIVE, colors=16))
    buf = io.BytesIO()
    images[0].save(buf, format="GIF", save_all=True, append_images=images[1:], duration=50, loop=0)
    return "data:image/gif;base64," + base64.b64encode(buf.getvalue()).decode()
