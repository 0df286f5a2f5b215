#!/usr/bin/env python3
"""The generated-figures check catches a figure edited by hand (ctest eta.docs.hand_edited_figure_fails_the_check).

usage: check_results_tamper.py SOURCE_DIR WORK_DIR
Copies README.md, changes one digit inside its key-figures block, and requires
`scripts/results.py render --check` to fail on the copy and name the edited line; the unedited
copy must pass."""
import os
import re
import shutil
import subprocess
import sys

src, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
script = os.path.join(src, "scripts", "results.py")
clean = os.path.join(work, "README.md")
shutil.copy(os.path.join(src, "README.md"), clean)


def check(page):
    return subprocess.run([sys.executable, script, "render", "--check", page], capture_output=True, text=True)


r = check(clean)
if r.returncode != 0:
    sys.exit("FAIL: the unedited README does not pass the check:\n" + r.stdout[-2000:])
text = open(clean).read()
block = re.search(r"<!-- results:key-figures -->\n(.*?)<!-- /results:key-figures -->", text, re.S)
if not block or not re.search(r"\d", block.group(1)):
    sys.exit("FAIL: README.md has no key-figures block with a figure in it")
body = block.group(1)
i = re.search(r"\d", body).start()
edited_body = body[:i] + ("1" if body[i] != "1" else "2") + body[i + 1:]
edited_line = edited_body[edited_body.rfind("\n", 0, i) + 1:edited_body.find("\n", i)]
tampered = os.path.join(work, "tampered", "README.md")
os.makedirs(os.path.dirname(tampered), exist_ok=True)
with open(tampered, "w") as f:
    f.write(text[:block.start(1)] + edited_body + text[block.end(1):])
r = check(tampered)
if r.returncode == 0:
    sys.exit("FAIL: a figure edited by hand passed the check")
if ("-" + edited_line) not in r.stdout:
    sys.exit("FAIL: the check failed but did not show the edited line %r:\n%s" % (edited_line, r.stdout[-2000:]))
print("OK: the hand-edited line is caught:\n" + r.stdout)
