"""Fuzz `netspec check`: mutate the bundled specs at random and check each mutant.

A copy of ``specs/`` (and of the results the scenarios name) is made in a temporary folder; each
run picks a bundled spec, applies 1-3 random mutations to its text (a character inserted, deleted
or replaced, one of them often a look-alike or invisible one; a line deleted, duplicated, swapped
or re-indented; a key renamed; a value replaced by another type or an absurd number; a tab), writes
it in place of the original in the copy, runs ``netspec check`` on it in this process and restores
it. A run passes when ``check`` returns 0 or 2, raises nothing and prints no traceback. Failures
are printed with their seed so that each can be replayed (``--seed S --runs 1``).

    python scripts/fuzz_check.py [--runs N] [--seed S] [--json]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import random
import shutil
import sys
import tempfile
import time
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from runtime.cli import main as netspec  # noqa: E402

FOLDERS = ("networks", "plants", "scenarios", "examples", "pathologies")
ODD = ["\u00a0", "\uff1a", "\t", "\u200b", "\u2013", "\u00e9", "'", '"', "{", "}", "[", "]", ":", "-", "#", "&", "*",
       "!", "|", ">", "%", "@", "`", ",", "?", "\\", "\n", " ", "0", "1e309", "nan", "~", "<", "null"]
VALUES = ["null", "[]", "{}", "-1", "0", "1e308", "-1e308", ".nan", ".inf", "true", "'x'", "[1, 2, 3, 4]", "{a: 1}",
          "0~0.1<1,-1>", "0.5~-0.1<0,2>", "L 5", "\"\"", "2024-01-01", "0x10", "!!binary aGVsbG8="]


def specs_in(root: Path) -> list[Path]:
    return sorted(p for d in FOLDERS for p in (root / "specs" / d).glob("*.yaml"))


def mutate(text: str, rng: random.Random) -> str:
    """One random edit of a spec's text."""
    lines = text.split("\n")
    op = rng.randrange(9)
    if op == 0 and text:  # insert a character
        i = rng.randrange(len(text) + 1)
        return text[:i] + rng.choice(ODD) + text[i:]
    if op == 1 and text:  # delete a character
        i = rng.randrange(len(text))
        return text[:i] + text[i + 1:]
    if op == 2 and text:  # replace a character
        i = rng.randrange(len(text))
        return text[:i] + rng.choice(ODD) + text[i + 1:]
    if op == 3 and lines:  # delete, duplicate or swap lines
        i = rng.randrange(len(lines))
        kind = rng.randrange(3)
        if kind == 0:
            del lines[i]
        elif kind == 1:
            lines.insert(i, lines[i])
        elif i + 1 < len(lines):
            lines[i], lines[i + 1] = lines[i + 1], lines[i]
        return "\n".join(lines)
    if op == 4 and lines:  # re-indent a line
        i = rng.randrange(len(lines))
        body = lines[i].lstrip(" ")
        lines[i] = " " * rng.choice([0, 1, 2, 3, 4, 6, 8]) + body
        return "\n".join(lines)
    keyed = [i for i, ln in enumerate(lines) if ":" in ln and not ln.lstrip().startswith("#")]
    if op == 5 and keyed:  # rename a key
        i = rng.choice(keyed)
        head, _, rest = lines[i].partition(":")
        stripped = head.lstrip(" -{")
        if stripped:
            new = stripped[:-1] if rng.random() < 0.5 else stripped + rng.choice(["x", "_", "s", "\u00a0"])
            lines[i] = head[: len(head) - len(stripped)] + new + ":" + rest
        return "\n".join(lines)
    if op == 6 and keyed:  # replace a value
        i = rng.choice(keyed)
        head, _, _ = lines[i].partition(":")
        lines[i] = head + ": " + rng.choice(VALUES)
        return "\n".join(lines)
    if op == 7 and lines:  # a tab in the indentation
        i = rng.randrange(len(lines))
        lines[i] = "\t" + lines[i].lstrip(" ")
        return "\n".join(lines)
    # truncate
    return text[: rng.randrange(len(text) + 1)]


def run_one(path: Path, original: str, rng: random.Random) -> dict:
    """Mutate ``path`` (whose pristine text is ``original``), check it, restore it."""
    text = original
    for _ in range(rng.randint(1, 3)):
        text = mutate(text, rng)
    out, err = io.StringIO(), io.StringIO()
    result = {"spec": path.name, "code": None, "error": None}
    try:
        path.write_text(text, encoding="utf-8")
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            result["code"] = netspec(["check", str(path)])
    except BaseException as exc:  # whatever escapes is the finding
        result["error"] = "".join(traceback.format_exception(exc))[-3000:]
    finally:
        path.write_text(original, encoding="utf-8")
    printed = out.getvalue() + err.getvalue()
    if result["error"] is None and "Traceback" in printed:
        result["error"] = printed[-3000:]
    if result["error"] is None and result["code"] not in (0, 2):
        result["error"] = f"exit code {result['code']}: {printed[-1000:]}"
    result["mutant"] = text if result["error"] else None
    return result


class Sandbox:
    """A copy of ``specs/`` and ``results/`` (the scenarios name both) in a temporary folder."""

    def __enter__(self) -> Sandbox:
        self.dir = Path(tempfile.mkdtemp(prefix="netspec-fuzz-"))
        shutil.copytree(ROOT / "specs", self.dir / "specs")
        shutil.copytree(ROOT / "results", self.dir / "results", ignore=shutil.ignore_patterns("checkpoint.pkl", "*.png"))
        self.specs = specs_in(self.dir)
        self.texts = {p: p.read_text(encoding="utf-8") for p in self.specs}
        return self

    def __exit__(self, *exc: object) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)

    def run(self, seed: int) -> dict:
        rng = random.Random(seed)
        path = rng.choice(self.specs)
        r = run_one(path, self.texts[path], rng)
        r["seed"] = seed
        return r


def fuzz(runs: int, seed: int = 0, budget_s: float | None = None) -> dict:
    """``runs`` mutants (or as many as fit in ``budget_s``), seeds ``seed``, ``seed + 1``, ..."""
    t0 = time.perf_counter()
    failures, codes, done = [], {0: 0, 2: 0}, 0
    with Sandbox() as box:
        for k in range(runs):
            if budget_s is not None and time.perf_counter() - t0 > budget_s:
                break
            r = box.run(seed + k)
            done += 1
            if r["error"]:
                failures.append(r)
            else:
                codes[r["code"]] += 1
    return {"runs": done, "exit_0": codes[0], "exit_2": codes[2], "failures": failures,
            "seconds": round(time.perf_counter() - t0, 1)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    if args.runs < 1:
        print("--runs must be at least 1", file=sys.stderr)
        return 2
    out = fuzz(args.runs, args.seed)
    if args.json:
        print(json.dumps({k: v for k, v in out.items() if k != "failures"} | {"failed": len(out["failures"]),
                         "failed_seeds": [f["seed"] for f in out["failures"]]}))
    else:
        print(f"{out['runs']} mutants in {out['seconds']} s: exit 0 {out['exit_0']}, exit 2 {out['exit_2']}, "
              f"failed {len(out['failures'])}")
        for f in out["failures"][:20]:
            print(f"--- seed {f['seed']} ({f['spec']}):\n{f['error']}")
    return 1 if out["failures"] else 0


if __name__ == "__main__":
    sys.exit(main())
