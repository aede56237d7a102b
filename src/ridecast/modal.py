"""Modal analysis of linear ride models: natural frequencies, damping ratios, mode shapes.

Damped modes come from the eigenvalues of the state matrix A (``model.state_space()``): each
complex pair lambda = -zeta w_n +/- j w_n sqrt(1 - zeta^2) gives the natural frequency
w_n = |lambda|, the damping ratio zeta = -Re(lambda) / |lambda| and the damped frequency
w_d = |Im(lambda)| (as MATLAB's ``damp`` and python-control's ``damp`` define them). A real
eigenvalue is reported as its own mode with w_n = |lambda|, w_d = 0 and zeta = 1 (an
overdamped root; it marks the root as real and is not the motion's damping ratio) or
zeta = -1 (a diverging root: the model is unstable).

A free (rigid-body) motion, one no spring resists (K phi = 0: the body of
``models.body_model``), has lambda = 0: twice if no damper resists it either, once if one
does (the other root is then real: the damper's decay). Round-off splits a double root 0
into roots of about sqrt(eps) |A| (0.7e-9 to 1.6e-9 of the largest |lambda| for the wu2020
body model), real or complex, which the formulas above would report as 1e-9 Hz modes with
zeta = -1 (diverging) or NaN. So the free motions are found from K (its null space), the
count of lambda = 0 roots from them (their number, plus the number no damper resists), and
that many roots of least |lambda| are taken as free if within ``_FREE_TOLERANCE`` (1e-6) of
the largest |lambda| (the guard: a root beyond it is no round-off and stays a mode). They are
reported as one free mode per free motion (as :func:`normal_modes` gives 0 Hz for each),
with f_n = f_d = f_0 = 0 and no damping ratio (None: zeta is undefined at lambda = 0).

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
from ridecast.models import LinearModel, check_model

#: Imaginary parts below this fraction of |lambda| are taken as a real eigenvalue.
_REAL_TOLERANCE = 1e-9

#: A root counted as lambda = 0 (module docstring) must have |lambda| at most this fraction
#: of the largest |lambda|. Round-off splits the double root 0 of an undamped free motion by
#: about sqrt(eps) = 1.5e-8 times |A| (measured: 0.7e-9 to 1.6e-9 of the largest |lambda| on
#: the body models of wu2020 and of seeded random vehicles): 1e-6 leaves a margin of 600.
#: Not the test by itself: in a model whose frequencies span more than 1e6 (the accepted
#: extremes of vehicle files allow it) genuine roots lie below it.
_FREE_TOLERANCE = 1e-6

#: The real part of an oscillating root within this fraction of the largest |lambda| is
#: round-off of an undamped mode: zeta is 0, not +-1e-16 (an undamped wu2020 full8 had shown
#: zeta "-0.000" for five of its eight modes, as if they diverged). The round-off measured
#: there: |Re lambda| <= 1e-15 of the largest |lambda|; a damping ratio this small (1e-11 at
#: 1 Hz beside 12 Hz wheel hop) is no damper's.
_UNDAMPED_TOLERANCE = 1e-12

#: Singular values of K (of N^T C N) below this fraction of the largest are zero: free
#: motions (free motions no damper resists). Round-off leaves about 1e-16 of the largest.
_NULL_TOLERANCE = 1e-9

#: Undamped eigenvalues w^2 below -1e-9 of the largest make K indefinite: statically unstable
#: (:func:`normal_modes`); above, a negative one is round-off, 0 Hz.
_NORMAL_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Mode:
    """One mode of vibration.

    Attributes
    ----------
    natural_frequency_hz : w_n / (2 pi) = |lambda| / (2 pi). [Hz]
    damped_frequency_hz : w_d / (2 pi); 0 for an overdamped (real) mode. [Hz]
    damping_ratio : zeta = -Re(lambda) / |lambda|; for a real root 1, or -1 if it diverges;
        None for a free mode (lambda = 0: undefined). [-]
    undamped_frequency_hz : frequency of the undamped normal mode (K phi = w^2 M phi) this
        mode pairs with (module docstring); None for a real root left unpaired, and for a
        statically unstable model; 0 for a free mode. Nominal only under strongly
        non-proportional damping. [Hz]
    dominant_dof : the DOF with the largest share of the mode's kinetic energy (for a
        symmetric pair, such as the in- and anti-phase wheel hop of one axle, the two shares
        are near equal and the pick between them is arbitrary: see ``energy_share``).
    shape : DOF -> displacement (real part of the complex shape scaled to 1 at the dominant
        DOF; m for translations, rad for rotations). The free modes of a model span its
        rigid-body motions; the basis chosen gives each a unit displacement at one DOF and
        none at the others' (any combination is free motion too).
    energy_share : DOF -> share of the modal kinetic energy (sums to 1).
    label : what moves: ``dominant_dof``, except for a wheel-hop pair of one axle (see
        :func:`_pair_label`): ``front_wheels_in_phase`` (axle hop: both wheels up together),
        ``front_wheels_anti_phase`` (tramp: one up, one down), and the like for ``rear`` and
        for the lateral wheel DOFs (``front_wheels_lateral_in_phase``...).
    """

    natural_frequency_hz: float
    damped_frequency_hz: float
    damping_ratio: float | None
    undamped_frequency_hz: float | None
    dominant_dof: str
    shape: dict[str, float]
    energy_share: dict[str, float]
    label: str

    @property
    def is_free(self) -> bool:
        """A free (rigid-body) mode: lambda = 0, no damping ratio."""
        return self.damping_ratio is None

    def to_dict(self) -> dict:
        """The mode in the ``ridecast modes --json`` shape."""
        return {
            "natural_frequency_hz": self.natural_frequency_hz,
            "damped_frequency_hz": self.damped_frequency_hz,
            "damping_ratio": self.damping_ratio,
            "undamped_frequency_hz": self.undamped_frequency_hz,
            "dominant_dof": self.dominant_dof,
            "label": self.label,
            "shape": dict(self.shape),
            "energy_share": dict(self.energy_share),
        }


def modes(model: LinearModel) -> list[Mode]:
    """Damped modes of ``model``, sorted by natural frequency |lambda| / 2 pi; free modes
    (module docstring) first."""
    n = check_model(model).n_dofs
    eigenvalues, eigenvectors = scipy.linalg.eig(model.state_space().A)
    null = _free_motions(model)
    largest = float(np.max(np.abs(eigenvalues)))
    least = np.argsort(np.abs(eigenvalues))[: _zero_root_count(model, null)]
    zero_roots = {int(i) for i in least if abs(eigenvalues[i]) <= _FREE_TOLERANCE * largest}
    roots = []
    for index, (value, vector) in enumerate(zip(eigenvalues, eigenvectors.T, strict=True)):
        if index in zero_roots:
            continue  # lambda = 0: reported below, one free mode per free motion
        magnitude = abs(value)
        is_real = abs(value.imag) <= _REAL_TOLERANCE * magnitude
        if not is_real and value.imag < 0:
            continue  # each complex pair once
        if not is_real and abs(value.real) <= _UNDAMPED_TOLERANCE * largest:
            value = complex(0.0, value.imag)  # undamped: round-off had given zeta +-1e-16
        shape = vector[:n]
        roots.append((value, shape.real if is_real else shape, is_real))
    undamped, normal, free, negative = _undamped(model, null.shape[1])
    paired = (
        _pair_with_normal_modes(model, roots, undamped[~free], normal[:, ~free])
        if roots and negative is None
        else {}
    )
    out = [_free_mode(model, shape) for shape in _free_basis(null).T]
    out += [
        _mode(model, value, shape, is_real, paired.get(index))
        for index, (value, shape, is_real) in enumerate(roots)
    ]
    out.sort(key=lambda mode: (mode.natural_frequency_hz, _ratio_or(mode.damping_ratio, -2.0)))
    return out


def _free_motions(model: LinearModel) -> np.ndarray:
    """Orthonormal basis (columns) of the free motions: the null space of K."""
    stiffness = model.stiffness_matrix
    if not np.any(stiffness):
        return np.eye(model.n_dofs)
    return scipy.linalg.null_space(stiffness, rcond=_NULL_TOLERANCE)


def _zero_root_count(model: LinearModel, null: np.ndarray) -> int:
    """Multiplicity of lambda = 0 in det(M s^2 + C s + K): one per free motion (columns of
    ``null``), one more per free motion no damper resists (null space of N^T C N)."""
    count = null.shape[1]
    if count == 0:
        return 0
    reduced = null.T @ model.damping_matrix @ null
    scale = max(float(np.linalg.norm(model.damping_matrix, 2)), 1e-300)
    return 2 * count - int(np.linalg.matrix_rank(reduced, tol=_NULL_TOLERANCE * scale))


def _free_basis(null: np.ndarray) -> np.ndarray:
    """A basis of the free motions (columns of ``null``) with a unit displacement at one DOF
    each and none at the others' DOFs, those DOFs taken in DOF order (the body's first):
    each DOF that adds to the rank of the rows picked so far."""
    chosen: list[int] = []
    for row in range(null.shape[0]):
        if len(chosen) == null.shape[1]:
            break
        if np.linalg.matrix_rank(null[[*chosen, row], :]) > len(chosen):
            chosen.append(row)
    if not chosen:
        return null
    return null @ np.linalg.inv(null[chosen, :])


def _pair_with_normal_modes(
    model: LinearModel, roots: list, undamped: np.ndarray, normal: np.ndarray
) -> dict[int, float]:
    """{root index: undamped frequency [Hz]}: each root paired one-to-one with the undamped
    normal mode (``undamped``, shapes ``normal``; free modes excluded) of the largest
    mass-weighted MAC, oscillating roots first (a real root only takes a normal mode no
    oscillating root pairs with)."""
    from scipy.optimize import linear_sum_assignment

    mass = model.mass_matrix
    shapes = np.column_stack([shape for _, shape, _ in roots])
    cross = np.abs(shapes.conj().T @ mass @ normal) ** 2
    norms = np.real(np.einsum("ij,ik,kj->j", shapes.conj(), mass, shapes))
    assurance = cross / (norms[:, None] * np.einsum("ij,ik,kj->j", normal, mass, normal))
    # MAC lies in [0, 1]: a penalty of 2 puts every oscillating root ahead of every real one.
    is_real = np.array([real for _, _, real in roots])
    rows, columns = linear_sum_assignment(-(assurance - 2.0 * is_real[:, None]))
    return dict(zip(rows.tolist(), undamped[columns].tolist(), strict=True))


def _ratio_or(ratio: float | None, default: float) -> float:
    return default if ratio is None else ratio


def _free_mode(model: LinearModel, shape: np.ndarray) -> Mode:
    """A free mode (lambda = 0) of real ``shape``."""
    energy = shape * (model.mass_matrix @ shape)
    energy_share = energy / energy.sum()
    dominant = int(np.argmax(energy_share))
    return Mode(
        natural_frequency_hz=0.0,
        damped_frequency_hz=0.0,
        damping_ratio=None,
        undamped_frequency_hz=0.0,
        dominant_dof=model.dofs[dominant],
        shape={d: float(v) for d, v in zip(model.dofs, shape / shape[dominant], strict=True)},
        energy_share={d: float(v) for d, v in zip(model.dofs, energy_share, strict=True)},
        label=_pair_label(model.dofs, shape, energy_share) or model.dofs[dominant],
    )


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
    ratio = 0.0 - value.real / magnitude  # a real root: 1 or -1 (diverging); 0.0, not -0.0
    return Mode(
        natural_frequency_hz=float(magnitude / (2 * np.pi)),
        damped_frequency_hz=float(damped),
        damping_ratio=float(ratio),
        undamped_frequency_hz=undamped,
        dominant_dof=model.dofs[dominant],
        shape={d: float(v) for d, v in zip(model.dofs, normalised, strict=True)},
        energy_share={d: float(v) for d, v in zip(model.dofs, energy_share, strict=True)},
        label=_pair_label(model.dofs, shape, energy_share) or model.dofs[dominant],
    )


#: A wheel-hop pair (:func:`_pair_label`): the smaller of the two wheels' energy shares is at
#: least this fraction of the larger, and their motions are within 45 degrees of in phase
#: or of anti-phase (|cos| >= _PAIR_COSINE). The presets' pairs (full7, full8, full14): 0.95
#: or more, |cos| 0.9999 or more; the seeded random vehicles' four different corners: 0.43
#: or less (each mode is one wheel's, labelled by it).
_PAIR_SHARE = 0.5
_PAIR_COSINE = np.cos(np.pi / 4)


def _pair_label(dofs: list[str], shape: np.ndarray, energy_share: np.ndarray) -> str | None:
    """``<axle>_wheels[_lateral]_in_phase`` or ``_anti_phase`` if the two largest energy
    shares of the mode (complex ``shape``) are the left and right wheel of one axle in one
    direction (``front_left_wheel`` and ``front_right_wheel``, or their ``_lateral``), of
    comparable share (:data:`_PAIR_SHARE`), moving nearly in phase or in anti-phase
    (:data:`_PAIR_COSINE`) by the sign of Re(z_left conj(z_right)); else None. The two modes
    of such a pair have near-equal shares, so the dominant DOF alone cannot tell axle hop
    from tramp."""
    if len(dofs) < 2:
        return None
    first, second = (int(i) for i in np.argsort(-np.asarray(energy_share), kind="stable")[:2])
    if energy_share[second] < _PAIR_SHARE * energy_share[first]:
        return None
    names = sorted((dofs[first], dofs[second]))
    for axle in ("front", "rear"):
        for suffix in ("", "_lateral"):
            if names == [f"{axle}_left_wheel{suffix}", f"{axle}_right_wheel{suffix}"]:
                left, right = shape[dofs.index(names[0])], shape[dofs.index(names[1])]
                cosine = np.real(left * np.conj(right)) / (abs(left) * abs(right))
                if abs(cosine) < _PAIR_COSINE:
                    return None
                phase = "in_phase" if cosine > 0 else "anti_phase"
                return f"{axle}_wheels{suffix}_{phase}"
    return None


def normal_modes(model: LinearModel) -> tuple[np.ndarray, np.ndarray]:
    """Undamped natural frequencies [Hz] (ascending) and mass-normalised shapes (columns).

    Solves K phi = w^2 M phi with ``scipy.linalg.eigh``. A free motion (K phi = 0, the null
    space of K) gives exactly 0 Hz, as does a negative eigenvalue within round-off; a clearly
    negative one (K not positive semi-definite: the model would be statically unstable)
    raises :class:`~ridecast.errors.InputError`.
    """
    undamped, shapes, _, negative = _undamped(model, _free_motions(check_model(model)).shape[1])
    if negative is not None:
        raise InputError(_unstable_text(model, *negative))
    return undamped, shapes


def static_instability(model: LinearModel) -> str | None:
    """Why ``model`` is statically unstable (its stiffness matrix K is not positive
    semi-definite, so a disturbance grows without bound, e.g. a 14-DOF body whose weight's
    overturning moment beats the roll stiffness), or None if it is not."""
    negative = _undamped(model, _free_motions(check_model(model)).shape[1])[3]
    return None if negative is None else _unstable_text(model, *negative)


def _unstable_text(model: LinearModel, eigenvalue: float, dof: str) -> str:
    text = (
        f"stiffness matrix: not positive semi-definite (eigenvalue {eigenvalue:.4g} 1/s^2 of "
        f"K phi = w^2 M phi, mostly {dof}): the model is statically unstable and its "
        "response grows without bound"
    )
    # The weight's overturning moment is the one negative stiffness a model holds (full14):
    # the cause, said with the value that most often is wrong (a CG height in cm).
    if any(e.name == "body_weight_roll" for e in model.elements):
        vehicle = model.vehicle
        heights = sorted({c.roll_center_height for c in vehicle.corners.values()})
        text += (
            f": the body's weight overturns it about its roll axis (body.cg_height = "
            f"{vehicle.body.cg_height:g} m above roll centres at {heights[0]:g}-{heights[-1]:g}"
            " m) more than the suspension and tyres hold it; is the CG height right (in m), or "
            "the roll stiffness that low?"
        )
    return text


def _undamped(
    model: LinearModel, free_count: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple[float, str] | None]:
    """Undamped frequencies [Hz] and shapes, which are free (the ``free_count`` eigenvalues
    nearest 0: exactly 0 Hz), and the negative eigenvalue w^2 [1/s^2] that makes K indefinite
    (statically unstable) with its shape's dominant DOF (largest kinetic energy share), None
    if there is none."""
    eigenvalues, shapes = scipy.linalg.eigh(model.stiffness_matrix, model.mass_matrix)
    scale = max(abs(eigenvalues[-1]), 1e-300)
    free = np.zeros(eigenvalues.size, dtype=bool)
    free[np.argsort(np.abs(eigenvalues))[:free_count]] = True
    undamped = np.sqrt(np.clip(eigenvalues, 0.0, None)) / (2 * np.pi)
    undamped[free] = 0.0
    negative = None
    if eigenvalues[0] < -_NORMAL_TOLERANCE * scale:
        shape = shapes[:, 0]
        dof = model.dofs[int(np.argmax(shape * (model.mass_matrix @ shape)))]
        negative = (float(eigenvalues[0]), dof)
    return undamped, shapes, free, negative
