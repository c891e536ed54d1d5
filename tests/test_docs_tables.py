"""Every table of figures in README.md and docs/*.md that comes from metrics/ matches the committed metrics/.

The tables sit between ``<!-- table NAME: ... -->`` and ``<!-- end table NAME -->``; scripts/docs_tables.py writes
them. A page that disagrees with the files fails here, and so in CI: after a `dvc repro` that moves a figure, run
``.venv/bin/python scripts/docs_tables.py`` and commit the pages with the metrics.
"""

from __future__ import annotations

import importlib.util
import json
import shutil

import pytest
from conftest import ROOT

from robocmd.evaluation import tables

spec = importlib.util.spec_from_file_location("docs_tables", ROOT / "scripts/docs_tables.py")
docs_tables = importlib.util.module_from_spec(spec)
spec.loader.exec_module(docs_tables)

PAGES = docs_tables.pages(ROOT)
BLOCKS = [(str(page.relative_to(ROOT)), m.group("name"), m) for page in PAGES
          for m in docs_tables.BLOCK.finditer(page.read_text(encoding="utf-8"))]


@pytest.mark.parametrize(("page", "name", "match"), BLOCKS, ids=[f"{p}: {n}" for p, n, _ in BLOCKS])
def test_the_table_matches_metrics(page, name, match):
    assert name in docs_tables.TABLES, f"{page}: table {name!r} is unknown to scripts/docs_tables.py"
    marker = docs_tables.MARKER.format(name=name)
    assert match.group(1).strip() == marker, f"{page}: table {name}: write its marker as {marker!r}"
    expected = docs_tables.TABLES[name](ROOT) + "\n"
    assert match.group("body") == expected, (f"{page}: table {name} differs from metrics/; "
                                             "run .venv/bin/python scripts/docs_tables.py")


def test_the_pages_hold_the_tables():
    """The README holds the results and the seed spread; every table of TABLES is on some page."""
    names = {name for _, name, _ in BLOCKS}
    assert {"results", "seed_spread"} <= {name for page, name, _ in BLOCKS if page == "README.md"}
    assert names == set(docs_tables.TABLES), f"tables on no page: {set(docs_tables.TABLES) - names}"


def test_check_says_when_clean():
    assert docs_tables.stale(ROOT) == []


@pytest.fixture
def project(tmp_path):
    """A copy of what the tables read (dvc.yaml, metrics/) and one page holding every table, rendered."""
    shutil.copy(ROOT / "dvc.yaml", tmp_path / "dvc.yaml")
    shutil.copytree(ROOT / "metrics", tmp_path / "metrics")
    page = "\n\n".join(f"{docs_tables.MARKER.format(name=n)}\n<!-- end table {n} -->" for n in docs_tables.TABLES)
    (tmp_path / "README.md").write_text(docs_tables.render_page(page, tmp_path) + "\n", encoding="utf-8")
    return tmp_path


def test_a_moved_figure_is_caught(project):
    """One method's test exact match moves by one command (1/66): the results table is stale, and only it."""
    assert docs_tables.stale(project) == []
    path = project / "metrics/details/guided.json"
    details = json.loads(path.read_text())
    details["test"]["exact_match"] += 1 / 66
    path.write_text(json.dumps(details))
    assert docs_tables.stale(project) == ["README.md: table results", "README.md: table test_split"]


def test_a_hand_edit_is_caught(project):
    page = project / "README.md"
    text = page.read_text()
    row = next(line for line in text[text.index("<!-- table results"):].splitlines() if line.startswith("| `"))
    figure = row.split(" | ")[1]  # the first method's first figure, whatever the metrics say today
    edited = row.replace(figure, "0.999" + figure[5:], 1)
    assert edited != row
    page.write_text(text.replace(row, edited, 1))
    assert "README.md: table results" in docs_tables.stale(project)


def test_the_seed_spread_table(project):
    """Skipped with a line until metrics/seed_spread.json exists; then mean [min, max] per method, by hand:
    test EM values 0.697, 0.712, 0.682 -> mean 0.697, min 0.682, max 0.712."""
    (project / "metrics/seed_spread.json").unlink(missing_ok=True)   # the committed sweep, if any, set aside
    assert tables.seed_spread(project).startswith("_No seed spread yet")
    spread = {"seeds": [42, 43, 44], "precision": "fp32",
              "methods": {"finetuned": {"test_em": {"mean": 0.697, "min": 0.682, "max": 0.712,
                                                    "values": [0.697, 0.712, 0.682]},
                                        "dev_em": {"mean": 0.7006, "min": 0.678, "max": 0.712,
                                                   "values": [0.678, 0.712, 0.712]}},
                          "guided": {"test_em": {"mean": 0.7, "min": 0.7, "max": 0.7, "values": [0.7, 0.7, 0.7]}}}}
    (project / "metrics/seed_spread.json").write_text(json.dumps(spread))
    assert tables.seed_spread(project) == (
        "Training seeds 42, 43, 44, fp32; mean [min, max] over the seeds:\n\n"
        "| method | test EM mean [min, max] | dev EM mean [min, max] |\n|---|---|---|\n"
        "| `finetuned` | 0.697 [0.682, 0.712] | 0.701 [0.678, 0.712] |\n"
        "| `guided` | 0.700 [0.700, 0.700] | — |")
    assert docs_tables.stale(project) == ["README.md: table seed_spread"]


def test_known_answers():
    """interval and f3 round half the usual way on the unrounded figure: 43/66 = 0.65151... -> 0.652."""
    assert tables.f3(43 / 66) == "0.652" and tables.f3(None) == "—"
    assert tables.interval(46 / 66, 39 / 66, 53 / 66) == "0.697 [0.591, 0.803]"
    assert tables.table(["a", "b"], [["1", "2"]]) == "| a | b |\n|---|---|\n| 1 | 2 |"


def test_an_unknown_table_fails_naming_the_page(tmp_path):
    with pytest.raises(SystemExit, match="docs/x.md: table 'nope' is unknown"):
        docs_tables.render_page("<!-- table nope: x -->\n<!-- end table nope -->", tmp_path, "docs/x.md")


def test_a_moved_probe_count_is_caught(project):
    """One ambiguous twin of train+dev no longer asked: the clarification table is stale, and only it; its cell reads
    asks of ambiguous, three places and the counts."""
    path = project / "metrics/probes.json"
    probes = json.loads(path.read_text())
    n = probes["clarify"]["train+dev"]
    n["asks"] -= 1
    path.write_text(json.dumps(probes))
    assert docs_tables.stale(project) == ["README.md: table clarify"]
    row = next(line for line in docs_tables.TABLES["clarify"](project).splitlines() if line.startswith("| ambiguous by"))
    assert f"| {(n['asks']) / n['ambiguous']:.3f} ({n['asks']}/{n['ambiguous']}) |" in row


def test_share_by_hand():
    assert tables.share({"right": 3953, "total": 3957}, "right", "total") == "0.999 (3953/3957)"
    assert tables.share({"total": 0}, "right", "total") == "n/a"


@pytest.fixture
def figures(tmp_path):
    """metrics/x.json, a key that holds a dot and a list of records, as cv.json's comparisons are."""
    (tmp_path / "metrics").mkdir()
    (tmp_path / "metrics/x.json").write_text(json.dumps(
        {"by": {"acting_on_0.8": 0.25, "n": 656, "pairs": [{"a": "p", "b": "q", "diff": -0.0335, "p": 0.00002},
                                                           {"a": "p", "b": "r", "diff": 0.5, "p": 0.0431}]}}))
    return tmp_path


def test_figures_by_hand(figures):
    """Each figure worked out by hand from metrics/x.json."""
    def figure(expr):
        return docs_tables.figure(expr, figures)

    assert figure("[x:by.acting_on_0.8]") == "0.250"       # a key with a dot in it; floats .3f
    assert figure("[x:by.n] as ,d") == "656" and figure("[x:by.n]") == "656"
    assert figure("-100 * [x:by.pairs.a=p&b=q.diff] as .1f") == "3.4"   # -100 * -0.0335 = 3.35 -> 3.4
    assert figure("[x:by.pairs.1.diff] - [x:by.pairs.0.diff]") == "0.533"  # 0.5 + 0.0335
    assert figure("max([x:by.pairs.0.p], [x:by.pairs.1.p]) as p") == "0.043"
    assert figure("[x:by.pairs.a=p&b=q.p] as p") == "< 0.0001"
    row = "| a | <!--f 100 * [x:by.acting_on_0.8] as .1f-->0<!--/f--> |"   # no "|" in a figure: it may sit in a cell
    assert docs_tables.render_page(row, figures) == "| a | <!--f 100 * [x:by.acting_on_0.8] as .1f-->25.0<!--/f--> |"


@pytest.mark.parametrize("expr", ["[x:by.nope]", "[x:by.pairs.a=z.diff]", "[x:by.pairs.7.diff]",
                                  "2 ** [x:by.n]", "[x:by.n].real", "__import__('os')", "[nofile:by.n]"])
def test_a_figure_that_cannot_be_read_fails_naming_the_page(figures, expr):
    with pytest.raises(SystemExit, match=r"docs/x.md: figure "):
        docs_tables.render_page(f"reads <!--f {expr}-->0.1<!--/f--> of them", figures, "docs/x.md")


def test_a_benchmarks_rows_are_read_from_jsonl(figures):
    """scripts/bench.py prints one JSON object a line: metrics/FILE.jsonl is read as their list."""
    rows = [{"machine": "AMD EPYC", "decode_pass_s": 0.0477}, {"method": "guided", "latency": {"p50_s": 0.009}}]
    (figures / "metrics/bench.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    assert docs_tables.figure("1000 * [bench:0.decode_pass_s] as .1f", figures) == "47.7"
    assert docs_tables.figure("[bench:method=guided.latency.p50_s]", figures) == "0.009"


def test_a_moved_figure_in_the_prose_is_caught_and_rewritten(figures):
    page = figures / "README.md"
    page.write_text("reads <!--f [x:by.acting_on_0.8]-->0.250<!--/f--> of them\n")
    assert docs_tables.stale(figures) == []
    page.write_text("reads <!--f [x:by.acting_on_0.8]-->0.251<!--/f--> of them\n")
    assert docs_tables.stale(figures) == ["README.md: figure [x:by.acting_on_0.8]"]
    assert docs_tables.render_page(page.read_text(), figures) == "reads <!--f [x:by.acting_on_0.8]-->0.250<!--/f--> of them\n"
