"""The words that training maps list for each entity type: HuRIC's Computer lists computer, laptop, pc, pocketpc.

One map names an entity with a few words, another map the same kind of thing with others. ``count_type_vocabulary``
counts, over the TRAINING commands' maps only (the lexicon stage writes it into data/lexicon.json; each CV fold
counts its own training folds: stages/cv_infer.py), how many maps list each word for an entity of each type, and
keeps a word for a type when (below: "pillow" is in one map only)
- at least MIN_MAPS maps list it for that type (one map's odd word is no vocabulary), and
- no other type lists it as often (a word listed for two types says neither: "bowl" for Vase and Bowl is Bowl's).
The grounder uses it last, after WordNet (robocmd.grounding.meaning): a word no entity of the map lists, neither a
synonym nor a kind of one of the map's things, that training maps list for a type of this map.

    >>> count_type_vocabulary([{"map": {"entities": [{"type": "Pillow", "lexical_references": ["pillow", "cushion"]}]}},
    ...                        {"map": {"entities": [{"type": "Pillow", "lexical_references": ["cushion"]}]}}])
    {'Pillow': ['cushion']}
"""

from __future__ import annotations

from collections import Counter, defaultdict

from robocmd.grounding.words import words

MIN_MAPS = 2  # chosen on train + dev (docs/grounding.md); 1 keeps every annotator's one-off word


def count_type_vocabulary(records: list[dict], min_maps: int = MIN_MAPS) -> dict[str, list[str]]:
    """type -> the words its training maps list for it (module docstring), each sorted; records without a map add
    nothing."""
    counts: dict[str, Counter] = defaultdict(Counter)
    for record in records:
        listed = {(e["type"], " ".join(words(ref))) for e in (record.get("map") or {}).get("entities", [])
                  for ref in e.get("lexical_references", []) if words(ref)}
        for kind, word in listed:  # a map counts once per (type, word), however many entities list it
            counts[kind][word] += 1
    best: dict[str, int] = Counter()
    for kind, found in counts.items():
        for word, n in found.items():
            best[word] = max(best[word], n)
    vocabulary = {}
    for kind, found in sorted(counts.items()):
        kept = sorted(w for w, n in found.items() if n >= min_maps and n == best[w]
                      and sum(1 for other in counts.values() if other.get(w) == n) == 1)
        if kept:
            vocabulary[kind] = kept
    return vocabulary


def read_type_vocabulary(lexicon: dict | None) -> dict[str, set[str]]:
    """The lexicon's ``type_vocabulary`` (type -> words) as sets; {} for a lexicon without one (made before it)."""
    return {kind: set(found) for kind, found in ((lexicon or {}).get("type_vocabulary") or {}).items()}
