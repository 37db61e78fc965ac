"""Running launches on Dask distributed: a LocalCluster on this machine by default, or the
scheduler the user names (`--scheduler tcp://HOST:PORT`). Results come back in launch order
whatever the number of workers, so the rows do not depend on how the work was spread.
"""

import logging
import signal
import sys
import time
import uuid

import cloudpickle

import campaign_launch


class ClusterError(Exception):
    pass


def _quiet_dask():
    for name in ("distributed", "distributed.worker", "distributed.scheduler",
                 "distributed.nanny", "distributed.core", "distributed.comm",
                 "distributed.client", "tornado"):
        logging.getLogger(name).setLevel(logging.CRITICAL)


def connect(scheduler, workers, connect_timeout_s):
    """A dask.distributed Client: on `scheduler` if given, else on a new LocalCluster of
    `workers` single-threaded worker processes on 127.0.0.1."""
    _quiet_dask()
    from distributed import Client, LocalCluster  # imported late: --help stays fast
    # Workers get the launch function by value: they need dct-sil, not this source tree.
    cloudpickle.register_pickle_by_value(campaign_launch)
    if scheduler:
        try:
            return Client(scheduler, timeout=f"{connect_timeout_s}s"), None
        except (OSError, TimeoutError, ValueError) as e:
            reason = str(e).splitlines()[0] if str(e) else type(e).__name__
            raise ClusterError(f"cannot reach the Dask scheduler {scheduler} within "
                               f"{connect_timeout_s:g} s ({reason})") from None
    # Ctrl-C reaches the whole process group. The workers inherit SIGINT ignored (each would
    # print a traceback); dct-campaign alone stops on it, closes them and says so in one line.
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=None,
                               silence_logs=logging.CRITICAL)
    finally:
        signal.signal(signal.SIGINT, previous)
    return Client(cluster), cluster


def worker_count(client):
    return len(client.scheduler_info().get("workers", {}))


class Progress:
    """One line on stderr: bar, done / total, failed, launches per second."""

    def __init__(self, total, enabled):
        self.total, self.enabled = total, enabled
        self.done = self.failed = 0
        self.start = time.monotonic()
        self.last = 0.0

    def update(self, row):
        self.done += 1
        self.failed += row["status"] != "ok"
        now = time.monotonic()
        if self.enabled and (now - self.last > 0.2 or self.done == self.total):
            self.last = now
            width = 30
            filled = int(width * self.done / max(self.total, 1))
            rate = self.done / max(now - self.start, 1e-9)
            sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {self.done}/"
                             f"{self.total} launches, {self.failed} failed, {rate:.1f}/s ")
            if self.done == self.total:
                sys.stderr.write("\n")
            sys.stderr.flush()


def run_all(client, specs, progress):
    """Submits every launch spec, returns the rows in the order of `specs`."""
    from distributed import as_completed
    token = uuid.uuid4().hex[:8]  # two campaigns on one scheduler never share a key
    keys = {f"launch-{token}-{i}": s["id"] for i, s in enumerate(specs)}
    # A vehicle's launches run one after the other, each from the NV record the previous one
    # left (spec "after": the index of that launch); different vehicles run in parallel.
    futures = []
    for key, spec in zip(keys, specs):
        after = spec.get("after")
        if after is None:
            futures.append(client.submit(campaign_launch.run_launch, spec, key=key, pure=False))
        else:
            futures.append(client.submit(campaign_launch.run_launch_after, spec, futures[after],
                                         key=key, pure=False))
    rows = {}
    for future in as_completed(futures):
        try:
            row = future.result()
        except Exception as e:  # a worker lost mid-launch: a failed row, the campaign goes on
            row = {"id": keys[future.key], "status": "failed", "exit_code": None,
                   "metrics": {},
                   "reason": f"worker error: {type(e).__name__}: {e}".splitlines()[0]}
        rows[row["id"]] = row
        progress.update(row)
    return [rows[s["id"]] for s in specs]
