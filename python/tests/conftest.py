"""Shared fixtures: the slung CLI next to the module (ctest sets SLUNG_CLI and PYTHONPATH)."""

import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("SLUNG_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("SLUNG_CLI (the slung executable) is not set")
    return path


def run_cli(cli, *args, check=True):
    return subprocess.run([cli, *args], check=check, capture_output=True, text=True)
