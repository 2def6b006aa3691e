"""
How a command reports a problem with what it was asked: one line on stderr naming it, exit code 2 (argparse's code
for a usage error), never a traceback.
"""

import sys
from typing import NoReturn

#: optional modules -> the extra that installs them (``pip install "sb3-omnet[EXTRA]"``)
EXTRAS = {"moviepy": "video", "pygame": "video", "seaborn": "plots", "scipy": "plots", "pandas": "plots", "rliable": "plots",
          "wandb": "track"}  # fmt: skip


class CommandError(ValueError):
    """A bad argument or input of a command: reported in one line by the command line (:func:`fail`), exit code 2."""


def fail(command: str, message: str) -> NoReturn:
    """Print ``sb3-omnet COMMAND: error: MESSAGE`` on stderr and exit with code 2."""
    print(f"sb3-omnet {command}: error: {message}", file=sys.stderr)
    raise SystemExit(2)


def missing_extra(command: str, module: str) -> NoReturn:
    """:func:`fail` naming the optional package ``module`` the command needs and the extra that installs it."""
    extra = EXTRAS[module]
    fail(command, f'needs the optional package {module!r}: pip install "sb3-omnet[{extra}]" (or -e ".[{extra}]")')
