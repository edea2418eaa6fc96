"""Seasons from Python: many flights as one job, split into shards
(docs/seasons.md). The same code as `beeview season`: the same manifest, the
same deterministic cost-balanced shards, the same atomic, resumable frames.

    s = beeview.season.Season("season.json")
    s.total_frames, s.flights             # frames per flight, costs
    s.shard(1, 4)                         # [(flight index, frame), ...]
    s.render_shard(1, 4)                  # renders what is missing of shard 1/4
    s.verify()                            # [] when every frame is complete

For a scheduler that ships functions to worker processes (Dask, multiprocessing),
render_shard(manifest, i, n) below loads the season in the worker and renders
one shard; docs/seasons.md shows the Dask recipe.
"""

from ._core.season import Season, slurm_script

__all__ = ["Season", "render_shard", "slurm_script"]


def render_shard(manifest, i, n, demo_triangles=None):
    """Loads the season `manifest` and renders shard i of n (frames already
    complete on disk are kept). Returns {items, flights, rendered, kept, cost,
    seconds}. A top-level function, so it pickles for worker processes."""
    return Season(manifest, demo_triangles=demo_triangles).render_shard(i, n)
