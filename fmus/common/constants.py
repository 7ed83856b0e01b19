"""Physical constants the controllers share."""

GRAVITY_MPS2 = 9.81
