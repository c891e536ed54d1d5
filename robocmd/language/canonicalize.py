"""The canonicalizer: an LLM's raw reply -> a valid command, or the reason it cannot be one.

The hybrid method's second step (the study's "canonicalizer"), in four moves:

1. **Extract** the JSON: from inside a code fence or surrounding prose, the first object
   that looks like a command; a reply cut at ``max_new_tokens`` is closed after its last
   complete value (the half-written value is dropped, never guessed).
2. **Remap** names: frame synonyms and element synonyms of grammars/actions.yaml, case,
   spaces and hyphens forgiven (``ActionList.canonical_frame`` / ``canonical_element``).
   Shapes an LLM tends to write are accepted too: a bare frame, a list of frames, elements
   as a list of ``{"type", "text"}`` items or as keys beside ``"frame"``.
3. **Light constraint**: frames outside the action list and elements a frame does not
   allow are dropped; a repeated element becomes a list; an exact repeat of a frame (the
   small model's loops) is dropped, and so is a frame whose every element was dropped.
   **Values are grounded in the command**: every HuRIC value (all 1,330 in train and test)
   is a contiguous run of the command's words, so a value that is not is a hallucination
   or a paraphrase. It is snapped to the closest run of the command's words when that is
   close (mean word/character similarity > ``SNAP_RATIO``: "to kitchen" -> "to the kitchen"),
   and dropped otherwise: for a robot, acting on words the user never said ("rm -rf /")
   is worse than missing one element.
4. **Strict validation** by the command grammar and the action list (``command.validate``).

Each move that changes the reply leaves a note, which the trace keeps. Canonicalization
fails (``command is None``) only when there is no command to find: no JSON, JSON that is
not a command, or frames none of which is in the action list; the error then says what was
wrong, for the feedback prompt (what was dropped, and the allowed frames). ``{"frames": []}`` written by the LLM is a valid answer.

Example:
    >>> r = canonicalize('Sure! ```json\\n{"frames":[{"frame":"Fetch","elements":{"Object":"the book"}}]}\\n```',
    ...                  "fetch the book")
    >>> r.command
    {'frames': [{'frame': 'Bringing', 'elements': {'Theme': 'the book'}}]}
"""

from __future__ import annotations

import difflib
import json
import re
from dataclasses import dataclass, field

from robocmd.language.command import (
    ActionList, CommandError, canonical_text, load_action_list, normalize_value, validate,
)

SNAP_RATIO = 0.75       # similarity (mean of word and character ratios) to snap a value to a span; 0.7..0.9
MAX_REPLY_CHARS = 20_000  # a longer reply is cut before the JSON search (the search is quadratic at worst)

_FENCE = re.compile(r"```[a-zA-Z]*\s*\n?(.*?)(?:```|$)", re.DOTALL)
_WORD = re.compile(r"[\w']+")
FRAME_KEYS = ("frame", "name", "action", "type", "frame_name")
ELEMENT_KEYS = ("elements", "arguments", "args", "roles", "frame_elements", "slots", "parameters")
ITEM_NAME_KEYS = ("type", "name", "element", "role", "key")
ITEM_VALUE_KEYS = ("text", "value", "span", "filler")
_REPEATED = object()  # stands for the value of a key an object repeats


@dataclass
class Canonicalized:
    command: dict | None                  # the valid canonical command, or None
    error: CommandError | None = None     # why there is no command (None when there is one)
    notes: list[str] = field(default_factory=list)  # what was changed on the way


# ---------------------------------------------------------------- 1. extract


def extract_json(text: str) -> tuple[object | None, list[str]]:
    """The JSON value in a reply that most looks like a command, and notes on how it was found.

    Example:
        >>> extract_json('Here it is: {"frames": []} hope that helps')
        ({'frames': []}, ['JSON taken from surrounding text'])
    """
    notes: list[str] = []
    text = text[:MAX_REPLY_CHARS]
    fenced = _FENCE.search(text)
    if fenced and "{" in fenced.group(1):
        text, notes = fenced.group(1), ["JSON taken from a code fence"]
    decoder = json.JSONDecoder(object_pairs_hook=_FirstWins)
    found = []
    for match in re.finditer(r"[{\[]", text):
        try:
            value, end = decoder.raw_decode(text, match.start())
        except json.JSONDecodeError:
            continue
        if isinstance(value, (dict, list)):
            found.append((match.start(), end, value))
            if _looks_like_command(value):
                break
    best = next((f for f in found if _looks_like_command(f[2])), None)
    if best is not None:
        start, end, value = best
        if text[:start].strip() or text[end:].strip():
            notes.append("JSON taken from surrounding text")
        return value, notes
    repaired = _repair(text, decoder)
    if repaired is not None and (_looks_like_command(repaired[0]) or not found):
        return repaired[0], [*notes, repaired[1]]
    if found:  # some JSON, none of it a command: constrain() says why
        return found[0][2], [*notes, "JSON taken from surrounding text"]
    return None, notes


def _repair(text: str, decoder: json.JSONDecoder) -> tuple[object, str] | None:
    """The JSON from the first '{' when it is cut short or breaks off: closed after its last complete value."""
    start = text.find("{")
    if start >= 0:
        try:
            decoder.raw_decode(text, start)
            cut, note = len(text), "truncated JSON closed after its last complete value"
        except json.JSONDecodeError as err:  # cut or malformed: keep what comes before the fault
            cut = err.pos
            note = ("truncated JSON closed after its last complete value" if not text[cut:].strip()
                    else f"malformed JSON cut at character {cut - start}, closed after its last complete value")
        repaired = close_truncated(text[start:cut])
        if repaired is not None:
            try:
                return decoder.decode(repaired), note
            except json.JSONDecodeError:
                pass
    return None


class _FirstWins(dict):
    """A JSON object whose repeated keys keep their first value (the small LLM's loops repeat
    keys with worse values); the repeats are remembered for the notes."""

    def __init__(self, pairs):
        super().__init__()
        self.repeated = []
        for key, value in pairs:
            if key in self:
                self.repeated.append(key)
            else:
                self[key] = value


def _looks_like_command(value) -> bool:
    if isinstance(value, dict):
        return "frames" in value or any(k in value for k in FRAME_KEYS)
    return isinstance(value, list) and any(isinstance(v, dict) and any(k in v for k in FRAME_KEYS) for v in value)


def close_truncated(text: str) -> str | None:
    """Cut a JSON text after its last complete value and close the open brackets.

    Example:
        >>> close_truncated('{"frames":[{"frame":"Motion","elements":{"Goal":"to the kit')
        '{"frames":[{"frame":"Motion","elements":{}}]}'
    """
    stack: list[str] = []          # open brackets
    expect_key: list[bool] = []    # per open object: is the next string a key?
    safe = None                    # (end index, closers) after the last complete value
    i, n = 0, len(text)
    last_open = None               # index just after the last '{' or '[' (an empty container is complete)

    def closers() -> str:
        return "".join("}" if b == "{" else "]" for b in reversed(stack))

    while i < n:
        c = text[i]
        if c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            if j >= n:
                break  # the reply ends inside a string
            is_key = bool(stack) and stack[-1] == "{" and expect_key[-1]
            i = j + 1
            if not is_key:
                safe = (i, closers())
            continue
        if c in "{[":
            stack.append(c)
            expect_key.append(c == "{")
            last_open = (i + 1, closers())
            safe = last_open
        elif c in "}]":
            if not stack:
                break
            stack.pop()
            expect_key.pop()
            safe = (i + 1, closers())
            if not stack:
                return text[:i + 1]
        elif c == ":":
            if expect_key:
                expect_key[-1] = False
        elif c == ",":
            if stack and stack[-1] == "{":
                expect_key[-1] = True
        elif c.isalnum() or c in "-.+":
            j = i
            while j < n and (text[j].isalnum() or text[j] in "-.+"):
                j += 1
            i = j
            if j < n:  # a number or literal that the text goes on after is complete
                safe = (i, closers())
            continue
        i += 1
    if safe is None:
        return None
    end, close = safe
    return re.sub(r"[,:]\s*$", "", text[:end].rstrip()) + close


# ---------------------------------------------------------------- 2.-3. remap and constrain


def _frames_of(value) -> list | None:
    if isinstance(value, list):
        return value
    if isinstance(value, dict):
        if "frames" in value:
            frames = value["frames"]
            return frames if isinstance(frames, list) else [frames]
        if any(k in value for k in FRAME_KEYS):
            return [value]
    return None


def _elements_of(frame: dict, name_key: str) -> list[tuple[str, object]]:
    for key in ELEMENT_KEYS:
        if key in frame:
            raw = frame[key]
            break
    else:  # elements written beside the frame name
        return ([(k, v) for k, v in frame.items() if k != name_key and isinstance(k, str)]
                + [(k, _REPEATED) for k in getattr(frame, "repeated", ()) if k != name_key])
    if isinstance(raw, dict):
        return list(raw.items()) + [(k, _REPEATED) for k in getattr(raw, "repeated", ())]
    items = []
    for item in raw if isinstance(raw, list) else []:
        if isinstance(item, dict):
            name = next((item[k] for k in ITEM_NAME_KEYS if isinstance(item.get(k), str)), None)
            value = next((item[k] for k in ITEM_VALUE_KEYS if k in item), None)
            if name is not None:
                items.append((name, value))
        elif isinstance(item, (list, tuple)) and len(item) == 2 and isinstance(item[0], str):
            items.append((item[0], item[1]))
    return items


def _values_of(value) -> list[str]:
    if isinstance(value, (str, int, float)) and not isinstance(value, bool):
        value = [value]
    if not isinstance(value, list):
        return []
    return [normalize_value(str(v)) for v in value
            if isinstance(v, (str, int, float)) and not isinstance(v, bool) and normalize_value(str(v))]


def ground(value: str, sentence: str) -> str | None:
    """The run of the command's words that ``value`` stands for, or None when there is none close.

    Example:
        >>> ground("To the Kitchen", "please go to the kitchen now"), ground("to kitchen", "go to the kitchen")
        ('to the kitchen', 'to the kitchen')
        >>> ground("the garage", "go to the kitchen") is None
        True
    """
    spans = [m.span() for m in _WORD.finditer(sentence)]
    # apostrophes at a word's ends are ignored, as the metrics' normalize() ignores them: "s" stands for "'s"
    lower = [sentence[a:b].lower().strip("'") for a, b in spans]
    target = [w for w in (w.lower().strip("'") for w in _WORD.findall(value)) if w]
    if not target or not spans:
        return None

    def text(i: int, size: int) -> str:  # the command's own characters, "t-shirt" kept whole
        return normalize_value(sentence[spans[i][0]:spans[i + size - 1][1]])

    k = len(target)
    for i in range(len(lower) - k + 1):
        if lower[i:i + k] == target:
            return text(i, k)
    joined, wanted = " ".join(target), set(target)
    best, best_key = None, (-1.0, SNAP_RATIO)
    for size in range(max(1, k - 2), k + 3):
        for i in range(len(lower) - size + 1):
            span = lower[i:i + size]
            # words catch a missing or extra word, characters a misspelt one
            ratio = (difflib.SequenceMatcher(None, target, span, autojunk=False).ratio()
                     + difflib.SequenceMatcher(None, joined, " ".join(span), autojunk=False).ratio()) / 2
            # an LLM tends to leave words out ("a wide room" for "a very wide room"), so a span that keeps
            # all of the value's words beats a shorter one that is closer in characters
            recall = len(wanted & set(span)) / len(wanted)
            if ratio > SNAP_RATIO and (recall, ratio) > best_key:
                best, best_key = text(i, size), (recall, ratio)
    return best


def constrain(value, sentence: str | None = None, actions: ActionList | None = None) -> tuple[dict | None, list[str]]:
    """Parsed JSON -> a command of the action list (names remapped, extras dropped), with notes.

    None when the JSON is not a command at all, or when it names frames and none is allowed.
    """
    actions = actions or load_action_list()
    notes: list[str] = []
    frames_in = _frames_of(value)
    if frames_in is None:
        return None, ["the JSON is not a command: no \"frames\" list"]
    frames: list[dict] = []
    for raw in frames_in:
        if not isinstance(raw, dict):
            notes.append(f"dropped a frame that is not an object: {str(raw)[:40]!r}")
            continue
        name_key = next((k for k in FRAME_KEYS if isinstance(raw.get(k), str)), None)
        if name_key is None:
            notes.append('dropped a frame without a "frame" name')
            continue
        name = actions.canonical_frame(raw[name_key])
        if name is None:
            notes.append(f"dropped unknown frame {str(raw.get(name_key, '?'))[:40]!r}")
            continue
        if name != raw[name_key]:
            notes.append(f"frame {raw[name_key]!r} -> {name}")
        elements: dict[str, list[str]] = {}
        for key, val in _elements_of(raw, name_key):
            if val is _REPEATED:
                notes.append(f"dropped a repeat of element {str(key)[:40]!r} in frame {name}")
                continue
            element = actions.canonical_element(name, str(key))
            if element is None:
                notes.append(f"dropped element {str(key)[:40]!r}, which frame {name} does not allow")
                continue
            if element != key:
                notes.append(f"element {key!r} -> {element}")
            for v in _values_of(val):
                grounded = ground(v, sentence) if sentence is not None else v
                if grounded is None:
                    notes.append(f"dropped {name}.{element} value {v[:40]!r}: not in the command")
                    continue
                if grounded != v:
                    notes.append(f"{name}.{element} value {v[:40]!r} -> {grounded!r} (the command's words)")
                if grounded not in elements.setdefault(element, []):
                    elements[element].append(grounded)
        frame = {"frame": name, "elements": {e: vs[0] if len(vs) == 1 else vs for e, vs in elements.items() if vs}}
        if not frame["elements"] and _elements_of(raw, name_key):
            # every element it had was dropped: an action with nothing to act on (HuRIC has none)
            notes.append(f"dropped frame {name}: none of its elements is allowed and in the command")
            continue
        if frame in frames:
            notes.append(f"dropped a repeat of frame {name}")
            continue
        frames.append(frame)
    if frames_in and not frames:
        return None, notes
    return {"frames": frames}, notes


# ---------------------------------------------------------------- 4. all together


def canonicalize(reply: str, sentence: str | None = None, actions: ActionList | None = None) -> Canonicalized:
    """A raw LLM reply (and the command it answers, for grounding) -> ``Canonicalized``."""
    actions = actions or load_action_list()
    value, notes = extract_json(reply or "")
    if value is None:
        return Canonicalized(None, CommandError("the reply holds no JSON object; answer with the command JSON only"), notes)
    command, more = constrain(value, sentence, actions)
    notes += more
    if command is None:
        unknown = [n for n in more if n.startswith("dropped unknown frame")]
        dropped = [n for n in more if n.startswith("dropped")][:4] or more[-1:]
        message = "; ".join(dropped) + ("; use only the allowed frames" if unknown else "")
        return Canonicalized(None, CommandError(message, None, actions.frames if unknown else ()), notes)
    try:
        return Canonicalized(validate(canonical_text(command), actions), None, notes)
    except CommandError as err:  # not expected after constrain; kept so that nothing escapes
        return Canonicalized(None, err, notes)
