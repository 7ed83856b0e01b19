"""ismpc: Intrinsically Stable MPC for 3D humanoid walking and running."""

__version__ = "0.1.0"
