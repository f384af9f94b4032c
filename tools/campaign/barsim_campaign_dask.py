#!/usr/bin/python3
"""barsim-campaign-dask DIR tcp://HOST:PORT [--chunk-size S] [--resume] [--barsim PATH]:
the samples of a prepared campaign directory computed on a Dask cluster
(docs/deployment.md, "Campaigns on a Dask cluster").

`barsim campaign FILE --out DIR --dask tcp://HOST:PORT` prepares DIR and runs this, then merges.
It reads DIR/campaign.toml's `samples`, finds the ranges of samples that DIR/parts does not hold
yet, and submits one task per chunk of them to the scheduler. Each task writes the texts of
campaign.toml and scenario.toml into a temporary directory on its worker and runs
`barsim campaign run TMP --samples A:B --stdout` there; the text it returns is checked (a header
and the rows of samples A to B-1, in order) and written to DIR/parts/A-B.csv (A and B zero-padded to
9 digits) atomically, as soon as it arrives. Tasks are pure: a killed worker's chunks are computed
again on another worker, and a chunk whose barsim fails is tried again (--retries).

The workers need barsim (the --barsim path if it exists there, else their BARSIM, else their
PATH), Debian's python3-distributed, and no shared file system.

Exit status: 0 when DIR/parts covers every sample; 1 when a chunk failed after its retries (the
message names it and gives barsim's standard error), when the scheduler cannot be reached or no
chunk finished within --stall-timeout; 2 for a bad DIR or arguments; 130 on SIGINT or SIGTERM
(the parts written so far are kept, and --resume goes on from them).
"""
import argparse
import csv
import io
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

PART_NAME = re.compile(r"(\d{9})-(\d{9})\.csv")
EXIT_FAILURE, EXIT_INVALID_INPUT, EXIT_INTERRUPTED = 1, 2, 130  # runtime/protocol/exit_status.hpp


class CampaignDirError(Exception):
    pass


def part_name(first, end):
    return f"{first:09d}-{end:09d}.csv"


def read_samples(directory):
    """DIR/campaign.toml's samples, a positive integer."""
    path = directory / "campaign.toml"
    try:
        with open(path, "rb") as f:
            samples = tomllib.load(f).get("samples")
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise CampaignDirError(f"cannot read {path}: {e}") from None
    if not isinstance(samples, int) or isinstance(samples, bool) or samples < 1:
        raise CampaignDirError(f"{path}: samples must be a positive integer, got {samples!r}")
    return samples


def present_parts(parts_dir):
    """The [A, B) of every part in DIR/parts, sorted."""
    if not parts_dir.is_dir():
        return []
    return sorted((int(m[1]), int(m[2])) for m in map(PART_NAME.fullmatch, os.listdir(parts_dir)) if m)


def missing_ranges(samples, parts):
    """The ranges of [0, samples) that no part holds; an error when parts overlap or pass the end."""
    gaps, covered = [], 0
    for first, end in parts:
        if first < covered or end <= first or end > samples:
            raise CampaignDirError(f"parts/{part_name(first, end)} overlaps another part or lies outside "
                                   f"[0, {samples}); expected disjoint ranges of the campaign's samples")
        if first > covered:
            gaps.append((covered, first))
        covered = end
    if covered < samples:
        gaps.append((covered, samples))
    return gaps


def chunks(ranges, size):
    """The ranges cut into contiguous chunks of at most size samples."""
    return [(a, min(a + size, end)) for first, end in ranges for a in range(first, end, size)]


def default_chunk_size(missing, threads):
    """About four chunks per worker thread, so that a slow or lost worker delays little, and at most
    50 samples (as barsim campaign's own parts), so that workers joining later find chunks left."""
    return max(1, min(50, math.ceil(missing / (4 * max(1, threads)))))


def part_error(text, first, end):
    """Why text is not a part of samples [first, end) (a header, then their rows in order), or None."""
    try:
        rows = list(csv.reader(io.StringIO(text.decode())))
    except (UnicodeDecodeError, csv.Error) as e:
        return f"barsim campaign run printed no CSV text ({e})"
    numbers = [row[0] if row else "" for row in rows[1:]]
    if rows and rows[0][:1] == ["sample"] and numbers == [str(k) for k in range(first, end)]:
        return None
    shown = ", ".join(numbers[:5]) + (", ..." if len(numbers) > 5 else "")
    return (f"barsim campaign run printed {len(numbers)} rows ({shown}) under {rows[0][:1] if rows else 'no header'}; "
            f"expected a header starting 'sample' and the rows of samples {first} to {end - 1}")


def write_part(parts_dir, first, end, text):
    """DIR/parts/A-B.csv, written to a temporary file and renamed, so that a part is whole or absent."""
    parts_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.NamedTemporaryFile(dir=parts_dir, prefix=".part-", suffix=".tmp", delete=False) as f:
        f.write(text)
    os.replace(f.name, parts_dir / part_name(first, end))


def run_chunk(campaign_toml, scenario_toml, first, end, barsim):
    """The task, run on a worker (shipped there by cloudpickle), given the bytes of the two files:
    campaign run's standard output for samples [first, end) as bytes, or an error carrying its
    standard error."""
    if not (os.path.isfile(barsim) and os.access(barsim, os.X_OK)):
        barsim = os.environ.get("BARSIM") or shutil.which("barsim")
    if not barsim:
        raise RuntimeError(f"no barsim on worker {os.uname().nodename} (the client's path, "
                           "the worker's BARSIM and its PATH were tried)")
    with tempfile.TemporaryDirectory(prefix="barsim-campaign-") as tmp:
        Path(tmp, "campaign.toml").write_bytes(campaign_toml)
        Path(tmp, "scenario.toml").write_bytes(scenario_toml)
        result = subprocess.run([barsim, "campaign", "run", tmp, "--samples", f"{first}:{end}", "--stdout"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if result.returncode != 0:
        raise RuntimeError(f"{barsim} campaign run --samples {first}:{end} exited {result.returncode} on "
                           f"{os.uname().nodename}:\n{result.stderr.decode(errors='replace').strip()}")
    return result.stdout


def client_barsim(given):
    """--barsim, else BARSIM, else the barsim beside this script, else the one on PATH."""
    beside = Path(__file__).resolve().parent / "barsim"
    return given or os.environ.get("BARSIM") or (str(beside) if beside.exists() else shutil.which("barsim") or "barsim")


class Progress:
    """barsim campaign's progress line on standard error: redrawn on a terminal, every 2 s otherwise."""

    def __init__(self, total):
        self.total, self.terminal, self.last = total, sys.stderr.isatty(), -math.inf

    def show(self, done, final=False):
        text = f"barsim campaign: {done}/{self.total} samples (dask)"
        if self.terminal:
            print(f"\r\033[K{text}", end="\n" if final else "", file=sys.stderr, flush=True)
        elif final or time.monotonic() - self.last >= 2:
            self.last = time.monotonic()
            print(text, file=sys.stderr, flush=True)


def write_finished(finished, pending, parts_dir, retries):
    """The part of every finished chunk written (all of them, before a failure stops the campaign);
    returns the samples written and whether a chunk failed."""
    written, failed = 0, False
    for future in finished:
        first, end = pending.pop(future)
        if future.status == "cancelled":
            error = "were cancelled (the client lost the scheduler)"
        elif future.status != "finished":
            error = f"failed after {retries} retries: {future.exception()}"
        else:
            error = part_error(future.result(), first, end)
        if error:
            print(f"barsim-campaign-dask: samples {first}:{end} {error}", file=sys.stderr)
            failed = True
        else:
            write_part(parts_dir, first, end, future.result())
            written += end - first
    return written, failed


def compute(client, directory, todo, done, samples, options):
    """Submits the chunks and writes each part as it arrives; returns the exit status."""
    from distributed import as_completed
    texts = ((directory / "campaign.toml").read_bytes(), (directory / "scenario.toml").read_bytes())  # verbatim
    barsim = client_barsim(options.barsim)
    pending = {client.submit(run_chunk, *texts, first, end, barsim, pure=True, retries=options.retries): (first, end)
               for first, end in todo}
    progress = Progress(samples)
    progress.show(done)
    arriving, last_arrival = as_completed(pending), time.monotonic()
    try:
        while pending:
            finished = arriving.next_batch(block=False)
            if not finished:
                if time.monotonic() - last_arrival > options.stall_timeout:
                    print(f"barsim-campaign-dask: no chunk finished within {options.stall_timeout} s "
                          f"({len(client.scheduler_info()['workers'])} workers); --stall-timeout sets this bound",
                          file=sys.stderr)
                    return EXIT_FAILURE
                time.sleep(0.05)
                continue
            last_arrival = time.monotonic()
            written, failed = write_finished(finished, pending, directory / "parts", options.retries)
            done += written
            progress.show(done, final=not pending or failed)
            if failed:
                return EXIT_FAILURE
        return 0
    finally:
        client.cancel(list(pending))


def parse_arguments(argv):
    parser = argparse.ArgumentParser(prog="barsim-campaign-dask", description=__doc__.split("\n\n")[0])
    parser.add_argument("directory", type=Path, help="the campaign directory barsim campaign prepared")
    parser.add_argument("scheduler", help="the Dask scheduler's address, tcp://HOST:PORT")
    parser.add_argument("--chunk-size", type=int, help="samples per task (default: about 4 tasks per worker thread)")
    parser.add_argument("--resume", action="store_true", help="keep the parts DIR/parts holds and compute the rest")
    parser.add_argument("--barsim", help="the barsim program on the workers (default: BARSIM, else beside this)")
    parser.add_argument("--retries", type=int, default=3, help="tries again of a failed chunk (default 3)")
    parser.add_argument("--connect-timeout", type=float, default=30,
                        help="[s] bound on reaching the scheduler and on waiting for its first worker (default 30)")
    parser.add_argument("--stall-timeout", type=float, default=900,
                        help="[s] fail when no chunk finishes for this long (default 900)")
    options = parser.parse_args(argv)
    if options.chunk_size is not None and options.chunk_size < 1:
        parser.error(f"--chunk-size must be >= 1, got {options.chunk_size}")
    return options


def interrupted(signum, frame):
    raise KeyboardInterrupt


def main(argv):
    options = parse_arguments(argv)
    # Whatever the parent left ignored or blocked: SIGINT and SIGTERM stop the campaign, its parts kept.
    signal.signal(signal.SIGINT, interrupted)
    signal.signal(signal.SIGTERM, interrupted)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM})
    try:
        samples = read_samples(options.directory)
        parts = present_parts(options.directory / "parts")
        if parts and not options.resume:
            raise CampaignDirError(f"{options.directory / 'parts'} already holds {len(parts)} parts; "
                                   "--resume keeps them and computes the rest")
        todo = missing_ranges(samples, parts)
    except CampaignDirError as e:
        print(f"barsim-campaign-dask: {e}", file=sys.stderr)
        return EXIT_INVALID_INPUT
    done = samples - sum(end - first for first, end in todo)
    if not todo:
        Progress(samples).show(done, final=True)
        return 0
    try:
        return on_cluster(options, todo, done, samples)
    except KeyboardInterrupt:
        kept = len(present_parts(options.directory / "parts"))
        print(f"\nbarsim-campaign-dask: interrupted; {kept} parts kept in {options.directory / 'parts'} "
              "(--resume goes on from them)", file=sys.stderr)
        return EXIT_INTERRUPTED


def on_cluster(options, todo, done, samples):
    """The chunks of todo computed on the scheduler's workers; the exit status."""
    from distributed import Client
    stage = "cannot be reached"
    client = None
    try:
        client = Client(options.scheduler, timeout=options.connect_timeout)
        stage = "has no worker"
        client.wait_for_workers(1, timeout=options.connect_timeout)
        stage = "was lost and did not come back"
        size = options.chunk_size or default_chunk_size(samples - done, sum(client.nthreads().values()))
        return compute(client, options.directory, chunks(todo, size), done, samples, options)
    except (OSError, TimeoutError) as e:
        print(f"barsim-campaign-dask: the Dask scheduler at {options.scheduler} {stage} within "
              f"{options.connect_timeout} s: {e}", file=sys.stderr)
        return EXIT_FAILURE
    finally:
        if client is not None:
            client.close(timeout=10)

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
