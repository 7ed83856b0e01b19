"""`ismpc plot` (not available yet)."""


def add_arguments(parser):
    pass


def run(args) -> int:
    print("ismpc plot: not available yet")
    return 2
