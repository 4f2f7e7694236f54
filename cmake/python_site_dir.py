"""Prints where `cmake --install` should put the Python package cipg, relative to an install prefix,
as the interpreter running this script sees it (cmake/CipgPython.cmake runs it at configure time).

Usage: python3 python_site_dir.py PREFIX

Output: two lines, the folder relative to PREFIX and "on_path" or "off_path". The folder is the
first of the interpreter's own site-packages folders (site.getsitepackages(), which a virtual
environment and Debian's patched interpreter both answer for themselves) that lies under
PREFIX/lib: e.g. lib/python3.11/dist-packages for Debian's /usr/bin/python3 and the default prefix
/usr/local, lib/python3/dist-packages for the prefix /usr, lib/python3.11/site-packages for a
virtual environment's interpreter and that environment as prefix. "on_path": that interpreter
imports from there without PYTHONPATH. When no site folder lies under the prefix, the
interpreter's posix_prefix layout (lib/pythonX.Y/site-packages) is printed with "off_path".
"""

import os
import site
import sys
import sysconfig


def site_dir(prefix):
    """(folder relative to prefix, True if the interpreter reads it) for an install under prefix."""
    prefix = os.path.realpath(prefix)
    for folder in site.getsitepackages():
        relative = os.path.relpath(os.path.realpath(folder), prefix)
        if relative.split(os.sep)[0] == "lib":
            return relative.replace(os.sep, "/"), True
    fallback = sysconfig.get_path("platlib", "posix_prefix", vars={"base": prefix, "platbase": prefix})
    return os.path.relpath(fallback, prefix).replace(os.sep, "/"), False


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python3 python_site_dir.py PREFIX")
    folder, on_path = site_dir(sys.argv[1])
    print(folder)
    print("on_path" if on_path else "off_path")
