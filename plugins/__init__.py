"""pdfail's built-in failure criteria, each a plugin that uses only the public API (import name ``pdfail_plugins``)."""
