"""Drawings."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import networkx as nx
import pytest
from conftest import SPECS

from compiler import compile_spec
from compiler.draw import draw, layout, select
from netspec.errors import SpecError


def test_pair_view_holds_agonist_and_antagonists(paper_circuit):
    g = select(paper_circuit, pair="tib_ant")
    assert {d["muscle"] for _, d in g.nodes(data=True) if d["muscle"]} == {"tib_ant", "gastroc", "soleus"}
    assert {d["side"] for _, d in g.nodes(data=True)} == {"right"}
    assert all(g.nodes[u]["muscle"] in ("", "tib_ant", "gastroc", "soleus") for u, v in g.edges())


def test_selection_options(paper_circuit):
    both = select(paper_circuit, muscles=["vasti"], side="all", cpg=False, balance=False)
    assert {d["side"] for _, d in both.nodes(data=True)} == {"right", "left"}
    assert not any(d["kind"] in ("pattern", "rhythm", "balance") for _, d in both.nodes(data=True))
    with pytest.raises(SpecError) as exc:
        select(paper_circuit, muscles=["vastus"])
    assert exc.value.diagnostics[0].code == "unknown-muscle" and "vasti" in exc.value.diagnostics[0].allowed
    with pytest.raises(SpecError):
        select(paper_circuit, side="middle")


def test_layout_puts_layers_in_rows_and_muscles_in_columns(paper_circuit):
    g = select(paper_circuit, pair="gastroc")
    pos = layout(paper_circuit, g).pos
    assert pos["gastroc_r.SN_Ia"][1] > pos["gastroc_r.IN_Ia"][1] > pos["gastroc_r.MN"][1] > pos["P0_r.PF"][1]
    assert pos["gastroc_r.MN"][0] < pos["tib_ant_r.MN"][0]  # agonist and antagonist side by side


def test_svg_has_legend_and_both_edge_kinds(paper_circuit, tmp_path):
    out = tmp_path / "pair.svg"
    draw(paper_circuit, out, pair="gastroc")
    text = out.read_text()
    ET.fromstring(text)  # well-formed
    for word in ("excitatory", "inhibitory", "sensory neuron", "GAS", "TA"):
        assert word in text


@pytest.mark.parametrize("ext", [".png", ".pdf", ".dot", ".graphml", ".json"])
def test_every_format(paper_circuit, tmp_path, ext):
    out = tmp_path / f"c{ext}"
    g = draw(paper_circuit, out, pair="hamstrings")
    data = out.read_bytes()
    assert len(data) > 500
    if ext == ".png":
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
    if ext == ".graphml":
        back = nx.read_graphml(out)
        assert back.number_of_edges() == g.number_of_edges()
        assert back.nodes["hamstrings_r.MN"]["kind"] == "motor"
    if ext == ".json":
        back = json.loads(data)
        assert len(back["links"]) == g.number_of_edges()
    if ext == ".dot":
        text = data.decode()
        assert "arrowhead=tee" in text and "arrowhead=normal" in text and text.count("subgraph cluster_") >= 4


def test_gains_are_labelled_in_dot(tmp_path):
    c = compile_spec(SPECS / "pathologies" / "hyperreflexia.yaml")
    out = tmp_path / "h.dot"
    draw(c, out, pair="soleus")
    assert 'label="x3"' in out.read_text() and 'label="x0.25"' in out.read_text()


def test_unknown_format_writes_nothing(paper_circuit, tmp_path):
    with pytest.raises(SpecError) as exc:
        draw(paper_circuit, tmp_path / "c.bmp")
    assert ".svg" in exc.value.diagnostics[0].allowed
    assert not list(tmp_path.iterdir())


def test_direct_reflexes_are_drawn_from_the_signals_they_read():
    """The Ong 2019 controller has no reflex neurons: its reflexes are drawn from the muscle
    signal (L, V, F), the pelvis tilt (PT) or the constant drive (C0) to the motoneuron."""
    from compiler import compile_spec
    from compiler.draw import select
    from tests.conftest import SPECS

    g = select(compile_spec(SPECS / "networks" / "ong2019.yaml"))
    edges = {(u, v) for u, v, d in g.edges(data=True) if d["action"] == "reflex"}
    assert ("soleus_r.F", "tib_ant_r.MN") in edges      # soleus force inhibits tibialis anterior
    assert ("tib_ant_r.L", "tib_ant_r.MN") in edges     # TA stretch reflex
    assert ("pelvis_tilt_r.PT", "hamstrings_r.MN") in edges
    assert ("feedforward_r.C0", "vasti_r.MN") in edges
    assert not any(d["kind"] == "reflex" for _, d in g.nodes(data=True))  # the stand-in source is not drawn
    assert all(g.nodes[n]["side"] == "right" for n in g)  # the first side only, by default
    only = select(compile_spec(SPECS / "networks" / "ong2019.yaml"), muscles=["tib_ant"])
    assert {u for u, v, d in only.edges(data=True)} <= {"tib_ant_r.L", "feedforward_r.C0", "pelvis_tilt_r.PT"}
