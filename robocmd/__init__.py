"""robocmd: natural-language robot commands -> validated JSON action frames (HuRIC).

    from robocmd import CommandParser
    parser = CommandParser("grammar_nlu", lexicon="data/lexicon.json")
    parser.parse("bring the book to the kitchen")
"""

from importlib import import_module

# The package's names, loaded on first use (PEP 562), so that `import robocmd.llm.training` does not load the
# parser and every method: the training stages' deps (dvc.yaml) are then what training runs. The import walk of
# tests/test_dvc_wiring.py reads this table.
EXPORTS = {"CommandParser": "robocmd.parser", "CommandError": "robocmd.language.command",
           "canonical_text": "robocmd.language.command", "validate": "robocmd.language.command"}
__all__ = list(EXPORTS)


def __getattr__(name: str):
    if name in EXPORTS:
        return getattr(import_module(EXPORTS[name]), name)
    raise AttributeError(f"module 'robocmd' has no attribute {name!r}")
