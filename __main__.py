"""``python -m softlube``: the command line (same as the ``softlube`` console script)."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
