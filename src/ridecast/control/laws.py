"""Suspension control laws as parameter objects, and the actuator that realises them.

Every law acts through a model's actuators ``<corner>_actuator``: a force F [N] between the
body point above the wheel and the wheel, positive extending the suspension (so +F pushes the
body up and the wheel down). Velocities used by the laws (all [m/s], ISO 8855 z up):

- ``v_b`` body-point velocity above the wheel (absolute, as an accelerometer integrates it),
- ``v_w`` wheel velocity (absolute),
- ``v_r = v_b - v_w`` suspension travel rate (positive extending).

Active laws (ideal force actuators, fitted in parallel with the passive spring and damper,
which stay in the model):

- :class:`Passive`: F = 0.
- :class:`Skyhook`: F = -c_sky v_b (Karnopp, Crosby & Harwood 1974): a damper to the sky.
- :class:`Groundhook`: F = +c_ground v_w: a damper from the wheel to the ground (the force on
  the wheel is -F = -c_ground v_w); after Valasek, Novak, Sika & Vaculin 1997, whose
  ground-hook is a semi-active damper law.
- :class:`Hybrid`: F = alpha (-c_sky v_b) + (1 - alpha) (c_ground v_w), alpha in [0, 1];
  after Ahmadian & Pare 2000, whose hybrid is semi-active (a damper that realises each part
  only where it is dissipative): here both parts act as an active force, always.
- :class:`LQR`: full-state feedback of the whole vehicle (see :mod:`ridecast.control.lqr`).

Semi-active laws (a controllable damper: it cannot push, F = -c(t) v_r with
c(t) in [c_min, c_max]). The controllable damper **replaces** the corner's passive damper:
the model is built from a vehicle copy whose ``damping`` is 0 at the fitted corners (the
spring stays). This is what fitting a CDC damper means; keeping the passive damper too would
make c_min + c_passive the real minimum.

- :class:`OnOffSkyhook`: c = c_max where v_b v_r > 0 (the damper force -c v_r then has the
  sign of the skyhook force -c_sky v_b), else c_min: the two-state form of the semi-active
  skyhook damper of Karnopp, Crosby & Harwood 1974.
- :class:`ContinuousSkyhook`: c = clip(c_sky v_b / v_r, c_min, c_max) where v_b v_r > 0,
  else c_min: the closest dissipative force to the ideal skyhook force (clipped); Karnopp,
  Crosby & Harwood 1974's semi-active damper (-c_sky v_b where dissipative, else 0) within
  a real damper's range.

:class:`Actuator` holds the limits applied to whatever the law commands; see its docstring.

References
----------
Karnopp D., Crosby M. J., Harwood R. A. (1974), Vibration control using semi-active force
generators, Journal of Engineering for Industry 96(2), 619-626, doi:10.1115/1.3438373.

Valasek M., Novak M., Sika Z., Vaculin O. (1997), Extended ground-hook - new concept of
semi-active control of truck's suspension, Vehicle System Dynamics 27(5-6), 289-303,
doi:10.1080/00423119708969333.

Ahmadian M., Pare C. A. (2000), A quarter-car experimental analysis of alternative
semiactive control methods, Journal of Intelligent Material Systems and Structures 11(8),
604-612, doi:10.1106/MR3W-5D8W-0LPL-WGUQ.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from numbers import Real
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ridecast.errors import InputError


def _check(owner: str, name: str, value, minimum: float = 0.0, strict: bool = False) -> None:
    # numbers.Real: numpy's integers and floats too (np.int64(2500) was refused); not bool.
    ok = isinstance(value, Real) and not isinstance(value, bool) and math.isfinite(value)
    ok = ok and (value > minimum if strict else value >= minimum)
    if not ok:
        rule = f"> {minimum:g}" if strict else f">= {minimum:g}"
        raise InputError(f"{owner}: {name} = {value!r}: must be a finite number {rule}")


@dataclass(frozen=True)
class Actuator:
    """Limits of the device that realises a control law (one per corner, same values).

    Parameters
    ----------
    f_max : float or None
        Force saturation |F| <= f_max [N] (Wu 2020, Section 3: corner forces up to 2000 N).
        None: unlimited. For a semi-active damper this is a blow-off valve: the force keeps
        its (dissipative) sign and its magnitude is capped.
    f_min : float or None
        Minimum force magnitude [N] (Wu 2020's 200 N floor), read as a **dead band**: a
        command with |F| < f_min produces no force; commands at or above it are produced as
        given. An actuator (with its friction, valve hysteresis and force-control
        resolution) cannot produce reliably a force smaller than a threshold, and producing
        nothing is the safe failure. The other reading -- raising small commands to f_min in
        the commanded direction -- would turn every sign change of the command (every zero
        crossing of a velocity) into a +/- f_min relay: a force the law did not ask for,
        chattering at the sample rate and, for a damper, a force that cannot be dissipative
        when the travel rate is near zero. None or 0: no dead band.
    time_constant : float or None
        First-order lag tau [s] of the device: tau F' + F = F_command for an active actuator;
        for a semi-active damper the lag is on the damping coefficient (valve dynamics),
        tau c' + c = c_command, so its force -c v_r stays dissipative. None: instantaneous.
        The lag acts after the saturation and dead band (the command is limited, the device
        follows the limited command), so |F| <= f_max holds at every instant.
    """

    f_max: float | None = None
    f_min: float | None = None
    time_constant: float | None = None

    def __post_init__(self) -> None:
        if self.f_max is not None:
            _check("actuator", "f_max [N]", self.f_max, strict=True)
        if self.f_min is not None:
            _check("actuator", "f_min [N]", self.f_min)
            if self.f_max is not None and self.f_min >= self.f_max:
                raise InputError(
                    f"actuator: f_min = {self.f_min!r} N must be below f_max = {self.f_max!r} N"
                )
        if self.time_constant is not None:
            _check("actuator", "time_constant [s]", self.time_constant, strict=True)

    @property
    def is_ideal(self) -> bool:
        """True when there is no saturation, no dead band and no lag."""
        return self.f_max is None and not self.f_min and self.time_constant is None

    def describe(self, damper: bool = False) -> str:
        """The limits in words, e.g. ``actuator |F| <= 2000 N, dead band 200 N (smaller
        commands give 0)``; ``damper``: a semi-active damper's, whose f_max is a blow-off
        valve (``damper blow-off at 2000 N``)."""
        if self.is_ideal and damper:  # a damper has no dead band (f_min is refused for one)
            return "ideal damper (no blow-off or valve lag)"
        if self.is_ideal:
            return "ideal actuator (no force limit, dead band or lag)"
        parts = []
        if self.f_max is not None:
            limit = "blow-off at" if damper else "|F| <="
            parts.append(f"{limit} {self.f_max:g} N")
        if self.f_min:
            parts.append(f"dead band {self.f_min:g} N (smaller commands give 0)")
        if self.time_constant is not None:
            lag = "valve lag on the damping coefficient" if damper else "first-order lag"
            parts.append(f"{lag} tau = {self.time_constant:g} s")
        return ("damper " if damper else "actuator ") + ", ".join(parts)


def limit_force(
    force: NDArray[np.float64],
    f_max: NDArray[np.float64],
    f_min: NDArray[np.float64],
    dead_band: bool = True,
) -> NDArray[np.float64]:
    """Saturation |F| <= f_max then dead band |F| < f_min -> 0 (see :class:`Actuator`).

    ``f_max`` (inf for none) and ``f_min`` (0 for none) broadcast against ``force``. [N]
    ``dead_band=False`` skips the dead band (when every f_min is 0).
    """
    limited = np.minimum(np.maximum(force, -f_max), f_max)
    if not dead_band:
        return limited
    return np.where(np.abs(limited) < f_min, 0.0, limited)


class Law:
    """Base of the control laws; subclasses are frozen dataclasses."""

    #: The name used in controller specs (``parse_controller``).
    spec_name: ClassVar[str] = ""
    #: "active" (force command) or "semi_active" (damping coefficient command).
    kind: ClassVar[str] = "active"
    #: Local laws act on one corner's velocities; LQR is a whole-vehicle law.
    local: ClassVar[bool] = True
    #: Linear in the state (with an ideal actuator: simulated through the exact linear route).
    linear: ClassVar[bool] = True
    #: The law in the module docstring's symbols, for :meth:`describe`.
    formula: ClassVar[str] = ""

    actuator: Actuator

    def _check_actuator(self) -> None:
        # Anything else was taken and failed at run time with an AttributeError.
        if not isinstance(self.actuator, Actuator):
            raise InputError(
                f"{self.spec_name}: actuator = {self.actuator!r}: must be a "
                "ridecast.control.Actuator (f_max, f_min, time_constant)"
            )

    @property
    def is_linear(self) -> bool:
        """True when the closed loop is linear: a linear law and an ideal actuator."""
        return self.linear and self.actuator.is_ideal

    def with_actuator(self, **limits: float | None) -> Law:
        """A copy with some actuator limits changed (``f_max``, ``f_min``, ``time_constant``)."""
        known = [item.name for item in dataclasses.fields(self.actuator)]
        unknown = [name for name in limits if name not in known]
        if unknown:  # dataclasses.replace had raised a bare TypeError
            raise InputError(
                f"with_actuator: unknown limit(s) {', '.join(map(repr, unknown))}; "
                f"allowed: {', '.join(known)}"
            )
        return dataclasses.replace(self, actuator=dataclasses.replace(self.actuator, **limits))

    def describe(self) -> str:
        """The law for an engineer (the repr is for Python): name, formula with its sign
        convention (the module docstring's), parameters with their units, actuator limits,
        e.g. ``skyhook: F = -c_sky v_b (F > 0 extending the suspension, v_b the body's
        velocity above the wheel, z up), c_sky = 3000 N s/m; actuator |F| <= 2000 N, dead
        band 200 N (smaller commands give 0)``."""
        values = []
        for item in dataclasses.fields(self):
            if item.name != "actuator":
                value = getattr(self, item.name)
                unit = PARAMETER_UNITS.get(item.name, "")
                text = f"{value:g}" if isinstance(value, Real) else str(value)
                values.append(f"{item.name} = {text}{' ' + unit if unit else ''}")
        law = ", ".join([f"{self.spec_name}: {self.formula}", *values])
        return f"{law}; {self.actuator.describe(damper=self.kind == 'semi_active')}"


class LocalActiveLaw(Law):
    """An active law linear in the corner velocities: F = -(k_body v_b + k_wheel v_w)."""

    def velocity_gains(self) -> tuple[float, float]:
        """(k_body, k_wheel) [N s/m] of F = -(k_body v_b + k_wheel v_w)."""
        raise NotImplementedError

    def command(
        self, body_velocity: NDArray[np.float64], wheel_velocity: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """Commanded force [N] from the body-point and wheel velocities [m/s]."""
        k_body, k_wheel = self.velocity_gains()
        return -(k_body * body_velocity + k_wheel * wheel_velocity)


@dataclass(frozen=True)
class Passive(LocalActiveLaw):
    """No control force: the passive suspension alone."""

    actuator: Actuator = field(default_factory=Actuator)
    spec_name: ClassVar[str] = "passive"
    formula: ClassVar[str] = "F = 0 (no control force)"

    def __post_init__(self) -> None:
        self._check_actuator()

    def velocity_gains(self) -> tuple[float, float]:
        return 0.0, 0.0


@dataclass(frozen=True)
class Skyhook(LocalActiveLaw):
    """Ideal skyhook damper F = -c_sky v_b (Karnopp, Crosby & Harwood 1974).

    Parameters
    ----------
    c_sky : skyhook damping coefficient. [N s/m]
    actuator : limits.
    """

    c_sky: float = 2500.0
    actuator: Actuator = field(default_factory=Actuator)
    spec_name: ClassVar[str] = "skyhook"
    formula: ClassVar[str] = (
        "F = -c_sky v_b (F > 0 extending the suspension, v_b the body's velocity above the "
        "wheel, z up)"
    )

    def __post_init__(self) -> None:
        self._check_actuator()
        _check("skyhook", "c_sky [N s/m]", self.c_sky)

    def velocity_gains(self) -> tuple[float, float]:
        return float(self.c_sky), 0.0


@dataclass(frozen=True)
class Groundhook(LocalActiveLaw):
    """Ideal groundhook damper F = +c_ground v_w (force -c_ground v_w on the wheel).

    After Valasek, Novak, Sika & Vaculin 1997, whose ground-hook is a semi-active damper law;
    here an ideal active force (it can push: it may supply energy).

    Parameters
    ----------
    c_ground : groundhook damping coefficient. [N s/m]
    actuator : limits.
    """

    c_ground: float = 1500.0
    actuator: Actuator = field(default_factory=Actuator)
    spec_name: ClassVar[str] = "groundhook"
    formula: ClassVar[str] = (
        "F = c_ground v_w (F > 0 extending the suspension, v_w the wheel's velocity, z up)"
    )

    def __post_init__(self) -> None:
        self._check_actuator()
        _check("groundhook", "c_ground [N s/m]", self.c_ground)

    def velocity_gains(self) -> tuple[float, float]:
        return 0.0, -float(self.c_ground)


@dataclass(frozen=True)
class Hybrid(LocalActiveLaw):
    """Hybrid skyhook-groundhook F = alpha (-c_sky v_b) + (1 - alpha) c_ground v_w.

    After Ahmadian & Pare 2000, whose hybrid is semi-active: a damper that realises the
    skyhook and groundhook parts each only where it is dissipative. Here it is an active
    force, both parts always.

    Parameters
    ----------
    c_sky : skyhook coefficient. [N s/m]
    c_ground : groundhook coefficient. [N s/m]
    alpha : share of skyhook, 0 (pure groundhook) to 1 (pure skyhook). [-]
    actuator : limits.
    """

    c_sky: float = 2500.0
    c_ground: float = 1500.0
    alpha: float = 0.5
    actuator: Actuator = field(default_factory=Actuator)
    spec_name: ClassVar[str] = "hybrid"
    formula: ClassVar[str] = (
        "F = -alpha c_sky v_b + (1 - alpha) c_ground v_w (F > 0 extending the suspension; v_b, "
        "v_w the velocities of the body above the wheel and of the wheel, z up)"
    )

    def __post_init__(self) -> None:
        self._check_actuator()
        _check("hybrid", "c_sky [N s/m]", self.c_sky)
        _check("hybrid", "c_ground [N s/m]", self.c_ground)
        _check("hybrid", "alpha [-]", self.alpha)
        if self.alpha > 1:
            raise InputError(f"hybrid: alpha = {self.alpha!r}: must be in [0, 1]")

    def velocity_gains(self) -> tuple[float, float]:
        return float(self.alpha * self.c_sky), -float((1.0 - self.alpha) * self.c_ground)


class SemiActiveLaw(Law):
    """A controllable damper: F = -c v_r with c in [c_min, c_max] (replaces the passive one)."""

    kind: ClassVar[str] = "semi_active"
    linear: ClassVar[bool] = False
    c_min: float
    c_max: float

    def _check_range(self) -> None:
        if self.actuator.f_min:
            # A dead band would switch the damper off below f_min: at c_min = 300 N s/m and
            # f_min = 200 N, for every travel rate under 0.67 m/s, nearly all of a road's.
            raise InputError(
                f"{self.spec_name}: f_min = {self.actuator.f_min!r} N: a damper has no dead "
                "band (f_min is an active actuator's); its force is -c v_r down to zero"
            )
        _check(self.spec_name, "c_min [N s/m]", self.c_min)
        _check(self.spec_name, "c_max [N s/m]", self.c_max)
        if self.c_min > self.c_max:
            raise InputError(
                f"{self.spec_name}: c_min = {self.c_min!r} must not exceed c_max = {self.c_max!r}"
            )

    def coefficient(
        self, body_velocity: NDArray[np.float64], travel_rate: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """Commanded damping coefficient [N s/m], in [c_min, c_max]."""
        raise NotImplementedError


@dataclass(frozen=True)
class OnOffSkyhook(SemiActiveLaw):
    """On/off skyhook damper: c = c_max if v_b v_r > 0 else c_min (the two-state form of
    Karnopp, Crosby & Harwood 1974's semi-active skyhook damper).

    Parameters
    ----------
    c_min, c_max : the damper's soft and hard settings. [N s/m]
    actuator : limits (f_max acts as a blow-off valve).
    """

    c_min: float = 300.0
    c_max: float = 4000.0
    actuator: Actuator = field(default_factory=Actuator)
    spec_name: ClassVar[str] = "semi_skyhook"
    formula: ClassVar[str] = (
        "damper F = -c v_r, c = c_max where v_b v_r > 0, else c_min (v_b the body's velocity "
        "above the wheel, z up, v_r = v_b - v_w the travel rate, > 0 extending; replaces the "
        "passive damper)"
    )

    def __post_init__(self) -> None:
        self._check_actuator()
        self._check_range()

    def coefficient(
        self, body_velocity: NDArray[np.float64], travel_rate: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        return np.where(body_velocity * travel_rate > 0.0, self.c_max, self.c_min)


@dataclass(frozen=True)
class ContinuousSkyhook(SemiActiveLaw):
    """Continuous (clipped) skyhook damper.

    c = clip(c_sky v_b / v_r, c_min, c_max) where v_b v_r > 0, else c_min: where the skyhook
    force -c_sky v_b is dissipative the damper tracks it within its range (Karnopp, Crosby &
    Harwood 1974's semi-active damper, which gives -c_sky v_b there and 0 elsewhere, held
    in [c_min, c_max]).

    Parameters
    ----------
    c_sky : skyhook coefficient to track. [N s/m]
    c_min, c_max : the damper's range. [N s/m]
    actuator : limits.
    """

    c_sky: float = 2500.0
    c_min: float = 300.0
    c_max: float = 4000.0
    actuator: Actuator = field(default_factory=Actuator)
    spec_name: ClassVar[str] = "continuous_skyhook"
    formula: ClassVar[str] = (
        "damper F = -c v_r, c = clip(c_sky v_b / v_r, c_min, c_max) where v_b v_r > 0, else "
        "c_min (v_b the body's velocity above the wheel, z up, v_r = v_b - v_w the travel "
        "rate, > 0 extending; replaces the passive damper)"
    )

    def __post_init__(self) -> None:
        self._check_actuator()
        _check(self.spec_name, "c_sky [N s/m]", self.c_sky)
        self._check_range()

    def coefficient(
        self, body_velocity: NDArray[np.float64], travel_rate: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        same_sign = body_velocity * travel_rate > 0.0
        safe_rate = np.where(same_sign, travel_rate, 1.0)
        tracked = np.clip(self.c_sky * body_velocity / safe_rate, self.c_min, self.c_max)
        return np.where(same_sign, tracked, self.c_min)


@dataclass(frozen=True)
class LQR(Law):
    """Linear-quadratic full-state feedback of the whole vehicle (one law, all actuators).

    Minimises J = integral( rho_1 sum a_b^2 + rho_2 sum s^2 + rho_3 sum d_t^2 + r sum F^2 ) dt
    over the model's corners (a_b body-point acceleration above the wheel [m/s^2], s
    suspension travel [m], d_t tyre deflection [m], F actuator force [N]), with the road
    input set to zero: gains from :func:`ridecast.control.lqr.lqr_gain`.

    Parameters
    ----------
    comfort_weight : rho_1. [1/(m/s^2)^2] (J in arbitrary units, only ratios matter)
    travel_weight : rho_2. [1/m^2]
    tire_weight : rho_3. [1/m^2]
    force_weight : r. [1/N^2] The acceleration cost depends on the force directly, so the
        effective force penalty is R = rho_1 D^T D + r I (D: body-point accelerations per
        unit force, :func:`ridecast.control.lqr.lqr_cost`): rho_1 / m^2 + r on the quarter
        car of sprung mass m (wu2020 front, m = 341 kg, at the defaults: 8.6e-6 + 1e-6; an r
        below about 1e-7 moves the gains by under 1 %). On a full car a warp pattern of forces
        (+ - - + at FL, FR, RL, RR) accelerates no body point: along it r is the whole penalty.
    reference : ``"road"`` (default): displacements are fed back relative to their
        quasi-static position on the current road, q - K^-1 K_u u, which is a linear function
        of the spring deflections (travel, tyre and seat deflections), so the car follows long
        road waves; for the quarter car this is Hrovat's state (travel, tyre deflection,
        absolute velocities). ``"inertial"``: absolute displacements (the body is held to a
        fixed height: a "sky spring" whose travel grows on long waves). A run still starts
        at rest in the passive car's static equilibrium on the road at t = 0, so on a road
        that does not start at height 0 the inertial law first pulls the body towards 0 (a
        start-up transient).
    actuator : limits.
    """

    comfort_weight: float = 1.0
    travel_weight: float = 1.0e4
    tire_weight: float = 1.0e5
    force_weight: float = 1.0e-6
    reference: str = "road"
    actuator: Actuator = field(default_factory=Actuator)
    spec_name: ClassVar[str] = "lqr"
    formula: ClassVar[str] = (
        "full-state feedback of the whole car minimising the integral of comfort_weight a_b^2"
        " + travel_weight s^2 + tire_weight d_t^2 + force_weight F^2 over the corners (body "
        "acceleration above the wheel, travel, tyre deflection, force)"
    )
    local: ClassVar[bool] = False

    def __post_init__(self) -> None:
        self._check_actuator()
        for name in ("comfort_weight", "travel_weight", "tire_weight"):
            _check("lqr", name, getattr(self, name))
        _check("lqr", "force_weight", self.force_weight, strict=True)
        if self.reference not in ("road", "inertial"):
            raise InputError(f"lqr: reference = {self.reference!r}: must be 'road' or 'inertial'")


#: Units of the laws' parameters, as :meth:`Law.describe` writes them (the laws' docstrings).
PARAMETER_UNITS = {
    "c_sky": "N s/m",
    "c_ground": "N s/m",
    "c_min": "N s/m",
    "c_max": "N s/m",
    "comfort_weight": "s^4/m^2",
    "travel_weight": "1/m^2",
    "tire_weight": "1/m^2",
    "force_weight": "1/N^2",
}

#: Controller classes by spec name (``parse_controller``).
LAWS: dict[str, type[Law]] = {
    cls.spec_name: cls
    for cls in (Passive, Skyhook, Groundhook, Hybrid, OnOffSkyhook, ContinuousSkyhook, LQR)
}
ACTUATOR_PARAMETERS = ("f_max", "f_min", "time_constant")


def active_laws(controller: Any) -> Any:
    """``controller`` (a law, {corner: law} or None) without its passive parts: a
    :class:`Passive` law or a None entry is a passive corner; None if no law is left."""
    if isinstance(controller, dict):
        laws = {c: law for c, law in controller.items() if law is not None}
        return {c: law for c, law in laws.items() if not isinstance(law, Passive)} or None
    return None if isinstance(controller, Passive) else controller


def ideal_on_off(controller: Any) -> list[Law]:
    """The on/off dampers in ``controller`` (a law, {corner: law} or None) that switch
    without a valve lag (:class:`OnOffSkyhook`, c_min < c_max, no ``time_constant``), each
    once.

    Such a law slides on v_b = 0 where the spring force lies between the two damper forces
    (Filippov: the body point's velocity stays 0 there, its acceleration 0). The law is
    well-posed and the states converge with the step (first order: wu2020 full8, class C,
    20 m/s, dt = 5 ms, travel within 0.3 % from 20 to 40 RK4 steps per sample, the
    sample-interval mean of heave_acc 2.2, 1.0, 0.55 % as the step halves from 20 steps);
    what does not converge is the stepper's output at a sample, whose state chatters across
    v_b = 0 and so reads the damper at c_min or c_max instead of its sliding force: the
    waveforms of the body accelerations and of the damper force (heave_acc 13 % from 20 to
    40 steps and 12-15 % when one tyre's stiffness changes by 1e-5; RMS 1.3 % from 20 to
    160 steps), not those of travel, tyre force or seat acceleration (within 0.6 %). A
    valve lag removes the step dependence (0.8 % with time_constant = 5 ms, 0.2 % with 20
    ms; a CDC valve's response: 5-20 ms), but it is another damper, not a finer model of
    this one: with 5 ms heave_acc's RMS is 0.854 m/s^2 against the ideal law's 0.716 and the
    passive car's 0.809. See also :data:`ridecast.control.stepper.SWITCHING_STEP`.
    """
    laws = controller.values() if isinstance(controller, dict) else [controller]
    found: list[Law] = []
    for law in laws:
        if (
            isinstance(law, OnOffSkyhook)
            and law.c_min < law.c_max
            and law.actuator.time_constant is None
            and law not in found
        ):
            found.append(law)
    return found


def law_parameters(cls: type[Law]) -> list[str]:
    """Spec parameters of a law: its own fields, then the actuator limits."""
    own = [f.name for f in dataclasses.fields(cls) if f.name != "actuator"]
    return [*own, *ACTUATOR_PARAMETERS]


def parse_controller(spec: str) -> Law:
    """A control law from a spec ``name[:key=value,key=value...]``.

    Examples: ``passive``, ``skyhook:c_sky=2500,f_max=2000``,
    ``lqr:comfort_weight=1,travel_weight=1e4,f_max=2000``, ``semi_skyhook:c_min=300,c_max=4000``.
    Names: see :data:`LAWS`; parameters: the law's fields plus ``f_max``, ``f_min`` [N] and
    ``time_constant`` [s] of its :class:`Actuator`. Bad specs raise :class:`InputError`
    listing what is allowed.
    """
    if not isinstance(spec, str) or not spec.strip():
        raise InputError(f"controller {spec!r}: empty; names: {', '.join(LAWS)}")
    name, _, rest = spec.strip().partition(":")
    name = name.strip().lower().replace("-", "_")
    if name not in LAWS:
        raise InputError(f"controller {spec!r}: unknown name {name!r}; names: {', '.join(LAWS)}")
    cls = LAWS[name]
    allowed = law_parameters(cls)
    values: dict[str, float | str] = {}
    problems = []
    for item in filter(None, (part.strip() for part in rest.split(","))):
        key, sep, text = item.partition("=")
        key = key.strip()
        if key not in allowed:
            problems.append(
                f"controller {spec!r}: unknown parameter {key!r}; "
                f"{name} takes {', '.join(allowed)} (key=value)"
            )
            continue
        if not sep or not text.strip():
            problems.append(f"controller {spec!r}: parameter {key!r} has no value (key=value)")
            continue
        if key in values:
            problems.append(f"controller {spec!r}: parameter {key!r} given twice")
            continue
        if key == "reference":
            values[key] = text.strip()
            continue
        try:
            values[key] = float(text)
        except ValueError:
            problems.append(f"controller {spec!r}: {key} = {text!r} is not a number")
    if problems:
        raise InputError(problems)
    limits = {k: values.pop(k) for k in ACTUATOR_PARAMETERS if k in values}
    try:
        return cls(**values, actuator=Actuator(**limits))
    except InputError as error:
        raise InputError([f"controller {spec!r}:", *error.problems]) from None
