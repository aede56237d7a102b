"""Active and semi-active suspensions: control laws, LQR, actuator limits, simulation.

Modules by concept:

- :mod:`~ridecast.control.laws`: the laws as parameter objects (:class:`Passive`,
  :class:`Skyhook`, :class:`Groundhook`, :class:`Hybrid`, :class:`OnOffSkyhook`,
  :class:`ContinuousSkyhook`, :class:`LQR`), the :class:`Actuator` limits and
  :func:`parse_controller` for ``name:key=value,...`` specs;
- :mod:`~ridecast.control.plant`: the open-loop plant with actuator inputs;
- :mod:`~ridecast.control.lqr`: LQR cost and gains (continuous algebraic Riccati equation);
- :mod:`~ridecast.control.feedback`: laws on a model's actuators, batched force evaluation;
- :mod:`~ridecast.control.stepper`: RK4 integration of nonlinear closed loops;
- :mod:`~ridecast.control.simulation`: :func:`simulate_controlled` (linear or stepper route);
- :mod:`~ridecast.control.summary`: actuator force, power and energy figures.

Sign convention: an actuator force F [N] acts between the body point above the wheel and the
wheel, positive extending the suspension; power F v_r [W] (v_r the travel rate) is positive
when the actuator does work on the vehicle.
"""

from __future__ import annotations

from ridecast.control.feedback import Feedback, assign_laws, feedback
from ridecast.control.laws import (
    LAWS,
    LQR,
    Actuator,
    ContinuousSkyhook,
    Groundhook,
    Hybrid,
    Law,
    OnOffSkyhook,
    Passive,
    Skyhook,
    active_laws,
    ideal_on_off,
    limit_force,
    parse_controller,
)
from ridecast.control.lqr import LQRDesign, lqr_cost, lqr_gain
from ridecast.control.plant import Plant, plant
from ridecast.control.simulation import (
    ClosedLoop,
    ControlledRun,
    closed_loop,
    prepare_model,
    run_controlled,
    simulate_controlled,
)
from ridecast.control.summary import (
    COMPARISON_ROWS,
    actuator_energy,
    actuator_report,
    actuator_summary,
    compare_controllers,
    comparison_metrics,
)

__all__ = [
    "COMPARISON_ROWS",
    "LAWS",
    "LQR",
    "Actuator",
    "ClosedLoop",
    "ContinuousSkyhook",
    "ControlledRun",
    "Feedback",
    "Groundhook",
    "Hybrid",
    "LQRDesign",
    "Law",
    "OnOffSkyhook",
    "Passive",
    "Plant",
    "Skyhook",
    "active_laws",
    "actuator_energy",
    "actuator_report",
    "actuator_summary",
    "assign_laws",
    "closed_loop",
    "compare_controllers",
    "comparison_metrics",
    "feedback",
    "ideal_on_off",
    "limit_force",
    "lqr_cost",
    "lqr_gain",
    "parse_controller",
    "plant",
    "prepare_model",
    "run_controlled",
    "simulate_controlled",
]
