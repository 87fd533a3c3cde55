"""Registries carry behaviour: every registered name has its implementation attached, and an
unknown name is a located error that lists the registered ones."""

import pytest

import compiler.plant.gait  # noqa: F401 - attaches the gait machines
import runtime.backends.compiled  # attaches the compiled backend
import runtime.backends.opensim
import runtime.backends.pybullet  # noqa: F401 - attaches the pybullet backend
from netspec.errors import Location, SpecError
from netspec.registry import BALANCE_SIGNALS, GAIT_MACHINES, OSCILLATORS, Registry
from runtime.backends import PLANT_BACKENDS, backend_class
from runtime.measures import MEASURES

REGISTRIES = {"gait machines": GAIT_MACHINES, "oscillators": OSCILLATORS, "balance signals": BALANCE_SIGNALS,
              "plant backends": PLANT_BACKENDS, "measures": MEASURES}


@pytest.mark.parametrize("name", sorted(REGISTRIES))
def test_every_entry_has_behaviour(name):
    reg = REGISTRIES[name]
    assert len(reg) > 0
    for entry in reg.entries():
        assert entry.impl is not None, f"{name}: {entry.name} has no implementation"
        assert entry.description


def test_unknown_name_is_located_and_lists_the_registered_ones():
    with pytest.raises(SpecError) as e:
        GAIT_MACHINES.get("scnoe", Location("s.yaml", 3, 12), "gait.machine")
    (d,) = e.value.diagnostics
    assert d.format() == ("s.yaml:3:12: error[bad-value]: gait.machine 'scnoe' is not registered (did you mean 'scone'?); "
                          "allowed: load, scone")


def test_unknown_backend_is_refused_before_anything_is_built():
    with pytest.raises(SpecError) as e:
        backend_class("bullet", Location("<command line>"), "--backend")
    assert "--backend 'bullet' is not registered" in str(e.value) and "allowed: compiled, opensim, opensim3, pybullet" in str(e.value)


def test_a_registered_name_without_behaviour_is_a_bug_not_a_user_error():
    reg: Registry[object] = Registry("thing")
    reg.register("a", "described only")
    with pytest.raises(LookupError):
        reg.get("a")
    with pytest.raises(ValueError):
        reg.register("a", "twice")
    with pytest.raises(ValueError):
        reg.implement("b")(object())


def test_the_oscillator_is_looked_up_by_name(monkeypatch):
    """lower() asks the registry for the circuit's oscillator: a new model changes the step."""
    import casadi as ca

    from compiler import compile_spec
    from compiler.lower import lower
    from netspec.registry import Oscillator

    circuit = compile_spec("specs/networks/dirusso2023.yaml")
    entry = next(e for e in OSCILLATORS.entries() if e.name == "phase")
    calls = []
    monkeypatch.setattr(entry, "impl", Oscillator(lambda phi, others, omega, c, ops: calls.append(1) or omega * 0))
    net = lower(circuit, 0.001)
    assert calls  # the registered behaviour built the oscillator's rate
    x = ca.DM(net.init(circuit.parameters.values(), [0.0] * len(net.layout.sensors)))
    lay = net.layout
    x1 = net.step(x, [0.0] * len(lay.sensors), [0.0] * len(lay.events), circuit.parameters.values())[0]
    r = lay.rhythms[0]
    assert float(x1[lay.phase_index(r)]) == pytest.approx(float(x[lay.phase_index(r)]))  # rate 0: the phase holds
