"""The compiled warpkit module, found once: the copy bundled in the add-on's `lib/` folder
(the installable zip carries it), else whatever `import warpkit` finds (PYTHONPATH, a venv).
Every deformation the add-on shows comes from it; nothing here computes geometry."""

import os
import sys

_LIB = os.path.join(os.path.dirname(os.path.abspath(__file__)), "lib")
if os.path.isdir(_LIB) and _LIB not in sys.path:
    sys.path.insert(0, _LIB)

try:
    import warpkit  # noqa: E402
    IMPORT_ERROR = None
except ImportError as e:  # the add-on still registers and says why every operator fails
    warpkit = None
    IMPORT_ERROR = f"the warpkit module cannot be imported: {e}"


class ModuleMissing(RuntimeError):
    pass


def module():
    if warpkit is None:
        raise ModuleMissing(IMPORT_ERROR)
    return warpkit


def input_error_types():
    """The exception types an operator turns into an error report (besides SetupError)."""
    if warpkit is None:
        return (ModuleMissing,)
    return (warpkit.InputError, ValueError, TypeError, ModuleMissing)
