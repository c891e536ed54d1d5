"""The one input normalizer: text as people type it -> the surface the models learned (HuRIC's).

Every method calls ``normalize`` on its input, in training and in inference alike, so that
"Robot, can you put the TV on?" and "robot can you put the tv on" are the same command.

What HuRIC's surface is (all 656 sentences of HuRIC 2.1 read; 34 distinct characters):
- lower case only: not one capital letter. So everything is lower-cased; the models never saw
  a capital, and the metric lower-cases values anyway. Names ("john", "vittorio") are lower
  case in HuRIC too, so nothing is lost that the corpus keeps.
- no punctuation at all: no comma, no final . ! ?, and run-on sentences where a writer puts a
  full stop or a comma ("i lost my ring in the living room can you search for it maybe it 's
  near the sofa"). So the marks of written prose (. , ; : ! ? quotes, brackets, dashes, ...)
  are dropped wherever they stand.
- Penn-Treebank clitics, split off the word: "let 's", "it 's", "there 's", "vittorio 's",
  "i 'm", "i 'd", "do n't". The same tokenizer also writes "you 're", "we 'll", "i 've",
  "ca n't" and "wo n't", which HuRIC does not happen to contain; they are split the same way.
- hyphens inside words ("t-shirt", "bath-tub") and digits ("by 60 degrees") are kept.

Symbols that prose does not use (``{ } [ ] < > / \\ @ # $ % & * _ + = | ~ ^ `` and emoji) are
kept, one token each: HuRIC has none, so they tell a non-command (JSON, code, noise) from a
command instead of being silently turned into words.

Character-level clean-up: compatibility forms are folded (NFKC: full-width letters, ligatures),
typographic apostrophes and quotes (’ ‘ ´ “ ”) become ASCII, format characters (zero-width
joiners, soft hyphens, byte-order marks) are deleted, and control characters separate words
like whitespace does.

``normalize`` never raises on a ``str``, is pure, and is a fixed point on HuRIC:
``normalize(s).text == s`` for every HuRIC sentence, and ``normalize`` is idempotent.
Speed: ``python -m robocmd.text.normalize`` prints microseconds per call over the corpus.
"""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass
from functools import lru_cache

# Typographic forms people's keyboards and phones produce, mapped before anything else.
_APOSTROPHES = "\u2018\u2019\u201a\u201b\u02bc\u2032\u00b4\uff07"  # ‘ ’ ‚ ‛ ʼ ′ ´ ＇
_QUOTES = "\u201c\u201d\u201e\u201f\u2033\u00ab\u00bb"  # “ ” „ ‟ ″ « »
_HYPHENS = "\u2010\u2011"  # the hyphen and the non-breaking hyphen (NFKC leaves U+2010 alone)
_CHAR_MAP = {**{c: "'" for c in _APOSTROPHES}, **{c: '"' for c in _QUOTES}, **{c: "-" for c in _HYPHENS},
             "\u200b": " "}  # the zero-width space breaks words; the other format characters join them

# ASCII punctuation that is code rather than prose: kept as a token of its own.
_CODE_PUNCTUATION = set("{}[]/\\@#%&*_")
# Characters that join digits inside one number: 1.5, 3,000, 10:30.
_DIGIT_JOINERS = set(".,:")
# The clitics a Penn-Treebank tokenizer splits off after an apostrophe.
_CLITICS = ("s", "m", "d", "re", "ve", "ll")
_CLITIC_SUFFIX = re.compile(r"^(.+?)('(?:s|m|d|re|ve|ll)|n't)$")

# Character classes the scanner works on.
_WORD, _MARK, _APOSTROPHE, _HYPHEN, _JOINER, _SYMBOL, _SPACE, _DROP = range(8)


@dataclass(frozen=True)
class Normalized:
    """The normalized words; ``offsets[i]`` is the [start, end) span of ``words[i]`` in the original text."""

    text: str
    words: tuple[str, ...]
    offsets: tuple[tuple[int, int], ...]


@lru_cache(maxsize=4096)
def _map_char(char: str) -> str:
    """One input character as zero or more normalized characters, iterated to a fixed point.

    Example: "Ａ" (full-width) -> "a";  "’" -> "'";  "ﬁ" -> "fi";  "\\u00ad" (soft hyphen) -> "".
    """
    mapped = char
    for _ in range(4):
        step = "".join(unicodedata.normalize("NFKC", _CHAR_MAP.get(c, c)).lower() for c in mapped)
        if step == mapped:
            break
        mapped = step
    # format characters (soft hyphen, zero-width joiners, BOM, direction marks) sit inside words
    return "".join(c for c in mapped if unicodedata.category(c) != "Cf")


@lru_cache(maxsize=4096)
def _char_class(char: str) -> int:
    if char.isalnum():
        return _WORD
    if char == "'":
        return _APOSTROPHE
    if char == "-":
        return _HYPHEN
    if char in _DIGIT_JOINERS:
        return _JOINER
    if char in _CODE_PUNCTUATION:
        return _SYMBOL
    category = unicodedata.category(char)
    if char.isspace() or category in ("Cc", "Zs", "Zl", "Zp"):
        return _SPACE
    if category[0] == "M":
        return _MARK
    if category[0] == "S" or category in ("Co", "Cn"):
        return _SYMBOL
    return _DROP  # prose punctuation (P*) and lone surrogates (Cs)


def _mapped(text: str) -> tuple[str, list[int]]:
    """The mapped text and, for each of its characters, the index of the original character."""
    if text.isascii():
        return text.lower(), list(range(len(text)))
    chars, origins = [], []
    for index, char in enumerate(text):
        for out in _map_char(char):
            chars.append(out)
            origins.append(index)
    return "".join(chars), origins


def _scan(text: str) -> list[tuple[int, int]]:
    """[start, end) spans of the raw tokens of the mapped text, before clitics are split."""
    classes = [_char_class(c) for c in text]
    n = len(text)

    def wordish(i: int) -> bool:
        return 0 <= i < n and classes[i] in (_WORD, _MARK)

    def clitic_at(i: int) -> bool:
        """An apostrophe at i that starts a clitic standing alone: "let 's", "i 'm"."""
        for clitic in _CLITICS:
            end = i + 1 + len(clitic)
            if text.startswith(clitic, i + 1) and not wordish(end):
                return True
        return False

    spans = []
    i = 0
    while i < n:
        kind = classes[i]
        if kind == _SYMBOL:
            spans.append((i, i + 1))
            i += 1
            continue
        if not (kind == _WORD or (kind == _APOSTROPHE and clitic_at(i))):
            i += 1  # spaces, dropped punctuation, and marks with no letter to sit on
            continue
        start, i = i, i + 1
        while i < n:
            kind = classes[i]
            if kind in (_WORD, _MARK):
                i += 1
            elif kind in (_APOSTROPHE, _HYPHEN) and classes[i - 1] in (_WORD, _MARK) and i + 1 < n \
                    and classes[i + 1] == _WORD:
                i += 1  # "t-shirt", "don't", "o'clock"
            elif kind == _JOINER and text[i - 1].isdigit() and i + 1 < n and text[i + 1].isdigit():
                i += 1  # "1.5", "10:30"
            else:
                break
        spans.append((start, i))
    return spans


def _split_clitics(word: str) -> list[str]:
    """Penn-Treebank clitic splitting of one word.

    Example: "let's" -> ["let", "'s"];  "don't" -> ["do", "n't"];  "shouldn't've" -> ["should", "n't", "'ve"].
    """
    parts: list[str] = []
    while True:
        match = _CLITIC_SUFFIX.match(word)
        if not match:
            return [word, *parts]
        word = match.group(1)
        parts.insert(0, match.group(2))


def normalize(text: str) -> Normalized:
    """The words of ``text`` on HuRIC's surface, with their spans in ``text``.

    Example:
        >>> normalize("Robot, can you put the TV on?").text
        'robot can you put the tv on'
        >>> normalize("Let’s go to Vittorio's room!").words
        ('let', "'s", 'go', 'to', 'vittorio', "'s", 'room')
        >>> normalize("Don't!").offsets
        ((0, 2), (2, 5))
    """
    mapped, origins = _mapped(text)
    words: list[str] = []
    offsets: list[tuple[int, int]] = []
    for start, end in _scan(mapped):
        position = start
        for part in _split_clitics(mapped[start:end]):
            stop = position + len(part)
            words.append(part)
            offsets.append((origins[position], origins[stop - 1] + 1))
            position = stop
    return Normalized(" ".join(words), tuple(words), tuple(offsets))


# ---------------------------------------------------------------------------------------------
# The reverse direction, for tests and training-data augmentation: HuRIC -> how a person types it.

# The leading vocatives of HuRIC ("robot ...", "john can you ...", "michael go ..."), optionally
# after an interjection ("hey robot", "sorry robot", "please robot").
_VOCATIVES = ("robot", "john", "michael")
_INTERJECTIONS = ("hey", "sorry", "please")
# Openers that make a sentence a question, after any vocative; "please" may follow the opener.
_QUESTION_OPENERS = (
    "can you", "could you", "would you", "will you", "may you", "do you", "is there", "are there",
    "where is", "where are", "why do n't you", "why don't you", "what", "who", "how",
)
_JOINED_CLITICS = {"ca n't": "can't", "wo n't": "won't"}


def as_typed(sentence: str) -> str:
    """A HuRIC sentence as a person types it: capital, comma after a vocative, clitics joined, end mark.

    Deterministic, and ``normalize(as_typed(s)).text == s`` for every HuRIC sentence.

    Example:
        >>> as_typed("robot can you put the tv on")
        'Robot, can you put the tv on?'
        >>> as_typed("let 's go to the guest bedroom")
        "Let's go to the guest bedroom."
        >>> as_typed("robot why do n't you go around and search for my hat")
        "Robot, why don't you go around and search for my hat?"
        >>> as_typed("hey robot take the book and put it in the oven")
        'Hey robot, take the book and put it in the oven.'
        >>> as_typed("i 'm tired switch off the light please")
        "I'm tired switch off the light please."
    """
    words = sentence.split()
    if not words:
        return ""
    lead = 0
    if words[0] in _INTERJECTIONS and len(words) > 1 and words[1] in _VOCATIVES:
        lead = 2
    elif words[0] in _VOCATIVES and len(words) > 1:
        lead = 1
    rest = " ".join(words[lead:])
    question = any(rest == opener or rest.startswith(opener + " ") for opener in _QUESTION_OPENERS)

    text = " ".join(words)
    for split, joined in _JOINED_CLITICS.items():
        text = re.sub(rf"\b{split}\b", joined, text)
    text = re.sub(r" (n't|'(?:s|m|d|re|ve|ll))\b", r"\1", text)
    text = re.sub(r"\bi\b(?='|\s|$)", "I", text)
    if lead:
        # the vocative words open the text unchanged: HuRIC has no clitic right after a vocative
        vocative = " ".join(words[:lead])
        text = vocative + "," + text[len(vocative):]
    return text[0].upper() + text[1:] + ("?" if question else ".")

