"""``python -m pdfail``: the same as the ``pdfail`` console script."""

import sys

from .cli import main

sys.exit(main())
