"""The FMI side of the four FMUs: variable tables, the plan and terrain codecs, the build.

Holds what maps the cores (ismpc.fmus.planner, .mpc, .kinematics, .estimator) onto FMI 2.0
co-simulation variables (the *_io tables, which the native binaries compile in too), and the
tooling that packs the native binaries into FMUs (native_build, modelDescription, SSP). May
import ismpc.fmus.common and the cores; the cores never import it.
"""
