"""Reader for the HuRIC corpus (.hrc XML files) and the gold command of each record.

One record per command:
    {"id": "3483", "subset": "Release1", "sentence": "bring the book ...",
     "tokens": [{"id": 1, "surface": "bring", "lemma": "bring", "pos": "VB"}, ...],
     "frames": [{"frame": "Bringing",
                 "lexical_unit": {"tokens": [1], "text": "bring"},
                 "elements": [{"type": "Theme", "tokens": [2, 3], "text": "the book", "head": "book",
                               "atom": "book_1484050845354"}, ...]}],
     "map": {"entities": [{"atom": "book_1484050845354", "type": "Book", "lexical_references": ["book", "novel"],
                           "coordinates": {"x": 2.0, "y": 13.0, "z": 0.0},
                           "contain_ability": false, "support_ability": false}, ...]},
     "groundings": [{"token": 3, "atom": "book_1484050845354"}, ...]}

``map`` is the file's <semanticMap> (robocmd.language.semantic_map reads it back); ``groundings`` are the
gold token -> atom links of <lexicalGroundings>. An element's ``atom`` is the atom its semanticHead token
is linked to, or null when the head is not grounded (or the file gives no semanticHead). Gold atoms need
not be in the map: HuRIC grounds pronouns to atoms of their own (``it_1484050913165``).

Frames are in sentence order (by the first token of their lexical unit) and elements by their
first token, so that the gold command reads in the order the words were said.
"""

from __future__ import annotations

import os
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from pathlib import Path

from robocmd.language.command import ActionList, canonical_text, validate

HURIC_URL = "https://github.com/crux82/huric"


class HuricError(ValueError):
    """A problem in the corpus, naming the file, the record and what to do about it."""

    def __init__(self, path: Path | str, record: str | None, problem: str, fix: str):
        where = f"{path}" + (f", command {record}" if record else "")
        super().__init__(f"{where}: {problem}. Fix: {fix}")


def resolve_corpus_dir(configured: str | Path) -> Path:
    """The corpus folder: ``$HURIC_DIR`` when set, else the configured path."""
    path = Path(os.environ.get("HURIC_DIR") or configured).resolve()
    if not path.is_dir():
        raise HuricError(
            path, None, "the HuRIC corpus folder does not exist",
            f"clone {HURIC_URL} and point HURIC_DIR (or convert.huric_dir in params.yaml) at its en/ folder",
        )
    return path


def read_corpus(folder: str | Path) -> list[dict]:
    """All commands of every .hrc file under ``folder``, in file-path order."""
    folder = Path(folder)
    files = sorted(folder.rglob("*.hrc"))
    if not files:
        raise HuricError(
            folder, None, "no .hrc files found",
            f"point HURIC_DIR at the en/ folder of a HuRIC checkout ({HURIC_URL})",
        )
    records: list[dict] = []
    seen: dict[str, Path] = {}
    for path in files:
        for record in read_file(path, subset=path.parent.relative_to(folder).as_posix() or "."):
            if record["id"] in seen:
                raise HuricError(
                    path, record["id"], f"duplicate command id (also in {seen[record['id']]})",
                    "give every command a unique id, or remove the duplicate file",
                )
            seen[record["id"]] = path
            records.append(record)
    return records


def read_file(path: Path, subset: str) -> Iterator[dict]:
    """The commands of one .hrc file. A file with several commands gets ids ``ID.1``, ``ID.2``..."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as err:
        raise HuricError(path, None, f"not well-formed XML ({err})", "repair the XML or remove the file") from None
    file_id = root.get("id")
    if not file_id:
        raise HuricError(path, None, "the <huricExample> element has no id", "add an id attribute")
    commands = root.findall("commands/command")
    if not commands:
        raise HuricError(path, file_id, "no <commands>/<command> element", "add the command or remove the file")
    for n, command in enumerate(commands, start=1):
        record_id = file_id if len(commands) == 1 else f"{file_id}.{n}"
        yield _read_command(path, record_id, subset, command, root)


def _read_map(path: Path, record_id: str, root: ET.Element) -> dict:
    """The file's <semanticMap> as ``{"entities": [...]}``; no map element gives no entities."""
    def fail(problem: str, fix: str):
        raise HuricError(path, record_id, f"semantic map: {problem}", fix)

    entities = []
    seen: set[str] = set()
    for n, entity in enumerate(root.findall("semanticMap/entities/entity"), start=1):
        atom = (entity.get("atom") or "").strip()
        where = f"entity {n}" + (f" ({atom})" if atom else "")
        if not atom:
            fail(f"{where} has no atom", "give every <entity> an atom attribute, unique in the file")
        if atom in seen:
            fail(f"atom {atom} appears twice", "give every <entity> its own atom, or remove the duplicate")
        seen.add(atom)
        kind = (entity.get("type") or "").strip()
        if not kind:
            fail(f"{where} has no type", "add the entity's type attribute (e.g. Book)")
        attributes = {a.get("name"): [(v.text or "").strip() for v in a.findall("value")]
                      for a in entity.findall("attributes/attribute")}
        coordinate = entity.find("coordinate")
        if coordinate is None:
            fail(f"{where} has no <coordinate>", 'add <coordinate x="..." y="..." z="..."/>')
        coordinates = {}
        for axis in ("x", "y", "z"):
            try:
                coordinates[axis] = float(coordinate.get(axis, ""))
            except ValueError:
                fail(f"{where} has coordinate {axis}={coordinate.get(axis)!r}, not a number",
                     f"write {axis} as a decimal number")
        abilities = {}
        for ability in ("contain_ability", "support_ability"):
            values = attributes.get(ability, ["false"])  # an absent ability is one the entity lacks
            if values not in (["true"], ["false"]):
                fail(f"{where} has {ability} {values}", f"write one <value> true or false for {ability}")
            abilities[ability] = values == ["true"]
        entities.append({"atom": atom, "type": kind,
                         "lexical_references": [r for r in attributes.get("lexical_references", []) if r],
                         "coordinates": coordinates, **abilities})
    return {"entities": entities}


def _read_groundings(path: Path, record_id: str, root: ET.Element, token_ids: set[int]) -> list[dict]:
    """The <lexicalGroundings> as ``[{"token": id, "atom": atom}]`` in token order."""
    links = []
    for link in root.findall("lexicalGroundings/lexicalGrounding"):
        raw, atom = link.get("tokenId", ""), (link.get("atom") or "").strip()
        if not raw.isdigit() or int(raw) not in token_ids:
            raise HuricError(path, record_id, f"lexical grounding of {atom or 'no atom'} refers to token {raw!r}, "
                             "which the sentence does not have", f"use one of the token ids 1..{max(token_ids)}")
        if not atom:
            raise HuricError(path, record_id, f"the lexical grounding of token {raw} has no atom",
                             "add the atom the token refers to, or remove the link")
        links.append({"token": int(raw), "atom": atom})
    return sorted(links, key=lambda g: g["token"])


def _read_command(path: Path, record_id: str, subset: str, command: ET.Element, root: ET.Element) -> dict:
    def fail(problem: str, fix: str):
        raise HuricError(path, record_id, problem, fix)

    sentence = " ".join((command.findtext("sentence") or "").split())
    if not sentence:
        fail("the command has no <sentence>", "add the sentence text")
    tokens = []
    for token in command.findall("tokens/token"):
        try:
            token_id = int(token.get("id", ""))
        except ValueError:
            fail(f"token id {token.get('id')!r} is not a number", "number tokens 1, 2, 3, ...")
        tokens.append({"id": token_id, "surface": token.get("surface") or "",
                       "lemma": token.get("lemma") or "", "pos": token.get("pos") or ""})
    if not tokens:
        fail("the command has no tokens", "add the <tokens> of the sentence")
    surface = {t["id"]: t["surface"] for t in tokens}
    # HuRIC keeps the map and the links beside <commands>, one per file: every command of a file shares
    # them (the corpus has one command per file, so their token ids are that command's).
    semantic_map = _read_map(path, record_id, root)
    groundings = _read_groundings(path, record_id, root, set(surface))
    linked = {g["token"]: g["atom"] for g in groundings}

    def span(element: ET.Element, what: str) -> list[int]:
        ids = []
        for token in element.findall("token"):
            raw = token.get("id", "")
            if not raw.isdigit() or int(raw) not in surface:
                fail(f"{what} refers to token {raw!r}, which the sentence does not have",
                     f"use one of the token ids 1..{len(tokens)}")
            ids.append(int(raw))
        return sorted(ids)

    frames = []
    for frame in command.findall("semantics/frames/frame"):
        name = frame.get("name") or ""
        if not name:
            fail("a <frame> has no name", "add the frame's name attribute")
        lu = span(frame.find("lexicalUnit") if frame.find("lexicalUnit") is not None else ET.Element("x"),
                  f"the lexical unit of frame {name}")
        if not lu:
            fail(f"frame {name} has no lexical unit", "add the <lexicalUnit> tokens that evoke the frame")
        elements = []
        for element in frame.findall("frameElements/frameElement"):
            kind = element.get("type") or ""
            ids = span(element, f"element {kind} of frame {name}")
            if not kind or not ids:
                fail(f"an element of frame {name} has no type or no tokens", "give each frameElement a type and tokens")
            head = element.get("semanticHead", "")
            head_id = int(head) if head.isdigit() else None
            atom = linked.get(head_id)  # the annotated head only, never the fallback below
            if head_id not in surface:
                # HuRIC itself has such heads (Rockin1/3143.hrc points past the sentence); the span is
                # intact, so keep the record and take the span's last word, the usual English head.
                warnings.warn(f"{path}, command {record_id}: element {kind} of frame {name} has semanticHead "
                              f"{head or 'none'}, not a token of the sentence; using the span's last token")
                head_id = ids[-1]
            elements.append({"type": kind, "tokens": ids, "text": " ".join(surface[i] for i in ids),
                             "head": surface[head_id], "atom": atom})
        elements.sort(key=lambda e: e["tokens"][0])
        frames.append({"frame": name, "lexical_unit": {"tokens": lu, "text": " ".join(surface[i] for i in lu)},
                       "elements": elements})
    frames.sort(key=lambda f: f["lexical_unit"]["tokens"][0])
    return {"id": record_id, "subset": subset, "sentence": sentence, "tokens": tokens, "frames": frames,
            "map": semantic_map, "groundings": groundings}


def gold_command(record: dict, actions: ActionList | None = None, grounded: bool = False) -> dict:
    """The record's frames in the command language (canonical form); ``grounded``: with the gold
    ``groundings`` too (the atom of each element's head; an element with several values only when every
    value has one). Gold atoms need not be in the map (HuRIC's pronoun atoms), so they are not checked.

    Example:
        >>> gold_command({"frames": [{"frame": "Motion", "elements": [
        ...     {"type": "Goal", "text": "to the kitchen"}, {"type": "Goal", "text": "in the bathroom"}]}]})
        {'frames': [{'frame': 'Motion', 'elements': {'Goal': ['to the kitchen', 'in the bathroom']}}]}
    """
    frames = []
    for frame in record["frames"]:
        elements: dict[str, list[str]] = {}
        for element in frame["elements"]:
            elements.setdefault(element["type"], []).append(element["text"])
        frames.append({"frame": frame["frame"], "elements": elements})
    if not grounded:
        return validate(canonical_text({"frames": frames}), actions)
    groundings = []
    for frame in record["frames"]:
        atoms: dict[str, list] = {}
        for element in frame["elements"]:
            atoms.setdefault(element["type"], []).append(element.get("atom"))
        groundings.append({e: a[0] if len(a) == 1 else a for e, a in atoms.items() if all(a)})
    return validate(canonical_text({"frames": frames, "groundings": groundings}), actions)


def corpus_counts(records: list[dict]) -> dict:
    """Counts per frame, element type and subset, for metrics/corpus.json."""
    def count(keys):
        out: dict[str, int] = {}
        for key in keys:
            out[key] = out.get(key, 0) + 1
        return dict(sorted(out.items()))

    frames = [f for r in records for f in r["frames"]]
    return {
        "commands": len(records),
        "frames": len(frames),
        "frame_types": len({f["frame"] for f in frames}),
        "element_types": len({e["type"] for f in frames for e in f["elements"]}),
        "per_frame": count(f["frame"] for f in frames),
        "per_element": count(e["type"] for f in frames for e in f["elements"]),
        "per_subset": count(r["subset"] for r in records),
    }
