"""Benchmark of the seaway synthesis (issue 6): wall times and ratios measured in one run.

The work: 100 realisations x 10,000 s of every integrator input (INPUT_CHANNELS on the dt/2 grid) for a
short-crested JONSWAP sea in beam seas on the closed-form response of the case-study vessel, in the two
layouts the integrator reads:

- channel series (n_realisations, N_INPUTS, n_fft), one row per realisation, which ``integrate_rows``
  reads directly (the analyses: capability, DAF): blocks of 32 realisations into one reused buffer;
- chunks (2 m + 1, N_INPUTS, n_block) for ``integrate`` (time series, the streaming node), cut from the same
  FFT output by ``BatchSynthesis.iter_chunks``.

Reports the wall time of each (1 thread and all; best of --repeat runs after a first run that allocates
the buffers), that the threaded result is bit-identical to the serial one, the parts, and the ratio against
the integrator on the same work (statistics mode, as the capability search runs it).  On a shared machine
the numbers move with the load: look at the load average.

Run: .venv/bin/python benchmarks/bench_seaway.py [--realisations 100] [--duration 10000] [--no-integrator]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time

import numpy as np

from hooksim_core import case_study
from hooksim_core.model.dynamics import (
    DEFAULT_DT_S,
    N_INPUTS,
    BatchState,
    build_model,
    integrate,
    integrate_rows,
)
from hooksim_core.waves.linear_response import closed_form_response
from hooksim_core.waves.seaway import SeaState, TimeGrid
from hooksim_core.waves.synthesis import INPUT_SIGNALS, BatchSynthesis, fft_signals, inputs_from_signals


def synthesise(
    synthesis: BatchSynthesis, n: int, threads: int, chunk_s: float
) -> tuple[float, float, int, float]:
    """Wall time of iterating every chunk of n realisations; a checksum of all inputs; the chunk count; the
    process's CPU time (all threads)."""
    start, cpu = time.perf_counter(), time.process_time()
    checksum, count = 0.0, 0
    for chunk in synthesis.iter_chunks(range(n), chunk_s=chunk_s, threads=threads, elevation=False):
        checksum += float(chunk.inputs[0].sum())  # touch the chunk as a consumer would, cheaply
        count += 1
    return time.perf_counter() - start, checksum, count, time.process_time() - cpu


def synthesise_series(
    synthesis: BatchSynthesis, n: int, threads: int, buffer: np.ndarray
) -> tuple[float, float, float]:
    """Wall time of the channel series of n realisations, block by block into ``buffer``; a checksum; the
    process's CPU time."""
    start, cpu = time.perf_counter(), time.process_time()
    checksum = 0.0
    for b0 in range(0, n, len(buffer)):
        lanes = range(b0, min(b0 + len(buffer), n))
        series = synthesis.channel_series(lanes, threads, out=buffer[: len(lanes)])
        checksum += float(series[:, :, ::997].sum())  # touch the rows as a consumer would, cheaply
    return time.perf_counter() - start, checksum, time.process_time() - cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--realisations", type=int, default=100)
    parser.add_argument("--duration", type=float, default=10_000.0, help="simulated time per realisation [s]")
    parser.add_argument("--dt", type=float, default=DEFAULT_DT_S, help="integrator time step [s]")
    parser.add_argument("--chunk-s", type=float, default=30.0, help="chunk length [s]")
    parser.add_argument(
        "--repeat", type=int, default=3, help="timed runs per thread count (the best is shown)"
    )
    parser.add_argument("--no-integrator", action="store_true", help="skip the integrator comparison")
    args = parser.parse_args()

    vessel = case_study.vessel()
    response = closed_form_response(vessel)
    sea = SeaState(2.0, 9.0, math.radians(90.0), 10.0, gamma=3.3)
    grid = TimeGrid.for_duration(args.duration, args.dt)
    synthesis = BatchSynthesis(response, sea, vessel.length_pp_m, seed=1, grid=grid)
    cores = os.cpu_count() or 1
    n = args.realisations

    synthesise(synthesis, 2, cores, args.chunk_s)  # compile the kernels outside the timings
    buffer = np.empty((min(32, n), N_INPUTS, grid.n_fft))
    synthesise_series(synthesis, 2, cores, buffer[:2])
    first = synthesise_series(synthesis, n, cores, buffer)[0]  # includes the buffer's first page faults
    first_chunks = synthesise(synthesis, n, cores, args.chunk_s)[0]
    results = {
        "realisations": n,
        "duration_s": grid.duration_s,
        "dt_s": grid.dt_s,
        "samples_per_signal": grid.n_samples,
        "n_fft": grid.n_fft,
        "components_per_realisation": synthesis.band[1] - synthesis.band[0] + 1,
        "input_bytes_total": grid.n_samples * 18 * n * 8,
        "threads_available": cores,
        "block_buffer_bytes": min(32, n) * 18 * grid.n_fft * 8,
        "series_first_run_wall_s": first,
        "chunks_first_run_wall_s": first_chunks,
    }
    checksums = {}
    for threads in sorted({1, cores}):
        runs = [synthesise_series(synthesis, n, threads, buffer) for _ in range(args.repeat)]
        results[f"series_wall_s_{threads}_threads"] = min(run[0] for run in runs)
        results[f"series_cpu_s_{threads}_threads"] = min(run[2] for run in runs)
        checksums["series", threads] = runs[0][1]
        runs = [synthesise(synthesis, n, threads, args.chunk_s) for _ in range(args.repeat)]
        results[f"chunks_wall_s_{threads}_threads"] = min(run[0] for run in runs)
        results[f"chunks_cpu_s_{threads}_threads"] = min(run[3] for run in runs)
        checksums["chunks", threads], chunks = runs[0][1], runs[0][2]
    results["chunks"] = chunks
    results["threaded_equals_serial"] = all(
        checksums[layout, 1] == checksums[layout, cores] for layout in ("series", "chunks")
    )

    # the parts, for one block of 32 realisations (all threads)
    lanes = range(min(32, n))
    start = time.perf_counter()
    components = [synthesis.components(i) for i in lanes]
    results["part_components_s_per_realisation"] = (time.perf_counter() - start) / len(lanes)
    buffer = np.zeros((len(lanes), len(INPUT_SIGNALS), grid.n_fft))  # touched: no page faults in the timing
    start = time.perf_counter()
    fft_signals(response, components, vessel.length_pp_m, grid, INPUT_SIGNALS, threads=cores, out=buffer)
    results["part_coefficients_and_ffts_s_per_realisation"] = (time.perf_counter() - start) / len(lanes)
    steps = int(round(args.chunk_s / grid.dt_s))
    start = time.perf_counter()
    for s0 in range(0, grid.n_steps, steps):
        inputs_from_signals(buffer, vessel.length_pp_m, 2 * s0, 2 * min(s0 + steps, grid.n_steps) + 1, False)
    results["part_chunk_assembly_s_per_realisation"] = (time.perf_counter() - start) / len(lanes)

    if not args.no_integrator:
        model = build_model(vessel, case_study.lift())
        warm = next(synthesis.iter_chunks(range(2), chunk_s=args.chunk_s, elevation=False))
        integrate(
            model, warm.inputs, grid.dt_s, BatchState.start(np.zeros((2, 6))), record=False, accumulate=True
        )
        diverged = 0
        integrate_wall = 0.0
        start_all = time.perf_counter()
        for b0 in range(0, n, len(buffer)):  # the analyses' path: channel series, integrate_rows
            lanes = range(b0, min(b0 + len(buffer), n))
            series = synthesis.channel_series(lanes, cores, out=buffer[: len(lanes)])
            state = BatchState.start(np.zeros((len(lanes), 6)))
            t0 = time.perf_counter()
            rows = np.arange(len(lanes))
            integrate_rows(model, series, rows, 0, grid.n_steps, grid.dt_s, state, accumulate=True)
            integrate_wall += time.perf_counter() - t0
            diverged += len(state.divergence_messages())
        results["series_plus_integration_wall_s"] = time.perf_counter() - start_all
        results["integrator_wall_s"] = integrate_wall
        results["series_over_integrator"] = results[f"series_wall_s_{cores}_threads"] / integrate_wall
        results["chunks_over_integrator"] = results[f"chunks_wall_s_{cores}_threads"] / integrate_wall
        results["diverged"] = diverged
    results["load_average_1min"] = os.getloadavg()[0]
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
