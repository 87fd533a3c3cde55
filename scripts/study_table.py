"""A study's results (``results.json`` of ``netspec study``) as a Markdown table, for docs/studies.md
(the speed of a run without a full gait cycle, a fall's mean forward speed, is left out).

    python scripts/study_table.py results/studies/pathologies [--figures speed,cadence,...]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

DEFAULT = ("fall_time", "speed", "step_length", "cadence", "stance_right", "stance_left", "swing_knee_flexion",
           "ankle_range", "cci_tib_ant_soleus", "cci_vasti_hamstrings", "cost_of_transport", "objective")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study_out", help="a `netspec study --out` folder")
    ap.add_argument("--figures", default=",".join(DEFAULT), help="comma-separated keys of results.json")
    args = ap.parse_args()
    path = Path(args.study_out) / "results.json"
    if not path.is_file():
        print(f"{path}: no such file (run `netspec study` first)", file=sys.stderr)
        return 2
    rows = json.loads(path.read_text())
    keys = args.figures.split(",")
    unknown = [k for k in keys if rows and k not in rows[0]]
    if unknown:
        print(f"--figures: {', '.join(unknown)} not in results.json (it has {', '.join(rows[0])})", file=sys.stderr)
        return 2
    print("| variant | mode | " + " | ".join(keys) + " |")
    print("|---|---|" + "---|" * len(keys))
    for r in rows:
        cells = []
        for k in keys:
            v = r[k]
            if k == "fall_time":
                cells.append("walks" if v is None else f"falls {v:.2f} s")
            elif k == "speed" and not r.get("cycles"):  # a fall's mean speed is no gait's
                cells.append("-")
            else:
                cells.append("-" if v is None else (f"{v:.3g}" if isinstance(v, float) else str(v)))
        print(f"| {r['variant']} | {r['mode']} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
