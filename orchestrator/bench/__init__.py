"""`ismpc bench`: the MPC tick per robot and QP solver, the FMU step cost, real-time factors.

report.py assembles the sections; case.py is the benchmark's gait; mpc.py, cosim.py and rtf.py
measure; machine.py says what it ran on. May import anything in ismpc; nothing imports it but
the CLI and its tests.
"""
