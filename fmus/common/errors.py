"""The one exception hierarchy of ismpc: every error says what was wrong and how to fix it."""


class IsmpcError(Exception):
    """Base class of every error raised by ismpc."""


class ConfigError(IsmpcError):
    """A parameter, scenario or robot description is invalid."""


class PlanError(IsmpcError):
    """A footstep plan is malformed (times not increasing, missing steps, ...)."""


class SolverError(IsmpcError):
    """A QP solver is unknown, not installed, or failed in a way no fallback covers."""
