#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Checks the relative links of README.md and docs/**/*.md: the file (or folder) must
exist, and a #anchor into a Markdown file must name one of its headings (GitHub's slugs).
Links inside fenced code blocks and to http(s)/mailto are skipped.
Usage: scripts/check-doc-links.py [ROOT]   (exit 0: all resolve; 1: broken links listed)"""
import pathlib
import re
import sys

LINK = re.compile(r'(?<!\!)\[[^\]]*\]\(([^)\s]+)(?:\s+"[^"]*")?\)|!\[[^\]]*\]\(([^)\s]+)\)')


def strip_code(text):
    out, fenced = [], False
    for line in text.split('\n'):
        if line.lstrip().startswith('```'):
            fenced = not fenced
            out.append('')
            continue
        out.append('' if fenced else re.sub(r'`[^`]*`', '', line))
    return out


def slugs(md):
    seen, result = {}, set()
    fenced = False
    for line in md.read_text(encoding='utf-8').split('\n'):
        if line.lstrip().startswith('```'):
            fenced = not fenced
        if fenced or not line.startswith('#'):
            continue
        m = re.match(r'#+\s+(.*)', line)
        if not m:
            continue
        s = m.group(1).strip().lower()
        s = re.sub(r'[^\w\- ]', '', s).replace(' ', '-')
        n = seen.get(s, 0)
        seen[s] = n + 1
        result.add(s if n == 0 else f'{s}-{n}')
    return result


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else '.').resolve()
    files = [root / 'README.md'] + sorted((root / 'docs').rglob('*.md'))
    broken = 0
    for f in files:
        for no, line in enumerate(strip_code(f.read_text(encoding='utf-8')), 1):
            for m in LINK.finditer(line):
                target = m.group(1) or m.group(2)
                if re.match(r'[a-z]+:', target):
                    continue
                path, _, anchor = target.partition('#')
                dest = (f.parent / path).resolve() if path else f
                if not dest.exists():
                    print(f'{f.relative_to(root)}:{no}: {target}: no such file')
                    broken += 1
                elif anchor and dest.suffix == '.md' and anchor not in slugs(dest):
                    print(f'{f.relative_to(root)}:{no}: {target}: no heading #{anchor} in {dest.relative_to(root)}')
                    broken += 1
    print(f'{len(files)} files, {broken} broken link(s)')
    return 1 if broken else 0


if __name__ == '__main__':
    sys.exit(main())
