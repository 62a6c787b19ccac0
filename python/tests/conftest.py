"""Shared fixtures: the CLI binary the package's results are compared with.

``SUSPENSION_BIN`` names it (``.ci/run`` sets it to ``target/release/suspension``). Without
it the comparisons are skipped, unless ``CI`` is set: then a missing binary fails them.
"""

import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("SUSPENSION_BIN")
    if not path or not os.path.exists(path):
        if os.environ.get("CI"):
            pytest.fail(f"SUSPENSION_BIN={path!r}: the suspension binary is required when CI is set")
        pytest.skip("SUSPENSION_BIN not set: no CLI to compare with")

    def run(*args: str) -> str:
        done = subprocess.run([path, *args], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return done.stdout

    return run
