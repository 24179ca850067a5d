"""Errors that the command line turns into exit statuses.

:class:`InputError` is bad input found before the first step (exit status 2): the message
names the field and what was expected.  :class:`SimulationError` is a failure during the run
(exit status 1).
"""


class InputError(Exception):
    """Bad input: ``field`` is what was wrong, ``expected`` what was expected, ``got`` what came."""

    def __init__(self, field, expected, got=None):
        self.field = field
        self.expected = expected
        self.got = got
        msg = f"{field}: expected {expected}"
        if got is not None:
            msg += f", got {got}"
        super().__init__(msg)

    @classmethod
    def from_message(cls, message):
        """An InputError carrying a message already formatted (e.g. agreed across ranks)."""
        err = cls.__new__(cls)
        err.field, err.expected, err.got = None, None, None
        Exception.__init__(err, message)
        return err


class SimulationError(Exception):
    """A failure during the run (non-finite field, solver divergence, ...)."""
