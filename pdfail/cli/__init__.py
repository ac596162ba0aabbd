"""The ``pdfail`` command line (console script ``pdfail = pdfail.cli:main``)."""

from .main import build_parser, main

__all__ = ["build_parser", "main"]
