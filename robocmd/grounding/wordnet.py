"""WordNet 3.0's nouns, read from the database files: a word's senses, a sense's words and its hypernyms.

The grounder matches a word the map does not list by what it means (robocmd.grounding.meaning): "sofa" is a
synonym of "couch", a "laptop" is a kind of "computer". The meanings come from Princeton's WordNet 3.0 as
Debian's `wordnet-base` package installs it (/usr/share/wordnet; scripts/install.sh installs it), or the folder
``$WORDNET_DIR`` names. Only three of its files are read, and only the nouns: a map holds things.
- ``index.noun``: lemma -> its senses (synset offsets), most frequent first; read whole on first use (0.1 s);
- ``data.noun``: one synset per line at its byte offset: its words, its lexicographer file (artifact, person, ...)
  and its pointers; read a line at a time by seeking to the offset, and cached;
- ``noun.exc``: irregular plurals ("mice mouse", "feet foot").
No library and no download: the files are plain text (WordNet's wndb(5) format). Without them the grounder
matches listed words only, as before WordNet was used, and says so once (``available``).

    >>> wn = WordNet.default()                                          # doctest: +SKIP
    >>> [wn.synset(o).words[0] for o in wn.senses("sofa")]              # doctest: +SKIP
    ['sofa']                                                            # the synset of sofa, couch, lounge
    >>> wn.synset(wn.senses("laptop")[0]).hypernyms                     # doctest: +SKIP
    ('03985232',)                                                       # portable computer
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

DEFAULT_DIR = Path("/usr/share/wordnet")  # Debian / Ubuntu: apt-get install wordnet-base
FILES = ("index.noun", "data.noun", "noun.exc")
# WordNet's rules for a noun's plural endings (morphy, in WordNet's morph.c): ending -> what replaces it
DETACHMENT = (("ses", "s"), ("xes", "x"), ("zes", "z"), ("ches", "ch"), ("shes", "sh"), ("men", "man"),
              ("ies", "y"), ("s", ""))
HYPERNYMS = frozenset({"@", "@i"})  # a hypernym and an instance's hypernym ("Rome" -> city)


@dataclass(frozen=True)
class Synset:
    """One noun sense: its ``offset`` in data.noun, its ``words`` (lower case, "_" between words), its
    lexicographer file (``lexname``: "noun.artifact", "noun.person", ...) and its ``hypernyms`` (offsets)."""
    offset: str
    lexname: str
    words: tuple[str, ...]
    hypernyms: tuple[str, ...]


# WordNet's lexicographer files of nouns, by number (lexnames(5)); the ones a map's entities can be in are chosen in
# robocmd.grounding.meaning
LEXNAMES = ("adj.all", "adj.pert", "adv.all", "noun.Tops", "noun.act", "noun.animal", "noun.artifact",
            "noun.attribute", "noun.body", "noun.cognition", "noun.communication", "noun.event", "noun.feeling",
            "noun.food", "noun.group", "noun.location", "noun.motive", "noun.object", "noun.person",
            "noun.phenomenon", "noun.plant", "noun.possession", "noun.process", "noun.quantity", "noun.relation",
            "noun.shape", "noun.state", "noun.substance", "noun.time")


class WordNet:
    """The noun part of a WordNet database folder (module docstring)."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)
        missing = [name for name in FILES if not (self.folder / name).is_file()]
        if missing:
            raise FileNotFoundError(
                f"WordNet: {self.folder} has no {', '.join(missing)}; install Debian's wordnet-base "
                "(bash scripts/install.sh does it; or apt-get install wordnet-base), or set WORDNET_DIR to a "
                "folder holding WordNet 3.0's index.noun, data.noun and noun.exc")
        self._index: dict[str, tuple[str, ...]] | None = None
        self._exceptions: dict[str, tuple[str, ...]] | None = None
        self._data = None  # the open data.noun, binary: offsets are bytes
        self._synsets: dict[str, Synset] = {}

    @classmethod
    def default(cls) -> WordNet | None:
        """The WordNet of ``$WORDNET_DIR`` or /usr/share/wordnet, read once per process; None (with one warning)
        when neither has it."""
        return _default(os.environ.get("WORDNET_DIR") or str(DEFAULT_DIR))

    def senses(self, word: str) -> tuple[str, ...]:
        """The synset offsets of a noun (words joined by "_" or " "), most frequent first, then those of its base
        forms as WordNet's morphy gives them ("pants" is a lemma of its own, underwear, and the plural of "pant",
        trousers). () when WordNet has no such noun."""
        word = word.lower().replace(" ", "_")
        index = self._read_index()
        found = list(index.get(word, ()))
        for base in self.base_forms(word):
            found += [o for o in index.get(base, ()) if o not in found]
        return tuple(found)

    def senses_as_is(self, word: str) -> tuple[str, ...]:
        """The senses of the word itself, without looking for a base form."""
        return self._read_index().get(word.lower().replace(" ", "_"), ())

    def base_forms(self, word: str) -> list[str]:
        """A plural's singular forms, as WordNet's morphy finds them: its exceptions list, then its endings."""
        if self._exceptions is None:
            exceptions: dict[str, tuple[str, ...]] = {}
            for line in (self.folder / "noun.exc").read_text(encoding="latin-1").splitlines():
                inflected, *bases = line.split()
                exceptions[inflected] = tuple(bases)
            self._exceptions = exceptions
        out = list(self._exceptions.get(word, ()))
        for ending, replacement in DETACHMENT:
            if word.endswith(ending) and len(word) > len(ending) + 1:
                out.append(word[: -len(ending)] + replacement)
        return out

    def synset(self, offset: str) -> Synset:
        """The synset at ``offset`` in data.noun (cached)."""
        found = self._synsets.get(offset)
        if found is None:
            found = self._synsets[offset] = self._read_synset(offset)
        return found

    def _read_index(self) -> dict[str, tuple[str, ...]]:
        if self._index is None:
            index = {}
            with open(self.folder / "index.noun", encoding="latin-1") as handle:
                for line in handle:
                    if line.startswith(" "):  # the licence at the top of the file
                        continue
                    # lemma pos synset_cnt p_cnt [ptr_symbol...] sense_cnt tagsense_cnt synset_offset...
                    fields = line.split()
                    count, pointers = int(fields[2]), int(fields[3])
                    index[fields[0]] = tuple(fields[6 + pointers: 6 + pointers + count])
            self._index = index
        return self._index

    def _read_synset(self, offset: str) -> Synset:
        if self._data is None:
            self._data = open(self.folder / "data.noun", "rb")  # noqa: SIM115  (kept open: one seek per synset)
        self._data.seek(int(offset))
        # offset lex_filenum ss_type w_cnt word lex_id [word lex_id...] p_cnt [symbol offset pos source/target...]
        fields = self._data.readline().decode("latin-1").split(" | ")[0].split()
        if fields[0] != offset:
            raise ValueError(f"WordNet: {self.folder / 'data.noun'} has no synset at byte {offset}; "
                             "index.noun and data.noun are of different WordNet versions")
        count = int(fields[3], 16)
        words = tuple(fields[4 + 2 * k].lower() for k in range(count))
        at = 4 + 2 * count
        pointers = int(fields[at])
        hypernyms = tuple(fields[at + 2 + 4 * k] for k in range(pointers)
                          if fields[at + 1 + 4 * k] in HYPERNYMS and fields[at + 3 + 4 * k] == "n")
        lexnum = int(fields[1])
        return Synset(offset, LEXNAMES[lexnum] if lexnum < len(LEXNAMES) else "", words, hypernyms)


@lru_cache(maxsize=4)
def _default(folder: str) -> WordNet | None:
    try:
        return WordNet(folder)
    except FileNotFoundError as err:
        warnings.warn(f"{err}. Until then the grounder matches only the words a map lists (no synonyms, no "
                      "'kind of'; docs/grounding.md).", stacklevel=3)
        return None
