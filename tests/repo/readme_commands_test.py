#!/usr/bin/python3
"""The README's first two ```sh blocks are one-line commands, and .ci/run calls the second."""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1])
readme = (root / "README.md").read_text()
blocks = re.findall(r"```sh\n(.*?)```", readme, flags=re.S)
assert len(blocks) >= 2, "README needs two ```sh blocks (set up + main job; tests)"
first, second = (b.strip() for b in blocks[:2])
for name, block in (("first", first), ("second", second)):
    assert "\n" not in block, f"README's {name} command must be one line: {block!r}"
ci = (root / ".ci" / "run").read_text()
ci_commands = [line.strip() for line in ci.splitlines()
               if line.strip() and not line.lstrip().startswith("#")]
assert second in ci_commands, f".ci/run must call the README's test command {second!r}"
for command in (first, second):
    script = command.split()[-1]
    assert (root / script).exists(), f"README command names a missing script: {script}"
print("README commands:", first, "|", second)
