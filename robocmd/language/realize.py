"""Plain words for a command: the realizer, and the lines a robot speaks with it (issue 39).

``realize(command)`` says a command's action list in English with the command's own words for its elements
(every element value is a span of the sentence, kept as said):

    >>> realize({"frames": [{"frame": "Bringing", "elements": {"Theme": "the book", "Goal": "to the kitchen"}}]})
    'bring the book to the kitchen'

How a frame is said:
- its verb: ``VERBS``, from HuRIC's training split by one rule (``verbs_from_lexicon``): the frame's most frequent
  verb among those training gives to this frame alone (seen 3 times or more), else its most frequent verb. A
  question must tell readings apart by their words, so Taking says "grab" ("take" is Taking's verb 39 times in
  training, Bringing's 30), Change_operational_state "switch" ("turn" is Change_direction's too). Each is a verb that
  grammars/frame_verbs.tsv lists for its frame (a test checks it). With ``sentence`` (the words the command was
  read from), a verb of the sentence that the frame list gives to this frame alone is said instead: "open the door"
  stays "open", not the table's "close", "disconnect" stays "disconnect";
- the one addressed (an Agent, Donor, Inspector, Perceiver, Cognizer or mover Theme whose words are "you", or the
  "'s" of "let 's") is not said: an imperative has no subject;
- the other elements in the action list's order (grammars/actions.yaml, the order a command is written in), with
  two rules of English word order: a Beneficiary or Recipient said without a preposition comes first ("bring me my
  jacket"), one with a preposition after the object ("give the cup to john"); a one-word particle (Operational_state
  "on", Direction "back") comes right after the verb, or after a pronoun object ("switch on the tv", "switch it on");
- a statement frame (Being_located, Being_in_category) is a clause with "is": "the sink is in the kitchen", "two
  sinks are in the kitchen", "there is a bed with two lamps" (no place). A Being_located whose words are inside
  the frame before it ("take the book that is in the kitchen") is not said again; one whose Theme is a relative
  pronoun and whose place is not said yet becomes a relative clause of that frame's object.
Frames are joined with "and then" (the robot does them in this order), a statement and an action with "," / "and".
On train and dev, the round trip (stage probes: robocmd/evaluation/probes.py) chose these: "two sinks are" over
"there are two sinks" (+1 of 590), "grab" over "take" for Taking (+11 of 590).

``question(readings)`` asks which reading the person meant, in the robot's voice ("me" becomes "you"):
"Should I bring the book to the kitchen, or grab the book that is in the kitchen?"; one reading is a confirmation
question, and ``still_question`` the one asked of the part of a command the robot can do when it cannot do the
rest ("I can't tell her a joke. Should I still find the woman in the bathroom?"). ``confirmation(command)`` is the
line a robot says before it acts: "I will bring the book to the kitchen."
Neither raises on a valid command; a frame the action list lacks is said with its name as the verb.
"""

from __future__ import annotations

import functools
import re

from robocmd.language.command import GRAMMARS_DIR, element_values, load_action_list
from robocmd.text.unable import VOICE
from robocmd.text.word_classes import PARTICLES as ENGLISH_PARTICLES
from robocmd.text.word_classes import PREPOSITIONS as ENGLISH_PREPOSITIONS

__all__ = ["STATEMENT_FRAMES", "VERBS", "confirmation", "frame_verbs", "question", "realize", "still", "still_question",
           "verbs_from_lexicon"]

# The frame's typical verb: ``verbs_from_lexicon`` on the training lexicon (data/lexicon.json), frozen here so that
# the realizer needs no data file; tests/test_realize.py checks the two agree where the lexicon exists.
VERBS = {
    "Arriving": "enter", "Attaching": "connect", "Bringing": "bring", "Change_direction": "turn",
    "Change_operational_state": "switch", "Closure": "close", "Cotheme": "follow", "Giving": "give",
    "Inspecting": "inspect", "Locating": "find", "Manipulation": "grasp", "Motion": "go",
    "Perception_active": "look", "Placing": "put", "Releasing": "release", "Taking": "grab",
}
# Frames that say where or what a thing is: no verb of action, a clause with "is".
STATEMENT_FRAMES = frozenset({"Being_located", "Being_in_category"})

ADDRESSEE_WORDS = frozenset({"you", "'s"})   # "can you bring ...", "let 's go ..."
DOERS = frozenset({"Agent", "Donor", "Inspector", "Perceiver", "Cognizer", "Theme"})
RECEIVERS = frozenset({"Beneficiary", "Recipient"})
# Words that open an element as a preposition ("to me" against the bare "me"): English's, but "up", "down" and "out",
# which open no element of a valid command ("pick up the cup": a particle), nor "besides".
PREPOSITIONS = ENGLISH_PREPOSITIONS - {"up", "down", "out", "besides"}
# One-word elements that English says next to the verb, as the particle of a phrasal verb: English's particles with
# "over" ("turn over"), but not its adverbs of place and manner ("here", "slowly"), which an element says as words.
PARTICLES = (ENGLISH_PARTICLES | {"over"}) - {"here", "there", "slowly", "quickly", "fast", "carefully", "closely",
                                              "fully", "everywhere", "close"}
OBJECT_PRONOUNS = frozenset("it them him her me us this that these those one".split())
RELATIVE_PRONOUNS = frozenset({"that", "which", "who"})
# The first words of a subject that take "are": "two sinks are in the kitchen", "you are in the bedroom".
PLURAL_SUBJECTS = frozenset("you they we these those two three four five six seven eight nine ten few several many"
                            .split())
@functools.cache
def frame_verbs() -> dict[str, frozenset[str]]:
    """frame -> the verbs grammars/frame_verbs.tsv (FrameNet's lexical units of the frame) lists for it."""
    out: dict[str, set[str]] = {}
    for line in (GRAMMARS_DIR / "frame_verbs.tsv").read_text(encoding="utf-8").splitlines():
        if line.strip() and not line.startswith("#"):
            frame, verb = line.split("\t")[:2]
            out.setdefault(frame.strip(), set()).add(verb.strip().lower())
    return {frame: frozenset(verbs) for frame, verbs in out.items()}


@functools.cache
def _own_verbs() -> dict[str, frozenset[str]]:
    """frame -> the verbs the frame list gives to this frame alone (a sentence's verb that names the frame)."""
    listed = frame_verbs()
    return {frame: frozenset(v for v in verbs if all(v not in o for f, o in listed.items() if f != frame))
            for frame, verbs in listed.items()}


def verbs_from_lexicon(lexicon: dict, min_count: int = 3) -> dict[str, str]:
    """The rule behind ``VERBS``, on a lexicon's counts (``verbs``: verb -> {frame: count}, robocmd.nlu.lexicon):
    each frame's most frequent verb among those the lexicon gives to this frame alone and saw ``min_count`` times,
    so that the verb by itself tells the frame ("take" is Bringing's 30 times: Taking says "grab"); where it has
    none, its most frequent verb ("turn" for Change_direction). Ties: alphabetical. Statement frames have no verb."""
    counts: dict[str, dict[str, int]] = {}
    for verb, frames in lexicon.get("verbs", {}).items():
        for frame, n in frames.items():
            if " " not in verb and frame not in STATEMENT_FRAMES:
                counts.setdefault(frame, {})[verb] = counts.get(frame, {}).get(verb, 0) + n
    out = {}
    for frame, verbs in counts.items():
        ranked = sorted(verbs, key=lambda v: (-verbs[v], v))
        own = [v for v in ranked if set(lexicon["verbs"][v]) == {frame} and verbs[v] >= min_count]
        out[frame] = (own or ranked)[0]
    return dict(sorted(out.items()))


# ---------------------------------------------------------------- one command in English


def realize(command: dict, sentence: str | None = None) -> str:
    """The command's action list in plain English, in the speaker's words (module docstring); "" for no frames."""
    return _join(_clauses(command, sentence, robot_voice=False))


def confirmation(command: dict, sentence: str | None = None) -> str:
    """What the robot says before it acts: "I will bring the book to the kitchen." (statements: "Understood: ...")."""
    clauses = _clauses(command, sentence, robot_voice=True)
    if not clauses:
        return "I have nothing to do."
    statements = [text for kind, text in clauses if kind == "statement"]
    actions = [(kind, text) for kind, text in clauses if kind == "action"]
    lines = []
    if statements:
        lines.append(f"Understood: {_join([('statement', s) for s in statements])}.")
    if actions:
        lines.append(f"I will {_join(actions)}.")
    return _capital(" ".join(lines))


def question(readings: list[dict], sentence: str | None = None) -> str:
    """Which reading did the person mean: "Should I bring the book to the kitchen, or take the book that is in the
    kitchen?". A reading is a command ({"frames": ...}) or a dict holding one under "command". One reading: the
    confirmation question "Should I bring the book to the kitchen?"."""
    asked = []
    for reading in readings:
        clauses = _clauses(_command_of(reading), sentence, robot_voice=True)
        if not clauses:
            continue
        if clauses[0][0] == "action":
            asked.append(f"I {_join(clauses)}" if not asked else _join(clauses))
        else:
            asked.append(f"do you mean that {_join(clauses)}")
    if not asked:
        return "What should I do?"
    first = asked[0]
    opening = f"Should {first}" if first.startswith("I ") else _capital(first)
    if len(asked) == 1:
        return f"{opening}?"
    return f"{opening}, {', '.join('or ' + a for a in asked[1:])}?" if len(asked) == 2 else \
        f"{opening}, {', '.join(asked[1:-1])}, or {asked[-1]}?"


def still_question(readings: list[dict], sentence: str | None = None) -> str:
    """``question``, asked of the part of a command the robot can do when it cannot do the rest (robocmd.text.unable):
    "Should I still find the woman in the bathroom?" (the robot has just said "I can't tell her a joke.").

    Example: still_question([{"frames": [{"frame": "Motion", "elements": {"Goal": "to the kitchen"}}]}])
             == "Should I still go to the kitchen?"
    """
    return still(question(readings, sentence))


def still(asked: str) -> str:
    """A confirmation question asked again of what is left: "Should I go?" -> "Should I still go?"; another question
    as it is."""
    return f"Should I still {asked[len('Should I '):]}" if asked.startswith("Should I ") else asked


def _command_of(reading: dict) -> dict:
    return reading["command"] if isinstance(reading.get("command"), dict) else reading


# ---------------------------------------------------------------- clauses


def _clauses(command: dict, sentence: str | None, robot_voice: bool) -> list[tuple[str, str]]:
    """[(kind, words)] per frame that is said: kind "action" or "statement"."""
    sentence_words = _words(sentence) if isinstance(sentence, str) else []
    said: list[dict] = []   # per clause: kind, verb (actions), parts [(element, words)], or text (statements)
    used_verb = -1
    for frame in command.get("frames") or []:
        name, elements = frame["frame"], frame.get("elements") or {}
        if name == "Being_located" and said:
            before = said[-1]
            if _said_inside(elements, [w for _, v in before["parts"] for w in v.split()]):
                continue   # "the book that is in the kitchen", "a bathroom where the door is on the right"
            place = _first(elements, "Location") or _first(elements, "Place")
            if _relative(elements) and place and before["kind"] == "action":
                _attach_relative(before["parts"], f"{_first(elements, 'Theme')} is {place}")
                continue
        if name in STATEMENT_FRAMES:
            said.append({"kind": "statement", "parts": [(e, v) for e in elements for v in element_values(elements[e])],
                         "text": _statement(name, elements, robot_voice)})
            continue
        verb, used_verb = _verb(name, sentence_words, used_verb)
        said.append({"kind": "action", "verb": verb, "parts": _ordered(name, elements)})
    return [(c["kind"], c["text"] if c["kind"] == "statement" else
             " ".join([c["verb"]] + [_voice(v, robot_voice) for _, v in c["parts"]])) for c in said]


def _attach_relative(parts: list[tuple[str, str]], relative: str) -> None:
    """"that is on the table" after the object of the frame before (its first noun phrase that is not a receiver)."""
    for i, (element, value) in enumerate(parts):
        if element not in RECEIVERS and not _particle(value) and value.split()[0].lower() not in PREPOSITIONS:
            parts[i] = (element, f"{value} {relative}")
            return
    if parts:
        element, value = parts[-1]
        parts[-1] = (element, f"{value} {relative}")


def _join(clauses: list[tuple[str, str]]) -> str:
    out = ""
    for i, (kind, text) in enumerate(clauses):
        if i == 0:
            out = text
        elif kind == "action" and clauses[i - 1][0] == "action":
            out += f" and then {text}"
        elif kind == "action":
            out += f", {text}"
        else:
            out += f" and {text}"
    return out


def _verb(frame: str, sentence_words: list[str], after: int) -> tuple[str, int]:
    """The sentence's own verb of this frame after position ``after`` (module docstring), else the table's."""
    own = _own_verbs().get(frame, frozenset())
    for i in range(after + 1, len(sentence_words)):
        if sentence_words[i] in own:
            return sentence_words[i], i
    return VERBS.get(frame, frame.lower().replace("_", " ")), after


def _ordered(frame: str, elements: dict) -> list[tuple[str, str]]:
    """(element, words) in the order they are said, one pair per value; the addressee left out."""
    rules = load_action_list().element_rules.get(frame, tuple(elements))
    rank = {e: i for i, e in enumerate(rules)}
    values = [(e, " ".join(v.split())) for e in elements for v in element_values(elements[e])]
    values = [(e, v) for e, v in values if v and not (e in DOERS and v.lower() in ADDRESSEE_WORDS)]
    objects = [rank.get(e, len(rank)) for e, v in values if e not in RECEIVERS and not _particle(v)
               and v.split()[0].lower() not in PREPOSITIONS]
    first_object = min(objects) if objects else None

    def key(pair: tuple[str, str]) -> float:
        element, value = pair
        position = rank.get(element, len(rank))
        if element in RECEIVERS:
            if value.split()[0].lower() not in PREPOSITIONS:
                return -2   # "bring me the book"
            if first_object is not None:
                return max(position, first_object + 0.5)   # "give the cup to john"
        return position

    ordered = sorted(values, key=key)
    particles = [p for p in ordered if _particle(p[1])]
    if not particles:
        return ordered
    rest = [p for p in ordered if not _particle(p[1])]
    # "switch on the tv", but "switch it on": a pronoun object stays between the verb and its particle
    at = 1 if rest and rest[0][1].lower() in OBJECT_PRONOUNS else 0
    return rest[:at] + particles + rest[at:]


def _particle(value: str) -> bool:
    return value.lower() in PARTICLES


def _statement(frame: str, elements: dict, robot_voice: bool) -> str:
    theme = _first(elements, "Theme") or _first(elements, "Item") or "it"
    rest = [v for e in ("Location", "Place", "Category") for v in element_values(elements.get(e, []))]
    subject = " and ".join(element_values(elements.get("Theme") or elements.get("Item") or theme))
    first = subject.split()[0].lower()
    last = subject.split()[-1].lower()
    plural = first in PLURAL_SUBJECTS or " and " in subject or \
        (len(subject.split()) > 1 and last.endswith("s") and not last.endswith("ss"))   # "the keys are"
    copula = "are" if plural else "is"
    if robot_voice and subject.lower() == "you":
        subject, copula = "I", "am"
    else:
        subject = _voice(subject, robot_voice)
    tail = " ".join(_voice(v, robot_voice) for v in rest)
    if frame == "Being_located" and not rest:
        return f"there {copula} {subject}"   # "there is a bed with two lamps"
    return " ".join(w for w in (subject, copula, tail) if w)


def _said_inside(elements: dict, said: list[str]) -> bool:
    """Whether a Being_located's words are inside the element words said before it: its place, and its Theme unless
    that is a pronoun (the relative "that" or "which" may stand before the place)."""
    text = " ".join(said)
    place = _first(elements, "Location") or _first(elements, "Place")
    theme = _first(elements, "Theme")
    return bool(place) and _contains(text, place) and (theme.lower() in OBJECT_PRONOUNS | RELATIVE_PRONOUNS
                                                        or not theme or _contains(text, theme))


def _relative(elements: dict) -> bool:
    theme = _first(elements, "Theme")
    return bool(theme) and theme.lower() in RELATIVE_PRONOUNS


# ---------------------------------------------------------------- words


def _first(elements: dict, element: str) -> str:
    values = element_values(elements[element]) if element in elements else []
    return " ".join(values[0].split()) if values else ""


def _contains(text: str, phrase: str) -> bool:
    return f" {phrase.lower()} " in f" {text.lower()} "


def _voice(text: str, robot_voice: bool) -> str:
    """The person's words in the robot's mouth ("my jacket" -> "your jacket"), or as they were."""
    if not robot_voice:
        return text
    return " ".join(VOICE.get(w.lower(), w) for w in text.split())


def _words(sentence: str) -> list[str]:
    return re.findall(r"[a-z']+", sentence.lower()[:2000])


def _capital(text: str) -> str:
    return text[:1].upper() + text[1:]
