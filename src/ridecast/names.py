"""Names shared by the library and the command line, kept free of heavy imports so that
``ridecast --help`` starts fast."""

#: The linear vehicle models, in order of size (``ridecast.models.build``).
MODEL_NAMES = ("quarter", "half", "full7", "full8", "full14")

#: The forecasting methods of ``ridecast.forecast.forecast`` (see its module docstring).
FORECAST_METHODS = ("paper", "paper-pre", "naive", "forces", "assembly")

#: Default sample interval of a virtual rig (200 Hz: 20 samples per period at 10 Hz;
#: ``ridecast.rig``, ``ridecast rig``). [s]
RIG_SAMPLE_INTERVAL = 0.005

#: Seed of a random road, or of a virtual rig's noise, when none is given: every result is
#: reproducible. (A numpy Generator passed as the seed is used as it is.)
DEFAULT_SEED = 0
