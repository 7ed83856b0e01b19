"""`ismpc run` (not available yet)."""


def add_arguments(parser):
    pass


def run(args) -> int:
    print("ismpc run: not available yet")
    return 2
