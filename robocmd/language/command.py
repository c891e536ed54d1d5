"""The robot command language: the action list, the canonical form, and the validator.

A command is ``{"frames": [{"frame": NAME, "elements": {ELEMENT: VALUE, ...}}, ...]}``.
Frames keep sentence order; a VALUE is a string (the words of the command that fill the
element), or a list of strings when a frame carries the same element twice (HuRIC: "go to
the kitchen and then in the bathroom" has two Goals).

Given the robot's semantic map, a command may also carry ``"groundings"`` after the frames: a list
parallel to ``frames``, one object per frame mapping an element to the atom of its head in the map
(grammars/groundings.md). The frames are the same either way, so every metric ignores groundings.

Everything else in the project stands on this module: the converter writes gold commands in
this form, the metrics compare them, the LLM is trained to emit ``canonical_text`` and every
method's output passes through ``validate``.

Example:
    >>> cmd = validate('{"frames": [{"frame": "Motion", "elements": {"Goal": "to the kitchen"}}]}')
    >>> canonical_text(cmd)
    '{"frames":[{"frame":"Motion","elements":{"Goal":"to the kitchen"}}]}'
"""

from __future__ import annotations

import functools
import json
import re
from dataclasses import dataclass, field
from importlib.resources import files
from pathlib import Path

import yaml
from lark import Lark, Transformer, UnexpectedEOF, UnexpectedInput

from robocmd.language.semantic_map import SemanticMap

# The action list and the grammars are package data, read with importlib.resources, so that an
# installed robocmd (`pip install .`, not editable) finds them wherever it lives. The repo keeps
# ONE copy, the top-level grammars/ (the DVC stages depend on it); robocmd/grammars is a symlink
# to it. A symlink, not a setuptools package-dir mapping, because it serves all three ways of
# importing robocmd: the wheel (setuptools copies the files behind the link into it), the
# editable install (its finder maps robocmd to the source folder, the link resolves there) and
# PYTHONPATH=checkout, which a package-dir mapping would not reach. A Traversable, not a Path:
# read it with `.read_text()`.
GRAMMARS_DIR = files("robocmd") / "grammars"
EMPTY_COMMAND: dict = {"frames": []}


# ---------------------------------------------------------------- the action list


@dataclass(frozen=True)
class ActionList:
    """Frames and their allowed elements, plus the synonyms an LLM tends to use."""

    element_rules: dict[str, tuple[str, ...]]
    element_key_remap: dict[str, str] = field(default_factory=dict)
    frame_synonyms: dict[str, str] = field(default_factory=dict)

    @property
    def frames(self) -> tuple[str, ...]:
        return tuple(self.element_rules)

    def canonical_frame(self, name: str) -> str | None:
        """The HuRIC frame a name stands for (case, spaces and synonyms forgiven), or None."""
        key = _name_key(name)
        for frame in self.element_rules:
            if _name_key(frame) == key:
                return frame
        for synonym, frame in self.frame_synonyms.items():
            if _name_key(synonym) == key:
                return frame
        return None

    def canonical_element(self, frame: str, name: str) -> str | None:
        """The element of ``frame`` a name stands for, or None when the frame does not allow it."""
        allowed = self.element_rules[frame]
        key = _name_key(name)
        for element in allowed:
            if _name_key(element) == key:
                return element
        for synonym, element in self.element_key_remap.items():
            if _name_key(synonym) == key and element in allowed:
                return element
        return None


def _name_key(name: str) -> str:
    return re.sub(r"[\s\-_]+", "_", name.strip()).lower()


@functools.cache
def load_action_list(path: str | Path | None = None) -> ActionList:
    """Read ``grammars/actions.yaml`` (package data), or another file of the same shape."""
    path = Path(path) if path else GRAMMARS_DIR / "actions.yaml"
    try:
        raw = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as err:
        raise ValueError(f"{path}: cannot read the action list ({err}); fix or restore the file") from None
    unknown = set(raw) - {"ELEMENT_RULES", "ELEMENT_KEY_REMAP", "FRAME_SYNONYMS"}
    if unknown or "ELEMENT_RULES" not in raw:
        raise ValueError(f"{path}: expected the keys ELEMENT_RULES, ELEMENT_KEY_REMAP, FRAME_SYNONYMS; got {sorted(raw)}")
    rules = {frame: tuple(elements) for frame, elements in raw["ELEMENT_RULES"].items()}
    remap = dict(raw.get("ELEMENT_KEY_REMAP") or {})
    synonyms = dict(raw.get("FRAME_SYNONYMS") or {})
    for target in synonyms.values():
        if target not in rules:
            raise ValueError(f"{path}: FRAME_SYNONYMS maps to {target!r}, which ELEMENT_RULES does not define")
    all_elements = {e for elements in rules.values() for e in elements}
    for target in remap.values():
        if target not in all_elements:
            raise ValueError(f"{path}: ELEMENT_KEY_REMAP maps to {target!r}, which no frame allows")
    return ActionList(rules, remap, synonyms)


# ---------------------------------------------------------------- canonical form


def normalize_value(value: str) -> str:
    """Collapse whitespace; the words themselves are kept as written."""
    return " ".join(value.split())


def canonical(command: dict, actions: ActionList | None = None) -> dict:
    """The canonical form of an already valid command: elements in action-list order,
    whitespace in values collapsed, a one-item list written as a plain string.

    ``canonical(canonical(c)) == canonical(c)`` for every valid command.
    """
    actions = actions or load_action_list()
    frames = []
    for frame in command["frames"]:
        name = frame["frame"]
        elements = frame["elements"]
        ordered = {}
        for element in actions.element_rules[name]:
            if element in elements:
                values = _as_list(elements[element])
                values = [normalize_value(v) for v in values]
                ordered[element] = values[0] if len(values) == 1 else values
        frames.append({"frame": name, "elements": ordered})
    if "groundings" not in command:
        return {"frames": frames}
    groundings = []
    for frame, links in zip(frames, command["groundings"]):
        # the frame's element order; one atom as a plain string, as for values
        atoms = {element: _as_list(links[element]) for element in frame["elements"] if element in links}
        groundings.append({e: a[0] if len(a) == 1 else a for e, a in atoms.items()})
    return {"frames": frames, "groundings": groundings}


def canonical_text(command: dict) -> str:
    """The one serialization of a command: compact JSON, UTF-8 kept as is.

    Compact because every character is a token the LLM must generate.
    """
    return json.dumps(command, ensure_ascii=False, separators=(",", ":"))


def element_values(value: str | list[str]) -> list[str]:
    """An element's values as a list, whether it holds one or several."""
    return _as_list(value)


def _as_list(value: str | list[str]) -> list[str]:
    return [value] if isinstance(value, str) else list(value)


# ---------------------------------------------------------------- validation


@dataclass(frozen=True)
class CommandError(Exception):
    """Why a text is not a valid command: what is wrong, where, and what was expected.

    ``feedback()`` is the sentence shown to the LLM in a feedback prompt.
    """

    message: str
    position: int | None = None  # character offset in the text, when known
    expected: tuple[str, ...] = ()

    def feedback(self) -> str:
        where = f" at character {self.position}" if self.position is not None else ""
        hint = f"; expected one of: {', '.join(self.expected)}" if self.expected else ""
        return f"{self.message}{where}{hint}"

    def __str__(self) -> str:
        return self.feedback()


class _ToCommand(Transformer):
    """Parse tree of grammars/command.lark -> plain command dict (names not yet checked)."""

    def command(self, frames):
        return {"frames": [f for f in frames if f is not None]}

    def frame(self, items):
        name, *elements = items
        return {"frame": json.loads(name), "elements": [e for e in elements if e is not None]}

    def element(self, items):
        name, value = items
        return (json.loads(name), value, name.start_pos)

    def single(self, items):
        return json.loads(items[0])

    def several(self, items):
        return [json.loads(s) for s in items]

    def start(self, items):
        return items[0]

    def grounded_command(self, items):
        # frames transform to dicts, groundings to lists of links; None is an empty optional part
        return {"frames": [i for i in items if isinstance(i, dict)],
                "groundings": [i for i in items if isinstance(i, list)]}

    def grounding(self, links):
        return [link for link in links if link is not None]

    # a grounding's link ("Theme": atoms) and its atoms have the shapes of an element and its values
    link, one_atom, several_atoms = element, single, several


@functools.cache
def command_parser() -> Lark:
    # LALR: the command language is deterministic, and validation sits on every hot path.
    text = (GRAMMARS_DIR / "command.lark").read_text(encoding="utf-8")
    return Lark(text, parser="lalr", propagate_positions=True)


@functools.cache
def grounded_command_parser() -> Lark:
    """The same grammar from its second start symbol, for texts that carry groundings (command.lark says why)."""
    text = (GRAMMARS_DIR / "command.lark").read_text(encoding="utf-8")
    return Lark(text, parser="lalr", propagate_positions=True, start="grounded_command")


_TOKEN_NAMES = {
    "LBRACE": "'{'", "RBRACE": "'}'", "LSQB": "'['", "RSQB": "']'", "COMMA": "','", "COLON": "':'",
    "NAME_STRING": "a quoted name", "VALUE_STRING": "a quoted value",
}


def _syntax_error(err: UnexpectedInput, text: str) -> CommandError:
    expected = getattr(err, "expected", None) or getattr(err, "allowed", None) or ()
    expected = tuple(sorted(_TOKEN_NAMES.get(t, t.strip('"').replace('\\"', '"')) for t in expected if t != "$END"))
    token = getattr(err, "token", None)
    if isinstance(err, UnexpectedEOF) or (token is not None and token.type == "$END"):
        return CommandError("not the command language: the text ends too early", len(text), expected)
    return CommandError(f"not the command language: unexpected {text[err.pos_in_stream:][:20]!r}", err.pos_in_stream, expected)


def validate(text: str, actions: ActionList | None = None,
             semantic_map: SemanticMap | dict | str | None = None) -> dict:
    """Parse ``text`` strictly as the command language and check it against the action list.

    Returns the canonical command; raises ``CommandError`` naming the first problem.
    Strict: names must be exact HuRIC names (synonyms are the canonicalizer's job).
    Groundings, when the text has them, must name elements of their frame; with ``semantic_map``
    (a SemanticMap or its JSON; a malformed one raises MapError) their atoms must be in it.
    """
    actions = actions or load_action_list()
    # A key, not a value: a value cannot hold the 12 characters "groundings" with both quotes bare.
    parser = grounded_command_parser() if '"groundings"' in text else command_parser()
    try:
        raw = _ToCommand().transform(parser.parse(text))
    except UnexpectedInput as err:
        raise _syntax_error(err, text) from None
    frames = []
    for frame in raw["frames"]:
        name = frame["frame"]
        if name not in actions.element_rules:
            raise CommandError(f"unknown frame {name!r}", None, actions.frames)
        allowed = actions.element_rules[name]
        elements: dict[str, str | list[str]] = {}
        for element, value, pos in frame["elements"]:
            if element not in allowed:
                raise CommandError(f"frame {name} has no element {element!r}", pos, allowed)
            if element in elements:
                raise CommandError(f"element {element} appears twice in frame {name}; write its values as a list", pos)
            if any(not normalize_value(v) for v in _as_list(value)):
                raise CommandError(f"element {element} of frame {name} has an empty value", pos)
            elements[element] = value
        frames.append({"frame": name, "elements": elements})
    if "groundings" not in raw:
        return canonical({"frames": frames}, actions)
    atoms = None if semantic_map is None else SemanticMap.from_json(semantic_map).atoms
    groundings = _checked_groundings(frames, raw["groundings"], atoms)
    return canonical({"frames": frames, "groundings": groundings}, actions)


def _checked_groundings(frames: list[dict], raw: list[list], atoms: frozenset[str] | None) -> list[dict]:
    if len(raw) != len(frames):
        raise CommandError(f"groundings has {len(raw)} object(s) for {len(frames)} frame(s); "
                           "write one object per frame, {} for a frame with nothing grounded")
    groundings = []
    for i, (frame, links) in enumerate(zip(frames, raw)):
        name, elements = frame["frame"], frame["elements"]
        grounded: dict[str, str | list[str]] = {}
        for element, atom, pos in links:
            where = f"groundings[{i}] (frame {i}, {name}): element {element}"
            if element not in elements:
                raise CommandError(f"groundings[{i}] (frame {i}, {name}) grounds element {element!r}, "
                                   "which the frame does not have", pos, tuple(elements))
            if element in grounded:
                raise CommandError(f"{where} is grounded twice", pos)
            values, linked = _as_list(elements[element]), _as_list(atom)
            # one value may name several entities ("both mugs": a list of atoms, grammars/groundings.md)
            if len(linked) != len(values) and not (len(values) == 1 and len(linked) > 1):
                raise CommandError(f"{where} has {len(values)} value(s) but {len(linked)} atom(s); "
                                   "write one atom per value (or, for one value that names several things, "
                                   "a list of their atoms)", pos)
            for a in linked:
                if not a.strip():
                    raise CommandError(f"{where} has an empty atom", pos)
                if atoms is not None and a not in atoms:
                    raise CommandError(f"{where} names atom {a!r}, which the semantic map does not have", pos)
            grounded[element] = atom
        groundings.append(grounded)
    return groundings


def is_valid(command: dict | None, actions: ActionList | None = None) -> bool:
    """Whether a command dict is a member of the language (and already canonical-able)."""
    if command is None:
        return False
    try:
        validate(canonical_text(command), actions)
    except (CommandError, TypeError, ValueError):
        return False
    return True
