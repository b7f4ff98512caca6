"""Installs the subdivkit Python package for Debian's /usr/bin/python3, without PyPI:

    /usr/bin/python3 -m pip install --no-build-isolation .        (Debian's python3-pip)

Setuptools only drives CMake: the extension is built by the project's own build (target
subdivkit_python) and copied into the wheel with the package's Python files. With
SUBDIVKIT_BUILD_DIR set to a configured build folder (for example the build/ that
tools/setup.sh makes) that build is reused; otherwise a Release build is configured in
build/python-wheel.
"""
import os
import subprocess
import sys
from pathlib import Path

from setuptools import Distribution, setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent


def _version():
    for line in (ROOT / "CMakeLists.txt").read_text().splitlines():
        if line.startswith("project(subdivkit VERSION"):
            return line.split()[2]
    raise RuntimeError("no project version in CMakeLists.txt")


class BuildWithCMake(build_py):
    """Builds _core with CMake, then lays the package out from <build>/python/subdivkit."""

    def run(self):
        build = Path(os.environ.get("SUBDIVKIT_BUILD_DIR", ROOT / "build" / "python-wheel"))
        if not (build / "CMakeCache.txt").exists():
            subprocess.check_call([
                "cmake", "-S", str(ROOT), "-B", str(build), "-G", "Ninja",
                "-DCMAKE_BUILD_TYPE=Release", "-DCMAKE_UNITY_BUILD=ON",
                "-DSUBDIVKIT_BUILD_TESTS=OFF", "-DSUBDIVKIT_BUILD_BENCH=OFF",
                "-DSUBDIVKIT_BUILD_PYTHON=ON", "-DSUBDIVKIT_PYTHON_TESTS=OFF",
                f"-DPython_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", str(build), "--target", "subdivkit_python"])
        package = build / "python" / "subdivkit"
        target = Path(self.build_lib) / "subdivkit"
        self.copy_tree(str(package), str(target))


class BinaryDistribution(Distribution):
    """The wheel holds a compiled module: platform-specific, not pure Python."""

    def has_ext_modules(self):
        return True


setup(
    name="subdivkit",
    version=_version(),
    description="Sphere meshes by recursive subdivision, normals, glTF, software rendering",
    packages=["subdivkit"],
    package_dir={"subdivkit": "python_bindings/subdivkit"},
    cmdclass={"build_py": BuildWithCMake},
    distclass=BinaryDistribution,
    python_requires=">=3.11",
    zip_safe=False,
    options={"build": {"build_base": "build/setuptools"}},  # beside CMake's own build/
)
