"""Politeness, address and filler words around a command, which HuRIC never annotates: strip them.

"hey robot, please bring me the book, thanks" and "bring me the book" are one command. HuRIC's
convention gives these words no element and no lexical unit, so removing them changes no gold
command. ``scripts/check_wrapper_words.py`` counts, over the 656 commands, where each candidate
stands and how often it is then inside a gold span; what is stripped here is what that check found
never annotated:

- leading: "please" (69 times there, 0 annotated), "robot" (71, 0), "hey" (2, 0), "sorry" (2, 0);
  "hi", "hello", "ok", "okay", "so", "now", "excuse me" (never in HuRIC, so never annotated);
- a leading name before a verb, "can you", "please" or a subject ("michael go to ...", "john can
  you ..."; 6, 0), or before a comma whatever follows ("Anna, the fridge is on your right": the
  comma is read from the typed text by ``commas``, since the normalized words hold none);
- "please" right after a leading "can / could / would / will / may you" (21, 0). The modal and
  "you" stay: HuRIC annotates that "you" (93 of 93 times, as Agent or Theme);
- trailing: "please" (31, 0), "thanks" (1, 0), "thank you" (1, 0), "now" (never in HuRIC).

Nothing else is touched, and a sentence that would be left empty ("thank you", "hey robot") is
kept whole, so that the methods still see a non-command as one.

``strip_record`` does the same to a corpus record (tokens and the frames' token ids), for
counting the grammar NLU's lexicon on the surface inference sees.

Example:
    >>> " ".join(strip_wrappers("hey robot please bring me the book thanks".split()))
    'bring me the book'
    >>> " ".join(strip_wrappers("robot can you please go to the kitchen".split()))
    'can you go to the kitchen'
"""

from __future__ import annotations

from robocmd.text.normalize import Normalized
from robocmd.text.verb_forms import ACTION_VERBS
from robocmd.text.word_classes import ADVERBS, DETERMINERS, PREPOSITIONS, WH_WORDS

LEADING = frozenset("please robot hey hi hello ok okay so now sorry".split())
LEADING_PAIRS = (("excuse", "me"),)
TRAILING = frozenset("please thanks now".split())
TRAILING_PAIRS = (("thank", "you"),)
MODALS = frozenset("can could would will may".split())
# Words that are never a name: a name is an open-class word before a verb ("michael go ...").
_NOT_NAMES = (DETERMINERS | PREPOSITIONS | WH_WORDS | MODALS | ACTION_VERBS | ADVERBS | {"thank"}
              | frozenset("i you he she we they it there this these here let do does did is are".split()))


def commas(text: str, normalized: Normalized) -> frozenset[int]:
    """The indices of the normalized words that a comma follows in the typed ``text``.

    Example: commas("Anna, the fridge is here", normalize("Anna, the fridge is here")) == {0}
    """
    return frozenset(i for i, (_, end) in enumerate(normalized.offsets) if text[end:].lstrip().startswith(","))


def _lead(words: list[str], marked: frozenset[int]) -> int:
    """How many words at the start are wrappers (one name among them at most)."""
    i, named = 0, False
    while i < len(words):
        if tuple(words[i:i + 2]) in LEADING_PAIRS:
            i += 2
        elif words[i] in LEADING:
            i += 1
        elif not named and (_name_before(words, i) or (i in marked and _name_like(words[i]) and i + 1 < len(words))):
            i, named = i + 1, True
        else:
            break
    return i


def _name_before(words: list[str], i: int) -> bool:
    """Whether ``words[i]`` is a name addressing the robot: an open-class word, then a verb, "can you",
    "please" or a subject ("michael go ...", "john can you ...", "michael please ...", "michael i want ...")."""
    word, after = words[i], words[i + 1:i + 2]
    if not after or not _name_like(word):
        return False
    return (after[0] in ACTION_VERBS or after[0] in LEADING or after[0] in ("i", "we")
            or (after[0] in MODALS and words[i + 2:i + 3] == ["you"]))


def _name_like(word: str) -> bool:
    return word not in _NOT_NAMES and word.isalpha() and not word.endswith("ly")  # not "carefully": a Manner


def _tail(words: list[str], start: int) -> int:
    """The index where the trailing wrappers begin (len(words) when none)."""
    end = len(words)
    while end > start:
        if tuple(words[end - 2:end]) in TRAILING_PAIRS and end - 2 >= start:
            end -= 2
        elif words[end - 1] in TRAILING:
            end -= 1
        else:
            break
    return end


def kept(words, marked: frozenset[int] = frozenset()) -> list[int]:
    """The indices of the words ``strip_wrappers`` keeps, in order; ``marked``: the words a comma follows."""
    words = list(words)
    start = _lead(words, marked)
    if start + 2 < len(words) and words[start] in MODALS and words[start + 1] == "you" and words[start + 2] == "please":
        middle = [start, start + 1]
        start += 3
    else:
        middle = []
    end = _tail(words, start)
    indices = middle + list(range(start, end))
    if not indices or indices == middle:
        return list(range(len(words)))  # nothing but wrappers: a non-command, left whole for the method
    return indices


def strip_wrappers(words, marked: frozenset[int] = frozenset()) -> list[str]:
    """The words without the leading and trailing wrappers (module docstring); ``marked``: ``commas``' answer.

    Example: strip_wrappers(["thank", "you"]) == ["thank", "you"] (nothing would be left);
             strip_wrappers("michael go to the kitchen now".split()) == ["go", "to", "the", "kitchen"]
    """
    words = list(words)
    return [words[i] for i in kept(words, marked)]


def strip_record(record: dict) -> dict:
    """A corpus record (robocmd.corpus.huric: ``sentence``, ``tokens`` with 1-based ``id``, ``frames`` with token ids)
    with its wrappers removed and the ids renumbered. A wrapper inside a gold span is an error: the
    corpus check says it never is, and a silent change of a gold command would be worse."""
    words = record["sentence"].split()
    keep = kept(words)
    if len(keep) == len(words):
        return record
    new_id = {old + 1: new + 1 for new, old in enumerate(keep)}

    def ids(tokens: list[int], what: str) -> list[int]:
        dropped = [t for t in tokens if t not in new_id]
        if dropped:
            raise ValueError(f"record {record.get('id')}: {what} holds the wrapper word(s) "
                             f"{[words[t - 1] for t in dropped]}; robocmd.text.wrappers must not strip annotated words")
        return [new_id[t] for t in tokens]

    frames = []
    for frame in record.get("frames", []):
        unit = frame["lexical_unit"]
        frames.append({**frame, "lexical_unit": {**unit, "tokens": ids(unit["tokens"], "a lexical unit")},
                       "elements": [{**e, "tokens": ids(e["tokens"], f"element {e['type']}")} for e in frame["elements"]]})
    tokens = [{**t, "id": new_id[t["id"]]} for t in record.get("tokens", []) if t["id"] in new_id]
    return {**record, "sentence": " ".join(words[i] for i in keep), "tokens": tokens, "frames": frames}
