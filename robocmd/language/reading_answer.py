"""Which offered reading a person's answer picks, after "Should I bring the book to the kitchen, or grab the book
that is in the kitchen?" (robocmd.language.realize.question; issue 39, item 4).

``read_reading_answer(offered, answer)`` -> one of
- ``{"kind": "chosen", "index": i}``: ``offered[i]`` is the reading meant;
- ``{"kind": "cancel"}``: the person calls the action off ("cancel", "never mind", "stop", "forget it");
- ``{"kind": "none"}``: the answer fits no offered reading, or several ("no" to a one-reading confirmation,
  "neither", "the kitchen" when both readings say it, "hmm"): the caller asks again.
An offered reading is a command ({"frames": ...}) or a dict holding one under "command", as ``question`` takes them.

What picks a reading, in this order:
1. a cancel (robocmd.text.answer_words: the referent question's cancel words, less the bare "no");
2. a no, "neither", "none of them": none; a leading "no" that goes on corrects ("no, the second one");
3. "yes", "yeah", "sure" alone: the one reading when one was offered to confirm, else none (yes to which?);
4. an ordinal: "the first", "the second one", "number two", "option 2", "2", "the last"; "not the first" of two
   is the other one;
5. words only one reading has: each word of the answer (fillers such as "it", "the one", "i mean" set aside) is
   looked up in each reading's realized words and the verbs grammars/frame_verbs.tsv lists for its frames; a word
   that some readings have and some lack points to those that have it. The reading with the most such words
   wins, when it is alone with that count: "bring it" and "to the kitchen" pick the Bringing reading, "grab" or
   "carry" the one whose frame they name. "take" is a verb of Bringing and Taking both: it picks neither.
It never raises: an answer that is not text, empty, or huge (read from its first 500 characters), or offered
readings that are not commands, give none (or cancel, for a cancel). At most ``MAX_OFFERED`` readings are read.
"""

from __future__ import annotations

from robocmd.language.realize import frame_verbs, realize
from robocmd.text.answer_words import NEGATIONS, NONE, POLITENESS, YES, answer_words, is_cancel, ordinal

MAX_OFFERED = 10   # a question offers at most three; more are not read (bounded work)
MAX_WORDS = 60
# Words of an answer that say nothing about which reading: pronouns, determiners, "i mean", "the one".
FILLERS = frozenset("i me mean meant want wanted would like d you it its that this these those one ones the a an "
                    "do should is s yes yeah yep sure ok okay please oh well um uh no not".split())
YES_WORDS = frozenset(w for phrase in YES for w in phrase.split())
NO_WORDS = frozenset({"no", "nope", "nah"})
CHOSEN, NONE_ANSWER, CANCEL = "chosen", {"kind": "none"}, {"kind": "cancel"}


def read_reading_answer(offered: list[dict], answer: str) -> dict:
    """The reading an answer picks (module docstring): {"kind": "chosen", "index": i}, {"kind": "cancel"} or
    {"kind": "none"}."""
    words = answer_words(answer)[:MAX_WORDS]
    if not words:
        return dict(NONE_ANSWER)
    if is_cancel(words):
        return dict(CANCEL)
    readings = list(offered[:MAX_OFFERED]) if isinstance(offered, (list, tuple)) else []
    if not readings:
        return dict(NONE_ANSWER)
    core = [w for w in words if w not in POLITENESS]
    said = " ".join(core)
    if not core or said in NEGATIONS or said in NONE:
        return dict(NONE_ANSWER)
    while len(core) > 1 and core[0] in NO_WORDS:   # "no, the second one" corrects
        core = core[1:]
    if " ".join(core) in YES or all(w in YES_WORDS for w in core):
        return _chosen(0) if len(readings) == 1 else dict(NONE_ANSWER)
    while len(core) > 1 and core[0] in YES_WORDS:  # "yes, the first one", "yeah bring it"
        core = core[1:]
    if core[0] == "not" and len(core) > 1:       # "not the first one": of two, the other
        picked = _pick(readings, core[1:])
        return _chosen(1 - picked) if picked is not None and len(readings) == 2 else dict(NONE_ANSWER)
    picked = _pick(readings, core)
    return _chosen(picked) if picked is not None else dict(NONE_ANSWER)


def _pick(readings: list, core: list[str]) -> int | None:
    """The index of the one reading the words name, by position or by words only it has; None when none or several."""
    position = ordinal(core, len(readings))
    if position is not None:
        return position - 1 if 1 <= position <= len(readings) else None
    vocabularies = [_vocabulary(r) for r in readings]
    scores = [0] * len(readings)
    for word in {_stem(w) for w in core if w not in FILLERS}:
        having = [i for i, vocabulary in enumerate(vocabularies) if word in vocabulary]
        if 0 < len(having) < len(readings):
            for i in having:
                scores[i] += 1
    best = max(scores)
    return scores.index(best) if best and scores.count(best) == 1 else None


def _vocabulary(reading: object) -> frozenset[str]:
    """A reading's words as the question said them, and the verbs of its frames; empty for what is not a command."""
    command = reading.get("command") if isinstance(reading, dict) and isinstance(reading.get("command"), dict) \
        else reading
    if not isinstance(command, dict) or not _is_command(command):
        return frozenset()
    words = {_stem(w) for w in answer_words(realize(command))}
    for frame in command["frames"]:
        words |= frame_verbs().get(frame["frame"], frozenset())
    return frozenset(words)


def _is_command(command: dict) -> bool:
    frames = command.get("frames")
    return isinstance(frames, list) and all(
        isinstance(f, dict) and isinstance(f.get("frame"), str) and isinstance(f.get("elements", {}), dict)
        and all(isinstance(v, str) or (isinstance(v, list) and all(isinstance(x, str) for x in v))
                for v in f.get("elements", {}).values())
        for f in frames)


def _stem(word: str) -> str:
    """Plural and singular as one word ("mugs", "mug"); good enough for telling two readings apart."""
    return word[:-1] if len(word) > 3 and word.endswith("s") and not word.endswith("ss") else word


def _chosen(index: int) -> dict:
    return {"kind": CHOSEN, "index": index}
