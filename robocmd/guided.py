"""The ``guided`` method: grammar_nlu and constrained on every command, each helping the other.

1. ``grammar_nlu`` parses the command (3 ms);
2. ``constrained`` decodes it with the grammar's parse as its *draft*: where the LLM agrees with
   the parse, which is most of the time, the parse's tokens are checked in one forward pass
   instead of one pass each (speculative decoding in robocmd.decoding.generate; the LLM's output is its
   greedy output, token for token, so the draft changes the speed only);
3. the answer is the one of the two with the higher *calibrated* confidence: each method's
   confidence raised to its own ``confidence_power``, both fitted on dev
   (scripts/tune_confidence.py), so that the two are on one scale. When both agree, that is the
   answer, with the higher of the two confidences.
4. with the robot's semantic map, grammar_nlu reads the command with it (the map chooses between its
   readings, robocmd.grounding.map_fit), and when the two answers differ, the one the map bears out better
   (robocmd.grounding.map_fit.MapFit) wins; the confidences decide only a tie.
5. ``Rerank`` (on by default) replaces steps 3 and 4 where both sides give a command and the two differ: the
   candidates are the grammar's best distinct readings (``GrammarNLU.nbest``) and the LLM's answer, each
   scored by the LLM's log-probability of its text + grammar_weight * its grammar score (relative to the
   best reading's; an answer the grammar did not read scores as its last reading) + fit_weight * its map fit.
   Where the two agree (about two commands in three), nothing is scored, so a typical command costs no more.

Designs tried on dev (docs/methods.md, "guided"): stacking, the grammar's parse in the prompt of an
adapter trained on cross-fitted parses, copied the parse on 56 of 59 dev commands and scored
below either method; this selector scored above both.
"""

from __future__ import annotations

from dataclasses import dataclass

from robocmd.grounding.map_fit import MapFit
from robocmd.language.command import canonical_text
from robocmd.language.confidence import calibrated
from robocmd.language.results import attempt, is_failure, result


def side_confidence(answer: dict, power: float) -> float:
    """One side's confidence on the shared (calibrated) scale; a failed output has none: 0."""
    confidence = calibrated(answer.get("confidence"), power)
    return 0.0 if confidence is None or is_failure(answer) else confidence


@dataclass(frozen=True)
class Rerank:
    """How guided weighs its candidates where its two sides disagree (module docstring, step 5); params.yaml
    ``infer.guided.rerank``. Chosen on the 5-fold CV's out-of-fold answers for the train and dev commands
    (docs/methods.md, "guided")."""
    readings: int = 8             # the grammar's distinct readings that are candidates
    grammar_weight: float = 1.0   # per unit of the grammar's log score
    fit_weight: float = 4.0       # per relation the map bears out (robocmd.grounding.map_fit); with a map only

    def __post_init__(self):
        if self.readings < 1 or self.grammar_weight < 0 or self.fit_weight < 0:
            raise ValueError(f"guided.rerank: readings must be >= 1 and the weights >= 0, got {self}")


class GuidedMethod:
    """grammar_nlu and the constrained decoder, with the grammar's parse as the draft; the surer answer wins,
    or with ``rerank``, where they differ, the best of the grammar's readings and the LLM's answer."""

    def __init__(self, nlu, decoder, grammar_power: float = 1.0, llm_power: float = 1.0, rerank: Rerank | None = None):
        if grammar_power <= 0 or llm_power <= 0:
            raise ValueError(f"guided: confidence powers must be > 0, got {grammar_power}, {llm_power}")
        self.nlu, self.decoder = nlu, decoder
        self.grammar_power, self.llm_power = grammar_power, llm_power
        self.rerank = rerank

    def predict_many(self, sentences: list[str], maps: list | None = None) -> list[dict]:
        """``maps``: one semantic map (or None) per sentence, for the grammar's side, where the map chooses
        between readings (robocmd.grounding.map_fit); the decoder reads the words alone, as it was trained."""
        maps = maps or [None] * len(sentences)
        parses = self.nlu.predict_many(sentences, maps)
        drafts = [p["output"] for p in parses] if self.decoder.options.draft_hint else None
        replies = self.decoder.predict_many(sentences, drafts=drafts)
        reranked = self._reranked(sentences, maps, parses, replies) if self.rerank else {}
        return [self._select(p, r, m, reranked.get(i)) for i, (p, r, m) in enumerate(zip(parses, replies, maps))]

    def _reranked(self, sentences, maps, parses, replies) -> dict[int, dict]:
        """Per disagreeing command (index), the best candidate: {"command", "by", "scores"} (``Rerank``).
        Every candidate of every such command is scored in one batched call of the LLM."""
        rows = {}
        for i, (sentence, parse, reply) in enumerate(zip(sentences, parses, replies)):
            if not _both_act(parse, reply) or parse["command"] == reply["command"]:
                continue
            readings = self.nlu.nbest(sentence, maps[i], self.rerank.readings)
            if not readings:
                continue
            cands = {canonical_text(c): (c, s) for c, s in readings}
            cands.setdefault(canonical_text(reply["command"]), (reply["command"], None))
            rows[i] = cands
        texts = [(i, t) for i, cands in rows.items() for t in cands]
        logps = dict(zip(texts, self.decoder.score([sentences[i] for i, _ in texts], [t for _, t in texts])))
        out = {}
        for i, cands in rows.items():
            known = [s for _, s in cands.values() if s is not None]
            top, last = max(known), min(known)
            fit = MapFit(maps[i]) if maps[i] is not None and self.rerank.fit_weight else None
            scores = {t: logps[(i, t)] + self.rerank.grammar_weight * ((last if s is None else s) - top)
                      + (self.rerank.fit_weight * fit(c) if fit else 0.0) for t, (c, s) in cands.items()}
            best = max(scores, key=scores.get)  # the first on a tie: the grammar's order, then the LLM's answer
            by = "constrained" if best == canonical_text(replies[i]["command"]) else "grammar_nlu"
            out[i] = {"command": cands[best][0], "by": by, "scores": {t: round(v, 4) for t, v in scores.items()}}
        return out

    def _select(self, parse: dict, reply: dict, semantic_map=None, reranked: dict | None = None) -> dict:
        confidences = {"grammar_nlu": side_confidence(parse, self.grammar_power),
                       "constrained": side_confidence(reply, self.llm_power)}
        agree = not is_failure(parse) and parse["command"] == reply["command"]
        if reranked is not None:
            return self._reranked_result(parse, reply, reranked, confidences)
        chose = "grammar_nlu" if confidences["grammar_nlu"] > confidences["constrained"] else "constrained"
        fits = None
        if semantic_map is not None and not agree and _both_act(parse, reply):
            # chosen on dev with maps (docs/grounding.md): 47 of 59 against 46 for confidence alone
            fit = MapFit(semantic_map)
            fits = {"grammar_nlu": fit(parse["command"]), "constrained": fit(reply["command"])}
            if fits["grammar_nlu"] != fits["constrained"]:
                chose = max(fits, key=fits.get)
        winner = parse if chose == "grammar_nlu" else reply
        # each side's trace is kept under its method's name: a grammar no-parse is not a failure of guided
        attempts = [attempt("grammar_nlu", parse["output"],
                            "; ".join(a["error"] for a in parse["attempts"] if a.get("error")) or None,
                            confidence=confidences["grammar_nlu"]),
                    *reply["attempts"],
                    attempt("select", canonical_text(winner["command"]), None, chose=chose, agree=agree,
                            confidences=confidences, **({"map_fit": fits} if fits else {}))]
        if is_failure(winner):  # both failed: the decoder's fallback stands
            attempts.append(attempt("fallback", None, "neither method gave a valid command"))
        # the answer's confidence: when the two sides agree, their mean; when they differ, half the winner's. On the
        # 5-fold CV the winner of a disagreement is right half the time (106 of 210, against 411 of 446 agreements),
        # and this rule took the pooled cross-fitted ECE from 0.075 to 0.022
        # (scripts/analysis/guided_calibration_designs.py)
        confidence = (confidences["grammar_nlu"] + confidences["constrained"]) / 2 if agree else confidences[chose] / 2
        return result(winner["output"], winner["command"], attempts, confidence)

    def _reranked_result(self, parse: dict, reply: dict, reranked: dict, confidences: dict) -> dict:
        """The reranked candidate as guided's answer; its confidence is half its side's, as for any disagreement
        (a reading below the grammar's best: half the lower of the two sides')."""
        command, by = reranked["command"], reranked["by"]
        output = canonical_text(command)
        if by == "constrained" or output == canonical_text(parse["command"]):
            confidence = confidences[by] / 2
        else:
            confidence = min(confidences.values()) / 2
        attempts = [attempt("grammar_nlu", parse["output"], None, confidence=confidences["grammar_nlu"]),
                    *reply["attempts"],
                    attempt("select", output, None, chose=by, agree=False, confidences=confidences,
                            rerank=reranked["scores"])]
        return result(output, command, attempts, confidence)


def _both_act(parse: dict, reply: dict) -> bool:
    """Both sides gave a valid command with frames: only then do readings compete (an abstention or a
    non-command stays the confidences' call, so reranking never makes guided act on what it would refuse)."""
    return not is_failure(parse) and not is_failure(reply) and bool(parse["command"]["frames"]) \
        and bool(reply["command"]["frames"])


def load_guided(lexicon: str = "data/lexicon.json", grammar: dict | None = None, grammar_power: float = 1.0,
                llm_power: float = 1.0, rerank: dict | bool | None = True, **options) -> GuidedMethod:
    """The parser registry's entry point (params.yaml ``infer.guided``): ``lexicon`` and ``grammar`` (NLUParams
    fields) for grammar_nlu, ``grammar_power``/``llm_power`` the two methods' dev-fitted confidence powers,
    ``rerank`` the ``Rerank`` fields (True: its defaults; None or False: the confidences and the map decide
    alone), and the rest robocmd.llm.methods.LLMOptions for the constrained decoder (adapter, batch_size, ...)."""
    from robocmd.llm.constrained import load_constrained
    from robocmd.nlu.grammar_nlu import load_grammar_nlu

    if not options.get("adapter"):  # without it the decoder would be the bare base model, far less exact
        raise ValueError("guided needs the constrained decoder's LoRA adapter: pass adapter=DIR (the pipeline's: "
                         "models/adapters/smollm2-lora), or use CommandParser.from_params('guided', 'params.yaml')")

    if rerank is True:
        rerank = {}
    return GuidedMethod(load_grammar_nlu(lexicon, **(grammar or {})), load_constrained(**options),
                        grammar_power, llm_power, None if rerank is None or rerank is False else Rerank(**rerank))
