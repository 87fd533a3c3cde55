"""The tutorial's examples exist, compile, and give the numbers the tutorial states."""

from __future__ import annotations

import re

import pytest
from conftest import ROOT

from compiler import compile_spec

TUTORIAL = (ROOT / "docs" / "tutorial.md").read_text()


def yaml_blocks() -> list[str]:
    return re.findall(r"```yaml\n(.*?)```", TUTORIAL, flags=re.S)


@pytest.mark.parametrize(
    "name, total, neurons, edges",
    [("presynaptic_inhibition", 264, 188, 504), ("group_II_synergist", 242, 170, 460),
     ("descending_presynaptic", 243, 171, 460), ("descending_speed", 242, 171, 458),
     ("load_and_vestibular", 249, 186, 472), ("triceps_Ib_shared", 244, 172, 464), ("half_centre_cpg", 221, 174, 403)],
)
def test_example_compiles_as_the_tutorial_says(name, total, neurons, edges):
    path = ROOT / "specs" / "examples" / f"{name}.yaml"
    c = compile_spec(path)
    assert (len(c.parameters), c.graph.number_of_nodes(), c.graph.number_of_edges()) == (total, neurons, edges)
    assert f"{total} parameters" in TUTORIAL or f"\n{total}\n" in TUTORIAL
    # the tutorial shows the file itself (without its comment lines)
    body = "".join(line + "\n" for line in path.read_text().splitlines() if not line.startswith("#"))
    assert any(re.sub(r"\s+#.*", "", b).strip() == re.sub(r"\s+#.*", "", body).strip() for b in yaml_blocks()), name


def test_paper_counts_in_tutorial(paper_circuit):
    c = paper_circuit.parameters.counts()
    assert f"parameters: {c['total']} = {c['reflex']} reflex + {c['cpg']} CPG + {c['balance']} balance" in TUTORIAL
