"""Expansion: a validated spec becomes a neuron graph and its parameter table.

Rules are expanded over every muscle and side (SCONE's ReflexRule semantics: a rule is applied
with each muscle as the agonist; ``antagonist`` means each muscle it lists), then the spec's
overlay patches are applied in order, then neurons left without connections are dropped.

Graph conventions (``networkx.MultiDiGraph``):

- nodes ``<muscle><suffix>.<population>`` (``gastroc_r.SN_Ia``), pattern neurons
  ``<pattern><suffix>.<population>`` (``P0_r.PF``), rhythm generators ``cpg<suffix>.RG`` and
  balance controllers ``balance<suffix>.PD``, direct reflexes' source ``reflex<suffix>.RX``, drives
  ``<drive>.DRV`` (``<drive><suffix>.DRV`` per side; ``schedule`` and ``schedule_parameters``); attributes ``kind``, ``population``, ``muscle``,
  ``side``, ``activation``, ``receptor``, ``tau``, ``delay``, ``layer`` ...
- edges with ``rule``, ``action`` (excite, inhibit, pattern, balance, reflex, phase, coupling,
  frequency: a drive added to an oscillator's omega), ``sign``
  (+1, -1, or 0 when the parameter carries the sign), ``parameter`` (its name, or several joined
  by commas for the balance PD), ``parameters`` (a tuple), ``gain`` (a fixed multiplier set by
  patches, 1 by default) and ``states`` (gait states that gate it; empty: always on). A direct
  reflex's edge also carries ``terms`` (per term: sensor channel, gain parameter, offset parameter
  or constant, allow_negative, +1 for ``signal - offset`` or -1 for ``offset - signal``),
  ``constant`` (its C0 parameter or ""), ``delay``, ``clamp`` (min, max) and ``reflex_kind``
  (muscle, dof or feedforward);
- graph attribute ``gait``: the gait machine (``machine``, and per threshold a parameter name or
  a constant), or None.
"""

from __future__ import annotations

import difflib
import fnmatch
import re
from collections import Counter
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import Any, NamedTuple

import networkx as nx

from compiler.params import Parameter, ParameterTable
from netspec.checks import REFLEX_CHANNELS, inhibit_default, reflex_states, sign_problem
from netspec.errors import Diagnostic, Location, SpecError, allowed_list
from netspec.loader import LoadedSpec, load_spec
from netspec.models import (
    PARAMETER_NAME,
    SCHEDULE_FIELDS,
    AddPatch,
    EdgeSpec,
    Muscle,
    NetworkSpec,
    Reflex,
    RemovePatch,
    Rule,
    ScalePatch,
    SetPatch,
)
from netspec.priors import Prior
from netspec.registry import ACTIVATIONS, BALANCE_SIGNALS, RECEPTORS, state_mask

SIGN = {"excite": 1, "inhibit": -1, "signed": 0}  # 0: the parameter carries the sign
LAYER = {"rhythm": 0, "pattern": 1, "sensory": 2, "inter": 3, "motor": 4, "balance": 1, "reflex": 1, "drive": 0}
# What a node that is not a muscle's neuron (rhythm, pattern, balance, reflex) carries for the
# attributes every node has; a neuron sets them all from its population and muscle.
NODE_DEFAULTS: dict[str, Any] = {"muscle": "", "muscle_id": "", "segment": "", "activation": "", "tau": 0.0,
                                 "receptor": "", "signal": "", "delay": 0.0, "offset_parameter": ""}
#: SCONE's defaults of a gait machine's thresholds (GaitStateController), when a spec leaves one out.
GAIT_DEFAULTS = {"stance_load_threshold": 0.1, "swing_load_threshold": None, "landing_threshold": 0.0,
                 "late_stance_threshold": 0.0}
#: Per direct-reflex channel: (gain suffix, offset suffix, SCONE's default offset, default allow_negative).
class ReflexChannel(NamedTuple):
    """A direct reflex's channel as SCONE names and defaults it."""

    gain: str  # the gain parameter's suffix (KL, KV, ...)
    offset: str  # the offset parameter's suffix (L0, V0, ...)
    offset_default: float  # the offset when the spec gives none
    allow_negative: bool  # SCONE's default: whether the term may go below 0
    signal: str  # the sensor channel's signal


class ReflexTerm(NamedTuple):
    """One term of a direct reflex's edge: ``sign * gain * (signal(channel) - offset)``, cut at 0
    unless ``allow_negative`` (a typed record, serialized as a plain tuple)."""

    channel: str
    gain: str  # parameter name
    offset: str | float  # parameter name, or a constant
    allow_negative: bool
    sign: int  # +1: muscle reflexes; -1: DofReflex (P0 - q)


REFLEX_TERMS: dict[tuple[str, str], ReflexChannel] = {
    ("muscle", "length"): ReflexChannel("KL", "L0", 1.0, True, "fiber_length_norm"),
    ("muscle", "velocity"): ReflexChannel("KV", "V0", 0.0, False, "fiber_velocity_norm"),
    ("muscle", "force"): ReflexChannel("KF", "F0", 0.0, True, "tendon_force_norm"),
    ("dof", "position"): ReflexChannel("KP", "P0", 0.0, True, "angle"),
    ("dof", "velocity"): ReflexChannel("KV", "V0", 0.0, True, "rate"),
}
_REMOVABLE_KINDS = {"weight", "offset", "pattern_weight", "balance_gain", "reflex_gain", "reflex_offset", "reflex_constant"}


@dataclass(frozen=True)
class Circuit:
    """An expanded network: the graph, the parameter table, and what made them."""

    name: str
    graph: nx.MultiDiGraph
    parameters: ParameterTable
    spec: NetworkSpec
    files: tuple[str, ...] = ()
    warnings: tuple[Diagnostic, ...] = field(default=())
    #: Parameters the spec's rules made but its patches removed (with the neurons they left
    #: without effect). A parameter file of the base spec may name them: they are not errors.
    removed: tuple[str, ...] = ()

    def summary(self) -> dict[str, Any]:
        """Counts of parameters, neurons and edges (the ``netspec compile --json`` payload)."""
        g = self.graph
        by_action = Counter(d["action"] for _, _, d in g.edges(data=True))
        by_rule = Counter(d["rule"] for _, _, d in g.edges(data=True))
        neurons_by_kind = Counter(d["kind"] for _, d in g.nodes(data=True))
        neurons_by_pop = Counter(d["population"] for _, d in g.nodes(data=True))
        gated = sum(1 for _, _, d in g.edges(data=True) if d["states"])
        scaled = sum(1 for _, _, d in g.edges(data=True) if d["gain"] != 1.0)
        return {
            "name": self.name,
            "files": list(self.files),
            "parameters": {
                **self.parameters.counts(),
                "by_kind": dict(sorted(self.parameters.counts_by_kind().items())),
                "fixed": sum(p.fixed for p in self.parameters),
            },
            "neurons": {
                "total": g.number_of_nodes(),
                "by_kind": dict(sorted(neurons_by_kind.items())),
                "by_population": dict(sorted(neurons_by_pop.items())),
            },
            "edges": {
                "total": g.number_of_edges(),
                "by_action": dict(sorted(by_action.items())),
                "by_rule": dict(sorted(by_rule.items())),
                "gated": gated,
                "scaled": scaled,
            },
            "muscles": list(self.spec.muscles),
            "sides": list(self.spec.sides.names),
            "warnings": [w.format() for w in self.warnings],
        }


class _Builder:
    """Mutable state of one expansion; :func:`expand` returns its frozen result."""

    def __init__(self, loaded: LoadedSpec) -> None:
        self.loaded = loaded
        self.spec = loaded.spec
        self.where = loaded.where
        self.g = nx.MultiDiGraph(name=self.spec.name)
        self.params: dict[str, Parameter] = {}
        self.param_owner: dict[str, tuple] = {}
        self.diags: list[Diagnostic] = []
        self.rules: dict[str, Rule] = dict(self.spec.rules)
        self.rule_loc: dict[str, tuple] = {n: ("rules", n) for n in self.spec.rules}
        self.removed_rules: set[str] = set()
        self.shared = self.spec.sides.share_parameters
        self.inhibit = inhibit_default(self.spec)
        #: (maker, other maker, same connection) -> [first name, how many names, where]
        self.collisions: dict[tuple, list] = {}
        #: the CPG's frequency-drive edges (drive node, rhythm generator, gain), made once the drives exist
        self.pending_frequency: list[tuple[str, str, str]] = []

    # -- helpers ---------------------------------------------------------------------
    def weight_prior(self, action: str, given: Prior | None) -> Prior:
        """A connection's weight prior: its own, else the default of its action (a signed one has
        none: the checker refuses a signed rule or edge without its prior before expansion)."""
        if given is not None:
            return given
        if action == "signed":
            raise AssertionError("a signed connection without a prior passed the checker")
        return self.spec.defaults.excite if action == "excite" else self.inhibit

    def error(self, code: str, msg: str, loc: Location | None, allowed: str | None = None) -> None:
        self.diags.append(Diagnostic(code, msg, loc, allowed))

    def muscle_id(self, muscle: str, side: str) -> str:
        return muscle + self.spec.sides.names[side].suffix

    def pname_muscle(self, muscle: str, side: str) -> str:
        """A muscle as it appears in parameter names (with suffix when sides do not share)."""
        return muscle if self.shared else self.muscle_id(muscle, side)

    def segment(self, muscle: str) -> str:
        return self.spec.muscles[muscle].segment or self.spec.defaults.segment

    def add_param(self, name: str, owner: tuple, loc_path: tuple, side: str, **kw: Any) -> str:
        """Create a parameter (or register one more side on a shared one)."""
        if name in self.params:
            if self.param_owner[name] != owner:
                other = self.param_owner[name]
                same_pair = owner[1:] == other[1:] and owner[0] != other[0]
                own_template = loc_path[0] == "rules" and self.rules.get(loc_path[-1]) is not None \
                    and self.rules[loc_path[-1]].parameter
                if own_template:
                    where = self.where(*loc_path, "parameter")
                elif "weight" in self.spec.naming.model_fields_set:  # the spec's own naming: the root cause
                    where = self.where("naming", "weight")
                else:
                    where = self.where(*loc_path)
                key = (owner[0], other[0], same_pair)
                first = self.collisions.setdefault(key, [name, 0, where])
                first[1] += 1  # one error per pair of rules, counting the names (not one per muscle)
                return name
            p = self.params[name]
            if side and side not in p.sides:
                self.params[name] = replace(p, sides=(*p.sides, side))
            return name
        prior: Prior = kw.pop("prior")
        self.params[name] = Parameter(
            name=name,
            prior=prior,
            value=prior.mean,
            fixed=prior.is_constant,
            sides=(side,) if side else tuple(self.spec.sides.names),
            location=self.where(*loc_path),
            **kw,
        )
        self.param_owner[name] = owner
        return name

    def neuron(self, muscle: str, side: str, pop: str) -> str:
        """The node of ``pop`` for ``muscle`` on ``side``, created on first use."""
        mid = self.muscle_id(muscle, side)
        node = f"{mid}.{pop}"
        if node in self.g:
            return node
        p = self.spec.populations[pop]
        m: Muscle = self.spec.muscles[muscle]
        attrs: dict[str, Any] = {
            "kind": p.kind,
            "population": pop,
            "muscle": muscle,
            "muscle_id": mid,
            "side": side,
            "segment": self.segment(muscle),
            "activation": p.activation,
            "tau": p.tau or self.spec.defaults.tau,
            "receptor": p.receptor or "",
            "signal": RECEPTORS[p.receptor].signal if p.receptor else "",
            "delay": self.afferent_delay(p, m) if p.kind == "sensory" else 0.0,
            "offset_parameter": "",
            "synaptic_input": p.synaptic_input,
            "label": p.label or pop,
            "muscle_label": m.label or muscle,
            "layer": LAYER[p.kind],
        }
        if p.offset is not None:
            name = self.spec.naming.offset.format(
                muscle=self.pname_muscle(muscle, side),
                segment=self.segment(muscle),
                pop=pop,
                offset=p.offset.name,
                side=side,
            )
            attrs["offset_parameter"] = self.add_param(
                name, ("population " + pop, muscle, pop), ("populations", pop, "offset"), side,
                prior=p.offset.prior, group="reflex", kind="offset", origin=f"populations.{pop}.offset",
            )
        self.g.add_node(node, **attrs)
        return node

    @staticmethod
    def afferent_delay(p: Any, m: Muscle) -> float:
        """A sensory neuron's delay: its population's, else its receptor's own, else its muscle's."""
        if p.delay is not None:
            return p.delay
        own = RECEPTORS[p.receptor].delay if p.receptor in RECEPTORS else None
        return own if own is not None else m.delay

    def add_node(self, node: str, kind: str, population: str, side: str, label: str, muscle_label: str,
                 **attrs: Any) -> None:
        """A node that is not a muscle's neuron: :data:`NODE_DEFAULTS` for what ``attrs`` leaves out."""
        self.g.add_node(node, kind=kind, population=population, side=side, label=label, muscle_label=muscle_label,
                        layer=LAYER[kind], **{**NODE_DEFAULTS, **attrs})

    def add_edge(self, u: str, v: str, **attrs: Any) -> None:
        attrs.setdefault("gain", 1.0)
        attrs.setdefault("states", ())
        attrs.setdefault("parameters", (attrs["parameter"],) if attrs.get("parameter") else ())
        attrs.setdefault("parameter", ",".join(attrs["parameters"]))
        self.g.add_edge(u, v, key=f"{u}->{v}#{attrs['rule']}", **attrs)

    # -- rules -----------------------------------------------------------------------
    def resolve(self, role: str, muscle: str) -> list[str]:
        m = self.spec.muscles[muscle]
        if role == "agonist":
            return [muscle]
        if role == "antagonist":
            return list(m.antagonists)
        if role == "synergist":
            return list(m.synergists)
        if role == "extensor":
            return [muscle] if m.role in ("extensor", "both") else []
        if role == "flexor":
            return [muscle] if m.role in ("flexor", "both") else []
        raise AssertionError(role)

    def applies(self, rule: Rule, muscle: str) -> bool:
        w = rule.when
        if w is None:
            return True
        m = self.spec.muscles[muscle]
        if w.muscles and not any(fnmatch.fnmatchcase(muscle, g) for g in w.muscles):
            return False
        if w.tags and not set(w.tags) <= set(m.tags):
            return False
        if w.roles:
            mine = {"extensor", "flexor"} if m.role == "both" else {m.role}
            if not mine & set(w.roles):
                return False
        return True

    def expand_rules(self, rules: dict[str, Rule]) -> None:
        """Expand rules muscle by muscle (SCONE's parameter order), then the rules from group
        populations group by group; normalize the weights of rules that ask; warn on rules without edges."""
        counts = dict.fromkeys(rules, 0)
        by_group = {n for n, r in rules.items() if r.source.population
                    and self.spec.populations[r.source.population].scope == "group"}
        for muscle in self.spec.muscles:
            for name, rule in rules.items():
                if name not in by_group and self.applies(rule, muscle):
                    counts[name] += self.expand_rule_for(name, rule, muscle)
        for group in self.spec.groups:
            for name in (n for n in rules if n in by_group):
                rule = rules[name]
                if rule.when is None or not rule.when.muscles or any(fnmatch.fnmatchcase(group, g) for g in rule.when.muscles):
                    counts[name] += self.expand_group_rule(name, rule, group)
        for name, rule in rules.items():
            if rule.normalize:
                into = Counter(v for _, v, d in self.g.edges(data=True) if d["rule"] == name)
                for _, v, d in self.g.edges(data=True):
                    if d["rule"] == name:
                        d["gain"] /= into[v]
        for name, n in counts.items():
            if n == 0:
                self.warn_no_edge(name)

    def group_muscles(self, group: str) -> list[str]:
        g = self.spec.groups[group]
        return list(g) if isinstance(g, list) else list(g.muscles)

    def group_relation(self, group: str, role: str) -> list[str]:
        """The groups ``role`` names relative to ``group``: itself, its antagonists, its related ones."""
        g = self.spec.groups[group]
        if role == "agonist":
            return [group]
        if isinstance(g, list):
            return []
        return list(g.antagonists if role == "antagonist" else g.related if role == "synergist" else [])

    def expand_group_rule(self, name: str, rule: Rule, group: str) -> int:
        """A rule from a group population, with ``group`` as the agonist: its target role resolves
        to groups (itself, its antagonists, its related groups) and then to their neurons of the
        target population (their group neuron, their muscles' neurons, the leg's or the body's)."""
        src_pop, dst_pop = rule.source.population, rule.target.population
        sp, tp = self.spec.populations[src_pop], self.spec.populations[dst_pop]
        if group not in (sp.groups or list(self.spec.groups)):
            return 0
        prior = self.weight_prior(rule.action, rule.prior)
        contra = rule.target.side == "contralateral"
        template = rule.parameter or (self.spec.naming.commissural if contra else self.spec.naming.weight)
        states = tuple(rule.when.states) if rule.when and rule.when.states else ()
        gate = state_mask(states) if states else ""
        role = rule.target.role
        groups = self.group_relation(group, "agonist" if role in ("extensor", "flexor") else role)
        count = 0
        for side in self.spec.sides.names:
            u = self.coarse_neuron(group, side, src_pop)
            s_name = group if self.shared else group + self.spec.sides.names[side].suffix
            for dside in self.target_sides(side, contra):
                targets: list[tuple[str, tuple[str, str, str]]] = []
                if tp.scope == "group":
                    targets = [(self.coarse_neuron(g, dside, dst_pop), (g if self.shared else g + self.spec.sides.names[dside].suffix,
                                                                        "ALL", g))
                               for g in groups if g in (tp.groups or list(self.spec.groups))]
                else:
                    members = list(dict.fromkeys(m for g in groups for m in self.group_muscles(g)))
                    if role in ("extensor", "flexor"):
                        members = [m for m in members if self.resolve(role, m)]
                    for m in members:
                        targets += [t for t in self.neurons_for(m, dside, dst_pop) if t not in targets]
                for v, (d_name, d_seg, d_owner) in targets:
                    if self.g.has_edge(u, v, f"{u}->{v}#{name}"):
                        continue
                    pname = template.format(src=s_name, dst=d_name, src_segment="ALL", dst_segment=d_seg, src_pop=src_pop,
                                            dst_pop=dst_pop, rule=name, side=side)
                    if gate and rule.parameter is None:
                        pname = f"{gate}.{pname}"
                    self.add_param(pname, (f"rule {name}", group, d_owner, src_pop, dst_pop), self.rule_loc[name], side,
                                   prior=prior, group="reflex", kind="weight", origin=name)
                    self.add_edge(u, v, rule=name, action=rule.action, sign=SIGN[rule.action], parameter=pname, states=states)
                    count += 1
        return count

    def expand_rule_for(self, name: str, rule: Rule, muscle: str) -> int:
        loc_path = self.rule_loc[name]
        prior = self.weight_prior(rule.action, rule.prior)
        template = rule.parameter or self.spec.naming.weight
        states = tuple(rule.when.states) if rule.when and rule.when.states else ()
        gate = state_mask(states) if states else ""
        if rule.source.drive is not None:
            return self.expand_drive_rule(name, rule, muscle, prior, states, gate)
        count = 0
        contra = rule.target.side == "contralateral"
        if contra and rule.parameter is None:
            template = self.spec.naming.commissural
        for src in self.resolve(rule.source.role, muscle):
            for dst in self.resolve(rule.target.role, muscle):
                for side in self.spec.sides.names:
                    us = self.neurons_for(src, side, rule.source.population)
                    for dside in self.target_sides(side, contra):
                        vs = self.neurons_for(dst, dside, rule.target.population)
                        for u, (s_name, s_seg, s_owner) in us:
                            for v, (d_name, d_seg, d_owner) in vs:
                                if self.g.has_edge(u, v, f"{u}->{v}#{name}"):
                                    continue  # coarser neurons: another agonist made this connection
                                pname = template.format(
                                    src=s_name, dst=d_name, src_segment=s_seg, dst_segment=d_seg,
                                    src_pop=rule.source.population, dst_pop=rule.target.population, rule=name, side=side,
                                )
                                if gate and rule.parameter is None:
                                    pname = f"{gate}.{pname}"  # SCONE prefixes state-gated parameters
                                owner = (f"rule {name}", s_owner, d_owner, rule.source.population, rule.target.population)
                                self.add_param(pname, owner, loc_path, side, prior=prior, group="reflex", kind="weight",
                                               origin=name)
                                self.add_edge(u, v, rule=name, action=rule.action, sign=SIGN[rule.action], parameter=pname,
                                              states=states)
                                count += 1
        return count

    def target_sides(self, side: str, contra: bool) -> list[str]:
        """The sides a rule's target is on: the source's own, or (commissural) every other one."""
        return [o for o in self.spec.sides.names if o != side] if contra else [side]

    def neurons_for(self, muscle: str, side: str, pop: str) -> list[tuple[str, tuple[str, str, str]]]:
        """The neurons of ``pop`` that hold ``muscle`` on ``side`` (created on first use), each with
        its (name in parameter names, segment, owner): the muscle's own for a muscle population;
        its groups', its leg's or the body's for a coarser one (none when no group of the
        population holds the muscle)."""
        p = self.spec.populations[pop]
        if p.scope == "muscle":
            return [(self.neuron(muscle, side, pop), (self.pname_muscle(muscle, side), self.segment(muscle), muscle))]
        suffix = self.spec.sides.names[side].suffix
        if p.scope == "group":
            owners = [g for g in (p.groups or list(self.spec.groups)) if g in self.spec.groups
                      and muscle in self.group_muscles(g)]
        else:
            owners = [p.scope]  # "leg" or "body"
        out = []
        for owner in owners:
            body = p.scope == "body"
            name = owner if body or self.shared else owner + suffix
            out.append((self.coarse_neuron(owner, "" if body else side, pop), (name, "ALL", owner)))
        return out

    def coarse_neuron(self, owner: str, side: str, pop: str) -> str:
        """The neuron of a group, leg or body population (``<group><suffix>.<pop>``,
        ``leg<suffix>.<pop>``, ``body.<pop>``), created on first use."""
        suffix = self.spec.sides.names[side].suffix if side else ""
        node = f"{owner}{suffix}.{pop}"
        if node in self.g:
            return node
        p = self.spec.populations[pop]
        rec = RECEPTORS.get(p.receptor) if p.receptor else None
        attrs: dict[str, Any] = {
            "kind": p.kind, "population": pop, "muscle": "", "muscle_id": f"{owner}{suffix}", "side": side,
            "segment": "ALL", "activation": p.activation, "tau": p.tau or self.spec.defaults.tau,
            "receptor": p.receptor or "", "signal": rec.signal if rec else "",
            "delay": (p.delay if p.delay is not None else (rec.delay or 0.0)) if p.kind == "sensory" else 0.0,
            "offset_parameter": "", "synaptic_input": p.synaptic_input, "label": p.label or pop, "muscle_label": owner,
            "layer": LAYER[p.kind], "scope": p.scope,
        }
        if p.offset is not None:
            name = self.spec.naming.offset.format(muscle=owner if not side or self.shared else owner + suffix,
                                                  segment="ALL", pop=pop, offset=p.offset.name, side=side)
            attrs["offset_parameter"] = self.add_param(
                name, ("population " + pop, owner, pop), ("populations", pop, "offset"), side,
                prior=p.offset.prior, group="reflex", kind="offset", origin=f"populations.{pop}.offset",
            )
        self.g.add_node(node, **attrs)
        return node

    def expand_drive_rule(self, name: str, rule: Rule, muscle: str, prior: Prior, states: tuple[str, ...],
                          gate: str) -> int:
        """A rule from a drive: one connection per side from the drive's node (the body's, or the
        side's own) to each target the agonist resolves to, named by ``naming.drive_weight``."""
        drive = rule.source.drive
        count = 0
        contra = rule.target.side == "contralateral"
        for dst in self.resolve(rule.target.role, muscle):
            for side in self.spec.sides.names:
                u = self.drive_node(drive, side)
                for dside in self.target_sides(side, contra):
                    for v, (d_name, d_seg, d_owner) in self.neurons_for(dst, dside, rule.target.population):
                        if self.g.has_edge(u, v, f"{u}->{v}#{name}"):
                            continue
                        pname = (rule.parameter or self.spec.naming.drive_weight).format(
                            drive=self.drive_pname(drive, side) + (".contra" if contra else ""), dst=d_name,
                            dst_segment=d_seg, dst_pop=rule.target.population, rule=name, side=side,
                            # a rule's own template is a weight template: its source fields name the drive
                            src=self.drive_pname(drive, side), src_segment="ALL", src_pop="DRV",
                        )
                        if gate and rule.parameter is None:
                            pname = f"{gate}.{pname}"
                        owner = (f"rule {name}", f"drive {drive}", d_owner, "DRV", rule.target.population)
                        self.add_param(pname, owner, self.rule_loc[name], side, prior=prior, group="drive", kind="weight",
                                       origin=name)
                        self.add_edge(u, v, rule=name, action=rule.action, sign=SIGN[rule.action], parameter=pname,
                                      states=states)
                        count += 1
        return count

    # -- drives ----------------------------------------------------------------------
    def drive_pname(self, drive: str, side: str) -> str:
        """A drive as parameter names call it: with the side suffix for a per-side drive whose
        sides do not share parameters."""
        d = self.spec.drives[drive]
        return drive if d.scope == "body" or self.shared else drive + self.spec.sides.names[side].suffix

    def drive_node(self, drive: str, side: str) -> str:
        d = self.spec.drives[drive]
        return f"{drive}.DRV" if d.scope == "body" else f"{drive}{self.spec.sides.names[side].suffix}.DRV"

    def expand_drives(self) -> None:
        """Each drive's node(s) and its schedule's parameters (one per number, ``naming.drive``), and
        the CPG's frequency drive's edges (``frequency``: drive -> rhythm generator)."""
        for name, d in self.spec.drives.items():
            sides = [""] if d.scope == "body" else list(self.spec.sides.names)
            for side in sides:
                node = self.drive_node(name, side or next(iter(self.spec.sides.names)))
                params = []
                for f in SCHEDULE_FIELDS[d.schedule.kind]:
                    pname = self.spec.naming.drive.format(drive=self.drive_pname(name, side) if side else name, field=f,
                                                          side=side)
                    params.append(self.add_param(pname, ("drive", name, f), ("drives", name, "schedule", f), side,
                                                 prior=getattr(d.schedule, f), group="drive", kind="drive_value",
                                                 origin=f"drives.{name}.schedule.{f}"))
                if node not in self.g:
                    self.add_node(node, "drive", "DRV", side, d.label or name, "drive", drive=name,
                                  schedule=d.schedule.kind, schedule_parameters=tuple(params))
        for u, v, gain in self.pending_frequency:
            self.add_edge(u, v, rule="cpg", action="frequency", sign=0, parameter=gain)

    # -- CPG and balance -------------------------------------------------------------
    def expand_cpg(self) -> None:
        cpg = self.spec.cpg
        if cpg is None:
            return
        omega = self.add_param(
            self.spec.naming.omega.format(side=""), ("cpg",), ("cpg", "omega"), "",
            prior=cpg.omega, group="cpg", kind="omega", origin="cpg.omega",
        )
        rgs = []
        for side, s in self.spec.sides.names.items():
            node = f"cpg{s.suffix}.RG"
            off = self.add_param(
                self.spec.naming.phase_offset.format(side=side), ("cpg phase", side), ("cpg", "phase_offset"), side,
                prior=cpg.phase_offset, group="cpg", kind="phase_offset", origin="cpg.phase_offset",
            )
            self.add_node(
                node, "rhythm", "RG", side, "RG", "CPG", oscillator=cpg.oscillator,
                omega_parameter=omega, phase_offset_parameter=off, coupling=cpg.coupling, reset=cpg.reset or "",
                reset_delay=cpg.reset_delay, reset_threshold=cpg.reset_threshold,
                initial_phase=cpg.initial_phase.get(side, 0.0),
            )
            rgs.append(node)
            fd = cpg.frequency_drive
            if fd is not None:  # the drive's node of this side (or the body's) reaches this oscillator
                gain = self.add_param(
                    self.spec.naming.frequency_drive.format(drive=self.drive_pname(fd.drive, side), side=side),
                    ("cpg frequency drive",), ("cpg", "frequency_drive", "gain"), side, prior=fd.gain, group="drive",
                    kind="weight", origin="cpg.frequency_drive",
                )
                self.pending_frequency.append((self.drive_node(fd.drive, side), node, gain))
        for a in rgs:
            for b in rgs:
                if a != b:
                    self.add_edge(a, b, rule="cpg", action="coupling", sign=0, parameter="")

    def expand_patterns(self) -> None:
        cpg = self.spec.cpg
        if cpg is None:
            return
        targets = [m for m in self.spec.muscles if any(fnmatch.fnmatchcase(m, g) for g in cpg.weights.muscles)]
        for pname, pat in cpg.patterns.items():
            for side, s in self.spec.sides.names.items():
                pnode = f"{pname}{s.suffix}.{cpg.population}"
                if pnode not in self.g:
                    self.add_node(
                        pnode, "pattern", cpg.population, side, pname, "CPG",
                        pattern=pname, shape=pat.shape, mean=pat.mean, half_width=pat.half_width, periodic=pat.periodic,
                        activation=self.spec.populations[cpg.population].activation,
                    )
                    self.add_edge(f"cpg{s.suffix}.RG", pnode, rule="cpg", action="phase", sign=0, parameter="")
                for muscle in targets:
                    name = self.spec.naming.pattern_weight.format(
                        pattern=pname, muscle=self.pname_muscle(muscle, side), segment=self.segment(muscle),
                        src_pop=cpg.population, pop=cpg.weights.population, side=side,
                    )
                    self.add_param(
                        name, ("cpg weights", pname, muscle), ("cpg", "weights"), side,
                        prior=cpg.weights.prior, group="cpg", kind="pattern_weight", origin="cpg.weights",
                    )
                    v = self.neuron(muscle, side, cpg.weights.population)
                    self.add_edge(pnode, v, rule="cpg", action="pattern", sign=0, parameter=name)

    def expand_balance(self) -> None:
        bal = self.spec.balance
        if bal is None:
            return
        gate = state_mask(bal.gate)
        for side, s in self.spec.sides.names.items():
            node = f"balance{s.suffix}.PD"
            self.add_node(node, "balance", "PD", side, "PD", "balance", signal=bal.signal, delay=bal.delay,
                          gate=",".join(bal.gate))
            for muscle, gains in bal.muscles.items():
                names = []
                for gain in ("P0", "KP", "KV"):
                    name = self.spec.naming.balance.format(
                        gate=gate, muscle=self.pname_muscle(muscle, side), segment=self.segment(muscle),
                        signal=bal.signal, gain=gain, side=side,
                    )
                    names.append(self.add_param(
                        name, ("balance", muscle, gain), ("balance", "muscles", muscle, gain), side,
                        prior=getattr(gains, gain), group="balance", kind="balance_gain", origin=f"balance.{gain}",
                    ))
                v = self.neuron(muscle, side, bal.population)
                self.add_edge(node, v, rule="balance", action="balance", sign=1, parameters=tuple(names), states=tuple(bal.gate))

    # -- patches ---------------------------------------------------------------------
    def select(self, i: int, kind: str, globs: list[str], universe: list[str]) -> set[str]:
        chosen: set[str] = set()
        for j, g in enumerate(globs):
            hit = fnmatch.filter(universe, g)
            if not hit:
                close = difflib.get_close_matches(g, universe, n=5, cutoff=0.5)
                if close:
                    sample = "nearest: " + ", ".join(close)
                else:
                    sample = allowed_list(universe, limit=8) if universe else "(nothing left to select)"
                self.error("patch-selects-nothing", f"patches[{i}]: {kind} '{g}' selects nothing "
                           "(patches are numbered from the first base's)", self.where("patches", i, kind, j), sample)
            chosen.update(hit)
        return chosen

    def edges(self) -> list[tuple[str, str, str, dict[str, Any]]]:
        return list(self.g.edges(keys=True, data=True))

    def apply_patch(self, i: int, patch: Any) -> None:
        if isinstance(patch, AddPatch):
            for name in patch.rules or {}:
                self.rule_loc[name] = ("patches", i, "rules", name)
            self.rules.update(patch.rules or {})
            self.expand_rules(dict(patch.rules or {}))
            for j, e in enumerate(patch.edges or []):
                self.add_explicit_edge(i, j, e)
            return
        kind, globs = patch.selector()
        if kind == "rules":
            chosen = self.select(i, kind, globs, [r for r in self.rules if r not in self.removed_rules])
            targets = [(u, v, k, d) for u, v, k, d in self.edges() if d["rule"] in chosen]
        elif kind == "edges":
            names = sorted({f"{u}->{v}" for u, v in self.g.edges()})
            chosen = self.select(i, kind, globs, names)
            targets = [(u, v, k, d) for u, v, k, d in self.edges() if f"{u}->{v}" in chosen]
        elif kind == "parameters":
            chosen = self.select(i, kind, globs, list(self.params))
            targets = [(u, v, k, d) for u, v, k, d in self.edges() if chosen & set(d["parameters"])]
        else:
            chosen = self.select(i, kind, globs, list(self.spec.populations))
            targets = []
        if not chosen:
            return
        if isinstance(patch, RemovePatch):
            if kind == "rules":
                self.removed_rules |= chosen
            if kind == "parameters":
                bad = sorted(n for n in chosen if self.params[n].kind not in _REMOVABLE_KINDS)
                if bad:
                    self.error("bad-value", f"patches[{i}]: cannot remove {', '.join(bad)}", self.where("patches", i, kind),
                               "weights, offsets, pattern weights and balance gains (remove cpg: or balance: to drop a block)")
                for _, d in self.g.nodes(data=True):
                    if d.get("offset_parameter") in chosen:
                        d["offset_parameter"] = ""
                for n in chosen - set(bad):
                    self.params.pop(n, None)
            if kind == "populations":
                self.g.remove_nodes_from([n for n, d in self.g.nodes(data=True) if d["population"] in chosen])
            self.g.remove_edges_from([(u, v, k) for u, v, k, _ in targets])
            return
        if isinstance(patch, ScalePatch):
            for _, _, _, d in targets:
                d["gain"] *= patch.factor
            return
        assert isinstance(patch, SetPatch)
        if patch.gain is not None:
            for _, _, _, d in targets:
                d["gain"] = patch.gain
        names = chosen if kind == "parameters" else {p for *_, d in targets for p in d["parameters"]}
        for n in sorted(names):
            p = self.params[n]
            if patch.prior is not None:
                sign = self.param_sign(n)
                problem = sign_problem(patch.prior, sign) if sign else None
                if problem:
                    self.error("sign-conflict", f"patches[{i}]: parameter {n}: {problem}", self.where("patches", i, "prior"))
                p = replace(p, prior=patch.prior, value=patch.prior.mean, fixed=patch.prior.is_constant)
            if patch.value is not None:
                if not p.prior.lower <= patch.value <= p.prior.upper:
                    self.error("bad-value", f"patches[{i}]: value {patch.value:g} of {n} is outside its bounds",
                               self.where("patches", i, "value"), f"[{p.prior.lower:g}, {p.prior.upper:g}]")
                p = replace(p, value=patch.value)
            if patch.fixed is not None:
                p = replace(p, fixed=patch.fixed)
            self.params[n] = p

    def param_sign(self, name: str) -> str | None:
        for *_, d in self.g.edges(data=True):
            if name in d["parameters"] and d["action"] in SIGN:
                return d["action"]
        return None

    def add_explicit_edge(self, i: int, j: int, e: EdgeSpec) -> None:
        path = ("patches", i, "edges", j)
        nodes = [n for n, d in self.g.nodes(data=True) if d.get("muscle")]
        ends = []
        for end in ("source", "target"):
            node = getattr(e, end)
            if node not in self.g:
                try:
                    node = self.node_from_name(node)
                except KeyError:
                    self.error("unknown-node", f"patches[{i}].edges[{j}].{end} '{getattr(e, end)}': no such neuron",
                               self.where(*path, end), allowed_list(nodes, limit=12) + " (or <muscle><suffix>.<population>)")
                    return
            ends.append(node)
        u, v = ends
        if self.g.nodes[v]["kind"] not in ("sensory", "inter", "motor"):
            self.error("unknown-node", f"patches[{i}].edges[{j}].target {v} is a {self.g.nodes[v]['kind']} node",
                       self.where(*path, "target"), "a sensory, inter or motor neuron")
            return
        if self.g.nodes[v]["kind"] == "sensory" and not self.g.nodes[v]["synaptic_input"]:
            self.error("sensory-target", f"patches[{i}].edges[{j}] targets sensory neuron {v}, which its receptor alone drives",
                       self.where(*path, "target"), f"set populations.{self.g.nodes[v]['population']}.synaptic_input: true")
            return
        du, dv = self.g.nodes[u], self.g.nodes[v]
        side = du["side"]
        name = e.parameter or self.spec.naming.weight.format(
            # one connection of one side: its name carries the side, shared or not
            src=du["muscle_id"] or u.split(".")[0],
            dst=dv["muscle_id"] or v.split(".")[0],
            src_segment=du["segment"] or "ALL", dst_segment=dv["segment"] or "ALL", src_pop=du["population"],
            dst_pop=dv["population"],
            rule=f"patches[{i}]", side=side,
        )
        prior = self.weight_prior(e.action, e.prior)
        states = tuple(e.states or ())
        self.add_param(name, (f"patches[{i}].edges", u, v), path, side, prior=prior, group="reflex", kind="weight", origin=f"patches[{i}]")
        self.add_edge(u, v, rule=f"patches[{i}]", action=e.action, sign=SIGN[e.action], parameter=name, states=states)

    def node_from_name(self, node: str) -> str:
        """Create ``<muscle><suffix>.<population>`` if the muscle, side and population exist."""
        mid, _, pop = node.partition(".")
        for side, s in self.spec.sides.names.items():
            if s.suffix and mid.endswith(s.suffix):
                muscle = mid[: -len(s.suffix)]
                if muscle in self.spec.muscles and pop in self.spec.populations:
                    return self.neuron(muscle, side, pop)
        raise KeyError(node)

    def warn_no_edge(self, name: str) -> None:
        self.diags.append(Diagnostic(
            "rule-no-edge", f"rule {name} produces no connection (no muscle has the roles it needs)",
            self.where(*self.rule_loc[name], key=True), severity="warning",
        ))

    def prune(self) -> None:
        """Drop neurons that patches left without effect, until none is left.

        A neuron whose output reaches nothing, or an interneuron that no longer receives any
        input (its output stays 0), cannot change the motor output. Motoneurons and rhythm
        generators always stay.
        """
        pruned: Counter[str] = Counter()
        silent: Counter[str] = Counter()
        while True:
            dead = [
                n for n, d in self.g.nodes(data=True)
                if d["kind"] not in ("motor", "rhythm")
                and (self.g.out_degree(n) == 0 or (d["kind"] == "inter" and self.g.in_degree(n) == 0))
            ]
            if not dead:
                quiet = self.never_firing()
                if not quiet:
                    break
                silent.update(self.g.nodes[n]["population"] for n in quiet)
                self.g.remove_nodes_from(quiet)
                continue
            pruned.update(self.g.nodes[n]["population"] for n in dead)
            self.g.remove_nodes_from(dead)
        for pop, n in silent.items():
            path = ("patches",) if self.spec.patches else (("populations", pop) if pop in self.spec.populations else ("cpg",))
            self.diags.append(Diagnostic(
                "pruned-neuron",
                f"{n} {pop} neuron(s) dropped{' after the patches' if self.spec.patches else ''}: no input from "
                "outside the circuit reaches them (their inputs come only from neurons that never fire, e.g. a "
                "loop of interneurons fed by nothing else), so their output stays 0",
                self.where(*path, key=True), severity="warning",
            ))
        for pop, n in pruned.items():
            if self.spec.patches:  # most likely the patches' doing: point at them
                path: tuple = ("patches",)
                why = " after the patches"
            else:
                path = ("populations", pop) if pop in self.spec.populations else ("drives",) if pop == "DRV" else ("cpg",)
                why = ""
            self.diags.append(Diagnostic(
                "pruned-neuron",
                f"{n} {pop} neuron(s) dropped{why}: they receive no input or reach no other neuron",
                self.where(*path, key=True), severity="warning",
            ))

    def never_firing(self) -> list[str]:
        """Interneurons no input from outside the circuit can reach: every path into them starts at
        a neuron that never fires. A neuron fires on its own if it reads the plant or the rhythm
        (sensory, pattern, rhythm, balance and reflex nodes), has an offset, or its activation is
        not 0 at 0 input (a sigmoid); the others fire only when a firing neuron drives them."""
        import numpy as np

        def fires_alone(d: dict) -> bool:
            if d["kind"] not in ("inter", "motor"):
                return True
            act = ACTIVATIONS.get(d["activation"])
            return bool(d.get("offset_parameter")) or act is None or float(act.fn(0.0, np)) != 0.0

        live = {n for n, d in self.g.nodes(data=True) if fires_alone(d)}
        frontier = list(live)
        while frontier:
            n = frontier.pop()
            for m in self.g.successors(n):
                if m not in live:
                    live.add(m)
                    frontier.append(m)
        return [n for n, d in self.g.nodes(data=True) if d["kind"] == "inter" and n not in live]

    # -- gait machine and direct reflexes --------------------------------------------
    def expand_gait(self) -> list[str]:
        """The gait machine's thresholds: a parameter each one the spec gives, SCONE's default otherwise."""
        gm = self.spec.gait
        if gm is None:
            self.g.graph["gait"] = None
            return []
        info: dict[str, Any] = {"machine": gm.machine, "liftoff_threshold": gm.liftoff_threshold, "load": gm.load,
                                "leg_length": gm.leg_length, "foot": gm.foot, "thigh": gm.thigh}
        names = []
        for th, default in GAIT_DEFAULTS.items():
            prior = getattr(gm, th)
            if prior is None:
                info[th] = ("same", "stance_load_threshold") if default is None else ("const", default)
                continue
            name = self.spec.naming.gait.format(threshold=th)
            names.append(self.add_param(name, ("gait", th), ("gait", th), "", prior=prior, group="gait",
                                        kind="gait_threshold", origin=f"gait.{th}"))
            info[th] = ("param", name)
        if info["swing_load_threshold"] == ("same", "stance_load_threshold"):
            info["swing_load_threshold"] = info["stance_load_threshold"]  # SCONE: swing defaults to stance
        self.g.graph["gait"] = info
        return names

    def expand_reflexes(self) -> None:
        """SCONE's ConditionalController(MuscleReflex, DofReflex, FeedForwardController) instances, in
        SCONE's parameter order: entry, state instance, target muscle; both sides share each name."""
        for name, r in self.spec.reflexes.items():
            targets = [m for m in self.spec.muscles if any(fnmatch.fnmatchcase(m, g) for g in r.target)]
            instances = reflex_states(r.states)
            for states in instances:
                gate = state_mask(states) if states else ""
                rule = name if len(instances) == 1 else f"{name}.{gate}"
                for side, sd in self.spec.sides.names.items():
                    node = f"reflex{sd.suffix}.RX"
                    if node not in self.g:
                        self.add_node(node, "reflex", "RX", side, "RX", "reflex")
                    for target in targets:
                        self.reflex_instance(name, r, states, gate, rule, side, node, target)

    def reflex_instance(self, name: str, r: Reflex, states: tuple[str, ...], gate: str, rule: str, side: str,
                        node: str, target: str) -> None:
        """One reflex on one target muscle and side: its parameters and its edge."""
        path = ("reflexes", name)
        kind = "dof" if r.source in BALANCE_SIGNALS else "muscle"
        group = "balance" if kind == "dof" else "reflex"
        source = r.source or target
        t_name = self.pname_muscle(target, side)
        s_name = self.pname_muscle(source, side) if kind == "muscle" else source
        reflex = t_name if source == target else f"{t_name}-{s_name}"  # SCONE's GetReflexName
        owner = ("reflexes " + name, gate, target)

        def param(suffix: str, prior: Prior, at: tuple, pkind: str, ch: str) -> str:
            text = self.spec.naming.reflex.format(gate=gate, reflex=reflex, target=t_name, source=s_name,
                                                  segment=self.segment(target), gain=suffix, side=side)
            return self.add_param(text.lstrip("."),  # an ungated reflex has no state prefix
                                  (*owner, suffix), (*path, *at), side, prior=prior, group=group, kind=pkind,
                                  origin=f"reflexes.{name}.{ch}")

        channels = [ch for ch in REFLEX_CHANNELS[kind] if getattr(r, ch) is not None]
        offsets: dict[str, str | float] = {}
        gains: dict[str, str] = {}
        # SCONE's parameter order: MuscleReflex KL L0 KV V0 KF F0 C0; DofReflex P0 V0 KP KV C0
        order = [("offset", ch) for ch in channels] + [("gain", ch) for ch in channels] if kind == "dof" else \
            [x for ch in channels for x in (("gain", ch), ("offset", ch))]
        for what, ch in order:
            c = getattr(r, ch)
            spec = REFLEX_TERMS[(kind, ch)]
            if what == "gain":
                gains[ch] = param(spec.gain, c.gain, (ch, "gain"), "reflex_gain", ch)
            else:
                offsets[ch] = spec.offset_default if c.offset is None else param(spec.offset, c.offset, (ch, "offset"),
                                                                                  "reflex_offset", ch)
        terms, used = [], []
        for ch in channels:
            spec, c = REFLEX_TERMS[(kind, ch)], getattr(r, ch)
            channel = f"{self.muscle_id(source, side)}.{spec.signal}" if kind == "muscle" else f"{source}.{spec.signal}"
            neg = spec.allow_negative if c.allow_negative is None else c.allow_negative
            terms.append(ReflexTerm(channel, gains[ch], offsets[ch], neg, 1 if kind == "muscle" else -1))
            used += [gains[ch]] + ([offsets[ch]] if isinstance(offsets[ch], str) else [])
        constant = ""
        if r.constant is not None:
            constant = param("C0", r.constant, ("constant",), "reflex_constant", "constant")
            used.append(constant)
        v = self.neuron(target, side, self.motor_population)
        self.add_edge(node, v, rule=rule, action="reflex", sign=0, parameters=tuple(used), states=tuple(states),
                      terms=tuple(terms), constant=constant, delay=r.delay, clamp=(r.min, r.max),
                      reflex_kind=kind if terms else "feedforward")

    @cached_property
    def motor_population(self) -> str:
        """The one population of kind ``motor`` (the checker refuses a spec with none or two)."""
        return next(p for p, d in self.spec.populations.items() if d.kind == "motor")

    # -- driver ----------------------------------------------------------------------
    def run(self) -> Circuit:
        gait_params = self.expand_gait()
        self.expand_cpg()
        self.expand_balance()
        self.expand_reflexes()
        self.expand_drives()
        self.expand_rules(self.rules)
        self.expand_patterns()
        before = list(self.params)
        for i, patch in enumerate(self.spec.patches):
            self.apply_patch(i, patch)
        self.prune()
        for muscle in self.spec.muscles:
            for side in self.spec.sides.names:
                self.neuron(muscle, side, self.motor_population)
        used = {p for *_, d in self.g.edges(data=True) for p in d["parameters"]}
        used |= {d.get(k) for _, d in self.g.nodes(data=True) for k in ("offset_parameter", "omega_parameter", "phase_offset_parameter")}
        used |= set(gait_params)
        used |= {p for _, d in self.g.nodes(data=True) for p in d.get("schedule_parameters", ())}
        params = [p for n, p in self.params.items() if n in used]
        template = self.where("naming", "weight") if "weight" in self.spec.naming.model_fields_set else None
        by_template = [(k, v) for k, v in self.collisions.items() if template is not None and v[2] == template]
        if by_template:  # the spec's own weight template is the root: one error at its line
            total = sum(v[1] for _, v in by_template)
            pairs = "; ".join(f"'{name}' from {mine} and {other}" for (mine, other, _), (name, _, _) in by_template[:3])
            self.error("duplicate-parameter", f"naming.weight gives {total} parameters the name of another, from "
                       f"{len(by_template)} pairs of rules: {pairs}" + (" ..." if len(by_template) > 3 else ""),
                       template, "a template that tells the connections apart (e.g. with {src_segment}, {dst_pop})")
        for (mine, other, same_pair), (name, count, where) in self.collisions.items():
            if template is not None and where == template:
                continue
            more = f" (and {count - 1} more names like it)" if count > 1 else ""
            self.error("duplicate-parameter", f"parameter name '{name}'{more} is produced by {mine} and by {other}"
                       + (" for the same connection (give one rule a parameter: template with {rule})" if same_pair
                          else " for different connections"),
                       where, "distinct names (check the naming templates or the rule's parameter:)")
        for p in params:  # a name a .par file cannot hold (a space from a template, say) is refused here
            if not re.match(PARAMETER_NAME, p.name):
                self.error("bad-value", f"parameter name {p.name!r} (from {p.origin}) cannot be written to a .par file",
                           p.location, "letters, digits and _ . + - > only (a .par file splits its columns on spaces); "
                           "names are made by the naming: templates and a rule's parameter:")
        if any(d.severity == "error" for d in self.diags):
            unique = {d.format(): d for d in self.diags}
            raise SpecError(sorted(unique.values(), key=lambda d: (d.location or Location(""), d.code)))
        return Circuit(
            name=self.spec.name,
            graph=self.g,
            parameters=ParameterTable(params),
            spec=self.spec,
            files=self.loaded.files,
            warnings=tuple(self.loaded.warnings) + tuple({d.format(): d for d in self.diags}.values()),
            removed=tuple(n for n in before if n not in used),
        )


def expand(loaded: LoadedSpec) -> Circuit:
    """Expand a loaded spec into a :class:`Circuit`.

    Raises
    ------
    SpecError
        For patch selectors that match nothing, clashing parameter names, and patch values
        that contradict a connection's sign or bounds.
    """
    return _Builder(loaded).run()


def compile_spec(path: str | Path, inputs: Mapping[str, Any] | None = None,
                 where: Callable[..., Location] | None = None) -> Circuit:
    """Load and expand a spec file in one call. ``inputs`` (a scenario's ``inputs:``, drive name
    -> schedule) replace the schedules of the spec's drives; ``where(name)`` locates each.

    Raises
    ------
    SpecError
        Any error of the spec; ``unknown-drive`` for an input that names no drive, ``bad-value``
        for a schedule that cannot happen (both located by ``where``).
    """
    loaded = load_spec(path)
    if inputs:
        from netspec.checks import schedule_problems

        def at(*keys: str | int) -> Location | None:
            return where(*keys) if where is not None else None

        drives = dict(loaded.spec.drives)
        diags: list[Diagnostic] = []
        for name, sch in inputs.items():
            if name not in drives:
                diags.append(Diagnostic("unknown-drive", f"inputs.{name}: the network {path} has no drive of that name",
                                        at(name), allowed_list(drives) if drives else "(its drives: defines none)"))
                continue
            diags += schedule_problems(sch, lambda *k, n=name: at(n, *k), (), f"inputs.{name}")
            drives[name] = drives[name].model_copy(update={"schedule": sch})
        if diags:
            raise SpecError(diags)
        loaded = replace(loaded, spec=loaded.spec.model_copy(update={"drives": drives}))
    return expand(loaded)
