"""The interface between the closed loop and a plant backend.

A control step, as the loop drives it (:class:`runtime.closed_loop.ClosedLoop`):

1. the loop sets :attr:`PlantBackend.perturbation` (N, ground x and y, one row per
   :attr:`runtime.assembly.Assembly.pushes` entry: a body and the point pushed) and
   :attr:`PlantBackend.noise` (proportional noise per sensor channel);
2. :meth:`PlantBackend.observe`: the network reads the plant at the current state and gives its
   excitations; afterwards :attr:`PlantBackend.view` holds the state at the start of the step
   (``q``, ``qdot``, muscle activations and fiber lengths, neuron outputs) and the step's outputs
   (excitations, probes, ground forces, centre of mass, the gait state found);
3. the loop records :attr:`view` (:class:`runtime.recorder.Recorder`) and checks for a fall;
4. :meth:`PlantBackend.advance`: the network's and the muscles' updates are taken and the plant is
   integrated over one control step under the excitations.

:meth:`PlantBackend.reset` starts a run as SCONE does (see :func:`runtime.assembly` and the
method's docstring). A backend may fuse the network into its own compiled step (PyBullet does);
the loop cannot tell.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

from runtime.assembly import Assembly


@dataclass(frozen=True)
class View:
    """Arrays a run records, updated in place by :meth:`PlantBackend.observe` (never replaced, so
    a recorder can hold them). Muscle arrays are in the plant's order, ``excitation`` in the
    network's (side, then muscle)."""

    q: np.ndarray
    qdot: np.ndarray
    grf: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    excitation: np.ndarray
    probes: np.ndarray
    activation: np.ndarray
    fiber_length: np.ndarray
    neurons: np.ndarray
    stance: np.ndarray  # per side, the gait state found this step (the machine's code)


class PlantBackend(ABC):
    """A scenario's plant and network, stepped one control step at a time."""

    name: ClassVar[str]

    def __init__(self, assembly: Assembly, cache: Path | None = None) -> None:
        self.assembly = assembly
        lay = assembly.layout
        self.perturbation = np.zeros((max(1, len(assembly.pushes)), 2))  # one unused row without pushes
        self.noise = np.zeros(len(lay.sensors))
        self.build_seconds = 0.0
        self.build_backend = ""

    view: View
    #: the arrays bound to the compiled step (kept alive for its buffers); ``a["x"]`` is the
    #: network's state (neurons, phases, delay lines)
    a: dict[str, np.ndarray]

    @abstractmethod
    def reset(self, p: np.ndarray, q0: np.ndarray, u0: np.ndarray) -> float:
        """Start a run with the network's parameter vector ``p`` from coordinates ``q0`` and speeds
        ``u0`` as SCONE does: muscles at the scenario's initial activation with their fibers
        equilibrated, the network's delay lines filled with the sensors there, each activation set
        to the network's first output and the fibers equilibrated again, the gait state found.
        Returns the initial height of the centre of mass (m)."""

    @abstractmethod
    def observe(self) -> None:
        """The network's response to the current plant state (fills :attr:`view`)."""

    @abstractmethod
    def finite(self) -> bool:
        """Whether the pending update (plant forces, muscle and network states) is finite."""

    @abstractmethod
    def advance(self) -> None:
        """Take the network's and muscles' updates; integrate the plant over one control step."""

    def network_finite(self) -> bool:
        """Whether the network's current state (neurons, phases, delay lines) is finite."""
        return bool(np.isfinite(self.a["x"].sum()))

    @abstractmethod
    def close(self) -> None:
        """Release the backend's resources (idempotent)."""

    def facts(self) -> dict[str, object]:
        """What the backend measured of its own run, for ``summary.json`` (``backend_facts``)."""
        return {}
