"""`ismpc validate` (not available yet)."""


def add_arguments(parser):
    pass


def run(args) -> int:
    print("ismpc validate: not available yet")
    return 2
