"""IS-MPC core (paper sections 3, 5 and 9): numpy and compiled (numba) kernels; QPs by exact
active sets, proxsuite / qpsolvers as the fallback and by choice."""
from ismpc.fmus.mpc.controller import ComState, IsMpc, MpcOutput
from ismpc.fmus.mpc.model_plant import VhipPlant
from ismpc.fmus.mpc.params import MpcParams

__all__ = ["ComState", "IsMpc", "MpcOutput", "MpcParams", "VhipPlant"]
