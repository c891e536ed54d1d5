"""The grammar NLU's lexicon, counted from the TRAINING split only.

What it records, all as plain counts so that ``data/lexicon.json`` can be read by eye:

- ``verbs``: lexical-unit text -> {frame: count}   ("take" -> {"Taking": 44, "Bringing": 39})
- ``frames``: frame -> count
- ``slots``: frame -> element -> {signature: count}; a *signature* is how a span looks
  (``signature``): "pp:to" (opened by "to"), "np", "np+on" (a noun phrase with the inner
  preposition "on"; "np+on+2" with two or more), "w:on" (one closed-class word), "pre:np"
  (a noun phrase before the verb).
  The grammar turns each signature into a slot of the frame's template (which prepositions
  open which element), and the parser scores a reading with these counts.
- ``element_sets``: frame -> {"Goal|Theme": count}, the elements a frame carries together.
- ``addressee``: frame -> {element: count} for "you" before the verb ("can you take ...").
- ``span_words``: the words seen inside element spans (a verb seen there may also be a noun).
- ``heads``: frame -> head word (``head_word``) -> {element: count}: which element a phrase
  with this head filled ("to me" -> Beneficiary, "to the kitchen" -> Goal).
- ``type_vocabulary``: entity type -> the words the training commands' maps list for it (``training_lexicon``;
  robocmd.grounding.type_vocabulary): the grounder's last way to match a word the map does not list.
- ``prior_verbs``, ``prior_signatures``: what ``training_lexicon`` added with a count of 1 beyond
  training's counts (FrameNet's verbs of a frame; ``PRIOR_SIGNATURES``, closed-class words that open
  an element: "closely" a Manner, "via" a Path).

Example:
    >>> lex = build_lexicon([{"id": "1", "tokens": [], "frames": [{"frame": "Motion",
    ...     "lexical_unit": {"tokens": [1], "text": "go"},
    ...     "elements": [{"type": "Goal", "tokens": [2, 3, 4], "text": "to the kitchen"}]}]}])
    >>> lex["verbs"], lex["slots"]["Motion"]["Goal"]
    ({'go': {'Motion': 1}}, {'pp:to': 1})
"""

from __future__ import annotations

import json
from collections import Counter, defaultdict
from pathlib import Path

from robocmd.files import atomic_write
from robocmd.grounding.type_vocabulary import count_type_vocabulary
from robocmd.language.command import load_action_list
from robocmd.text.wrappers import strip_record

LEXICON_VERSION = 3  # 2: signatures name the inner preposition (np+on); 3: heads

# Closed classes shared by the lexicon signatures and grammars/nlu.lark (keep the two in step).
PREPOSITIONS = frozenset(
    "to into onto in inside on at near from for with towards toward next by through along across "
    "around over under below above behind beside besides between via past out off up down within "
    "outside of".split())
PRONOUNS = frozenset("me you it them him her us this that these those one some".split())
PARTICLES = frozenset(
    "on off up down out in away back around here there left right forward forwards backward backwards "
    "straight slowly quickly fast carefully closely fully everywhere close".split())


# The prepositions that place a thing ("on", "under", "next to"): in an element that names where a thing is, one is as
# likely as another, whichever ones training happened to see ("find the glasses on the table" beside "... in the
# kitchen"; signature_count).
LOCATIVES = frozenset("in inside on at near by beside under below above behind next within onto into".split())


# A person's object pronouns, one slot for all (robocmd.nlu.grammar.SAME_SLOT): "give her the milk" like "give me ..."
PERSONS = ("me", "him", "her", "us")
PERSON_SIGNATURES = frozenset(f"w:{p}" for p in PERSONS)


def _opener(sig: str) -> tuple[str | None, str]:
    """(the preposition that opens a signature's phrase, or None; the rest): "pp:on+in" -> ("on", "in")."""
    base, _, tail = sig.partition("+")
    return (base[3:] if base.startswith("pp:") else None), tail


def signature_count(sigs: dict[str, int], sig: str) -> int:
    """How often training saw ``sig`` in an element; a person's pronoun as often as all of them ("w:her" as "w:me"
    and "w:her" together). Where most of the element's phrases that a preposition opens
    were opened by a locative one (a Ground, a Location, Placing's Goal; not Taking's Source, opened by "from"), a
    locative phrase counts as all of them with the same inside: "on the table" as often as "in the kitchen" and
    "on the bed" together."""
    if sig in PERSON_SIGNATURES:  # "her" as often as "me", where the grammar lets one take the other's slot
        return sum(sigs.get(person, 0) for person in PERSON_SIGNATURES)
    prep, tail = _opener(sig)
    if prep not in LOCATIVES:
        return sigs.get(sig, 0)
    opened = [(_opener(other), n) for other, n in sigs.items() if _opener(other)[0]]
    if 2 * sum(n for (q, _), n in opened if q in LOCATIVES) <= sum(n for _, n in opened):
        return sigs.get(sig, 0)
    return sum(n for (q, rest), n in opened if q in LOCATIVES and rest == tail)


def signature(words: list[str], before_verb: bool = False) -> str:
    """How a span looks, independent of part-of-speech tags (the parser has none).

    Example: signature(["to", "the", "kitchen"]) == "pp:to";
             signature(["the", "book", "on", "the", "table"]) == "np+on"; signature(["on"]) == "w:on"
    """
    words = [w.lower() for w in words]
    if not words:
        return "np"
    if before_verb:
        return "pre:np"
    first = words[0]
    if len(words) == 1 and (first in PRONOUNS or first in PARTICLES):
        return f"w:{first}"
    inner = [w for w in words[1:] if w in PREPOSITIONS and w != "of"]
    # the first inner preposition by name ("np+to"), so that training tells which phrases a
    # noun phrase of this element takes inside it; "+2" marks two or more
    tail = (f"+{inner[0]}" + ("+2" if len(inner) > 1 else "")) if inner else ""
    if first in PREPOSITIONS and len(words) > 1:
        return f"pp:{first}" + tail
    return "np" + tail


_NP_END = PREPOSITIONS | {"that", "which", "who", "where", "and", "or", "'s"}


def head_word(words: list[str]) -> str:
    """The head of a span, without part-of-speech tags: the last word of its first noun phrase
    (after an opening preposition, before an inner one).

    Example: head_word(["to", "the", "kitchen"]) == "kitchen";
             head_word(["the", "box", "on", "the", "left"]) == "box"; head_word(["on"]) == "on"
    """
    words = [w.lower() for w in words]
    if len(words) > 1 and words[0] in PREPOSITIONS:
        words = words[1:]
    head = words[0] if words else ""
    for w in words[1:]:
        if w in _NP_END:
            break
        head = w
    return head


def build_lexicon(records: list[dict]) -> dict:
    """Count verbs, element signatures and element sets over training records (pure)."""
    verbs: dict[str, Counter] = defaultdict(Counter)
    frames: Counter = Counter()
    slots: dict[str, dict[str, Counter]] = defaultdict(lambda: defaultdict(Counter))
    sets: dict[str, Counter] = defaultdict(Counter)
    addressee: dict[str, Counter] = defaultdict(Counter)
    span_words: Counter = Counter()
    heads: dict[str, dict[str, Counter]] = defaultdict(lambda: defaultdict(Counter))
    for record in records:
        surface = {t["id"]: t["surface"] for t in record.get("tokens", [])}
        for frame in record["frames"]:
            name = frame["frame"]
            lu = frame["lexical_unit"]
            verbs[" ".join(lu["text"].lower().split())][name] += 1
            frames[name] += 1
            lu_first = lu["tokens"][0] if lu["tokens"] else 0
            names = []
            for element in frame["elements"]:
                words = [surface.get(i, "") for i in element["tokens"]] if surface else element["text"].split()
                words = [w.lower() for w in words if w] or element["text"].lower().split()
                before = bool(element["tokens"]) and element["tokens"][-1] < lu_first
                if before and words == ["you"]:
                    addressee[name][element["type"]] += 1
                    continue
                slots[name][element["type"]][signature(words, before)] += 1
                heads[name][head_word(words)][element["type"]] += 1
                names.append(element["type"])
                span_words.update(words)
            sets[name]["|".join(sorted(names))] += 1
    return {
        "version": LEXICON_VERSION,
        "records": len(records),
        "verbs": {v: dict(sorted(c.items())) for v, c in sorted(verbs.items())},
        "frames": dict(sorted(frames.items())),
        "slots": {f: {e: dict(sorted(c.items())) for e, c in sorted(es.items())} for f, es in sorted(slots.items())},
        "element_sets": {f: dict(sorted(c.items())) for f, c in sorted(sets.items())},
        "addressee": {f: dict(sorted(c.items())) for f, c in sorted(addressee.items())},
        "span_words": dict(sorted(span_words.items())),
        "heads": {f: {h: dict(sorted(c.items())) for h, c in sorted(hs.items())} for f, hs in sorted(heads.items())},
    }


def load_prior_verbs(path: str | Path) -> dict[str, list[str]]:
    """``grammars/frame_verbs.tsv``: verb -> the frames it evokes (lines ``frame<TAB>verb``; ``#`` comments)."""
    path = Path(path)
    prior: dict[str, list[str]] = defaultdict(list)
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if not line.strip() or line.startswith("#"):
            continue
        parts = line.split("\t")
        if len(parts) != 2 or not parts[0].strip() or not parts[1].strip():
            raise ValueError(f"{path}:{number}: expected 'frame<TAB>verb', got {line!r}")
        frame, verb = parts[0].strip(), " ".join(parts[1].lower().split())
        if frame not in prior[verb]:
            prior[verb].append(frame)
    if not prior:
        raise ValueError(f"{path}: no 'frame<TAB>verb' lines")
    return dict(prior)


def add_prior_verbs(lexicon: dict, prior: dict[str, list[str]]) -> dict:
    """The lexicon with each prior verb that training never saw evoking its frames with a count of 1 (pure).

    Only frames the training split has are used (their slots come from the frame's seen verbs), and a verb seen
    in training keeps its counts alone. ``prior_verbs`` lists what was added.

    Example: add_prior_verbs({"verbs": {"go": {"Motion": 9}}, "frames": {"Motion": 9}},
                             {"go": ["Motion"], "drive": ["Motion"], "fly": ["Flying"]})["verbs"]
             == {"drive": {"Motion": 1}, "go": {"Motion": 9}}
    """
    added = {verb: {f: 1 for f in sorted(frames) if f in lexicon["frames"]}
             for verb, frames in prior.items() if verb not in lexicon["verbs"]}
    added = {verb: frames for verb, frames in added.items() if frames}
    return {**lexicon, "verbs": dict(sorted({**lexicon["verbs"], **added}.items())), "prior_verbs": sorted(added)}


# Closed-class words and prepositions that open an element in any frame the action list gives that element, as
# English uses them (FrameNet's Manner, Direction, Path and Angle). Training sees most of them once or never:
# "follow the man closely", "turn left by 90 degrees" and "enter the building via the backstairs" each occur once
# in HuRIC, so out of fold the grammar read "closely" into the noun phrase and "by 90 degrees" as no element.
PRIOR_SIGNATURES = {
    "Manner": [f"w:{w}" for w in "slowly quickly carefully closely gently quietly softly rapidly calmly".split()],
    "Direction": [f"w:{w}" for w in "forward forwards backward backwards back ahead".split()],
    "Path": [f"pp:{p}" for p in "via through by along across past".split()],
    "Angle": ["pp:by"],
}


def add_prior_signatures(lexicon: dict, elements_of: dict[str, list[str]],
                         prior: dict[str, list[str]] = PRIOR_SIGNATURES) -> dict:
    """The lexicon with each prior signature of an element, for each frame of training whose elements
    (``elements_of``: the action list's ELEMENT_RULES) include it, with a count of 1 where training never saw
    it (pure). A signature seen in training keeps its count. ``prior_signatures`` lists what was added.

    Example: add_prior_signatures({"frames": {"Cotheme": 3}, "slots": {"Cotheme": {"Cotheme": {"np": 3}}}},
                                  {"Cotheme": ["Cotheme", "Manner"]}, {"Manner": ["w:closely"]})["slots"]
             == {"Cotheme": {"Cotheme": {"np": 3}, "Manner": {"w:closely": 1}}}
    """
    slots = {f: {e: dict(sigs) for e, sigs in es.items()} for f, es in lexicon["slots"].items()}
    added = []
    for frame in lexicon["frames"]:
        for element in (e for e in elements_of.get(frame, ()) if e in prior):
            sigs = slots.setdefault(frame, {}).setdefault(element, {})
            for sig in prior[element]:
                if sig not in sigs:
                    sigs[sig] = 1
                    added.append(f"{frame}.{element} {sig}")
    slots = {f: {e: dict(sorted(c.items())) for e, c in sorted(es.items())} for f, es in sorted(slots.items())}
    return {**lexicon, "slots": slots, "prior_signatures": added}


def training_lexicon(records: list[dict], prior_verbs: str | Path | None = None) -> dict:
    """The lexicon of the stages (lexicon, cv_infer): training records counted on the surface the parser gives the
    method (without wrapper words), plus the prior verbs of ``prior_verbs`` (a frame<TAB>verb file) when given,
    and the prior signatures (``PRIOR_SIGNATURES``) of the frames' elements; and the type vocabulary of the
    records' maps (the maps of the training commands only, as every count here)."""
    lexicon = {**build_lexicon([strip_record(r) for r in records]), "type_vocabulary": count_type_vocabulary(records)}
    lexicon = add_prior_signatures(lexicon, load_action_list().element_rules)
    return add_prior_verbs(lexicon, load_prior_verbs(prior_verbs)) if prior_verbs else lexicon


def prepositions_view(lexicon: dict) -> dict:
    """Which preposition opens which element (frame.element -> count), for reading the lexicon."""
    out: dict[str, dict[str, int]] = defaultdict(dict)
    for frame, elements in lexicon["slots"].items():
        for element, sigs in elements.items():
            for sig, n in sigs.items():
                if sig.startswith("pp:"):
                    prep = sig[3:].split("+")[0]
                    key = f"{frame}.{element}"
                    out[prep][key] = out[prep].get(key, 0) + n
    return {p: dict(sorted(v.items())) for p, v in sorted(out.items())}


def save_lexicon(lexicon: dict, path: str | Path) -> None:
    with atomic_write(path) as handle:
        json.dump({**lexicon, "prepositions": prepositions_view(lexicon)}, handle, indent=1, ensure_ascii=False)
        handle.write("\n")


def load_lexicon(path: str | Path) -> dict:
    path = Path(path)
    try:
        lexicon = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        where = f" (in {Path.cwd()})" if not path.is_absolute() else ""
        raise FileNotFoundError(f"{path}{where}: no lexicon; run `dvc repro lexicon` in the robocmd checkout, "
                                "or pass the lexicon's path (lexicon=PATH, `robocmd parse --lexicon PATH`)") from None
    except json.JSONDecodeError as err:
        raise ValueError(f"{path}: not JSON ({err.msg}); delete it and rerun `dvc repro lexicon`") from None
    if lexicon.get("version") != LEXICON_VERSION:
        raise ValueError(f"{path}: lexicon version {lexicon.get('version')}, expected {LEXICON_VERSION}; rerun `dvc repro lexicon`")
    return lexicon


def licensed_frames(lexicon: dict, words: list[str], min_verb_count: int = 1) -> list[str]:
    """The frames that the lexicon's verbs found in ``words`` (lower-cased, as robocmd.nlu.tagger.tokenize gives
    them) evoke, sorted; [] when no verb of the lexicon is there.

    Example: licensed_frames({"verbs": {"take": {"Bringing": 3, "Taking": 5}, "go": {"Motion": 9}}},
                             ["take", "the", "cup"]) == ["Bringing", "Taking"]
    """
    found: set[str] = set()
    text = f" {' '.join(words)} "
    for verb, frames in lexicon["verbs"].items():
        if f" {verb} " in text:
            found.update(f for f, count in frames.items() if count >= min_verb_count)
    return sorted(found)
