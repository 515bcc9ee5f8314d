"""Where a configuration file may point: the confined search path of references.

A tree's ``include:``, a scenario's ``world:`` and ``tree:`` name other files. They
resolve only inside a search path, so a file cannot make the loader read whatever the
process can read (``/proc/self/environ``, another user's files, a 1 GB log):

- the folder of the file that names them (and its subfolders);
- the project's (or installed package's) ``worlds/`` and ``trees/``;
- folders the user declares: ``--path DIR`` on the command line
  (:func:`declare_folders`) or a scenario's ``paths:`` list.

A reference is looked up relative to the naming file's folder first, then in the
folders of its kind (``worlds/`` for worlds, ``trees/`` for trees), then in the
declared folders; symbolic links are followed and the target must still lie inside
the search path. The shipped ``world: ../workshop.yaml`` of ``worlds/scenarios/`` is
inside ``worlds/`` and stays valid. Refusals are :class:`Refusal` values that the
caller turns into a located :class:`~agr.worlds.yamlio.ConfigError`.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

MAX_REFERENCE = 1024
"""Longest reference accepted (characters); one path component may have 255."""

_declared: list[Path] = []


def worlds_root() -> Path:
    """The shipped ``worlds/`` folder (source tree or installed package)."""
    return Path(__file__).resolve().parent


def trees_root() -> Path:
    """The shipped ``trees/`` folder (source tree or installed package)."""
    return Path(__file__).resolve().parents[1] / "trees"


def declare_folders(folders: Iterable[str | Path]) -> None:
    """Add folders the user allows (``--path``) to every search path of this process."""
    for folder in folders:
        path = Path(folder).expanduser().resolve()
        if path not in _declared:
            _declared.append(path)


def declared_folders() -> list[Path]:
    """The folders added with :func:`declare_folders`."""
    return list(_declared)


@dataclass(frozen=True)
class Refusal:
    """Why a reference did not resolve: a message and a hint for the user."""

    message: str
    hint: str


def _inside(path: Path, roots: Sequence[Path]) -> bool:
    return any(path == root or path.is_relative_to(root) for root in roots)


def _is_file(path: Path) -> bool:
    try:
        return path.is_file()
    except (OSError, ValueError):  # a name too long, a NUL byte, a loop of links
        return False


def _exists(path: Path) -> bool:
    try:
        return path.exists()
    except (OSError, ValueError):
        return False


def resolve_reference(
    ref: str,
    naming_file: str | Path,
    kind_folders: Sequence[Path] = (),
    extra_folders: Sequence[Path] = (),
    suffix: str = ".yaml",
) -> Path | Refusal:
    """The file ``ref`` names from ``naming_file``, or why it may not be read.

    ``kind_folders`` are searched after the naming file's folder (``trees/`` for an
    include); ``extra_folders`` are allowed folders of this file (a scenario's
    ``paths:``), added to those of :func:`declare_folders`. ``ref`` may omit
    ``suffix``.
    """
    if not ref or len(ref) > MAX_REFERENCE or any(len(p) > 255 for p in ref.split("/")):
        return Refusal(
            f"the reference is {len(ref)} characters long" if ref else "the reference is empty",
            f"name a file with at most {MAX_REFERENCE} characters (255 per folder name)",
        )
    if "\0" in ref:
        return Refusal("the reference contains a NUL character", "name a file")
    home = Path(naming_file).resolve().parent
    shipped = [worlds_root(), trees_root()]
    declared = [*(p.resolve() for p in extra_folders), *_declared]
    roots = [home, *shipped, *declared]
    outside: Path | None = None
    odd: Path | None = None  # exists, but a folder, device, FIFO or socket
    for base in dict.fromkeys([home, *kind_folders, *declared]):
        for name in (ref, ref + suffix) if suffix and not ref.endswith(suffix) else (ref,):
            try:
                candidate = (base / name).resolve()
            except (OSError, RuntimeError, ValueError):
                continue
            if not _is_file(candidate):
                if odd is None and _exists(candidate):
                    odd = candidate
                continue
            if _inside(candidate, roots):
                return candidate
            outside = outside or candidate
    if odd is not None and outside is None:
        return Refusal(
            f"'{ref}' is not a regular file ({odd})", "name a YAML file, not a folder or device"
        )
    allowed = "the folder of this file, the shipped worlds/ and trees/"
    if outside is not None:
        return Refusal(
            f"'{ref}' is outside the search path ({outside})",
            f"files may come from {allowed}, or a folder you allow with --path DIR"
            " (or a scenario's 'paths:' list)",
        )
    return Refusal(
        f"'{ref}' not found",
        f"looked in {home}" + "".join(f", {f}" for f in dict.fromkeys([*kind_folders, *declared])),
    )
