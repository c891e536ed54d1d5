"""`speculative: false` turns every draft off: no drafter is consulted, in constrained and in guided."""

from __future__ import annotations

import pytest
from conftest import ROOT

import robocmd.decoding.drafts as drafts
from robocmd.llm import constrained
from robocmd.parser import CommandParser

pytest.importorskip("llguidance")
LEXICON = ROOT / "data/lexicon.json"
pytestmark = pytest.mark.skipif(not LEXICON.is_file(), reason="needs data/lexicon.json (stage lexicon)")
SENTENCES = ["go to the kitchen", "bring the book to the kitchen", "take the mug and go to the bedroom"]


@pytest.fixture
def consulted(monkeypatch):
    """Counts, per drafter, the times decoding asks it for a draft."""
    counts = {"draft": 0, "copies": 0, "forced_text": 0, "draft_parse": 0}

    def counting(name, real):
        def wrapper(*args, **kwargs):
            counts[name] += 1
            return real(*args, **kwargs)
        return wrapper

    monkeypatch.setattr(drafts, "draft_continuation", counting("draft", drafts.draft_continuation))
    for cls in (drafts.CopyIndex, constrained.CommandCopies):  # the command's words; ReplyMemory is a CopyIndex
        monkeypatch.setattr(cls, "continuation", counting("copies", cls.continuation))
    monkeypatch.setattr(constrained.GrammarConstraint, "forced_text",
                        counting("forced_text", constrained.GrammarConstraint.forced_text))
    from robocmd.nlu.grammar_nlu import GrammarNLU

    monkeypatch.setattr(GrammarNLU, "predict_many", counting("draft_parse", GrammarNLU.predict_many))
    return counts


def _options(tiny_llm, speculative: bool) -> dict:
    base, adapter = tiny_llm
    return {"base_model": str(base), "adapter": str(adapter), "max_new_tokens": 24, "dtype": "float32", "threads": 1,
            "batch_size": 1, "speculative": speculative}


@pytest.mark.parametrize("speculative", [True, False])
def test_constrained_consults_no_drafter_without_speculative(tiny_llm, consulted, speculative):
    parser = CommandParser("constrained", draft_lexicon=str(LEXICON), **_options(tiny_llm, speculative))
    results = parser.predict_many(SENTENCES)
    assert len(results) == len(SENTENCES)
    if speculative:  # the counts can be non-zero: the check is not vacuous
        assert consulted["draft"] and consulted["forced_text"] and consulted["draft_parse"]
    else:
        assert consulted == {"draft": 0, "copies": 0, "forced_text": 0, "draft_parse": 0}


@pytest.mark.parametrize("speculative", [True, False])
def test_the_command_copies_are_consulted_only_with_speculative(tiny_llm, consulted, speculative):
    """Without a draft parse, the command's words (and the last replies) are the drafts after the forced text."""
    CommandParser("constrained", **_options(tiny_llm, speculative)).predict_many(SENTENCES)
    assert bool(consulted["copies"]) == speculative and bool(consulted["forced_text"]) == speculative


@pytest.mark.parametrize("speculative", [True, False])
def test_guided_with_its_draft_hint_consults_no_drafter_without_speculative(tiny_llm, consulted, speculative):
    parser = CommandParser("guided", lexicon=str(LEXICON), draft_hint=True, **_options(tiny_llm, speculative))
    parser.predict_many(SENTENCES)
    assert consulted["draft_parse"] == 1  # guided's own parse: an answer, not only a draft
    drafts = {k: v for k, v in consulted.items() if k != "draft_parse"}
    assert (drafts["draft"] and drafts["forced_text"]) if speculative else not any(drafts.values())
