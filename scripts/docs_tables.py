"""The tables of figures in README.md and docs/*.md, written from the files of metrics/ between marker comments.

    .venv/bin/python scripts/docs_tables.py                 # rewrite every table from metrics/ (after a dvc repro)
    .venv/bin/python scripts/docs_tables.py --check         # exit 1 naming each table that differs (CI does this)
    .venv/bin/python scripts/docs_tables.py --print cv      # print tables as Markdown: cv = cv_methods cv_best cv_pairs

A page holds a table between two comments, which the rendered page does not show:

    <!-- table results: .venv/bin/python scripts/docs_tables.py writes it from metrics/ -->
    | method | ... |
    <!-- end table results -->

TABLES (robocmd/evaluation/tables.py) names each table and the function that renders it from metrics/;
tests/test_docs_tables.py checks that every page matches the committed files.

A figure in the prose sits between two comments, the first saying how metrics/ gives it: arithmetic (+ - * /, min,
max, abs) over [FILE:PATH] (metrics/FILE.json, or .jsonl: a benchmark's rows), then " as " and a format spec if any
(default: an int as it is, else .3f) or " as p" (a p-value); no "|", so that it may sit in a table's cell. "3.4":
<!--f -100 * [cv:comparisons.a=guided_map&b=guided.diff] as .1f-->3.4<!--/f-->
"""

from __future__ import annotations

import argparse
import ast
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))  # this checkout's robocmd, not another installed copy

from robocmd.config import parse_assignment
from robocmd.evaluation.tables import GROUPS, TABLES

PAGES = ("README.md", "docs/*.md")
BLOCK = re.compile(r"(<!-- table (?P<name>[\w-]+): [^\n]*-->\n)(?P<body>.*?)(<!-- end table (?P=name) -->)", re.DOTALL)
MARKER = "<!-- table {name}: .venv/bin/python scripts/docs_tables.py writes it from metrics/ -->"
FIGURE = re.compile(r"<!--f (?P<expr>.+?)-->(?P<text>.*?)<!--/f-->", re.DOTALL)
REFERENCE = re.compile(r"\[(?P<file>[\w/]+):(?P<path>[^\]]+)\]")
_ALLOWED = frozenset("Expression BinOp UnaryOp USub Call Constant Name Load Add Sub Mult Div".split())  # ast's nodes


def lookup(root: Path, file: str, path: str):
    """metrics/FILE.json's value at PATH. At each level, the longest segment of PATH that names something (keys and
    values may hold dots): a key, a list's index, or "a=x&b=y", a list's first record with those fields."""
    source = root / "metrics" / f"{file}.json"   # else FILE.jsonl: scripts/bench.py ... > metrics/speed/FILE.jsonl
    value = json.loads(source.read_text(encoding="utf-8")) if source.is_file() else [
        json.loads(line) for line in source.with_suffix(".jsonl").read_text(encoding="utf-8").split("\n") if line]
    while path:
        for cut in reversed([i for i, ch in enumerate(path) if ch == "."] + [len(path)]):
            segment = path[:cut]
            if isinstance(value, dict):
                found = [value[segment]] if segment in value else []
            elif "=" in segment:
                want = dict(parse_assignment(pair, "a figure's record") for pair in segment.split("&"))
                found = [v for v in value if all(v.get(k) == x for k, x in want.items())][:1]
            else:
                found = value[int(segment):int(segment) + 1] if segment.isdigit() else []
            if found:
                value, path = found[0], path[cut + 1:]
                break
        else:
            raise KeyError(f"metrics/{file}.json has nothing at {path!r}")
    return value


def figure(expr: str, root: Path) -> str:
    """The text of one figure: "[cv:methods.guided.n] as ,d" gives "656" (see the module docstring)."""
    head, said, spec = expr.rpartition(" as ")
    expr, spec = (head, spec) if said and "]" not in spec else (expr, "")   # " as " inside a key is no format
    names = {"min": min, "max": max, "abs": abs}

    def name(match: re.Match) -> str:  # each reference becomes a name _0, _1, ... of the expression
        names[f"_{len(names)}"] = lookup(root, match.group("file"), match.group("path"))
        return f"_{len(names) - 1}"

    tree = ast.parse(REFERENCE.sub(name, expr.strip()), mode="eval")
    if any(type(n).__name__ not in _ALLOWED or (isinstance(n, ast.Name) and n.id not in names) for n in ast.walk(tree)):
        raise ValueError("only numbers, [FILE:KEY...], + - * / and min, max, abs are allowed")
    value = eval(compile(tree, expr, "eval"), {"__builtins__": {}}, names)  # safe: checked node by node above
    if spec.strip() == "p":
        return "< 0.0001" if value < 0.0001 else f"{value:.2g}"
    return format(value, spec.strip() or ("d" if isinstance(value, int) else ".3f"))


def pages(root: Path) -> list[Path]:
    return sorted(p for pattern in PAGES for p in root.glob(pattern))


def render_page(text: str, root: Path, where: str = "page") -> str:
    """The page with every table block rewritten. An unknown table name fails, naming the page and the names known."""

    def block(match: re.Match) -> str:
        name = match.group("name")
        if name not in TABLES:
            raise SystemExit(f"{where}: table {name!r} is unknown; scripts/docs_tables.py knows {sorted(TABLES)}")
        return f"{match.group(1)}{TABLES[name](root)}\n{match.group(4)}"

    def one(match: re.Match) -> str:
        try:
            return f"<!--f {match.group('expr')}-->{figure(match.group('expr'), root)}<!--/f-->"
        except (KeyError, ValueError, TypeError, AttributeError, SyntaxError, OSError) as err:
            raise SystemExit(f"{where}: figure {match.group('expr')!r}: {err}") from None

    return FIGURE.sub(one, BLOCK.sub(block, text))


def stale(root: Path = ROOT) -> list[str]:
    """'page: table NAME' (or 'page: figure EXPR') for each table or figure that differs from what metrics/ gives."""
    found = []
    for page in pages(root):
        text = page.read_text(encoding="utf-8")
        found += [f"{page.relative_to(root)}: table {m.group('name')}" for m in BLOCK.finditer(text)
                  if m.group("name") not in TABLES or m.group("body") != TABLES[m.group("name")](root) + "\n"]
        found += [f"{page.relative_to(root)}: figure {m.group('expr')}" for m in FIGURE.finditer(text)
                  if m.group("text") != figure(m.group("expr"), root)]
    return found


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="change nothing; exit 1 naming each table that differs")
    parser.add_argument("--print", nargs="+", metavar="TABLE", dest="show",
                        help=f"print these tables as Markdown: {', '.join([*TABLES, *GROUPS])}")
    args = parser.parse_args(argv)
    if args.show:
        names = [n for name in args.show for n in GROUPS.get(name, [name])]
        unknown = [n for n in names if n not in TABLES]
        if unknown:
            parser.error(f"unknown table {unknown}: choose from {', '.join([*TABLES, *GROUPS])}")
        print("\n\n".join(TABLES[n](ROOT) for n in names))
        return 0
    if args.check:
        differ = stale(ROOT)
        for line in differ:
            print(f"{line}: differs from metrics/; run .venv/bin/python scripts/docs_tables.py", file=sys.stderr)
        return 1 if differ else 0
    for page in pages(ROOT):
        text = page.read_text(encoding="utf-8")
        new = render_page(text, ROOT, str(page.relative_to(ROOT)))
        if new != text:
            page.write_text(new, encoding="utf-8")
            print(f"docs_tables: wrote {page.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
