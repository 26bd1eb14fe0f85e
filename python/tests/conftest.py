"""Where the tests find the drillkit binary (the CLI they are held to) and the samples:
DRILLKIT_BINARY and DRILLKIT_SOURCE, by default the build tree's binary and this checkout."""
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("DRILLKIT_SOURCE", pathlib.Path(__file__).parents[2]))
BINARY = pathlib.Path(os.environ.get("DRILLKIT_BINARY", SOURCE / "build" / "cli" / "drillkit"))


@pytest.fixture
def samples():
    return SOURCE / "samples"


@pytest.fixture
def run_cli():
    """Runs the drillkit CLI with args; returns the completed process (text)."""

    def run(*args):
        return subprocess.run([str(BINARY), *map(str, args)], capture_output=True, text=True)

    return run
