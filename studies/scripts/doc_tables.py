"""Generated tables in docs/*.md: each block

    <!-- generated: python studies/scripts/SCRIPT.py ARGS -->

    (the command's output)

    <!-- end generated -->

holds what its command prints. The command reads CSVs kept under docs/data/ (each table script's ``--save``
copies its inputs there from a study's output folder), so the block is rewritten from them:

    python studies/scripts/doc_tables.py          # rewrite every block of docs/*.md from its command
    python studies/scripts/doc_tables.py --check  # only list the blocks that differ (exit 1 if any)

Each script's ``render(argv)`` returns the text its ``main`` prints; it runs in-process from the repository
root. docs/results.md is not scanned: studies/scripts/atlas.py writes that page whole.
tests/report/test_generated_docs.py checks every block against its command.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import re
import shlex
import sys
from pathlib import Path
from types import ModuleType
from typing import NamedTuple

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
SKIP = ("results.md",)  # studies/scripts/atlas.py owns it
BLOCK = re.compile(
    r"^<!-- generated: python studies/scripts/(?P<script>\w+)\.py(?P<args>[^\n]*?) -->\n"
    r"(?P<body>.*?)^<!-- end generated -->$",
    re.MULTILINE | re.DOTALL,
)


class Block(NamedTuple):
    """One generated block: its doc, its command (script and arguments), its body and where the body is."""

    doc: Path
    script: str
    args: list[str]
    body: str
    span: tuple[int, int]

    @property
    def command(self) -> str:
        return shlex.join(["python", f"studies/scripts/{self.script}.py", *self.args])


def docs() -> list[Path]:
    return [p for p in sorted(DOCS.glob("*.md")) if p.name not in SKIP]


def blocks(doc: Path) -> list[Block]:
    text = doc.read_text()
    return [Block(doc, m["script"], shlex.split(m["args"]), m["body"], m.span("body")) for m in BLOCK.finditer(text)]


def _script(name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(f"doc_tables_{name}", ROOT / "studies" / "scripts" / f"{name}.py")
    if spec is None or spec.loader is None:
        raise FileNotFoundError(f"studies/scripts/{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def render(block: Block) -> str:
    """The block's body as its command gives it: a blank line, the output, a blank line."""
    with contextlib.chdir(ROOT):
        out = _script(block.script).render(block.args)
    return f"\n{out}\n\n"


def refresh(doc: Path, check: bool = False) -> list[Block]:
    """Rewrite DOC's blocks from their commands (only compare with check); return the blocks that differed."""
    text = doc.read_text()
    stale, pieces, at = [], [], 0
    for b in blocks(doc):
        new = render(b)
        if new != b.body:
            stale.append(b)
        pieces += [text[at : b.span[0]], new]
        at = b.span[1]
    if stale and not check:
        doc.write_text("".join([*pieces, text[at:]]))
    return stale


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only list the blocks that differ; exit 1 if any")
    args = ap.parse_args(argv)
    stale = [b for doc in docs() for b in refresh(doc, args.check)]
    for b in stale:
        print(f"{b.doc.relative_to(ROOT)}: {'differs' if args.check else 'rewrote'}: {b.command}")
    return 1 if args.check and stale else 0


if __name__ == "__main__":
    sys.exit(main())
