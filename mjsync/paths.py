"""Where the packaged MJCF models and scenario files live.

`models/` and `scenarios/` sit at the repository's top level. A wheel carries them as
`mjsync/_data/{models,scenarios}` (hatch force-include, see pyproject.toml); an editable install or
a source checkout finds them one level above the package. Either way `mjsync run` works from any
directory.
"""

from __future__ import annotations

from pathlib import Path

_PKG = Path(__file__).resolve().parent


def _data_dir(name: str) -> Path:
    for candidate in (_PKG / "_data" / name, _PKG.parent / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(f"mjsync data folder '{name}' not found beside {_PKG}")


def models_dir() -> Path:
    return _data_dir("models")


def scenarios_dir() -> Path:
    return _data_dir("scenarios")


def model_path(filename: str) -> Path:
    """A plant's MJCF file: in models/, or where an absolute path (a user's plant) says."""
    p = Path(filename)
    return p if p.is_absolute() else models_dir() / filename


def resolve_scenario(arg: str | Path) -> Path:
    """A scenario given as a path, or as the name of a packaged scenario (`ch2_sync_rise`)."""
    p = Path(arg)
    if p.exists():
        return p
    stem = p.name[:-5] if p.name.endswith(".yaml") else p.name
    packaged = scenarios_dir() / f"{stem}.yaml"
    if packaged.exists():
        return packaged
    return p  # let the loader report the missing file with its name


def extended(file: Path, ref: str) -> Path:
    """The scenario `extends: ref` in `file` names: a path relative to `file`, or else, for a
    bare name, the packaged scenario of that name (`extends: ch2_sync_rise`), so that a file
    outside this repository can refine a packaged experiment."""
    p = file.parent / ref
    if p.is_file() or "/" in ref or "\\" in ref:
        return p
    stem = ref[:-5] if ref.endswith(".yaml") else ref
    packaged = scenarios_dir() / f"{stem}.yaml"
    return packaged if packaged.is_file() else p


def resolve_sweep(arg: str | Path) -> Path:
    """A sweep file given as a path, or as the name of a packaged sweep (`ch2_rise`: the file
    scenarios/sweeps/ch2_rise.yaml of the checkout or the installed package)."""
    p = Path(arg)
    if p.exists():
        return p
    stem = p.name[:-5] if p.name.endswith(".yaml") else p.name
    packaged = scenarios_dir() / "sweeps" / f"{stem}.yaml"
    if len(p.parts) == 1 and packaged.exists():
        return packaged
    return p  # let the loader report the missing file with its name
