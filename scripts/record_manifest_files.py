#!/usr/bin/env python3
"""Print the `files:` block of a data manifest for a folder: every file's
path (relative), size in bytes and sha256, sorted by path.

    scripts/record_manifest_files.py ../shared/data/thesis-demos > files.yaml
"""
import hashlib, os, sys

root = sys.argv[1]
rows = []
for dirpath, _, names in os.walk(root):
    for n in names:
        p = os.path.join(dirpath, n)
        rel = os.path.relpath(p, root)
        if rel == "README.md":
            continue
        with open(p, "rb") as f:
            data = f.read()
        rows.append((rel, len(data), hashlib.sha256(data).hexdigest()))
print("files:")
for rel, size, sha in sorted(rows):
    print(f"  - {{path: {rel}, size: {size}, sha256: {sha}}}")
