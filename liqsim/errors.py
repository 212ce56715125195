"""User-facing error types: the CLI prints these as one paragraph, without a traceback."""


class LiqsimError(Exception):
    """An error caused by the user's input (spec, file, option), reported without a traceback."""


class SpecError(LiqsimError):
    """A run or sweep spec has a bad key or value."""

    def __init__(self, key: str, value: object, allowed: str):
        self.key = key
        self.value = value
        self.allowed = allowed
        super().__init__(f"Invalid value for `{key}`: {value!r}. {allowed}")


class InstabilityError(LiqsimError):
    """The simulation left its stable range (non-finite state, runaway overlap or energy)."""
