"""Session default: one numba thread per test process.

The test models are tiny (hundreds to a few thousand nodes), where a second thread costs more in barriers than it
gives, and the cores are used by the test processes instead (pytest-xdist, ``addopts`` in pyproject.toml) and by
the subprocesses the tests start. So unless the caller set
``NUMBA_NUM_THREADS``, it is 1 here, before numba is first imported (numba sizes its pool then, and re-reads the
variable at every compilation), and every subprocess inherits it. The thread tests that need two threads start a
subprocess with their own count (tests/solver/test_determinism.py).
"""

import os
import sys

if "numba" not in sys.modules:
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
