"""Second pass: names that must refer to something, and values that must agree.

Runs on a structurally valid spec and returns every finding at once.
"""

from __future__ import annotations

import fnmatch
import string
from collections.abc import Iterable

from netspec.errors import Diagnostic, Location, allowed_list, did_you_mean
from netspec.models import NetworkSpec, Rule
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


def check_references(loaded: object) -> list[Diagnostic]:
    """Every reference and consistency error (and warning) of a loaded spec."""
    spec: NetworkSpec = loaded.spec  # type: ignore[attr-defined]
    where = loaded.where  # type: ignore[attr-defined]
    out: list[Diagnostic] = []

    def err(code: str, msg: str, loc: Location | None, allowed: str | None = None) -> None:
        out.append(Diagnostic(code, msg, loc, allowed))

    muscles = list(spec.muscles)
    pops = spec.populations

    def muscle_globs(globs: Iterable[str], path: tuple) -> None:
        for i, g in enumerate(globs):
            if not fnmatch.filter(muscles, g):
                dotted = ".".join(map(str, path))
                err("unknown-muscle", f"{dotted}[{i}] '{g}' matches no muscle{did_you_mean(g, muscles)}", where(*path, i), allowed_list(muscles))

    def states(names: Iterable[str], path: tuple) -> None:
        for i, s in enumerate(names):
            if s not in GAIT_STATES:
                err("unknown-state", f"gait state '{s}' is not registered", where(*path, i), ", ".join(GAIT_STATES))

    def template(text: str, kind: str, path: tuple) -> None:
        try:
            used = template_fields(text)
        except ValueError as exc:
            err("bad-template", f"malformed template '{text}': {exc}", where(*path))
            return
        bad = used - TEMPLATE_FIELDS[kind]
        if bad:
            err(
                "bad-template",
                f"template '{text}' uses unknown field(s) {', '.join(sorted(bad))}",
                where(*path),
                ", ".join(sorted(TEMPLATE_FIELDS[kind])),
            )
            return
        try:  # conversions and format specs must work too
            text.format(**dict.fromkeys(TEMPLATE_FIELDS[kind], "x"))
        except (ValueError, KeyError, IndexError, AttributeError) as exc:
            err("bad-template", f"template '{text}' cannot be filled: {exc}", where(*path), "plain {field} names")

    # populations
    motors = [n for n, p in pops.items() if p.kind == "motor"]
    if len(motors) != 1:
        err(
            "bad-value",
            f"exactly one population must be of kind motor; found {len(motors)}"
            + (f" ({', '.join(motors)})" if motors else ""),
            where("populations"),
        )
    for name, p in pops.items():
        if p.activation not in ACTIVATIONS:
            err(
                "unknown-activation",
                f"populations.{name}.activation '{p.activation}' is not registered",
                where("populations", name, "activation"),
                allowed_list(ACTIVATIONS),
            )
        if p.kind == "sensory" and p.receptor is None:
            err("receptor-mismatch", f"sensory population {name} has no receptor", where("populations", name, key=True), allowed_list(RECEPTORS))
        elif p.kind != "sensory" and p.receptor is not None:
            err("receptor-mismatch", f"{p.kind} population {name} cannot have a receptor", where("populations", name, "receptor"), "receptors on sensory populations only")
        elif p.receptor is not None and p.receptor not in RECEPTORS:
            err("unknown-receptor", f"populations.{name}.receptor '{p.receptor}' is not registered", where("populations", name, "receptor"), allowed_list(RECEPTORS))
        if p.synaptic_input and p.kind != "sensory":
            err("receptor-mismatch", f"{p.kind} population {name}: synaptic_input is for sensory populations", where("populations", name, "synaptic_input"), "synaptic_input on sensory populations only")
        if p.offset is not None and p.kind != "sensory":
            err("receptor-mismatch", f"{p.kind} population {name} cannot have a receptor offset", where("populations", name, "offset"), "offsets on sensory populations only")

    # sides
    seen_suffix: dict[str, str] = {}
    for side, sd in spec.sides.names.items():
        if sd.suffix in seen_suffix:
            err("duplicate-name", f"sides {seen_suffix[sd.suffix]} and {side} share the suffix '{sd.suffix}'", where("sides", "names", side, "suffix"), "a distinct suffix per side")
        seen_suffix[sd.suffix] = side

    # muscles
    for name, m in spec.muscles.items():
        for field in ("antagonists", "synergists"):
            for i, other in enumerate(getattr(m, field)):
                loc = where("muscles", name, field, i)
                if other == name:
                    err("self-antagonist", f"muscles.{name}.{field}[{i}] is the muscle itself", loc, "other muscles")
                elif other not in spec.muscles:
                    err("unknown-muscle", f"muscles.{name}.{field}[{i}] '{other}': no such muscle{did_you_mean(other, muscles)}", loc, allowed_list(muscles))

    # rules (the spec's and those added by patches)
    def rule(name: str, r: Rule, path: tuple) -> None:
        for end in ("source", "target"):
            pop = getattr(r, end).population
            if pop not in pops:
                err("unknown-population", f"rule {name}: {end} population '{pop}': no such population{did_you_mean(pop, pops)}", where(*path, end, "population"), allowed_list(pops))
            elif pops[pop].kind == "pattern":
                err("bad-value", f"rule {name}: {end} population {pop} is a pattern population; pattern neurons belong to the cpg block",
                    where(*path, end, "population"), "sensory, inter or motor populations")
            elif end == "target" and pops[pop].kind == "sensory" and not pops[pop].synaptic_input:
                err("sensory-target", f"rule {name} targets sensory population {pop}, which its receptor alone drives",
                    where(*path, end, "population"), f"inter or motor populations, or set populations.{pop}.synaptic_input: true")
        prior = r.prior or (spec.defaults.excite if r.action == "excite" else inhibit_default(spec))
        problem = sign_problem(prior, r.action)
        if problem:
            err("sign-conflict", f"rule {name} ({r.action}): {problem}", where(*path, "prior") if r.prior else where(*path, "action"))
        if r.when is not None:
            if r.when.muscles:
                muscle_globs(r.when.muscles, (*path, "when", "muscles"))
            if r.when.states:
                states(r.when.states, (*path, "when", "states"))
        if r.parameter is not None:
            template(r.parameter, "weight", (*path, "parameter"))

    for name, r in spec.rules.items():
        rule(name, r, ("rules", name))
    for i, patch in enumerate(spec.patches):
        if patch.op == "add":
            for name, r in (patch.rules or {}).items():
                if name in spec.rules:
                    err("duplicate-name", f"patch adds rule {name}, which exists already", where("patches", i, "rules", name, key=True), "a new rule name")
                rule(name, r, ("patches", i, "rules", name))
            for j, e in enumerate(patch.edges or []):
                prior = e.prior or (spec.defaults.excite if e.action == "excite" else inhibit_default(spec))
                problem = sign_problem(prior, e.action)
                if problem:
                    err("sign-conflict", f"added edge {e.source}->{e.target}: {problem}",
                        where("patches", i, "edges", j, "prior") if e.prior else where("patches", i, "edges", j, "action"))
                if e.states:
                    states(e.states, ("patches", i, "edges", j, "states"))

    # defaults
    problem = sign_problem(spec.defaults.excite, "excite")
    if problem:
        err("sign-conflict", f"defaults.excite: {problem}", where("defaults", "excite"))
    if spec.defaults.inhibit is not None:
        problem = sign_problem(spec.defaults.inhibit, "inhibit")
        if problem:
            err("sign-conflict", f"defaults.inhibit: {problem}", where("defaults", "inhibit"))

    # CPG
    cpg = spec.cpg
    if cpg is not None:
        if cpg.oscillator not in OSCILLATORS:
            err("bad-value", f"cpg.oscillator '{cpg.oscillator}' is not registered", where("cpg", "oscillator"), allowed_list(OSCILLATORS))
        if cpg.reset is not None and cpg.reset not in EVENTS:
            err("bad-value", f"cpg.reset '{cpg.reset}' is not a registered event", where("cpg", "reset"), allowed_list(EVENTS))
        if cpg.population not in pops:
            err("unknown-population", f"cpg.population '{cpg.population}': no such population", where("cpg", "population"), allowed_list(pops))
        elif pops[cpg.population].kind != "pattern":
            err("bad-value", f"cpg.population {cpg.population} is of kind {pops[cpg.population].kind}", where("cpg", "population"), "a population of kind pattern")
        for side in cpg.initial_phase:
            if side not in spec.sides.names:
                err("unknown-side", f"cpg.initial_phase: '{side}' is not a side", where("cpg", "initial_phase", side, key=True), allowed_list(spec.sides.names))
        for side in spec.sides.names:
            if side not in cpg.initial_phase:
                err("missing-key", f"cpg.initial_phase: no phase for side {side}", where("cpg", "initial_phase"))
        for pname, pat in cpg.patterns.items():
            if pat.shape not in PATTERN_SHAPES:
                err("bad-value", f"cpg.patterns.{pname}.shape '{pat.shape}' is not registered", where("cpg", "patterns", pname, "shape"), allowed_list(PATTERN_SHAPES))
        if cpg.weights.population not in pops:
            err("unknown-population", f"cpg.weights.population '{cpg.weights.population}': no such population", where("cpg", "weights", "population"), allowed_list(pops))
        elif pops[cpg.weights.population].kind == "sensory" and not pops[cpg.weights.population].synaptic_input:
            err("sensory-target", f"cpg.weights.population {cpg.weights.population} is a sensory population, which its receptor alone drives",
                where("cpg", "weights", "population"), "an inter or motor population")
        elif pops[cpg.weights.population].kind not in ("inter", "motor", "sensory"):
            err("bad-value", f"cpg.weights.population {cpg.weights.population} is of kind {pops[cpg.weights.population].kind}", where("cpg", "weights", "population"), "an inter or motor population")
        muscle_globs(cpg.weights.muscles, ("cpg", "weights", "muscles"))

    # balance
    bal = spec.balance
    if bal is not None:
        if bal.signal not in BALANCE_SIGNALS:
            err("bad-value", f"balance.signal '{bal.signal}' is not registered", where("balance", "signal"), allowed_list(BALANCE_SIGNALS))
        states(bal.gate, ("balance", "gate"))
        if bal.population not in pops:
            err("unknown-population", f"balance.population '{bal.population}': no such population", where("balance", "population"), allowed_list(pops))
        elif pops[bal.population].kind != "motor":
            err("bad-value", f"balance.population {bal.population} is of kind {pops[bal.population].kind}; the PD is added after the motoneuron's nonlinearity (eq. 4)", where("balance", "population"), "the motor population")
        for m in bal.muscles:
            if m not in spec.muscles:
                err("unknown-muscle", f"balance.muscles: '{m}': no such muscle{did_you_mean(m, muscles)}", where("balance", "muscles", m, key=True), allowed_list(muscles))

    # gait machine
    if spec.gait is not None and spec.gait.machine not in GAIT_MACHINES:
        err("bad-value", f"gait.machine '{spec.gait.machine}' is not registered{did_you_mean(spec.gait.machine, GAIT_MACHINES)}",
            where("gait", "machine"), allowed_list(GAIT_MACHINES))

    # direct reflexes
    for name, r in spec.reflexes.items():
        path = ("reflexes", name)
        muscle_globs(r.target, (*path, "target"))
        kind = "muscle"
        if r.source is not None:
            if r.source in BALANCE_SIGNALS:
                kind = "dof"
            elif r.source not in spec.muscles:
                err("unknown-muscle", f"reflexes.{name}.source '{r.source}' is neither a muscle nor a balance signal"
                    f"{did_you_mean(r.source, [*muscles, *BALANCE_SIGNALS])}", where(*path, "source"),
                    allowed_list([*muscles, *BALANCE_SIGNALS]))
        for ch in ("length", "velocity", "force", "position"):
            c = getattr(r, ch)
            if c is None:
                continue
            if ch not in REFLEX_CHANNELS[kind]:
                err("bad-value", f"reflexes.{name}.{ch}: a {'DofReflex' if kind == 'dof' else 'MuscleReflex'} has no {ch} term",
                    where(*path, ch, key=True), ", ".join(REFLEX_CHANNELS[kind]))
            elif kind == "dof" and c.allow_negative is not None:
                err("bad-value", f"reflexes.{name}.{ch}.allow_negative: a DofReflex keeps negative terms",
                    where(*path, ch, "allow_negative", key=True), "allow_negative on muscle signals only")
        if not any(getattr(r, ch) is not None for ch in ("length", "velocity", "force", "position", "constant")):
            err("missing-key", f"reflexes.{name} has no term", where(*path, key=True), "length, velocity, force, position or constant")
        if r.min is not None and r.max is not None and r.min > r.max:
            err("bad-value", f"reflexes.{name}: min {r.min:g} is above max {r.max:g}", where(*path, "min"), "min <= max")
        if r.states:
            flat = [s for group in reflex_states(r.states) for s in group]
            nested = not all(isinstance(s, str) for s in r.states)
            for i, group in enumerate(r.states):
                if nested:
                    states(group, (*path, "states", i))
            if not nested:
                states(flat, (*path, "states"))

    # naming
    for kind in TEMPLATE_FIELDS:
        template(getattr(spec.naming, kind), kind, ("naming", kind))
    return out


def inhibit_default(spec: NetworkSpec) -> Prior:
    """The inhibitory prior: as given, or the mirror image of the excitatory one."""
    return spec.defaults.inhibit or spec.defaults.excite.scaled(-1.0)
