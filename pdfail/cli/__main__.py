"""``python -m pdfail.cli``: the same as the ``pdfail`` console script."""

import sys

from .main import main

sys.exit(main())
