"""The tables of figures in README.md and docs/*.md, written from the files of metrics/ between marker comments.

    .venv/bin/python scripts/docs_tables.py                 # rewrite every table from metrics/ (after a dvc repro)
    .venv/bin/python scripts/docs_tables.py --check         # exit 1 naming each table that differs (CI does this)
    .venv/bin/python scripts/docs_tables.py --print cv      # print tables as Markdown: cv = cv_methods cv_best cv_pairs

A page holds a table between two comments, which the rendered page does not show:

    <!-- table results: .venv/bin/python scripts/docs_tables.py writes it from metrics/ -->
    | method | ... |
    <!-- end table results -->

TABLES (robocmd/evaluation/tables.py) names each table and the function that renders it from metrics/.
tests/test_docs_tables.py checks that every page matches the committed files.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))  # this checkout's robocmd, not another installed copy

from robocmd.evaluation.tables import GROUPS, TABLES

PAGES = ("README.md", "docs/*.md")
BLOCK = re.compile(r"(<!-- table (?P<name>[\w-]+): [^\n]*-->\n)(?P<body>.*?)(<!-- end table (?P=name) -->)", re.DOTALL)
MARKER = "<!-- table {name}: .venv/bin/python scripts/docs_tables.py writes it from metrics/ -->"


def pages(root: Path) -> list[Path]:
    return sorted(p for pattern in PAGES for p in root.glob(pattern))


def render_page(text: str, root: Path, where: str = "page") -> str:
    """The page with every table block rewritten. An unknown table name fails, naming the page and the names known."""

    def block(match: re.Match) -> str:
        name = match.group("name")
        if name not in TABLES:
            raise SystemExit(f"{where}: table {name!r} is unknown; scripts/docs_tables.py knows {sorted(TABLES)}")
        return f"{match.group(1)}{TABLES[name](root)}\n{match.group(4)}"

    return BLOCK.sub(block, text)


def stale(root: Path = ROOT) -> list[str]:
    """'page: table NAME' for each table whose text differs from what metrics/ gives."""
    found = []
    for page in pages(root):
        text = page.read_text(encoding="utf-8")
        for match in BLOCK.finditer(text):
            name = match.group("name")
            expected = TABLES[name](root) + "\n" if name in TABLES else None
            if match.group("body") != expected:
                found.append(f"{page.relative_to(root)}: table {name}")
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
