"""Second pass: names that must refer to something, and values that must agree.

Runs on a structurally valid spec and returns every finding at once.

Each rule of the language is one checker (after NESTML's context conditions, pynestml's
``cocos/co_co_*.py`` run by its ``CoCosManager``): a small function that takes a
:class:`Context` and yields the :class:`~netspec.errors.Diagnostic` of every place that breaks
its rule. Its docstring names the rule and shows a spec it rejects. :data:`CHECKERS` is the table
that :func:`check_references` runs, in order; adding a rule is one function and one row there.
"""

from __future__ import annotations

import fnmatch
import string
from collections.abc import Callable, Iterable, Iterator
from typing import TYPE_CHECKING

from netspec.errors import Diagnostic, Location, allowed_list, did_you_mean
from netspec.models import EdgeSpec, NetworkSpec, Population, Reflex, Rule
from netspec.priors import Prior
from netspec.registry import (
    ACTIVATIONS,
    BALANCE_SIGNALS,
    EVENTS,
    GAIT_MACHINES,
    GAIT_STATES,
    OSCILLATORS,
    PATTERN_SHAPES,
    RECEPTORS,
)

if TYPE_CHECKING:
    from netspec.loader import LoadedSpec

#: The fields each parameter-name template may use.
TEMPLATE_FIELDS: dict[str, set[str]] = {
    "weight": {"src", "dst", "src_segment", "dst_segment", "src_pop", "dst_pop", "rule", "side"},
    "offset": {"muscle", "segment", "pop", "offset", "side"},
    "pattern_weight": {"pattern", "muscle", "segment", "src_pop", "pop", "side"},
    "omega": {"side"},
    "phase_offset": {"side"},
    "balance": {"gate", "muscle", "segment", "signal", "gain", "side"},
    "reflex": {"gate", "reflex", "target", "source", "segment", "gain", "side"},
    "gait": {"threshold"},
    "drive": {"drive", "field", "side"},
    "drive_weight": {"drive", "dst", "dst_segment", "dst_pop", "rule", "side"},
    "frequency_drive": {"drive", "side"},
    "commissural": {"src", "dst", "src_segment", "dst_segment", "src_pop", "dst_pop", "rule", "side"},
}

#: Per source kind, the channels a direct reflex may have.
REFLEX_CHANNELS: dict[str, tuple[str, ...]] = {"muscle": ("length", "velocity", "force"), "dof": ("position", "velocity")}


def reflex_states(states: list[str] | list[list[str]] | None) -> list[tuple[str, ...]]:
    """A reflex's instances: one state tuple each (an empty tuple: ungated)."""
    if not states:
        return [()]
    if all(isinstance(s, str) for s in states):
        return [tuple(states)]  # type: ignore[arg-type]
    return [tuple(group) for group in states]


def template_fields(template: str) -> set[str]:
    """The ``{field}`` names used in a format template (raises ValueError if malformed)."""
    return {f for _, f, _, _ in string.Formatter().parse(template) if f is not None}


def sign_problem(prior: Prior, action: str) -> str | None:
    """Why a weight prior contradicts its action's sign, or None."""
    if prior.is_constant:
        if (action == "excite" and prior.mean < 0) or (action == "inhibit" and prior.mean > 0):
            return f"an {'excitatory' if action == 'excite' else 'inhibitory'} weight cannot be the constant {prior.mean:g}"
        return None
    if action == "excite" and prior.lower < 0:
        return (f"an excitatory weight must be >= 0, but the prior allows down to {prior.lower:g} "
                f"(give bounds, e.g. {prior.mean:g}~{prior.std:g}<0,2>)")
    if action == "inhibit" and prior.upper > 0:
        return (f"an inhibitory weight must be <= 0, but the prior allows up to {prior.upper:g} "
                f"(give bounds, e.g. {prior.mean:g}~{prior.std:g}<-2,0>)")
    return None


# ---------------------------------------------------------------- what every checker reads

#: A path into the spec: keys and list indices, as ``LoadedSpec.where`` takes it.
KeyPath = tuple[str | int, ...]


class Context:
    """What the checkers read: the spec, where its values were written, and shared look-ups.

    Parameters
    ----------
    loaded
        A structurally valid spec with its positions (a :class:`~netspec.loader.LoadedSpec`).

    Attributes
    ----------
    spec
        The validated spec.
    where
        ``where(*path, key=False)``: where the value (or, with ``key``, the key) at ``path`` was
        written, or its nearest written ancestor.
    muscles
        The muscle names, in the spec's order.
    pops
        The populations by name.
    """

    def __init__(self, loaded: LoadedSpec) -> None:
        self.spec: NetworkSpec = loaded.spec
        self.where: Callable[..., Location | None] = loaded.where
        self.muscles: list[str] = list(self.spec.muscles)
        self.pops: dict[str, Population] = self.spec.populations

    def rules(self) -> Iterator[tuple[str, Rule, KeyPath]]:
        """Every rule with its path: the spec's, then those that ``add`` patches bring, in order."""
        for name, r in self.spec.rules.items():
            yield name, r, ("rules", name)
        for i, patch in enumerate(self.spec.patches):
            if patch.op == "add":
                for name, r in (patch.rules or {}).items():
                    yield name, r, ("patches", i, "rules", name)

    def added_edges(self) -> Iterator[tuple[EdgeSpec, KeyPath]]:
        """Every edge that ``add`` patches bring, with its path."""
        for i, patch in enumerate(self.spec.patches):
            if patch.op == "add":
                for j, e in enumerate(patch.edges or []):
                    yield e, ("patches", i, "edges", j)

    def muscle_globs(self, globs: Iterable[str], path: KeyPath) -> Iterator[Diagnostic]:
        """An ``unknown-muscle`` for each glob of ``globs`` (at ``path``) that matches no muscle."""
        for i, g in enumerate(globs):
            if not fnmatch.filter(self.muscles, g):
                dotted = ".".join(map(str, path))
                yield Diagnostic("unknown-muscle", f"{dotted}[{i}] '{g}' matches no muscle{did_you_mean(g, self.muscles)}",
                                 self.where(*path, i), allowed_list(self.muscles))

    def states(self, names: Iterable[str], path: KeyPath) -> Iterator[Diagnostic]:
        """An ``unknown-state`` for each name of ``names`` (at ``path``) that is not a gait state."""
        for i, s in enumerate(names):
            if s not in GAIT_STATES:
                yield Diagnostic("unknown-state", f"gait state '{s}' is not registered", self.where(*path, i), ", ".join(GAIT_STATES))

    def template(self, text: str, kind: str, path: KeyPath) -> Iterator[Diagnostic]:
        """A ``bad-template`` if ``text`` is not a parameter-name template of ``kind``."""
        try:
            used = template_fields(text)
        except ValueError as exc:
            yield Diagnostic("bad-template", f"malformed template '{text}': {exc}", self.where(*path))
            return
        bad = used - TEMPLATE_FIELDS[kind]
        if bad:
            yield Diagnostic("bad-template", f"template '{text}' uses unknown field(s) {', '.join(sorted(bad))}",
                             self.where(*path), ", ".join(sorted(TEMPLATE_FIELDS[kind])))
            return
        try:  # conversions and format specs must work too
            text.format(**dict.fromkeys(TEMPLATE_FIELDS[kind], "x"))
        except (ValueError, KeyError, IndexError, AttributeError) as exc:
            yield Diagnostic("bad-template", f"template '{text}' cannot be filled: {exc}", self.where(*path), "plain {field} names")


#: A checker: one rule of the language, every place in the spec that breaks it.
Checker = Callable[[Context], Iterable[Diagnostic]]


def reflex_source_kind(reflex: Reflex) -> str:
    """``"dof"`` for a reflex whose source is a balance signal (a DofReflex), else ``"muscle"``."""
    return "dof" if reflex.source is not None and reflex.source in BALANCE_SIGNALS else "muscle"


# ---------------------------------------------------------------- populations


def one_motor_population(ctx: Context) -> Iterator[Diagnostic]:
    """Exactly one population is of kind ``motor`` (``bad-value``).

    Not allowed
    -----------
    .. code-block:: yaml

        populations:
          MN: {kind: motor}
          MN_gamma: {kind: motor}
    """
    motors = [n for n, p in ctx.pops.items() if p.kind == "motor"]
    if len(motors) != 1:
        yield Diagnostic(
            "bad-value",
            f"exactly one population must be of kind motor; found {len(motors)}"
            + (f" ({', '.join(motors)})" if motors else ""),
            ctx.where("populations"),
        )


def activations_registered(ctx: Context) -> Iterator[Diagnostic]:
    """A population's activation function is registered (``unknown-activation``).

    Not allowed
    -----------
    .. code-block:: yaml

        populations:
          IN_Ia: {kind: inter, activation: rleu}
    """
    for name, p in ctx.pops.items():
        if p.activation not in ACTIVATIONS:
            yield Diagnostic("unknown-activation", f"populations.{name}.activation '{p.activation}' is not registered",
                             ctx.where("populations", name, "activation"), allowed_list(ACTIVATIONS))


def receptors_on_sensory_only(ctx: Context) -> Iterator[Diagnostic]:
    """A sensory population has a receptor; other kinds have no receptor, receptor offset,
    afferent ``delay`` or ``synaptic_input`` (``receptor-mismatch``).

    Not allowed
    -----------
    .. code-block:: yaml

        populations:
          SN_II: {kind: sensory}                      # no receptor
          IN_Ia: {kind: inter, receptor: tendon_force}
    """
    for name, p in ctx.pops.items():
        if p.kind == "sensory" and p.receptor is None:
            yield Diagnostic("receptor-mismatch", f"sensory population {name} has no receptor",
                             ctx.where("populations", name, key=True), allowed_list(RECEPTORS))
        elif p.kind != "sensory" and p.receptor is not None:
            yield Diagnostic("receptor-mismatch", f"{p.kind} population {name} cannot have a receptor",
                             ctx.where("populations", name, "receptor"), "receptors on sensory populations only")
        if p.synaptic_input and p.kind != "sensory":
            yield Diagnostic("receptor-mismatch", f"{p.kind} population {name}: synaptic_input is for sensory populations",
                             ctx.where("populations", name, "synaptic_input"), "synaptic_input on sensory populations only")
        if p.offset is not None and p.kind != "sensory":
            yield Diagnostic("receptor-mismatch", f"{p.kind} population {name} cannot have a receptor offset",
                             ctx.where("populations", name, "offset"), "offsets on sensory populations only")
        if p.delay is not None and p.kind != "sensory":
            yield Diagnostic("receptor-mismatch", f"{p.kind} population {name} cannot have an afferent delay",
                             ctx.where("populations", name, "delay"), "delay on sensory populations only")


def receptors_registered(ctx: Context) -> Iterator[Diagnostic]:
    """A sensory population's receptor is registered (``unknown-receptor``).

    Not allowed
    -----------
    .. code-block:: yaml

        populations:
          SN_Ia: {kind: sensory, receptor: spindle_vel}
    """
    for name, p in ctx.pops.items():
        if p.kind == "sensory" and p.receptor is not None and p.receptor not in RECEPTORS:
            yield Diagnostic("unknown-receptor", f"populations.{name}.receptor '{p.receptor}' is not registered",
                             ctx.where("populations", name, "receptor"), allowed_list(RECEPTORS))


# ---------------------------------------------------------------- sides and muscles


def side_suffixes_distinct(ctx: Context) -> Iterator[Diagnostic]:
    """No two sides share a suffix (``duplicate-name``).

    Not allowed
    -----------
    .. code-block:: yaml

        sides:
          names: {right: {suffix: _r}, left: {suffix: _r}}
    """
    seen_suffix: dict[str, str] = {}
    for side, sd in ctx.spec.sides.names.items():
        if sd.suffix in seen_suffix:
            yield Diagnostic("duplicate-name", f"sides {seen_suffix[sd.suffix]} and {side} share the suffix '{sd.suffix}'",
                             ctx.where("sides", "names", side, "suffix"), "a distinct suffix per side")
        seen_suffix[sd.suffix] = side


def muscle_not_own_relation(ctx: Context) -> Iterator[Diagnostic]:
    """A muscle is not its own antagonist or synergist (``self-antagonist``).

    Not allowed
    -----------
    .. code-block:: yaml

        muscles:
          soleus: {role: extensor, antagonists: [soleus], delay: 0.02}
    """
    for name, m in ctx.spec.muscles.items():
        for field in ("antagonists", "synergists"):
            for i, other in enumerate(getattr(m, field)):
                if other == name:
                    yield Diagnostic("self-antagonist", f"muscles.{name}.{field}[{i}] is the muscle itself",
                                     ctx.where("muscles", name, field, i), "other muscles")


def muscle_relations_consistent(ctx: Context) -> Iterator[Diagnostic]:
    """A muscle lists another at most once in its antagonists and synergists, and never in both
    (``duplicate-name``, ``contradiction``): a repeat would be dropped silently, and a muscle
    cannot both oppose and share an action.

    Not allowed
    -----------
    .. code-block:: yaml

        muscles:
          soleus: {role: extensor, antagonists: [tib_ant, tib_ant], delay: 0.02}
          gastroc: {role: both, antagonists: [tib_ant], synergists: [tib_ant], delay: 0.02}
    """
    for name, m in ctx.spec.muscles.items():
        for field in ("antagonists", "synergists"):
            first: dict[str, int] = {}
            for i, other in enumerate(getattr(m, field)):
                if other in first:
                    yield Diagnostic("duplicate-name", f"muscles.{name}.{field}[{i}] '{other}' is listed twice "
                                     f"(first at [{first[other]}])", ctx.where("muscles", name, field, i), "each muscle once")
                first.setdefault(other, i)
        for i, other in enumerate(m.synergists):
            if other in m.antagonists:
                yield Diagnostic("contradiction", f"muscles.{name}.synergists[{i}] '{other}' is also one of its "
                                 "antagonists", ctx.where("muscles", name, "synergists", i),
                                 "a muscle either opposes this one (antagonists) or shares its action (synergists)")


def muscles_exist(ctx: Context) -> Iterator[Diagnostic]:
    """A muscle named by another muscle's antagonists or synergists, by the balance PD or as a
    reflex's source is defined (a reflex's source may also be a balance signal) (``unknown-muscle``).

    Not allowed
    -----------
    .. code-block:: yaml

        muscles:
          vasti: {role: extensor, antagonists: [rect_fem], delay: 0.01}
        reflexes:
          soleus_stretch: {target: [soleus], source: solues, length: {gain: 1}}
    """
    spec, muscles = ctx.spec, ctx.muscles
    for name, m in spec.muscles.items():
        for field in ("antagonists", "synergists"):
            for i, other in enumerate(getattr(m, field)):
                if other != name and other not in spec.muscles:
                    yield Diagnostic("unknown-muscle", f"muscles.{name}.{field}[{i}] '{other}': no such muscle{did_you_mean(other, muscles)}",
                                     ctx.where("muscles", name, field, i), allowed_list(muscles))
    if spec.balance is not None:
        for m in spec.balance.muscles:
            if m not in spec.muscles:
                yield Diagnostic("unknown-muscle", f"balance.muscles: '{m}': no such muscle{did_you_mean(m, muscles)}",
                                 ctx.where("balance", "muscles", m, key=True), allowed_list(muscles))
    for name, r in spec.reflexes.items():
        if r.source is not None and r.source not in BALANCE_SIGNALS and r.source not in spec.muscles:
            yield Diagnostic("unknown-muscle", f"reflexes.{name}.source '{r.source}' is neither a muscle nor a balance signal"
                             f"{did_you_mean(r.source, [*muscles, *BALANCE_SIGNALS])}", ctx.where("reflexes", name, "source"),
                             allowed_list([*muscles, *BALANCE_SIGNALS]))


def muscle_globs_match(ctx: Context) -> Iterator[Diagnostic]:
    """Each muscle glob of a rule's ``when.muscles``, of ``cpg.weights.muscles`` and of a reflex's
    ``target`` matches at least one muscle (``unknown-muscle``).

    Not allowed
    -----------
    .. code-block:: yaml

        rules:
          Ia_mono:
            when: {muscles: [sol*, gastro*]}   # no muscle gastro...
    """
    for _, r, path in ctx.rules():
        if r.when is not None and r.when.muscles:
            yield from ctx.muscle_globs(r.when.muscles, (*path, "when", "muscles"))
    if ctx.spec.cpg is not None:
        yield from ctx.muscle_globs(ctx.spec.cpg.weights.muscles, ("cpg", "weights", "muscles"))
    for name, r in ctx.spec.reflexes.items():
        yield from ctx.muscle_globs(r.target, ("reflexes", name, "target"))


# ---------------------------------------------------------------- populations that are referred to


def populations_exist(ctx: Context) -> Iterator[Diagnostic]:
    """The population named by a rule's source or target, by ``cpg.population``,
    ``cpg.weights.population`` or ``balance.population`` is defined (``unknown-population``).

    Not allowed
    -----------
    .. code-block:: yaml

        rules:
          Ia_mono:
            source: {role: agonist, population: SN_1a}
    """
    spec, pops = ctx.spec, ctx.pops
    for name, r, path in ctx.rules():
        for end in ("source", "target"):
            pop = getattr(r, end).population
            if pop is None:  # a drive (drives_exist)
                continue
            if pop not in pops:
                yield Diagnostic("unknown-population", f"rule {name}: {end} population '{pop}': no such population{did_you_mean(pop, pops)}",
                                 ctx.where(*path, end, "population"), allowed_list(pops))
    if spec.cpg is not None:
        if spec.cpg.population not in pops:
            yield Diagnostic("unknown-population", f"cpg.population '{spec.cpg.population}': no such population",
                             ctx.where("cpg", "population"), allowed_list(pops))
        if spec.cpg.weights.population not in pops:
            yield Diagnostic("unknown-population", f"cpg.weights.population '{spec.cpg.weights.population}': no such population",
                             ctx.where("cpg", "weights", "population"), allowed_list(pops))
    if spec.balance is not None and spec.balance.population not in pops:
        yield Diagnostic("unknown-population", f"balance.population '{spec.balance.population}': no such population",
                         ctx.where("balance", "population"), allowed_list(pops))


def drives_exist(ctx: Context) -> Iterator[Diagnostic]:
    """A rule's ``drive`` names a drive of ``drives:`` (``unknown-drive``), and only as the source:
    a drive has no input (``bad-value``).

    Not allowed
    -----------
    .. code-block:: yaml

        rules:
          d: {source: {drive: brainstem}, action: excite, target: {drive: brainstem}}
    """
    drives = ctx.spec.drives
    for name, r, path in ctx.rules():
        if r.target.drive is not None:
            yield Diagnostic("bad-value", f"rule {name}: the target is drive {r.target.drive}; a drive has no inputs",
                             ctx.where(*path, "target", "drive"), "a role and a population as the target")
        d = r.source.drive
        if d is not None and d not in drives:
            yield Diagnostic("unknown-drive", f"rule {name}: source drive '{d}': no such drive{did_you_mean(d, drives)}",
                             ctx.where(*path, "source", "drive"), allowed_list(drives) if drives else "(drives: defines none)")
    fd = ctx.spec.cpg.frequency_drive if ctx.spec.cpg is not None else None
    if fd is not None and fd.drive not in drives:
        yield Diagnostic("unknown-drive", f"cpg.frequency_drive.drive '{fd.drive}': no such drive{did_you_mean(fd.drive, drives)}",
                         ctx.where("cpg", "frequency_drive", "drive"), allowed_list(drives) if drives else "(drives: defines none)")


def drive_schedules_valid(ctx: Context) -> Iterator[Diagnostic]:
    """A drive's schedule is one that can happen: a ramp stops after it starts, pulses have a
    positive period and a width within it, and times are not negative, for every value their
    priors allow (``bad-value``).

    Not allowed
    -----------
    .. code-block:: yaml

        drives:
          stim: {schedule: {kind: pulses, period: 0.1, width: 0.2, amplitude: 1}}
    """
    for name, d in ctx.spec.drives.items():
        yield from schedule_problems(d.schedule, ctx.where, ("drives", name, "schedule"), f"drives.{name}")


def schedule_problems(sch: object, where: Callable[..., Location | None], path: KeyPath,
                      label: str) -> Iterator[Diagnostic]:
    """The ``bad-value`` findings of one schedule (shared with the scenario's ``inputs:``)."""
    kind = sch.kind

    def lo(f: str) -> float:  # the range a parameter may take: a constant is its value
        p = getattr(sch, f)
        return p.mean if p.is_constant else p.lower

    def hi(f: str) -> float:
        p = getattr(sch, f)
        return p.mean if p.is_constant else p.upper

    times = {"step": ("at",), "ramp": ("start", "stop"), "pulses": ("start", "stop", "period", "width")}.get(kind, ())
    for f in times:
        if lo(f) < 0:
            yield Diagnostic("bad-value", f"{label}.schedule.{f} may be {lo(f):g} s: times are not negative",
                             where(*path, f), "a prior whose lower bound is at least 0")
    if kind == "ramp" and hi("start") >= lo("stop"):
        yield Diagnostic("bad-value", f"{label}.schedule: the ramp may stop (from {lo('stop'):g} s) before it starts "
                         f"(up to {hi('start'):g} s)", where(*path, "stop"), "stop > start for every value the priors allow")
    if kind == "pulses":
        if lo("period") <= 0 or lo("width") <= 0:
            yield Diagnostic("bad-value", f"{label}.schedule: the period and width must be above 0 s",
                             where(*path, "period"), "period > 0 and width > 0")
        elif hi("width") > lo("period"):
            yield Diagnostic("bad-value", f"{label}.schedule: a pulse ({hi('width'):g} s) may last longer than its period "
                             f"({lo('period'):g} s)", where(*path, "width"), "width <= period")


def population_scopes_valid(ctx: Context) -> Iterator[Diagnostic]:
    """A population coarser than a muscle fits its uses (``bad-value``, ``unknown-muscle``): a
    group population needs groups of ``groups:`` (whose members are muscles); the motoneurons and
    the CPG's and the balance's targets are per muscle; a sensory population reads a receptor of
    its scope or coarser (a muscle's spindle has no group neuron) and, coarser than a muscle, has
    a delay (its own or its receptor's); a commissural target needs two sides; a body neuron has
    no side whose gait state could gate a rule into it.

    Not allowed
    -----------
    .. code-block:: yaml

        populations:
          SN_Ia: {scope: leg}
    """
    spec, pops = ctx.spec, ctx.pops
    for g, entry in spec.groups.items():
        members = entry if isinstance(entry, list) else entry.muscles
        at = ("groups", g) if isinstance(entry, list) else ("groups", g, "muscles")
        for i, m in enumerate(members):
            if m not in spec.muscles:
                yield Diagnostic("unknown-muscle", f"groups.{g}[{i}] '{m}' is not a muscle{did_you_mean(m, spec.muscles)}",
                                 ctx.where(*at, i), allowed_list(spec.muscles))
        for rel in ("antagonists", "related"):
            for i, other in enumerate([] if isinstance(entry, list) else getattr(entry, rel)):
                if other not in spec.groups or other == g:
                    yield Diagnostic("bad-value", f"groups.{g}.{rel}[{i}] '{other}' is not another group",
                                     ctx.where("groups", g, rel, i), allowed_list([x for x in spec.groups if x != g]))
    for name, p in pops.items():
        at = ("populations", name, "scope")
        if p.scope != "muscle" and p.kind in ("motor", "pattern"):
            yield Diagnostic("bad-value", f"population {name}: a {p.kind} population is per muscle", ctx.where(*at),
                             "scope: muscle")
        if p.scope == "group":
            if not spec.groups:
                yield Diagnostic("bad-value", f"population {name} is per group but the spec has no groups:", ctx.where(*at),
                                 "groups: {NAME: [muscles]}")
            for i, g in enumerate(p.groups or []):
                if g not in spec.groups:
                    yield Diagnostic("bad-value", f"populations.{name}.groups[{i}] '{g}': no such group",
                                     ctx.where("populations", name, "groups", i), allowed_list(spec.groups) or "(none)")
        elif p.groups is not None:
            yield Diagnostic("bad-value", f"population {name}: groups is for scope group", ctx.where("populations", name, "groups"),
                             "scope: group")
        rec = RECEPTORS.get(p.receptor) if p.receptor else None
        if p.kind == "sensory" and rec is not None and p.scope != "muscle":
            order = {"muscle": 0, "group": 1, "leg": 2, "body": 3}
            if order[rec.scope] < order[p.scope] or rec.scope == "muscle":
                yield Diagnostic("bad-value", f"population {name} ({p.scope}) reads {p.receptor}, a {rec.scope} signal",
                                 ctx.where(*at), f"a receptor measured per {p.scope} or coarser, or scope: muscle")
            elif p.delay is None and rec.delay is None:
                yield Diagnostic("bad-value", f"population {name} ({p.scope}) has no muscle to take its delay from",
                                 ctx.where("populations", name, key=True), "delay: SECONDS on the population")
    for pop_key in ("cpg", "balance"):
        block = getattr(spec, pop_key)
        pop = (block.weights.population if pop_key == "cpg" else block.population) if block is not None else None
        if pop in pops and pops[pop].scope != "muscle":
            yield Diagnostic("bad-value", f"{pop_key} targets {pop}, a {pops[pop].scope} population",
                             ctx.where(pop_key, key=True), "a population per muscle")
    for name, r, path in ctx.rules():
        if r.source.side != "ipsilateral":
            yield Diagnostic("bad-value", f"rule {name}: side is the target's (the source is where the rule starts)",
                             ctx.where(*path, "source", "side"), "side on the target only")
        if r.target.side == "contralateral" and len(spec.sides.names) < 2:
            yield Diagnostic("bad-value", f"rule {name}: a commissural target needs another side",
                             ctx.where(*path, "target", "side"), "two sides or more")
        tp = pops.get(r.target.population) if r.target.population else None
        if tp is not None and tp.scope == "body" and r.when is not None and r.when.states:
            yield Diagnostic("bad-value", f"rule {name}: gated by gait state into {r.target.population}, a body neuron",
                             ctx.where(*path, "when", "states"), "ungated rules into body populations")
        sp = pops.get(r.source.population) if r.source.population else None
        if sp is not None and sp.scope == "group" and r.when is not None and (r.when.tags or r.when.roles):
            yield Diagnostic("bad-value", f"rule {name}: from {r.source.population}, a group population, the rule is "
                             "expanded per group: when: can name groups (muscles:) and states, not tags or roles",
                             ctx.where(*path, "when"), "when: {muscles: [GROUP globs], states: [...]}")
        if r.target.side == "contralateral" and ((tp is not None and tp.scope == "body") or (sp is not None and sp.scope == "body")):
            yield Diagnostic("bad-value", f"rule {name}: a body neuron has no other side", ctx.where(*path, "target", "side"),
                             "commissural rules between side neurons")


def rules_avoid_pattern_populations(ctx: Context) -> Iterator[Diagnostic]:
    """A rule neither starts nor ends at a pattern population; pattern neurons belong to the
    ``cpg`` block (``bad-value``).

    Not allowed
    -----------
    .. code-block:: yaml

        rules:
          pf: {source: {role: agonist, population: PF}, action: excite, target: {role: agonist, population: MN}}
    """
    for name, r, path in ctx.rules():
        for end in ("source", "target"):
            pop = getattr(r, end).population
            if pop in ctx.pops and ctx.pops[pop].kind == "pattern":
                yield Diagnostic("bad-value", f"rule {name}: {end} population {pop} is a pattern population; pattern neurons belong to the cpg block",
                                 ctx.where(*path, end, "population"), "sensory, inter or motor populations")


def sensory_populations_not_targeted(ctx: Context) -> Iterator[Diagnostic]:
    """Neither a rule nor ``cpg.weights`` targets a sensory population, which its receptor alone
    drives, unless that population has ``synaptic_input: true`` (``sensory-target``).

    Not allowed
    -----------
    .. code-block:: yaml

        rules:
          Ia_back: {source: {role: agonist, population: MN}, action: excite, target: {role: agonist, population: SN_Ia}}
    """
    pops = ctx.pops
    for name, r, path in ctx.rules():
        pop = r.target.population
        if pop in pops and pops[pop].kind == "sensory" and not pops[pop].synaptic_input:
            yield Diagnostic("sensory-target", f"rule {name} targets sensory population {pop}, which its receptor alone drives",
                             ctx.where(*path, "target", "population"), f"inter or motor populations, or set populations.{pop}.synaptic_input: true")
    cpg = ctx.spec.cpg
    if cpg is not None:
        pop = cpg.weights.population
        if pop in pops and pops[pop].kind == "sensory" and not pops[pop].synaptic_input:
            yield Diagnostic("sensory-target", f"cpg.weights.population {pop} is a sensory population, which its receptor alone drives",
                             ctx.where("cpg", "weights", "population"), "an inter or motor population")


def cpg_population_is_pattern(ctx: Context) -> Iterator[Diagnostic]:
    """``cpg.population`` is a population of kind ``pattern`` (``bad-value``).

    Not allowed
    -----------
    .. code-block:: yaml

        cpg:
          population: MN
    """
    cpg = ctx.spec.cpg
    if cpg is not None and cpg.population in ctx.pops and ctx.pops[cpg.population].kind != "pattern":
        yield Diagnostic("bad-value", f"cpg.population {cpg.population} is of kind {ctx.pops[cpg.population].kind}",
                         ctx.where("cpg", "population"), "a population of kind pattern")


def pattern_weights_not_on_patterns(ctx: Context) -> Iterator[Diagnostic]:
    """``cpg.weights.population`` is an inter, motor or sensory population, not a pattern one
    (``bad-value``).

    Not allowed
    -----------
    .. code-block:: yaml

        cpg:
          weights: {population: PF, muscles: ["*"], prior: "0.1~0.1<-1,1>"}
    """
    cpg = ctx.spec.cpg
    if cpg is not None:
        pop = cpg.weights.population
        if pop in ctx.pops and ctx.pops[pop].kind not in ("inter", "motor", "sensory"):
            yield Diagnostic("bad-value", f"cpg.weights.population {pop} is of kind {ctx.pops[pop].kind}",
                             ctx.where("cpg", "weights", "population"), "an inter or motor population")


def balance_on_motor_population(ctx: Context) -> Iterator[Diagnostic]:
    """``balance.population`` is the motor population: the PD is added after the motoneuron's
    nonlinearity (eq. 4) (``bad-value``).

    Not allowed
    -----------
    .. code-block:: yaml

        balance:
          population: IN_Ia
    """
    bal = ctx.spec.balance
    if bal is not None and bal.population in ctx.pops and ctx.pops[bal.population].kind != "motor":
        yield Diagnostic("bad-value", f"balance.population {bal.population} is of kind {ctx.pops[bal.population].kind}; the PD is added after the motoneuron's nonlinearity (eq. 4)",
                         ctx.where("balance", "population"), "the motor population")


# ---------------------------------------------------------------- rules, edges and priors


def patch_rules_are_new(ctx: Context) -> Iterator[Diagnostic]:
    """An ``add`` patch does not add a rule under a name the spec already uses (``duplicate-name``).

    Not allowed
    -----------
    .. code-block:: yaml

        patches:
          - op: add
            rules:
              Ia_mono: {source: {role: agonist, population: SN_Ia}, action: excite, target: {role: agonist, population: MN}}
    """
    for i, patch in enumerate(ctx.spec.patches):
        if patch.op == "add":
            for name in patch.rules or {}:
                if name in ctx.spec.rules:
                    yield Diagnostic("duplicate-name", f"patch adds rule {name}, which exists already",
                                     ctx.where("patches", i, "rules", name, key=True), "a new rule name")


def weight_signs_match_actions(ctx: Context) -> Iterator[Diagnostic]:
    """A weight prior (a rule's, an added edge's, or the default one it falls back to) allows
    only the sign of its action: >= 0 to excite, <= 0 to inhibit (``sign-conflict``); a signed
    connection (either sign, the weight's own) gives its own prior (``missing-key``).

    Not allowed
    -----------
    .. code-block:: yaml

        defaults:
          excite: 0.5~0.1<-1,1>
        rules:
          Ia_recip: {source: {role: agonist, population: IN_Ia}, action: inhibit,
                     target: {role: antagonist, population: MN}, prior: "0.5~0.1<0,2>"}
    """
    spec = ctx.spec
    default = {"excite": spec.defaults.excite, "inhibit": inhibit_default(spec)}
    bad_default = {a: sign_problem(p, a) for a, p in default.items()}
    # a rule or edge that takes a default prior with a problem is that default's problem: reported
    # once, at the default (one root error, not one per rule)
    users = {a: 0 for a in default}  # rules and edges that take each default prior
    entries = [(f"rule {name} ({r.action})", r, path) for name, r, path in ctx.rules()]
    entries += [(f"added edge {e.source}->{e.target}", e, path) for e, path in ctx.added_edges()]
    for label, r, path in entries:
        if r.action == "signed":  # either sign: the weight's own, so its prior must be the rule's
            if r.prior is None:
                yield Diagnostic("missing-key", f"{label}: a signed connection takes its sign from its weight, so it "
                                 "needs its own prior (no default spans both signs)", ctx.where(*path, "action"),
                                 "a prior on the rule or edge, e.g. prior: 0~0.5<-1,1>")
            continue
        if r.prior is None:
            users[r.action] += 1
            if bad_default[r.action]:
                continue
        problem = sign_problem(r.prior or default[r.action], r.action)
        if problem:
            yield Diagnostic("sign-conflict", f"{label}: {problem}",
                             ctx.where(*path, "prior") if r.prior else ctx.where(*path, "action"))
    mirrored = spec.defaults.inhibit is None
    if bad_default["excite"]:
        also = f" (the default of {users['excite']} excitatory rules"
        also += f" and, mirrored, of {users['inhibit']} inhibitory ones)" if mirrored and bad_default["inhibit"] else ")"
        yield Diagnostic("sign-conflict", f"defaults.excite: {bad_default['excite']}{also}", ctx.where("defaults", "excite"))
    if bad_default["inhibit"] and not mirrored:
        yield Diagnostic("sign-conflict", f"defaults.inhibit: {bad_default['inhibit']} (the default of "
                         f"{users['inhibit']} inhibitory rules)", ctx.where("defaults", "inhibit"))


def gait_states_registered(ctx: Context) -> Iterator[Diagnostic]:
    """Every gait state named by a rule's ``when.states``, an added edge's ``states``,
    ``balance.gate`` or a reflex's ``states`` is registered (``unknown-state``).

    Not allowed
    -----------
    .. code-block:: yaml

        balance:
          gate: [EarlyStance, MidStance]
    """
    for _, r, path in ctx.rules():
        if r.when is not None and r.when.states:
            yield from ctx.states(r.when.states, (*path, "when", "states"))
    for e, path in ctx.added_edges():
        if e.states:
            yield from ctx.states(e.states, (*path, "states"))
    if ctx.spec.balance is not None:
        yield from ctx.states(ctx.spec.balance.gate, ("balance", "gate"))
    for name, r in ctx.spec.reflexes.items():
        if not r.states:
            continue
        path = ("reflexes", name, "states")
        if all(isinstance(s, str) for s in r.states):
            yield from ctx.states(r.states, path)  # type: ignore[arg-type]
        else:  # one instance per inner list
            for i, group in enumerate(r.states):
                yield from ctx.states(group, (*path, i))  # type: ignore[arg-type]


# ---------------------------------------------------------------- registered names


def oscillator_registered(ctx: Context) -> Iterator[Diagnostic]:
    """``cpg.oscillator`` is a registered oscillator model (``bad-value``).

    Not allowed
    -----------
    .. code-block:: yaml

        cpg:
          oscillator: matsuoka
    """
    cpg = ctx.spec.cpg
    if cpg is not None and cpg.oscillator not in OSCILLATORS:
        # not OSCILLATORS.unknown(): its did-you-mean would change the message
        yield Diagnostic("bad-value", f"cpg.oscillator '{cpg.oscillator}' is not registered",
                         ctx.where("cpg", "oscillator"), allowed_list(OSCILLATORS))


def reset_event_registered(ctx: Context) -> Iterator[Diagnostic]:
    """``cpg.reset`` is a registered event (``bad-value``).

    Not allowed
    -----------
    .. code-block:: yaml

        cpg:
          reset: heel_contact
    """
    cpg = ctx.spec.cpg
    if cpg is not None and cpg.reset is not None and cpg.reset not in EVENTS:
        yield Diagnostic("bad-value", f"cpg.reset '{cpg.reset}' is not a registered event",
                         ctx.where("cpg", "reset"), allowed_list(EVENTS))


def reset_options_used(ctx: Context) -> Iterator[Diagnostic]:
    """``cpg.reset_delay`` and ``cpg.reset_threshold`` are given only with ``reset: load_onset``,
    the one event that reads them (``bad-value``).

    Not allowed
    -----------
    .. code-block:: yaml

        cpg:
          reset: heel_strike
          reset_delay: 0.05
    """
    cpg = ctx.spec.cpg
    if cpg is None or cpg.reset == "load_onset":
        return
    for key in ("reset_delay", "reset_threshold"):
        if key in cpg.model_fields_set:
            yield Diagnostic("bad-value", f"cpg.{key} is read only by reset: load_onset (this CPG resets on "
                             f"{cpg.reset or 'nothing'}): it would be ignored", ctx.where("cpg", key, key=True),
                             "reset: load_onset with it, or no " + key)


def pattern_shapes_registered(ctx: Context) -> Iterator[Diagnostic]:
    """Each CPG pattern's ``shape`` is a registered pattern shape (``bad-value``).

    Not allowed
    -----------
    .. code-block:: yaml

        cpg:
          patterns:
            P0: {shape: gaussian, mean: 0.25, half_width: 0.2}
    """
    cpg = ctx.spec.cpg
    if cpg is not None:
        for pname, pat in cpg.patterns.items():
            if pat.shape not in PATTERN_SHAPES:
                yield Diagnostic("bad-value", f"cpg.patterns.{pname}.shape '{pat.shape}' is not registered",
                                 ctx.where("cpg", "patterns", pname, "shape"), allowed_list(PATTERN_SHAPES))


def balance_signal_registered(ctx: Context) -> Iterator[Diagnostic]:
    """``balance.signal`` is a registered balance signal (``bad-value``).

    Not allowed
    -----------
    .. code-block:: yaml

        balance:
          signal: trunk_lean
    """
    bal = ctx.spec.balance
    if bal is not None and bal.signal not in BALANCE_SIGNALS:
        # not BALANCE_SIGNALS.unknown(): its did-you-mean would change the message
        yield Diagnostic("bad-value", f"balance.signal '{bal.signal}' is not registered",
                         ctx.where("balance", "signal"), allowed_list(BALANCE_SIGNALS))


def gait_machine_registered(ctx: Context) -> Iterator[Diagnostic]:
    """``gait.machine`` is a registered gait-state machine (``bad-value``).

    Not allowed
    -----------
    .. code-block:: yaml

        gait:
          machine: scon
    """
    gait = ctx.spec.gait
    if gait is not None and gait.machine not in GAIT_MACHINES:
        yield GAIT_MACHINES.unknown(gait.machine, ctx.where("gait", "machine"), "gait.machine")


# ---------------------------------------------------------------- sides of the CPG, reflexes, names


def initial_phase_per_side(ctx: Context) -> Iterator[Diagnostic]:
    """``cpg.initial_phase`` gives one phase for each side and names no other (``unknown-side``,
    ``missing-key``).

    Not allowed
    -----------
    .. code-block:: yaml

        cpg:
          initial_phase: {right: 0.0, lft: 3.14}
    """
    cpg, sides = ctx.spec.cpg, ctx.spec.sides.names
    if cpg is None:
        return
    for side in cpg.initial_phase:
        if side not in sides:
            yield Diagnostic("unknown-side", f"cpg.initial_phase: '{side}' is not a side",
                             ctx.where("cpg", "initial_phase", side, key=True), allowed_list(sides))
    for side in sides:
        if side not in cpg.initial_phase:
            yield Diagnostic("missing-key", f"cpg.initial_phase: no phase for side {side}", ctx.where("cpg", "initial_phase"))


def reflex_channels_fit_source(ctx: Context) -> Iterator[Diagnostic]:
    """A reflex has only the terms its source provides (length, velocity, force for a muscle;
    position, velocity for a balance signal), and ``allow_negative`` only on muscle signals
    (``bad-value``).

    Not allowed
    -----------
    .. code-block:: yaml

        reflexes:
          trunk: {target: [hamstrings], source: pelvis_tilt, length: {gain: 1}}
    """
    for name, r in ctx.spec.reflexes.items():
        kind = reflex_source_kind(r)
        for ch in ("length", "velocity", "force", "position"):
            c = getattr(r, ch)
            if c is None:
                continue
            if ch not in REFLEX_CHANNELS[kind]:
                yield Diagnostic("bad-value", f"reflexes.{name}.{ch}: a {'DofReflex' if kind == 'dof' else 'MuscleReflex'} has no {ch} term",
                                 ctx.where("reflexes", name, ch, key=True), ", ".join(REFLEX_CHANNELS[kind]))
            elif kind == "dof" and c.allow_negative is not None:
                yield Diagnostic("bad-value", f"reflexes.{name}.{ch}.allow_negative: a DofReflex keeps negative terms",
                                 ctx.where("reflexes", name, ch, "allow_negative", key=True), "allow_negative on muscle signals only")


def reflex_has_term(ctx: Context) -> Iterator[Diagnostic]:
    """A reflex has at least one term: length, velocity, force, position or constant
    (``missing-key``).

    Not allowed
    -----------
    .. code-block:: yaml

        reflexes:
          soleus_stretch: {target: [soleus], states: [Swing]}
    """
    for name, r in ctx.spec.reflexes.items():
        if not any(getattr(r, ch) is not None for ch in ("length", "velocity", "force", "position", "constant")):
            yield Diagnostic("missing-key", f"reflexes.{name} has no term", ctx.where("reflexes", name, key=True),
                             "length, velocity, force, position or constant")


def reflex_clamp_ordered(ctx: Context) -> Iterator[Diagnostic]:
    """A reflex's ``min`` is not above its ``max`` (``bad-value``).

    Not allowed
    -----------
    .. code-block:: yaml

        reflexes:
          drive: {target: [soleus], constant: 0.1, min: 0.5, max: 0.2}
    """
    for name, r in ctx.spec.reflexes.items():
        if r.min is not None and r.max is not None and r.min > r.max:
            yield Diagnostic("bad-value", f"reflexes.{name}: min {r.min:g} is above max {r.max:g}",
                             ctx.where("reflexes", name, "min"), "min <= max")


def templates_valid(ctx: Context) -> Iterator[Diagnostic]:
    """A parameter-name template (a rule's ``parameter``, each of ``naming``) is well formed and
    uses only the fields of its kind (:data:`TEMPLATE_FIELDS`) (``bad-template``).

    Not allowed
    -----------
    .. code-block:: yaml

        naming:
          weight: "{src}.{muscle}.w"   # a weight has src and dst, not muscle
    """
    for _, r, path in ctx.rules():
        if r.parameter is not None:
            yield from ctx.template(r.parameter, "weight", (*path, "parameter"))
    for kind in TEMPLATE_FIELDS:
        yield from ctx.template(getattr(ctx.spec.naming, kind), kind, ("naming", kind))


# ---------------------------------------------------------------- the table

#: Every rule of the second pass, in the order :func:`check_references` runs them. The loader
#: sorts the findings by location, so the order here only decides ties.
CHECKERS: list[Checker] = [
    # populations
    one_motor_population,
    activations_registered,
    receptors_on_sensory_only,
    receptors_registered,
    # sides and muscles
    side_suffixes_distinct,
    muscle_not_own_relation,
    muscle_relations_consistent,
    muscles_exist,
    muscle_globs_match,
    # populations that are referred to
    populations_exist,
    drives_exist,
    drive_schedules_valid,
    population_scopes_valid,
    rules_avoid_pattern_populations,
    sensory_populations_not_targeted,
    cpg_population_is_pattern,
    pattern_weights_not_on_patterns,
    balance_on_motor_population,
    # rules, edges and priors
    patch_rules_are_new,
    weight_signs_match_actions,
    gait_states_registered,
    # registered names
    oscillator_registered,
    reset_event_registered,
    reset_options_used,
    pattern_shapes_registered,
    balance_signal_registered,
    gait_machine_registered,
    # CPG sides, reflexes, parameter names
    initial_phase_per_side,
    reflex_channels_fit_source,
    reflex_has_term,
    reflex_clamp_ordered,
    templates_valid,
]


def check_references(loaded: LoadedSpec, checkers: Iterable[Checker] | None = None) -> list[Diagnostic]:
    """Every reference and consistency error (and warning) of a loaded spec.

    Parameters
    ----------
    loaded
        A structurally valid spec with its positions.
    checkers
        The rules to check (default: all of :data:`CHECKERS`), run in order.

    Returns
    -------
    list of Diagnostic
        The findings of every checker, checker by checker (unsorted).
    """
    ctx = Context(loaded)
    out: list[Diagnostic] = []
    for checker in CHECKERS if checkers is None else checkers:
        out.extend(checker(ctx))
    return out


def inhibit_default(spec: NetworkSpec) -> Prior:
    """The inhibitory prior: as given, or the mirror image of the excitatory one."""
    return spec.defaults.inhibit or spec.defaults.excite.scaled(-1.0)
