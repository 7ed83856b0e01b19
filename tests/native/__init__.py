"""Test support for the native FMUs: the C host tests/native/fmi2_host.c and its helpers (host.py)."""
