"""The GPSR paraphrases' split: para_train.txt read into commands, each with its lambda form's kinds.

The data (``gpsr.dir`` of params.yaml, ../shared/gpsr; its SOURCE file says where it comes from): para_train.txt
alternates a crowd worker's paraphrase of a RoboCup@Home GPSR command and the command's lambda form
(``( bring ( lambda $1 e ( is_a $1 " <object> " ) ) )``, entities anonymized; ``UNKNOWN`` where none was recorded).
Beside it, the knowledge base (robocmd/evaluation/gpsr_knowledge.py).

A form is read as nested lists (parse_form); its *kinds* (kinds_of) are its command predicates in order, and it is
*framed* (is_framed) when HuRIC's frames can express every one of them (FRAME_KINDS). read_split leaves the bare
``UNKNOWN`` forms out and names file:line and the fix where a line is not what it should be (GpsrError). How a
parser's result is scored against a command is robocmd/evaluation/gpsr.py's.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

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
FRAMELESS_KINDS = ("say", "count", "pour", "answer")  # the command predicates no HuRIC frame expresses
COMMAND_PREDICATES = frozenset(FRAME_KINDS) | frozenset(FRAMELESS_KINDS)
UNKNOWN = "UNKNOWN"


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
                            f"write UNKNOWN if it has none, or add its predicate to robocmd.evaluation.gpsr_split")
        commands.append(Command(i + 1, sentence, form, kinds))
    return commands, unknown
