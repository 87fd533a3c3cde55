"""The numerical interface of a lowered circuit: what each entry of each vector means.

Shared by the CasADi lowering (:mod:`compiler.lower`) and the numpy reference
(:mod:`compiler.reference`), and by the runtime that fills the sensor and event vectors. It
decides orders and sizes only; it computes nothing.

Vectors of ``network_step(x, sensors, events, p) -> (x_next, excitation, probes)``:

- ``x``: neuron states ``y`` (sensory, inter and motor neurons, in graph order), then the
  oscillator phases (one per rhythm generator), then the delay lines (slot 0 newest), then, when
  the circuit has drives, the clock (control steps since the start);
- ``sensors``: one channel per plant signal the circuit reads: ``<muscle_id>.<signal>`` for
  muscle receptors and direct reflexes, ``<side>.<signal>`` for leg receptors, ``<signal>.angle``
  and ``<signal>.rate`` for the balance signal and DofReflexes;
- ``events``: ``<side>.<event>`` for every registered event (``heel_strike``, ``toe_off``: 1 on
  the step of the event), then one flag per side and gait state, ``<side>.<state>`` (1 while the
  leg is in that state; a gated connection conducts when any of its states' flags is set);
- ``p``: the parameter table's vector;
- ``excitation``: one per motoneuron, in side-then-muscle order (``muscles``);
- ``probes``: per motoneuron the CPG input, the reflex input and the balance input, in three
  blocks of ``len(muscles)``, and a fourth, the drives' input, when a drive reaches a motoneuron
  (``probe_kinds``).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

from compiler.expand import Circuit
from netspec.registry import GAIT_STATES, MACHINE_EVENTS, RECEPTORS


@dataclass(frozen=True)
class DelayLine:
    """``length`` past samples of sensor channel ``channel``, stored at ``x[start:start+length]``.

    Slot 0 holds the previous step's sample and slot ``length - 1`` the one ``length`` steps
    old, which is what a reader with this delay sees.
    """

    channel: int
    length: int
    start: int


@dataclass(frozen=True)
class NetworkLayout:
    dt: float
    neurons: tuple[str, ...]
    rhythms: tuple[str, ...]
    motors: tuple[str, ...]
    muscles: tuple[str, ...]
    sensors: tuple[str, ...]
    events: tuple[str, ...]
    delay_lines: tuple[DelayLine, ...]
    #: per sensory neuron: (index into sensors, delay line index or -1 when not delayed)
    sensor_input: dict[str, tuple[int, int]]
    #: the balance signal's (angle, rate) channels and their delay lines, or None
    balance_input: tuple[tuple[int, int], tuple[int, int]] | None
    parameters: tuple[str, ...]
    #: per direct-reflex edge (its key): per term (index into sensors, delay line index or -1)
    reflex_input: dict[str, tuple[tuple[int, int], ...]] = field(default_factory=dict)
    #: per rhythm reset by ``load_onset``: (its leg-load channel, a delay line one step longer than
    #: the reset delay, so that it holds the delayed load and the step before it)
    reset_input: dict[str, tuple[int, int]] = field(default_factory=dict)
    #: the drives' nodes (their schedules read the clock, the last entry of ``x``: control steps since the start)
    drives: tuple[str, ...] = ()
    #: the probe blocks: the CPG, reflex and balance inputs, and the drives' when one reaches a motoneuron
    probe_kinds: tuple[str, ...] = ("cpg", "reflex", "balance")
    #: efferent delays: per muscle with one, a line of its past excitations (``channel`` indexes
    #: ``motors``; slot 0 the previous step's, slot ``length - 1`` the one the muscle receives)
    efferent_lines: tuple[DelayLine, ...] = ()

    @property
    def has_clock(self) -> bool:
        return bool(self.drives)

    @property
    def clock_index(self) -> int:
        """Where the clock is in ``x`` (the step count; time is ``clock * dt``)."""
        assert self.has_clock
        return self.n_x - 1

    @property
    def n_x(self) -> int:
        return (len(self.neurons) + len(self.rhythms) + sum(d.length for d in self.delay_lines)
                + sum(d.length for d in self.efferent_lines) + int(self.has_clock))

    @property
    def probes(self) -> tuple[str, ...]:
        return tuple(f"{m}.{k}" for k in self.probe_kinds for m in self.motors)

    @property
    def state_names(self) -> tuple[str, ...]:
        names = [f"{n}.y" for n in self.neurons] + [f"{r}.phase" for r in self.rhythms]
        for d in self.delay_lines:
            names += [f"{self.sensors[d.channel]}[t-{k + 1}]" for k in range(d.length)]
        for d in self.efferent_lines:
            names += [f"{self.muscles[d.channel]}.excitation[t-{k + 1}]" for k in range(d.length)]
        return tuple(names + (["clock"] if self.has_clock else []))

    def neuron_index(self, node: str) -> int:
        return self.neurons.index(node)

    def phase_index(self, node: str) -> int:
        return len(self.neurons) + self.rhythms.index(node)

    def event_index(self, side: str, what: str) -> int:
        return self.events.index(f"{side}.{what}")


def steps_of(delay: float, dt: float) -> int:
    """A delay in whole control steps, rounded half up; a warning when it is not a whole number."""
    n = int(math.floor(delay / dt + 0.5))
    if abs(delay / dt - n) > 1e-9:
        warnings.warn(f"a delay of {delay * 1e3:g} ms is not a whole number of {dt * 1e3:g} ms steps: "
                      f"using {n * dt * 1e3:g} ms", RuntimeWarning, stacklevel=3)
    return n


def make_layout(circuit: Circuit, dt: float) -> NetworkLayout:
    """Orders and sizes of every vector for ``circuit`` at control step ``dt``."""
    if dt <= 0:
        raise ValueError("dt must be positive")
    g = circuit.graph
    spec = circuit.spec
    neurons = tuple(n for n, d in g.nodes(data=True) if d["kind"] in ("sensory", "inter", "motor"))
    rhythms = tuple(n for n, d in g.nodes(data=True) if d["kind"] == "rhythm")
    motor_pop = next(p for p, d in spec.populations.items() if d.kind == "motor")
    motors, muscles, efferent = [], [], []
    for s in spec.sides.names.values():
        for m in spec.muscles:
            node = f"{m}{s.suffix}.{motor_pop}"
            motors.append(node)
            muscles.append(f"{m}{s.suffix}")
            efferent.append(steps_of(spec.muscles[m].efferent_delay, dt))
    sensors: list[str] = []

    def channel(name: str) -> int:
        if name not in sensors:
            sensors.append(name)
        return sensors.index(name)

    lines: list[tuple[int, int]] = []  # (channel, length), in order of first use

    def line(ch: int, n: int) -> int:
        if n == 0:
            return -1
        key = (ch, n)
        if key not in lines:
            lines.append(key)
        return lines.index(key)

    sensor_input: dict[str, tuple[int, int]] = {}
    side_order, muscle_order, pop_order = list(spec.sides.names), list(spec.muscles), list(spec.populations)
    sensory = sorted(
        (n for n in neurons if g.nodes[n]["kind"] == "sensory"),
        key=lambda n: (side_order.index(g.nodes[n]["side"]) if g.nodes[n]["side"] else -1,
                       muscle_order.index(g.nodes[n]["muscle"]) if g.nodes[n]["muscle"] else len(muscle_order),
                       pop_order.index(g.nodes[n]["population"]), n),
    )
    for n in sensory:
        d = g.nodes[n]
        rec = RECEPTORS[d["receptor"]]
        name = {"muscle": f"{d['muscle_id']}.{rec.signal}", "leg": f"{d['side']}.{rec.signal}", "body": rec.signal}[rec.scope]
        ch = channel(name)
        sensor_input[n] = (ch, line(ch, steps_of(d["delay"], dt)))
    balance_input = None
    pds = [n for n, d in g.nodes(data=True) if d["kind"] == "balance"]
    if pds:
        d = g.nodes[pds[0]]
        n_b = steps_of(d["delay"], dt)
        a, r = channel(f"{d['signal']}.angle"), channel(f"{d['signal']}.rate")
        balance_input = ((a, line(a, n_b)), (r, line(r, n_b)))
    reflex_input: dict[str, tuple[tuple[int, int], ...]] = {}
    for _, _, key, d in g.edges(keys=True, data=True):
        if d["action"] == "reflex":
            n_r = steps_of(d["delay"], dt)
            reflex_input[key] = tuple((ch, line(ch, n_r)) for ch in (channel(t.channel) for t in d["terms"]))
    reset_input: dict[str, tuple[int, int]] = {}
    for r in rhythms:
        d = g.nodes[r]
        if d["reset"] == "load_onset":
            ch = channel(f"{d['side']}.leg_load")
            reset_input[r] = (ch, line(ch, steps_of(d["reset_delay"], dt) + 1))
    events = [f"{side}.{ev}" for side in spec.sides.names for ev in MACHINE_EVENTS]
    events += [f"{side}.{st}" for side in spec.sides.names for st in GAIT_STATES]
    start = len(neurons) + len(rhythms)
    delay_lines = []
    for ch, n in lines:
        delay_lines.append(DelayLine(ch, n, start))
        start += n
    efferent_lines = []
    for k, n in enumerate(efferent):
        if n > 0:
            efferent_lines.append(DelayLine(k, n, start))
            start += n
    drives = tuple(n for n, d in g.nodes(data=True) if d["kind"] == "drive")
    to_motors = any(g.nodes[u]["kind"] == "drive" for u, v in g.edges() if g.nodes[v]["kind"] == "motor")
    return NetworkLayout(
        dt=dt,
        neurons=neurons,
        rhythms=rhythms,
        motors=tuple(motors),
        muscles=tuple(muscles),
        sensors=tuple(sensors),
        events=tuple(events),
        delay_lines=tuple(delay_lines),
        sensor_input=sensor_input,
        balance_input=balance_input,
        parameters=circuit.parameters.names,
        reflex_input=reflex_input,
        reset_input=reset_input,
        drives=drives,
        probe_kinds=("cpg", "reflex", "balance", "drive") if to_motors else ("cpg", "reflex", "balance"),
        efferent_lines=tuple(efferent_lines),
    )
