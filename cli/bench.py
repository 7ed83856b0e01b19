"""`ismpc bench` (not available yet)."""


def add_arguments(parser):
    pass


def run(args) -> int:
    print("ismpc bench: not available yet")
    return 2
