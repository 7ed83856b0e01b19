"""Command line entry point."""
import sys


def main(argv=None) -> int:
    print("ismpc")
    return 0


if __name__ == "__main__":
    sys.exit(main())
