"""The scenario `ismpc run` runs when no file is given: HRP-4 walking on flat ground."""

DEFAULT_SCENARIO_YAML = """\
name: hrp4-walk-flat
robot: hrp4
duration_s: 10.0
command:
  - {t_s: 0.0, vx_mps: 0.3}
com_height_m: 0.70
criteria:
  no_fall: true
  min_progress_m: 2.0
  max_com_height_error_m: 0.05
"""
