"""Modal analysis of linear ride models: natural frequencies, damping ratios, mode shapes.

Damped modes come from the eigenvalues of the state matrix A (``model.state_space()``): each
complex pair lambda = -zeta w_n +/- j w_n sqrt(1 - zeta^2) gives the natural frequency
w_n = |lambda|, the damping ratio zeta = -Re(lambda) / |lambda| and the damped frequency
w_d = |Im(lambda)| (as MATLAB's ``damp`` and python-control's ``damp`` define them). A real
eigenvalue is reported as its own mode with w_n = |lambda|, w_d = 0 and zeta = 1 (an
overdamped root; it marks the root as real and is not the motion's damping ratio) or
zeta = -1 (a diverging root: the model is unstable).

Undamped normal modes solve K phi = w^2 M phi (:func:`normal_modes`). For one DOF, and for
proportional damping, |lambda| is the undamped natural frequency; for a coupled, damped
system it is not (the wu2020 front quarter car: |lambda| / 2 pi = 1.323 Hz, undamped 1.300
Hz). Each damped mode therefore also carries the frequency of the undamped normal mode it
pairs with (largest mass-weighted modal assurance criterion, one-to-one:
``scipy.optimize.linear_sum_assignment``), the frequency a ride engineer calls the mode's
undamped natural frequency.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ridecast.errors import InputError
from ridecast.models import LinearModel

#: Imaginary parts below this fraction of |lambda| are taken as a real eigenvalue.
_REAL_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Mode:
    """One mode of vibration.

    Attributes
    ----------
    natural_frequency_hz : w_n / (2 pi) = |lambda| / (2 pi). [Hz]
    damped_frequency_hz : w_d / (2 pi); 0 for an overdamped (real) mode. [Hz]
    damping_ratio : zeta = -Re(lambda) / |lambda|; for a real root 1, or -1 if it diverges. [-]
    undamped_frequency_hz : frequency of the undamped normal mode (K phi = w^2 M phi) this
        mode pairs with (module docstring); None for a real root left unpaired, and for a
        statically unstable model. Nominal only under strongly non-proportional damping. [Hz]
    dominant_dof : the DOF with the largest share of the mode's kinetic energy (for a
        symmetric pair, such as the in- and anti-phase wheel hop of one axle, the two shares
        are near equal and the pick between them is arbitrary: see ``energy_share``).
    shape : DOF -> displacement (real part of the complex shape scaled to 1 at the dominant
        DOF; m for translations, rad for rotations).
    energy_share : DOF -> share of the modal kinetic energy (sums to 1).
    """

    natural_frequency_hz: float
    damped_frequency_hz: float
    damping_ratio: float
    undamped_frequency_hz: float | None
    dominant_dof: str
    shape: dict[str, float]
    energy_share: dict[str, float]

    def to_dict(self) -> dict:
        """The mode in the ``ridecast modes --json`` shape."""
        return {
            "natural_frequency_hz": self.natural_frequency_hz,
            "damped_frequency_hz": self.damped_frequency_hz,
            "damping_ratio": self.damping_ratio,
            "undamped_frequency_hz": self.undamped_frequency_hz,
            "dominant_dof": self.dominant_dof,
            "shape": dict(self.shape),
        }


def modes(model: LinearModel) -> list[Mode]:
    """Damped modes of ``model``, sorted by natural frequency |lambda| / 2 pi."""
    n = model.n_dofs
    eigenvalues, eigenvectors = scipy.linalg.eig(model.state_space().A)
    roots = []
    for value, vector in zip(eigenvalues, eigenvectors.T, strict=True):
        magnitude = abs(value)
        is_real = abs(value.imag) <= _REAL_TOLERANCE * max(magnitude, 1e-300)
        if not is_real and value.imag < 0:
            continue  # each complex pair once
        shape = vector[:n]
        roots.append((value, shape.real if is_real else shape, is_real))
    paired = _pair_with_normal_modes(model, roots)
    out = [
        _mode(model, value, shape, is_real, paired.get(index))
        for index, (value, shape, is_real) in enumerate(roots)
    ]
    out.sort(key=lambda mode: (mode.natural_frequency_hz, mode.damping_ratio))
    return out


def _pair_with_normal_modes(model: LinearModel, roots: list) -> dict[int, float]:
    """{root index: undamped frequency [Hz]}: each root paired one-to-one with the undamped
    normal mode of the largest mass-weighted MAC, oscillating roots first (a real root only
    takes a normal mode no oscillating root pairs with). Empty for a statically unstable
    model (no undamped normal modes)."""
    from scipy.optimize import linear_sum_assignment

    try:
        undamped, normal = normal_modes(model)
    except InputError:
        return {}
    mass = model.mass_matrix
    shapes = np.column_stack([shape for _, shape, _ in roots])
    cross = np.abs(shapes.conj().T @ mass @ normal) ** 2
    norms = np.real(np.einsum("ij,ik,kj->j", shapes.conj(), mass, shapes))
    assurance = cross / (norms[:, None] * np.einsum("ij,ik,kj->j", normal, mass, normal))
    # MAC lies in [0, 1]: a penalty of 2 puts every oscillating root ahead of every real one.
    is_real = np.array([real for _, _, real in roots])
    rows, columns = linear_sum_assignment(-(assurance - 2.0 * is_real[:, None]))
    return dict(zip(rows.tolist(), undamped[columns].tolist(), strict=True))


def _mode(
    model: LinearModel, value: complex, shape: np.ndarray, is_real: bool, undamped: float | None
) -> Mode:
    magnitude = abs(value)
    mass_times_shape = model.mass_matrix @ shape
    energy = np.real(np.conj(shape) * mass_times_shape)
    energy_share = energy / energy.sum()
    dominant = int(np.argmax(energy_share))
    normalised = np.real(shape / shape[dominant])
    damped = 0.0 if is_real else abs(value.imag) / (2 * np.pi)
    ratio = -value.real / magnitude  # a real root: 1 (decaying) or -1 (diverging)
    return Mode(
        natural_frequency_hz=float(magnitude / (2 * np.pi)),
        damped_frequency_hz=float(damped),
        damping_ratio=float(ratio),
        undamped_frequency_hz=undamped,
        dominant_dof=model.dofs[dominant],
        shape={d: float(v) for d, v in zip(model.dofs, normalised, strict=True)},
        energy_share={d: float(v) for d, v in zip(model.dofs, energy_share, strict=True)},
    )


def normal_modes(model: LinearModel) -> tuple[np.ndarray, np.ndarray]:
    """Undamped natural frequencies [Hz] (ascending) and mass-normalised shapes (columns).

    Solves K phi = w^2 M phi with ``scipy.linalg.eigh``. Eigenvalues within round-off of 0
    (a free mode) give 0 Hz; a clearly negative one (K not positive semi-definite: the
    model would be statically unstable) raises :class:`~ridecast.errors.InputError`.
    """
    eigenvalues, shapes = scipy.linalg.eigh(model.stiffness_matrix, model.mass_matrix)
    if eigenvalues[0] < -1e-9 * max(abs(eigenvalues[-1]), 1e-300):
        raise InputError(
            f"stiffness matrix: not positive semi-definite (eigenvalue {eigenvalues[0]:.4g} "
            "1/s^2 of K phi = w^2 M phi): the model is statically unstable"
        )
    return np.sqrt(np.clip(eigenvalues, 0.0, None)) / (2 * np.pi), shapes
