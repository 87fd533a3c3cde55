"""Drawings of a circuit: SVG/PNG (matplotlib), DOT, GraphML and JSON.

The picture follows the paper's figures 4 and 5: one column per muscle with its sensory
neurons on top, interneurons below them and the motoneuron at the bottom; agonist and
antagonists side by side; the CPG's pattern neurons and the balance PD under the motoneurons.
Excitatory connections end in an arrow, inhibitory ones in a bar, and are coloured apart;
pattern weights (signed by their parameter) are dotted.
"""

from __future__ import annotations

import io
import json
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import networkx as nx

from compiler.expand import Circuit
from netspec.errors import Diagnostic, Location, SpecError, allowed_list
from netspec.fileio import atomic_write_bytes, atomic_write_text

FORMATS = (".svg", ".png", ".pdf", ".dot", ".graphml", ".json")

NODE_COLOURS = {
    "sensory": "#4C9BE8",
    "inter": "#F2A541",
    "motor": "#B23A48",
    "pattern": "#5DAE6B",
    "rhythm": "#2E6B3A",
    "balance": "#7D6BA8",
    "signal": "#8A8A8A",
    "drive": "#2C3E50",
}
#: the short labels of the sensor signals a direct reflex reads
SIGNAL_LABELS = {"fiber_length_norm": "L", "fiber_velocity_norm": "V", "fiber_velocity": "V", "tendon_force_norm": "F"}
EDGE_STYLE: dict[str, dict[str, Any]] = {
    "excite": {"color": "#1B7F3B", "arrowstyle": "-|>", "linestyle": "-", "label": "excitatory"},
    "inhibit": {"color": "#C0392B", "arrowstyle": "-[", "linestyle": "-", "label": "inhibitory"},
    "signed": {"color": "#B9770E", "arrowstyle": "-|>", "linestyle": "-", "label": "signed by its weight (either way)"},
    "pattern": {"color": "#5DAE6B", "arrowstyle": "-|>", "linestyle": ":", "label": "CPG pattern weight (signed)"},
    "balance": {"color": "#7D6BA8", "arrowstyle": "-|>", "linestyle": "-.", "label": "balance PD (after MN nonlinearity)"},
    "phase": {"color": "#2E6B3A", "arrowstyle": "-|>", "linestyle": "-", "label": "phase"},
    "coupling": {"color": "#2E6B3A", "arrowstyle": "<|-|>", "linestyle": "--", "label": "oscillator coupling"},
    "reflex": {"color": "#6A3D9A", "arrowstyle": "-|>", "linestyle": "-", "label": "direct reflex (no neurons; gain signed by its parameter)"},
    "frequency": {"color": "#2C3E50", "arrowstyle": "-|>", "linestyle": "--", "label": "drive on the oscillator's frequency"},
}


def select(
    circuit: Circuit,
    muscles: Iterable[str] | None = None,
    pair: str | None = None,
    side: str | None = "first",
    cpg: bool = True,
    balance: bool = True,
) -> nx.MultiDiGraph:
    """The sub-graph to draw.

    Parameters
    ----------
    muscles
        Muscles to keep (all when None).
    pair
        Keep this muscle, its antagonists and its synergists (the paper's figure 4 view).
    side
        A side name, ``"all"``, or ``"first"`` (the first side: both sides are mirror images).
    cpg, balance
        Keep the pattern neurons / balance controller and their connections.

    Raises
    ------
    SpecError
        ``unknown-muscle`` or ``unknown-side`` for names the circuit does not have.
    """
    spec = circuit.spec
    known = list(spec.muscles)
    chosen: list[str] = list(muscles) if muscles else []
    if pair:
        if pair not in spec.muscles:
            raise SpecError([Diagnostic("unknown-muscle", f"--pair '{pair}': no such muscle", Location("<command line>"), allowed_list(known))])
        partners = [*spec.muscles[pair].antagonists, *spec.muscles[pair].synergists]
        chosen = [pair, *[a for a in dict.fromkeys(partners) if a not in chosen and a != pair], *chosen]
    bad = [m for m in chosen if m not in spec.muscles]
    if bad:
        raise SpecError([Diagnostic("unknown-muscle", f"--muscles '{m}': no such muscle", Location("<command line>"), allowed_list(known)) for m in bad])
    keep_muscles = set(chosen or known)
    sides = list(spec.sides.names)
    if side == "first":
        keep_sides = {sides[0]}
    elif side in (None, "all"):
        keep_sides = set(sides)
    elif side in spec.sides.names:
        keep_sides = {side}
    else:
        raise SpecError([Diagnostic("unknown-side", f"--side '{side}': no such side", Location("<command line>"), allowed_list([*sides, "all"]))])
    g = circuit.graph

    def keep(n: str, d: dict[str, Any]) -> bool:
        if d["kind"] == "drive" or (not d["muscle"] and d["kind"] in ("sensory", "inter")):
            return not d["side"] or d["side"] in keep_sides  # drives and neurons of a group, leg or body
        if d["side"] not in keep_sides:
            return False
        if d["kind"] in ("pattern", "rhythm"):
            return cpg
        if d["kind"] == "balance":
            return balance
        return d["muscle"] in keep_muscles

    nodes = [n for n, d in g.nodes(data=True) if keep(n, d)]
    sub = g.subgraph(nodes).copy()
    _direct_reflexes(circuit, sub, keep_muscles, keep_sides)
    # drop CPG/balance nodes left without targets in the selection
    sub.remove_nodes_from([n for n, d in sub.nodes(data=True) if d["kind"] in ("balance", "drive") and sub.out_degree(n) == 0])
    return sub


def _direct_reflexes(circuit: Circuit, sub: nx.MultiDiGraph, muscles: set[str], sides: set[str]) -> None:
    """Direct reflexes (the ``reflexes:`` block) have no neurons: each becomes an edge from the
    signal it reads (a muscle's length L, velocity V or force F, the pelvis tilt PT, or the
    constant drive C0) to its motoneuron, so that they can be drawn like the neural pathways."""
    g = circuit.graph
    spec = circuit.spec
    mid_muscle = {d["muscle_id"]: d["muscle"] for _, d in g.nodes(data=True) if d.get("muscle_id")}
    for u, v, d in g.edges(data=True):
        if d["action"] != "reflex" or v not in sub or g.nodes[u]["side"] not in sides:
            continue
        side = g.nodes[u]["side"]
        suffix = spec.sides.names[side].suffix
        sources = []
        for channel in (t.channel for t in d["terms"]):
            head, _, signal = channel.rpartition(".")
            if head in mid_muscle:
                if mid_muscle[head] not in muscles:
                    continue
                sources.append((f"{head}.{SIGNAL_LABELS.get(signal, signal)}", mid_muscle[head], head,
                                SIGNAL_LABELS.get(signal, signal)))
            else:
                short = "PT" if head == "pelvis_tilt" else head[:4].upper()  # a body signal (BALANCE_SIGNALS)
                sources.append((f"{head}{suffix}.{short}", "", "", short))
        if not d["terms"]:
            sources.append((f"feedforward{suffix}.C0", "", "", "C0"))
        for node, muscle, mid, label in dict.fromkeys(sources):
            if node not in sub:
                sub.add_node(node, kind="signal", population="signal", muscle=muscle, muscle_id=mid, side=side,
                             label=label, muscle_label=muscle or label, layer=0)
            sub.add_edge(node, v, action="reflex", rule=d["rule"], states=d["states"], gain=1.0,
                         parameters=d["parameters"], sign=0)


def neuron_count(g: nx.MultiDiGraph) -> int:
    """Nodes that are neurons (not the signals that direct reflexes read)."""
    return sum(1 for _, d in g.nodes(data=True) if d["kind"] != "signal")


# ---------------------------------------------------------------- layout


ROW_HEIGHT = 4.8  # vertical distance between rows of muscle columns


@dataclass(frozen=True)
class Layout:
    """Node positions, column labels ``(text, x, y)`` and the top y of each row of columns."""

    pos: dict[str, tuple[float, float]]
    labels: list[tuple[str, float, float]]
    rows: list[float]


def layout(circuit: Circuit, g: nx.MultiDiGraph, per_row: int = 5) -> Layout:
    """A column per muscle (and side), ``per_row`` columns to a row; in each column the layers
    top to bottom (sensory, inter, motor); the CPG and balance under the last row."""
    spec = circuit.spec
    pops = list(spec.populations)
    layers = {"sensory": 0.0, "inter": -1.3, "motor": -2.8}
    present = {d["population"] for _, d in g.nodes(data=True)}
    per_layer = {k: [p for p in pops if spec.populations[p].kind == k and p in present] for k in layers}
    width = max(1, *(len(v) for v in per_layer.values()))
    if any(d["kind"] == "signal" and d["muscle"] for _, d in g.nodes(data=True)):
        width = max(width, 3)  # a muscle's L, V and F side by side
    dx, gap = 0.9, 1.2
    col_w = width * dx + gap
    per_row = max(1, per_row)
    # (muscle, side, row, column): each side starts a new row, rows wrap after per_row columns
    columns: list[tuple[str, str, int, int]] = []
    row = -1
    for side in spec.sides.names:
        here = [m for m in spec.muscles if any(d["muscle"] == m and d["side"] == side for _, d in g.nodes(data=True))]
        for k, muscle in enumerate(here):
            if k % per_row == 0:
                row += 1
            columns.append((muscle, side, row, k % per_row))
    pos: dict[str, tuple[float, float]] = {}
    labels: list[tuple[str, float, float]] = []
    rows = [-r * ROW_HEIGHT for r in range(max(1, row + 1))]
    origin: dict[str, tuple[float, float]] = {}
    for muscle, side, r, c in columns:
        x0, y0 = c * col_w, rows[r]
        mid = f"{muscle}{spec.sides.names[side].suffix}"
        origin[mid] = (x0, y0)
        label = spec.muscles[muscle].label or muscle
        labels.append((label if len(spec.sides.names) == 1 else f"{label} ({side})", x0, y0 + 0.75))
        for kind, names in per_layer.items():
            here = [p for p in names if f"{mid}.{p}" in g]
            for k, p in enumerate(here):
                stagger = 0.25 * (k % 2) if kind == "inter" else 0.0
                pos[f"{mid}.{p}"] = (x0 + (k - (len(here) - 1) / 2) * dx, y0 + layers[kind] - stagger)
    total = max(1, max((c for *_, c in columns), default=0) + 1) * col_w - gap
    left = -(width - 1) / 2 * dx
    y_cpg = rows[-1] - 4.4
    order = list(spec.cpg.patterns) if spec.cpg else []
    pattern_nodes = sorted(
        (n for n, d in g.nodes(data=True) if d["kind"] == "pattern"),
        key=lambda n: order.index(g.nodes[n]["pattern"]) if g.nodes[n]["pattern"] in order else len(order),
    )
    for side_i, side in enumerate(spec.sides.names):
        mine = [n for n in pattern_nodes if g.nodes[n]["side"] == side]
        span = total / max(1, len(spec.sides.names))
        start = left + side_i * span
        for k, n in enumerate(mine):
            pos[n] = (start + (k + 1) * span / (len(mine) + 1), y_cpg)
        rg = f"cpg{spec.sides.names[side].suffix}.RG"
        if rg in g:
            pos[rg] = (start + span / 2, y_cpg - 1.0)
        pd = f"balance{spec.sides.names[side].suffix}.PD"
        if pd in g:
            pos[pd] = (start + span - 0.3, y_cpg - 1.8)  # off the line between the oscillators
        others = [n for n, d in g.nodes(data=True) if d["kind"] == "signal" and d["side"] == side and not d["muscle"]]
        for k, n in enumerate(sorted(others)):  # pelvis tilt and constant drive of direct reflexes
            pos[n] = (start + (k + 1) * span / (len(others) + 1), y_cpg)
    # neurons of a group, leg or body under the CPG, the drives under them, each side's in its half
    coarse = [n for n, d in g.nodes(data=True) if d["kind"] in ("sensory", "inter") and not d["muscle"]]
    drives = [n for n, d in g.nodes(data=True) if d["kind"] == "drive"]
    for k_row, group in enumerate((coarse, drives)):
        y = y_cpg - 2.8 - 1.3 * k_row
        for side_i, side in enumerate([*spec.sides.names, ""]):
            mine = sorted(n for n in group if g.nodes[n]["side"] == side)
            span = total / max(1, len(spec.sides.names))
            start = left + (side_i * span if side else 0.0)
            width_here = span if side else total
            for k, n in enumerate(mine):
                pos[n] = (start + (k + 1) * width_here / (len(mine) + 1), y - (0.6 if not side else 0.0))
    order_sig = ["L", "V", "F"]
    for n, d in g.nodes(data=True):  # a muscle's signals read by direct reflexes: its sensory row
        if d["kind"] == "signal" and d["muscle"] and d["muscle_id"] in origin:
            x0, y0 = origin[d["muscle_id"]]
            k = order_sig.index(d["label"]) if d["label"] in order_sig else len(order_sig)
            pos[n] = (x0 + (k - 1) * dx, y0 + layers["sensory"])
    return Layout(pos, labels, rows)


def render(circuit: Circuit, g: nx.MultiDiGraph, fmt: str, title: str | None = None, per_row: int = 5) -> bytes:
    """Draw ``g`` (a selection of ``circuit``) with matplotlib; returns the file's bytes."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import FancyArrowPatch

    lay = layout(circuit, g, per_row)
    pos = lay.pos
    xs = [p[0] for p in pos.values()] or [0.0]
    ys = [p[1] for p in pos.values()] or [0.0]
    wide = max(xs) - min(xs) + 3
    tall = max(ys) - min(ys) + 2.5
    fig_w = min(60.0, max(8.0, wide * 0.75))
    fig, ax = plt.subplots(figsize=(fig_w, max(6.0, tall * 0.75)))
    radius = 0.26
    dense = g.number_of_edges() > 150
    for u, v, d in g.edges(data=True):
        if u not in pos or v not in pos:
            continue
        st = EDGE_STYLE[d["action"]]
        (x1, y1), (x2, y2) = pos[u], pos[v]
        same_col = abs(x1 - x2) < 3.0 and g.nodes[u].get("muscle_id") == g.nodes[v].get("muscle_id")
        if d["action"] in ("pattern", "phase", "balance", "coupling"):
            rad = 0.0
        elif u == v:
            rad = 0.0
        elif same_col:
            rad = 0.35 if (y1 > y2) else -0.35
        else:
            rad = 0.18 if x1 < x2 else -0.18
        linestyle = (0, (4, 2)) if d["states"] and d["action"] in ("excite", "inhibit", "signed", "reflex") else st["linestyle"]
        alpha = 0.25 if d["action"] == "pattern" else (0.55 if dense else 0.85)
        lw = (0.6 if dense else 1.1) * max(0.3, min(4.0, abs(d["gain"])))
        if d["gain"] != 1.0:
            alpha = 0.95
        arrow = FancyArrowPatch(
            (x1, y1), (x2, y2), arrowstyle=st["arrowstyle"] + (",widthB=0.9,lengthB=0" if st["arrowstyle"] == "-[" else ",head_length=5,head_width=3"),
            connectionstyle=f"arc3,rad={rad}", color=st["color"], linestyle=linestyle,
            linewidth=lw, alpha=alpha, shrinkA=10, shrinkB=10, mutation_scale=1.0 if st["arrowstyle"] != "-[" else 12,
            zorder=1,
        )
        ax.add_patch(arrow)
    for n, d in g.nodes(data=True):
        if n not in pos:
            continue
        x, y = pos[n]
        ax.add_patch(plt.Circle((x, y), radius, facecolor=NODE_COLOURS[d["kind"]], edgecolor="#222222", linewidth=0.8, zorder=3))
        ax.text(x, y, d["label"], ha="center", va="center", fontsize=6.5 if len(d["label"]) > 4 else 7.5, color="white", fontweight="bold", zorder=4)
    for label, x, y in lay.labels:
        ax.text(x, y, label, ha="center", va="bottom", fontsize=11, fontweight="bold", color="#222222")
    # layer labels
    x_left = min(xs) - 1.6
    for y0 in lay.rows:
        for text, y in (("sensory", 0.0), ("inter", -1.4), ("motor", -2.8)):
            ax.text(x_left, y0 + y, text, ha="right", va="center", fontsize=9, color="#555555", style="italic")
    if any(d["kind"] == "pattern" for _, d in g.nodes(data=True)):
        ax.text(x_left, lay.rows[-1] - 4.4, "CPG patterns", ha="right", va="center", fontsize=9, color="#555555", style="italic")
    actions = {d["action"] for _, _, d in g.edges(data=True)}
    kinds = {d["kind"] for _, d in g.nodes(data=True)}
    handles = [
        Line2D([], [], marker="o", linestyle="", markersize=9, markerfacecolor=NODE_COLOURS[k], markeredgecolor="#222222", label=f"{k} neuron" if k in ("sensory", "inter", "motor", "pattern") else {"rhythm": "rhythm generator", "balance": "balance PD", "signal": "signal read by a direct reflex (L, V, F, PT, C0)", "drive": "drive (descending or tonic input)"}[k])
        for k in NODE_COLOURS if k in kinds
    ]
    handles += [
        Line2D([], [], color=EDGE_STYLE[a]["color"], linestyle=EDGE_STYLE[a]["linestyle"], linewidth=1.6, marker={"excite": ">", "inhibit": "|"}.get(a, ""), markevery=[1], label=EDGE_STYLE[a]["label"])
        for a in EDGE_STYLE if a in actions
    ]
    if any(d["states"] and d["action"] in ("excite", "inhibit", "signed", "reflex") for _, _, d in g.edges(data=True)):
        handles.append(Line2D([], [], color="#444444", linestyle=(0, (4, 2)), linewidth=1.6, label="gated by gait state"))
    if any(d["gain"] != 1.0 for _, _, d in g.edges(data=True)):
        handles.append(Line2D([], [], color="#444444", linewidth=3.2, label="line width: gain set by a patch"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=9, frameon=False)
    counts = circuit.parameters.counts()
    ax.set_title(
        title or f"{circuit.name}: {neuron_count(g)} neurons, {g.number_of_edges()} connections shown "
        f"(circuit: {counts['total']} parameters = {counts['reflex']} reflex + {counts['cpg']} CPG + {counts['balance']} balance"
        + (f" + {counts['gait']} gait" if counts.get("gait") else "")
        + (f" + {counts['drive']} drive" if counts.get("drive") else "") + ")",
        fontsize=12, loc="left",
    )
    ax.set_xlim(min(xs) - 2.2, max(xs) + 1.0)
    ax.set_ylim(min(ys) - 1.2, 1.4)
    ax.set_aspect("equal")
    ax.axis("off")
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt.lstrip("."), bbox_inches="tight", dpi=110, metadata={"Date": None} if fmt == ".svg" else None)
    plt.close(fig)
    return buf.getvalue()


# ---------------------------------------------------------------- text formats


def _plain(value: Any) -> Any:
    if isinstance(value, tuple | list):
        return ",".join(map(str, value))
    if value is None:
        return ""
    return value


def to_graphml(g: nx.MultiDiGraph) -> bytes:
    h = nx.MultiDiGraph()
    h.graph.update({k: _plain(v) for k, v in g.graph.items()})
    for n, d in g.nodes(data=True):
        h.add_node(n, **{k: _plain(v) for k, v in d.items()})
    for u, v, k, d in g.edges(keys=True, data=True):
        h.add_edge(u, v, key=k, **{a: _plain(b) for a, b in d.items()})
    buf = io.BytesIO()
    nx.write_graphml(h, buf)
    return buf.getvalue()


def to_json(g: nx.MultiDiGraph) -> str:
    data = nx.node_link_data(g, edges="links")
    return json.dumps(data, indent=1, default=list) + "\n"


def to_dot(circuit: Circuit, g: nx.MultiDiGraph) -> str:
    """Graphviz DOT: a cluster per muscle, ranks by layer, arrows for excitation, tees for inhibition."""
    def q(s: str) -> str:
        return '"' + s.replace('"', '\\"') + '"'

    lines = [f"digraph {q(circuit.name)} {{", "  rankdir=TB; newrank=true; node [shape=circle, style=filled, fontname=Helvetica, fontsize=9];"]
    by_col: dict[str, list[str]] = {}
    for n, d in g.nodes(data=True):
        by_col.setdefault(d["muscle_id"] or d["kind"], []).append(n)
    for i, (col, nodes) in enumerate(by_col.items()):
        lines.append(f"  subgraph cluster_{i} {{ label={q(g.nodes[nodes[0]]['muscle_label'] + (' ' + g.nodes[nodes[0]]['side'] if col else ''))};")
        for n in nodes:
            d = g.nodes[n]
            lines.append(f"    {q(n)} [label={q(d['label'])}, fillcolor={q(NODE_COLOURS[d['kind']])}, fontcolor=white];")
        lines.append("  }")
    for kind in ("sensory", "inter", "motor", "pattern"):
        same = [q(n) for n, d in g.nodes(data=True) if d["kind"] == kind]
        if same:
            lines.append(f"  {{ rank=same; {' '.join(same)} }}")
    heads = {"excite": "normal", "inhibit": "tee", "signed": "odiamond", "pattern": "normal", "balance": "normal", "phase": "normal", "coupling": "normal",
             "reflex": "normal", "frequency": "normal"}
    for u, v, d in g.edges(data=True):
        st = EDGE_STYLE[d["action"]]
        style = {"-": "solid", ":": "dotted", "-.": "dashed", "--": "dashed"}[st["linestyle"]]
        parts = [f"x{d['gain']:g}"] if d["gain"] != 1.0 else []
        if d["states"] and d["action"] in ("excite", "inhibit", "signed"):
            parts.append("/".join(d["states"]))
            style = "dashed"
        label = f", label={q(' '.join(parts))}" if parts else ""
        lines.append(f"  {q(u)} -> {q(v)} [color={q(st['color'])}, arrowhead={heads[d['action']]}, style={style}, tooltip={q(d['parameter'] or d['rule'])}{label}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def draw(circuit: Circuit, out: str | Path, **selection: Any) -> nx.MultiDiGraph:
    """Write a drawing of ``circuit`` to ``out``; the format follows the extension.

    Raises
    ------
    SpecError
        For an unknown format or a selection that names things the circuit lacks.
    """
    out = Path(out)
    fmt = out.suffix.lower()
    if fmt not in FORMATS:
        raise SpecError([Diagnostic("bad-value", f"cannot draw to '{out.name}': unknown format '{fmt or '(none)'}'", Location("<command line>"), ", ".join(FORMATS))])
    per_row = selection.pop("per_row", 5)
    g = select(circuit, **selection)
    if fmt in (".svg", ".png", ".pdf"):
        atomic_write_bytes(out, render(circuit, g, fmt, per_row=per_row))
    elif fmt == ".dot":
        atomic_write_text(out, to_dot(circuit, g))
    elif fmt == ".graphml":
        atomic_write_bytes(out, to_graphml(g))
    else:
        atomic_write_text(out, to_json(g))
    return g
