"""`ismpc build_fmus` (not available yet)."""


def add_arguments(parser):
    pass


def run(args) -> int:
    print("ismpc build_fmus: not available yet")
    return 2
