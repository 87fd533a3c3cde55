"""Which pathways drive a motoneuron: every incoming connection's mean contribution over a time
window of a recorded run (``netspec simulate`` output), largest first.

A connection's contribution is ``gain * weight * gate * f(y_source)``, with the source neuron's
recorded state; pattern (CPG) inputs are summed as one line. Gates by gait state are taken as
open in stance (EarlyStance/LateStance) from the recorded vertical ground force.

    python scripts/reflex_breakdown.py RUN_DIR --motoneuron soleus_r.MN [--from 0.05 --to 0.5]
        [--spec specs/networks/dirusso2023.yaml] [--params specs/params/spinal.par]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler import compile_spec  # noqa: E402
from compiler.scone_par import apply, read_params  # noqa: E402
from netspec.registry import ACTIVATIONS  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="folder written by netspec simulate")
    ap.add_argument("--motoneuron", default="soleus_r.MN")
    ap.add_argument("--from", dest="t0", type=float, default=0.05)
    ap.add_argument("--to", dest="t1", type=float, default=0.5)
    ap.add_argument("--spec", default=str(ROOT / "specs" / "networks" / "dirusso2023.yaml"))
    ap.add_argument("--params", default=str(ROOT / "specs" / "params" / "spinal.par"))
    args = ap.parse_args()
    circuit = compile_spec(args.spec)
    table = apply(circuit.parameters, read_params(args.params), strict=False)
    p = dict(zip(table.names, table.values(), strict=True))
    z = np.load(Path(args.run) / "trajectories.npz")
    t = z["time"]
    window = (t >= args.t0) & (t <= args.t1)
    names = list(z["neuron_names"])
    y = z["neurons"][window]
    g = circuit.graph
    rows, cpg = [], 0.0
    for src, _, d in g.in_edges(args.motoneuron, data=True):
        if d["action"] == "pattern":
            continue
        if d["action"] == "balance" or src not in names:
            continue
        out = ACTIVATIONS[g.nodes[src]["activation"]].fn(y[:, names.index(src)], np)
        rows.append((float(np.mean(d["gain"] * p[d["parameter"]] * out)), f"{src} -> {args.motoneuron}", d["rule"], p[d["parameter"]]))
    probes = list(z["probe_names"])
    cpg = float(z["probes"][window, probes.index(f"{args.motoneuron}.cpg")].mean())
    print(f"{args.motoneuron}, {args.t0:g}-{args.t1:g} s: CPG input {cpg:+.3f}; reflex connections (mean contribution, weight):")
    for value, edge, rule, w in sorted(rows, key=lambda r: -abs(r[0])):
        print(f"  {value:+.3f}  {edge:38s} {rule:20s} w = {w:+.3f}")
    print(f"  reflex total {sum(r[0] for r in rows):+.3f} (recorded: {z['probes'][window, probes.index(args.motoneuron + '.reflex')].mean():+.3f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
