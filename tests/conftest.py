"""Shared test helpers: HuRIC-format files written by the tests themselves (never copied from HuRIC)."""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SHARED_HURIC = ROOT.parent / "shared" / "huric" / "en"


@pytest.fixture(scope="session", autouse=True)
def merged_model_cache(tmp_path_factory):
    """Merged adapters go to a folder of this run (subprocesses inherit it), not the user's cache."""
    os.environ["ROBOCMD_CACHE"] = str(tmp_path_factory.mktemp("robocmd_cache"))
    return Path(os.environ["ROBOCMD_CACHE"])


def venv_env(**extra: str) -> dict:
    """The environment for `dvc` subprocesses: the stages' `python` must be this interpreter,
    also when the tests run as `.venv/bin/python -m pytest` without an activated venv."""
    path = os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", "")
    return {**os.environ, "PATH": path, **extra}


def hrc(example_id: str, sentence: str, frames: list[tuple[str, list[int], list[tuple[str, list[int], int]]]],
        extra: str = "") -> str:
    """A .hrc document: frames as (name, lexical-unit token ids, [(element type, token ids, head id)]);
    ``extra``: XML after <commands>, such as ``semantic_map_xml(...)``."""
    tokens = "\n".join(f'        <token id="{i}" lemma="{w}" pos="NN" surface="{w}"/>'
                       for i, w in enumerate(sentence.split(), start=1))
    frame_xml = []
    for name, lu, elements in frames:
        lu_xml = "".join(f'<token id="{i}"/>' for i in lu)
        el_xml = "".join(f'<frameElement type="{t}" semanticHead="{h}">' + "".join(f'<token id="{i}"/>' for i in ids)
                         + "</frameElement>" for t, ids, h in elements)
        frame_xml.append(f'<frame name="{name}"><lexicalUnit>{lu_xml}</lexicalUnit>'
                         f"<frameElements>{el_xml}</frameElements></frame>")
    return (f'<?xml version="1.0" encoding="UTF-8"?>\n<huricExample id="{example_id}">\n  <commands>\n    <command>\n'
            f"      <sentence>{sentence}</sentence>\n      <tokens>\n{tokens}\n      </tokens>\n"
            f"      <semantics><frames>{''.join(frame_xml)}</frames></semantics>\n"
            f"    </command>\n  </commands>\n{extra}</huricExample>\n")


def entity_xml(atom: str | None, kind: str, refs: list[str], xyz=(0.0, 0.0, 0.0),
               contain: str = "false", support: str = "false") -> str:
    """One <entity> of a <semanticMap>, HuRIC's layout; atom None leaves the attribute out."""
    atom_attr = "" if atom is None else f' atom="{atom}"'
    values = "".join(f"<value>{r}</value>" for r in refs)
    x, y, z = xyz
    return (f'<entity{atom_attr} type="{kind}"><attributes>'
            f'<attribute name="contain_ability"><value>{contain}</value></attribute>'
            f'<attribute name="support_ability"><value>{support}</value></attribute>'
            f'<attribute name="lexical_references">{values}</attribute></attributes>'
            f'<coordinate angle="0.0" x="{x}" y="{y}" z="{z}"/></entity>')


def semantic_map_xml(entities: list[str], groundings: list[tuple[int, str]]) -> str:
    """A <semanticMap> of ``entity_xml`` strings and <lexicalGroundings> as (token id, atom)."""
    links = "".join(f'<lexicalGrounding atom="{a}" tokenId="{t}"/>' for t, a in groundings)
    return (f"  <semanticMap><entities>{''.join(entities)}</entities></semanticMap>\n"
            f"  <lexicalGroundings>{links}</lexicalGroundings>\n")


# A small corpus in two subsets: single frames, a two-frame command listed out of sentence order,
# a repeated element, and an element whose head lies outside its span.
FIXTURE_FILES = {
    "A/1.hrc": hrc("1", "bring the book to the kitchen",
                   [("Bringing", [1], [("Goal", [4, 5, 6], 6), ("Theme", [2, 3], 3)])]),
    "A/2.hrc": hrc("2", "take the mug and go to the bedroom",
                   [("Motion", [5], [("Goal", [6, 7, 8], 8)]), ("Taking", [1], [("Theme", [2, 3], 3)])]),
    "B/3.hrc": hrc("3", "go to the kitchen and then in the bathroom",
                   [("Motion", [1], [("Goal", [2, 3, 4], 4), ("Goal", [7, 8, 9], 9)])]),
    "B/4.hrc": hrc("4", "find the remote", [("Locating", [1], [("Sought_entity", [2, 3], 3)])]),
    "B/5.hrc": hrc("5", "turn on the tv", [("Change_operational_state", [1],
                                             [("Operational_state", [2], 2), ("Device", [3, 4], 4)])]),
}


# A GPSR folder (robocmd/evaluation/gpsr.py) in the dataset's format, written for the tests: a knowledge base and a
# split of four scored commands (bring, follow then go, say with count, put) and one UNKNOWN form.
GPSR_OBJECTS = """<?xml version="1.0" encoding="utf-8"?>
<categories>
    <category name="drinks" defaultLocation="fridge" room="kitchen">
        <object name="juice"/>
        <object name="soda water"/>
    </category>
    <category name="tableware" defaultLocation="sideboard" room="dining room">
        <object name="cup"/>
    </category>
    <category name="tools" defaultLocation="workbench" room="garage">
        <object name="hammer"/>
    </category>
</categories>
"""
GPSR_NAMES = """<?xml version="1.0" encoding="utf-8"?>
<names>
    <name>Ada</name>
    <name>Bo</name>
    <name gender="Male">Ada</name>
</names>
"""
GPSR_LOCATIONS = """<?xml version="1.0" encoding="utf-8"?>
<rooms>
    <room name="kitchen">
        <location name="fridge" isPlacement="true"/>
        <location name="table" isBeacon="true" isPlacement="true"/>
    </room>
    <room name="dining room">
        <location name="side table" isPlacement="true"/>
        <location name="table" isBeacon="true"/>
    </room>
</rooms>
"""
GPSR_SPLIT = """\
fetch me the juice
( bring ( lambda $1 e ( is_a $1 " <object> " ) ) )
walk behind Ada and then go to the kitchen
( sequence ( follow ( lambda $1 e ( person $1 ) ( name $1 " <name> " ) ) ) ( go " <room> " ) )
do the thing
UNKNOWN
tell me how many cups there are
( say ( count ( lambda $1 e ( is_a $1 " <object> " ) ) ) )
put the cup on the side table
( put ( lambda $1 e ( is_a $1 " <object> " ) ) " <location> " )
"""


def write_gpsr(folder: Path, split: str | None = None) -> Path:
    """The GPSR fixture in ``folder`` (``split``: another para_train.txt); returns the folder."""
    folder.mkdir(parents=True, exist_ok=True)
    for name, text in (("objects.xml", GPSR_OBJECTS), ("names.xml", GPSR_NAMES), ("locations.xml", GPSR_LOCATIONS),
                       ("para_train.txt", GPSR_SPLIT if split is None else split)):
        (folder / name).write_text(text, encoding="utf-8")
    return folder


def write_corpus(folder: Path, files: dict[str, str] = FIXTURE_FILES) -> Path:
    for name, text in files.items():
        path = folder / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return folder


@pytest.fixture(scope="module")
def nlu_parser(tmp_path_factory):
    """grammar_nlu on a lexicon of tests/test_nlu.py's hand-written training commands (tests/test_parser.py,
    tests/test_unable.py)."""
    from test_nlu import TRAIN

    from robocmd.nlu.lexicon import build_lexicon, save_lexicon
    from robocmd.parser import CommandParser
    path = tmp_path_factory.mktemp("lexicon") / "lexicon.json"
    save_lexicon(build_lexicon(TRAIN), path)
    return CommandParser("grammar_nlu", lexicon=str(path))


@pytest.fixture
def corpus_dir(tmp_path: Path) -> Path:
    return write_corpus(tmp_path / "huric")


# ---------------------------------------------------------------- a tiny LLM made for tests

TINY_TEXTS = ["bring the book to the kitchen", "go to the kitchen",
              '{"frames":[{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen"}}]}']


def _tiny_tokenizer(out: Path):
    """The embedded base model's tokenizer when models/base is built (stages/base_model.py), else a small
    byte-level BPE trained here on a few commands (enough for shapes and control flow, not for HuRIC's words)."""
    from transformers import AutoTokenizer, PreTrainedTokenizerFast

    base = ROOT / "models/base"
    if (base / "tokenizer.json").is_file():
        for name in ("tokenizer.json", "tokenizer_config.json", "chat_template.jinja", "special_tokens_map.json"):
            if (base / name).is_file():
                shutil.copy(base / name, out / name)
        return AutoTokenizer.from_pretrained(out)
    from tokenizers import Tokenizer, decoders, models, pre_tokenizers, trainers

    tok = Tokenizer(models.BPE())
    tok.pre_tokenizer = pre_tokenizers.ByteLevel(add_prefix_space=False)
    tok.decoder = decoders.ByteLevel()
    specials = ["<|endoftext|>", "<|im_start|>", "<|im_end|>"]
    tok.train_from_iterator(TINY_TEXTS, trainers.BpeTrainer(vocab_size=400, special_tokens=specials,
                                                            initial_alphabet=pre_tokenizers.ByteLevel.alphabet()))
    fast = PreTrainedTokenizerFast(tokenizer_object=tok, bos_token="<|im_start|>", eos_token="<|im_end|>",
                                   pad_token="<|im_end|>", unk_token="<|endoftext|>")
    fast.chat_template = ("{% for m in messages %}{{'<|im_start|>' + m['role'] + '\n' + m['content'] + '<|im_end|>\n'}}"
                          "{% endfor %}{% if add_generation_prompt %}{{'<|im_start|>assistant\n'}}{% endif %}")
    fast.save_pretrained(out)
    return fast


@pytest.fixture(scope="session")
def tiny_llm(tmp_path_factory):
    """A 2-layer random Llama (hidden 64) and an untrained LoRA adapter (random B, so it changes the
    replies), saved like models/base and models/adapters/<name>: (base directory, adapter directory)."""
    import torch
    from peft import LoraConfig, get_peft_model
    from transformers import LlamaConfig, LlamaForCausalLM

    root = tmp_path_factory.mktemp("tiny_llm")
    base, adapter = root / "base", root / "adapter"
    base.mkdir()
    tokenizer = _tiny_tokenizer(base)
    torch.manual_seed(0)
    config = LlamaConfig(vocab_size=len(tokenizer), hidden_size=64, intermediate_size=128, num_hidden_layers=2,
                         num_attention_heads=4, num_key_value_heads=2, max_position_embeddings=512,
                         eos_token_id=tokenizer.eos_token_id, pad_token_id=tokenizer.pad_token_id,
                         bos_token_id=tokenizer.bos_token_id, tie_word_embeddings=True)
    model = LlamaForCausalLM(config)
    model.save_pretrained(base)
    lora = get_peft_model(model, LoraConfig(r=2, lora_alpha=4, target_modules=["q_proj", "v_proj"], init_lora_weights=False))
    lora.save_pretrained(adapter)
    return base, adapter


GO = {"frames": [{"frame": "Motion", "elements": {"Goal": "to the kitchen"}}]}


class Echo:
    """A method that answers GO to every sentence it is given; records the sentences of each call."""

    def __init__(self):
        self.calls: list[list[str]] = []

    @property
    def seen(self) -> list[str]:
        return [sentence for call in self.calls for sentence in call]

    def predict_many(self, sentences):
        from robocmd.language.command import canonical_text

        self.calls.append(list(sentences))
        return [{"output": canonical_text(GO), "command": GO, "attempts": [], "confidence": 1.0} for _ in sentences]


@pytest.fixture
def echo(monkeypatch, tmp_path):
    """CommandParser's method replaced by Echo, in a folder without params.yaml (library defaults)."""
    import robocmd.parser as parser_module

    method = Echo()
    monkeypatch.setattr(parser_module, "load_method", lambda name, **options: method)
    monkeypatch.chdir(tmp_path)
    return method
