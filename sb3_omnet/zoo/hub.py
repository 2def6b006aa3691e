"""
``sb3-omnet push-to-hub`` and ``sb3-omnet load-from-hub``: rl_zoo3's Hugging Face Hub commands, run with this
package's algorithms registered. The one change: the model card rl_zoo3 writes tells its readers to use rl_zoo3's own
scripts, which do not know these algorithms; the card is rewritten to name ``sb3-omnet``'s commands just before the
upload.
"""

import contextlib
import importlib
import runpy
from collections.abc import Iterator
from pathlib import Path
from typing import Any

MODEL_CARD = "README.md"
#: rl_zoo3's commands in its model card -> ours
COMMANDS = {
    "python -m rl_zoo3.load_from_hub": "sb3-omnet load-from-hub",
    "python -m rl_zoo3.push_to_hub": "sb3-omnet push-to-hub",
    "python -m rl_zoo3.enjoy": "sb3-omnet enjoy",
    "python -m rl_zoo3.train": "sb3-omnet train",
}
NOTE = (
    "Trained with [sb3-omnet](https://pypi.org/project/sb3-omnet/) (`pip install sb3-omnet`), whose algorithms rl_zoo3 "
    "alone does not know: use the `sb3-omnet` commands below in place of rl_zoo3's scripts.\n"
)


def rewrite_model_card(folder: str | Path) -> None:
    """
    Make rl_zoo3's model card in ``folder`` name ``sb3-omnet``'s commands, with a note on the package (idempotent).

    :param folder: the local copy of the Hub repository (holding ``README.md``)
    """
    path = Path(folder) / MODEL_CARD
    if not path.is_file():
        return
    text = path.read_text()
    for zoo, ours in COMMANDS.items():
        text = text.replace(zoo, ours)
    if NOTE not in text:
        title = text.find("\n# ")  # after the metadata header, before the card's first heading
        end = text.find("\n", title + 1) + 1 if title >= 0 else 0
        text = text[:end] + "\n" + NOTE + text[end:]
    path.write_text(text)


@contextlib.contextmanager
def _model_card_rewritten_before_upload() -> Iterator[None]:
    from huggingface_hub import HfApi

    upload_folder = HfApi.upload_folder

    def upload(self: HfApi, *args: Any, folder_path: str | Path, **kwargs: Any) -> Any:
        rewrite_model_card(folder_path)
        return upload_folder(self, *args, folder_path=folder_path, **kwargs)

    HfApi.upload_folder = upload  # type: ignore[method-assign]
    try:
        yield
    finally:
        HfApi.upload_folder = upload_folder  # type: ignore[method-assign]


def _provide_generate_metadata() -> None:
    """
    rl_zoo3 2.9's ``push_to_hub`` imports ``generate_metadata`` from ``huggingface_sb3.push_to_hub``, which rl_zoo3's
    own declared dependency (sb3-team-hf-integration 3.x) names ``_generate_metadata`` and makes return a
    ``ModelCardData``: without the name, rl_zoo3's command fails at import (a known upstream mismatch, reported in
    huggingface/huggingface_sb3 issue 54). Provide the name, returning the dict rl_zoo3's ``save_model_card`` writes;
    a release that has the name is left alone.
    """
    hf_push = importlib.import_module(
        "huggingface_sb3.push_to_hub"
    )  # the module (the package exports a function of that name)

    if hasattr(hf_push, "generate_metadata") or not hasattr(hf_push, "_generate_metadata"):
        return

    def generate_metadata(model_name: str, env_id: str, mean_reward: float, std_reward: float) -> dict[str, Any]:
        metadata = hf_push._generate_metadata(model_name, env_id, mean_reward, std_reward).to_dict()
        metadata["tags"] = [*metadata.get("tags", []), "sb3-omnet"]
        return metadata

    setattr(hf_push, "generate_metadata", generate_metadata)  # noqa: B010  (a module attribute mypy cannot see)


def push_to_hub() -> None:
    """rl_zoo3's ``push_to_hub`` script (arguments from ``sys.argv``), with the model card rewritten."""
    _provide_generate_metadata()
    with _model_card_rewritten_before_upload():
        runpy.run_module("rl_zoo3.push_to_hub", run_name="__main__")


def load_from_hub() -> None:
    """rl_zoo3's ``load_from_hub`` script (arguments from ``sys.argv``)."""
    runpy.run_module("rl_zoo3.load_from_hub", run_name="__main__")
