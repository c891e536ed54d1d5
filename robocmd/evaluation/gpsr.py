"""The parser scored on the GPSR paraphrases (issue 46): does it act, name the right action, keep the named things?

The data (``gpsr.dir`` of params.yaml, ../shared/gpsr) and its readers: the paraphrases and their lambda forms in
robocmd/evaluation/gpsr_split.py, the knowledge base and its arena map in robocmd/evaluation/gpsr_knowledge.py; this
module imports their names, so ``gpsr.read_split`` or ``gpsr.arena_map`` still work.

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
import re
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

from robocmd.evaluation.gpsr_knowledge import (  # noqa: F401  (gpsr.X: the names tests and stages use)
    CONTAINERS,
    OBJECT_STEP,
    PLACE_RADIUS,
    ROOM_SIZE,
    KnowledgeBase,
    Place,
    arena_map,
    names_in,
    read_kb,
)
from robocmd.evaluation.gpsr_split import (  # noqa: F401
    COMMAND_PREDICATES,
    DIR_PARAM,
    FRAME_KINDS,
    FRAMELESS_KINDS,
    KB_FILES,
    SPLIT_FILE,
    UNKNOWN,
    Atom,
    Command,
    GpsrError,
    is_framed,
    kinds_of,
    parse_form,
    predicates,
    read_split,
)
from robocmd.language.command import element_values
from robocmd.text.normalize import normalize
from robocmd.text.unable import statement
from robocmd.text.verb_forms import IRREGULAR, regular_forms
from robocmd.text.word_classes import PREPOSITIONS

SAYING_KINDS = ("say", "count", "answer")   # the frame-less kinds a robot can only refuse: it cannot say or count
DOABLE_FRAMES = frozenset(f for frames in FRAME_KINDS.values() for f in frames)
FIGURES = ("acted", "right", "kept", "both")          # framed commands
FRAMELESS_FIGURES = ("acted", "another", "stated")    # frame-less commands
MIXED_FIGURES = ("held",)   # frame-less commands whose words hold a framed part ("find the woman and tell her a joke")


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
