"""Gymnasium if it is importable (and not disabled by CIPG_NO_GYMNASIUM=1), else None.

Every other module takes Gymnasium's base classes and spaces from here, so the package has one
switch between "real gymnasium.Env subclasses" and "the same API without Gymnasium".
"""

import os

gymnasium = None
if os.environ.get("CIPG_NO_GYMNASIUM", "") not in ("1", "true", "yes"):
    try:
        import gymnasium  # noqa: F401  (re-exported)
    except ImportError:
        gymnasium = None
