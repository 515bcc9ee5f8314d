"""What runs on a worker: import the item's task function and call it.

Both backends call :func:`execute`, in a process of the local pool or as a Ray task,
so an item behaves the same wherever it runs. A task function takes the item's
parameters and a folder it may write into, and returns a JSON-able dict. An exception
in the task is caught here and becomes a failed outcome (the same on every backend);
only a dying worker process is a backend matter (it is retried).
"""

from __future__ import annotations

import importlib
import os
import shutil
import socket
import tempfile
import time
import traceback
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

JsonDict = dict[str, Any]


@dataclass(frozen=True)
class ItemContext:
    """What a task function gets besides its parameters.

    ``folder``: where the item may write files (kept or removed, see :func:`execute`);
    ``files``: the folder of the user's own files the sweep ships (the job's working
    directory on Ray, the folder itself locally).
    """

    folder: Path
    files: Path


Task = Callable[[Mapping[str, Any], ItemContext], JsonDict]

CRASH_ONCE_ENV = "AGR_SWEEP_CRASH_ONCE"
"""Test hook: ``KEY@MARKER`` makes the worker that starts item ``KEY`` die (exit 70)
unless the file ``MARKER`` exists, which it creates first: the item's first attempt
crashes its worker, the retry runs normally. Used by the tests of the retry path."""


def resolve_task(task: str) -> Task:
    """The function a ``"module:function"`` reference names."""
    module_name, _, attr = task.partition(":")
    function: Task = getattr(importlib.import_module(module_name), attr)
    return function


def _crash_once(key: str) -> None:
    spec = os.environ.get(CRASH_ONCE_ENV)
    if not spec:
        return
    target, _, marker = spec.partition("@")
    if target != key or not marker:
        return
    try:
        fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return
    os.close(fd)
    os._exit(70)


def _safe(key: str) -> str:
    return "".join(c if c.isalnum() or c in "-_.=" else "_" for c in key)


def execute(
    task: str,
    params: Mapping[str, Any],
    key: str,
    keep_dir: str | None,
    files: str | None = None,
) -> JsonDict:
    """Run one item; never raises for a failure of the task itself.

    ``keep_dir``: a folder on this machine where the item's files are kept (in a
    subfolder named after the key); without it they go to a temporary folder that
    is removed afterwards (a remote worker's files would not be visible anyway).
    ``files``: the folder of the user's files; ``None``: the working directory (Ray
    unpacks the job's ``working_dir`` there).
    """
    _crash_once(key)
    started = time.perf_counter()
    where = {"host": socket.gethostname(), "pid": os.getpid(), "cwd": os.getcwd()}
    if keep_dir is not None:
        folder = Path(keep_dir) / _safe(key)
        folder.mkdir(parents=True, exist_ok=True)
        scratch = None
    else:
        scratch = tempfile.mkdtemp(prefix="agr-item-")
        folder = Path(scratch)
    try:
        context = ItemContext(folder, Path(files) if files else Path.cwd())
        result = resolve_task(task)(params, context)
        return {
            "ok": True,
            "result": result,
            "error": None,
            "seconds": time.perf_counter() - started,
            "worker": where,
        }
    except Exception as exc:  # the item failed: report it, the sweep goes on
        last = traceback.extract_tb(exc.__traceback__)[-1:]
        at = f" (at {last[0].filename}:{last[0].lineno})" if last else ""
        return {
            "ok": False,
            "result": None,
            "error": f"{type(exc).__name__}: {exc}{at}",
            "seconds": time.perf_counter() - started,
            "worker": where,
        }
    finally:
        if scratch is not None:
            shutil.rmtree(scratch, ignore_errors=True)
