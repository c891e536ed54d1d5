"""robocmd: natural-language robot commands -> validated JSON action frames (HuRIC).

    from robocmd import CommandParser
    parser = CommandParser("grammar_nlu", lexicon="data/lexicon.json")
    parser.parse("bring the book to the kitchen")
"""

from robocmd.command import CommandError, canonical_text, validate
from robocmd.parser import CommandParser

__all__ = ["CommandParser", "CommandError", "canonical_text", "validate"]
