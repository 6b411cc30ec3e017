"""The capability advisor's table computation, as a process of its own (no ROS).

    python -m hooksim_ros.nodes.table_worker MODULE:FUNCTION VESSEL_JSON CONFIG_JSON OUT.json

Loads the vessel and the base lift of the vessel parameters in VESSEL_JSON (the advisor's, docs/ros.md:
``{"vessel_file": "", "lift_file": "", "hydro_file": "", "response": "database", "lever": "waves", ...}``,
read by ``hooksim_core.case_study.load_from_parameters``), applies the lift configuration
(``{"crane_tip_ship_m": [x, y, z], "rope_length_m": l, "load_mass_kg": m}``), calls
``FUNCTION(model, response)`` (the coupled model of that lift and the vessel's linear response, both from
``hooksim_core.vessel_data.VesselData``, as every command builds them; ``progress=callback(fraction)`` too
if FUNCTION takes it), which must return a ``CapabilityTable``, adds the vessel's response and lever to its
provenance and writes it to OUT.json (hooksim-capability/1).
Prints ``progress <fraction>`` lines while it runs, then ``done``, or ``error <message>`` (exit code 1).

A process, not a thread of the advisor: the analyses' compiled kernels hold Python's GIL for long stretches,
which would stall the advisor's executor (and its advice) for the whole computation.
"""

from __future__ import annotations

import importlib
import inspect
import json
import sys
from collections.abc import Mapping
from typing import Any

from hooksim_core.model.description import LiftConfig


def compute(spec: str, vessel_choices: Mapping[str, Any], config: LiftConfig, out: str) -> None:
    from hooksim_core.analyses.capability_table import CapabilityTable
    from hooksim_core.case_study import load_from_parameters
    from hooksim_core.errors import InputError
    from hooksim_core.io.capability_table import write_capability_table

    module_name, _, attr = spec.partition(":")
    function = getattr(importlib.import_module(module_name), attr)
    data, base = load_from_parameters(vessel_choices)
    name = (
        f"{base.name} (tip {list(config.crane_tip_ship_m)} m, rope {config.rope_length_m} m, "
        f"load {config.load_mass_kg} kg)"
    )
    lift = config.applied_to(base, name)

    def progress(fraction: float) -> None:
        print(f"progress {min(max(float(fraction), 0.0), 1.0):.4f}", flush=True)

    try:
        takes = set(inspect.signature(function).parameters)
    except (TypeError, ValueError):
        takes = set()
    arguments: dict[str, object] = {"progress": progress} if "progress" in takes else {}
    table = function(data.model(lift), data.linear_response(), **arguments)
    if not isinstance(table, CapabilityTable):
        raise InputError(f"{spec} returned {type(table).__name__}, not a CapabilityTable")
    table.provenance.update(data.provenance())
    write_capability_table(table, out)


def main(argv: list[str]) -> int:
    if len(argv) != 4:
        print("error usage: table_worker MODULE:FUNCTION VESSEL_JSON CONFIG_JSON OUT", flush=True)
        return 2
    spec, vessel_json, config_json, out = argv
    try:
        compute(spec, json.loads(vessel_json), LiftConfig.from_dict(json.loads(config_json)), out)
    except Exception as exc:  # the advisor shows this in its advice reason
        print(f"error {type(exc).__name__}: {exc}".replace("\n", " "), flush=True)
        return 1
    print("done", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
