"""Exceptions that carry a message meant for the user.

Every error caused by bad input (a vehicle file, a road file, a rig record, a command-line
option) is raised as :class:`InputError`. The command line prints its message without a
traceback and exits with status 2.
"""

from __future__ import annotations

import os
import sys


class InputError(ValueError):
    """Bad input from the user: the message says which field, which value and which rule."""

    def __init__(self, problems: str | list[str]):
        if isinstance(problems, str):
            problems = [problems]
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


class ChannelError(InputError, KeyError):
    """A channel name that a response does not hold; a KeyError too, so a lookup by name
    behaves as a mapping's for code that catches that."""

    def __str__(self) -> str:  # the message as it is (KeyError's own str quotes it)
        return "\n".join(self.problems)


class VehicleError(InputError):
    """A vehicle description that is missing, malformed or physically inconsistent."""


class RidecastWarning(UserWarning):
    """A result that is computed but suspect (the command line says it on stderr as
    ``ridecast COMMAND: warning: ...``)."""


def user_stacklevel() -> int:
    """``warnings.warn``'s stacklevel, for the function that calls this, of the first frame
    outside the ridecast package: a warning then points at the user's line whichever public
    route (``simulate``, ``simulate_controlled``, ``road_wheel_inputs``, ...) reached it."""
    package = os.path.dirname(os.path.abspath(__file__)) + os.sep
    frame, level = sys._getframe(1), 1
    while frame is not None and os.path.abspath(frame.f_code.co_filename).startswith(package):
        frame, level = frame.f_back, level + 1
    return level
