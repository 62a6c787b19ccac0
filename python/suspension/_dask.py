"""A batch on a Dask cluster: the runs cut into shards, one task per shard.

Shard j of k of the slice (i, N) is the CLI's shard ``i·k + j`` of ``N·k``: the runs
⌊runs·(ik + j)/(Nk)⌋ .. ⌊runs·(ik + j + 1)/(Nk)⌋, whose union over j is exactly slice i of
N. Every run depends on (study, plan, job, index) only, so the gathered rows equal the
local run's bit for bit, whichever worker ran them and however often (a task lost with
its worker is rerun by the scheduler).
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Tuple


def run(
    client: Any,
    args: List[str],
    shard: Optional[Tuple[int, int]],
    chunks: Optional[int],
) -> List[Dict[str, Any]]:
    from . import _run_shard

    i, n = (0, 1) if shard is None else (int(shard[0]), int(shard[1]))
    if chunks is None:
        threads = sum(client.nthreads().values()) or 1
        chunks = 4 * threads
    chunks = max(1, int(chunks))
    futures = [
        client.submit(_run_shard, args, i * chunks + j, n * chunks, pure=False)
        for j in range(chunks)
    ]
    parts = client.gather(futures)
    rows = [row for part in parts for row in part]
    rows.sort(key=lambda r: r["index"])
    return rows
