"""Linear multibody assembly: mass, damping and stiffness matrices from DOFs and elements.

Every linear vehicle model in ridecast comes out of this one assembler; no model
matrix is typed by hand. Coordinates are measured from static equilibrium, so gravity does not
appear in the equations of motion::

    M q'' + C q' + K q = K_u u + C_u u' + B_f f

with q the DOF displacements, u the road inputs (displacements), f actuator forces.

An element (spring k parallel to a damper c) has an elongation that is linear in the DOFs and
the inputs, ``e = g . q - h . u``. Its potential energy ``k e^2 / 2`` and dissipation
``c e'^2 / 2`` contribute ``k g g^T`` to K, ``c g g^T`` to C, ``k g h^T`` to K_u and
``c g h^T`` to C_u. An actuator acting along the same kind of elongation contributes ``g`` to
B_f (a positive force lengthens the element).

Rigid-body kinematics (small angles, ISO 8855 axes, CG origin): a body point at (x, y, z)
relative to the CG moves vertically by ``heave + y roll - x pitch`` and laterally by
``lateral + x yaw - z roll`` (roll about x, left side up positive; pitch about y, nose down
positive; yaw about z, nose left positive).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

Coefficients = Mapping[str, float]


def body_point_vertical(x: float, y: float) -> dict[str, float]:
    """Vertical displacement of the body point (x, y) [m] in body DOFs (heave, roll, pitch)."""
    return {"heave": 1.0, "roll": y, "pitch": -x}


def body_point_lateral(x: float, z: float) -> dict[str, float]:
    """Lateral displacement of the body point at x [m] forward, z [m] above the CG."""
    return {"lateral": 1.0, "yaw": x, "roll": -z}


def combine(*terms: tuple[float, Coefficients]) -> dict[str, float]:
    """Linear combination sum(weight * coefficients) of coefficient maps."""
    out: dict[str, float] = {}
    for weight, coefficients in terms:
        for name, value in coefficients.items():
            out[name] = out.get(name, 0.0) + weight * value
    return out


@dataclass(frozen=True)
class Element:
    """A linear spring-damper: force = stiffness * e + damping * e', e = g . q - h . u.

    Attributes
    ----------
    name : label, e.g. ``"front_left_suspension"``.
    stiffness : [N/m] (or N m/rad for a rotational element).
    damping : [N s/m].
    dof_map : g, the elongation per unit DOF displacement, (n_dofs,).
    input_map : h, the elongation per unit road input, (n_inputs,) (the negative sign is
        applied in the assembly: e = g . q - h . u).
    """

    name: str
    stiffness: float
    damping: float
    dof_map: np.ndarray
    input_map: np.ndarray


class Assembler:
    """Collects masses, elements and actuators over named DOFs and road inputs."""

    def __init__(self, dofs: list[str], inputs: list[str]):
        if len(set(dofs)) != len(dofs) or len(set(inputs)) != len(inputs):
            raise ValueError("DOF and input names must be unique")
        self.dofs = list(dofs)
        self.inputs = list(inputs)
        self._mass = np.zeros((len(dofs), len(dofs)))
        self.elements: list[Element] = []
        self.actuators: list[str] = []
        self._actuator_maps: list[np.ndarray] = []

    def dof_vector(self, coefficients: Coefficients) -> np.ndarray:
        """A DOF-space row vector from {dof name: coefficient}; unknown names are an error."""
        return _vector(self.dofs, coefficients, "DOF")

    def input_vector(self, coefficients: Coefficients) -> np.ndarray:
        """An input-space row vector from {input name: coefficient}."""
        return _vector(self.inputs, coefficients, "input")

    def add_mass(self, coefficients: Coefficients, mass: float) -> None:
        """A mass (or inertia) whose displacement (rotation) is ``g . q``: adds m g g^T to M."""
        g = self.dof_vector(coefficients)
        self._mass += mass * np.outer(g, g)

    def add_element(
        self,
        name: str,
        stiffness: float,
        damping: float,
        dofs: Coefficients,
        inputs: Coefficients | None = None,
    ) -> Element:
        """A spring-damper whose elongation is ``dofs . q - inputs . u``."""
        element = Element(
            name,
            float(stiffness),
            float(damping),
            self.dof_vector(dofs),
            self.input_vector(inputs or {}),
        )
        self.elements.append(element)
        return element

    def add_actuator(self, name: str, dofs: Coefficients) -> None:
        """A force actuator acting along the elongation ``dofs . q`` (positive lengthens)."""
        self.actuators.append(name)
        self._actuator_maps.append(self.dof_vector(dofs))

    def matrices(self) -> dict[str, np.ndarray]:
        """M, C, K (n x n), K_u, C_u (n x m) and B_f (n x p) of everything added."""
        n, m = len(self.dofs), len(self.inputs)
        stiffness = np.zeros((n, n))
        damping = np.zeros((n, n))
        input_stiffness = np.zeros((n, m))
        input_damping = np.zeros((n, m))
        for e in self.elements:
            stiffness += e.stiffness * np.outer(e.dof_map, e.dof_map)
            damping += e.damping * np.outer(e.dof_map, e.dof_map)
            input_stiffness += e.stiffness * np.outer(e.dof_map, e.input_map)
            input_damping += e.damping * np.outer(e.dof_map, e.input_map)
        actuator = np.column_stack(self._actuator_maps) if self._actuator_maps else np.zeros((n, 0))
        return {
            "mass": self._mass.copy(),
            "damping": damping,
            "stiffness": stiffness,
            "input_stiffness": input_stiffness,
            "input_damping": input_damping,
            "actuator": actuator,
        }


def _vector(names: list[str], coefficients: Coefficients, kind: str) -> np.ndarray:
    vector = np.zeros(len(names))
    for name, value in coefficients.items():
        try:
            vector[names.index(name)] += value
        except ValueError:
            raise ValueError(f"unknown {kind} {name!r} (known: {', '.join(names)})") from None
    return vector
