#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The house rules on size: no public header over 500 lines, no function over 80 lines
outside tests. Prints every violation and exits 1 when there is one.

usage: scripts/check-code-size.py [--max-header-lines N] [--max-function-lines N] [ROOT]

Functions are found by brace matching on the source with comments, strings and character
literals removed: a '{' at namespace or class scope whose statement ends in ')' (optionally
followed by qualifiers, a trailing return type or a constructor's initialiser list) opens a
function body; its length is counted from the line of the function's name to the closing
brace. Lambdas and local classes count as part of the function that holds them.
"""
import argparse
import pathlib
import re
import sys

SOURCE_DIRS = ("include", "src", "apps")
EXTENSIONS = {".hpp", ".cpp", ".h", ".cc"}


def strip_code(text: str) -> str:
    """Comments, string and character literals and preprocessor lines replaced by spaces
    (newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == 'R' and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == '_')):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if m:
                end = text.find(")" + m.group(1) + '"', i)
                end = n if end < 0 else end + len(m.group(1)) + 2
                out.append(re.sub(r"[^\n]", " ", text[i:end]))
                i = end
            else:
                out.append(c)
                i += 1
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # digit separator 1'000
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (min(j + 1, n) - i))
            i = j + 1
        else:
            out.append(c)
            i += 1
    code = "".join(out)
    # Preprocessor lines (with their continuations) are no statements.
    return re.sub(r"(?m)^[ \t]*#(?:[^\n]*\\\n)*[^\n]*", lambda m: re.sub(r"[^\n]", " ", m.group(0)), code)


FUNCTION_TAIL = re.compile(
    r"\)\s*(const|noexcept(\s*\([^)]*\))?|override|final|mutable|&&?|->[^{;]*|\s)*"
    r"(:\s*[^{;]*)?$", re.S)
NOT_FUNCTION_HEAD = re.compile(r"(^|[\s;{}])(if|for|while|switch|catch|do|else)\s*(\(|$)")


def classify(statement: str) -> str:
    s = statement.strip()
    if re.match(r"^(inline\s+)?namespace\b", s) or s.startswith("extern \"") or s == "extern":
        return "namespace"
    if re.search(r"(^|\s)(class|struct|union|enum)(\s+class)?\b[^()]*$", s) or re.search(
            r"(^|\s)(class|struct|union)\s+\w+[^=]*:\s*(public|private|protected)?[\w:<>, ]*$", s):
        return "class"
    if s.endswith("=") or re.search(r"=\s*$", s) or not s:
        return "other"
    if FUNCTION_TAIL.search(s) and not NOT_FUNCTION_HEAD.search(s.split("(")[0] + "("):
        return "function"
    return "other"


def functions(code: str):
    """(name, first line, last line) of every function body at namespace/class scope."""
    stack = []  # kinds of the open braces
    last_break = 0  # index after the last ';', '{' or '}' at the current level
    starts = []
    found = []
    parens = 0  # braces inside parentheses (default arguments, lambdas in calls) are not scopes
    for i, c in enumerate(code):
        if c in "()":
            parens += 1 if c == "(" else -1
            continue
        if parens > 0 and (not stack or stack[-1] in ("namespace", "class")):
            continue
        if c == "{":
            kind = "other"
            if not stack or stack[-1] in ("namespace", "class"):
                head = code[last_break:i]
                # template<...> heads and access specifiers belong to the statement
                head = re.sub(r"\b(public|private|protected)\s*:", " ", head)
                kind = classify(head)
                if kind == "function":
                    name_m = re.search(r"([~\w:]+(operator\s*[^\s(]+)?)\s*\(", head)
                    first = code.count("\n", 0, last_break + len(head) - len(head.lstrip())) + 1
                    starts.append((name_m.group(1) if name_m else "?", first, len(stack)))
            elif stack[-1] in ("function", "inner"):
                kind = "inner"
            stack.append(kind)
            last_break = i + 1
        elif c == "}":
            if stack:
                kind = stack.pop()
                if kind == "function" and starts and starts[-1][2] == len(stack):
                    name, first, _ = starts.pop()
                    found.append((name, first, code.count("\n", 0, i) + 1))
            last_break = i + 1
        elif c == ";" and (not stack or stack[-1] in ("namespace", "class")):
            last_break = i + 1
    return found


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max-header-lines", type=int, default=500)
    ap.add_argument("--max-function-lines", type=int, default=80)
    ap.add_argument("root", nargs="?", default=pathlib.Path(__file__).resolve().parent.parent)
    a = ap.parse_args()
    root = pathlib.Path(a.root)
    problems = []
    for d in SOURCE_DIRS:
        for p in sorted((root / d).rglob("*")):
            if p.suffix not in EXTENSIONS or not p.is_file():
                continue
            rel = p.relative_to(root)
            text = p.read_text(encoding="utf-8", errors="replace")
            lines = text.count("\n") + (0 if text.endswith("\n") else 1)
            if d == "include" and lines > a.max_header_lines:
                problems.append(f"{rel}: {lines} lines (headers: at most {a.max_header_lines})")
            for name, first, last in functions(strip_code(text)):
                length = last - first + 1
                if length > a.max_function_lines:
                    problems.append(f"{rel}:{first}: {name}() is {length} lines (at most {a.max_function_lines})")
    for p in problems:
        print(p)
    print(f"check-code-size: {len(problems)} problem(s)" if problems else "check-code-size: ok")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
