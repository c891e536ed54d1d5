"""The ``guided`` method: the grammar's parse goes into the LLM's prompt, and the LLM decodes under the grammar.

Stacking, in two steps per command:
1. ``grammar_nlu`` parses the command; its answer (frames, or ``{"frames":[]}`` when it
   abstains or finds nothing) is the *hint*;
2. the guided adapter reads the command and the hint, and answers under the per-command
   constraint of ``robocmd.constrained`` (every value a span of the command, every frame and
   element in the action list), so the answer is valid by construction.

The adapter learns when to copy the hint and when to overrule it, because it is trained on
*cross-fitted* hints (``robocmd.hints.cross_fitted_hints``): the hint of a training command comes from a
lexicon counted without that command, so its errors are the errors the grammar makes on
commands it has not seen, as at inference. The confidence is the constrained decoder's.

The hint is also the decoder's draft (``draft_hint``): where the adapter copies it, which is most
of the time, its tokens are checked in one forward pass instead of one pass each (speculative
decoding; the output is the greedy output token for token, scripts/check_fast_forward.py --guided).
The prompt is ``robocmd.prompts.guided_messages``.
"""

from __future__ import annotations

import json
from pathlib import Path

from robocmd.hints import HINT_FILES
from robocmd.prompts import guided_messages


class GuidedMethod:
    """grammar_nlu's parse as the hint, then the guided adapter under the grammar constraint."""

    def __init__(self, nlu, decoder):
        self.nlu, self.decoder = nlu, decoder

    def predict_many(self, sentences: list[str]) -> list[dict]:
        parses = self.nlu.predict_many(sentences)
        drafts = [p["output"] for p in parses] if self.decoder.options.draft_hint else None
        results = self.decoder.predict_many(
            sentences, prompts=[guided_messages(s, p["command"]) for s, p in zip(sentences, parses)], drafts=drafts)
        for parse, result in zip(parses, results):
            error = "; ".join(a["error"] for a in parse["attempts"] if a.get("error")) or None
            result["attempts"].insert(0, {"kind": "hint", "output": parse["output"], "error": error,
                                          "confidence": parse["confidence"]})
        return results


def load_guided(**options) -> GuidedMethod:
    """The parser registry's entry point: robocmd.llm.LLMOptions (params.yaml ``infer.guided``), whose
    ``adapter`` is a guided adapter (stage train_guided): its folder holds the hint grammar too."""
    from robocmd.constrained import load_constrained
    from robocmd.nlu import load_grammar_nlu

    adapter = Path(options.get("adapter") or "")
    missing = [name for name in HINT_FILES if not (adapter / name).is_file()]
    if missing:
        raise FileNotFoundError(f"guided: {adapter} is not a guided adapter (no {', '.join(missing)}); "
                                "train one with `dvc repro train_guided` and pass adapter=models/adapters/smollm2-guided")
    grammar = json.loads((adapter / HINT_FILES[1]).read_text())["grammar"]
    return GuidedMethod(load_grammar_nlu(adapter / HINT_FILES[0], **grammar), load_constrained(**options))
