"""Road excitation: ISO 8608 profiles on two tracks, lateral input, events, files, wheel inputs.

Modules by concept:

- :mod:`~ridecast.road.spectrum`: ISO 8608 PSD, classes, isotropic track coherence;
- :mod:`~ridecast.road.generate`: random profiles (harmonic superposition, shaping filter);
- :mod:`~ridecast.road.profile`: :class:`RoadProfile` and its CSV file;
- :mod:`~ridecast.road.events`: bump, pothole, step, sine, chirp; rig test signals;
- :mod:`~ridecast.road.wheels`: wheel inputs at speed, four-post-rig patterns;
- :mod:`~ridecast.road.analysis`: PSD / roughness / coherence estimates;
- :mod:`~ridecast.road.plot`: PSD figure against the class bands (matplotlib, lazy).

Array axes: a single road's tracks are (n_points,); a batch of realisations is
(n_realizations, n_points); wheel inputs are (4, n_time) or (n_realizations, 4, n_time),
corners in :data:`ridecast.vehicle.CORNERS` order.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ridecast.road.analysis import fit_iso8608, profile_psd, road_summary, track_coherence
from ridecast.road.events import (
    chirp_road,
    chirp_signal,
    cosine_bump,
    pothole,
    sine_road,
    sine_signal,
    step,
)
from ridecast.road.generate import (
    DEFAULT_BAND,
    DEFAULT_TRACK_WIDTH,
    ShapingFilterRoad,
    band_variance,
    iso8608_profile,
    iso8608_profiles,
    shaping_filter_track,
)
from ridecast.road.profile import RoadProfile, read_road_csv
from ridecast.road.spectrum import (
    ISO8608_CLASSES,
    REFERENCE_SPATIAL_FREQUENCY,
    classify_gd0,
    iso8608_band_power,
    iso8608_class_bounds,
    iso8608_psd,
    isotropic_coherence,
)
from ridecast.road.wheels import (
    CORNERS,
    RIG_PATTERNS,
    WheelInputs,
    rig_inputs,
    rig_pattern,
    road_wheel_inputs,
    sample_track,
    spline_rate,
    wheel_inputs,
)


def plot_psd(*args: Any, **kwargs: Any) -> Path:
    """See :func:`ridecast.road.plot.plot_psd` (imports matplotlib only when called)."""
    from ridecast.road.plot import plot_psd as _plot_psd

    return _plot_psd(*args, **kwargs)


__all__ = [
    "CORNERS",
    "DEFAULT_BAND",
    "DEFAULT_TRACK_WIDTH",
    "ISO8608_CLASSES",
    "REFERENCE_SPATIAL_FREQUENCY",
    "RIG_PATTERNS",
    "RoadProfile",
    "ShapingFilterRoad",
    "WheelInputs",
    "band_variance",
    "chirp_road",
    "chirp_signal",
    "classify_gd0",
    "cosine_bump",
    "fit_iso8608",
    "iso8608_band_power",
    "iso8608_class_bounds",
    "iso8608_profile",
    "iso8608_profiles",
    "iso8608_psd",
    "isotropic_coherence",
    "plot_psd",
    "pothole",
    "profile_psd",
    "read_road_csv",
    "rig_inputs",
    "rig_pattern",
    "road_summary",
    "road_wheel_inputs",
    "sample_track",
    "shaping_filter_track",
    "sine_road",
    "sine_signal",
    "spline_rate",
    "step",
    "track_coherence",
    "wheel_inputs",
]
