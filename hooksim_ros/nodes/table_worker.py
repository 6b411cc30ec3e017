"""The capability advisor's table computation, as a process of its own (no ROS).

    python -m hooksim_ros.nodes.table_worker MODULE:FUNCTION VESSEL_FILE LIFT_FILE CONFIG_JSON OUT.json

Loads the vessel and the base lift (``''`` = the case study), applies the lift configuration
(``{"crane_tip_ship_m": [x, y, z], "rope_length_m": l, "load_mass_kg": m}``), calls
``FUNCTION(vessel, lift)``, which must return a ``CapabilityTable``, and writes it to OUT.json
(hooksim-capability/1).  Of the keyword arguments ``progress=callback(fraction)``, ``response=`` (the
vessel's ``LinearResponse``) and ``hull=`` (its ``Hull``, or None; both from
``hooksim_core.case_study.VesselData``: the case study's, or a vessel file's), FUNCTION gets those it takes.
Prints ``progress <fraction>`` lines while it runs, then ``done``, or ``error <message>`` (exit code 1).

A process, not a thread of the advisor: the analyses' compiled kernels hold Python's GIL for long stretches,
which would stall the advisor's executor (and its advice) for the whole computation.
"""

from __future__ import annotations

import importlib
import inspect
import json
import sys

from hooksim_core.model.description import LiftConfig


def compute(spec: str, vessel_file: str, lift_file: str, config: LiftConfig, out: str) -> None:
    from hooksim_core.analyses.capability_table import CapabilityTable
    from hooksim_core.case_study import load_descriptions
    from hooksim_core.errors import InputError
    from hooksim_core.io.capability_table import write_capability_table

    module_name, _, attr = spec.partition(":")
    function = getattr(importlib.import_module(module_name), attr)
    data, base = load_descriptions(vessel_file or None, lift_file or None)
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
    arguments: dict[str, object] = {}
    if "progress" in takes:
        arguments["progress"] = progress
    if "response" in takes:
        arguments["response"] = data.linear_response()
    if "hull" in takes:
        arguments["hull"] = data.hull()
    table = function(data.vessel, lift, **arguments)
    if not isinstance(table, CapabilityTable):
        raise InputError(f"{spec} returned {type(table).__name__}, not a CapabilityTable")
    write_capability_table(table, out)


def main(argv: list[str]) -> int:
    if len(argv) != 5:
        print("error usage: table_worker MODULE:FUNCTION VESSEL_FILE LIFT_FILE CONFIG_JSON OUT", flush=True)
        return 2
    spec, vessel_file, lift_file, config_json, out = argv
    try:
        compute(spec, vessel_file, lift_file, LiftConfig.from_dict(json.loads(config_json)), out)
    except Exception as exc:  # the advisor shows this in its advice reason
        print(f"error {type(exc).__name__}: {exc}".replace("\n", " "), flush=True)
        return 1
    print("done", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
