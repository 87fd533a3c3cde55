"""The YAML parameter file (``netspec params import``, ``optimize``'s ``best.yaml``): its model.

Read and written by :mod:`compiler.scone_par`; here so that the language's reference and schema
(:mod:`netspec.docgen`) can describe it.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field


class ParameterEntry(BaseModel):
    """One parameter: its value and, as SCONE writes them, the search distribution's mean and std."""

    model_config = ConfigDict(extra="forbid")
    value: float = Field(description="the value a run uses")
    mean: float | None = Field(None, description="the search distribution's mean (default: the value)")
    std: float | None = Field(None, ge=0, description="the search distribution's standard deviation (default 0)")
    group: Literal["reflex", "cpg", "balance", "gait", "scenario", "drive", ""] = Field(
        "", description="which part of the circuit it belongs to (written by netspec; scenario: an initial-state offset)")


class ParameterFileModel(BaseModel):
    """A netspec parameter file (YAML)."""

    model_config = ConfigDict(extra="forbid")
    netspec_parameters: Literal[1] = 1
    spec: str | None = Field(None, description="the spec these parameters were matched against")
    source: str | None = Field(None, description="where they came from (e.g. a SCONE .par file)")
    newline: Literal["lf", "crlf"] = Field("lf", description="line ending when exported to .par")
    parameters: dict[str, ParameterEntry] = Field(min_length=1, description="name -> entry, names as in a .par file")
