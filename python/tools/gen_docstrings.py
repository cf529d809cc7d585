#!/usr/bin/env python3
"""Generates the docstrings of the Python module from the C++ headers.

Reads the `///` (leading) and `///<` (trailing) comments of include/asvp/**/*.hpp and writes a
C++ header of string constants, one per declaration ("" when it has no comment), named after the declaration's
scope with the `asvp` namespace left out and `::` / `.` written as `__`:

    PlannerParams__v_max      <- double v_max = 20.0;  ///< Highest longitudinal speed [m/s].
    data__Snapshot__s_offset  <- asvp::data::Snapshot::s_offset
    Status__kSuccess          <- enumerator kSuccess of enum class Status

The bindings refer to these constants, so a renamed C++ member fails the build instead of
leaving a stale docstring behind. Overloads with different comments are joined by newlines.
Run by CMake (python/CMakeLists.txt) whenever a header changes.

Usage: gen_docstrings.py OUTPUT.hpp HEADER.hpp [HEADER.hpp ...]
       gen_docstrings.py --json OUTPUT.json HEADER.hpp [...]   (the documented entries as JSON)
"""

from __future__ import annotations

import json
import re
import sys
from dataclasses import dataclass, field

# ----------------------------------------------------------------------------- tokenizer


@dataclass
class Token:
    kind: str  # "id", "num", "punct", "str", "lead", "trail"
    text: str
    line: int


_PUNCT2 = ("::", "->", "[[", "]]", "==", "!=", "<=", ">=", "&&", "||", "<<")


def tokenize(src: str) -> list[Token]:
    toks: list[Token] = []
    i, n, line = 0, len(src), 1
    at_line_start = True
    while i < n:
        c = src[i]
        if c == "\n":
            line += 1
            i += 1
            at_line_start = True
            continue
        if c in " \t\r\f\v":
            i += 1
            continue
        if c == "#" and at_line_start:  # preprocessor line (with continuations)
            while i < n and src[i] != "\n":
                if src[i] == "\\" and i + 1 < n and src[i + 1] == "\n":
                    i += 2
                    line += 1
                    continue
                i += 1
            continue
        at_line_start = False
        if src.startswith("//", i):
            end = src.find("\n", i)
            end = n if end < 0 else end
            body = src[i:end]
            if body.startswith("///<"):
                toks.append(Token("trail", _strip_comment(body[4:]), line))
            elif body.startswith("///") and not body.startswith("////"):
                toks.append(Token("lead", _strip_comment(body[3:]), line))
            i = end
            continue
        if src.startswith("/*", i):
            end = src.find("*/", i + 2)
            end = n if end < 0 else end + 2
            line += src.count("\n", i, end)
            i = end
            continue
        if c == '"' or c == "'":
            j = i + 1
            while j < n and src[j] != c:
                j += 2 if src[j] == "\\" else 1
            toks.append(Token("str", src[i:j + 1], line))
            i = j + 1
            continue
        if c.isalpha() or c == "_":
            j = i + 1
            while j < n and (src[j].isalnum() or src[j] == "_"):
                j += 1
            toks.append(Token("id", src[i:j], line))
            i = j
            continue
        if c.isdigit() or (c == "." and i + 1 < n and src[i + 1].isdigit()):
            j = i + 1
            while j < n and (src[j].isalnum() or src[j] in "._'" or (src[j] in "+-" and src[j - 1] in "eEpP")):
                j += 1
            toks.append(Token("num", src[i:j], line))
            i = j
            continue
        two = src[i:i + 2]
        if two in _PUNCT2:
            toks.append(Token("punct", two, line))
            i += 2
            continue
        toks.append(Token("punct", c, line))
        i += 1
    return toks


def _strip_comment(text: str) -> str:
    # One leading space is the comment's separator; further indentation is kept (code examples).
    text = text.rstrip()
    return text[1:] if text.startswith(" ") else text


# ----------------------------------------------------------------------------- parser

_TAGS = (("@pre ", "Precondition: "), ("@note ", "Note: "), ("@throws ", "Throws: "),
         ("@return ", "Returns: "), ("@param ", "Parameter: "))
_SKIP_WORDS = {"inline", "static", "constexpr", "explicit", "virtual", "extern", "mutable", "typename"}


@dataclass
class Scope:
    kind: str  # "namespace", "class", "enum", "other"
    names: list[str]


@dataclass
class Parser:
    docs: dict[str, list[str]] = field(default_factory=dict)
    order: list[str] = field(default_factory=list)

    def add(self, key: str, text: str) -> None:
        # An undocumented declaration still gets its (empty) entry: a binding that names it then
        # builds, and a header that loses a comment shows up as an empty docstring (the tests
        # check the bound API's docstrings) instead of breaking the build of the module.
        text = text.strip("\n")
        if key not in self.docs:
            self.docs[key] = []
            self.order.append(key)
        if text and text not in self.docs[key]:
            self.docs[key].append(text)

    def append_trail(self, key: str, text: str) -> None:
        """A trailing comment after the declaration's end continues its (last) doc text."""
        if key not in self.docs:
            self.docs[key] = []
            self.order.append(key)
        if not self.docs[key]:
            self.docs[key].append("")
        self.docs[key][-1] = (self.docs[key][-1] + " " + text).strip()

    def parse(self, src: str) -> None:
        toks = tokenize(src)
        scopes: list[Scope] = []
        stmt: list[Token] = []
        lead: list[str] = []        # leading doc lines waiting for the next statement
        stmt_lead: list[str] = []   # leading doc of the statement being read
        stmt_trail: list[str] = []  # trailing doc of the statement being read
        last_keys: list[str] = []   # keys of the last finished declaration
        file_block = False
        paren = 0
        i = 0

        def prefix() -> list[str]:
            out: list[str] = []
            for s in scopes:
                out.extend(s.names)
            if out and out[0] == "asvp":
                out = out[1:]
            return out

        def in_enum() -> bool:
            return bool(scopes) and scopes[-1].kind == "enum"

        def finish() -> None:
            nonlocal stmt, stmt_lead, stmt_trail, last_keys, paren
            names = self.declared_names(stmt, in_enum())
            doc = self.compose(stmt_lead, stmt_trail)
            keys = [".".join(prefix() + [nm]) for nm in names]
            if keys:
                for k in keys:
                    self.add(k, doc)
                last_keys = keys
            stmt, stmt_lead, stmt_trail, paren = [], [], [], 0

        while i < len(toks):
            t = toks[i]
            if t.kind == "lead":
                if t.text.startswith("@file"):
                    file_block = True
                elif not file_block:
                    lead.append(t.text)
                i += 1
                continue
            file_block = False
            if t.kind == "trail":
                if stmt:
                    stmt_trail.append(t.text)
                else:
                    for k in last_keys:
                        self.append_trail(k, t.text)
                i += 1
                continue
            if not stmt:
                stmt_lead, lead = lead, []
            if t.kind == "punct" and t.text == "(":
                paren += 1
            elif t.kind == "punct" and t.text == ")":
                paren -= 1
            if t.kind == "punct" and t.text == ":" and len(stmt) == 1 and stmt[0].text in (
                    "public", "private", "protected"):
                lead, stmt, stmt_lead = stmt_lead, [], []
                i += 1
                continue
            if t.kind == "punct" and t.text == "{":
                head = self.strip_prefix(stmt)
                words = [x.text for x in head]
                if paren > 0:
                    i = self.skip_braces(toks, i)
                    stmt.append(Token("punct", "{}", t.line))
                    continue
                if words and words[0] == "namespace":
                    names = [w for w in words[1:] if w != "::"]
                    scopes.append(Scope("namespace", names))
                    stmt, stmt_lead, stmt_trail, paren = [], [], [], 0
                    lead = []
                    i += 1
                    continue
                kw = next((k for k in ("enum", "struct", "class", "union") if k in words), None)
                if kw is not None and "(" not in words and "=" not in words:
                    pos = words.index(kw)
                    rest = words[pos + 1:]
                    if rest and rest[0] in ("class", "struct"):
                        rest = rest[1:]
                    name = rest[0] if rest else ""
                    kind = "enum" if kw == "enum" else "class"
                    if name and re.match(r"^[A-Za-z_]\w*$", name):
                        key = ".".join(prefix() + [name])
                        self.add(key, self.compose(stmt_lead, stmt_trail))
                        last_keys = [key]
                        scopes.append(Scope(kind, [name]))
                    else:
                        scopes.append(Scope("other", []))
                    stmt, stmt_lead, stmt_trail, paren = [], [], [], 0
                    i += 1
                    continue
                if self.is_function(head):
                    i = self.skip_braces(toks, i)
                    finish()
                    continue
                # A brace initializer of a variable: keep reading the statement.
                i = self.skip_braces(toks, i)
                stmt.append(Token("punct", "{}", t.line))
                continue
            if t.kind == "punct" and t.text == "}":
                if stmt:
                    finish()
                if scopes:
                    scopes.pop()
                lead = []
                i += 1
                continue
            if t.kind == "punct" and t.text == ";":
                if stmt:
                    finish()
                i += 1
                continue
            if t.kind == "punct" and t.text == "," and in_enum() and paren == 0:
                finish()
                i += 1
                continue
            stmt.append(t)
            i += 1

    # -- helpers

    @staticmethod
    def skip_braces(toks: list[Token], i: int) -> int:
        depth = 0
        while i < len(toks):
            if toks[i].kind == "punct" and toks[i].text == "{":
                depth += 1
            elif toks[i].kind == "punct" and toks[i].text == "}":
                depth -= 1
                if depth == 0:
                    return i + 1
            i += 1
        return i

    @staticmethod
    def strip_prefix(stmt: list[Token]) -> list[Token]:
        """Drops attributes [[...]], template <...> and storage words from the front."""
        out = list(stmt)
        changed = True
        while changed and out:
            changed = False
            if out[0].text == "[[":
                j = next((k for k, x in enumerate(out) if x.text == "]]"), len(out) - 1)
                out = out[j + 1:]
                changed = True
            elif out[0].text == "template":
                depth, j = 0, 1
                while j < len(out):
                    if out[j].text == "<":
                        depth += 1
                    elif out[j].text == ">":
                        depth -= 1
                        if depth == 0:
                            break
                    j += 1
                out = out[j + 1:]
                changed = True
            elif out[0].kind == "id" and out[0].text in _SKIP_WORDS:
                out = out[1:]
                changed = True
        return out

    @staticmethod
    def is_function(head: list[Token]) -> bool:
        angle = 0
        prev: Token | None = None
        for t in head:
            if t.text == "=" and angle == 0:
                return False
            if t.text == "<" and prev is not None and prev.kind == "id":
                angle += 1
            elif t.text == ">" and angle > 0:
                angle -= 1
            elif t.text == "(" and angle == 0:
                return True
            prev = t
        return False

    def declared_names(self, stmt: list[Token], enum_scope: bool) -> list[str]:
        head = self.strip_prefix(stmt)
        if not head:
            return []
        words = [t.text for t in head]
        if enum_scope:
            return [words[0]] if head[0].kind == "id" else []
        first = words[0]
        if first in ("friend", "static_assert", "typedef", "return") or "operator" in words:
            return []
        if first == "using":
            if len(words) >= 3 and head[1].kind == "id" and words[2] == "=":
                return [words[1]]
            return []
        if first in ("struct", "class", "enum", "union"):
            return []  # forward declaration
        if self.is_function(head):
            angle = 0
            prev: Token | None = None
            for k, t in enumerate(head):
                if t.text == "<" and prev is not None and prev.kind == "id":
                    angle += 1
                elif t.text == ">" and angle > 0:
                    angle -= 1
                elif t.text == "(" and angle == 0:
                    if prev is None or prev.kind != "id":
                        return []
                    if k >= 2 and head[k - 2].text == "~":
                        return []  # destructor
                    return [prev.text]
                prev = t
            return []
        # Variables, possibly several declarators.
        names: list[str] = []
        angle = depth = 0
        current: list[Token] = []
        declarators: list[list[Token]] = []
        prev = None
        for t in head:
            if t.text == "<" and prev is not None and prev.kind == "id":
                angle += 1
            elif t.text == ">" and angle > 0:
                angle -= 1
            elif t.text in ("(", "["):
                depth += 1
            elif t.text in (")", "]"):
                depth -= 1
            if t.text == "," and angle == 0 and depth == 0:
                declarators.append(current)
                current = []
            else:
                current.append(t)
            prev = t
        declarators.append(current)
        for d in declarators:
            cut = len(d)
            for k, t in enumerate(d):
                if t.text in ("=", "[", "{}", ":"):
                    cut = k
                    break
            ids = [t for t in d[:cut] if t.kind == "id"]
            if ids:
                names.append(ids[-1].text)
        return names

    @staticmethod
    def compose(lead: list[str], trail: list[str]) -> str:
        parts = []
        if lead:
            parts.append("\n".join(lead))
        if trail:
            parts.append(" ".join(trail))
        text = "\n".join(parts)
        for tag, repl in _TAGS:
            text = text.replace(tag, repl)
        return text


# ----------------------------------------------------------------------------- output


def identifier(key: str) -> str:
    return key.replace(".", "__")


def c_string(text: str) -> str:
    out = []
    for ch in text:
        if ch == "\\":
            out.append("\\\\")
        elif ch == '"':
            out.append('\\"')
        elif ch == "\n":
            out.append("\\n")
        elif ch == "\t":
            out.append("\\t")
        elif ord(ch) < 0x20:
            out.append("\\%03o" % ord(ch))
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def collect(headers: list[str]) -> tuple[dict[str, str], list[str]]:
    parser = Parser()
    for path in sorted(headers):
        with open(path, encoding="utf-8") as f:
            parser.parse(f.read())
    table = {k: "\n".join(v) for k, v in parser.docs.items()}
    return table, sorted(parser.order)


def main(argv: list[str]) -> int:
    as_json = False
    if argv and argv[0] == "--json":
        as_json = True
        argv = argv[1:]
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    out_path, headers = argv[0], argv[1:]
    table, keys = collect(headers)
    if as_json:
        text = json.dumps({k: table[k] for k in keys if table[k]}, indent=1, sort_keys=True) + "\n"
    else:
        lines = ["// Generated by python/tools/gen_docstrings.py from the comments of include/asvp.",
                 "// Do not edit: edit the C++ header comments instead.",
                 "#pragma once", "", "namespace asvp_py::doc {", ""]
        seen: set[str] = set()
        for k in keys:
            ident = identifier(k)
            if ident in seen:
                continue
            seen.add(ident)
            lines.append(f"inline constexpr const char {ident}[] = {c_string(table[k])};")
        lines += ["", "}  // namespace asvp_py::doc", ""]
        text = "\n".join(lines)
    with open(out_path, "w", encoding="utf-8") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
