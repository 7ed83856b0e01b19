"""`ismpc schema` (not available yet)."""


def add_arguments(parser):
    pass


def run(args) -> int:
    print("ismpc schema: not available yet")
    return 2
