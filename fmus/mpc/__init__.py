"""IS-MPC core (paper sections 3, 5 and 9): numpy and compiled (numba) kernels; QPs by exact
active sets, proxsuite / qpsolvers as the fallback and by choice."""
from .controller import ComState, IsMpc, MpcOutput
from .model_plant import VhipPlant
from .params import MpcParams

__all__ = ["ComState", "IsMpc", "MpcOutput", "MpcParams", "VhipPlant"]
