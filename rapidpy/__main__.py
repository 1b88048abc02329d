"""`python -m rapidpy` is the `rapidpy` command."""

import sys

try:
    from rapidpy.cli import entry
except KeyboardInterrupt:  # Ctrl-C while Python was still importing the command
    sys.exit(130)

entry()
