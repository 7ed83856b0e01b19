"""The controller chain, stepped one communication period at a time, by two routes.

inprocess_chain.py calls the pure cores directly; fmu_chain.py co-simulates their FMUs through
FMPy (slave.py: one FMU instance; bus.py and wiring.py: the exchanged values and who feeds whom;
params.py: FMI parameters from a run configuration; plan.py: the host-side plan logic).
timing.py compares the two routes' cost. May import the cores (ismpc.fmus.*), ismpc.fmus.fmi and
orchestrator.config and the plant's initial feet; never the runner or the log.
"""
