"""Training the place classifier on synthetic renders, reproducibly, on the CPU.

``agr perception train`` calls :func:`train`: render a randomised data set from a
seed (:mod:`agr.perception.dataset`), hold out a tenth for validation, train
:class:`~agr.perception.model.PlaceNet` with Adam and light augmentation (flips,
brightness and contrast, 2-pixel shifts), and save the weights. Same seed, same
thread count: same weights. A few minutes on one core with the defaults.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from agr.worlds.hotel import HotelSpec
from agr.worlds.world import World

from .checkpoint import save_net
from .dataset import Dataset, render_dataset
from .model import PlaceNet, to_tensor
from .settings import TrainConfig
from .synth import Randomisation


def _augment(x: torch.Tensor, gen: torch.Generator) -> torch.Tensor:
    n = x.shape[0]
    flip = torch.rand(n, generator=gen) < 0.5
    x = torch.where(flip[:, None, None, None], x.flip(3), x)
    gain = 1.0 + (torch.rand(n, 1, 1, 1, generator=gen) - 0.5) * 0.4
    bias = (torch.rand(n, 1, 1, 1, generator=gen) - 0.5) * 0.2
    x = x * gain + bias
    dx, dy = (int(v) for v in torch.randint(-2, 3, (2,), generator=gen))
    return torch.roll(x, shifts=(dy, dx), dims=(2, 3))


def accuracy(net: PlaceNet, data: Dataset, batch: int = 512) -> float:
    """Share of patches classified correctly (all classes allowed)."""
    if len(data) == 0:
        return 0.0
    net.eval()
    right = 0
    with torch.inference_mode():
        for i in range(0, len(data), batch):
            pred = net(to_tensor(data.x[i : i + batch])).argmax(1).numpy()
            right += int((pred == data.y[i : i + batch]).sum())
    return right / len(data)


def fit(
    net: PlaceNet, data: Dataset, cfg: TrainConfig, log: Callable[[str], None] | None = None
) -> None:
    """Optimise ``net`` on ``data`` (cross-entropy, Adam, cosine learning rate)."""
    gen = torch.Generator().manual_seed(cfg.seed)
    x_all = to_tensor(data.x)
    y_all = torch.from_numpy(data.y)
    opt = torch.optim.Adam(net.parameters(), lr=cfg.lr, weight_decay=1e-4)
    steps = max(1, cfg.epochs * ((len(data) + cfg.batch - 1) // cfg.batch))
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=cfg.lr, total_steps=steps)
    loss_fn = nn.CrossEntropyLoss()
    for epoch in range(cfg.epochs):
        net.train()
        order = torch.randperm(len(data), generator=gen)
        total = 0.0
        for i in range(0, len(data), cfg.batch):
            idx = order[i : i + cfg.batch]
            if idx.numel() < 2:
                continue  # batch norm needs two samples
            loss = loss_fn(net(_augment(x_all[idx], gen)), y_all[idx])
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            total += loss.item() * idx.numel()
        if log is not None:
            log(f"epoch {epoch + 1}/{cfg.epochs}: loss {total / len(data):.4f}")


def _key(cfg: TrainConfig, hotel: HotelSpec) -> str:
    return f"{cfg.seed}/{cfg.scenes}/{','.join(hotel.part_names)}"


def _cached(cache: Path | None, cfg: TrainConfig, hotel: HotelSpec) -> Dataset | None:
    if cache is None or not cache.is_file():
        return None
    try:
        with np.load(cache) as npz:
            if str(npz["key"]) != _key(cfg, hotel):
                return None
            return Dataset(npz["x"].astype(np.uint8), npz["y"].astype(np.int64))
    except (OSError, KeyError, ValueError):
        return None


def train(
    hotel: HotelSpec,
    out: Path,
    cfg: TrainConfig | None = None,
    log: Callable[[str], None] | None = None,
    world: World | None = None,
    cache: Path | None = None,
) -> dict[str, Any]:
    """Render data (in ``world``'s scene if given), train, save weights to ``out``.

    ``cache``: an ``.npz`` file holding the rendered data set of this seed and size; it
    is written after rendering and reused when it matches, so trying other training
    settings does not re-render (the weights are the same either way).
    Returns a report of the run (accuracies, timings, sizes).
    """
    cfg = cfg or TrainConfig()
    torch.set_num_threads(cfg.threads)
    torch.manual_seed(cfg.seed)
    rng = np.random.default_rng([cfg.seed, 0])
    t0 = time.perf_counter()

    def progress(done: int, total: int) -> None:
        if log is not None and (done % 200 == 0 or done == total):
            log(f"rendered {done}/{total} scenes")

    data = _cached(cache, cfg, hotel)
    if data is None:
        data = render_dataset(hotel, cfg.scenes, rng, Randomisation.train(), progress, world)
        if cache is not None:
            cache.parent.mkdir(parents=True, exist_ok=True)
            np.savez_compressed(cache, x=data.x, y=data.y, key=np.asarray(_key(cfg, hotel)))
    t_render = time.perf_counter() - t0
    perm = np.random.default_rng([cfg.seed, 1]).permutation(len(data))
    n_val = max(1, len(data) // 10)
    val = Dataset(data.x[perm[:n_val]], data.y[perm[:n_val]])
    tr = Dataset(data.x[perm[n_val:]], data.y[perm[n_val:]])
    net = PlaceNet(len(hotel.part_names) + 1, cfg.width)
    fit(net, tr, cfg, log)
    t_train = time.perf_counter() - t0 - t_render
    report: dict[str, Any] = {
        "config": asdict(cfg),
        "patches": len(data),
        "train_accuracy": accuracy(net, tr),
        "val_accuracy": accuracy(net, val),
        "chance": float(np.bincount(data.y).max() / max(len(data), 1)),
        "render_s": round(t_render, 1),
        "train_s": round(t_train, 1),
        "parameters": sum(p.numel() for p in net.parameters()),
    }
    save_net(out, net, hotel, cfg.width, {k: v for k, v in report.items() if k != "chance"})
    report["weights"] = str(out)
    report["weights_bytes"] = out.stat().st_size
    return report
