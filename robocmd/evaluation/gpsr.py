"""The parser scored on the GPSR paraphrases (issue 46): does it act, name the right action, keep the named things?

The data (``gpsr.dir`` of params.yaml, ../shared/gpsr; its SOURCE file says where it comes from): para_train.txt
alternates a crowd worker's paraphrase of a RoboCup@Home GPSR command and the command's lambda form
(``( bring ( lambda $1 e ( is_a $1 " <object> " ) ) )``, entities anonymized; ``UNKNOWN`` where none was recorded),
and the 2018 generator's knowledge base: objects.xml (objects, their categories, where they are kept), names.xml
(people's names), locations.xml (rooms and the places in them).

HuRIC's frames and GPSR's forms are different languages, so a result is scored by what both can say:

- a form's *kinds* are its command predicates in order of appearance, wherever they stand in it (COMMAND_PREDICATES:
  bring, put, find, follow, guide, go, and the frame-less say, count, pour, answer); a form that begins with follow
  counts as follow alone ("follow him to the kitchen" is one Cotheme with its Goal). Bare ``UNKNOWN`` forms are left
  out (an ``UNKNOWN`` argument inside a form is just an atom);
- a form whose every kind is one of the six FRAME_KINDS is *framed*: the frames can express its actions. Then
  ``acted``: the output has a frame; ``right``: each kind needs, in order, an output frame of one of its frames
  (FRAME_KINDS; other frames may come between); ``kept``: every knowledge-base name in the words (an object, a category,
  a person's name, a room, a place: longest match first, whole words, case-insensitive) lies inside some element of
  some output frame; ``both``: right and kept;
- any other form is *frame-less* (it holds say, count, pour or answer: actions no HuRIC frame does) and is scored
  apart: ``acted``, and ``another``: an output frame none of whose usual verbs (the lexicon's verbs of the frame and
  grammars/frame_verbs.tsv's, with their simple inflections) is in the words: the command read as another action.

Figures are shares over the framed or the frame-less commands, and per action (a form's first kind). With ``--map``
every command is parsed with one map of the knowledge base's arena (``arena_map``: its rooms, the places in them,
the objects where the knowledge base keeps them, its people), as a robot in that arena would hold.

CLI (the lead engineer's loop; stage gpsr writes metrics/gpsr.json):

    python -m robocmd.evaluation.gpsr --method grammar_nlu [--map] [--limit N] [--misses misses.jsonl]
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import time
import xml.etree.ElementTree as ET
from collections.abc import Callable, Iterable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

from robocmd.language.command import element_values
from robocmd.text.normalize import normalize
from robocmd.text.unable import statement
from robocmd.text.verb_forms import IRREGULAR, regular_forms
from robocmd.text.word_classes import PREPOSITIONS

SPLIT_FILE = "para_train.txt"
KB_FILES = ("objects.xml", "names.xml", "locations.xml")
DIR_PARAM = "gpsr.dir"  # the params.yaml key that names the data folder

# Each framed command predicate and the output frames that can express it (HuRIC reads "go get a book for me" as Taking).
FRAME_KINDS: dict[str, tuple[str, ...]] = {
    "bring": ("Bringing", "Giving", "Taking"),
    "put": ("Placing", "Bringing"),
    "find": ("Locating",),
    "follow": ("Cotheme",),
    "guide": ("Cotheme", "Bringing"),
    "go": ("Motion", "Arriving", "Entering"),
}
SAYING_KINDS = ("say", "count", "answer")   # the frame-less kinds a robot can only refuse: it cannot say or count
DOABLE_FRAMES = frozenset(f for frames in FRAME_KINDS.values() for f in frames)
FRAMELESS_KINDS = ("say", "count", "pour", "answer")  # the command predicates no HuRIC frame expresses
COMMAND_PREDICATES = frozenset(FRAME_KINDS) | frozenset(FRAMELESS_KINDS)
UNKNOWN = "UNKNOWN"
FIGURES = ("acted", "right", "kept", "both")          # framed commands
FRAMELESS_FIGURES = ("acted", "another", "stated")    # frame-less commands
MIXED_FIGURES = ("held",)   # frame-less commands whose words hold a framed part ("find the woman and tell her a joke")


class GpsrError(ValueError):
    """What is wrong with the GPSR data, where (file:line), and how to fix it."""


# ---------------------------------------------------------------- lambda forms


@dataclass(frozen=True)
class Atom:
    """A quoted argument of a form (``" <name> "`` -> Atom("<name>"))."""
    text: str


_TOKEN = re.compile(r'\s*(?:(\()|(\))|"([^"]*)"|([^\s()"]+))')


def parse_form(text: str) -> list:
    """A lambda form as nested lists: symbols are str, quoted arguments Atom; raises ValueError saying what is wrong.

    Example: parse_form('( go " <room> " )') == ["go", Atom("<room>")]
    """
    stack: list[list] = [[]]
    pos, text = 0, text.strip()
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if not match or match.end() == pos:
            raise ValueError(f"unreadable at character {pos + 1} ({text[pos:pos + 12]!r}: an unclosed quote?)")
        pos = match.end()
        opening, closing, quoted, symbol = match.groups()
        if opening:
            stack.append([])
        elif closing:
            if len(stack) == 1:
                raise ValueError(f"')' at character {pos} closes nothing")
            done = stack.pop()
            stack[-1].append(done)
        elif quoted is not None:
            stack[-1].append(Atom(quoted.strip()))
        else:
            stack[-1].append(symbol)
    if len(stack) > 1:
        raise ValueError(f"{len(stack) - 1} '(' never closed")
    if len(stack[0]) != 1:
        raise ValueError(f"{len(stack[0])} expressions where one form should be" if stack[0] else "empty form")
    return stack[0][0]


def predicates(form) -> list[str]:
    """The command predicates of a parsed form, in order of appearance (pre-order: outer before inner)."""
    found: list[str] = []

    def walk(node) -> None:
        if isinstance(node, list):
            if node and isinstance(node[0], str) and node[0] in COMMAND_PREDICATES:
                found.append(node[0])
            for child in node:
                walk(child)

    walk(form)
    return found


def kinds_of(form) -> tuple[str, ...]:
    """The kinds a form is scored by: its command predicates in order; one that begins with follow is follow alone.

    Example: kinds_of(parse_form('( sequence ( follow ( lambda $1 e ( person $1 ) ) ) ( go " <room> " ) )')) == ("follow",)
    """
    found = predicates(form)
    if found and found[0] == "follow":
        return ("follow",)
    return tuple(found)


def is_framed(kinds: Sequence[str]) -> bool:
    """Whether the frames can express every action of the form (all its kinds are FRAME_KINDS)."""
    return bool(kinds) and all(k in FRAME_KINDS for k in kinds)


# ---------------------------------------------------------------- the split


@dataclass(frozen=True)
class Command:
    line: int                    # the paraphrase's line in the file (1-based)
    sentence: str                # the paraphrase
    form: str                    # its lambda form, as written
    kinds: tuple[str, ...]       # kinds_of(form)

    @property
    def framed(self) -> bool:
        return is_framed(self.kinds)

    @property
    def action(self) -> str:
        """The form's action: its first kind."""
        return self.kinds[0]


def read_split(path: str | Path) -> tuple[list[Command], int]:
    """The scored commands of a para_train.txt and the number of UNKNOWN forms left out.

    Raises GpsrError naming file:line and the fix where a line is not what it should be.
    """
    path = Path(path)
    if not path.is_file():
        raise GpsrError(f"{path}: no such file; set {DIR_PARAM} in params.yaml (or --dir) to the folder holding "
                        f"{SPLIT_FILE} and {', '.join(KB_FILES)}")
    lines = path.read_text(encoding="utf-8").splitlines()
    while lines and not lines[-1].strip():
        lines.pop()
    hint = "the file alternates a paraphrase line and its lambda form line (or UNKNOWN)"
    if len(lines) % 2:
        raise GpsrError(f"{path}:{len(lines)}: the last paraphrase has no form line; {hint}")
    commands, unknown = [], 0
    for i in range(0, len(lines), 2):
        sentence, form = lines[i].strip(), lines[i + 1].strip()
        if not sentence or sentence.startswith("(") or sentence == UNKNOWN:
            raise GpsrError(f"{path}:{i + 1}: expected a paraphrase, found {lines[i][:60]!r}; {hint}: a line is "
                            f"missing or doubled above it")
        if form == UNKNOWN:
            unknown += 1
            continue
        if not form.startswith("("):
            raise GpsrError(f"{path}:{i + 2}: expected the lambda form of {sentence[:40]!r}, found {form[:60]!r}; "
                            f"{hint}: a line is missing or doubled above it")
        try:
            parsed = parse_form(form)
        except ValueError as err:
            raise GpsrError(f"{path}:{i + 2}: malformed lambda form: {err}; write it as an s-expression, "
                            f"e.g. ( go \" <room> \" ), or UNKNOWN") from None
        kinds = kinds_of(parsed)
        if not kinds:
            raise GpsrError(f"{path}:{i + 2}: the form holds no command predicate ({', '.join(sorted(COMMAND_PREDICATES))}); "
                            f"write UNKNOWN if it has none, or add its predicate to robocmd.evaluation.gpsr")
        commands.append(Command(i + 1, sentence, form, kinds))
    return commands, unknown


# ---------------------------------------------------------------- the knowledge base


@dataclass(frozen=True)
class Place:
    name: str
    room: str
    placement: bool
    beacon: bool


@dataclass(frozen=True)
class KnowledgeBase:
    objects: dict[str, str]                  # object -> its category
    homes: dict[str, tuple[str, str]]        # category -> (its default place, that place's room), as the KB says
    names: tuple[str, ...]                   # people's names, each once, in the file's order
    rooms: tuple[str, ...]
    places: tuple[Place, ...]                # a place in two rooms ("sink") is two

    def named_things(self) -> dict[tuple[str, ...], str]:
        """Each name's words (normalized, as the parser sees them) -> its kind (object, category, name, room, place)."""
        found: dict[tuple[str, ...], str] = {}
        for kind, names in (("object", self.objects), ("category", set(self.objects.values())), ("name", self.names),
                            ("room", self.rooms), ("place", [p.name for p in self.places])):
            for name in names:
                found.setdefault(tuple(normalize(name).text.split()), kind)
        found.pop((), None)
        return found


# the renames locations.xml's comment records ("sideboard -> side table"): objects.xml still uses some old names
_RENAMED = {"sideboard": "side table", "night table": "nightstand", "towel rail": "towel rack", "washbasin": "sink"}


def _xml(path: Path):
    if not path.is_file():
        raise GpsrError(f"{path}: no such file; set {DIR_PARAM} in params.yaml (or --dir) to the folder holding "
                        f"{SPLIT_FILE} and {', '.join(KB_FILES)}")
    try:
        return ET.parse(path).getroot()
    except ET.ParseError as err:
        line = err.position[0] if err.position else 0
        raise GpsrError(f"{path}:{line}: not well-formed XML ({err}); restore the file from its source (SOURCE)") from None


def read_kb(folder: str | Path) -> KnowledgeBase:
    """The knowledge base of a GPSR folder (objects.xml, names.xml, locations.xml)."""
    folder = Path(folder)
    objects: dict[str, str] = {}
    homes: dict[str, tuple[str, str]] = {}
    for category in _xml(folder / "objects.xml").iter("category"):
        name = category.get("name", "").strip()
        for obj in category.iter("object"):
            if obj.get("name", "").strip():
                objects.setdefault(obj.get("name").strip(), name)
        where = category.get("defaultLocation", "").strip()
        if name and where:
            homes.setdefault(name, (_RENAMED.get(where, where), category.get("room", "").strip()))
    names = tuple(dict.fromkeys(n.text.strip() for n in _xml(folder / "names.xml").iter("name") if n.text and n.text.strip()))
    rooms, places = [], []
    for room in _xml(folder / "locations.xml").iter("room"):
        rname = room.get("name", "").strip()
        rooms.append(rname)
        for loc in room.iter("location"):
            places.append(Place(loc.get("name", "").strip(), rname, loc.get("isPlacement") == "true",
                                loc.get("isBeacon") == "true"))
    return KnowledgeBase(objects, homes, names, tuple(rooms), tuple(places))


def names_in(words: Sequence[str], things: dict[tuple[str, ...], str]) -> list[tuple[str, ...]]:
    """The knowledge-base names in a sentence's words, longest first at each position, not overlapping.

    Example: names_in("put it on the dining table".split(), {("dining", "table"): "place", ("table",): "place"})
             == [("dining", "table")]
    """
    longest = max((len(t) for t in things), default=0)
    found, i = [], 0
    while i < len(words):
        for n in range(min(longest, len(words) - i), 0, -1):
            if tuple(words[i:i + n]) in things:
                found.append(tuple(words[i:i + n]))
                i += n
                break
        else:
            i += 1
    return found


def _contains(words: Sequence[str], phrase: Sequence[str]) -> bool:
    n = len(phrase)
    return any(tuple(words[i:i + n]) == tuple(phrase) for i in range(len(words) - n + 1))


# Words that open a clause of the command ("..., find ada and ..."), and the requests that may come before its verb.
CLAUSE_BREAK = re.compile(r"[,.;:!?]|\b(?:and|then)\b")
REQUEST_WORDS = frozenset("please can could would will you robot also now first just".split())
# After "go" / "come", the words of going somewhere; "go tell her a joke" is the telling alone.
GOING_WORDS = PREPOSITIONS | frozenset("the back home there here inside outside upstairs downstairs".split())


def opens_doable_clause(sentence: str, verbs: dict[str, set[tuple[str, ...]]]) -> bool:
    """Whether a clause of the sentence opens with a usual verb of a frame the framed kinds take: "go to the bedroom,
    find the woman and tell her a joke" (the part the robot can do of a frame-less command), not "tell the man you
    find in the kitchen a joke" (a relative clause) nor "go tell her a joke" (the going is the telling's).

    Example: opens_doable_clause("Find Ada and tell her a joke", {"Locating": {("find",)}}) is True
    """
    forms = [form for frame in DOABLE_FRAMES for form in verbs.get(frame, ())]
    for clause in CLAUSE_BREAK.split(sentence):
        words = normalize(clause).text.split()
        while words and words[0] in REQUEST_WORDS:
            words = words[1:]
        for form in forms:
            if tuple(words[:len(form)]) == tuple(form):
                after = words[len(form)] if len(words) > len(form) else ""
                if after == "out" and form[0] in ("find", "found", "finds", "finding"):
                    continue   # "find out what ...": to learn, not to locate
                if form[0] not in ("go", "goes", "going", "went", "come", "comes", "came") or after in GOING_WORDS:
                    return True
    return False


# ---------------------------------------------------------------- the arena map

ROOM_SIZE = 10.0      # map units: rooms are squares side by side, three to a row
PLACE_RADIUS = 3.5    # the places of a room stand on a circle around its centre (> NEAR_DISTANCE apart)
OBJECT_STEP = 0.1     # the objects of a place stand at it, a little apart
# places things are put in rather than on
CONTAINERS = frozenset({"cabinet", "cupboard", "drawer", "fridge", "freezer", "microwave", "dishwasher", "wardrobe",
                        "dresser", "bookshelf", "washing machine", "bathroom cabinet", "cutlery drawer", "box", "bag",
                        "bowl", "mug", "glass"})


def _atom(name: str, used: dict[str, int]) -> str:
    stem = re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_") or "thing"
    used[stem] = used.get(stem, 0) + 1
    return f"{stem}_{used[stem]}"


def _type(name: str) -> str:
    return "".join(w.capitalize() for w in re.split(r"[^A-Za-z0-9]+", name) if w) or "Thing"


def arena_map(kb: KnowledgeBase) -> dict:
    """The semantic map (grammars/semantic_map.schema.json) of the knowledge base's arena, as its robot would hold it.

    Rooms side by side (ROOM_SIZE squares); each room's places on a circle inside it; each object at the place its
    category is kept (objects.xml's defaultLocation in its room, else a place of that name in another room, else the
    centre of its room, or of the first room when locations.xml has no such room), named by its name and its
    category; each person standing at one of the beacons in turn; the speaker
    ("me") and the robot ("you") at the first room's centre. Deterministic: the same files give the same map.
    """
    used: dict[str, int] = {}
    entities: list[dict] = []

    def add(name: str, kind: str, refs: Iterable[str], x: float, y: float, contain: bool = False, support: bool = False):
        entities.append({"atom": _atom(name, used), "type": kind, "lexical_references": list(dict.fromkeys(refs)),
                         "coordinates": {"x": round(x, 3), "y": round(y, 3), "z": 0.0},
                         "contain_ability": contain, "support_ability": support})
        return entities[-1]

    centres: dict[str, tuple[float, float]] = {}
    for i, room in enumerate(kb.rooms):
        cx, cy = (i % 3 + 0.5) * ROOM_SIZE, (i // 3 + 0.5) * ROOM_SIZE
        centres[room] = (cx, cy)
        add(room, _type(room), [room.lower()], cx, cy)
    spots: dict[tuple[str, str], tuple[float, float]] = {}
    beacons: list[tuple[float, float]] = []
    for room in kb.rooms:
        here = [p for p in kb.places if p.room == room]
        cx, cy = centres[room]
        for k, place in enumerate(here):
            angle = 2 * math.pi * k / max(1, len(here))
            x, y = cx + PLACE_RADIUS * math.cos(angle), cy + PLACE_RADIUS * math.sin(angle)
            spots[(place.name, room)] = (x, y)
            if place.beacon:
                beacons.append((x, y))
            inside = place.name in CONTAINERS
            add(place.name, _type(place.name), [place.name.lower()], x, y, contain=inside,
                support=place.placement and not inside)
    placed: dict[tuple[str, str], int] = {}
    for obj, category in kb.objects.items():
        where, room = kb.homes.get(category, ("", ""))
        key = (where, room) if (where, room) in spots else next((k for k in spots if k[0] == where), None)
        if key is None:
            x, y = centres.get(room, centres[kb.rooms[0]] if kb.rooms else (0.0, 0.0))
            key = ("", room)
        else:
            x, y = spots[key]
        k = placed[key] = placed.get(key, 0) + 1
        add(obj, _type(obj), [obj.lower(), category.lower()], x + OBJECT_STEP * k, y, contain=obj in CONTAINERS)
    for k, person in enumerate(kb.names):
        x, y = beacons[k % len(beacons)] if beacons else (0.0, 0.0)
        add(person, "Person", [person.lower()], x, y - OBJECT_STEP)
    x, y = centres[kb.rooms[0]] if kb.rooms else (0.0, 0.0)
    add("me", "Person", ["me"], x, y + 1.0)
    add("robot", "Robot", ["robot", "you", "yourself"], x, y - 1.0)
    return {"entities": entities}


# ---------------------------------------------------------------- usual verbs


def verb_forms(verb: str) -> set[tuple[str, ...]]:
    """A verb's simple inflections as word tuples (a phrasal verb inflects its first word).

    Example: sorted(verb_forms("pick up")) == [("pick", "up"), ("picked", "up"), ("picking", "up"), ("picks", "up")]
    """
    head, *rest = verb.lower().split()
    past, ing, third = regular_forms(head)
    forms = {head, past, ing, third, *IRREGULAR.get(head, ())}
    return {(f, *rest) for f in forms}


def usual_verbs(lexicon: dict | None, frame_verbs: str | Path | None) -> dict[str, set[tuple[str, ...]]]:
    """Each frame's usual verbs, inflected: the lexicon's ``verbs`` of the frame and frame_verbs.tsv's."""
    verbs: dict[str, set[str]] = {}
    for verb, frames in ((lexicon or {}).get("verbs") or {}).items():
        for frame in frames:
            verbs.setdefault(frame, set()).add(verb)
    if frame_verbs:
        for line in Path(frame_verbs).read_text(encoding="utf-8").splitlines():
            if line.strip() and not line.startswith("#"):
                frame, _, verb = line.partition("\t")
                if verb.strip():
                    verbs.setdefault(frame.strip(), set()).add(verb.strip())
    return {frame: {f for v in vs if v.split() for f in verb_forms(v)} for frame, vs in verbs.items()}


# ---------------------------------------------------------------- scoring


@dataclass(frozen=True)
class Score:
    action: str
    framed: bool
    acted: bool
    right: bool | None = None     # framed commands
    kept: bool | None = None
    both: bool | None = None
    another: bool | None = None   # frame-less commands
    stated: bool | None = None    # the result says what the robot cannot do (its ``unable``)
    held: bool | None = None      # mixed: the doable kinds' frames, held back until the person confirms them
    missing: tuple[str, ...] = field(default=())   # the names no element holds


def right_action(kinds: Sequence[str], frames: Sequence[str]) -> bool:
    """Each kind, in order, has an output frame of its kind; other frames may come between.

    Example: right_action(("follow",), ["Motion", "Cotheme"]) is True; right_action(("go", "find"), ["Locating",
    "Motion"]) is False
    """
    at = 0
    for kind in kinds:
        allowed = FRAME_KINDS.get(kind, ())
        while at < len(frames) and frames[at] not in allowed:
            at += 1
        if at == len(frames):
            return False
        at += 1
    return True


def score(command: Command, output: dict, things: dict[tuple[str, ...], str],
          verbs: dict[str, set[tuple[str, ...]]]) -> Score:
    """One result (robocmd.parser's, or a bare command ``{"frames": [...]}``) against its command's form and words.

    A frame-less command has ``stated`` when the result says what the robot cannot do. One whose words also hold a
    usual verb of a frame the framed kinds take ("go to the bedroom, find the woman and tell her a joke": the form
    holds only the say), and whose form says or counts, is mixed; it has ``held`` when the result has frames whose verbs the words hold and asks
    before it acts on them: not executable, its question opening with the statement of what it cannot do (the
    reason "unable"; with act or ask on, the policy's question, after the statement: robocmd.policy.hold_back).
    """
    frames = _command(output).get("frames") or []
    acted = bool(frames)
    words = normalize(command.sentence).text.split()
    if not command.framed:
        named = [any(_contains(words, form) for form in verbs.get(f.get("frame"), ())) for f in frames]
        another = not all(named)
        # a pour form said with "put" ("put the cereal in the bowl") is a put, whole: nothing in it to say no to
        mixed = opens_doable_clause(command.sentence, verbs) and any(k in SAYING_KINDS for k in command.kinds)
        asked = (output.get("clarification") or {}).get("question") or ""
        held = (acted and not another and output.get("executable") is False and bool(output.get("unable"))
                and asked.startswith(statement(output["unable"]))) if mixed else None
        return Score(command.action, False, acted, another=another, stated=bool(output.get("unable")), held=held)
    right = right_action(command.kinds, [f.get("frame") for f in frames])
    values = [str(one).split() for f in frames for v in (f.get("elements") or {}).values() for one in element_values(v)]
    missing = tuple(" ".join(n) for n in names_in(words, things) if not any(_contains(v, n) for v in values))
    kept = not missing
    return Score(command.action, True, acted, right, kept, right and kept, missing=missing)


def _command(output: dict) -> dict:
    return output["command"] if "command" in output else output


def _share(scores: list[Score], name: str) -> float | None:
    return round(sum(bool(getattr(s, name)) for s in scores) / len(scores), 4) if scores else None


def figures(scores: Iterable[Score]) -> dict:
    """The shares: over the framed commands (FIGURES) and the frame-less ones (FRAMELESS_FIGURES), and per action."""
    scores = list(scores)
    framed = [s for s in scores if s.framed]
    frameless = [s for s in scores if not s.framed]
    mixed = [s for s in frameless if s.held is not None]
    out: dict = {"commands": len(framed), **{f: _share(framed, f) for f in FIGURES},
                 "frameless": {"commands": len(frameless), **{f: _share(frameless, f) for f in FRAMELESS_FIGURES}},
                 "mixed": {"commands": len(mixed), **{f: _share(mixed, f) for f in MIXED_FIGURES}},
                 "by_action": {}}
    for action in (*FRAME_KINDS, *FRAMELESS_KINDS):
        some = [s for s in scores if s.action == action]
        if some:
            names = FIGURES if some[0].framed else FRAMELESS_FIGURES
            out["by_action"][action] = {"commands": len(some), **{f: _share(some, f) for f in names}}
    return out


# ---------------------------------------------------------------- running a parser


@dataclass
class Setup:
    commands: list[Command]
    unknown: int
    kb: KnowledgeBase
    things: dict[tuple[str, ...], str]
    verbs: dict[str, set[tuple[str, ...]]]


def load_setup(folder: str | Path, lexicon: str | Path | None, frame_verbs: str | Path | None,
               limit: int | None = None) -> Setup:
    """The split (its first ``limit`` commands), the knowledge base and the frames' usual verbs (``lexicon``: the
    lexicon file whose ``verbs`` name them; ``frame_verbs``: grammars/frame_verbs.tsv; None: none)."""
    folder = Path(folder)
    if not folder.is_dir():
        raise GpsrError(f"{folder}: no such folder; set {DIR_PARAM} in params.yaml (or --dir) to the folder holding "
                        f"{SPLIT_FILE} and {', '.join(KB_FILES)} (../shared/gpsr in this project)")
    commands, unknown = read_split(folder / SPLIT_FILE)
    if limit is not None:
        commands = commands[:limit]
    kb = read_kb(folder)
    if lexicon and not Path(lexicon).is_file():
        raise GpsrError(f"{lexicon}: no such file (the frames' verbs); run `dvc repro lexicon` or set lexicon.output")
    if frame_verbs and not Path(frame_verbs).is_file():
        raise GpsrError(f"{frame_verbs}: no such file (FrameNet's verbs of each frame); set lexicon.prior_verbs")
    loaded = json.loads(Path(lexicon).read_text(encoding="utf-8")) if lexicon else None
    return Setup(commands, unknown, kb, kb.named_things(), usual_verbs(loaded, frame_verbs))


def run(parse_many: Callable[[list[str], list | None], list[dict]], setup: Setup, with_map: bool = False,
        batch: int = 99, progress: Callable[[str], None] | None = None) -> tuple[list[Score], list[dict]]:
    """Every command parsed (in batches of ``batch``, through ``parse_many(texts, maps)``) and scored.

    ``parse_many`` gives robocmd.parser's results (CommandParser.predict_many) or bare commands. Returns the scores
    and the commands (``{"frames": ...}``), in the split's order.
    """
    semantic_map = arena_map(setup.kb) if with_map else None
    if semantic_map is not None:
        from robocmd.language.semantic_map import SemanticMap
        semantic_map = SemanticMap.from_json(semantic_map)  # read (and indexed) once for every command
    outputs: list[dict] = []
    started = time.perf_counter()
    for start in range(0, len(setup.commands), batch):
        texts = [c.sentence for c in setup.commands[start:start + batch]]
        outputs.extend(parse_many(texts, None if semantic_map is None else [semantic_map] * len(texts)))
        if progress:
            done = len(outputs)
            progress(f"{done}/{len(setup.commands)} commands, {time.perf_counter() - started:.0f} s")
    scores = [score(c, o, setup.things, setup.verbs) for c, o in zip(setup.commands, outputs)]
    return scores, [_command(o) for o in outputs]


def misses(setup: Setup, scores: list[Score], outputs: list[dict]) -> list[dict]:
    """The commands not scored right-and-kept (framed) or read as another action (frame-less), for reading."""
    found = []
    for command, s, out in zip(setup.commands, scores, outputs):
        if (s.framed and not s.both) or (not s.framed and s.another):
            found.append({"line": command.line, "sentence": command.sentence, "form": command.form,
                          "kinds": list(command.kinds), "frames": out.get("frames") or [],
                          "score": {k: v for k, v in asdict(s).items() if v is not None and k not in ("action", "framed")}})
    return found


def _f3(value: float | None) -> str:
    return "—" if value is None else f"{value:.3f}"


def format_figures(name: str, result: dict) -> str:
    """The figures of one run as lines of text (the CLI's output)."""
    lines = [f"{name}: {result['commands']} framed commands: " + ", ".join(f"{f} {_f3(result[f])}" for f in FIGURES),
             f"{'':{len(name)}}  {result['frameless']['commands']} frame-less commands: "
             + ", ".join(f"{f} {_f3(result['frameless'][f])}" for f in FRAMELESS_FIGURES),
             f"{'':{len(name)}}  {result['mixed']['commands']} of them with a part the frames hold: "
             + ", ".join(f"{f} {_f3(result['mixed'][f])}" for f in MIXED_FIGURES)]
    for action, row in result["by_action"].items():
        names = FIGURES if action in FRAME_KINDS else FRAMELESS_FIGURES
        lines.append(f"  {action:7} {row['commands']:4}  " + "  ".join(f"{f} {_f3(row[f])}" for f in names))
    return "\n".join(lines)


def build_parser() -> argparse.ArgumentParser:
    """``python -m robocmd.evaluation.gpsr``'s parser (tests/test_readme_commands.py parses the pages' lines with it)."""
    ap = argparse.ArgumentParser(prog="python -m robocmd.evaluation.gpsr", description=__doc__.split("\n\n")[0])
    ap.add_argument("--method", default="grammar_nlu", help="a parser method (robocmd.parser.METHODS)")
    ap.add_argument("--params", type=Path, default=Path("params.yaml"), help="the params file (default ./params.yaml)")
    ap.add_argument("--dir", type=Path, default=None, help=f"the GPSR folder (default: params' {DIR_PARAM})")
    ap.add_argument("--map", action="store_true", help="parse with the knowledge base's arena map")
    ap.add_argument("--limit", type=int, default=None, help="the first N scored commands only")
    ap.add_argument("--batch", type=int, default=99, help="commands per parse_many call")
    ap.add_argument("--misses", type=Path, default=None, help="write the misses (sentence, form, frames) as JSONL here")
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)

    from robocmd import config
    from robocmd.parser import CommandParser

    loaded = config.load(args.params)
    section = (loaded.get("gpsr") or {})
    folder = args.dir or (args.params.parent / section.get("dir", "../shared/gpsr"))
    lexicon = args.params.parent / ((loaded.get("lexicon") or {}).get("output") or config.LEXICON_FILE)
    frame_verbs = args.params.parent / ((loaded.get("lexicon") or {}).get("prior_verbs") or "grammars/frame_verbs.tsv")
    try:
        setup = load_setup(folder, lexicon, frame_verbs, args.limit)
    except GpsrError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(f"{folder / SPLIT_FILE}: {len(setup.commands)} scored commands "
          f"({sum(c.framed for c in setup.commands)} framed), {setup.unknown} UNKNOWN forms left out", file=sys.stderr)
    parser = CommandParser.from_params(args.method, args.params)
    started = time.perf_counter()
    scores, outputs = run(parser.predict_many, setup, args.map, args.batch,
                          progress=lambda line: print(f"  {line}", file=sys.stderr, flush=True))
    result = figures(scores)
    name = args.method + ("_map" if args.map else "")
    if args.json:
        print(json.dumps({name: result}, indent=2))
    else:
        print(format_figures(name, result))
    print(f"{len(scores)} commands in {time.perf_counter() - started:.1f} s", file=sys.stderr)
    if args.misses:
        found = misses(setup, scores, outputs)
        args.misses.parent.mkdir(parents=True, exist_ok=True)
        args.misses.write_text("".join(json.dumps(m, ensure_ascii=False) + "\n" for m in found), encoding="utf-8")
        print(f"{len(found)} misses -> {args.misses}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
