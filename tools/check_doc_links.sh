#!/bin/bash
# Fails when a doc, script or source comment cites a repository path that does
# not exist: docs that point at files kept elsewhere (a design note, a shared
# folder beside the repository) send readers nowhere. Checked: every tracked
# text file but data/ and docs/results/ (meshes and measured rows, no prose).
# A cited path is a token starting with docs/, data/, tools/, lib/, tests/,
# apps/, glsl/, cmake/ or .ci/ (optionally after ../), or any token ending in
# .md; it must be a tracked file or folder (what a clean clone has), relative
# to the repository root or to the citing file's folder (Markdown links are
# relative to their file). Braces expand (glsl/surface.{vert,frag} is two
# paths); a token cut short by a placeholder or glob (docs/results/<machine>/,
# data/scenes/*.json, docs/scenes-$slug.md) only needs its folder.
# Usage: tools/check_doc_links.sh  (from anywhere inside the repository)
set -euo pipefail
root=$(git -C "$(dirname "$0")" rev-parse --show-toplevel)
cd "$root"
git ls-files -z | /usr/bin/python3 -c '
import os, re, sys

text_ext = (".md", ".cpp", ".hpp", ".h", ".glsl", ".comp", ".vert", ".frag", ".geom",
            ".sh", ".cmake", ".in", ".txt", ".gnuplot", ".map")
part = r"(?:[\w./+-]|\{[\w.,+-]+\})"
prefix = r"(?:\.\./)*(?:docs|data|tools|lib|tests|apps|glsl|cmake|\.ci)/" + part + "*"
markdown = r"(?:\.\./)*" + part + r"*\w\.md\b"
# Not preceded by a path character or a shell variable: "github.com/x/docs/a",
# "build/tests/x" and "$slug.md" are not citations of this repository.
token = re.compile(r"(?<![\w./$}-])(?:" + prefix + "|" + markdown + ")")
placeholder = ("<", "*", "$", "[")

def expand(path):
    brace = re.search(r"\{([^}]*)\}", path)
    if not brace:
        return [path]
    return [p for alt in brace.group(1).split(",")
            for p in expand(path[:brace.start()] + alt + path[brace.end():])]

names = [n for n in sys.stdin.read().split("\0") if n]
tracked = set(names)
for n in names:
    while "/" in n:
        n = n.rsplit("/", 1)[0]
        tracked.add(n)
tracked.add(".")

def exists(path, folder):
    for base in ("", folder):
        if os.path.normpath(os.path.join(base, path)) in tracked:
            return True
    return False

bad = []
for name in names:
    # Removed in the working tree but not yet in the index: nothing to read.
    if name.startswith(("data/", "docs/results/")) or not os.path.isfile(name):
        continue
    base = os.path.basename(name)
    if not (name.endswith(text_ext) or base == "CMakeLists.txt" or name.startswith(".ci/")):
        continue
    with open(name, encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, 1):
            for match in token.finditer(line):
                cited = match.group(0).rstrip(".")
                if line[match.end():match.end() + 1] in placeholder:
                    cited = cited[:cited.rfind("/") + 1] or "."
                for path in expand(cited):
                    if not exists(path, os.path.dirname(name)):
                        bad.append(f"{name}:{number}: {path}")
for line in bad:
    print(line)
sys.stdout.flush()
if bad:
    print(f"check_doc_links: {len(bad)} cited path(s) not in the repository", file=sys.stderr)
    sys.exit(1)
print("check_doc_links: every cited path exists")
'
