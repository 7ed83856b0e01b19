"""The run log and what is read from it: MCAP channels (topics.py), writing and reading
(mcap_log.py), the paper's figures (plots.py) and a synthetic run for tests (synthetic.py).

May import ismpc.fmus.common only: a log can be read and plotted without the controllers or
PyBullet.
"""
