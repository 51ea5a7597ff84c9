"""``python -m flexloads.cli``: the ``flexloads`` command."""

import sys

from flexloads.cli import main

if __name__ == "__main__":
    sys.exit(main())
