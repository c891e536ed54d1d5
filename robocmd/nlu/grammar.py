"""The grammar NLU's grammar: the hand-written grammars/nlu.lark plus frame templates generated
from the lexicon (robocmd/nlu/lexicon.py, counted on the training split).

Generated per frame F of the lexicon: its verbs as one terminal (VERB_F) and per element the
signatures training saw (a noun phrase, the prepositions that open it as one terminal, single
words), assembled into ``frame__F: head__F slots__F?``. grammars/nlu.lark's header lists the
rule shapes. The rule names are made here only (``rule_names``), so the forest reader maps a
rule back to its frame or element with the same spelling.

Example:
    text = grammar_text(lexicon, load_action_list())   # Lark text: nlu.lark + generated rules
    "frame: frame__bringing | ..." in text
"""

from __future__ import annotations

import json
import re

from robocmd.language.command import GRAMMARS_DIR, ActionList
from robocmd.nlu.lexicon import LOCATIVES, PERSONS, PREPOSITIONS, PRONOUNS
from robocmd.nlu.trust import STATEMENT_FRAMES

# Keywords of grammars/nlu.lark that may also be nouns ("the left of", "the top"), always in NOUN.
NOUN_KEYWORDS = ["left", "right", "front", "top", "back", "side", "close"]
# The words a one-word slot of training also takes: a state word its opposite (training saw "switch the fan off" but
# not "... on"), a person's object pronoun the others ("give me the milk" -> "give her the milk"; not "them" or "it",
# which name things as often as people).
SAME_SLOT = {"on": ["off"], "off": ["on"], **{p: [q for q in PERSONS if q != p] for p in PERSONS}}
# Elements that say where something is, which any locative preposition opens, not only those training saw: HuRIC's
# Being_located Locations open with in, on, near, next to and between; people also say "tom is at the door"
WHERE_ELEMENTS = frozenset({("Being_located", "Location")})


def _lit(word: str) -> str:
    return json.dumps(word)


def _key(name: str) -> str:
    return name.lower()


def rule_names(actions: ActionList) -> tuple[dict[str, str], dict[str, str]]:
    """The generated rule names -> what they stand for: (frame rules -> frame, element rules -> element).

    Example: rule_names(actions)[0]["frame__bringing"] == "Bringing";
             rule_names(actions)[1]["el__bringing__goal"] == "Goal"
    """
    frames = {f"frame__{_key(f)}": f for f in actions.element_rules}
    elements = {f"el__{_key(f)}__{_key(e)}": e for f, es in actions.element_rules.items() for e in es}
    return frames, elements


def grammar_text(lexicon: dict, actions: ActionList, min_verb_count: int = 1, min_slot_count: int = 1,
                 pool_prepositions: tuple[str, ...] = (), lone_words: bool = False) -> str:
    """The whole grammar: grammars/nlu.lark (package data), then the rules generated from the lexicon."""
    return (GRAMMARS_DIR / "nlu.lark").read_text(encoding="utf-8") + "\n" + lexicon_rules(
        lexicon, actions, min_verb_count, min_slot_count, pool_prepositions, lone_words)


def element_prepositions(lexicon: dict) -> dict[str, set[str]]:
    """Per element name, the prepositions that open it in any frame of training ("Path": by, through, via)."""
    found: dict[str, set[str]] = {}
    for elements in lexicon["slots"].values():
        for element, sigs in elements.items():
            for sig in sigs:
                base = sig.split("+")[0]
                if base.startswith("pp:") and re.fullmatch(r"[a-z]+", base[3:]):
                    found.setdefault(element, set()).add(base[3:])
    return found


def lone_word_counts(lexicon: dict) -> dict[str, int]:
    """Per word, how often training saw it as a whole one-word element ("quickly" as a Manner)."""
    counts: dict[str, int] = {}
    for elements in lexicon["slots"].values():
        for sigs in elements.values():
            for sig, n in sigs.items():
                if sig.startswith("w:"):
                    counts[sig[2:]] = counts.get(sig[2:], 0) + n
    return counts


def lexicon_rules(lexicon: dict, actions: ActionList, min_verb_count: int = 1, min_slot_count: int = 1,
                  pool_prepositions: tuple[str, ...] = (), lone_words: bool = False) -> str:
    """The generated part of the grammar: frame templates, verbs and slots (Lark text).

    ``min_verb_count``: a verb evokes a frame when training saw it this often; ``min_slot_count``:
    an element signature becomes a slot when seen this often. ``pool_prepositions``: the elements that, where
    training saw one opened by a preposition in this frame, may be opened by any preposition that opens it in
    another frame (a Path: an Arriving Path "by the back door" when only Motion's Paths were opened by "by").
    ``lone_words``: a word training saw only as a whole one-word element ("quickly") is not a noun, so it
    does not end a noun phrase ("to the stairs quickly").
    """
    pooled = {e: p for e, p in element_prepositions(lexicon).items() if e in pool_prepositions}
    frames = [f for f in sorted(lexicon["frames"]) if f in actions.element_rules]
    keywords: set[str] = set()
    lines, frame_alts, run_on_alts = [], [], []
    for frame in frames:
        verbs = sorted(v for v, c in lexicon["verbs"].items() if c.get(frame, 0) >= min_verb_count)
        if not verbs:
            continue
        f = _key(frame)
        keywords.update(w for v in verbs for w in v.split())
        single = [v for v in verbs if len(v.split()) == 1]
        alts = [" ".join(_lit(w) for w in v.split()) for v in verbs if len(v.split()) > 1]
        if single:
            lines.append(f"VERB_{f.upper()}: " + " | ".join(_lit(v) for v in single))
            alts.insert(0, f"VERB_{f.upper()}")
        lines.append(f"verb__{f}: " + " | ".join(alts))
        slot_rules, pre_rules = [], []
        for element, sigs in sorted(lexicon["slots"].get(frame, {}).items()):
            if element not in actions.element_rules[frame]:
                continue
            alts, pre, el_preps = [], False, []
            for sig, n in sorted(sigs.items()):
                if n < min_slot_count:
                    continue
                base = sig.split("+")[0]
                if base == "pre:np":
                    pre = True
                    continue
                if base == "np":
                    alt = "np"
                elif base.startswith("pp:"):
                    prep = base[3:]
                    if re.fullmatch(r"[a-z]+", prep) and prep not in el_preps:
                        el_preps.append(prep)
                    continue
                else:  # w:WORD; "on" also allows "off", and back; "me" allows "her" (SAME_SLOT)
                    word = base[2:]
                    for w in [word, *SAME_SLOT.get(word, [])]:
                        keywords.add(w)
                        if _lit(w) not in alts:
                            alts.append(_lit(w))
                    continue
                if alt not in alts:
                    alts.append(alt)
            if (frame, element) in WHERE_ELEMENTS:  # where a thing is: any locative ("the keys are by the door")
                el_preps += sorted(LOCATIVES - set(el_preps))
            if el_preps:  # one terminal for the prepositions that open this element (pooled: those of the
                el_preps += sorted(pooled.get(element, set()) - set(el_preps))  # other frames too, in a fixed order)
                term = f"PREP_{f.upper()}__{_key(element).upper()}"
                lines.append(f"{term}: " + " | ".join(_lit(p) for p in el_preps))
                lines.append(f"pp__{f}__{_key(element)}: {term} ptail? np")
                alts.append(f"pp__{f}__{_key(element)}")
                keywords.update(el_preps)
            rule = f"el__{f}__{_key(element)}"
            if alts:
                lines.append(f"{rule}: " + " | ".join(alts))
                slot_rules.append(rule)
            if pre:  # an element before the verb is a noun phrase ("the bed is ...") or one of its words ("carefully")
                lines.append(f"pre{rule}: " + " | ".join(["np"] + [a for a in alts if a.startswith('"')]))
                pre_rules.append(f"pre{rule}")
        # frame__F: head__F slots__F?  (head: [pre__F] verb__F; slots: a left-recursive list, so
        # Earley predicts two items per frame at a clause start, not one per optional combination)
        head = f"verb__{f}"
        if pre_rules:
            lines.append(f"pre__{f}: " + " | ".join(pre_rules))
            lines.append(f"head__{f}: verb__{f} | pre__{f} verb__{f}")
            head = f"head__{f}"
        if slot_rules:
            lines.append(f"slot__{f}: " + " | ".join(slot_rules + ["gap"]))
            lines.append(f"slots__{f}: slot__{f} | slots__{f} slot__{f}")
            lines.append(f"frame__{f}: {head} | {head} slots__{f}")
        else:
            lines.append(f"frame__{f}: {head}")
        frame_alts.append(f"frame__{f}")
        if frame not in STATEMENT_FRAMES:  # an imperative, verb first; a copula ("is on the desk") needs its subject
            lines.append(f"vframe__{f}: verb__{f}" + (f" | verb__{f} slots__{f}" if slot_rules else ""))
            run_on_alts.append(f"vframe__{f}")
    closed = PREPOSITIONS | PRONOUNS | {"and", "or", "the", "a", "an", "is", "are", "left", "right", "front", "top",
                                         "back", "side", "close"}
    lone = lone_word_counts(lexicon) if lone_words else {}
    nouns = sorted(w for w in keywords if lexicon["span_words"].get(w, 0) > lone.get(w, 0) and w not in closed
                   and re.fullmatch(r"[a-z]+", w))
    lines.append("NOUN: " + " | ".join(_lit(w) for w in NOUN_KEYWORDS + [w for w in nouns if w not in NOUN_KEYWORDS]))
    lines.append("frame: " + (" | ".join(frame_alts) if frame_alts else '"frame__never__"'))
    lines.append("vframe: " + (" | ".join(run_on_alts) if run_on_alts else '"frame__never__"'))
    return "\n".join(lines) + "\n"
