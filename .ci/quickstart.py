"""Print command line N (1 = set-up, 2 = tests) of the README's Quickstart block, so CI runs exactly what the README says."""
import re
import sys
from pathlib import Path

text = Path(__file__).resolve().parent.parent.joinpath("README.md").read_text()
section = text.split("## Quickstart", 1)[1]
block = re.search(r"```(?:sh|bash|shell)\n(.*?)```", section, re.S).group(1)
lines = [ln for ln in block.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
if len(lines) != 2:
    sys.exit(f"README Quickstart must hold exactly two command lines, found {len(lines)}")
print(lines[int(sys.argv[1]) - 1])
