"""Shared paths and fixtures."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
SPECS = ROOT / "specs"
PAPER_SPEC = SPECS / "networks" / "dirusso2023.yaml"
REFERENCE = ROOT.parent / "shared" / "reference" / "dirusso2023"
INIT = REFERENCE / "import" / "initializations"
#: the paper's OpenSim model (the referee's plant)
MODEL = REFERENCE / "import" / "models" / "gait9dof18musc_Thelen_20170320.osim"


def load_script(name: str) -> object:
    """``scripts/NAME.py`` as a module (the scripts are not a package), loaded afresh."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    return script


def reference_file(path: Path) -> Path:
    """A file of the paper's repository (in ../shared); skip when this checkout has none."""
    if not path.exists():
        pytest.skip(f"reference data not available: {path}")
    return path


def reference_parity(c, steps: int = 300, seed: int = 0, jitter: float = 0.0) -> tuple[float, float, np.ndarray]:
    """The lowered network of circuit ``c`` against the numpy reference over ``steps`` random steps
    (sensors uniform in [0, 1], each gait event with probability 0.2, the parameters' values plus
    ``jitter`` standard deviations of noise): the largest difference of the initial states, the
    largest of any step's outputs, and the lowered network's final state."""
    from compiler.lower import lower
    from compiler.reference import ReferenceNetwork

    ln, ref = lower(c, 0.001), ReferenceNetwork(c, 0.001)
    lay = ln.layout
    rng = np.random.default_rng(seed)
    p = np.array(c.parameters.values())
    if jitter:
        p = p + rng.normal(0, jitter, len(c.parameters))
    s = rng.uniform(0, 1, len(lay.sensors))
    x, xr = np.array(ln.init(p, s)).ravel(), ref.init(p, s)
    at_start = float(np.abs(x - xr).max()) if len(x) else 0.0
    worst = 0.0
    for _ in range(steps):
        s = rng.uniform(0, 1, len(lay.sensors))
        e = (rng.uniform(size=len(lay.events)) < 0.2).astype(float)
        a = [np.array(v).ravel() for v in ln.step(x, s, e, p)]
        b = ref.step(xr, s, e, p)
        worst = max(worst, *(float(np.abs(u - v).max()) for u, v in zip(a, b, strict=True)))
        x, xr = a[0], b[0]
    return at_start, worst, x


@pytest.fixture(scope="session")
def paper_circuit():
    from compiler import compile_spec

    return compile_spec(PAPER_SPEC)


_PROBE = """<script>
window.__errors = [];
window.addEventListener('error', e => window.__errors.push(String(e.message || e.type)));
window.addEventListener('load', () => {
  const im = [...document.images];
  document.title = 'PROBE' + JSON.stringify({
    images: im.length,
    decoded: im.filter(i => i.complete && i.naturalWidth > 0 && i.naturalHeight > 0).length,
    sizes: im.map(i => [i.naturalWidth, i.naturalHeight]),
    tables: document.querySelectorAll('table').length,
    rows: document.querySelectorAll('tr').length,
    headings: [...document.querySelectorAll('h1, h2')].map(h => h.textContent),
    errors: window.__errors,
    text: document.body.innerText.length,
  });
});
</script>"""


def chromium() -> str:
    """The headless browser a report is checked in (Debian's ``chromium``); skip, saying how to get it."""
    import shutil

    for name in ("chromium", "chromium-browser", "google-chrome", "chrome"):
        exe = shutil.which(name)
        if exe:
            return exe
    pytest.skip("no headless Chromium on this machine (Debian: apt-get install chromium): the report's "
                "browser check did not run")


def render_in_chromium(page: Path, folder: Path) -> dict:
    """Open ``page`` in headless Chromium and return what the browser made of it: how many images
    it has and how many it decoded (with their pixel sizes), its tables, rows and headings, the
    script errors it raised, and the length of its visible text. The page is read from a copy with
    a probe script added before ``</body>`` (the report itself is left as written); Chromium
    dumps the DOM after the load event, and the probe's figures come back in the title."""
    import json
    import re
    import subprocess

    exe = chromium()
    text = page.read_text()
    assert "</body>" in text, f"{page}: no </body>"
    probe = folder / f"probe_{page.name}"
    probe.write_text(text.replace("</body>", _PROBE + "</body>", 1))
    res = subprocess.run([exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                          "--virtual-time-budget=20000", "--dump-dom", probe.as_uri()],
                         capture_output=True, text=True, timeout=180)
    found = re.search(r"<title>PROBE(.*?)</title>", res.stdout, re.S)
    assert found, f"Chromium did not load {page} (rc {res.returncode}): {res.stderr[-2000:]}"
    import html

    return json.loads(html.unescape(found.group(1)))
