#!/usr/bin/env python3
"""Rewrites every quoted number of README.md and docs/*.md from the generated files.

A quoted number is a markdown link into docs/generated/ ("[786 [716, 838]](generated/paper-seed1.md#key)");
its text becomes the value the generated file holds under that key. scripts/generate_docs.sh runs
this after regenerating the files; tests/test_quoted_numbers.cc checks that the text and the value
agree. Prints each quote it changed; exit 2 when a link names a file or key that does not exist.
"""
import os
import re
import sys

ROW = re.compile(r'\| <a id="([^"]+)"></a>`[^`]*` \| ([^|]*) \|')
LINK = re.compile(r'\[((?:[^\[\]]|\[[^\[\]]*\])*)\]\(([^)#\s]*generated/[^)#\s]+\.md)#([^)\s]+)\)')


def generated_values(path):
    with open(path, encoding="utf-8") as f:
        return {m.group(1): m.group(2).rstrip() for m in ROW.finditer(f.read())}


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    docs = [os.path.join(root, "README.md")]
    docs += sorted(os.path.join(root, "docs", n) for n in os.listdir(os.path.join(root, "docs")) if n.endswith(".md"))
    cache, missing = {}, 0
    for doc in docs:
        with open(doc, encoding="utf-8") as f:
            text = f.read()

        def replace(m):
            nonlocal missing
            target = os.path.normpath(os.path.join(os.path.dirname(doc), m.group(2)))
            if target not in cache:
                cache[target] = generated_values(target) if os.path.exists(target) else None
            values = cache[target]
            if values is None or m.group(3) not in values:
                print(f"{os.path.relpath(doc, root)}: no key {m.group(3)} in {m.group(2)}", file=sys.stderr)
                missing += 1
                return m.group(0)
            value = values[m.group(3)]
            if value != m.group(1):
                print(f"{os.path.relpath(doc, root)}: {m.group(3)}: '{m.group(1)}' -> '{value}'")
            return f"[{value}]({m.group(2)}#{m.group(3)})"

        new = LINK.sub(replace, text)
        if new != text:
            with open(doc, "w", encoding="utf-8") as f:
                f.write(new)
    return 2 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
