"""The package's import graph has no cycle and no upward import: every module can be read, and loaded, after
the ones it imports, and each layer of the architecture (LAYERS) imports only the layers below it.

The graph is read from the code (ast): every ``import robocmd.x`` and ``from robocmd(.x) import y``, at module
level or inside a function (a lazy import is still a dependency), and ``from robocmd import X`` of a name that
robocmd/__init__.py's EXPORTS table loads from a module (PEP 562).
"""

from __future__ import annotations

import ast

from conftest import ROOT

PACKAGE = ROOT / "robocmd"

# The architecture, bottom up: a module may import its own layer and the layers below, never one above. A layer
# is a subpackage (or a top-level module); docs/layout.md draws the same picture.
LAYERS = [
    {"robocmd.config", "robocmd.files", "robocmd.text"},   # paths and params; atomic writes; words before any method
    {"robocmd.language"},                      # the command language, the map it names, a method's answer
    {"robocmd.corpus"},                        # HuRIC, splits, non-commands, JSONL
    # the grounding's resources: words, relations, the map's index and meanings, how to describe an entity; what a
    # reading holds of the sentence's words (the status reads it)
    {"robocmd.grounding.words", "robocmd.grounding.relations", "robocmd.grounding.wordnet", "robocmd.grounding.meaning",
     "robocmd.grounding.map_index", "robocmd.grounding.describe", "robocmd.grounding.type_vocabulary",
     "robocmd.reading_words"},
    # the grounding's phases, in order, each on its own layer: it imports only the phases before it (robocmd/grounding
    # /__init__.py draws them); the answer to a question is read for the choice
    {"robocmd.grounding.mention"},
    {"robocmd.grounding.candidates"},
    {"robocmd.grounding.determiners"},
    {"robocmd.grounding.answer"},
    {"robocmd.grounding.choice"},
    {"robocmd.grounding.status"},
    {"robocmd.grounding.question"},
    {"robocmd.grounding", "robocmd.evaluation",   # what reads the phases: map fit, map note, reattaching; scoring;
     "robocmd.evaluation.gpsr_split", "robocmd.evaluation.gpsr_knowledge"},  # the GPSR data's readers (below its CLI)
    {"robocmd.nlu"},                           # grammar_nlu
    {"robocmd.decoding"},                      # the decoding loop the LLM methods share
    {"robocmd.llm", "robocmd.machine"},        # models, training, prompts, the LLM methods; the machine they run on
    {"robocmd.guided", "robocmd.decoder_gate", "robocmd.options", "robocmd.policy", "robocmd.verifier",
     "robocmd.word_questions"},                # grammar_nlu + constrained, the decoder only where it can change the
                                               # answer; typed options of every part; act or ask, its verifier, and
                                               # the pronoun question
    {"robocmd.parser"},                        # the facade robots call
    {"robocmd.cli", "robocmd.inputs",          # the command line; the benchmarks' harness (scripts/bench.py); the GPSR
     "robocmd.benchmark", "robocmd.evaluation.gpsr"},  # scorer's command line loads a parser, so it stands here too
]


def module_name(path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph() -> dict[str, set[str]]:
    """module -> the project modules it imports (robocmd/__init__ left out: it imports nothing at load)."""
    modules = {module_name(p): p for p in PACKAGE.rglob("*.py")}
    exports = next(ast.literal_eval(n.value) for n in ast.parse((PACKAGE / "__init__.py").read_text()).body
                   if isinstance(n, ast.Assign) and any(getattr(t, "id", "") == "EXPORTS" for t in n.targets))
    graph = {}
    for name, path in modules.items():
        found = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                found |= {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                for alias in node.names:
                    full = f"{node.module}.{alias.name}"
                    found.add(full if full in modules else exports.get(alias.name, node.module)
                              if node.module == "robocmd" else node.module)
        graph[name] = {m for m in found if m in modules and m not in (name, "robocmd")}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_cycle_finder_finds_a_known_cycle():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_the_package_has_no_import_cycle():
    graph = import_graph()
    assert "robocmd.llm.constrained" in graph["robocmd.guided"]  # the walk sees lazy imports: the check is not vacuous
    assert cycles(graph) == []


def layer(module: str) -> int:
    """The layer of the most specific LAYERS name that holds the module (robocmd.evaluation.gpsr, not robocmd.evaluation)."""
    found = [(len(n), i) for i, names in enumerate(LAYERS) for n in names if module == n or module.startswith(n + ".")]
    assert found, f"{module} is in no layer of LAYERS: place it there (and in docs/layout.md)"
    return max(found)[1]


def upward(graph: dict[str, set[str]]) -> list[str]:
    return sorted(f"{a} -> {b}" for a, deps in graph.items() if a != "robocmd" for b in deps if layer(b) > layer(a))


def test_the_upward_finder_finds_a_known_upward_import():
    assert upward({"robocmd.text.normalize": {"robocmd.parser"}, "robocmd.parser": {"robocmd.text.normalize"}}) \
        == ["robocmd.text.normalize -> robocmd.parser"]


def test_a_module_named_in_a_higher_layer_than_its_package_stands_there():
    assert layer("robocmd.evaluation.gpsr") > layer("robocmd.parser") > layer("robocmd.evaluation.metrics")


def test_no_module_imports_a_layer_above_its_own():
    assert upward(import_graph()) == []
