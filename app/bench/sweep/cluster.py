"""The Ray backend: the same work items as Ray tasks, locally or on a cluster.

Without an address it starts a Ray instance on this machine with ``jobs`` CPUs for
the command and shuts it down afterwards; with ``--address auto`` (a cluster this
machine belongs to, e.g. started with ``ray start --head``) or ``ray://host:port``
(Ray Client) it submits to that cluster.

Each item is one task running :func:`~.worker.execute` with one CPU. Ray retries a
task whose worker died (``max_retries``); an exception inside the task is already an
outcome (see :mod:`.worker`), so it is never retried. With a timeout, at most as many
tasks as the cluster has CPUs are in flight, so an item's wall-clock timeout counts
from close to its start (without one, two per CPU); an item past it is cancelled
with ``force=True`` (its worker is killed) and reported failed.

What a worker needs besides the item's parameters comes with the job, not from a
shared file system: the code, world files, assets, trees and the shipped weights are
package data of ``agr-assist`` on every node (or a wheel given in the runtime
environment, ``--runtime-env '{"pip": ["agr_assist-….whl"]}'``); a scenario file of the
user's own is uploaded with the job's ``working_dir`` (see :mod:`agr.app.bench._scenario_runs`);
and ``AGR_*`` environment variables of the driver are passed on.
"""

from __future__ import annotations

import contextlib
import os
import sys
import time
from collections.abc import Mapping, Sequence
from typing import Any

from .backend import Limits, OnNote, OnOutcome, outcome_from
from .items import WorkItem, failed

RAY_VERSION = "2.60.0"
INSTALL_HINT = f"pip install 'agr-assist[cluster]' (Ray {RAY_VERSION})"


class RayMissingError(RuntimeError):
    """Ray is not installed: the message says how to install it."""


def import_ray() -> Any:
    """The ``ray`` module, or :class:`RayMissingError` with the install command."""
    try:
        import ray
    except ImportError:
        raise RayMissingError(
            f"--backend ray needs Ray, which is not installed: {INSTALL_HINT}"
        ) from None
    return ray


def _env_vars() -> dict[str, str]:
    return {k: v for k, v in os.environ.items() if k.startswith("AGR_")}


class RayBackend:
    """``--backend ray [--address ADDR]``."""

    name = "ray"

    def __init__(
        self,
        limits: Limits,
        address: str | None = None,
        runtime_env: Mapping[str, Any] | None = None,
    ) -> None:
        self.limits = limits
        self.address = address
        self.runtime_env: dict[str, Any] = dict(runtime_env or {})
        self.ray = import_ray()
        self._cpus = 0
        self._startup = 0.0

    def describe(self) -> dict[str, Any]:
        return {
            "backend": self.name,
            "address": self.address or "local instance",
            "cpus": self._cpus,
            "slots": self._cpus,
            "startup_seconds": self._startup,
            "ray": self.ray.__version__,
        }

    def _init(self, working_dir: str | None) -> None:
        env = dict(self.runtime_env)
        env["env_vars"] = {**_env_vars(), **dict(env.get("env_vars") or {})}
        if working_dir is not None and "working_dir" not in env:
            env["working_dir"] = working_dir
        kwargs: dict[str, Any] = {
            "runtime_env": env,
            "include_dashboard": False,
            "log_to_driver": False,
            "configure_logging": False,
        }
        if self.address is None:
            kwargs["num_cpus"] = self.limits.jobs
        else:
            kwargs["address"] = self.address
        self.ray.init(**kwargs)
        self._cpus = max(1, int(self.ray.cluster_resources().get("CPU", 1)))

    def run(
        self,
        items: Sequence[WorkItem],
        keep_dir: str | None,
        on_outcome: OnOutcome,
        on_note: OnNote,
        working_dir: str | None = None,
    ) -> None:
        # Ray's driver threads print worker deaths on stdout; stdout is for --json.
        with contextlib.redirect_stdout(sys.stderr):
            self._run(items, keep_dir, on_outcome, on_note, working_dir)

    def _run(
        self,
        items: Sequence[WorkItem],
        keep_dir: str | None,
        on_outcome: OnOutcome,
        on_note: OnNote,
        working_dir: str | None,
    ) -> None:
        ray = self.ray
        from .worker import execute

        started_at = time.monotonic()
        self._init(working_dir)
        self._startup = time.monotonic() - started_at
        on_note(
            f"ray: {self._cpus} CPUs ({self.address or 'local instance'}), "
            f"started in {self._startup:.1f} s"
        )
        # A remote worker cannot write into this machine's folders.
        keep = keep_dir if self.address is None else None
        remote = ray.remote(execute).options(
            num_cpus=1, max_retries=self.limits.max_retries, retry_exceptions=False
        )
        pending = list(items)
        pending.reverse()  # pop() from the end takes them in order
        flight: dict[Any, tuple[WorkItem, float]] = {}
        timeout = self.limits.timeout
        # With a timeout, only as many tasks as CPUs are in flight, so that a task's
        # clock starts close to its start; without, a second one per CPU waits queued,
        # so that a worker never idles for a round trip to this driver.
        depth = self._cpus if timeout is not None else 2 * self._cpus
        try:
            while pending or flight:
                while pending and len(flight) < depth:
                    item = pending.pop()
                    ref = remote.remote(item.task, dict(item.params), item.key, keep)
                    flight[ref] = (item, time.monotonic())
                wait_for = 1.0
                if timeout is not None:
                    now = time.monotonic()
                    first = min(t for _, t in flight.values())
                    wait_for = max(0.0, min(wait_for, first + timeout - now))
                ready, _ = ray.wait(list(flight), num_returns=1, timeout=wait_for)
                for ref in ready:
                    item, _ = flight.pop(ref)
                    try:
                        reply = ray.get(ref)
                    except ray.exceptions.RayError as exc:
                        on_outcome(failed(item, f"worker lost after retries: {type(exc).__name__}"))
                        continue
                    on_outcome(outcome_from(item, reply))
                if timeout is not None:
                    now = time.monotonic()
                    for ref, (item, since) in list(flight.items()):
                        if now - since >= timeout:
                            ray.cancel(ref, force=True)
                            del flight[ref]
                            on_outcome(failed(item, f"timed out after {timeout:g} s", timeout))
        finally:
            for ref in flight:
                ray.cancel(ref, force=True)
            ray.shutdown()
