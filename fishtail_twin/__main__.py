"""``python -m fishtail_twin`` is the same as the ``fishtail-twin`` command."""

import sys

from fishtail_twin.cli import main

if __name__ == "__main__":
    sys.exit(main())
