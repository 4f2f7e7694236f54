"""pip's way into the CMake build of the Python package cipg (docs/python.md).

    pip install --no-build-isolation --no-index .

runs this through setuptools (pyproject.toml): it configures the CMake project for the interpreter
that runs pip (-DPython3_EXECUTABLE), builds the target cipg_python, installs the CMake component
Python into a staging folder and puts that package folder (module, Python files, stubs) into the
wheel. Nothing is downloaded. Environment variables:

  CIPG_BUILD_DIR   a configured CMake build of this checkout made for the same interpreter (for
                   example build/ of the release preset): its module is reused, only the target
                   cipg_python is brought up to date. Without it a fresh build is configured in
                   build-pip/<ABI>/cmake (tests and benchmarks off; one per interpreter ABI, e.g.
                   cpython-311-x86_64-linux-gnu), which compiles the libraries once.
  CMAKE_ARGS       extra arguments for configuring that fresh build, e.g.
                   "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache".
"""

import glob
import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

ROOT = os.path.dirname(os.path.abspath(__file__))


def project_version():
    """The version of project(cipg VERSION x.y.z) in CMakeLists.txt (what `cipg --version` prints)."""
    with open(os.path.join(ROOT, "CMakeLists.txt"), encoding="utf-8") as f:
        match = re.search(r"project\(cipg\s+VERSION\s+([0-9][0-9.]*)", f.read())
    if not match:
        raise SystemExit("setup.py: CMakeLists.txt has no project(cipg VERSION x.y.z)")
    return match.group(1)


def cache_value(tree, name):
    """The value of `name` in tree/CMakeCache.txt, or None."""
    path = os.path.join(tree, "CMakeCache.txt")
    if not os.path.exists(path):
        return None
    with open(path, encoding="utf-8") as f:
        for line in f:
            key, _, value = line.rstrip("\n").partition("=")
            if key.split(":")[0] == name:
                return value
    return None


def cmake_tree():
    """(the CMake build folder, True if it is the caller's CIPG_BUILD_DIR)."""
    given = os.environ.get("CIPG_BUILD_DIR", "")
    if not given:
        # one fresh build per interpreter ABI: interpreters of one ABI (venvs of one Python) share it
        return os.path.join(ROOT, "build-pip", sysconfig.get_config_var("SOABI"), "cmake"), False
    tree = os.path.abspath(given)
    source = cache_value(tree, "CMAKE_HOME_DIRECTORY")
    if source is None:
        raise SystemExit(f"setup.py: CIPG_BUILD_DIR={given} is not a configured CMake build (no CMakeCache.txt)")
    if os.path.realpath(source) != os.path.realpath(ROOT):
        raise SystemExit(f"setup.py: CIPG_BUILD_DIR={given} is a build of {source}, not of this checkout ({ROOT})")
    return tree, True


TREE, REUSED = cmake_tree()
# setuptools' own scratch folders (build/, *.egg-info) go beside the CMake build, not into the sources.
SCRATCH = os.path.join(TREE, "python-wheel") if REUSED else os.path.dirname(TREE)
os.makedirs(SCRATCH, exist_ok=True)


def run(command):
    """Runs a command, echoing it (pip -v shows it), and stops the build if it fails."""
    print("setup.py:", " ".join(shlex.quote(c) for c in command), flush=True)
    subprocess.run(command, check=True)


class BinaryDistribution(Distribution):
    """The wheel holds a compiled module: a platform wheel for this interpreter, not a pure one."""

    def has_ext_modules(self):
        """True: cipg._core is an extension module."""
        return True


class BuildWithCMake(build_py):
    """build_py that adds what the CMake component Python installs (cipg._core, _build_info.py)."""

    def run(self):
        """Copies python/cipg/, then configures (unless reused), builds and stages the CMake package."""
        super().run()
        if not REUSED:
            configure = ["cmake", "-S", ROOT, "-B", TREE, f"-DPython3_EXECUTABLE={sys.executable}",
                         "-DCMAKE_BUILD_TYPE=Release", "-DCIPG_NATIVE=ON", "-DCIPG_BUILD_PYTHON=ON",
                         "-DCIPG_BUILD_TESTS=OFF", "-DCIPG_BUILD_BENCHMARKS=OFF"]
            if cache_value(TREE, "CMAKE_GENERATOR") is None and shutil.which("ninja"):
                configure += ["-G", "Ninja"]
            run(configure + shlex.split(os.environ.get("CMAKE_ARGS", "")))
        if not os.path.isdir(os.path.join(TREE, "python", "CMakeFiles", "cipg_python.dir")):
            raise SystemExit(f"setup.py: the CMake build in {TREE} has no Python module: CMake did not find what "
                             f"it needs for {sys.executable} (its headers, NumPy, pybind11; Debian: python3-dev, "
                             f"python3-numpy, pybind11-dev); the configure output above says which is missing")
        run(["cmake", "--build", TREE, "--target", "cipg_python"])
        staging = os.path.join(SCRATCH, "staging")
        shutil.rmtree(staging, ignore_errors=True)
        run(["cmake", "--install", TREE, "--component", "Python", "--prefix", staging])
        found = glob.glob(os.path.join(staging, "**", "cipg", "_build_info.py"), recursive=True)
        if len(found) != 1:
            raise SystemExit(f"setup.py: cmake --install --component Python put no single cipg/ into {staging}")
        package = os.path.dirname(found[0])
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        modules = glob.glob(os.path.join(package, "_core*"))
        if not any(m.endswith(suffix) for m in modules):
            raise SystemExit(f"setup.py: the module of {TREE} ({', '.join(map(os.path.basename, modules))}) is not "
                             f"built for this interpreter ({sys.executable}, {suffix}); configure that build with "
                             f"-DPython3_EXECUTABLE={sys.executable} or leave CIPG_BUILD_DIR unset")
        with open(found[0], encoding="utf-8") as f:
            built = re.search(r'^VERSION = "([^"]*)"', f.read(), re.M)
        if built is None or built.group(1) != project_version():
            raise SystemExit(f"setup.py: {TREE} was configured for another cipg version than the sources' "
                             f"{project_version()}; re-run cmake on it")
        target = os.path.join(self.build_lib, "cipg")
        for name in os.listdir(package):
            shutil.copy2(os.path.join(package, name), os.path.join(target, name))


setup(
    version=project_version(),
    packages=["cipg"],
    package_dir={"": "python"},
    package_data={"cipg": ["*.pyi", "py.typed"]},
    distclass=BinaryDistribution,
    cmdclass={"build_py": BuildWithCMake},
    zip_safe=False,
    options={"build": {"build_base": os.path.join(SCRATCH, "build")}, "egg_info": {"egg_base": SCRATCH}},
)
