"""The network language: pydantic models of a network spec.

Every model forbids unknown keys. Names are checked against each other in a second pass
(:mod:`netspec.checks`); this module only says what each value may look like. The spec
reference in ``docs/spec-reference.md`` and the JSON Schema are generated from these classes,
so the field descriptions here are the documentation.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, StringConstraints, model_validator

from netspec.priors import PriorField

Name = Annotated[str, StringConstraints(pattern=r"^[A-Za-z][A-Za-z0-9_]*$")]
PopulationName = Annotated[str, StringConstraints(pattern=r"^[A-Za-z][A-Za-z0-9_+]*$")]
#: a spinal segment, part of every parameter name (``L5``)
Segment = Annotated[str, StringConstraints(pattern=r"^[A-Za-z0-9][A-Za-z0-9_]*$")]
#: a side's suffix, part of every muscle and neuron name (``_r``)
Suffix = Annotated[str, StringConstraints(pattern=r"^[A-Za-z0-9_]*$")]
#: what a parameter name may contain: a .par file splits its columns on whitespace and skips lines
#: that start with #; SCONE's names use letters, digits and _ . + - > (``P0.ALL.PF->soleus.ALL.MN.w``)
PARAMETER_NAME = r"^[A-Za-z0-9_][A-Za-z0-9_.+\->]*$"
Globs = Annotated[
    list[str],
    Field(min_length=1, description="names or glob patterns (fnmatch: *, ?, [abc])"),
]


class Strict(BaseModel):
    """Base of every spec model: unknown keys are errors, instances are immutable."""

    # validate_default: defaults written as SCONE text (priors) are parsed like user input
    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)


class Offset(Strict):
    """A free offset added to a sensory neuron's receptor signal (the paper's II offset w0)."""

    name: Name = Field("w0", description="parameter suffix, as in SCONE's `<muscle>.L5.SN_II.w0`")
    prior: PriorField = Field(description="prior of the offset")


class Population(Strict):
    """A neuron type. Each muscle (and side) gets one neuron of each population it uses."""

    kind: Literal["sensory", "inter", "motor", "pattern"] = Field(
        description="sensory: driven by a receptor; inter/motor: driven by weighted inputs; "
        "pattern: a CPG pattern-formation neuron"
    )
    scope: Literal["muscle", "group", "leg", "body"] = Field(
        "muscle", description="how many neurons: one per muscle and side; per muscle group of `groups:` and side; "
        "per leg (side), e.g. a half-centre; or one for the body. A rule's endpoint reaches the neuron whose "
        "muscle, group, leg or body holds the muscle its role resolves to")
    groups: list[Name] | None = Field(None, description="scope group: the groups of `groups:` that get a neuron "
                                      "(default: all)")
    activation: str = Field("clip01", description="registered activation function f(y)")
    receptor: str | None = Field(None, description="registered receptor (sensory only)")
    tau: float | None = Field(None, gt=0, description="time constant in s (default: defaults.tau)")
    offset: Offset | None = Field(None, description="free offset added to the receptor signal")
    delay: float | None = Field(None, ge=0, description="sensory only: afferent delay in s (default: the receptor's "
                                "own if it has one, else the muscle's delay)")
    synaptic_input: bool = Field(
        False,
        description="sensory only: also sum weighted inputs from other neurons (e.g. presynaptic "
        "inhibition of the afferent's terminals); otherwise the receptor is its only input",
    )
    label: str | None = Field(None, description="short label for drawings")
    description: str | None = None


class Muscle(Strict):
    """One muscle of a leg: its roles in Table 1 of the paper and its neural delay."""

    label: str | None = Field(None, description="short name used in drawings, e.g. GAS")
    role: Literal["extensor", "flexor", "both"] = Field(
        description="extensor, flexor, or both (bi-articular muscles that are both, Table 1)"
    )
    antagonists: list[Name] = Field(default_factory=list, description="muscles it inhibits")
    synergists: list[Name] = Field(default_factory=list, description="muscles sharing its action")
    delay: float = Field(ge=0, description="one-way neural delay of its afferents in s")
    efferent_delay: float = Field(0.0, ge=0, description="s: its excitation (the motoneuron's output with the "
                                  "balance and direct-reflex terms) reaches the muscle this much later; 0: in the "
                                  "same step. SCONE splits its two-way delays half afferent, half efferent")
    segment: Segment | None = Field(None, description="spinal segment (default: defaults.segment)")
    tags: list[str] = Field(default_factory=list, description="free-form tags for rule conditions")
    description: str | None = None


class Endpoint(Strict):
    """One end of a rule: which muscle(s) relative to the rule's agonist, and which population;
    or, as a source only, a drive (``drives:``), which reaches the agonist's targets on each side."""

    role: Literal["agonist", "antagonist", "synergist", "extensor", "flexor"] | None = Field(
        None, description="agonist: the muscle itself; antagonist/synergist: each one it lists; "
        "extensor/flexor: the muscle itself if it has that role (required with population)"
    )
    population: PopulationName | None = Field(None, description="the neuron population (required unless drive)")
    drive: Name | None = Field(None, description="a drive of `drives:` as the source, instead of role and population")
    side: Literal["ipsilateral", "contralateral"] = Field(
        "ipsilateral", description="target only: the neuron on the source's side, or on each other side (a "
        "commissural pathway, named by naming.commissural unless the rule gives a parameter template)")

    @model_validator(mode="after")
    def _one_kind(self) -> Endpoint:
        if self.drive is not None:
            if self.role is not None or self.population is not None:
                raise ValueError("an endpoint is either a drive or a role and a population, not both")
        elif self.role is None or self.population is None:
            raise ValueError("an endpoint needs a role and a population (or, as a source, a drive)")
        return self


class Condition(Strict):
    """When a rule applies: to which agonist muscles, and in which gait states it conducts."""

    muscles: Globs | None = Field(None, description="agonist muscle names or globs")
    tags: list[str] | None = Field(None, description="the agonist must carry all these tags")
    roles: list[Literal["extensor", "flexor"]] | None = Field(
        None, description="the agonist must have one of these roles"
    )
    states: list[str] | None = Field(
        None, min_length=1, description="gait states in which the connection conducts (gated)"
    )


class Rule(Strict):
    """A pathway rule, expanded over every muscle that satisfies it (SCONE's ReflexRule)."""

    source: Endpoint
    action: Literal["excite", "inhibit", "signed"] = Field(
        description="the sign of the connection: excite (its weight >= 0), inhibit (<= 0), or signed (the "
        "weight's own sign, either way: SCONE's weights signed by their prior; the rule must give its prior)")
    target: Endpoint
    prior: PriorField | None = Field(None, description="weight prior (default: by action; required for signed)")
    normalize: bool = Field(False, description="divide each connection's weight by the number of this rule's "
                            "connections into the same neuron (SCONE's 1/n over a group's sources)")
    when: Condition | None = None
    parameter: str | None = Field(
        None, description="parameter-name template for this rule (default: naming.weight)"
    )
    description: str | None = None


class Side(Strict):
    """One side of the body."""

    suffix: Suffix = Field(description="appended to muscle names on this side, e.g. _r")


class Sides(Strict):
    """The body's sides and whether they share parameters."""

    names: dict[Name, Side] = Field(min_length=1, description="side name -> side")
    share_parameters: bool = Field(True, description="one parameter serves both sides")


class Pattern(Strict):
    """One pattern-formation primitive of the normalized phase (eq. 8)."""

    shape: str = Field("raised_cosine", description="registered pattern shape")
    mean: float = Field(ge=0, le=1, description="phase of the peak, in [0, 1]")
    half_width: float = Field(gt=0, le=1, description="half width, in units of the cycle")
    periodic: bool = Field(
        True, description="measure the distance to the mean around the cycle, so that a pattern "
        "near phase 0 or 1 continues across the wrap (eq. 8 read on a circle)",
    )


class PatternWeights(Strict):
    """Weights from every pattern into a population of the selected muscles (eq. 9)."""

    population: PopulationName = Field("MN", description="target population")
    muscles: Globs = Field(["*"], description="target muscles")
    prior: PriorField = Field(description="prior of each weight")


class FrequencyDrive(Strict):
    """A drive that sets the oscillators' frequency: ``omega + gain * drive`` (rad/s), the
    brainstem command of speed that CPG models take (each side's oscillator reads the drive's
    node of its side, or the body's)."""

    drive: Name = Field(description="a drive of `drives:`")
    gain: PriorField = Field(description="rad/s per unit of the drive (a parameter, named by naming.frequency_drive)")


class CPG(Strict):
    """Two coupled phase oscillators with pattern formation (Di Russo 2023 section 2.2.2)."""

    oscillator: str = Field("phase", description="registered oscillator model")
    population: PopulationName = Field("PF", description="population of the pattern neurons")
    omega: PriorField = Field(description="angular frequency (rad/s) prior")
    coupling: float = Field(ge=0, description="coupling constant gamma (rad/s)")
    reset: str | None = Field("heel_strike", description="event that resets a leg's phase to 0")
    reset_delay: float = Field(0.0, ge=0, description="s; reset load_onset: the leg load is seen this much later "
                               "(the paper's SCONE fork: 0.05)")
    reset_threshold: float = Field(0.1, gt=0, description="body weights; reset load_onset: the load the onset crosses")
    initial_phase: dict[Name, float] = Field(description="side name -> initial phase in rad")
    phase_offset: PriorField = Field(description="prior of the free offset on each initial phase")
    patterns: dict[Name, Pattern] = Field(min_length=1)
    weights: PatternWeights
    frequency_drive: FrequencyDrive | None = Field(None, description="a drive added to omega (a descending speed "
                                                   "command)")


class Gains(Strict):
    """PD gains of one balance target, as SCONE's DofReflex: u = KP (P0 - q) + KV (0 - dq) on the
    delayed coordinate q (OpenSim's pelvis_tilt: positive tilts backward). With the paper's forward
    lean theta = -q and theta0 = -P0 this is eq. 5."""

    P0: PriorField = Field(description="target angle (rad)")
    KP: PriorField = Field(description="proportional gain")
    KV: PriorField = Field(description="derivative gain")


class Balance(Strict):
    """The stance-gated trunk balance PD, added after the MN nonlinearity (eq. 4, 5)."""

    signal: str = Field("pelvis_tilt", description="registered balance signal")
    delay: float = Field(ge=0, description="feedback delay in s")
    gate: list[str] = Field(min_length=1, description="gait states in which it acts")
    population: PopulationName = Field("MN", description="whose output it is added to")
    muscles: dict[Name, Gains] = Field(min_length=1)


class GaitMachine(Strict):
    """The per-leg gait-state machine that sets the state flags gated connections read (SCONE's
    GaitStateController). A threshold left out takes SCONE's default as a constant (no parameter);
    one given becomes a parameter named by ``naming.gait`` (fixed when the prior is a constant).

    With machine ``scone`` a leg's load is its contact force in body weights and its sagittal
    position is the centre of mass of its ``foot`` body (the talus) minus the pelvis's (the parent
    body of the ``thigh``), forward positive, in leg lengths. Transitions, checked once per control
    step on the current plant state (``self``: this leg, ``other``: the contralateral one):
    EarlyStance -> Liftoff if other is loaded (load > stance_load_threshold) and this foot is behind
    it (``pos < other pos``), else -> LateStance if ``pos < late_stance_threshold``; LateStance ->
    Liftoff on the same contralateral test or ``pos < liftoff_threshold``; Liftoff -> Swing if
    ``load <= swing_load_threshold``; Swing -> EarlyStance if loaded and ``pos > other pos``,
    -> Landing if not loaded and ``pos > landing_threshold``; Landing -> EarlyStance if loaded.
    The first step initializes from Unknown as SCONE does."""

    machine: str = Field("scone", description="registered gait-state machine")
    stance_load_threshold: PriorField | None = Field(
        None, description="load (body weights) above which a leg may enter stance (default 0.1)")
    swing_load_threshold: PriorField | None = Field(
        None, description="load at or below which a Liftoff leg enters Swing (default: stance_load_threshold)")
    landing_threshold: PriorField | None = Field(
        None, description="sagittal foot position (leg lengths) beyond which an unloaded Swing leg is Landing (default 0)")
    late_stance_threshold: PriorField | None = Field(
        None, description="sagittal foot position (leg lengths) behind which an EarlyStance leg is in LateStance (default 0)")
    liftoff_threshold: float = Field(
        -1.0, description="sagittal foot position (leg lengths) behind which a LateStance leg lifts off (SCONE's default, "
        "-1, never triggers)")
    load: Literal["magnitude", "vertical"] = Field(
        "magnitude", description="leg load: the contact force's magnitude (SCONE's Leg::GetLoad) or its vertical component")
    leg_length: float | None = Field(
        None, gt=0, description="m (SCONE's override_leg_length); default: the sum of the body-origin distances from "
        "the foot up to the thigh, as SCONE measures it")
    foot: str = Field("talus", description="the leg's lower body, whose centre of mass is the foot position, without "
                      "the side suffix (SCONE's leg_lower_body: by default the body two below the thigh, the talus)")
    thigh: str = Field("femur", description="the leg's upper body, without the side suffix (SCONE's leg_upper_body; "
                       "its parent, the pelvis, is the base)")


class ReflexChannel(Strict):
    """One term of a direct reflex: ``gain * (signal - offset)`` for a muscle signal,
    ``gain * (offset - signal)`` for a coordinate (SCONE's MuscleReflex and DofReflex)."""

    gain: PriorField = Field(description="KL, KV, KF (muscle) or KP, KV (coordinate)")
    offset: PriorField | None = Field(
        None, description="L0, V0, F0 or P0, V0 (default: SCONE's, L0 = 1, the others 0; not a parameter)")
    allow_negative: bool | None = Field(
        None, description="keep a negative term (muscle signals only; SCONE's allow_neg_L/V/F, default: "
        "length and force yes, velocity no)")


class Reflex(Strict):
    """A direct, delayed pathway from a plant signal to the excitation of target muscles, without
    neurons: SCONE's MuscleReflex (a muscle source), DofReflex (a coordinate source, e.g.
    pelvis_tilt) and FeedForwardController of degree 0 (``constant`` only), inside a
    ConditionalController (``states``). Its output, ``min(max(C0 + sum of terms, min), max)``, is
    added to the motoneuron's output before the excitation is clamped to [0.01, 1]."""

    target: Globs = Field(description="target muscles (names or globs, one instance per muscle and side)")
    source: str | None = Field(
        None, description="a muscle (its sensors feed the targets on the same side) or a registered balance "
        "signal (a DofReflex); default: each target muscle itself")
    states: list[str] | list[list[str]] | None = Field(
        None, min_length=1, description="gait states in which it acts; a list of lists makes one instance per "
        "inner list, with its own parameters (SCONE's comma-separated states)")
    delay: float = Field(0.0, ge=0, description="one-way delay of its input in s")
    length: ReflexChannel | None = Field(None, description="normalized fiber length term (KL, L0)")
    velocity: ReflexChannel | None = Field(
        None, description="normalized fiber velocity term (KV, V0), or the coordinate's rate for a DofReflex")
    force: ReflexChannel | None = Field(None, description="normalized tendon force term (KF, F0)")
    position: ReflexChannel | None = Field(None, description="coordinate term of a DofReflex (KP, P0)")
    constant: PriorField | None = Field(None, description="constant output C0 (a feed-forward drive)")
    min: float | None = Field(None, description="lower clamp of the output (SCONE's min_control_value)")
    max: float | None = Field(None, description="upper clamp of the output (SCONE's max_control_value)")
    description: str | None = None


class ConstantSchedule(Strict):
    """A drive that holds one value (a prior makes it a free parameter: a tonic drive to optimize)."""

    kind: Literal["constant"]
    value: PriorField = Field(description="the drive's value")


class StepSchedule(Strict):
    """``initial`` before ``at``, ``final`` from ``at`` on (a change of command mid-run)."""

    kind: Literal["step"]
    at: PriorField = Field(description="s: the time of the step")
    initial: PriorField = Field(0.0, description="the value before")
    final: PriorField = Field(description="the value after")


class RampSchedule(Strict):
    """``initial`` until ``start``, then linearly to ``final`` at ``stop``, held after."""

    kind: Literal["ramp"]
    start: PriorField = Field(description="s")
    stop: PriorField = Field(description="s, after start")
    initial: PriorField = Field(0.0, description="the value until start")
    final: PriorField = Field(description="the value from stop on")


class PulsesSchedule(Strict):
    """A pulse train (stimulation): ``baseline``, plus ``amplitude`` during the first ``width`` s of
    every ``period`` from ``start`` until ``stop``."""

    kind: Literal["pulses"]
    start: PriorField = Field(0.0, description="s: the first pulse's onset")
    stop: PriorField = Field(1.0e9, description="s: no pulse starts from here on (default: never)")
    period: PriorField = Field(description="s between onsets (> 0)")
    width: PriorField = Field(description="s each pulse lasts (> 0, at most the period)")
    amplitude: PriorField = Field(description="added during a pulse")
    baseline: PriorField = Field(0.0, description="the value between pulses")


Schedule = Annotated[ConstantSchedule | StepSchedule | RampSchedule | PulsesSchedule, Field(discriminator="kind")]
#: the numeric fields of each schedule kind, in parameter order
SCHEDULE_FIELDS: dict[str, tuple[str, ...]] = {
    "constant": ("value",), "step": ("at", "initial", "final"), "ramp": ("start", "stop", "initial", "final"),
    "pulses": ("start", "stop", "period", "width", "amplitude", "baseline"),
}


class MuscleGroup(Strict):
    """A muscle group with its relations to other groups (SCONE's MuscleGroup): a rule from a
    group population is expanded per group, its target roles resolving to groups."""

    muscles: list[Name] = Field(min_length=1, description="its muscles")
    antagonists: list[Name] = Field(default_factory=list, description="groups it opposes (role antagonist)")
    related: list[Name] = Field(default_factory=list, description="groups that act with it (role synergist)")


class Drive(Strict):
    """A descending or tonic input: a source with no neuron behind it whose value follows a
    schedule of time (the network's own clock, 0 at the start). Rules connect it as a source
    (``source: {drive: NAME}``); a scenario may replace its schedule by name (``inputs:``), so a
    run can change a drive without touching the network. Every number of the schedule is a
    parameter (group ``drive``, fixed unless given a prior), named by ``naming.drive``."""

    scope: Literal["body", "side"] = Field("body", description="body: one source for the whole body; side: one per "
                                           "side (each reaches its own side's targets)")
    schedule: Schedule = Field(description="the drive's time course: constant, step, ramp or pulses")
    label: str | None = Field(None, description="short label for drawings")
    description: str | None = None


class Naming(Strict):
    """Parameter-name templates. The defaults are SCONE's, so names match its .par files.

    Fields: ``{src} {dst} {muscle}`` (muscle names, with the side suffix when sides do not share
    parameters; a group's name, ``leg`` or ``body`` for a coarser population, whose segment is
    ``ALL``), ``{src_segment} {dst_segment} {segment}``, ``{src_pop} {dst_pop} {pop}``,
    ``{offset}``, ``{pattern}``, ``{side}``, ``{gate}`` (SCONE state mask, e.g. S00011),
    ``{signal}``, ``{gain}`` (P0, KP, KV; for reflexes also KL, L0, KF, F0, V0, C0), ``{reflex}``
    (SCONE's reflex name: the target muscle, or ``<target>-<source>`` for another source),
    ``{threshold}`` (a gait machine's threshold name), ``{drive}`` and ``{field}`` (a drive's name, with the
    side suffix for a per-side drive whose sides do not share, and its schedule's field).
    """

    weight: str = "{src}.{src_segment}.{src_pop}->{dst}.{dst_segment}.{dst_pop}.w"
    offset: str = "{muscle}.{segment}.{pop}.{offset}"
    pattern_weight: str = "{pattern}.ALL.{src_pop}->{muscle}.ALL.{pop}.w"
    omega: str = "phase_oscillator.omega"
    phase_offset: str = "phase_{side}.offset"
    balance: str = "{gate}.{muscle}-{signal}.{gain}"
    reflex: str = "{gate}.{reflex}.{gain}"
    gait: str = "{threshold}"
    drive: str = "{drive}.{field}"
    drive_weight: str = "{drive}->{dst}.{dst_segment}.{dst_pop}.w"
    frequency_drive: str = "{drive}->phase_oscillator.omega.w"
    commissural: str = "{src}.{src_segment}.{src_pop}->contra.{dst}.{dst_segment}.{dst_pop}.w"


class Defaults(Strict):
    """Values used where a population, muscle or rule does not give its own."""

    tau: float = Field(0.01, gt=0, description="neuron time constant in s")
    segment: Segment = Field("L5", description="spinal segment of every muscle")
    excite: PriorField = Field("0.5~0.1<0,2>", description="prior of excitatory weights")
    inhibit: PriorField | None = Field(
        None, description="prior of inhibitory weights (default: the mirror of excite)"
    )


class EdgeSpec(Strict):
    """One explicit connection between two neurons, by node name (``<muscle><suffix>.<pop>``)."""

    source: str = Field(description="source node, e.g. gastroc_r.SN_Ia")
    target: str = Field(description="target node, e.g. soleus_r.MN")
    action: Literal["excite", "inhibit", "signed"] = Field(description="as a rule's: excite, inhibit, or signed "
                                                           "(the weight's own sign; needs prior)")
    prior: PriorField | None = None
    parameter: str | None = Field(None, description="parameter name (default: naming.weight)")
    states: list[str] | None = Field(None, min_length=1, description="gating gait states")


class _Selecting(Strict):
    rules: Globs | None = Field(None, description="rule names or globs")
    edges: Globs | None = Field(None, description="edge names `<node>-><node>` or globs")
    parameters: Globs | None = Field(None, description="parameter names or globs")
    note: str | None = None

    def selector(self) -> tuple[str, list[str]]:
        for kind in ("rules", "edges", "parameters", "populations"):
            value = getattr(self, kind, None)
            if value is not None:
                return kind, value
        raise AssertionError("validated patch without selector")

    @model_validator(mode="after")
    def _one_selector(self) -> _Selecting:
        given = [k for k in ("rules", "edges", "parameters", "populations") if getattr(self, k, None)]
        if len(given) != 1:
            raise ValueError(
                f"a patch selects with exactly one of rules, edges, parameters"
                f"{', populations' if 'populations' in type(self).model_fields else ''}; "
                f"got {', '.join(given) or 'none'}"
            )
        return self


class SetPatch(_Selecting):
    """Set the prior, initial value or frozen flag of parameters, or the gain of connections."""

    op: Literal["set"]
    prior: PriorField | None = Field(None, description="new prior (rules, parameters)")
    value: float | None = Field(None, description="initial value (parameters)")
    fixed: bool | None = Field(None, description="freeze at the value (parameters)")
    gain: float | None = Field(None, ge=0, description="fixed multiplier (>= 0) of the weight (rules, edges)")

    @model_validator(mode="after")
    def _what(self) -> SetPatch:
        kind, _ = self.selector()
        allowed = {"rules": {"prior", "gain"}, "edges": {"gain"}, "parameters": {"prior", "value", "fixed"}}
        given = {k for k in ("prior", "value", "fixed", "gain") if getattr(self, k) is not None}
        if not given:
            raise ValueError(f"set on {kind} needs one of {', '.join(sorted(allowed[kind]))}")
        if given - allowed[kind]:
            raise ValueError(
                f"set on {kind} cannot change {', '.join(sorted(given - allowed[kind]))}; "
                f"it can change {', '.join(sorted(allowed[kind]))}"
            )
        return self


class ScalePatch(_Selecting):
    """Multiply the strength of the selected connections by a fixed factor (a pathology knob)."""

    op: Literal["scale"]
    factor: float = Field(ge=0, description="multiplier (>= 0) applied on top of the parameter; "
                          "the sign stays the action's")


class RemovePatch(_Selecting):
    """Remove rules, connections, parameters (with their connections) or whole populations."""

    op: Literal["remove"]
    populations: Globs | None = Field(None, description="population names or globs")


class AddPatch(Strict):
    """Add rules (expanded like the spec's own) or explicit connections."""

    op: Literal["add"]
    rules: dict[Name, Rule] | None = None
    edges: list[EdgeSpec] | None = None
    note: str | None = None

    @model_validator(mode="after")
    def _something(self) -> AddPatch:
        if not self.rules and not self.edges:
            raise ValueError("add needs rules or edges")
        return self


Patch = Annotated[SetPatch | ScalePatch | RemovePatch | AddPatch, Field(discriminator="op")]


class NetworkSpec(Strict):
    """A spinal network: populations, muscles, rules, CPG and balance, and overlay patches."""

    netspec: Literal[1] = Field(1, description="language version")
    kind: Literal["network"] = "network"
    name: Name
    description: str | None = None
    references: list[str] = Field(default_factory=list)
    extends: str | None = Field(
        None, description="base spec this one overlays (path relative to this file)"
    )
    defaults: Defaults = Field(default_factory=Defaults)
    sides: Sides
    populations: dict[PopulationName, Population] = Field(min_length=1)
    muscles: dict[Name, Muscle] = Field(min_length=1)
    rules: dict[Name, Rule] = Field(default_factory=dict)
    cpg: CPG | None = None
    balance: Balance | None = None
    gait: GaitMachine | None = Field(
        None, description="gait-state machine (default: machine load, the scenario's stance_threshold)")
    reflexes: dict[Name, Reflex] = Field(
        default_factory=dict, description="direct reflexes and feed-forward drives, in parameter order")
    drives: dict[Name, Drive] = Field(
        default_factory=dict, description="descending and tonic inputs: constants, schedules, scenario-set inputs")
    groups: dict[Name, list[Name] | MuscleGroup] = Field(
        default_factory=dict, description="muscle groups (a synergy, a joint's muscles) for populations of scope "
        "group: name -> its muscles, or a mapping with its muscles and its antagonist and related groups")
    naming: Naming = Field(default_factory=Naming)
    patches: list[Patch] = Field(default_factory=list, description="applied in order, base first")
