"""The orchestrator: runs scenarios, the controllers against a plant, and judges them.

Top level: runner.py (one run), batch.py (many, in processes), config.py (robot defaults, then
the scenario, then `--set`), summary.py, sweep.py (top running speed), blas_threads.py and
quiet.py (process hygiene). Subpackages: scenario/ (files, keys, criteria), cosim/ (the chain
in-process and through its FMUs), plant/ (PyBullet and the point-mass model), log/ (MCAP and
plots), bench/ (`ismpc bench`). May import ismpc.fmus and ismpc.robots; the FMUs never import it.
"""
