"""Plant backends: what integrates the skeleton and the muscles under the network's excitations.

Every backend implements :class:`~runtime.backends.base.PlantBackend` (``reset``, ``observe``,
``advance``, ``close``, and the arrays a run records); the closed loop never names one. They are
registered by name in :data:`PLANT_BACKENDS` with the class that builds them, so
``netspec simulate --backend NAME`` and a scenario's choice reach the same entry, and an unknown
name is a located error listing the registered ones.

- ``pybullet`` (default): the PyBullet skeleton, with network, muscles, geometry, contact and limits
  in one compiled step (the fused fast path: three PyBullet calls per control step);
- ``opensim``: the referee, OpenSim 4.6 in its own process stepping the paper's model, the network
  compiled here (:mod:`runtime.backends.opensim`);
- ``opensim3``: OpenSim 3.3 as SCONE runs it (the paper's own engine), a C++ worker built by
  ``scripts/opensim3/build.sh``, stepped as SCONE's fixed control step does;
- ``compiled``: the skeleton's equations of motion generated into the same C function as the
  network and the muscles, one call per control step (:mod:`runtime.backends.compiled`).
"""

from __future__ import annotations

from importlib import import_module

from netspec.errors import Location
from netspec.registry import Registry

#: name -> the backend class (``cls(assembly, cache)``)
PLANT_BACKENDS: Registry[type] = Registry("plant backend")
PLANT_BACKENDS.register("pybullet", "PyBullet integrates the skeleton; network, muscles, contact and limits in one "
                        "compiled step (the default)")
PLANT_BACKENDS.register("opensim", "OpenSim 4.6 integrates the paper's model in its own process (the referee: the "
                        "model's knee, muscles and contact, SemiExplicitEuler2 at 0.001); the network compiled here")
PLANT_BACKENDS.register("opensim3", "OpenSim 3.3 (SCONE's, the paper's engine) integrates the paper's model in its "
                        "own process, stepped as SCONE steps it; built by scripts/opensim3/build.sh")
PLANT_BACKENDS.register("compiled", "the whole closed loop, skeleton included (its Lagrangian, semi-implicit Euler at "
                        "the scenario's substeps), in one generated C function per control step: no physics engine")

#: the module that implements each backend (imported on first use)
_MODULES = {"pybullet": "runtime.backends.pybullet", "opensim": "runtime.backends.opensim",
            "compiled": "runtime.backends.compiled", "opensim3": "runtime.backends.opensim"}


def backend_class(name: str, where: Location | None = None, what: str = "plant backend") -> type:
    """The class registered under ``name``, importing the module that implements it (so that a
    backend's engine is imported only when it is used).

    Raises
    ------
    SpecError
        For an unregistered name, located at ``where``, listing the registered backends.
    """
    if name in PLANT_BACKENDS:
        import_module(_MODULES[name])
    return PLANT_BACKENDS.get(name, where, what)
