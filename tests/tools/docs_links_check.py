#!/usr/bin/env python3
"""Every relative link and every repository path named in the project's Markdown exists.

    docs_links_check.py REPO_ROOT

Checks, in every *.md file of the repository (not build trees or run directories):
- Markdown links [text](target) whose target is not a URL or an anchor: the file, relative to
  the Markdown file's folder (an #anchor stripped);
- `code` spans that name a repository path (starting with docs/, tools/, models/, notebooks/,
  src/, tests/, bench/ or .ci/): the path relative to the root, unless it is a pattern (*, NAME,
  DIR, ..., <, {) or a file that a command or build makes (under runs/ or build/).
Exits 1 listing every miss as FILE:LINE: path.
"""
import os
import re
import sys

root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else ".")
skip_dirs = {"build", "runs", ".git", "node_modules"}
link = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
code = re.compile(r"`((?:docs|tools|models|notebooks|src|tests|bench|\.ci)/[^`\s]*)`")
pattern = re.compile(r"[*<{]|NAME|DIR|\.\.\.|KEY|RUN|FILE|PPPP")

missing = []
for base, dirs, files in os.walk(root):
    dirs[:] = [d for d in dirs if d not in skip_dirs and not d.startswith("build")]
    for f in files:
        if not f.endswith(".md"):
            continue
        path = os.path.join(base, f)
        with open(path, encoding="utf-8") as fh:
            for n, line in enumerate(fh, 1):
                for target in link.findall(line):
                    if re.match(r"^[a-z]+:", target) or target.startswith("#"):
                        continue
                    t = target.split("#")[0]
                    if t and not os.path.exists(os.path.join(base, t)):
                        missing.append(f"{os.path.relpath(path, root)}:{n}: link {target}")
                for p in code.findall(line):
                    p = p.rstrip(".,;:)")
                    if pattern.search(p):
                        continue
                    p = p.split(":")[0]  # FILE:FUNCTION references
                    if not os.path.exists(os.path.join(root, p)):
                        missing.append(f"{os.path.relpath(path, root)}:{n}: path {p}")
if missing:
    print("\n".join(missing))
    sys.exit(1)
print("every relative link and named path exists")
