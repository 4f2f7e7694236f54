"""Installing the package as a user does: `pip install .` into a fresh virtual environment
(python3 -m venv --system-site-packages, which sees Debian's NumPy), offline, and `cmake --install`
of the component Python; each is then imported from another folder with no PYTHONPATH into the
sources or the build, and its metadata (pip show, importlib.metadata) names the version that
`cipg --version` prints.

Under CTest, CIPG_BUILD_DIR names this build: pip reuses its extension module (setup.py), so the
check costs seconds, not a second compilation. Without it (a plain pytest run) the tests skip.
"""

import importlib.util
import json
import os
import pathlib
import re
import site
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]

# Run inside the installed environment, from another folder: where cipg comes from, its versions
# and metadata, and one step of one environment (the module works, not only imports).
PROBE = r"""
import importlib.metadata, json, cipg
env = cipg.make("chain")
env.reset(seed=1)
env.step(0)
meta = importlib.metadata.metadata("cipg")
print(json.dumps({"file": cipg.__file__, "version": cipg.__version__,
                  "metadata_version": importlib.metadata.version("cipg"),
                  "build_version": cipg.BUILD_INFO.VERSION,
                  "metadata": {k: meta.get_all(k) for k in ("Name", "Version", "Summary", "Requires-Python",
                                                            "Requires-Dist", "Provides-Extra")}}))
"""


@pytest.fixture
def build_dir():
    """The CMake build this test runs in (CTest sets CIPG_BUILD_DIR), or a skip."""
    folder = os.environ.get("CIPG_BUILD_DIR", "")
    if not folder or not os.path.exists(os.path.join(folder, "CMakeCache.txt")):
        pytest.skip("CIPG_BUILD_DIR is not set to a configured build (run under CTest)")
    return pathlib.Path(folder)


def plain_environment(**extra):
    """os.environ without anything that points Python at the sources or the build tree."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "CIPG_TEST_PYTHONPATH", "CIPG_BUILD_DIR")}
    env.update(extra)
    return env


def run(command, **kwargs):
    """Runs a command; on failure the assertion shows its output."""
    result = subprocess.run([str(c) for c in command], capture_output=True, text=True, **kwargs)
    assert result.returncode == 0, f"{command} failed ({result.returncode}):\n{result.stdout}\n{result.stderr}"
    return result.stdout


def cipg_version(exe):
    """The version `cipg --version` prints (its first x.y.z)."""
    return re.search(r"\d+\.\d+\.\d+", run([exe, "--version"])).group(0)


def cmake_metadata(build_dir):
    """The METADATA fields cmake --install writes (python/METADATA.in, configured)."""
    (info,) = (build_dir / "python").glob("cipg-*.dist-info")
    fields = {}
    for line in (info / "METADATA").read_text().splitlines():
        key, _, value = line.partition(": ")
        fields.setdefault(key, []).append(value)
    return fields


def requirement_text(text):
    """A metadata value without the spelling differences of its writers (setuptools writes
    `gymnasium (>=1.0) ; extra == 'gymnasium'` for `gymnasium>=1.0; extra == "gymnasium"`)."""
    return re.sub(r"[\s()]", "", text).replace("'", '"')


def cache_value(build_dir, name):
    """A value from build_dir/CMakeCache.txt."""
    for line in (build_dir / "CMakeCache.txt").read_text().splitlines():
        key, _, value = line.partition("=")
        if key.split(":")[0] == name:
            return value
    raise KeyError(name)


def test_pip_install_into_a_fresh_venv(tmp_path, build_dir, cipg_exe):
    venv = tmp_path / "venv"
    # --without-pip: Debian's pip (python3-pip) is among the system site packages the venv sees, and
    # run by the venv's interpreter it installs into the venv; ensurepip would add 10 s
    run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", venv])
    python = venv / "bin" / "python"
    run([python, "-m", "pip", "install", "--no-build-isolation", "--no-index", "--no-cache-dir",
         "--disable-pip-version-check", ROOT], env=plain_environment(CIPG_BUILD_DIR=str(build_dir)))
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    probe = json.loads(run([python, "-c", PROBE], cwd=elsewhere, env=plain_environment()))
    site_packages = pathlib.Path(run([python, "-c", "import sysconfig; print(sysconfig.get_path('platlib'))"],
                                     env=plain_environment()).strip())
    assert pathlib.Path(probe["file"]).parent == site_packages / "cipg"  # the installed copy, not the sources
    version = cipg_version(cipg_exe)
    assert probe["version"] == probe["metadata_version"] == probe["build_version"] == version
    shown = run([python, "-m", "pip", "show", "cipg"], cwd=elsewhere, env=plain_environment())
    assert re.search(r"^Name: cipg$", shown, re.M) and re.search(rf"^Version: {re.escape(version)}$", shown, re.M)
    assert re.search(rf"^Location: {re.escape(str(site_packages))}$", shown, re.M)
    # pip's metadata (pyproject.toml) and cmake --install's (python/METADATA.in) say the same
    pip_fields = {k: sorted(map(requirement_text, v or [])) for k, v in probe["metadata"].items()}
    cmake_fields = cmake_metadata(build_dir)
    assert pip_fields == {k: sorted(map(requirement_text, cmake_fields.get(k, []))) for k in pip_fields}
    installed = {p.name for p in (site_packages / "cipg").iterdir() if p.name != "__pycache__"}
    assert {"__init__.py", "_build_info.py", "py.typed", "_core.pyi"} <= installed
    # setuptools' scratch folders went into the build tree, not the sources
    assert not list(ROOT.glob("*.egg-info")) and not list((ROOT / "python").glob("*.egg-info"))


def test_cmake_install_puts_the_package_where_the_interpreter_looks(tmp_path, build_dir):
    prefix = tmp_path / "prefix"
    run(["cmake", "--install", build_dir, "--component", "Python", "--prefix", prefix])
    (init,) = prefix.glob("**/cipg/__init__.py")
    site_dir = init.parent.parent
    # the folder is the interpreter's own: cmake/python_site_dir.py for the configured prefix
    spec = importlib.util.spec_from_file_location("python_site_dir", ROOT / "cmake" / "python_site_dir.py")
    helper = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(helper)
    configured = cache_value(build_dir, "CMAKE_INSTALL_PREFIX")
    expected, on_path = helper.site_dir(configured)
    if cache_value(build_dir, "CIPG_PYTHON_INSTALL_DIR") == "":
        assert site_dir.relative_to(prefix).as_posix() == expected
        if on_path:
            assert os.path.join(os.path.realpath(configured), expected) in map(os.path.realpath,
                                                                               site.getsitepackages())
    # RECORD lists exactly the installed files, so pip uninstall removes them all
    (info,) = site_dir.glob("cipg-*.dist-info")
    record = {line.split(",")[0] for line in (info / "RECORD").read_text().splitlines() if line}
    files = {p.relative_to(site_dir).as_posix() for p in site_dir.rglob("*") if p.is_file()}
    assert record == files
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    probe = json.loads(run([sys.executable, "-c", PROBE], cwd=elsewhere,
                           env=plain_environment(PYTHONPATH=str(site_dir))))
    assert pathlib.Path(probe["file"]).parent == site_dir / "cipg"
    assert probe["version"] == probe["metadata_version"]


def test_an_interpreter_without_numpy_is_told_which_one_to_use():
    # sys.modules["numpy"] = None makes `import numpy` fail, as in an interpreter without NumPy
    result = subprocess.run([sys.executable, "-c", "import sys; sys.modules['numpy'] = None; import cipg"],
                            capture_output=True, text=True)
    assert result.returncode != 0
    last = result.stderr.strip().splitlines()[-1]
    import cipg

    assert last.startswith("ImportError: cipg's extension module cannot be loaded by this interpreter")
    assert f"It was built for {cipg.BUILD_INFO.INTERPRETER}" in last and "-DPython3_EXECUTABLE=" in last
