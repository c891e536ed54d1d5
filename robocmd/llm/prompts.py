"""The one two-role chat prompt, shared word for word by training and inference.

Training (``robocmd.llm.training``) builds its prompt-completion pairs from ``chat_messages``
and ``target_text``; every inference method calls ``chat_messages`` for the same prompt, so
the adapter sees at test time exactly the text it was trained on.

``feedback_messages`` is the hybrid method's re-prompt: the same two turns, the rejected
reply as the assistant turn, then a user turn with the validator's error and the action list.

The system prompt is short on purpose: every prompt token is paid for in each training
step and each generation, and the fine-tuned model learns the frames from the data.

Example:
    >>> chat_messages("go to the kitchen")[1]
    {'role': 'user', 'content': 'go to the kitchen'}
    >>> target_text({"frames": [{"frame": "Motion", "elements": {"Goal": "to the kitchen"}}]})
    '{"frames":[{"frame":"Motion","elements":{"Goal":"to the kitchen"}}]}'
"""

from __future__ import annotations

from robocmd.language.command import ActionList, canonical_text, load_action_list

SYSTEM_PROMPT = "You are a home robot. Answer with the command's frames as compact JSON."


def chat_messages(sentence: str, note: str | None = None) -> list[dict]:
    """The system and user turns for one command (no assistant turn); ``note``, a line after the command: the
    map in the prompt (robocmd.grounding.map_note), for an adapter trained with it (``train.map_prompt``).

    Example:
        >>> chat_messages("go to the kitchen", "Map: kitchen")[1]["content"]
        'go to the kitchen\\nMap: kitchen'
    """
    text = " ".join(sentence.split())
    return [
        {"role": "system", "content": SYSTEM_PROMPT},
        {"role": "user", "content": text if note is None else f"{text}\n{' '.join(note.split())}"},
    ]


def target_text(command: dict) -> str:
    """The exact text the LLM is trained to answer with: the command's canonical text."""
    return canonical_text(command)


MAX_PREVIOUS_REPLY_CHARS = 600  # a runaway reply is cut: the LLM needs its start and the error, not all of it


def feedback_messages(sentence: str, reply: str, error: str, actions: ActionList | None = None,
                      note: str | None = None) -> list[dict]:
    """The re-prompt after an invalid reply: the first two turns, the reply, and what was wrong with it.

    Example:
        >>> msgs = feedback_messages("go to the kitchen", '{"frames":[', "the text ends too early")
        >>> [m["role"] for m in msgs]
        ['system', 'user', 'assistant', 'user']
    """
    actions = actions or load_action_list()
    allowed = ", ".join(f"{frame}({', '.join(elements)})" for frame, elements in actions.element_rules.items())
    reply = " ".join(str(reply).split())[:MAX_PREVIOUS_REPLY_CHARS] or "(nothing)"
    return chat_messages(sentence, note) + [
        {"role": "assistant", "content": reply},
        {"role": "user", "content": f"That is not a valid command: {error}. Allowed frames(elements): "
                                    f"{allowed}. Answer again with the JSON only."},
    ]
