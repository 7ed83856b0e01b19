"""`ismpc robustness`: every scenario run under a set of perturbations, and its pass rates.

perturbations.py holds the perturbations as data (name -> `--set` overrides of scenario keys, so
`ismpc run --set` reaches each of them too) and the named sets of them ("default", "quick").
bench.py expands FILE x perturbation into runs named <scenario>--<perturbation>, aggregates
their summaries into pass rates (per scenario, per perturbation, overall) and formats the table
and the JSON. The runs themselves go through batch.run_batch. May import ismpc.orchestrator's
scenario package and batch.py; never the plant, the co-simulation or the log directly.
"""
from ismpc.orchestrator.robustness.perturbations import PERTURBATIONS, SETS, Perturbation, select

__all__ = ["PERTURBATIONS", "SETS", "Perturbation", "select"]
