"""Logging set up by the command line, never at import.

Rank 0 logs INFO and above to the console (unless ``--quiet``) and to ``run.log`` in the results
folder; the other ranks log warnings and errors, tagged with their rank, to their stderr and
to the same ``run.log`` (appended line by line).
"""
import logging
import os
import sys

LOGGER = "parsph"


class _RankFilter(logging.Filter):
    def __init__(self, rank):
        super().__init__()
        self.rank = rank

    def filter(self, record):
        record.rank = self.rank
        return True


def setup_logging(rank, out_dir=None, quiet=False):
    log = logging.getLogger(LOGGER)
    for h in list(log.handlers):
        log.removeHandler(h)
        h.close()
    log.setLevel(logging.INFO)
    log.propagate = False
    flt = _RankFilter(rank)
    fmt = logging.Formatter("[rank %(rank)d] %(levelname)s %(message)s")
    console = logging.StreamHandler(sys.stdout if rank == 0 else sys.stderr)
    console.addFilter(flt)
    if rank == 0:
        console.setFormatter(logging.Formatter("%(message)s"))
        console.setLevel(logging.WARNING if quiet else logging.INFO)
    else:
        console.setFormatter(fmt)
        console.setLevel(logging.WARNING)
    log.addHandler(console)
    if out_dir is not None:
        fh = logging.FileHandler(os.path.join(out_dir, "run.log"), mode="a")
        fh.addFilter(flt)
        fh.setFormatter(logging.Formatter("%(asctime)s [rank %(rank)d] %(levelname)s %(message)s"))
        fh.setLevel(logging.INFO if rank == 0 else logging.WARNING)
        log.addHandler(fh)
    return log


def get_logger():
    return logging.getLogger(LOGGER)


def close_logging():
    log = logging.getLogger(LOGGER)
    for h in list(log.handlers):
        log.removeHandler(h)
        h.close()
