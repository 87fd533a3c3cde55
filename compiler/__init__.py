"""The compiler room: a validated spec becomes a circuit, then (later) compiled code.

- :mod:`compiler.expand`: rules over muscles and sides into a ``networkx.MultiDiGraph`` and a
  :class:`~compiler.params.ParameterTable`;
- :mod:`compiler.params`: the parameter table; :mod:`compiler.scone_par`: SCONE ``.par`` files
  and YAML parameter files;
- :mod:`compiler.draw`: drawings (SVG, PNG, DOT, GraphML, JSON).

``compiler`` never imports pybullet.
"""

from compiler.expand import Circuit, compile_spec, expand
from compiler.params import Parameter, ParameterTable

__all__ = ["Circuit", "Parameter", "ParameterTable", "compile_spec", "expand"]
