"""The ``ashev`` command that ``pip install`` puts on PATH: the command-line program itself (the Rust
library the cargo binary runs, through the extension module), with the same subcommands, output and exit
codes."""

import importlib
import signal
import sys
from typing import Any


def main() -> None:
    """Run ``ashev`` with this process's arguments; exits with the command's code."""
    # The compiled module (typed by the package's stubs, which this file does not see).
    compiled: Any = importlib.import_module("ashev._ashev")
    # Python's own Ctrl-C handler would only set a flag while the program runs; give SIGINT back the
    # disposition a binary starts with (an ignored SIGINT, as under `nohup` or `&`, stays ignored).
    if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        signal.signal(signal.SIGINT, signal.SIG_DFL)
    compiled._cli_main(["ashev", *sys.argv[1:]])
