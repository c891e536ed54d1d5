"""The lines of a ``robocmd parse --input`` file: one entry per line, so that output line i answers input line i.

A text file holds one command per line. A ``.jsonl`` file holds one ``{"sentence": ...}`` object per line;
its ``id`` and ``map`` keys, when present, are passed through to the output row untouched; ``map`` is also
the semantic map that line is parsed and grounded with (robocmd.cli; a malformed one refuses that line). A line that cannot be read (bad UTF-8, not such an object) is not
dropped: its entry carries an error naming the file and line, and the rest of the file is read on.

A JSONL line may instead answer an earlier line's question (robocmd.grounding.question): ``{"reply_to": ID,
"answer": "the one on the table"}``, ID being the ``id`` of an earlier line (a command, or another answer: a
second answer replies to the first one's result). It may carry its own ``id`` (for a later answer to reply
to) and ``map``; else it is grounded with the map its question was asked with.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

PASSED_THROUGH = ("id", "map")  # keys of a JSONL input line copied to its output row
FOLLOW_UP = ("reply_to", "answer")  # the keys of an answer line, copied to its output row too


@dataclass(frozen=True)
class InputLine:
    number: int                 # 1-based line number
    sentence: str | None        # None when the line could not be read (see error)
    extra: dict = field(default_factory=dict)  # the PASSED_THROUGH keys of a JSONL line
    error: str | None = None    # why the line could not be read, naming the file and line
    reply_to: str | None = None  # an answer line: the id of the earlier line whose question it answers
    answer: str | None = None    # ... and the person's words

    @property
    def follow_up(self) -> bool:
        return self.reply_to is not None


def read_input_lines(path: str | Path) -> list[InputLine]:
    """Every line of ``path`` (a final newline ends the last line; it starts no new one); CRLF is read as LF."""
    path = Path(path)
    pieces = path.read_bytes().split(b"\n")
    if pieces[-1] == b"":
        pieces.pop()
    jsonl = path.suffix == ".jsonl"
    return [_line(path, n, raw.removesuffix(b"\r"), jsonl) for n, raw in enumerate(pieces, start=1)]


def _line(path: Path, number: int, raw: bytes, jsonl: bool) -> InputLine:
    where = f"{path}, line {number}"
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        return InputLine(number, None, error=f"{where}: not UTF-8 text (byte {err.start + 1}: {err.reason}); "
                                             "save the file as UTF-8")
    if not jsonl or not text.strip():  # a blank JSONL line is an empty command, as a blank text line is
        return InputLine(number, text)
    try:
        obj = json.loads(text)
    except json.JSONDecodeError as err:
        obj, reason = None, f"not JSON ({err.msg} at column {err.colno})"
    else:
        reason = "not an object"
    if isinstance(obj, dict) and "reply_to" in obj and "sentence" not in obj:
        return _follow_up(where, number, obj)
    if not isinstance(obj, dict) or not isinstance(obj.get("sentence"), str):
        if isinstance(obj, dict):
            reason = 'no "sentence" string'
        return InputLine(number, None, error=f'{where}: {reason}; a .jsonl input line is {{"sentence": "..."}} '
                                             '(or an answer, {"reply_to": ID, "answer": "..."})')
    return InputLine(number, obj["sentence"], {k: obj[k] for k in PASSED_THROUGH if k in obj})


def _follow_up(where: str, number: int, obj: dict) -> InputLine:
    """An answer line (module docstring); an error naming the line when its keys are not text."""
    extra = {k: obj[k] for k in (*PASSED_THROUGH, *FOLLOW_UP) if k in obj}
    reply_to, answer = obj.get("reply_to"), obj.get("answer")
    if not isinstance(reply_to, (str, int)) or isinstance(reply_to, bool):
        return InputLine(number, None, extra, f'{where}: "reply_to" is {reply_to!r}; write the id of an earlier line')
    if not isinstance(answer, str):
        return InputLine(number, None, extra, f'{where}: "answer" is {answer!r}; write the person\'s answer as text')
    return InputLine(number, None, extra, reply_to=str(reply_to), answer=answer)
