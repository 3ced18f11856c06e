"""The conv-AE's training cost in JAX, and the same network in PyTorch on the same data.

    python benchmarks/encoder.py --out benchmarks/results/encoder.json
    pip install -e '.[benchmarks]'    # PyTorch, for the side-by-side (skipped without it)

The data: the observations [30, 18] of --samples random policies rolled out on the
``mujoco`` simulator, standardised as the encoder does. Figures:
- the Adam step alone and inside a loop, for aurora's layers and flax's convolutions;
- the training step (batch 64, Adam): samples/s, in JAX and PyTorch, on all cores;
- one epoch over the whole set (the minibatch steps and the validation loss);
- ``ConvAutoEncoder.train`` on the whole set, twice: from fresh weights (the first
  update of a run, compilation included) and again from the trained ones (a later
  update: early stopping ends it sooner);
- ``train`` on 500 to --samples stored rows in one container of --samples slots, as
  a run's updates see it fill: the time, and whether any of them compiled again.
"""

from __future__ import annotations

import argparse
import os
import time

import flax.linen as nn
import jax
import jax.numpy as jnp
import numpy as np
import optax
from common import RESULTS, header, timed, write

from aurora_plugins.encoders.conv_ae import AutoEncoderNetwork, ConvAutoEncoder, _training_functions  # noqa: E402
from aurora_plugins.mlp.controller import MLPController  # noqa: E402
from aurora_plugins.mujoco_hexapod.simulator import MujocoHexapod  # noqa: E402

BATCH = 64


def observations(samples: int) -> np.ndarray:
    simulator = MujocoHexapod()
    controller = MLPController.sized_for(MujocoHexapod())
    rollout = jax.jit(lambda g: simulator.rollout(controller, controller.decode(g)).observation)
    chunks, chunk = [], 500
    for start in range(0, samples, chunk):
        count = min(chunk, samples - start)
        genotypes = jax.random.uniform(jax.random.PRNGKey(start), (count, controller.genotype_size))
        chunks.append(np.asarray(rollout(genotypes)))
    return np.concatenate(chunks)


class FlaxConvNetwork(AutoEncoderNetwork):
    """The same network on flax's own convolution layers, as aurora had it before."""

    def setup(self) -> None:
        self.encoder_layers = [nn.Conv(128, (3,), strides=(2,), padding="SAME") for _ in range(2)]
        self.encoder_dense, self.latent = nn.Dense(256), nn.Dense(self.latent_dim)
        self.decoder_dense = nn.Dense(256)
        self.decoder_layers = [
            nn.ConvTranspose(128, (3,), strides=(2,), padding="SAME"),
            nn.ConvTranspose(128, (3,), strides=(2,), padding="SAME"),
            nn.ConvTranspose(self.observation_shape[1], (3,), strides=(4,), padding="SAME"),
        ]


def layer_figures(data: np.ndarray, repeats: int, steps: int = 16) -> list[dict]:
    """ms per Adam step of batch 64, alone and inside a fori_loop of up to ``steps`` (where
    the epoch runs it), for aurora's matrix-product layers and flax's convolution layers."""
    shape = tuple(data.shape[1:])
    steps = min(steps, len(data) // BATCH)
    batches = jnp.asarray(data[: steps * BATCH].reshape(steps, BATCH, *shape))
    optimiser = optax.adam(1e-3)
    figures = []
    for name, network in [
        ("matrix-product layers (aurora)", AutoEncoderNetwork(10, shape)),
        ("flax nn.Conv / nn.ConvTranspose", FlaxConvNetwork(10, shape)),
    ]:
        params = network.init(jax.random.PRNGKey(0), batches[0, :1])

        def step(params, opt_state, x, network=network):
            grads = jax.grad(lambda p: ((network.apply(p, x) - x) ** 2).mean())(params)
            updates, opt_state = optimiser.update(grads, opt_state, params)
            return optax.apply_updates(params, updates), opt_state

        def looped(params, opt_state, step=step):
            return jax.lax.fori_loop(0, steps, lambda i, c: step(*c, batches[i]), (params, opt_state))

        opt_state = optimiser.init(params)
        alone = timed(jax.jit(step), params, opt_state, batches[0], repeats=max(repeats, 5))[1]
        in_loop = timed(jax.jit(looped), params, opt_state, repeats=repeats)[1] / steps
        figures.append(
            {"layers": name, "step_ms_alone": round(1000 * alone, 2), "step_ms_in_loop": round(1000 * in_loop, 2)}
        )
    return figures


def jax_figures(data: np.ndarray, repeats: int) -> dict:
    encoder = ConvAutoEncoder(latent_dim=10)
    shape = tuple(data.shape[1:])
    state = encoder.init(jax.random.PRNGKey(0), shape)
    optimiser, loss_of, epoch = _training_functions(encoder, shape)
    standardised = jnp.asarray((data - data.mean(0)) / (data.std(0) + 1e-3))
    mask = jnp.ones(len(data), bool)
    opt_state = optimiser.init(state.params)
    steps = len(data) // BATCH
    key = jax.random.PRNGKey(1)
    epoch_compile_s, epoch_s, _ = timed(epoch, state.params, opt_state, standardised, mask, key, steps, repeats=repeats)
    _, one_step_epoch_s, _ = timed(epoch, state.params, opt_state, standardised, mask, key, 1, repeats=repeats)
    step_s = (epoch_s - one_step_epoch_s) / (steps - 1)
    loss_compile_s, loss_s, _ = timed(loss_of, state.params, standardised, mask, repeats=repeats)

    valid = jnp.ones(len(data), bool)
    start = time.perf_counter()
    trained, first_loss = encoder.train(state, jnp.asarray(data), valid, jax.random.PRNGKey(2))
    first_train_s = time.perf_counter() - start
    start = time.perf_counter()
    _, second_loss = encoder.train(trained, jnp.asarray(data), valid, jax.random.PRNGKey(3))
    second_train_s = time.perf_counter() - start

    # A run trains on the container's arrays, whose shape stays while it fills.
    at_sizes = []
    for size in sorted({min(size, len(data)) for size in (500, 1200, 2500, len(data))}):
        # JAX has no public count of a function's compiled versions.
        compiled = epoch._cache_size()  # pyright: ignore[reportAttributeAccessIssue]
        start = time.perf_counter()
        encoder.train(trained, jnp.asarray(data), jnp.arange(len(data)) < size, jax.random.PRNGKey(size))
        at_sizes.append(
            {
                "stored": size,
                "slots": len(data),
                "train_s": round(time.perf_counter() - start, 2),
                "recompiled": epoch._cache_size() > compiled,  # pyright: ignore[reportAttributeAccessIssue]
            }
        )
    return {
        "framework": f"jax {jax.__version__}",
        "samples": len(data),
        "step_ms": round(1000 * step_s, 2),
        "samples_per_s": round(BATCH / step_s),
        "epoch_s": round(epoch_s, 3),
        "epoch_compile_s": round(epoch_compile_s - epoch_s, 2),
        "validation_loss_s": round(loss_s, 3),
        "loss_compile_s": round(loss_compile_s - loss_s, 2),
        "first_train_s": round(first_train_s, 2),
        "first_train_loss": round(first_loss, 4),
        "second_train_s": round(second_train_s, 2),
        "second_train_loss": round(second_loss, 4),
        "train_at_sizes": at_sizes,
    }


def torch_figures(data: np.ndarray, repeats: int) -> dict | None:
    try:
        import torch  # pyright: ignore[reportMissingImports]  (optional: the benchmarks extra)
    except ImportError:
        print("PyTorch is not installed: pip install -e '.[benchmarks]' for the side-by-side", flush=True)
        return None
    from torch import nn  # pyright: ignore[reportMissingImports]

    torch.set_num_threads(os.cpu_count())
    torch.manual_seed(0)
    length, streams = data.shape[1:]

    class AutoEncoder(nn.Module):
        """The conv-ae of aurora_plugins/encoders/conv_ae.py, channels first."""

        def __init__(self, latent: int = 10):
            super().__init__()
            self.encoder = nn.Sequential(
                nn.Conv1d(streams, 128, 3, stride=2, padding=1),
                nn.ReLU(),
                nn.Conv1d(128, 128, 3, stride=2, padding=1),
                nn.ReLU(),
                nn.Flatten(),
                nn.Linear(128 * 8, 256),
                nn.ReLU(),
                nn.Linear(256, latent),
            )
            self.decoder_dense = nn.Sequential(nn.Linear(latent, 256), nn.ReLU())
            self.decoder = nn.Sequential(
                nn.ConvTranspose1d(128, 128, 3, stride=2, padding=1, output_padding=1),
                nn.ReLU(),
                nn.ConvTranspose1d(128, 128, 3, stride=2, padding=1, output_padding=1),
                nn.ReLU(),
                nn.ConvTranspose1d(128, streams, 3, stride=4, padding=0, output_padding=1),
            )

        def forward(self, x):
            z = self.encoder(x)
            return self.decoder(self.decoder_dense(z).reshape(-1, 128, 2))[:, :, :length]

    network = AutoEncoder()
    optimiser = torch.optim.Adam(network.parameters(), lr=1e-3, betas=(0.9, 0.999))
    standardised = torch.from_numpy(((data - data.mean(0)) / (data.std(0) + 1e-3)).transpose(0, 2, 1).copy())

    def train_epoch(steps: int) -> float:
        start = time.perf_counter()
        order = torch.randperm(len(standardised))
        for i in range(steps):
            batch = standardised[order[i * BATCH : (i + 1) * BATCH]]
            optimiser.zero_grad()
            loss = ((network(batch) - batch) ** 2).mean()
            loss.backward()
            optimiser.step()
        return time.perf_counter() - start

    def validation_loss() -> float:
        start = time.perf_counter()
        with torch.no_grad():
            ((network(standardised) - standardised) ** 2).mean()
        return time.perf_counter() - start

    steps = len(data) // BATCH
    train_epoch(steps)  # warm-up
    epochs = sorted(train_epoch(steps) for _ in range(repeats))
    step_s = epochs[len(epochs) // 2] / steps
    losses = sorted(validation_loss() for _ in range(repeats))
    return {
        "framework": f"torch {torch.__version__}",
        "threads": torch.get_num_threads(),
        "samples": len(data),
        "step_ms": round(1000 * step_s, 2),
        "samples_per_s": round(BATCH / step_s),
        "epoch_s": round(epochs[len(epochs) // 2] + losses[len(losses) // 2], 3),
        "validation_loss_s": round(losses[len(losses) // 2], 3),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=str(__doc__).splitlines()[0])
    parser.add_argument("--samples", type=int, default=5000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", type=type(RESULTS), default=RESULTS / "encoder.json")
    args = parser.parse_args()
    data = observations(args.samples)
    results = {**header(), "observation_shape": list(data.shape[1:]), "batch": BATCH}
    results["layers"] = layer_figures(data, args.repeats)
    print(results["layers"], flush=True)
    results["aurora"] = jax_figures(data, args.repeats)
    print(results["aurora"], flush=True)
    results["pytorch"] = torch_figures(data, args.repeats)
    print(results["pytorch"], flush=True)
    write(args.out, results)


if __name__ == "__main__":
    main()
