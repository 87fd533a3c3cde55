"""The compiler room: a validated spec becomes a circuit, then compiled code.

- :mod:`compiler.expand`: rules over muscles and sides into a ``networkx.MultiDiGraph`` and a
  :class:`~compiler.params.ParameterTable`;
- :mod:`compiler.params`: the parameter table; :mod:`compiler.scone_par`: SCONE ``.par`` files
  and YAML parameter files;
- :mod:`compiler.layout`: every vector's layout (one home); :mod:`compiler.lower`: the circuit to
  CasADi step functions; :mod:`compiler.batch`: folded and mapped forms; :mod:`compiler.build`:
  C code generation, gcc and the cache; :mod:`compiler.reference`: a numpy reference of the
  semantics;
- :mod:`compiler.plant`: the plant's expressions (geometry, muscles, contact, the plant step,
  gait machines, the network's signals from a plant state), shared by every plant backend;
- :mod:`compiler.draw`: drawings (SVG, PNG, DOT, GraphML, JSON).

``compiler`` imports ``netspec`` and never ``runtime`` or a physics engine (pybullet, opensim).
"""

from compiler.expand import Circuit, compile_spec, expand
from compiler.params import Parameter, ParameterTable

__all__ = ["Circuit", "Parameter", "ParameterTable", "compile_spec", "expand"]
