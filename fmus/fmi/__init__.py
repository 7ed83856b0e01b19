"""The FMI side of the four FMUs: variable tables, the plan and terrain codecs, the build.

Holds what maps the pure cores (ismpc.fmus.planner, .mpc, .kinematics, .estimator) onto FMI 2.0
co-simulation variables, and the tooling that packs them into FMUs (bundle, modelDescription,
SSP). May import ismpc.fmus.common and the cores; the cores never import it, apart from their
thin fmu_adapter.py modules. Nothing is imported here, so that an FMU bundles only the modules it
names.
"""
