"""The live simulation behind the ROS simulator node: one realisation, advanced one output period at a time.

Data flow per chunk (one output period T_out): the streaming synthesis (``hooksim_core.waves.synthesis``)
evaluates the integrator inputs on the chunk's RK4 stage grid, the compiled integrator
(``hooksim_core.model.dynamics.integrate``) advances the state over n = ceil(T_out / dt_max) steps of
dt = T_out / n, and the outputs at the chunk's start are returned with the ship motion there.  Chunks chain
(the last input sample of one is the first of the next), so the result is that of one long run.

Changes while running, without a jump:

- Sea state or ship heading: a new realisation (independent: the next realisation index of the same seed)
  fades in over ``blend_time_s`` while the old ones fade out, with power-complementary weights
  (sin, cos of pi/2 tau): the sum of independent layers keeps its variance during the blend, and every
  input is continuous.  (The rates and accelerations are blended as they are; the product-rule terms of the
  weights' derivative, of relative order 1 / (omega T_blend), are left out.)  The mean heading turns
  smoothly over the same time.
- Lift (crane tip, rope length, load mass): the model is rebuilt and the state (roll, swing angles and
  their rates) carries on.

Frames: the core's earth frame E has x along the ship's mean heading; the world frame of ROS is ENU
(REP-103), E rotated by the mean yaw psi_0 about z.  Ship frame = base_link at the CG.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from hooksim_core.errors import InputError
from hooksim_core.model.description import GRAVITY_M_S2, Lift, Vessel
from hooksim_core.model.dynamics import (
    DEFAULT_DT_S,
    DEFAULT_SWING_LIMIT_RAD,
    I_DDHEAVE,
    I_DDSURGE,
    I_DDSWAY,
    I_DHEAVE,
    I_DPITCH,
    I_DSURGE,
    I_DSWAY,
    I_DYAW,
    I_HEAVE,
    I_PITCH,
    I_SURGE,
    I_SWAY,
    I_YAW,
    N_INPUTS,
    O_DPHI,
    O_LOAD_EARTH,
    O_LOAD_V_EARTH,
    O_PHI,
    STATUS_OK,
    BatchState,
    CoupledModel,
    build_model,
    integrate,
)
from hooksim_core.model.linear import static_equilibrium
from hooksim_core.waves.headings import wrap_pi
from hooksim_core.waves.linear_response import LinearResponse
from hooksim_core.waves.sea_state import EarthSeaState

if TYPE_CHECKING:  # imported when the first realisation is made
    from hooksim_core.waves.synthesis import StreamingSynthesis


@dataclass
class _Layer:
    """One realisation in the blend: weight = base * (sin or cos of pi/2 tau), tau = (t - t0) / T."""

    synthesis: StreamingSynthesis | None  # None for calm water
    base: float
    kind: str  # "in", "out" or "steady"
    t0: float

    def weight(self, t: npt.NDArray[np.float64], blend_s: float) -> npt.NDArray[np.float64]:
        if self.kind == "steady":
            return np.full_like(t, self.base)
        tau = np.clip((t - self.t0) / blend_s, 0.0, 1.0) if blend_s > 0 else np.ones_like(t)
        shape = np.sin(0.5 * np.pi * tau) if self.kind == "in" else np.cos(0.5 * np.pi * tau)
        return self.base * shape


@dataclass
class Sample:
    """The simulation at one output time.

    Attributes
    ----------
    time_s : float
        Simulation time [s] from the start.
    outputs : np.ndarray, shape (N_OUTPUTS,)
        ``dynamics.OUTPUT_CHANNELS`` (core earth frame E and ship frame).
    inputs : np.ndarray, shape (N_INPUTS,)
        The ship's linear motions (``dynamics.INPUT_CHANNELS``) at that time.
    ship_yaw_rad : float
        Mean heading psi_0 (ENU) [rad] at that time; ``yaw_rate_rad_s`` its rate while turning [rad/s].
    diverged : str
        "" or why the integration diverged in the chunk that followed (the state was then re-initialised).
    """

    time_s: float
    outputs: npt.NDArray[np.float64]
    inputs: npt.NDArray[np.float64]
    ship_yaw_rad: float
    yaw_rate_rad_s: float
    diverged: str = ""


@dataclass
class LiveSimulation:
    """One realisation of the coupled roll-load model, advanced one output period per :meth:`step`.

    Parameters
    ----------
    vessel, lift : the descriptions
    sea : EarthSeaState
    ship_yaw_rad : float
        Mean heading (ENU) [rad].
    response : LinearResponse
        The ship's linear response (``hooksim_core.case_study.VesselData.linear_response``, as the analyses
        use).
    seed : int
        Seaway seed; layer k of the blend uses realisation k of this seed.
    output_period_s : float
        Chunk length = time between samples [s].
    blend_time_s : float
        Fade time of a sea-state or heading change [s], >= 0.
    dt_max_s : float
        Largest integration step [s].
    n_components : int, optional
        Wave components per realisation (default: the seaway's streaming default).
    swing_limit_rad : float
        Load swing |alpha|, |beta| beyond which the integration counts as diverged [rad].
    lookahead : int
        Chunks whose inputs are synthesised together (1 in real time; more when running faster).
    model_kwargs : mapping
        More arguments of ``dynamics.build_model``: the righting-lever table in the equivalent wave
        (``hydrostatics.LeverTable.model_kwargs()``, as ``analysis.analysis_model`` uses); empty = the
        calm-water GZ curve.
    """

    vessel: Vessel
    lift: Lift
    sea: EarthSeaState
    ship_yaw_rad: float
    response: LinearResponse
    seed: int = 0
    output_period_s: float = 0.05
    blend_time_s: float = 60.0
    dt_max_s: float = DEFAULT_DT_S
    n_components: int | None = None
    swing_limit_rad: float = DEFAULT_SWING_LIMIT_RAD
    lookahead: int = 1
    model_kwargs: Mapping[str, Any] = field(default_factory=dict)
    time_s: float = 0.0
    divergences: int = 0
    model: CoupledModel = field(init=False)
    state: BatchState = field(init=False)
    layers: list[_Layer] = field(init=False, default_factory=list)
    _next_realisation: int = field(init=False, default=0)
    _yaw_from: float = field(init=False, default=0.0)
    _yaw_t0: float = field(init=False, default=-math.inf)
    _steps: int = field(init=False, default=0)  # time_s = _steps * output_period_s (no drift)
    _buffer: npt.NDArray[np.float64] | None = field(init=False, default=None, repr=False)
    _buffer_first: int = field(init=False, default=0)
    _buffer_chunks: int = field(init=False, default=0)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.output_period_s) and self.output_period_s > 0):
            raise InputError(f"output period must be > 0 s, got {self.output_period_s!r}")
        if not (math.isfinite(self.blend_time_s) and self.blend_time_s >= 0):
            raise InputError(f"blend time must be >= 0 s, got {self.blend_time_s!r}")
        self.n_steps = max(1, math.ceil(self.output_period_s / self.dt_max_s - 1e-9))
        self.dt_s = self.output_period_s / self.n_steps
        self.model = self._build(self.lift)
        self._reset_state()
        self._yaw_from = self.ship_yaw_rad
        self.layers = [_Layer(self._synthesis(self.sea, self.ship_yaw_rad), 1.0, "steady", 0.0)]

    # ------------------------------------------------------------------------------------------ set-up

    def _build(self, lift: Lift) -> CoupledModel:
        return build_model(self.vessel, lift, swing_limit_rad=self.swing_limit_rad, **self.model_kwargs)

    def _synthesis(self, sea: EarthSeaState, yaw: float) -> StreamingSynthesis | None:
        sea_state = sea.ship_frame(yaw)
        realisation = self._next_realisation
        self._next_realisation += 1
        if sea_state is None:
            return None
        from hooksim_core.waves.seaway import DEFAULT_STREAMING_COMPONENTS
        from hooksim_core.waves.synthesis import StreamingSynthesis

        n_components = DEFAULT_STREAMING_COMPONENTS if self.n_components is None else int(self.n_components)
        return StreamingSynthesis.from_sea_state(
            self.response, sea_state, self.vessel.length_pp_m, int(self.seed), [realisation], n_components
        )

    def _reset_state(self) -> None:
        """Start (again) from the static equilibrium of the current model (computed once per model)."""
        if getattr(self, "_equilibrium_of", None) is not self.model:
            self._equilibrium = np.zeros(6)
            self._equilibrium[:3] = static_equilibrium(self.model)
            self._equilibrium_of = self.model
        self.state = BatchState.start(self._equilibrium[None, :], self.time_s)

    def set_sea(self, sea: EarthSeaState, ship_yaw_rad: float | None = None) -> None:
        """Blend to a new sea state and/or heading from now on; InputError (and no change) when invalid."""
        yaw = self.ship_yaw_rad if ship_yaw_rad is None else float(ship_yaw_rad)
        synthesis = self._synthesis(sea, yaw)  # validates first
        t = self.time_s
        for layer in self.layers:
            layer.base = float(layer.weight(np.array([t]), self.blend_time_s)[0])
            layer.kind, layer.t0 = "out", t
        self.layers = [layer for layer in self.layers if layer.base > 0.0]
        self.layers.append(_Layer(synthesis, 1.0, "in", t))
        self._buffer = None
        if yaw != self.ship_yaw_rad:
            self._yaw_from = self.yaw_at(t)[0]
            self._yaw_t0 = t
            self.ship_yaw_rad = yaw
        self.sea = sea

    def set_lift(self, lift: Lift) -> None:
        """Use another lift from now on; the state carries on."""
        self.model = self._build(lift)
        self.lift = lift

    @property
    def blending(self) -> bool:
        return len(self.layers) > 1 or self.layers[0].kind != "steady"

    def yaw_at(self, t: float) -> tuple[float, float]:
        """Mean heading [rad] and its rate [rad/s] at time t (a smooth turn over the blend time)."""
        delta = wrap_pi(self.ship_yaw_rad - self._yaw_from)
        if delta == 0.0 or self.blend_time_s <= 0 or t >= self._yaw_t0 + self.blend_time_s:
            return self.ship_yaw_rad, 0.0
        tau = max((t - self._yaw_t0) / self.blend_time_s, 0.0)
        shape = 0.5 - 0.5 * math.cos(math.pi * tau)
        rate = 0.5 * math.pi * math.sin(math.pi * tau) / self.blend_time_s
        return wrap_pi(self._yaw_from + delta * shape), delta * rate

    # ----------------------------------------------------------------------------------------- stepping

    def inputs_at(self, times_s: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Integrator inputs at ``times_s``, shape (n, N_INPUTS, 1), from the blended layers."""
        from hooksim_core.waves.synthesis import N_SIGNALS, inputs_from_signals

        times = np.asarray(times_s, dtype=np.float64)
        signals = np.zeros((1, N_SIGNALS, len(times)))
        for layer in self.layers:
            if layer.synthesis is None:
                continue
            w = layer.weight(times, self.blend_time_s)
            if not np.any(w):
                continue
            # (n_t, N_SIGNALS, 1) -> (1, N_SIGNALS, n_t)
            signals += layer.synthesis.signals(times).transpose(2, 1, 0) * w[None, None, :]
        inputs, _ = inputs_from_signals(signals, self.vessel.length_pp_m, elevation=False, threads=1)
        return inputs

    def _chunk_inputs(self) -> npt.NDArray[np.float64]:
        """The inputs of the chunk starting at ``self.time_s``, shape (2 n_steps + 1, N_INPUTS, 1).

        Synthesised ``lookahead`` chunks at a time (one call per layer for all their stage times, which
        saves the per-call cost at high time scales); the buffer is dropped when the sea state changes.
        The integration itself stays one chunk per output period.
        """
        per = 2 * self.n_steps
        k = self._steps - self._buffer_first
        if self._buffer is None or not 0 <= k < self._buffer_chunks:
            count = max(int(self.lookahead), 1)
            times = (self._steps * self.output_period_s) + np.arange(per * count + 1) * (0.5 * self.dt_s)
            self._buffer = self.inputs_at(times)
            self._buffer_first, self._buffer_chunks, k = self._steps, count, 0
        return self._buffer[per * k : per * (k + 1) + 1]

    def step(self) -> Sample:
        """Advance one output period; returns the sample at the period's start."""
        t0 = self.time_s
        inputs = self._chunk_inputs()
        outputs = integrate(
            self.model, inputs, self.dt_s, self.state, record=True, output_every=self.n_steps, threads=1
        )
        assert outputs is not None  # record=True
        yaw, rate = self.yaw_at(t0)
        sample = Sample(t0, outputs[0, 0].copy(), inputs[0, :, 0].copy(), yaw, rate)
        self._steps += 1
        self.time_s = self._steps * self.output_period_s
        if self.state.status[0] != STATUS_OK or not np.isfinite(sample.outputs).all():
            sample.diverged = "; ".join(self.state.divergence_messages() or ["non-finite outputs"])
            self.divergences += 1
            sample.outputs = np.nan_to_num(sample.outputs)  # never publish NaN; ``diverged`` says why
            self._reset_state()  # static equilibrium at the current time
        # Drop layers that have faded out; a faded-in layer becomes steady.
        for layer in self.layers:
            if layer.kind == "in" and self.time_s >= layer.t0 + self.blend_time_s - 1e-9:
                layer.kind, layer.base = "steady", 1.0
        self.layers = [
            layer
            for layer in self.layers
            if not (layer.kind == "out" and self.time_s >= layer.t0 + self.blend_time_s - 1e-9)
        ]
        return sample


# ------------------------------------------------------------------------------- frames for ROS messages


def rz(psi: float) -> npt.NDArray[np.float64]:
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def attitude_matrix(phi: float, theta: float, psi: float) -> npt.NDArray[np.float64]:
    """R = Rz(psi) Ry(theta) Rx(phi): base_link axes in the world frame (docs/conventions.md)."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cf, -sf], [0.0, sf, cf]])
    ry = np.array([[ct, 0.0, st], [0.0, 1.0, 0.0], [-st, 0.0, ct]])
    return rz(psi) @ ry @ rx


def quaternion_zyx(phi: float, theta: float, psi: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of Rz(psi) Ry(theta) Rx(phi)."""
    cr, sr = math.cos(phi / 2), math.sin(phi / 2)
    cp, sp = math.cos(theta / 2), math.sin(theta / 2)
    cy, sy = math.cos(psi / 2), math.sin(psi / 2)
    return (
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    )


@dataclass(frozen=True)
class ShipKinematics:
    """The ship's motion at its CG for the ROS messages (REP-103); tuples of floats.

    position_world_m, velocity_world_m_s: world frame; orientation_xyzw: world -> base_link;
    velocity_body_m_s, angular_velocity_body_rad_s: base_link axes; specific_force_body_m_s2: what an
    accelerometer at the CG measures (a - g: +g on z at rest, REP-145); roll, pitch, yaw [rad] (yaw = mean
    heading + yaw motion, in [-pi, pi)).
    """

    position_world_m: tuple[float, float, float]
    orientation_xyzw: tuple[float, float, float, float]
    velocity_world_m_s: tuple[float, float, float]
    velocity_body_m_s: tuple[float, float, float]
    angular_velocity_body_rad_s: tuple[float, float, float]
    specific_force_body_m_s2: tuple[float, float, float]
    roll_rad: float
    pitch_rad: float
    yaw_rad: float


def _turn(c: float, s: float, x: float, y: float, z: float) -> tuple[float, float, float]:
    """Rz (cos c, sin s) applied to (x, y, z)."""
    return c * x - s * y, s * x + c * y, z


def _to_body(r: tuple[tuple[float, ...], ...], v: tuple[float, float, float]) -> tuple[float, float, float]:
    """R^T v for R given by rows."""
    x, y, z = v
    return (
        r[0][0] * x + r[1][0] * y + r[2][0] * z,
        r[0][1] * x + r[1][1] * y + r[2][1] * z,
        r[0][2] * x + r[1][2] * y + r[2][2] * z,
    )


def ship_kinematics(sample: Sample) -> ShipKinematics:
    """The ship's pose, velocities and specific force at one sample (scalar arithmetic: this runs for every
    published sample)."""
    u, o = sample.inputs.tolist(), sample.outputs
    c0, s0 = math.cos(sample.ship_yaw_rad), math.sin(sample.ship_yaw_rad)
    phi, theta = float(o[O_PHI]), u[I_PITCH]
    psi = sample.ship_yaw_rad + u[I_YAW]
    dphi, dtheta = float(o[O_DPHI]), u[I_DPITCH]
    dpsi = u[I_DYAW] + sample.yaw_rate_rad_s
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    # R = Rz(psi) Ry(theta) Rx(phi), rows; R^T v = body components.
    r = (
        (cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf),
        (sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf),
        (-st, ct * sf, ct * cf),
    )
    position = _turn(c0, s0, u[I_SURGE], u[I_SWAY], u[I_HEAVE])
    velocity = _turn(c0, s0, u[I_DSURGE], u[I_DSWAY], u[I_DHEAVE])
    ax, ay, az = _turn(c0, s0, u[I_DDSURGE], u[I_DDSWAY], u[I_DDHEAVE])
    omega = (dphi - dpsi * st, dtheta * cf + dpsi * ct * sf, -dtheta * sf + dpsi * ct * cf)
    return ShipKinematics(
        position_world_m=position,
        orientation_xyzw=quaternion_zyx(phi, theta, psi),
        velocity_world_m_s=velocity,
        velocity_body_m_s=_to_body(r, velocity),
        angular_velocity_body_rad_s=omega,
        specific_force_body_m_s2=_to_body(r, (ax, ay, az + GRAVITY_M_S2)),
        roll_rad=phi,
        pitch_rad=theta,
        yaw_rad=wrap_pi(psi),
    )


def load_world(sample: Sample) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Load position [m] and velocity [m/s] in the world frame (ENU)."""
    to_world = rz(sample.ship_yaw_rad)
    o = sample.outputs
    return to_world @ o[O_LOAD_EARTH : O_LOAD_EARTH + 3], to_world @ o[O_LOAD_V_EARTH : O_LOAD_V_EARTH + 3]


__all__ = [
    "N_INPUTS",
    "LiveSimulation",
    "Sample",
    "ShipKinematics",
    "load_world",
    "ship_kinematics",
]
