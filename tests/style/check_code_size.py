#!/usr/bin/env python3
"""Fails when a C++ source file is over 600 lines or a function body over 120 lines (issue 13 item 3).

Debian 12 does not package lizard, so this is a small checker written for snell's style: comments, string,
character and raw-string literals and preprocessor lines are blanked out, then braces are matched. A `{` at
namespace or class scope opens a function when the text before it (since the last `;`, `{` or `}` there) ends with
`)` plus optional qualifiers (`const`, `noexcept`, `override`, a trailing return type), or is a constructor's
member-initializer list; lambdas and local classes count as part of the function they are written in. A
function's length is lizard's: from the first line of its declaration to its closing brace, both included.

Usage: check_code_size.py [--max-file-lines N] [--max-function-lines N] ROOT DIR...   (checks ROOT/DIR/**)
       check_code_size.py --self-test
"""
import argparse
import os
import re
import sys
import tempfile

SUFFIXES = (".cpp", ".cc", ".cxx", ".h", ".hpp", ".inl")

# What may follow a parameter list's `)` before the body's `{` (function qualifiers, trailing return type).
_QUALIFIED_CLOSE = re.compile(
    r"\)\s*(?:(?:const|volatile|noexcept(?:\s*\([^()]*\))?|override|final|mutable|&&|&|throw\s*\(\s*\))\s*)*"
    r"(?:->\s*[^;{}()]+)?$")
_NAMESPACE = re.compile(r'(?:^|\s)(?:inline\s+)?namespace\b|^\s*extern\s*"\s*"\s*$')
_CLASS = re.compile(r"(?:^|[\s>])(?:class|struct|union|enum)\b")
_CTOR_INIT = re.compile(r"\)\s*(?:noexcept\s*)?:\s*[A-Za-z_]")


def strip_code(text):
    """Returns `text` with comments, literals and preprocessor lines replaced by spaces; newlines are kept."""
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c in " \t":
            out.append(c)
            i += 1
            continue
        if line_start and c == "#":  # preprocessor directive, with its continuation lines
            while i < n and text[i] != "\n":
                if text[i] == "\\" and i + 1 < n and text[i + 1] == "\n":
                    out.append("  \n")
                    i += 2
                    continue
                out.append(" ")
                i += 1
            continue
        line_start = False
        if c == "\n":
            out.append(c)
            line_start = True
            i += 1
        elif text.startswith("//", i):
            while i < n and text[i] != "\n":
                out.append(" ")
                i += 1
        elif text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            out.append(re.sub(r"[^\n]", " ", text[i:end]))
            i = end
        elif c == "R" and i + 1 < n and text[i + 1] == '"' and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")
                                                             or text[i - 1] in "uUL8"):
            paren = text.find("(", i + 2)
            delim = text[i + 2:paren]
            end = text.find(")" + delim + '"', paren)
            end = n if end < 0 else end + len(delim) + 2
            out.append('""' + re.sub(r"[^\n]", " ", text[i + 2:end - 1]) if end > i + 2 else "")
            i = end
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isdigit() and i + 1 < n and text[i + 1].isalnum():
                out.append(" ")  # digit separator: 1'000
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(c + " " * (min(j, n) - i - 1) + (c if j < n else ""))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(text):
    """Yields (name, first line, last line) of every function body in C++ source `text` (lines from 1)."""
    code = strip_code(text)
    stack = []           # per open brace: "namespace", "class", "function", "other"
    header = []          # characters since the last ; { } at the current non-function scope
    header_start = None  # offset of the header's first non-space character
    fn_open = None       # (name, first line) of the function whose body is open
    line = 1
    for pos, ch in enumerate(code):
        if ch == "\n":
            line += 1
        in_function = "function" in stack
        if in_function:
            if ch == "{":
                stack.append("other")
            elif ch == "}":
                kind = stack.pop()
                if kind == "function":
                    yield fn_open[0], fn_open[1], line
                    header, header_start = [], None
            continue
        if ch == "{":
            h = "".join(header).strip()
            h_flat = re.sub(r"\s+", " ", h)
            if _NAMESPACE.search(h_flat) and "(" not in h_flat:
                stack.append("namespace")
            elif _QUALIFIED_CLOSE.search(h_flat) or (_CTOR_INIT.search(h_flat) and h_flat.endswith("}")):
                name = re.findall(r"([~A-Za-z_][\w:~<>,]*(?:\s*operator\s*[^\s(]+)?)\s*\(", h_flat)
                name = name[0] if name else "?"
                if name.startswith("TEST"):  # gtest: name the test, TEST(Suite, Name)
                    name = h_flat[h_flat.find(name):h_flat.find(")") + 1]
                first = line - code.count("\n", header_start, pos) if header_start is not None else line
                fn_open = (name, first)
                stack.append("function")
                continue
            elif _CLASS.search(h_flat) and "=" not in h_flat and "(" not in h_flat:
                stack.append("class")
            else:
                stack.append("other")  # an initializer, or a member-initializer brace: the header goes on
                header.append("{")
                continue
            header, header_start = [], None
        elif ch == "}":
            kind = stack.pop() if stack else "other"
            if kind == "other":
                header.append("}")
                continue
            header, header_start = [], None
        elif ch == ";" and (not stack or stack[-1] != "other"):
            header, header_start = [], None
        else:
            if header_start is None and not ch.isspace():
                header_start = pos
            if header_start is not None:
                header.append(ch)
            # An access specifier ends the header before it.
            if ch == ":" and re.search(r"\b(?:public|private|protected)\s*:$", "".join(header)):
                header, header_start = [], None


def check(root, dirs, max_file, max_function):
    problems = []
    for d in dirs:
        for base, subdirs, files in os.walk(os.path.join(root, d)):
            subdirs.sort()
            for f in sorted(files):
                if not f.endswith(SUFFIXES):
                    continue
                path = os.path.join(base, f)
                rel = os.path.relpath(path, root)
                with open(path, encoding="utf-8", errors="replace") as fh:
                    text = fh.read()
                lines = text.count("\n") + (0 if text.endswith("\n") or not text else 1)
                if lines > max_file:
                    problems.append(f"{rel}: {lines} lines (at most {max_file} per file)")
                for name, first, last in functions(text):
                    if last - first + 1 > max_function:
                        problems.append(f"{rel}:{first}: function {name} is {last - first + 1} lines "
                                        f"(at most {max_function})")
    return problems


def self_test():
    """The checker against constructed files: it must catch a 121-line function and a 601-line file, pass 120 and
    600, and not be fooled by braces in comments, literals, raw strings, initializers or lambdas."""
    def body(n_lines):  # a function of exactly n_lines lines, first line the signature, last the closing brace
        return "int f(int a) {\n" + "    a += 1;\n" * (n_lines - 2) + "}\n"

    cases = {
        "fn120.cpp": (body(120), 0),
        "fn121.cpp": (body(121), 1),
        "file600.cpp": ("int x;\n" * 600, 0),
        "file601.cpp": ("int x;\n" * 601, 1),
        # braces hidden in comments and literals, a lambda, a local struct, an initializer list at namespace scope
        "tricky.cpp": ("namespace a {\nconst int k[] = {1, 2};\nstruct S {\n    int g() const { return 1; }\n"
                       "    S() : m{1}, n(2) {\n    }\n    int m, n;\n};\n"
                       + "int h() {\n    auto l = [](int v) { return v; };\n    struct L { int q; };\n"
                       + "    // }}}\n    const char* s = \"{{\";\n    char c = '{';\n"
                       + "    const char* r = R\"x({{{)x\";\n" + "    l(1);\n" * 105 + "    return 0;\n}\n"
                       + "} // namespace a\n", 0),
        "tricky121.cpp": ("namespace a {\nstruct S {\n    S() : m{1} {\n" + "        m += 1;\n" * 119
                          + "    }\n    int m;\n};\n}\n", 1),
        "gtest.cpp": ("TEST(Suite, Name) {\n" + "    EXPECT_TRUE(true);\n" * 119 + "}\n", 1),
        "trailing.cpp": ("auto f() -> int {\n" + "    int a = 0;\n" * 119 + "}\n", 1),
    }
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        os.makedirs(os.path.join(tmp, "src"))
        for name, (text, expected) in cases.items():
            with open(os.path.join(tmp, "src", name), "w") as fh:
                fh.write(text)
        for name, (text, expected) in cases.items():
            found = [p for p in check(tmp, ["src"], 600, 120) if p.startswith(os.path.join("src", name) + ":")]
            if len(found) != expected:
                failures.append(f"{name}: expected {expected} problem(s), found {found}")
        spans = {n: (l1, l2) for n, l1, l2 in functions(cases["tricky.cpp"][0])}
        if set(spans) != {"g", "S", "h"} or spans["h"] != (9, 122):
            failures.append(f"tricky.cpp: functions {spans}, expected g, S and h at lines 9-122")
    for f in failures:
        print("self-test: " + f)
    print("self-test: " + ("FAILED" if failures else f"all {len(cases)} cases pass"))
    return 1 if failures else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-file-lines", type=int, default=600)
    parser.add_argument("--max-function-lines", type=int, default=120)
    parser.add_argument("--self-test", action="store_true")
    parser.add_argument("root", nargs="?")
    parser.add_argument("dirs", nargs="*")
    args = parser.parse_args()
    if args.self_test:
        return self_test()
    if not args.root or not args.dirs:
        parser.error("ROOT and at least one DIR are needed")
    problems = check(args.root, args.dirs, args.max_file_lines, args.max_function_lines)
    for p in problems:
        print(p)
    print(f"check_code_size: {len(problems)} problem(s) in {', '.join(args.dirs)} "
          f"(files at most {args.max_file_lines} lines, functions at most {args.max_function_lines})")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
