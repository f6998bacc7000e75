#!/usr/bin/env python3
"""Lists the functions in C++ sources that run longer than a limit.

A function here is a brace block, outside any other function, whose text before the brace
is a name followed by a parameter list (not a control statement, class, namespace, lambda
or initializer). Comments and literals are blanked first; preprocessor lines are ignored.
Its length runs from the first line of its signature to its closing brace.

A long function may stay long when the comment just above its signature has a line that
starts `// Long:` and gives the reason; such functions are listed as excused, not failures.

  function_lengths.py [--limit N] [--check] PATH...   (directories are searched for .cpp/.h)

With --check the exit status is 1 when an unexcused function is over the limit.
"""
import argparse
import pathlib
import re
import sys

NOT_FUNCTIONS = re.compile(
    r"^(if|for|while|switch|catch|do|else|namespace|class|struct|union|enum|extern|return)\b")
NAME = re.compile(r"([A-Za-z_][\w:~]*(?:operator\S*)?)\s*\($")


def code_only(text):
    """The text with comments, string and character literals blanked out."""
    out, i, n = [], 0, len(text)
    while i < n:
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text[i] in "\"'":
            quote, j = text[i], i + 1
            while j < n and text[j] != quote and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (min(j + 1, n) - i))
            i = j + 1
        else:
            out.append(text[i])
            i += 1
    return "".join(out)


def function_name(head):
    """The name of a function whose signature (everything before its body's brace) is head,
    or None when the brace opens something else (a class, a control statement, a lambda, an
    initializer)."""
    head = head.strip()
    if not head.endswith(")") and not re.search(r"\)\s*(const|noexcept|override|final|"
                                                  r"->[^;{}]*|\s)*$", head):
        return None
    # A constructor's member initializers: the signature is what precedes the first
    # top-level ':' that follows a ')'.
    depth, cut = 0, len(head)
    for k, ch in enumerate(head):
        depth += ch in "(<[" and 1 or 0
        depth -= ch in ")>]" and 1 or 0
        if ch == ":" and depth == 0 and head[k - 1:k + 2].count(":") == 1 and ")" in head[:k]:
            cut = k
            break
    signature = head[:cut].strip()
    depth, open_at = 0, None
    for k in range(len(signature) - 1, -1, -1):
        depth += signature[k] == ")"
        depth -= signature[k] == "("
        if depth == 0 and signature[k] == "(":
            open_at = k
            break
    if open_at is None:
        return None
    before = signature[:open_at].rstrip()
    if NOT_FUNCTIONS.match(before) or before.endswith(("]", "=", ",", "(", "return")):
        return None
    name = NAME.search(before + "(")
    if not name or name.group(1) in ("if", "for", "while", "switch", "catch", "sizeof",
                                     "decltype", "__attribute__"):
        return None
    return name.group(1)


def excused(lines, first):
    """Whether the comment block just above line `first` (1-based) has a `// Long:` line."""
    k = first - 2
    while k >= 0 and lines[k].strip().startswith("//"):
        if lines[k].strip().startswith("// Long:"):
            return True
        k -= 1
    return False


def functions(path):
    """(lines, first line, name, excused) of each function body in the file."""
    raw = path.read_text(errors="replace")
    lines = raw.splitlines()
    code = code_only(raw)
    found, stack, head, line = [], [], [], 1
    statement_start = 1
    for ch in code:
        if ch == "{":
            text = "".join(head)
            name = function_name(text) if not any(s[0] for s in stack) else None
            stack.append((name, statement_start, line))
            head = []
        elif ch == "}":
            if stack:
                name, first, _ = stack.pop()
                if name:
                    found.append((line - first + 1, first, name, excused(lines, first)))
            head = []
        elif ch == ";":
            head = []
        else:
            if not head and not ch.isspace():
                statement_start = line
            if head or not ch.isspace():
                head.append(ch)
        if ch == "\n":
            line += 1
            if head and "".join(head).lstrip().startswith("#"):
                head = []
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--limit", type=int, default=80)
    parser.add_argument("--check", action="store_true")
    parser.add_argument("paths", nargs="+")
    args = parser.parse_args()
    files = []
    for p in map(pathlib.Path, args.paths):
        files += sorted(p.rglob("*.cpp")) + sorted(p.rglob("*.h")) if p.is_dir() else [p]
    failures = 0
    for f in files:
        for length, line, name, excused in functions(f):
            if length > args.limit:
                state = "excused" if excused else "too long"
                failures += 0 if excused else 1
                print(f"{f}:{line}: {name}: {length} lines ({state})")
    if args.check and failures:
        print(f"{failures} function(s) over {args.limit} lines without a `// Long:` reason",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
