"""The package and the executables under test: build/python and build/bin of the build
that made them (SHAKER_BUILD overrides: the build directory)."""
import os
import pathlib
import sys

BUILD = pathlib.Path(os.environ.get("SHAKER_BUILD", pathlib.Path(__file__).resolve().parents[2] / "build"))
sys.path.insert(0, str(BUILD / "python"))
