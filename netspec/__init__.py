"""netspec: a declarative language for spinal locomotor circuits.

The language room of the pipeline: pydantic models of every spec kind, YAML loading that keeps
the line and column of every node, ``extends:`` and overlay patches, the SCONE prior syntax,
diagnostics, and the ``netspec`` command line. Nothing here imports casadi or pybullet.
"""

from netspec.errors import Diagnostic, Location, SpecError

__all__ = [
    "Diagnostic",
    "LoadedSpec",
    "Location",
    "Prior",
    "SpecError",
    "load_spec",
    "parse_prior",
]

from netspec.loader import LoadedSpec, load_spec
from netspec.priors import Prior, parse_prior

__version__ = "0.1.0"
