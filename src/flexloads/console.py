"""The ``flexloads`` console script: Ctrl-C gets one line even while the libraries load.

Importing `flexloads.cli` loads numpy, scipy and xarray, a second or more; the signal
handlers of `flexloads.interrupts` go in first, so that a Ctrl-C or a SIGTERM then ends
the command as it does later: one line on stderr, exit status 128 + the signal's number.
"""

from __future__ import annotations

import signal
import sys
from typing import NoReturn

from flexloads import interrupts


def run() -> NoReturn:
    """Load the command and run it with ``sys.argv``; exit with its status.

    Raises
    ------
    SystemExit
        Always, with the command's exit status.
    """
    interrupts.install()  # kept: `main` installs its own over them and puts these back
    try:
        from flexloads.cli import main

        interrupts.check()  # one held back during the imports
    except interrupts.Interrupted as exc:
        print(f"flexloads: {interrupts.message(exc.signum)}", file=sys.stderr)
        sys.exit(exc.code)
    except KeyboardInterrupt:  # one that came before the handler was in place
        print(f"flexloads: {interrupts.message(signal.SIGINT)}", file=sys.stderr)
        sys.exit(128 + signal.SIGINT)
    sys.exit(main())
