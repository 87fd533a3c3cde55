"""`netspec compare`: runs side by side, their gait figures, and its errors."""

from __future__ import annotations

import base64
import json
import re
from html.parser import HTMLParser

import pytest
from conftest import ROOT

from runtime.cli import main

SCENARIO = ROOT / "specs" / "scenarios" / "dirusso2023_native_stability.yaml"
BEST = ROOT / "results" / "native_stability" / "best.par"


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """A healthy 5 s walk (the pushes at 3 and 4 s included) and the same solution with hyperreflexia
    (the lesion on the scenario's own circuit: it falls at 1.39 s), on the compiled backend."""
    out = tmp_path_factory.mktemp("runs")
    healthy, spastic = out / "healthy", out / "hyperreflexia"
    for folder, extra in ((healthy, []), (spastic, ["--network", str(ROOT / "specs" / "pathologies" / "native" / "hyperreflexia.yaml")])):
        assert main(["simulate", str(SCENARIO), "--params", str(BEST), "--out", str(folder), "--duration", "5", "--backend", "compiled",
                     "--no-report", *extra]) == 0
    return healthy, spastic


class _Tags(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.open: dict[str, int] = {}

    def handle_starttag(self, tag, attrs):
        self.open[tag] = self.open.get(tag, 0) + 1

    def handle_endtag(self, tag):
        self.open[tag] = self.open.get(tag, 0) - 1


def test_compare_writes_one_page_with_the_runs_side_by_side(runs, tmp_path, capsys):
    healthy, spastic = runs
    page = tmp_path / "report.html"
    assert main(["compare", str(healthy), str(spastic), "-o", str(page), "--json"]) == 0
    figs = json.loads(capsys.readouterr().out)
    h, s = figs[str(healthy)], figs[str(spastic)]
    summary = json.loads((healthy / "summary.json").read_text())
    assert h["speed"] == pytest.approx(summary["speed"]) and h["fall_time"] is None and h["cycles"] >= 1
    # a walk: human-like figures
    assert 0.5 < h["stance_right"] < 0.7 and 80 < h["cadence"] < 120 and 40 < h["swing_knee_flexion"] < 80
    assert 10 < h["ankle_range"] < 40 and 0 < h["cci_vasti_hamstrings"] < 100 and 2 < h["cost_of_transport"] < 8
    # the acute lesion falls before a full cycle: no per-cycle figures, its fall time
    assert s["cycles"] == 0 and s["swing_knee_flexion"] is None and 1.0 < s["fall_time"] < 2.0
    text = page.read_text()
    tags = _Tags()
    tags.feed(text)
    assert all(tags.open.get(t, 0) == 0 for t in ("table", "tr", "html", "body", "ul"))
    images = re.findall(r"src='data:image/png;base64,([^']+)'", text)
    assert len(images) == 3 and all(base64.b64decode(b)[:8] == b"\x89PNG\r\n\x1a\n" for b in images)
    assert "No full gait cycle, so not in the plots: hyperreflexia (fell at 1.3" in text
    assert "differences from healthy" in text and "hyperreflexia.yaml" in text  # the variant is named


def test_the_table_prints_the_differences(runs, tmp_path, capsys):
    healthy, spastic = runs
    assert main(["compare", str(healthy), str(spastic), "-o", str(tmp_path / "r.html")]) == 0
    out = capsys.readouterr().out
    assert "2 runs side by side" in out and re.search(r"fall time\s+-\s+1\.3\d+\s+s", out)


@pytest.mark.parametrize("case, words", [("missing", "no summary.json here"), ("folder_out", "is a folder")])
def test_compare_errors_are_located_with_exit_code_2(runs, tmp_path, capsys, case, words):
    healthy, _ = runs
    if case == "missing":
        args = ["compare", str(healthy), str(tmp_path / "nope"), "-o", str(tmp_path / "r.html")]
    else:
        args = ["compare", str(healthy), "-o", str(tmp_path)]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err
    assert not (tmp_path / "r.html").exists()


def test_the_page_renders_in_headless_chromium(runs, tmp_path):
    """The page as a browser shows it: every image decoded at its size, the tables there, no script
    error (skipped, saying so, where no Chromium is installed)."""
    from conftest import render_in_chromium

    healthy, spastic = runs
    page = tmp_path / "report.html"
    assert main(["compare", str(healthy), str(spastic), "-o", str(page)]) == 0
    seen = render_in_chromium(page, tmp_path)
    assert seen["errors"] == []
    assert seen["images"] == 3 and seen["decoded"] == 3
    assert all(w >= 300 and h >= 200 for w, h in seen["sizes"])
    assert seen["tables"] >= 1 and seen["rows"] >= 10 and seen["text"] > 500
